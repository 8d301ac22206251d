//! `refshade lut` (and the environment bakers): offline bakes written to files.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use refshade::env::PrefilterMethod;
use refshade::ibl::DfgModel;
use refshade::lut::{DfgLut, LutMethod, SheenLut, LUT_DEFAULT_SAMPLES};

use crate::CliError;

#[derive(Args)]
pub struct LutArgs {
    /// The geometry model: schlick-ggx or height-correlated.
    #[arg(long, default_value = "schlick-ggx", conflicts_with = "audit")]
    model: String,
    /// Bake the KHR_materials_sheen lobe's directional albedo E(n·v, sheen roughness)
    /// instead (one channel in the same layout, by quadrature; with --gpu by Monte Carlo,
    /// --samples per texel, default 4096); .csv, .exr or .ktx2, since it passes 1 at low
    /// sheen roughness.
    #[arg(long, conflicts_with_all = ["audit", "model", "method"])]
    sheen: bool,
    /// Texels per side.
    #[arg(long, default_value_t = 128, conflicts_with = "audit")]
    size: usize,
    /// How to bake: quadrature (deterministic, within 1e-7 of the integral) or monte-carlo
    /// (--samples per texel, for comparison).
    #[arg(long, default_value = "quadrature", conflicts_with = "audit")]
    method: String,
    /// Samples per texel of --method monte-carlo (default 32768).
    #[arg(long, conflicts_with = "audit")]
    samples: Option<u32>,
    /// Bake on a GPU with the library's WGSL `dfg` (Monte Carlo; --samples per texel).
    #[arg(long, conflicts_with = "audit")]
    gpu: bool,
    /// Write a .ktx2 output as R16G16_SFLOAT instead of R32G32_SFLOAT.
    #[arg(long, conflicts_with = "audit")]
    half: bool,
    /// The output file; its extension picks the format: .csv, .exr, .png or .ktx2.
    #[arg(long, required_unless_present = "audit", conflicts_with = "audit")]
    out: Option<PathBuf>,
    /// Audit a third-party LUT instead of baking one: find its layout, fit its model and
    /// measure its error against the converged integral. FILE: .png (8 or 16 bit), .exr,
    /// .hdr, .ktx2, or raw little-endian f16/f32 with --dims and --channels.
    #[arg(long, value_name = "FILE")]
    audit: Option<PathBuf>,
    /// The dimensions of a raw --audit file, WIDTHxHEIGHT.
    #[arg(long, requires = "audit")]
    dims: Option<String>,
    /// The channels per texel of a raw --audit file.
    #[arg(long, requires = "audit")]
    channels: Option<usize>,
    /// Print the audit as one JSON object.
    #[arg(long, requires = "audit")]
    json: bool,
    /// Write the audit's per-texel error as a grey PNG (black 1e-8, white 1e-1, log scale).
    #[arg(long, requires = "audit", value_name = "PNG")]
    error_map: Option<PathBuf>,
}

/// Checks an output folder before the work: an existing folder, or a new one whose parent
/// exists (only the folder itself is made, never a chain of them).
fn check_output_dir(dir: &Path) -> Result<(), CliError> {
    let shown = dir.display().to_string();
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::Usage(format!("--out {shown} is not a folder")));
    }
    let parent = dir.parent().filter(|d| !d.as_os_str().is_empty());
    if !dir.exists() && parent.is_some_and(|p| !p.is_dir()) {
        return Err(CliError::Usage(format!(
            "cannot create {shown}: its parent folder does not exist"
        )));
    }
    Ok(())
}

/// Checks an output path before the work: its extension one of `extensions` and its
/// directory there.
pub fn check_output(path: &Path, extensions: &[&str]) -> Result<(), CliError> {
    let ext = extension(path);
    if !extensions.contains(&ext.as_str()) {
        let list: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
        let words = match list.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => list.join(""),
        };
        return Err(CliError::Usage(format!(
            "{}: expected a {words} file",
            path.display().to_string().escape_debug()
        )));
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if dir.is_some_and(|d| !d.is_dir()) {
        return Err(CliError::Usage(format!(
            "cannot write {}: its directory does not exist",
            path.display().to_string().escape_debug()
        )));
    }
    Ok(())
}

/// A progress line on a terminal's standard error, nothing otherwise.
pub fn progress(total: usize, what: &'static str) -> impl Fn(usize) + Sync {
    let tty = std::io::stderr().is_terminal();
    move |done: usize| {
        if tty {
            eprint!("\r{what}: {done}/{total}");
            if done == total {
                eprintln!();
            }
        }
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

pub fn lut(args: &LutArgs) -> Result<ExitCode, CliError> {
    if let Some(file) = &args.audit {
        return crate::audit::run(&crate::audit::AuditRequest {
            file,
            dims: args.dims.as_deref(),
            channels: args.channels,
            json: args.json,
            error_map: args.error_map.as_ref(),
        });
    }
    let out = args
        .out
        .as_ref()
        .expect("clap requires --out without --audit");
    if args.sheen {
        return sheen_lut(args, out);
    }
    let model: DfgModel = crate::render::choice(&args.model, "model")?;
    check_output(out, &["csv", "exr", "png", "ktx2"])?;
    let format = extension(out);
    if args.half && format != "ktx2" {
        return Err(CliError::Usage("--half is for a .ktx2 output".into()));
    }
    let method = match (args.method.as_str(), args.samples) {
        ("quadrature", _) if args.gpu => {
            return Err(CliError::Usage(
                "--gpu bakes by Monte Carlo: add --method monte-carlo".into(),
            ))
        }
        ("quadrature", None) => LutMethod::Quadrature,
        ("quadrature", Some(_)) => {
            return Err(CliError::Usage(
                "--samples is for --method monte-carlo; quadrature takes none".into(),
            ))
        }
        ("monte-carlo", samples) => LutMethod::MonteCarlo {
            samples: samples.unwrap_or(LUT_DEFAULT_SAMPLES),
        },
        (other, _) => {
            return Err(CliError::Usage(format!(
                "unknown --method '{other}'; expected quadrature or monte-carlo"
            )))
        }
    };
    let lut = match method {
        LutMethod::MonteCarlo { samples } if args.gpu => {
            let gpu = gpu_for_bake(args.size, samples)?;
            gpu.bake_lut(model, args.size, samples)
                .map_err(|e| CliError::Gpu(e.to_string()))?
        }
        _ => DfgLut::bake_with(model, args.size, method, &progress(args.size, "lut rows"))?,
    };
    let n = lut.size as u32;
    let written = match format.as_str() {
        "csv" => std::fs::write(out, lut.to_csv()).map_err(|e| e.to_string()),
        "ktx2" => std::fs::write(out, refshade::lut::file::lut_to_ktx2(&lut, args.half))
            .map_err(|e| e.to_string()),
        "exr" => {
            use exr::prelude::{Image, SpecificChannels, Vec2, WritableImage};
            let channels = SpecificChannels::build()
                .with_channel("R")
                .with_channel("G")
                .with_pixel_fn(|p: Vec2<usize>| {
                    let [s, b] = lut.get(p.0, p.1);
                    (s as f32, b as f32)
                });
            Image::from_channels((lut.size, lut.size), channels)
                .write()
                .to_file(out)
                .map_err(|e| e.to_string())
        }
        _ => {
            let image = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_fn(n, n, |i, j| {
                let [s, b] = lut.get(i as usize, j as usize);
                let q = |x: f64| (x.clamp(0.0, 1.0) * 65535.0).round() as u16;
                image::Rgb([q(s), q(b), 0])
            });
            image.save(out).map_err(|e| e.to_string())
        }
    };
    written.map_err(|e| CliError::Usage(format!("cannot write {}: {e}", out.display())))?;
    Ok(ExitCode::SUCCESS)
}

/// The adapter for a GPU bake of a `size`² table at `samples` per texel, the request
/// checked first, before an adapter is looked for.
fn gpu_for_bake(size: usize, samples: u32) -> Result<crate::device::Gpu, CliError> {
    if size == 0 || size > refshade::lut::LUT_MAX_SIZE {
        return Err(refshade::lut::LutError::Size(size).into());
    }
    if samples == 0 || samples > refshade::ibl::MAX_SAMPLES {
        return Err(refshade::lut::LutError::Samples(samples).into());
    }
    crate::device::Gpu::new(None).map_err(|e| CliError::NoAdapter(e.to_string()))
}

/// Light directions per texel of `refshade lut --sheen --gpu` by default: within 3e-6 of the
/// quadrature at 65,536, 3e-3 at 1,024 (tests/references.rs).
const SHEEN_GPU_SAMPLES: u32 = 4096;

/// `refshade lut --sheen`: the sheen albedo table to a float file.
fn sheen_lut(args: &LutArgs, out: &Path) -> Result<ExitCode, CliError> {
    check_output(out, &["csv", "exr", "ktx2"])?;
    let format = extension(out);
    if args.half && format != "ktx2" {
        return Err(CliError::Usage("--half is for a .ktx2 output".into()));
    }
    let lut = if args.gpu {
        let samples = args.samples.unwrap_or(SHEEN_GPU_SAMPLES);
        let gpu = gpu_for_bake(args.size, samples)?;
        gpu.bake_sheen_lut(args.size, samples)
            .map_err(|e| CliError::Gpu(e.to_string()))?
    } else if args.samples.is_some() {
        return Err(CliError::Usage(
            "--samples is for --sheen --gpu; the CPU bakes by quadrature".into(),
        ));
    } else {
        SheenLut::bake(args.size, &progress(args.size, "sheen rows"))?
    };
    let written = match format.as_str() {
        "csv" => std::fs::write(out, lut.to_csv()).map_err(|e| e.to_string()),
        "ktx2" => std::fs::write(out, refshade::lut::file::sheen_to_ktx2(&lut, args.half))
            .map_err(|e| e.to_string()),
        _ => {
            use exr::prelude::{Image, SpecificChannels, Vec2, WritableImage};
            let channels = SpecificChannels::build()
                .with_channel("R")
                .with_pixel_fn(|p: Vec2<usize>| (lut.get(p.0, p.1) as f32,));
            Image::from_channels((lut.size, lut.size), channels)
                .write()
                .to_file(out)
                .map_err(|e| e.to_string())
        }
    };
    written.map_err(|e| CliError::Usage(format!("cannot write {}: {e}", out.display())))?;
    Ok(ExitCode::SUCCESS)
}

#[derive(Args)]
pub struct PrefilterArgs {
    /// The environment: an equirectangular .hdr or .exr file, builtin, or uniform:R,G,B.
    #[arg(long, default_value = "builtin")]
    env: String,
    /// The most pixels an --env file may have (its file at most 16 bytes a pixel).
    #[arg(long, default_value_t = refshade::env::DEFAULT_MAX_PIXELS)]
    max_pixels: u64,
    /// Texels per side of level 0's faces; each level halves it.
    #[arg(long, default_value_t = 256)]
    size: usize,
    /// Levels: the mirror level and levels - 1 blurred ones.
    #[arg(long, default_value_t = 6)]
    levels: usize,
    /// How to convolve: convolution (direct, over the source's mips; keeps every level's
    /// mean) or importance-sampled (Karis's estimator, --samples per texel, for comparison).
    #[arg(long, default_value = "convolution")]
    method: String,
    /// GGX samples per texel of --method importance-sampled (default 256).
    #[arg(long)]
    samples: Option<u32>,
    /// Convolve on a GPU with the library's WGSL (shaders/prefilter.wgsl; --method
    /// convolution).
    #[arg(long)]
    gpu: bool,
    /// Directory for level_<l>.exr and sh9.json.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the levels' statistics, the SH coefficients and diffuse_up as one JSON object.
    #[arg(long)]
    json: bool,
}

/// The environment of `--env SPEC`, a file decoded within `max_pixels`.
pub fn source(spec: &str, max_pixels: u64) -> Result<refshade::env::Source, CliError> {
    match refshade::env::Source::parse(spec) {
        Some(parsed) => Ok(parsed?),
        None => Ok(refshade::env::load_with(Path::new(spec), max_pixels)
            .map(refshade::env::Source::Image)?),
    }
}

fn write_cube(cube: &refshade::env::Cube, path: &Path) -> Result<(), CliError> {
    let n = cube.size as u32;
    let image = image::Rgb32FImage::from_fn(n, 6 * n, |x, y| {
        image::Rgb(cube.faces[(y / n) as usize][((y % n) * n + x) as usize])
    });
    image
        .save(path)
        .map_err(|e| CliError::Usage(format!("cannot write {}: {e}", path.display())))
}

pub fn prefilter(args: &PrefilterArgs) -> Result<ExitCode, CliError> {
    if args.size == 0 || args.size > refshade::limits::PREFILTER_MAX_SIZE {
        return Err(CliError::Usage(format!(
            "--size must be in [1, {}], got {}",
            refshade::limits::PREFILTER_MAX_SIZE,
            args.size
        )));
    }
    let method = match (args.method.as_str(), args.samples) {
        ("convolution", None) => PrefilterMethod::Convolution,
        ("convolution", Some(_)) => {
            return Err(CliError::Usage(
                "--samples is for --method importance-sampled; convolution takes none".into(),
            ))
        }
        ("importance-sampled", samples) => PrefilterMethod::ImportanceSampled {
            samples: samples.unwrap_or(refshade::env::PREFILTER_DEFAULT_SAMPLES),
        },
        (other, _) => {
            return Err(CliError::Usage(format!(
                "unknown --method '{other}'; expected convolution or importance-sampled"
            )))
        }
    };
    if args.gpu && method != PrefilterMethod::Convolution {
        return Err(CliError::Usage(
            "--gpu convolves: drop --method importance-sampled".into(),
        ));
    }
    // The request is checked before the environment is loaded and resampled.
    refshade::env::check_prefilter(args.size, args.levels, method)?;
    let gpu = args
        .gpu
        .then(|| crate::device::Gpu::new(None).map_err(|e| CliError::NoAdapter(e.to_string())))
        .transpose()?;
    if let Some(dir) = &args.out {
        check_output_dir(dir)?;
    }
    let env = source(&args.env, args.max_pixels)?;
    let source_mean = match &env {
        refshade::env::Source::Image(image) => Some(image.stats().2),
        refshade::env::Source::Uniform(c) => Some(c.map(f64::from)),
        refshade::env::Source::Builtin => None,
    };
    let cube = env.to_cube(args.size);
    let total = refshade::env::prefilter_texels(args.size, args.levels);
    let levels = match &gpu {
        Some(gpu) => gpu
            .prefilter(cube, args.levels, &progress(total, "prefiltered texels"))
            .map_err(|e| CliError::Gpu(e.to_string()))?,
        None => refshade::env::prefilter_owned(
            cube,
            args.levels,
            method,
            &progress(total, "prefiltered texels"),
        )?,
    };
    let sh = refshade::env::project_sh9(&levels[0]);
    let up =
        refshade::env::sh9_irradiance_at(&sh, glam::DVec3::Y).map(|e| e / std::f64::consts::PI);
    if let Some(dir) = &args.out {
        // Only the folder itself is made (its parent was checked before the work).
        if !dir.is_dir() {
            std::fs::create_dir(dir)
                .map_err(|e| CliError::Usage(format!("cannot create {}: {e}", dir.display())))?;
        }
        for (l, level) in levels.iter().enumerate() {
            write_cube(level, &dir.join(format!("level_{l}.exr")))?;
        }
        let sh_json = serde_json::json!({"order": "L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22", "sh9": sh});
        std::fs::write(dir.join("sh9.json"), sh_json.to_string()).map_err(|e| {
            CliError::Usage(format!(
                "cannot write {}: {e}",
                dir.join("sh9.json").display()
            ))
        })?;
    }
    let stats: Vec<serde_json::Value> = levels
        .iter()
        .enumerate()
        .map(|(l, level)| {
            let (min, max, mean) = level.stats();
            serde_json::json!({
                "level": l,
                "roughness": refshade::env::level_roughness(l, args.levels),
                "size": level.size,
                "min": min,
                "max": max,
                "mean": mean,
            })
        })
        .collect();
    if args.json {
        println!(
            "{}",
            serde_json::json!({"source_mean": source_mean, "levels": stats, "sh9": sh, "diffuse_up": up})
        );
    } else {
        for s in &stats {
            println!(
                "level {} roughness {:.3} size {}: mean {}",
                s["level"],
                s["roughness"].as_f64().unwrap_or(0.0),
                s["size"],
                s["mean"]
            );
        }
        println!("diffuse_up {up:?}");
    }
    Ok(ExitCode::SUCCESS)
}
