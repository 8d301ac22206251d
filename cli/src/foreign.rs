//! Shaders in the languages naga does not read from source: a SPIR-V module (`.spv`), and
//! HLSL (`.hlsl`) compiled to one by glslang's HLSL front end (`glslangValidator -D`, found
//! on PATH). Both reach the check as WGSL ([`refshade::intake::spirv_to_wgsl`]).

use std::path::Path;
use std::process::Command;

use refshade::catalogue::{Entry, Shape};

use crate::CliError;

/// A language the check takes through SPIR-V.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Foreign {
    /// HLSL, through glslangValidator.
    Hlsl,
    /// A SPIR-V module.
    Spirv,
}

impl Foreign {
    /// The language of `--lang`'s word or of a file's extension.
    pub fn of_word(word: &str) -> Option<Foreign> {
        match word.to_ascii_lowercase().as_str() {
            "hlsl" => Some(Foreign::Hlsl),
            "spirv" | "spv" => Some(Foreign::Spirv),
            _ => None,
        }
    }
}

/// The entry point glslang needs to compile HLSL. Its HLSL front end drops what the entry
/// point does not call (`--keep-uncalled` notwithstanding), so the entry calls the
/// function once; `-Od` keeps the legalization passes from inlining it.
const ENTRY: &str = "refshade_harness_user_hlsl_entry";

/// The entry point calling `function` with zeros of `entry`'s arguments.
fn hlsl_entry(entry: &Entry, function: &str) -> String {
    let zero = |s: Shape| match s {
        Shape::Scalar => "0.0",
        Shape::Vec2 => "float2(0.0, 0.0)",
        Shape::Vec3 => "float3(0.0, 0.0, 0.0)",
        Shape::Uint => "0u",
    };
    let args: Vec<&str> = entry.args.iter().map(|a| zero(a.shape)).collect();
    let result = match entry.output {
        Shape::Scalar | Shape::Uint => "float4(r, 0.0, 0.0, 0.0)",
        Shape::Vec2 => "float4(r, 0.0, 0.0)",
        Shape::Vec3 => "float4(r, 0.0)",
    };
    let ty = match entry.output {
        Shape::Scalar => "float",
        Shape::Uint => "uint",
        Shape::Vec2 => "float2",
        Shape::Vec3 => "float3",
    };
    format!(
        "float4 {ENTRY}() : SV_Target {{\n    {ty} r = {function}({});\n    return {result};\n}}\n",
        args.join(", ")
    )
}

/// `source` (HLSL) compiled to SPIR-V by glslangValidator, every function kept.
fn hlsl_to_spirv(source: &str, shown: &str, entry_point: &str) -> Result<Vec<u8>, CliError> {
    let dir = std::env::temp_dir().join(format!(
        "refshade-hlsl-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    std::fs::create_dir_all(&dir)
        .map_err(|e| CliError::Usage(format!("cannot make {}: {e}", dir.display())))?;
    let input = dir.join("shader.hlsl");
    let output = dir.join("shader.spv");
    let result = (|| {
        let text = format!("{source}\n{entry_point}");
        std::fs::write(&input, text)
            .map_err(|e| CliError::Usage(format!("cannot write {}: {e}", input.display())))?;
        let out = Command::new("glslangValidator")
            .args(["-D", "-V", "-Od", "-S", "frag", "-e", ENTRY, "-o"])
            .arg(&output)
            .arg(&input)
            .output()
            .map_err(|e| {
                CliError::Usage(format!(
                    "--lang hlsl needs glslangValidator on PATH ({e}); Debian and Ubuntu: apt-get install glslang-tools"
                ))
            })?;
        if !out.status.success() {
            let log = String::from_utf8_lossy(&out.stdout);
            let first = log
                .lines()
                .find(|l| l.contains("ERROR"))
                .unwrap_or("glslangValidator failed")
                .replace(&input.display().to_string(), shown);
            return Err(CliError::Usage(format!("{shown}: {first}")));
        }
        crate::shader::read_shader_bytes(&output)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// The shader at `path` in `language` as WGSL the intake reads, `function` (checked
/// against `entry`) in it.
pub fn wgsl_of(
    path: &Path,
    language: Foreign,
    entry: &Entry,
    function: &str,
) -> Result<String, CliError> {
    let shown = path.display().to_string();
    let spirv = match language {
        Foreign::Spirv => crate::shader::read_shader_bytes(path)?,
        Foreign::Hlsl => {
            let source = crate::shader::read_shader(path)?;
            hlsl_to_spirv(&source, &shown, &hlsl_entry(entry, function))?
        }
    };
    refshade::intake::spirv_to_wgsl(&spirv).map_err(|e| CliError::Usage(format!("{shown}: {e}")))
}

/// What to tell a user whose SPIR-V lacks the function: compilers inline and drop functions.
pub const INLINED_HINT: &str = "a SPIR-V module keeps a function only where its compiler did not inline it: compile HLSL with glslangValidator -Od (refshade's --lang hlsl does), GLSL with glslangValidator without -O, and keep spirv-opt's inlining passes out";
