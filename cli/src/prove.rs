//! `refshade prove --brdf CALL [--shader FILE]`: the furnace, reciprocity and values checks of
//! a BRDF: a catalogue function in f64 on the CPU, or the user's WGSL function on a GPU.

use std::process::ExitCode;

use refshade::testing::{
    catalogue_brdf, Check, Furnace, FurnaceReport, Reciprocity, ReciprocityReport, ValuesReport,
    DEFAULT_ENERGY_TOLERANCE, DEFAULT_LOBE_WIDTH, DEFAULT_RECIPROCITY_TOLERANCE,
    GPU_RECIPROCITY_TOLERANCE,
};
use serde_json::json;

use crate::CliError;

#[derive(clap::Args)]
pub struct ProveArgs {
    /// The BRDF as a call over the shading geometry: `name(arg, ...)`, each argument one of
    /// n_dot_v, n_dot_l, n_dot_h, v_dot_h, l_dot_h, n, v, l, h (local frame, n = +Z), a
    /// number, or vec3(x, y, z).
    #[arg(long, value_name = "CALL")]
    pub brdf: String,
    /// Your WGSL file that defines the function, run on a GPU; without it the call names a
    /// catalogue function, proven in f64 on the CPU.
    #[arg(long, value_name = "FILE")]
    pub shader: Option<std::path::PathBuf>,
    /// The narrowest lobe the furnace resolves, as GGX α (default 0.045², the shading floor).
    #[arg(long, value_name = "ALPHA")]
    pub width: Option<f64>,
    /// The albedo may exceed 1 by this much (default 1e-4).
    #[arg(long, value_name = "T")]
    pub energy_tolerance: Option<f64>,
    /// The bound on |f(v, l) − f(l, v)| over the larger (default 1e-9 on the CPU, 1e-5 on a
    /// GPU).
    #[arg(long, value_name = "T")]
    pub reciprocity_tolerance: Option<f64>,
    /// Reciprocity pairs have n·v and n·l at least this (default 0: grazing ones included).
    #[arg(long, value_name = "C")]
    pub min_cosine: Option<f64>,
    /// The wgpu backend for --shader: vulkan, gl, metal or dx12.
    #[arg(long)]
    pub backend: Option<String>,
    /// Print the reports as JSON.
    #[arg(long)]
    pub json: bool,
}

fn number(flag: &str, value: Option<f64>, default: f64, lo: f64, hi: f64) -> Result<f64, CliError> {
    let x = value.unwrap_or(default);
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(CliError::Usage(format!(
            "--{flag}: expected a number in [{lo}, {hi}], got {x}"
        )))
    }
}

/// The three reports and where they were measured.
struct Proven {
    device: String,
    call: String,
    furnace: FurnaceReport,
    reciprocity: ReciprocityReport,
    values: ValuesReport,
}

pub fn run(args: &ProveArgs) -> Result<ExitCode, CliError> {
    let width = number("width", args.width, DEFAULT_LOBE_WIDTH, 1e-6, 1.0)?;
    let energy = number(
        "energy-tolerance",
        args.energy_tolerance,
        DEFAULT_ENERGY_TOLERANCE,
        0.0,
        1.0,
    )?;
    let min_cosine = number("min-cosine", args.min_cosine, 0.0, 0.0, 0.999)?;
    let furnace = Furnace::new().width(width).tolerance(energy);
    // An f64 BRDF differs from its swapped call by rounding only; an f32 shader by more.
    let default_asymmetry = if args.shader.is_some() {
        GPU_RECIPROCITY_TOLERANCE
    } else {
        DEFAULT_RECIPROCITY_TOLERANCE
    };
    let reciprocity = Reciprocity::new()
        .tolerance(number(
            "reciprocity-tolerance",
            args.reciprocity_tolerance,
            default_asymmetry,
            0.0,
            1.0,
        )?)
        .min_cosine(min_cosine);
    let proven = match &args.shader {
        None => {
            let brdf =
                catalogue_brdf(&args.brdf).map_err(|e| CliError::Usage(format!("--brdf: {e}")))?;
            Proven {
                device: "CPU (f64)".into(),
                call: args.brdf.trim().to_string(),
                furnace: furnace.check(&brdf),
                reciprocity: reciprocity.check(&brdf),
                values: refshade::testing::values(&brdf),
            }
        }
        Some(path) => on_gpu(args, path, furnace, reciprocity)?,
    };
    let pass = proven.furnace.pass() && proven.reciprocity.pass() && proven.values.pass();
    if args.json {
        let worst =
            |g: Option<String>| g.map_or(serde_json::Value::Null, serde_json::Value::String);
        let r = &proven.reciprocity;
        let v = &proven.values;
        println!(
            "{}",
            json!({
                "call": proven.call,
                "device": proven.device,
                "pass": pass,
                "furnace": furnace_json(&proven.furnace),
                "reciprocity": {
                    "pass": r.pass(), "max_asymmetry": finite(r.max_asymmetry), "count": r.count,
                    "tolerance": r.tolerance, "worst": worst(r.worst.as_ref().map(|w| w.0.to_string())),
                },
                "values": {
                    "pass": v.pass(), "count": v.count, "nonfinite": v.nonfinite, "negative": v.negative,
                    "worst": worst(v.worst.as_ref().map(|w| format!("{}: {}", w.0, w.1))),
                },
            })
        );
    } else {
        println!("{} on {}", proven.call, proven.device);
        println!("  {}", proven.furnace);
        println!("  {}", proven.reciprocity);
        println!("  {}", proven.values);
    }
    Ok(if pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The furnace's report, each view's albedo as [n·v, r, g, b].
fn furnace_json(f: &FurnaceReport) -> serde_json::Value {
    let albedo: Vec<serde_json::Value> = f
        .albedo
        .iter()
        .map(|(c, a)| json!([c, finite(a.x), finite(a.y), finite(a.z)]))
        .collect();
    json!({
        "pass": f.pass(), "max_albedo": finite(f.max_albedo), "worst_n_dot_v": f.worst_n_dot_v,
        "tolerance": f.tolerance, "quadrature_error": f.quadrature_error, "nonfinite": f.nonfinite,
        "albedo": albedo,
    })
}

/// A JSON number, or null for NaN and infinities.
fn finite(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

#[cfg(not(feature = "gpu"))]
fn on_gpu(
    _: &ProveArgs,
    _: &std::path::Path,
    _: Furnace,
    _: Reciprocity,
) -> Result<Proven, CliError> {
    Err(CliError::NoAdapter(
        "--shader needs a GPU: this refshade was built without its `gpu` feature".into(),
    ))
}

#[cfg(feature = "gpu")]
fn on_gpu(
    args: &ProveArgs,
    path: &std::path::Path,
    furnace: Furnace,
    reciprocity: Reciprocity,
) -> Result<Proven, CliError> {
    use refshade::gpu::Gpu;
    use refshade::testing::gpu::{Prove, WgslBrdf};

    let backends = crate::device::backends(args.backend.as_deref())?;
    let source = crate::shader::read_shader(path)?;
    let brdf = WgslBrdf::new(&source, &args.brdf)
        .map_err(|e| CliError::Usage(format!("{}: {e}", path.display())))?;
    let gpu = Gpu::new(backends).map_err(|e| CliError::NoAdapter(e.to_string()))?;
    let report = gpu
        .prove(
            &brdf,
            &Prove {
                furnace,
                reciprocity,
            },
        )
        .map_err(|e| CliError::Gpu(e.to_string()))?;
    let adapter = gpu.adapter();
    Ok(Proven {
        device: format!("{} ({})", adapter.name, adapter.backend),
        call: report.call,
        furnace: report.furnace,
        reciprocity: report.reciprocity,
        values: report.values,
    })
}
