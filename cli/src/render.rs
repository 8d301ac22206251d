//! `refshade render`: a built-in scene shaded on the CPU and, with `--gpu` or `--compare`,
//! through wgpu with the library's own WGSL.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::device::{self, Gpu};
use clap::Args;
use refshade::choice::Choice;
use refshade::render::{self, Image, SCENES};
use refshade::shade::Scattering;
use serde_json::json;

use crate::CliError;

/// The bounds `--compare` holds the GPU image to: PSNR in dB and the largest 8-bit step.
pub const PSNR_BOUND_DB: f64 = 45.0;
/// See [`PSNR_BOUND_DB`].
pub const MAX_DIFF_BOUND: u8 = 3;
/// The gain of the `--compare` difference image: one 8-bit step shows as 32.
const DIFF_GAIN: f64 = 32.0;

#[derive(Args)]
pub struct RenderArgs {
    /// The scene: grid (metallic rows, roughness columns, a transparent sphere, coloured
    /// lights), textured (every map), furnace (white spheres, uniform light, no tone mapping)
    /// or extensions (a row per glTF material extension: clear coat, sheen, anisotropy,
    /// iridescence, transmission and volume, IOR and specular).
    #[arg(long, default_value = "grid")]
    scene: String,
    /// The environment: builtin, uniform:R,G,B, or an equirectangular .hdr / .exr file
    /// (default: the scene's own, builtin or uniform:0.5,0.5,0.5 for furnace).
    #[arg(long)]
    env: Option<String>,
    /// The most pixels an --env file may have (its file at most 16 bytes a pixel).
    #[arg(long, default_value_t = refshade::env::DEFAULT_MAX_PIXELS)]
    max_pixels: u64,
    /// Image width and height in pixels.
    #[arg(long, default_value_t = 512)]
    size: usize,
    /// Tone mapper: uncharted2, aces-narkowicz, aces-hill, reinhard, khr-pbr-neutral, agx,
    /// agx-punchy, none
    /// (default: the scene's, none for furnace).
    #[arg(long)]
    tonemap: Option<String>,
    /// Transfer of the authored colours: gamma (display gamma 2.2), srgb or linear.
    #[arg(long, default_value = "gamma")]
    transfer: String,
    /// Transfer of the output: gamma, srgb or linear.
    #[arg(long, default_value = "gamma")]
    output: String,
    /// Indirect light with single scattering only (the split sum of Karis 2013).
    #[arg(long)]
    single_scatter: bool,
    /// The normal maps' green convention: opengl (+Y up, as glTF) or directx.
    #[arg(long, default_value = "opengl")]
    green: String,
    /// The PNG to write (the GPU image with --gpu, the CPU image otherwise).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Render through wgpu instead of on the CPU.
    #[arg(long)]
    gpu: bool,
    /// Render on both, write the difference (|CPU − GPU| × 32 per 8-bit channel) to this
    /// PNG, and exit 1 unless PSNR ≥ 45 dB and no channel differs by more than 3.
    #[arg(long)]
    compare: Option<PathBuf>,
    /// Use only this backend: vulkan, gl, metal or dx12.
    #[arg(long)]
    backend: Option<String>,
    /// Print one JSON object: scene, size, timings, adapter, psnr_db, max_abs_8bit, mean.
    #[arg(long)]
    json: bool,
}

/// The variant named `word`, or the one-line message that lists the names.
pub fn choice<C: Choice>(word: &str, what: &str) -> Result<C, CliError> {
    C::from_name(word).ok_or_else(|| {
        CliError::Usage(format!(
            "unknown {what} '{word}'; expected one of {}",
            C::NAMES.join(", ")
        ))
    })
}

/// Writes `image` to `path` (checked by [`crate::bake::check_output`] before the render).
fn write_png(image: &Image, path: &Path) -> Result<(), CliError> {
    image::save_buffer(
        path,
        &image.to_rgb8(),
        image.width as u32,
        image.height as u32,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| CliError::Usage(format!("{}: {e}", path.display())))
}

pub fn run(args: &RenderArgs) -> Result<ExitCode, CliError> {
    let mut scene = render::builtin_scene(&args.scene).ok_or_else(|| {
        CliError::Usage(format!(
            "unknown scene '{}'; expected one of {}",
            args.scene,
            SCENES.join(", ")
        ))
    })?;
    if !(1..=render::MAX_SIZE).contains(&args.size) {
        return Err(CliError::Usage(format!(
            "--size must be in [1, {}], got {}",
            render::MAX_SIZE,
            args.size
        )));
    }
    // The output paths are checked before the work.
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", scene.name)));
    crate::bake::check_output(&out, &["png"])?;
    if let Some(diff) = &args.compare {
        crate::bake::check_output(diff, &["png"])?;
    }
    if let Some(t) = &args.tonemap {
        scene.options.tonemap = choice(t, "tone mapper")?;
    }
    scene.options.transfer = choice(&args.transfer, "transfer")?;
    scene.options.output = choice(&args.output, "output transfer")?;
    if args.single_scatter {
        scene.options.scattering = Scattering::Single;
    }
    scene.green = choice(&args.green, "green convention")?;
    if let Some(spec) = &args.env {
        scene.env = crate::bake::source(spec, args.max_pixels)?;
    }
    let backends = device::backends(args.backend.as_deref())?;
    let want_cpu = !args.gpu || args.compare.is_some();
    let want_gpu = args.gpu || args.compare.is_some();
    // The adapter first: without one there is nothing to prepare for.
    let device = if want_gpu {
        match Gpu::new(backends) {
            Ok(d) => Some(d),
            Err(e) => return Err(CliError::NoAdapter(e.to_string())),
        }
    } else {
        None
    };
    let start = Instant::now();
    let env = render::prepare_environment(&scene.env, &render::settings_for(&scene))?;
    let prepare_ms = start.elapsed().as_secs_f64() * 1e3;
    let (width, height) = (args.size, args.size);

    let mut cpu = None;
    if want_cpu {
        let start = Instant::now();
        let image = render::render_cpu::<f32>(&scene, &env, width, height)?;
        cpu = Some((image, start.elapsed().as_secs_f64() * 1e3));
    }
    let mut gpu_result = None;
    let mut adapter = serde_json::Value::Null;
    if let Some(device) = &device {
        let a = device.adapter();
        adapter = json!({"name": a.name, "backend": a.backend, "driver": a.driver});
        let (image, seconds) = device
            .render(&scene, &env, width, height)
            .map_err(|e| CliError::Gpu(e.to_string()))?;
        gpu_result = Some((image, seconds * 1e3));
    }
    let shown = gpu_result
        .as_ref()
        .filter(|_| args.gpu)
        .or(cpu.as_ref())
        .map(|(image, _)| image)
        .expect("one of the renders ran");
    write_png(shown, &out)?;
    let mut comparison = None;
    if let (Some(diff_path), Some((c, _)), Some((g, _))) = (&args.compare, &cpu, &gpu_result) {
        let cmp = render::compare(c, g);
        write_png(&render::difference_image(c, g, DIFF_GAIN), diff_path)?;
        comparison = Some(cmp);
    }
    let pass =
        comparison.is_none_or(|c| c.psnr_db >= PSNR_BOUND_DB && c.max_abs_8bit <= MAX_DIFF_BOUND);
    let mean = shown.mean();
    if args.json {
        println!(
            "{}",
            json!({
                "scene": scene.name,
                "size": args.size,
                "prepare_ms": prepare_ms,
                "cpu_ms": cpu.as_ref().map(|(_, ms)| *ms),
                "gpu_ms": gpu_result.as_ref().map(|(_, ms)| *ms),
                "adapter": adapter,
                "psnr_db": comparison.map(|c| c.psnr_db),
                "max_abs_8bit": comparison.map(|c| c.max_abs_8bit),
                "differing_channels": comparison.map(|c| c.differing),
                "pass": pass,
                "mean": mean,
                "out": out.display().to_string(),
            })
        );
    } else {
        println!(
            "{}: {} x {} -> {}",
            scene.name,
            width,
            height,
            out.display()
        );
        println!("  environment prepared in {prepare_ms:.0} ms");
        if let Some((_, ms)) = &cpu {
            println!("  CPU (f32, all cores): {ms:.1} ms");
        }
        if let Some((_, ms)) = &gpu_result {
            println!(
                "  GPU ({}): {ms:.1} ms",
                adapter["name"].as_str().unwrap_or("?")
            );
        }
        if let Some(c) = comparison {
            println!(
                "  CPU vs GPU: PSNR {:.2} dB, max 8-bit difference {}, {} channels differ ({})",
                c.psnr_db,
                c.max_abs_8bit,
                c.differing,
                if pass { "pass" } else { "FAIL" }
            );
        }
        println!("  mean RGB {:.4} {:.4} {:.4}", mean[0], mean[1], mean[2]);
    }
    Ok(if pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
