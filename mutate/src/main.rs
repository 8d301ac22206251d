//! `refshade-mutate`: how much the GPU check catches. Seeded mutants of `shaders/*.wgsl`
//! (see `mutants`), each composed into the library at run time and run through the check of
//! every catalogue function of the measured modules that reaches the mutated code (a brdf
//! mutant through the ibl terms that call it too); a mutant is killed when a verdict
//! fails, invalid when naga rejects it, and otherwise survives. A survivor whose results are
//! bit-identical to the original's on every generated input, and that `mutate/classified.txt`
//! names with a reason, is equivalent; the score is killed / (valid − equivalent).
//!
//! `cargo run --release -p refshade-mutate -- [--modules brdf,tonemap,color,ibl]
//! [--count 100000] [--seed N] [--sample N] [--classified FILE]`; with `--sample`, exit status
//! 1 when a sampled mutant survives unclassified.

use std::collections::BTreeMap;
use std::process::ExitCode;

use refshade::catalogue::{Entry, Tolerance, CATALOGUE};
use refshade::gpu::{Custom, Gpu, HostilePolicy, Plan, Signature};
use refshade::inputs::{plan_inputs, SplitMix64};
use refshade::measure::ulp_f32;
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
        count: 100_000,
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

/// Every result of `entry` over the plan's inputs, by the compute path, as bits (a NaN as
/// `u32::MAX`), with how many of them are the domain's and the edges' (the hostile table's
/// follow).
fn outputs(gpu: &Gpu, library: &str, entry: &Entry, plan: &Plan) -> Option<(Vec<u32>, usize)> {
    let planned = plan_inputs(entry.args, plan);
    let sig = Signature::of(entry);
    let mut bits = Vec::new();
    let mut in_domain = 0;
    for batch in [&planned.domain, &planned.edges, &planned.hostile] {
        in_domain = bits.len();
        let (values, _) = gpu.run_compute(library, &sig, batch).ok()?;
        // NaNs compare equal whatever their payload.
        bits.extend(
            values
                .iter()
                .map(|v| if v.is_nan() { u32::MAX } else { v.to_bits() }),
        );
    }
    Some((bits, in_domain))
}

/// How far a mutant moved one result from the original's, as a share of the original's
/// bound max(ulp · ULP, abs, the smallest normal f32); infinite where one of them is a NaN.
fn share_of_bound(original: u32, mutated: u32, tolerance: Tolerance) -> f64 {
    if original == mutated {
        return 0.0;
    }
    if original == u32::MAX || mutated == u32::MAX {
        return f64::INFINITY;
    }
    let (o, m) = (
        f64::from(f32::from_bits(original)),
        f64::from(f32::from_bits(mutated)),
    );
    let bound = (tolerance.ulp * ulp_f32(o))
        .max(tolerance.abs)
        .max(f64::from(f32::MIN_POSITIVE));
    (m - o).abs() / bound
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
        g.map_or(0.0, |g| g.bias),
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
    let mut originals: BTreeMap<&str, Option<(Vec<u32>, usize)>> = BTreeMap::new();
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
                    Ok(_) => {}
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
                // The largest move of any result, in f32 steps, and the entry it is in.
                // The largest move of a domain or edge result as a share of its bound, the
                // entry it is in, and whether any hostile result moved.
                let mut shift: (f64, &str) = (0.0, "");
                let mut hostile_moved = false;
                let mut identical = true;
                for (e, library, composed) in &checks {
                    let original = originals
                        .entry(e.name)
                        .or_insert_with(|| outputs(&gpu, composed, e, &plan))
                        .clone();
                    let mutated = outputs(&gpu, library, e, &plan);
                    let (Some((a, split)), Some((b, _))) = (original, mutated) else {
                        identical = false;
                        continue;
                    };
                    identical &= a == b;
                    hostile_moved |= a[split..] != b[split..];
                    let most = a[..split]
                        .iter()
                        .zip(&b[..split])
                        .map(|(x, y)| share_of_bound(*x, *y, e.gpu_bound()))
                        .fold(0.0, f64::max);
                    if most > shift.0 {
                        shift = (most, e.name);
                    }
                }
                match (classes.get(&mutant.id).map(|c| c.0.as_str()), identical) {
                    (Some("equivalent"), true) => Outcome::Equivalent,
                    (Some("equivalent"), false) => {
                        misclassified.push(mutant.id.clone());
                        Outcome::Survived
                    }
                    (Some(_), _) => Outcome::Classified,
                    (None, identical) => {
                        unclassified.push(format!(
                            "{}\t{}\t{} -> {}\t{}",
                            mutant.id,
                            if identical {
                                "bit-identical"
                            } else {
                                "differs"
                            },
                            &module.source()[mutant.range.clone()].replace('\n', " "),
                            mutant.text.replace('\n', " "),
                            if identical {
                                String::new()
                            } else {
                                format!(
                                    "moves {} results by at most {:.0}% of the bound{}",
                                    shift.1,
                                    100.0 * shift.0,
                                    if hostile_moved {
                                        "; hostile results move"
                                    } else {
                                        ""
                                    }
                                )
                            }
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

#[cfg(test)]
mod tests {
    use super::{classified, mutants, share_of_bound};
    use refshade::catalogue::Tolerance;
    use refshade::wgsl::Module;

    /// Survivors are named by line and column: a line added above one moves its mutant, and
    /// the entry would name a place where no mutant is (or another one).
    #[test]
    fn every_classified_survivor_names_a_mutant_of_the_current_shaders() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/classified.txt");
        let ids: std::collections::BTreeSet<String> = Module::ALL
            .iter()
            .flat_map(|m| mutants(m.name(), m.source()))
            .map(|m| m.id)
            .collect();
        let stale: Vec<String> = classified(path)
            .unwrap()
            .into_keys()
            .filter(|id| !ids.contains(id))
            .collect();
        assert!(
            stale.is_empty(),
            "classified.txt names no mutant at {stale:?}"
        );
    }

    #[test]
    fn a_move_is_a_share_of_the_original_bound() {
        let one = 1.0f32.to_bits();
        let tol = Tolerance::ulp(4.0);
        assert_eq!(share_of_bound(one, one, tol), 0.0);
        assert_eq!(share_of_bound(one, one + 2, tol), 0.5);
        // Near zero the absolute bound is the one that counts.
        let tiny = Tolerance::new(4.0, 1e-6);
        assert_eq!(
            share_of_bound(0.0f32.to_bits(), 1e-6f32.to_bits(), tiny),
            1e-6f32 as f64 / 1e-6
        );
        assert!(share_of_bound(u32::MAX, one, tol).is_infinite());
    }
}
