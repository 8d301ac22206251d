//! The naga IR evaluator (`refshade::eval`) against the Rust bodies: every catalogue
//! function's WGSL twin runs in the `exact` model over the check's rows, within its GPU bound
//! of the `f64` reference, with the Rust `f32` body's bits on most rows.

use refshade::catalogue::CATALOGUE;
use refshade::eval::check::{check_entry, Model, PAST_THE_BUDGET};
use refshade::eval::rows::Compiled;
use refshade::eval::{EvalError, Evaluator, Exact, Value};
use refshade::inputs::{HostilePolicy, Plan};

#[test]
fn every_catalogue_function_runs_in_the_exact_model_within_its_gpu_bound() {
    let mut failed = Vec::new();
    for entry in CATALOGUE {
        // The hostile tables of the two samplers take 9 and 5 s more in a debug build;
        // `refshade check --model exact --hostile fail` runs them (docs/parity.md).
        let sampler = ["dfg", "sheen_albedo"].contains(&entry.name);
        let plan = Plan {
            count: 2_000,
            hostile: if sampler {
                HostilePolicy::Skip
            } else {
                HostilePolicy::Fail
            },
            ..Plan::default()
        };
        let start = std::time::Instant::now();
        // A budget of 2,000 iterations runs every domain row (16 samples at most) and the
        // edges to 1,024 samples; the 4,096- and 100,000-sample edges are left out by name.
        let report = check_entry(entry, &plan, 2_000, Model::Exact)
            .unwrap_or_else(|e| panic!("{}: {e}", entry.name));
        for d in &report.defects {
            assert!(
                d.name == PAST_THE_BUDGET && ["dfg", "sheen_albedo"].contains(&entry.name),
                "{}: {} rows left out by {}",
                entry.name,
                d.rows,
                d.name
            );
        }
        let model = report.gpu.as_ref().unwrap();
        let costly = Compiled::entry(entry).unwrap().transcendentals();
        println!(
            "{:<44} max {:>9.2} ulp, bit-identical to the Rust f32 body on {:>6.1}% of rows; {costly:?}; {:.2} s",
            entry.name,
            model.max_ulp,
            100.0 * model.bit_identical.unwrap_or(0.0),
            start.elapsed().as_secs_f64()
        );
        if !report.pass {
            failed.push(format!("{}: out of its GPU bound", entry.name));
        }
        // Correctly rounded operations in the order the twin writes them are the Rust f32
        // body's bits, wherever the two do the same operations. They differ where the twin
        // calls a builtin that the exact model rounds from f64 and the Rust body takes from
        // libm's f32 (powf, expf, sinf: not correctly rounded), and in khr_pbr_neutral, whose
        // WGSL subtracts 1 − Ks in f32 (0.24000001) where the Rust body folds it in f64 and
        // rounds once (0.23999999).
        let identical = model.bit_identical.unwrap_or(0.0);
        let floor = match (costly.is_empty(), entry.name) {
            (true, "khr_pbr_neutral") => 0.99,
            (true, _) => 1.0,
            (false, _) => 0.4,
        };
        if identical < floor {
            failed.push(format!(
                "{}: bit-identical on {:.2}% of rows, below {:.0}%",
                entry.name,
                100.0 * identical,
                100.0 * floor
            ));
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

fn one(
    source: &str,
    name: &str,
    args: Vec<Value<Exact>>,
) -> Result<Option<Value<Exact>>, EvalError> {
    let module = naga::front::wgsl::parse_str(source).unwrap();
    let e = Evaluator::new(&module).with_budget(1_000);
    e.call(e.function(name)?, args)
}

#[test]
fn a_runaway_loop_is_an_error_naming_the_function_and_the_budget() {
    let err = one(
        "fn spin(x: f32) -> f32 { var y = x; loop { y += 1.0; } return y; }",
        "spin",
        vec![Value::F32(Exact(0.0))],
    )
    .unwrap_err();
    assert_eq!(
        err,
        EvalError::LoopBudget {
            function: "spin".into(),
            budget: 1_000
        }
    );
    assert!(err.to_string().contains("spin") && err.to_string().contains("1000"));
}

#[test]
fn resources_and_derivatives_are_refused_with_one_line_naming_them() {
    let texture = "@group(0) @binding(0) var t: texture_2d<f32>;
fn read(i: i32) -> f32 { return textureLoad(t, vec2<i32>(i, 0), 0).x; }";
    let err = one(texture, "read", vec![Value::I32(0)]).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("read") && text.contains("a texture"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 1);
    let private = "var<private> k: f32 = 2.0;\nfn scaled(x: f32) -> f32 { return k * x; }";
    let text = one(private, "scaled", vec![Value::F32(Exact(1.0))])
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("scaled") && text.contains("global variable 'k'"),
        "{text}"
    );
    let slope = "fn slope(x: f32) -> f32 { return dpdx(x); }";
    let text = one(slope, "slope", vec![Value::F32(Exact(1.0))])
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("slope") && text.contains("derivative"),
        "{text}"
    );
    let missing = one(texture, "nope", vec![]).unwrap_err().to_string();
    assert!(
        missing.contains("nope") && missing.contains("read"),
        "{missing}"
    );
}

#[test]
fn control_flow_pointers_and_integer_builtins_run_as_wgsl_says() {
    let source = "
fn bump(p: ptr<function, f32>, by: f32) { *p = *p + by; }
fn count(n: u32) -> f32 {
    var total = 0.0;
    for (var i = 0u; i < n; i++) {
        if i % 2u == 0u { continue; }
        switch i { case 5u: { bump(&total, 100.0); } default: { bump(&total, 1.0); } }
        if i > 8u { break; }
    }
    return total + f32(countOneBits(n)) + f32(reverseBits(1u) >> 31u) + f32(bitcast<u32>(1.0) >> 23u);
}";
    // Odd i below n = 12, stopping after i = 9: 1, 3, 7, 9 add 1 each, 5 adds 100;
    // countOneBits(12) = 2, reverseBits(1) >> 31 = 1, 1.0's biased exponent 127.
    let got = one(source, "count", vec![Value::U32(12)]).unwrap().unwrap();
    assert_eq!(got, Value::F32(Exact(104.0 + 2.0 + 1.0 + 127.0)));
    // A module can be compiled from text for a catalogue-shaped call.
    let c = Compiled::wgsl("fn twice(x: f32) -> f32 { return 2.0 * x; }", "twice").unwrap();
    assert_eq!(c.module().functions.len(), 1);
}

/// A bound as docs/parity.md writes it.
fn bound(t: refshade::catalogue::Tolerance) -> String {
    if t.abs > 0.0 {
        format!("{} or {:e}", t.ulp, t.abs)
    } else {
        format!("{}", t.ulp)
    }
}

/// The conformant model over every catalogue function, 300 domain rows and the edges each:
/// every row classed, every exact result inside its interval, and the table of
/// docs/parity.md ("The conformant model") as the model gives it.
#[test]
fn every_catalogue_function_runs_in_the_conformant_model_around_its_exact_result() {
    use refshade::eval::Conformant;
    let plan = Plan {
        count: 300,
        hostile: HostilePolicy::Skip,
        ..Plan::default()
    };
    let mut outside = Vec::new();
    let mut table = String::from(
        "| function | CPU bound | GPU bound | conformant reach | rows that may fail | the widest row decided by |\n|---|---|---|---|---|---|\n",
    );
    for entry in CATALOGUE {
        let report = check_entry(entry, &plan, 2_000, Model::Conformant)
            .unwrap_or_else(|e| panic!("{}: {e}", entry.name));
        let c = report.conformant.as_ref().unwrap();
        // Every row the exact model measured is classed, or past the model's own budget.
        assert_eq!(
            c.every + c.may_fail + c.fails + c.past_budget,
            report.count,
            "{}",
            entry.name
        );
        // The exact model's correctly rounded f32 is one of the values a conformant
        // implementation may return: an exact result outside its interval is a fault.
        if c.exact_outside > 0 {
            outside.push((entry.name, c.exact_outside));
        }
        let reach = if c.errors.nonfinite > 0 {
            "anything".to_string()
        } else {
            format!("{:.1}", c.errors.max_ulp)
        };
        table.push_str(&format!(
            "| `{}` | {} | {} | {reach} | {} of {} | {} |\n",
            entry.name,
            bound(entry.tolerance),
            bound(entry.gpu_bound()),
            c.may_fail,
            report.count,
            c.worst_blame.as_deref().unwrap_or("correct rounding"),
        ));
    }
    assert!(outside.is_empty(), "{outside:?}");
    let doc = include_str!("../docs/parity.md");
    assert!(
        doc.contains(&table),
        "docs/parity.md's conformant table differs from the model's; it should read:\n{table}"
    );
    // A point stays a point through exact operations.
    let x = Conformant::new(0.5, 0.5);
    assert_eq!(
        refshade::eval::Float::mul(x, x),
        Conformant::new(0.25, 0.25)
    );
}
