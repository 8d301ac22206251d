//! `refshade check`: the GPU parity harness over the whole catalogue.

use std::process::ExitCode;
use std::time::Instant;

use crate::device::{self, Gpu};
use crate::CliError;
use clap::Args;
use refshade::catalogue::{self, CATALOGUE};
use refshade::inputs::{plan_inputs, Plan};
use refshade::report::{cpu_report, ErrorReport, FunctionReport};
use serde_json::{json, Value};

/// The functions that also run through the fragment stage by default.
pub const FRAGMENT_DEFAULT: &[&str] = &["d_ggx", "fresnel_schlick", "uncharted2"];

#[derive(Args)]
pub struct CheckArgs {
    /// Input rows per function (grid, edge cases and seeded random; the hostile table comes on top).
    #[arg(long, default_value_t = 1_000_000)]
    count: usize,
    /// Seed of the random inputs (printed, so that a run can be repeated).
    #[arg(long, default_value_t = 0x5EED)]
    seed: u64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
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
}

pub fn run(args: &CheckArgs) -> Result<ExitCode, CliError> {
    let backends = match args
        .backend
        .as_deref()
        .map(|b| (b, device::parse_backend(b)))
    {
        None => None,
        Some((_, Some(b))) => Some(b),
        Some((name, None)) => {
            return Err(CliError::Usage(format!(
                "unknown backend '{name}'; expected one of vulkan, gl, metal, dx12"
            )))
        }
    };
    for name in &args.only {
        catalogue::find(name)?;
    }
    if args.count == 0 {
        return Err(CliError::Usage("--count must be at least 1".into()));
    }
    let device = match Gpu::new(backends) {
        Ok(g) => Some(g),
        Err(e) if args.require_gpu => return Err(CliError::NoAdapter(e.to_string())),
        Err(e) => {
            eprintln!("refshade: {e}; checking the CPU f32 evaluation alone");
            None
        }
    };
    let started = Instant::now();
    let mut reports = Vec::new();
    let mut errors = Vec::new();
    for entry in CATALOGUE
        .iter()
        .filter(|e| args.only.is_empty() || args.only.iter().any(|n| n == e.name))
    {
        let plan = Plan {
            count: args.count,
            seed: args.seed,
            fragment: args.fragment_all || FRAGMENT_DEFAULT.contains(&entry.name),
            ..Plan::default()
        };
        let report = match &device {
            Some(g) => g.check_entry(entry, &plan),
            None => {
                let (batch, _) = plan_inputs(entry.args, &plan);
                let (reference, cpu) = refshade::measure::evaluate(entry, &batch);
                Ok(cpu_report(entry, &batch, &reference, &cpu))
            }
        };
        match report {
            Ok(r) => reports.push(r),
            Err(e) => errors.push((entry.name, e.to_string())),
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    let pass = errors.is_empty() && reports.iter().all(|r| r.pass);
    if args.json {
        println!(
            "{}",
            to_json(device.as_ref(), args.seed, &reports, &errors, elapsed)
        );
    } else {
        print_table(device.as_ref(), args.seed, &reports, &errors, elapsed);
    }
    Ok(if pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn error_json(e: &ErrorReport) -> Value {
    json!({
        "count": e.count,
        "max_abs": e.max_abs,
        "max_rel": e.max_rel,
        "max_ulp": e.max_ulp,
        "bit_identical": e.bit_identical,
        "worst_input": e.worst_input,
        "failures": e.failures,
    })
}

fn to_json(
    device: Option<&Gpu>,
    seed: u64,
    reports: &[FunctionReport],
    errors: &[(&str, String)],
    elapsed: f64,
) -> Value {
    let adapter = device.map(|g| {
        let a = g.adapter();
        json!({"name": a.name, "backend": a.backend, "driver": a.driver})
    });
    let mut functions: Vec<Value> = reports
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "count": r.count,
                "tolerance": {"ulp": r.tolerance.ulp, "abs": r.tolerance.abs},
                "cpu_tolerance": catalogue::find(&r.name).ok().map(|e| json!({"ulp": e.tolerance.ulp, "abs": e.tolerance.abs})),
                "pass": r.pass,
                "gpu": r.gpu.as_ref().map(error_json),
                "literal": r.literal.as_ref().map(error_json),
                "fragment": r.fragment.as_ref().map(error_json),
                "cpu_f32": r.cpu_f32.as_ref().map(error_json),
                "hostile_nonfinite": r.hostile_nonfinite,
                "timing": {"build_s": r.timing.build_s, "run_s": r.timing.run_s},
            })
        })
        .collect();
    functions.extend(
        errors
            .iter()
            .map(|(name, e)| json!({"name": name, "pass": false, "error": e})),
    );
    json!({"adapter": adapter, "seed": seed, "seconds": elapsed, "functions": functions})
}

fn print_table(
    device: Option<&Gpu>,
    seed: u64,
    reports: &[FunctionReport],
    errors: &[(&str, String)],
    elapsed: f64,
) {
    match device {
        Some(g) => {
            let a = g.adapter();
            println!("adapter: {} ({}, {})", a.name, a.backend, a.driver);
        }
        None => println!("adapter: none (CPU f32 column only; `apt-get install mesa-vulkan-drivers` provides lavapipe)"),
    }
    println!("seed: {seed}");
    println!(
        "{:<30} {:>8} {:>10} {:>10} {:>10} {:>9} {:>10} {:>10} {:>5}",
        "function",
        "inputs",
        "gpu ulp",
        "gpu rel",
        "cpu ulp",
        "bit-same",
        "literal",
        "fragment",
        "pass"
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
        let same = r
            .gpu
            .as_ref()
            .and_then(|e| e.bit_identical)
            .map_or("-".to_string(), |b| format!("{:.1}%", 100.0 * b));
        println!(
            "{:<30} {:>8} {:>10} {:>10} {:>10} {:>9} {:>10} {:>10} {:>5}",
            r.name,
            r.count,
            ulp(&r.gpu),
            gpu_rel,
            ulp(&r.cpu_f32),
            same,
            ulp(&r.literal),
            ulp(&r.fragment),
            if r.pass { "yes" } else { "NO" }
        );
    }
    for (name, e) in errors {
        println!("{name:<30} error: {e}");
    }
    println!(
        "{} functions in {elapsed:.1} s",
        reports.len() + errors.len()
    );
}
