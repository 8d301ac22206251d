//! `refshade-mutate`: how much the GPU check catches. Seeded mutants of `shaders/*.wgsl`
//! (see `mutants`), each composed into the library at run time and run through the check of
//! every catalogue function of the measured modules that reaches the mutated code (a brdf
//! mutant through the ibl terms that call it too); a mutant is killed when a verdict
//! fails, invalid when naga rejects it, and otherwise survives. A survivor whose results are
//! bit-identical to the original's on every generated input, and that `mutate/classified.txt`
//! names with a reason, is equivalent; the score is killed / (valid − equivalent).
//!
//! `cargo run --release -p refshade-mutate -- [--modules brdf,tonemap,color,ibl]
//! [--count 20000] [--seed N] [--sample N] [--classified FILE]`; with `--sample`, exit status
//! 1 when a sampled mutant survives unclassified.

use std::collections::BTreeMap;
use std::process::ExitCode;

use refshade::catalogue::{Entry, CATALOGUE};
use refshade::gpu::{Custom, Gpu, HostilePolicy, Plan, Signature};
use refshade::inputs::{plan_inputs, SplitMix64};
use refshade::wgsl::{self, Module};

mod mutants;
use mutants::{call_graph, mutants, Mutant, Operator};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Killed,
    Equivalent,
    Classified,
    Survived,
    Invalid,
}

struct Options {
    modules: Vec<Module>,
    count: usize,
    seed: u64,
    sample: Option<usize>,
    only: Vec<String>,
    classified: String,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        modules: vec![Module::Brdf, Module::Tonemap, Module::Color, Module::Ibl],
        count: 20_000,
        seed: 0x5EED,
        sample: None,
        only: Vec::new(),
        classified: concat!(env!("CARGO_MANIFEST_DIR"), "/classified.txt").into(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--modules" => {
                o.modules = value()?
                    .split(',')
                    .map(|m| {
                        Module::ALL
                            .into_iter()
                            .find(|x| x.name() == m)
                            .ok_or(format!("unknown module '{m}'"))
                    })
                    .collect::<Result<_, _>>()?
            }
            "--count" => o.count = value()?.parse().map_err(|e| format!("--count: {e}"))?,
            "--seed" => o.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--sample" => o.sample = Some(value()?.parse().map_err(|e| format!("--sample: {e}"))?),
            "--classified" => o.classified = value()?,
            "--only" => o.only = value()?.split(',').map(str::to_string).collect(),
            other => return Err(format!("unknown option '{other}'")),
        }
    }
    if o.count == 0 {
        return Err("--count must be at least 1".into());
    }
    Ok(o)
}

/// `id<TAB>class<TAB>reason` lines: class `equivalent` (must be bit-identical) or `bounded`
/// (moves results within the stated bounds).
fn classified(path: &str) -> Result<BTreeMap<String, (String, String)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let mut out = BTreeMap::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let mut parts = line.splitn(3, '\t');
        match (parts.next(), parts.next(), parts.next()) {
            (Some(id), Some(class @ ("equivalent" | "bounded")), Some(reason))
                if !reason.trim().is_empty() =>
            {
                out.insert(id.to_string(), (class.to_string(), reason.to_string()));
            }
            _ => {
                return Err(format!(
                    "{path}:{}: expected id<TAB>equivalent|bounded<TAB>reason",
                    n + 1
                ))
            }
        }
    }
    Ok(out)
}

/// Each function of a module with the functions it calls.
type CallGraph = Vec<(String, Vec<String>)>;

/// The catalogue entries of `module` whose WGSL reaches `function` (all of them for
/// module-scope code), given the call graph of the module composed with its dependencies.
fn reaching(module: Module, graph: &CallGraph, function: Option<&str>) -> Vec<&'static Entry> {
    let reaches = |from: &str| -> bool {
        let Some(target) = function else { return true };
        let mut stack = vec![from.to_string()];
        let mut seen = Vec::new();
        while let Some(f) = stack.pop() {
            if f == target {
                return true;
            }
            if seen.contains(&f) {
                continue;
            }
            seen.push(f.clone());
            if let Some((_, calls)) = graph.iter().find(|(n, _)| *n == f) {
                stack.extend(calls.iter().cloned());
            }
        }
        false
    };
    CATALOGUE
        .iter()
        .filter(|e| e.module == module && reaches(e.name))
        .collect()
}

fn valid(library: &str) -> bool {
    naga::front::wgsl::parse_str(library).is_ok_and(|m| {
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&m)
        .is_ok()
    })
}

/// Every result of `entry` over the plan's inputs, by the compute path.
fn outputs(gpu: &Gpu, library: &str, entry: &Entry, plan: &Plan) -> Option<Vec<u32>> {
    let planned = plan_inputs(entry.args, plan);
    let sig = Signature::of(entry);
    let mut bits = Vec::new();
    for batch in [&planned.domain, &planned.edges, &planned.hostile] {
        let (values, _) = gpu.run_compute(library, &sig, batch).ok()?;
        // NaNs compare equal whatever their payload.
        bits.extend(
            values
                .iter()
                .map(|v| if v.is_nan() { u32::MAX } else { v.to_bits() }),
        );
    }
    Some(bits)
}

/// Each verdict of a report with the figure behind it, for `--only`.
fn verdict_line(r: &refshade::report::FunctionReport) -> String {
    let g = r.gpu.as_ref();
    let h = r.hostile.as_ref().map(|h| &h.errors);
    format!(
        "{} (max {:.2} of {} ulp, bias {:+.2}, edges max {:.2}, hostile {} outside, {} non-finite, max {:.3e})",
        if r.pass { "pass" } else { "FAIL" },
        g.map_or(0.0, |g| g.max_ulp),
        r.tolerance.ulp,
        g.map_or(0.0, |g| g.bias_ulp),
        r.edges.as_ref().map_or(0.0, |e| e.max_ulp),
        h.map_or(0, |h| h.failures),
        h.map_or(0, |h| h.nonfinite),
        h.map_or(0.0, |h| h.max_ulp),
    )
}

fn run() -> Result<ExitCode, String> {
    let o = options()?;
    let classes = classified(&o.classified)?;
    let gpu = Gpu::new(None).map_err(|e| e.to_string())?;
    println!("adapter: {}", gpu.adapter().name);
    let plan = Plan {
        count: o.count,
        seed: o.seed,
        fragment: false,
        hostile: HostilePolicy::Fail,
    };
    // Each measured module composed with its dependencies, and the call graph of that
    // composition, once: a mutant of brdf is checked by the ibl terms that call into brdf too.
    let composed: BTreeMap<Module, (String, CallGraph)> = o
        .modules
        .iter()
        .map(|&m| {
            let library = wgsl::compose(&[m]);
            let graph = call_graph(&library);
            (m, (library, graph))
        })
        .collect();
    let mut all: Vec<(Module, Mutant)> = Vec::new();
    for &m in &o.modules {
        all.extend(mutants(m.name(), m.source()).into_iter().map(|x| (m, x)));
    }
    if !o.only.is_empty() {
        all.retain(|(_, m)| o.only.contains(&m.id));
    }
    if let Some(n) = o.sample {
        // A seeded sample: a partial Fisher-Yates shuffle.
        let mut rng = SplitMix64::new(o.seed);
        for i in 0..n.min(all.len()) {
            let j = i + rng.below(all.len() - i);
            all.swap(i, j);
        }
        all.truncate(n);
    }
    println!(
        "{} mutants of {:?}, {} inputs each check",
        all.len(),
        o.modules.iter().map(|m| m.name()).collect::<Vec<_>>(),
        o.count
    );
    let mut originals: BTreeMap<&str, Option<Vec<u32>>> = BTreeMap::new();
    let mut tally: BTreeMap<Operator, BTreeMap<Outcome, usize>> = BTreeMap::new();
    let mut unclassified = Vec::new();
    let mut misclassified = Vec::new();
    for (module, mutant) in &all {
        let source = mutant.apply(module.source());
        // (entry, the mutated library it runs on, the original library).
        let mut checks: Vec<(&Entry, String, &str)> = Vec::new();
        for (checker, (original, graph)) in &composed {
            if !original.contains(module.source()) {
                continue;
            }
            let library = original.replacen(module.source(), &source, 1);
            for entry in reaching(*checker, graph, mutant.function.as_deref()) {
                checks.push((entry, library.clone(), original));
            }
        }
        let library = composed[module].0.replacen(module.source(), &source, 1);
        let outcome = if !valid(&library) {
            Outcome::Invalid
        } else {
            let mut killed = false;
            let mut invalid = false;
            // The survivor's closest call: the largest share of a bound that any of its
            // entries used, as (share, entry, what).
            let mut closest: (f64, &str, String) = (0.0, "", String::new());
            for (entry, library, _) in &checks {
                let entry: &Entry = entry;
                let custom = Custom {
                    source: library.as_str().into(),
                    signature: Signature::of(entry),
                    reference: Box::new(move |r: &[f64], u: &[u32]| {
                        entry
                            .eval_slices::<f64>(r, u)
                            .map_or_else(|_| Vec::new(), |v| v[..entry.output.len()].to_vec())
                    }),
                    tolerance: entry.gpu_bound(),
                    term: Some(entry.name),
                };
                let result = gpu.check_custom(&custom, &plan);
                if !o.only.is_empty() {
                    match &result {
                        Ok(r) => println!("{} {}: {}", mutant.id, entry.name, verdict_line(r)),
                        Err(e) => println!("{} {}: error {e}", mutant.id, entry.name),
                    }
                }
                match result {
                    Ok(r) if !r.pass => {
                        killed = true;
                        break;
                    }
                    Ok(r) => {
                        let tol = r.tolerance;
                        if let Some(g) = &r.gpu {
                            for (share, what) in [
                                (
                                    g.max_ulp / tol.ulp.max(1e-9),
                                    format!("max {:.2} of {} ulp", g.max_ulp, tol.ulp),
                                ),
                                (
                                    g.bias_ulp.abs() / tol.bias(),
                                    format!("bias {:+.2} of ±{} ulp", g.bias_ulp, tol.bias()),
                                ),
                            ] {
                                if share > closest.0 {
                                    closest = (share, entry.name, what);
                                }
                            }
                        }
                    }
                    Err(_) => {
                        invalid = true;
                        break;
                    }
                }
            }
            if invalid {
                Outcome::Invalid
            } else if killed {
                Outcome::Killed
            } else {
                let identical = checks.iter().all(|(e, library, composed)| {
                    let original = originals
                        .entry(e.name)
                        .or_insert_with(|| outputs(&gpu, composed, e, &plan))
                        .clone();
                    original.is_some() && original == outputs(&gpu, library, e, &plan)
                });
                match (classes.get(&mutant.id).map(|c| c.0.as_str()), identical) {
                    (Some("equivalent"), true) => Outcome::Equivalent,
                    (Some("equivalent"), false) => {
                        misclassified.push(mutant.id.clone());
                        Outcome::Survived
                    }
                    (Some(_), _) => Outcome::Classified,
                    (None, identical) => {
                        unclassified.push(format!(
                            "{}\t{}\t{} -> {}\t{}: {}",
                            mutant.id,
                            if identical {
                                "bit-identical"
                            } else {
                                "differs"
                            },
                            &module.source()[mutant.range.clone()].replace('\n', " "),
                            mutant.text.replace('\n', " "),
                            closest.1,
                            closest.2
                        ));
                        Outcome::Survived
                    }
                }
            }
        };
        *tally
            .entry(mutant.operator)
            .or_default()
            .entry(outcome)
            .or_default() += 1;
    }
    println!(
        "{:<20} {:>7} {:>7} {:>10} {:>10} {:>8} {:>7}",
        "operator", "valid", "killed", "equivalent", "classified", "survived", "invalid"
    );
    let mut totals = [0usize; 5];
    for op in Operator::ALL {
        let empty = BTreeMap::new();
        let outcomes = tally.get(&op).unwrap_or(&empty);
        let n = |o: Outcome| outcomes.get(&o).copied().unwrap_or(0);
        let row = [
            n(Outcome::Killed),
            n(Outcome::Equivalent),
            n(Outcome::Classified),
            n(Outcome::Survived),
            n(Outcome::Invalid),
        ];
        for (t, r) in totals.iter_mut().zip(row) {
            *t += r;
        }
        println!(
            "{:<20} {:>7} {:>7} {:>10} {:>10} {:>8} {:>7}",
            op.name(),
            row[..4].iter().sum::<usize>(),
            row[0],
            row[1],
            row[2],
            row[3],
            row[4]
        );
    }
    let valid: usize = totals[..4].iter().sum();
    println!(
        "{:<20} {:>7} {:>7} {:>10} {:>10} {:>8} {:>7}",
        "all", valid, totals[0], totals[1], totals[2], totals[3], totals[4]
    );
    let scored = valid - totals[1];
    println!(
        "score: {} killed of {} non-equivalent valid mutants = {:.1}%",
        totals[0],
        scored,
        100.0 * totals[0] as f64 / scored.max(1) as f64
    );
    for line in &unclassified {
        println!("survived: {line}");
    }
    for id in &misclassified {
        println!("misclassified: {id} is listed as equivalent but its results differ");
    }
    let fail = o.sample.is_some() && !(unclassified.is_empty() && misclassified.is_empty());
    Ok(if fail {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("refshade-mutate: {e}");
            ExitCode::from(2)
        }
    }
}
