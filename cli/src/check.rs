//! `refshade check`: the GPU parity harness over the whole catalogue, or (with `--shader`)
//! over a user's shader against one catalogue term.

use std::process::ExitCode;
use std::time::Instant;

use crate::device::{self, Gpu};
use crate::CliError;
use clap::Args;
use refshade::catalogue::{self, Entry, CATALOGUE};
use refshade::inputs::{HostilePolicy, Plan};
use refshade::report::{cpu_check, ConformantReport, ErrorReport, FunctionReport};
use serde_json::{json, Value};

pub use refshade::limits::MAX_CHECK_COUNT;

/// The functions that also run through the fragment stage by default.
pub const FRAGMENT_DEFAULT: &[&str] = &["d_ggx", "fresnel_schlick", "uncharted2"];

#[derive(Args)]
pub struct CheckArgs {
    /// Input rows per function (grid, edge cases and seeded random; the hostile table comes on top).
    #[arg(long, default_value_t = 1_000_000)]
    count: usize,
    /// Seed of the random inputs (printed, so that a run can be repeated).
    #[arg(long, default_value_t = 0x5EED)]
    pub seed: u64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Exit with status 3 when no GPU adapter exists, instead of checking the CPU alone.
    #[arg(long)]
    require_gpu: bool,
    /// Use only this backend: vulkan, gl, metal or dx12.
    #[arg(long)]
    backend: Option<String>,
    /// Run the fragment-stage path for every function, not only d_ggx, fresnel_schlick and uncharted2.
    #[arg(long)]
    fragment_all: bool,
    /// Check only these functions (comma-separated names).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// The hostile table: skip it, report its verdict without counting it, or fail on it.
    #[arg(long, default_value = "report", value_parser = hostile_policy)]
    pub hostile: HostilePolicy,
    /// What evaluates the WGSL: `gpu` (the adapter), `exact` (the naga IR evaluator, every
    /// operation correctly rounded in f32) or `conformant` (the evaluator in interval
    /// arithmetic under WGSL's accuracy rules: what every conformant GPU may return); the
    /// two models need no GPU. Default: the adapter, and without one the CPU column (the
    /// catalogue) or the conformant model (--shader), which the header names.
    #[arg(long, value_parser = model)]
    pub model: Option<Model>,
    /// Your shader to check instead of the catalogue: .wgsl, GLSL (.glsl, .frag, .vert, .comp),
    /// HLSL (.hlsl, through glslangValidator) or a SPIR-V module (.spv).
    #[arg(long, value_name = "FILE")]
    pub shader: Option<std::path::PathBuf>,
    /// The catalogue term your shader is checked against (its reference, domains and tolerance).
    #[arg(long, value_name = "TERM")]
    pub against: Option<String>,
    /// The call, in the shader's language, over the term's argument names:
    /// 'D_GGX(alpha, n_dot_h)'. Default: --function called with the term's arguments in order.
    #[arg(long, value_name = "EXPR")]
    pub call: Option<String>,
    /// The function --call defaults to calling (default: TERM).
    #[arg(long, value_name = "NAME")]
    pub function: Option<String>,
    /// The shader's language, where its extension does not say: wgsl, glsl, hlsl or spirv.
    #[arg(long, value_name = "LANG")]
    pub lang: Option<String>,
    /// The bound instead of the term's: ULP or ULP,ABS.
    #[arg(long, value_name = "ULP[,ABS]")]
    pub tolerance: Option<String>,
    /// Narrow argument domains to what your renderer guarantees: alpha=0.002..1,f0=0.02..1.
    #[arg(long, value_name = "ARG=LO..HI", value_delimiter = ',')]
    pub domain: Vec<String>,
}

/// What runs the WGSL twins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// The GPU adapter, through wgpu.
    Gpu,
    /// The naga IR evaluator in one of its number models.
    Eval(refshade::eval::check::Model),
}

impl Model {
    const NAMES: &'static [&'static str] = &["gpu", "exact", "conformant"];
}

fn model(word: &str) -> Result<Model, String> {
    use refshade::eval::check::Model as M;
    match word {
        "gpu" => Ok(Model::Gpu),
        "exact" => Ok(Model::Eval(M::Exact)),
        "conformant" => Ok(Model::Eval(M::Conformant)),
        _ => Err(format!(
            "expected one of {}, got '{word}'",
            Model::NAMES.join(", ")
        )),
    }
}

fn hostile_policy(word: &str) -> Result<HostilePolicy, String> {
    HostilePolicy::from_name(word).ok_or_else(|| {
        format!(
            "expected one of {}, got '{word}'",
            HostilePolicy::NAMES.join(", ")
        )
    })
}

impl CheckArgs {
    /// The backend of `--backend`, if given.
    pub fn backends(&self) -> Result<Option<device::Backends>, CliError> {
        device::backends(self.backend.as_deref())
    }

    /// Refuses `--require-gpu` and `--backend` beside a model that runs no GPU.
    pub fn no_gpu_flags(&self, model: refshade::eval::check::Model) -> Result<(), CliError> {
        if self.require_gpu || self.backend.is_some() {
            return Err(CliError::Usage(format!(
                "--model {} runs no GPU: --require-gpu and --backend do not apply",
                model.name()
            )));
        }
        Ok(())
    }

    /// The plan of `--count`, `--seed` and `--hostile`.
    pub fn plan(&self, fragment: bool) -> Result<Plan, CliError> {
        if self.count == 0 || self.count > MAX_CHECK_COUNT {
            return Err(CliError::Usage(format!(
                "--count must be in 1 to {MAX_CHECK_COUNT}, got {}",
                self.count
            )));
        }
        Ok(Plan {
            count: self.count,
            seed: self.seed,
            fragment,
            hostile: self.hostile,
        })
    }
}

pub fn run(args: &CheckArgs) -> Result<ExitCode, CliError> {
    if args.shader.is_some() || args.against.is_some() {
        return crate::shader::run(args);
    }
    for (given, flag) in [
        (args.call.is_some(), "--call"),
        (args.function.is_some(), "--function"),
        (args.lang.is_some(), "--lang"),
        (args.tolerance.is_some(), "--tolerance"),
        (!args.domain.is_empty(), "--domain"),
    ] {
        if given {
            return Err(CliError::Usage(format!(
                "{flag} needs --shader FILE --against TERM"
            )));
        }
    }
    let backends = args.backends()?;
    for name in &args.only {
        catalogue::find(name)?;
    }
    args.plan(false)?;
    if let Some(Model::Eval(model)) = args.model {
        args.no_gpu_flags(model)?;
        return run_model(args, model);
    }
    let device = match Gpu::new(backends) {
        Ok(g) => Some(g),
        Err(e) if args.require_gpu => return Err(CliError::NoAdapter(e.to_string())),
        Err(e) => {
            eprintln!("refshade: {e}; checking the CPU f32 evaluation alone");
            None
        }
    };
    check_all(args, Header::of(device.as_ref()), |entry| {
        let plan = args.plan(args.fragment_all || FRAGMENT_DEFAULT.contains(&entry.name))?;
        Ok(match &device {
            Some(g) => g.check_entry(entry, &plan).map_err(|e| e.to_string()),
            None => Ok(cpu_check(entry, &plan)),
        })
    })
}

/// `check --model exact|conformant`: every selected entry through the naga IR evaluator.
fn run_model(args: &CheckArgs, model: refshade::eval::check::Model) -> Result<ExitCode, CliError> {
    check_all(args, Header::Model(model.name()), |entry| {
        let plan = args.plan(false)?;
        Ok(refshade::eval::check::check_entry(
            entry,
            &plan,
            refshade::limits::EVAL_LOOP_BUDGET,
            model,
        )
        .map_err(|e| e.to_string()))
    })
}

/// The `conformant` model's classes of rows in one line, and what decides the worst row.
pub fn conformant_line(c: &ConformantReport) -> String {
    let blamed: Vec<String> = c
        .blamed
        .iter()
        .take(3)
        .map(|(op, n)| format!("{op}: {n}"))
        .collect();
    let worst: Vec<String> = c
        .worst_bounds
        .iter()
        .map(|(lo, hi)| format!("[{lo:e}, {hi:e}]"))
        .collect();
    let past = if c.past_budget > 0 {
        format!(
            "; {} rows past the model's loop budget left out",
            c.past_budget
        )
    } else {
        String::new()
    };
    format!(
        "{} rows pass on every conformant GPU, {} may fail{}, {} fail with the exact result; widest {} ulp at {:?}, interval {} decided by {}{past}",
        c.every,
        c.may_fail,
        if blamed.is_empty() {
            String::new()
        } else {
            format!(" (decided by {})", blamed.join(", "))
        },
        c.fails,
        if c.errors.nonfinite > 0 {
            "unbounded".to_string()
        } else {
            format!("{:.2}", c.errors.max_ulp)
        },
        if c.errors.nonfinite > 0 {
            &c.errors.nonfinite_input
        } else {
            &c.errors.worst_input
        },
        if worst.is_empty() {
            "anything".to_string()
        } else {
            worst.join(" ")
        },
        c.worst_blame.as_deref().unwrap_or("correct rounding"),
    )
}

/// The `conformant` model's report as JSON.
pub fn conformant_json(c: &ConformantReport) -> Value {
    json!({
        "errors": error_json(&c.errors),
        "every": c.every,
        "may_fail": c.may_fail,
        "fails": c.fails,
        "exact_outside": c.exact_outside,
        "past_budget": c.past_budget,
        "worst_bounds": c.worst_bounds.iter().map(|(lo, hi)| json!([lo, hi])).collect::<Vec<_>>(),
        "worst_blame": c.worst_blame,
        "blamed": c.blamed.iter().map(|(op, n)| json!({"op": op, "rows": n})).collect::<Vec<_>>(),
    })
}

/// Every entry `--only` selects through `check`, the table or JSON printed under `header`:
/// exit 0 when every verdict that counts passes, 1 otherwise.
fn check_all(
    args: &CheckArgs,
    header: Header<'_>,
    check: impl Fn(&Entry) -> Result<Result<FunctionReport, String>, CliError>,
) -> Result<ExitCode, CliError> {
    let started = Instant::now();
    let mut reports = Vec::new();
    let mut errors = Vec::new();
    for entry in CATALOGUE
        .iter()
        .filter(|e| args.only.is_empty() || args.only.iter().any(|n| n == e.name))
    {
        match check(entry)? {
            Ok(r) => reports.push(r),
            Err(e) => errors.push((entry.name, e)),
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    let pass = errors.is_empty() && reports.iter().all(|r| r.pass);
    if args.json {
        println!("{}", to_json(header, args.seed, &reports, &errors, elapsed));
    } else {
        print_table(header, args.seed, &reports, &errors, elapsed);
    }
    Ok(if pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// What ran the twins, for the report's header.
#[derive(Clone, Copy)]
enum Header<'g> {
    /// A GPU adapter.
    Adapter(&'g Gpu),
    /// No adapter: the CPU column alone.
    None,
    /// A number model of the naga IR evaluator.
    Model(&'static str),
}

impl<'g> Header<'g> {
    fn of(device: Option<&'g Gpu>) -> Header<'g> {
        device.map_or(Header::None, Header::Adapter)
    }
}

/// One path's errors as JSON.
pub fn error_json(e: &ErrorReport) -> Value {
    json!({
        "count": e.count,
        "max_abs": e.max_abs,
        "max_rel": e.max_rel,
        "max_ulp": e.max_ulp,
        "p50_ulp": e.p50_ulp,
        "p99_ulp": e.p99_ulp,
        "p999_ulp": e.p999_ulp,
        "bias": e.bias,
        "bit_identical": e.bit_identical,
        "worst_input": e.worst_input,
        "failures": e.failures,
        "nonfinite": e.nonfinite,
        "nonfinite_input": e.nonfinite_input,
    })
}

/// One function's report as JSON: every path, every verdict, the rows a known defect left out.
pub fn report_json(r: &FunctionReport) -> Value {
    json!({
        "name": r.name,
        "count": r.count,
        "tolerance": {"ulp": r.tolerance.ulp, "abs": r.tolerance.abs},
        "cpu_tolerance": catalogue::find(&r.name).ok().map(|e| json!({"ulp": e.tolerance.ulp, "abs": e.tolerance.abs})),
        "pass": r.pass,
        "verdicts": r.verdicts().iter().map(|(v, pass, counts)| json!({"verdict": v.name(), "pass": pass, "counts": counts})).collect::<Vec<_>>(),
        "gpu": r.gpu.as_ref().map(error_json),
        "edges": r.edges.as_ref().map(error_json),
        "literal": r.literal.as_ref().map(error_json),
        "fragment": r.fragment.as_ref().map(error_json),
        "cpu_f32": r.cpu_f32.as_ref().map(error_json),
        "conformant": r.conformant.as_ref().map(conformant_json),
        "hostile": r.hostile.as_ref().map(|h| json!({"errors": error_json(&h.errors), "exempt_nonfinite_inputs": h.exempt, "exempt_ill_conditioned": h.exempt_ill_conditioned, "ill_conditioned_nonfinite": h.ill_conditioned_nonfinite, "ill_conditioned_nonfinite_input": h.ill_conditioned_nonfinite_input, "counts": h.counts})),
        "known_defects": r.defects.iter().map(|d| json!({
            "name": d.name,
            "rows_left_out": d.rows,
            "explanation": catalogue::KNOWN_DEFECTS.iter().find(|k| k.name == d.name).map(|k| k.explanation),
        })).collect::<Vec<_>>(),
        "timing": {"build_s": r.timing.build_s, "run_s": r.timing.run_s, "reference_s": r.timing.reference_s},
    })
}

/// The known defects of the adapter, whichever functions they affect.
fn adapter_defects(g: &Gpu) -> impl Iterator<Item = &'static catalogue::KnownDefect> + '_ {
    catalogue::KNOWN_DEFECTS
        .iter()
        .filter(|d| d.drivers.contain(g.adapter().id()))
}

fn to_json(
    header: Header<'_>,
    seed: u64,
    reports: &[FunctionReport],
    errors: &[(&str, String)],
    elapsed: f64,
) -> Value {
    let device = match header {
        Header::Adapter(g) => Some(g),
        _ => None,
    };
    let model = match header {
        Header::Model(m) => m,
        _ => "gpu",
    };
    let adapter = device.map(|g| {
        let a = g.adapter();
        let defects: Vec<Value> = adapter_defects(g)
            .map(
                |d| json!({"name": d.name, "functions": d.functions, "explanation": d.explanation}),
            )
            .collect();
        json!({"name": a.name, "backend": a.backend, "driver": a.driver, "known_defects": defects})
    });
    let mut functions: Vec<Value> = reports.iter().map(report_json).collect();
    functions.extend(
        errors
            .iter()
            .map(|(name, e)| json!({"name": name, "pass": false, "error": e})),
    );
    json!({"model": model, "adapter": adapter, "seed": seed, "seconds": elapsed, "functions": functions})
}

fn print_table(
    header: Header<'_>,
    seed: u64,
    reports: &[FunctionReport],
    errors: &[(&str, String)],
    elapsed: f64,
) {
    match header {
        Header::Model(m) => println!(
            "model: {m} (the naga IR evaluator, no GPU: the gpu columns are the model's; the literal and fragment paths are not run)"
        ),
        Header::Adapter(g) => {
            let a = g.adapter();
            println!("adapter: {} ({}, {})", a.name, a.backend, a.driver);
            for d in adapter_defects(g) {
                let rows = if d.functions.is_empty() {
                    "refshade's WGSL avoids it".to_string()
                } else {
                    format!("its rows are left out of {}", d.functions.join(", "))
                };
                println!("known defect of this adapter: {} ({rows}; see `refshade check --json`)", d.name);
            }
        }
        Header::None => println!("adapter: none (CPU f32 column only; `apt-get install mesa-vulkan-drivers` provides lavapipe)"),
    }
    println!("seed: {seed}");
    println!(
        "{:<30} {:>8} {:>10} {:>8} {:>7} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>8}  pass",
        "function",
        "inputs",
        "gpu ulp",
        "p99",
        "bias",
        "gpu rel",
        "cpu ulp",
        "bit-same",
        "edges",
        "literal",
        "fragment",
        "hostile",
    );
    let ulp = |e: &Option<ErrorReport>| {
        e.as_ref()
            .map_or("-".to_string(), |e| format!("{:.2}", e.max_ulp))
    };
    for r in reports {
        let gpu_rel = r
            .gpu
            .as_ref()
            .map_or("-".to_string(), |e| format!("{:.2e}", e.max_rel));
        let p99 = r
            .gpu
            .as_ref()
            .map_or("-".to_string(), |e| format!("{:.2}", e.p99_ulp));
        let bias = r
            .gpu
            .as_ref()
            .map_or("-".to_string(), |e| format!("{:+.3}", e.bias));
        let same = r
            .gpu
            .as_ref()
            .and_then(|e| e.bit_identical)
            .map_or("-".to_string(), |b| format!("{:.1}%", 100.0 * b));
        let hostile = r.hostile.as_ref().map_or("-".to_string(), |h| {
            format!("{} bad", h.errors.failures + h.errors.nonfinite)
        });
        println!(
            "{:<30} {:>8} {:>10} {:>8} {:>7} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>8}  {}",
            r.name,
            r.count,
            ulp(&r.gpu),
            p99,
            bias,
            gpu_rel,
            ulp(&r.cpu_f32),
            same,
            ulp(&r.edges),
            ulp(&r.literal),
            ulp(&r.fragment),
            hostile,
            pass_word(r),
        );
    }
    for r in reports {
        if let Some(c) = &r.conformant {
            println!("{}: {}", r.name, conformant_line(c));
        }
    }
    for r in reports {
        for d in &r.defects {
            println!(
                "{}: {} rows left out, known defect {} (see `refshade check --json`)",
                r.name, d.rows, d.name
            );
        }
    }
    for (name, e) in errors {
        println!("{name:<30} error: {e}");
    }
    println!(
        "{} functions in {elapsed:.1} s",
        reports.len() + errors.len()
    );
}

/// `yes`, or `NO` with the verdicts that failed (a hostile verdict that does not count is
/// named in brackets).
pub fn pass_word(r: &FunctionReport) -> String {
    let failed: Vec<String> = r
        .verdicts()
        .iter()
        .filter(|(_, pass, _)| !pass)
        .map(|(v, _, counts)| {
            if *counts {
                v.name().to_string()
            } else {
                format!("[{}]", v.name())
            }
        })
        .collect();
    match (r.pass, failed.is_empty()) {
        (true, true) => "yes".into(),
        (true, false) => format!("yes {}", failed.join(" ")),
        (false, _) => format!("NO {}", failed.join(" ")),
    }
}
