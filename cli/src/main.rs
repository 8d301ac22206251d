//! `refshade`: evaluate and list the shading catalogue.
//!
//! Bad input exits with status 2 and a one-line message on standard error; nothing panics.

use std::process::ExitCode;

mod audit;
mod bake;
mod check;
mod device;
mod error;
mod export;
mod foreign;
mod prove;
mod render;
mod shader;
mod vectors;
mod words;

use error::CliError;

use clap::{Parser, Subcommand};
use refshade::catalogue::{self, Entry, Precision};

#[derive(Parser)]
#[command(
    name = "refshade",
    version,
    about = "Physically based shading math, evaluated and checked"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate one catalogue function: `refshade eval NAME ARG... [--f64] [--OPTION VALUE]`.
    ///
    /// A vec3 argument is written x,y,z. Results print with 9 significant digits (f32) or 17
    /// (`--f64`, the reference), enough to round-trip. `dfg` also takes `--model
    /// schlick-ggx|height-correlated` and `--samples N`.
    Eval {
        /// The function's name, then its arguments and options.
        #[arg(num_args = 0.., allow_hyphen_values = true, trailing_var_arg = true, value_name = "NAME ARG")]
        words: Vec<String>,
    },
    /// Run every catalogue function's WGSL twin on a GPU adapter and measure it, and the CPU
    /// f32 evaluation, against the f64 reference; or, with `--shader FILE --against TERM`,
    /// your own WGSL or GLSL function against the catalogue's TERM.
    ///
    /// Exit status 0 when every verdict that counts passes, 1 when any fails, 2 for bad
    /// options or shaders, 3 when a GPU is needed (`--require-gpu`, `--shader`) and no
    /// adapter exists.
    Check(check::CheckArgs),
    /// Bake the split-sum DFG LUT (docs/SPEC.md's layout) to FILE: .csv, .exr (32-bit float
    /// channels R = scale, G = bias), .png (16-bit RGB: R scale, G bias, B 0) or .ktx2
    /// (R32G32_SFLOAT, or R16G16_SFLOAT with --half); or audit a third-party LUT (--audit).
    Lut(bake::LutArgs),
    /// Prefilter an HDR environment into GGX roughness levels and project its irradiance onto
    /// nine SH coefficients; write one OpenEXR cube per level (the six faces +X, -X, +Y, -Y,
    /// +Z, -Z stacked top to bottom) and sh9.json to --out.
    Prefilter(bake::PrefilterArgs),
    /// Render a built-in scene to PNG on the CPU, or with --gpu through wgpu and the
    /// library's WGSL; --compare renders both and measures the difference.
    ///
    /// Exit status 0, or 1 when --compare finds PSNR < 45 dB or an 8-bit difference above 3,
    /// 2 for bad options or files, 3 when a GPU is asked for and no adapter exists.
    Render(render::RenderArgs),
    /// Write the WGSL library (or --module M,...) as GLSL, HLSL, MSL, SPIR-V or WGSL through
    /// naga, read back and validated, to --out/refshade.<ext>.
    Export(export::ExportArgs),
    /// Write golden vectors for one catalogue function or `all`: every input row (domain,
    /// edges, hostile), its f64 reference, what it is owed and the tolerance, as CSV or JSON,
    /// for unit tests in any language.
    Vectors(vectors::VectorsArgs),
    /// Prove a BRDF's physics: the white furnace (directional albedo ≤ 1 at 32 view angles),
    /// reciprocity, and values finite everywhere and non-negative above the horizon; of a
    /// catalogue function in f64 on the CPU, or (--shader FILE) of your WGSL on a GPU.
    ///
    /// Exit status 0 when every check passes, 1 when any fails, 2 for bad options or shaders,
    /// 3 when --shader finds no GPU adapter.
    Prove(prove::ProveArgs),
    /// List every catalogue function with its arguments, formula and source.
    List {
        /// Print the catalogue as a Markdown table instead.
        #[arg(long)]
        markdown: bool,
    },
}

fn main() -> ExitCode {
    // A closed pipe (`refshade list | head`) ends the process quietly, as other Unix tools,
    // instead of panicking in println!.
    #[cfg(unix)]
    // SAFETY: restoring a signal's default disposition before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            print!("{e}");
            return ExitCode::SUCCESS;
        }
        Err(e)
            if matches!(
                e.kind(),
                clap::error::ErrorKind::MissingSubcommand
                    | clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            eprintln!(
                "refshade: expected a command: eval, check, lut, prefilter, render, export, vectors, prove or list (see `refshade --help`)"
            );
            return ExitCode::from(2);
        }
        Err(e) => {
            // The first paragraph of clap's message in one line: the error and what it lists
            // (every missing option), not its usage and tips.
            let rendered = e.to_string();
            let paragraph: Vec<&str> = rendered
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let line = paragraph.join(" ");
            let line = line.trim_start_matches("error: ");
            eprintln!("refshade: {} (see `refshade --help`)", one_line(line));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Eval { words } => eval(&words),
        Command::Check(args) => check::run(&args),
        Command::Lut(args) => bake::lut(&args),
        Command::Prefilter(args) => bake::prefilter(&args),
        Command::Render(args) => render::run(&args),
        Command::Export(args) => export::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Vectors(args) => vectors::run(args).map(|()| ExitCode::SUCCESS),
        Command::Prove(args) => prove::run(&args),
        Command::List { markdown } => {
            print!(
                "{}",
                if markdown {
                    catalogue::markdown_table()
                } else {
                    catalogue::listing()
                }
            );
            Ok(ExitCode::SUCCESS)
        }
    };
    // The one place where a failure becomes its line and exit status.
    result.unwrap_or_else(|e| {
        eprintln!("refshade: {}", one_line(&e.to_string()));
        e.exit_code()
    })
}

/// A message as one line that is safe on a terminal: every control character (a newline in
/// a name, an escape sequence in a file's header) written as its Rust escape.
fn one_line(message: &str) -> String {
    message
        .chars()
        .flat_map(|c| {
            let escaped: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            escaped
        })
        .collect()
}

/// The words after `eval`: NAME, positional arguments, `--f64` and the entry's options, in
/// any order (options take the next word, or `--option=value`).
fn eval(words: &[String]) -> Result<ExitCode, CliError> {
    let mut reference = false;
    let mut name = None;
    let mut positional = Vec::new();
    let mut options = Vec::new();
    let mut words = words.iter();
    while let Some(word) = words.next() {
        if word == "--f64" {
            reference = true;
        } else if let Some(option) = word.strip_prefix("--") {
            let (key, value) = match option.split_once('=') {
                Some((k, v)) => (k, v),
                None => {
                    let value = words.next().ok_or_else(|| {
                        CliError::Usage(format!("option --{option} needs a value"))
                    })?;
                    (option, value.as_str())
                }
            };
            options.push((key, value));
        } else if name.is_none() {
            name = Some(word.as_str());
        } else {
            positional.push(word.as_str());
        }
    }
    let name = name.ok_or_else(|| {
        CliError::Usage("eval needs a function name (see `refshade list`)".into())
    })?;
    let entry = catalogue::find(name)?;
    let line = if reference {
        format_results::<f64>(entry, &positional, &options, 17)?
    } else {
        format_results::<f32>(entry, &positional, &options, 9)?
    };
    println!("{line}");
    Ok(ExitCode::SUCCESS)
}

fn format_results<T: Precision>(
    entry: &Entry,
    positional: &[&str],
    options: &[(&str, &str)],
    digits: usize,
) -> Result<String, CliError> {
    let inputs = words::parse::<T>(entry, positional, options)?;
    let out = entry.eval(&inputs)?;
    Ok(out
        .iter()
        .map(|v| significant(v.to_f64(), digits))
        .collect::<Vec<_>>()
        .join(" "))
}

/// `x` with `digits` significant digits, in plain notation for moderate exponents and in
/// scientific notation otherwise; either parses back to the same value.
fn significant(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "NaN".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let sci = format!("{:.*e}", digits - 1, x);
    let exponent: i32 = sci
        .rsplit('e')
        .next()
        .and_then(|e| e.parse().ok())
        .unwrap_or(0);
    if (-5..digits as i32).contains(&exponent) {
        format!("{:.*}", (digits as i32 - 1 - exponent) as usize, x)
    } else {
        sci
    }
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn significant_digits_round_trip() {
        assert_eq!(
            significant(std::f64::consts::FRAC_1_PI as f32 as f64, 9),
            "0.318309873"
        );
        assert_eq!(significant(1.0 / 3.0, 17), "0.33333333333333331");
        assert_eq!(significant(3.2e15, 9), "3.20000000e15");
        assert_eq!(significant(1.5e-7, 9), "1.50000000e-7");
        for x in [0.1f32, 1.0 / 3.0, 7.7e4, 3.18e15, 1.2e-10, 0.999_999_94] {
            assert_eq!(significant(x as f64, 9).parse::<f32>().unwrap(), x);
        }
        for x in [
            0.1f64,
            1.0 / 3.0,
            7.7e4,
            3.18e15,
            1.2e-10,
            1.0 - f64::EPSILON,
        ] {
            assert_eq!(significant(x, 17).parse::<f64>().unwrap(), x);
        }
    }
}
