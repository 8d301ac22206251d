//! `refshade lut` (and the environment bakers): offline bakes written to files.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::Args;
use refshade::ibl::DfgModel;
use refshade::lut::{DfgLut, LUT_DEFAULT_SAMPLES};

use crate::Usage;

#[derive(Args)]
pub struct LutArgs {
    /// The geometry model: schlick-ggx or height-correlated.
    #[arg(long, default_value = "schlick-ggx")]
    model: String,
    /// Texels per side.
    #[arg(long, default_value_t = 128)]
    size: usize,
    /// Samples per texel.
    #[arg(long, default_value_t = LUT_DEFAULT_SAMPLES)]
    samples: u32,
    /// The output file; its extension picks the format: .csv, .exr or .png.
    #[arg(long)]
    out: PathBuf,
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

pub fn lut(args: &LutArgs) -> Result<(), Usage> {
    let model = DfgModel::ALL
        .into_iter()
        .find(|m| m.name() == args.model)
        .ok_or_else(|| {
            Usage(format!(
                "unknown model '{}'; expected schlick-ggx or height-correlated",
                args.model
            ))
        })?;
    let format = extension(&args.out);
    if !["csv", "exr", "png"].contains(&format.as_str()) {
        return Err(Usage(format!(
            "unknown output format '{}'; expected a .csv, .exr or .png file",
            args.out.display()
        )));
    }
    let lut = DfgLut::bake(
        model,
        args.size,
        args.samples,
        &progress(args.size, "lut rows"),
    )
    .map_err(|e| Usage(e.to_string()))?;
    let n = lut.size as u32;
    let written = match format.as_str() {
        "csv" => std::fs::write(&args.out, lut.to_csv()).map_err(|e| e.to_string()),
        "exr" => {
            let image = image::Rgb32FImage::from_fn(n, n, |i, j| {
                let [s, b] = lut.get(i as usize, j as usize);
                image::Rgb([s as f32, b as f32, 0.0])
            });
            image.save(&args.out).map_err(|e| e.to_string())
        }
        _ => {
            let image = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_fn(n, n, |i, j| {
                let [s, b] = lut.get(i as usize, j as usize);
                let q = |x: f64| (x.clamp(0.0, 1.0) * 65535.0).round() as u16;
                image::Rgb([q(s), q(b), 0])
            });
            image.save(&args.out).map_err(|e| e.to_string())
        }
    };
    written.map_err(|e| Usage(format!("cannot write {}: {e}", args.out.display())))
}
