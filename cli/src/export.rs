//! `refshade export`: the WGSL library (or chosen modules and what they need) through naga's
//! backends as GLSL, HLSL, MSL, SPIR-V or WGSL, each output read back and validated before it
//! is written.

use std::path::PathBuf;

use naga::back;
use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use refshade::wgsl::{self, Module};

use crate::error::CliError;

/// The entry point the export adds for GLSL and SPIR-V, which need one (naga's SPIR-V front
/// end reads no Linkage module): a fragment stage, since `fragment_perturb_normal` takes
/// screen-space derivatives, which it calls so that no backend leaves it out.
const ENTRY: &str = "refshade_export_main";

fn entry_point(modules: &[Module]) -> String {
    let composed = wgsl::compose(modules);
    let body = if composed.contains("fn fragment_perturb_normal(") {
        "vec4<f32>(fragment_perturb_normal(vec3<f32>(0.0, 0.0, 1.0), position, uv, vec3<f32>(0.5, 0.5, 1.0), 0u), 1.0)"
    } else {
        "vec4<f32>(position, uv.x)"
    };
    format!(
        "\n@fragment\nfn {ENTRY}(@location(0) position: vec3<f32>, @location(1) uv: vec2<f32>) -> @location(0) vec4<f32> {{\n    return {body};\n}}\n"
    )
}

#[derive(clap::Args)]
pub struct ExportArgs {
    /// The language: glsl, hlsl, msl, spirv or wgsl.
    #[arg(long, value_enum)]
    lang: Lang,
    /// The language version: glsl 450 (core, the default) or es310; hlsl 5.1
    /// (the default) or 6.0; msl 1.2 (the default), 2.0 or 2.4. Not for spirv or wgsl.
    #[arg(long)]
    version: Option<String>,
    /// Modules to export, comma-separated (with what they depend on); all by default.
    #[arg(long, value_delimiter = ',')]
    module: Vec<String>,
    /// Folder to write `refshade.<ext>` into.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug, clap::ValueEnum)]
pub enum Lang {
    Glsl,
    Hlsl,
    Msl,
    Spirv,
    Wgsl,
}

impl Lang {
    fn extension(self) -> &'static str {
        match self {
            Lang::Glsl => "frag",
            Lang::Hlsl => "hlsl",
            Lang::Msl => "metal",
            Lang::Spirv => "spv",
            Lang::Wgsl => "wgsl",
        }
    }
}

/// A language version that naga writes and its front ends or validation accept.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Version {
    Glsl(back::glsl::Version),
    Hlsl(back::hlsl::ShaderModel),
    Msl((u8, u8)),
    None,
}

fn version(lang: Lang, word: Option<&str>) -> Result<Version, CliError> {
    use back::glsl::Version as G;
    use back::hlsl::ShaderModel as H;
    let v = match (lang, word) {
        (Lang::Glsl, None | Some("450")) => Version::Glsl(G::Desktop(450)),
        (Lang::Glsl, Some("es310")) => Version::Glsl(G::new_gles(310)),
        (Lang::Hlsl, None | Some("5.1")) => Version::Hlsl(H::V5_1),
        (Lang::Hlsl, Some("6.0")) => Version::Hlsl(H::V6_0),
        (Lang::Msl, None | Some("1.2")) => Version::Msl((1, 2)),
        (Lang::Msl, Some("2.0")) => Version::Msl((2, 0)),
        (Lang::Msl, Some("2.4")) => Version::Msl((2, 4)),
        (Lang::Spirv | Lang::Wgsl, None) => Version::None,
        (Lang::Glsl, Some(w @ ("330" | "es300"))) => {
            return Err(CliError::Usage(format!(
                "--version {w}: GLSL {w} has no bitfieldReverse, which hammersley's reverseBits needs; use 450 or es310"
            )))
        }
        (lang, Some(w)) => {
            return Err(CliError::Usage(format!(
                "--version {w} is not one of {lang:?}'s: {}",
                match lang {
                    Lang::Glsl => "450, es310",
                    Lang::Hlsl => "5.1, 6.0",
                    Lang::Msl => "1.2, 2.0, 2.4",
                    Lang::Spirv | Lang::Wgsl => "none (it takes no --version)",
                }
            )))
        }
    };
    Ok(v)
}

/// The modules named (all when none are), by name.
fn modules(names: &[String]) -> Result<Vec<Module>, CliError> {
    if names.is_empty() {
        return Ok(Module::ALL.to_vec());
    }
    names
        .iter()
        .map(|n| {
            Module::from_name(n).ok_or_else(|| {
                CliError::Usage(format!(
                    "unknown module '{n}'; expected one of: {}",
                    Module::ALL.map(|m| m.name()).join(", ")
                ))
            })
        })
        .collect()
}

fn validate(module: &naga::Module, what: &str) -> Result<ModuleInfo, CliError> {
    Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(module)
        .map_err(|e| CliError::Gpu(format!("{what} does not validate: {}", e.into_inner())))
}

/// What the export writes, and what it was checked by.
pub struct Exported {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// How it was read back.
    pub checked_by: &'static str,
}

/// The header every text export starts with.
fn header(comment: &str, modules: &[Module], lang: Lang, version: Version) -> String {
    // The modules asked for and those they need.
    let composed = wgsl::compose(modules);
    let modules: Vec<Module> = Module::ALL
        .into_iter()
        .filter(|m| composed.contains(m.source()))
        .collect();
    format!(
        "{comment} refshade {} shading library, modules {}, as {}{}; written by naga 30 from shaders/*.wgsl.\n{comment} Generated: edit the WGSL and export again.\n",
        env!("CARGO_PKG_VERSION"),
        modules.iter().map(|m| m.name()).collect::<Vec<_>>().join(", "),
        match lang {
            Lang::Glsl => "GLSL",
            Lang::Hlsl => "HLSL",
            Lang::Msl => "MSL",
            Lang::Spirv => "SPIR-V",
            Lang::Wgsl => "WGSL",
        },
        match version {
            Version::Glsl(v) => format!(" {v}"),
            Version::Hlsl(m) => format!(" shader model {}", m.to_str().replace('_', ".")),
            Version::Msl((a, b)) => format!(" {a}.{b}"),
            Version::None => String::new(),
        }
    )
}

/// `text` with each of `names` that naga wrote as `name_` back to `name`: naga's namer
/// appends `_` to a name that ends in a digit (`uncharted2`, `fresnel_schlick_f90`), and a
/// consumer calls the library's names. A name already present as itself is left alone.
fn unmangle(text: &str, names: &[String]) -> String {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let idents: std::collections::HashSet<&str> = text
        .split(|c: char| !is_ident(c))
        .filter(|w| !w.is_empty())
        .collect();
    let renames: Vec<(String, &str)> = names
        .iter()
        .filter(|n| n.ends_with(|c: char| c.is_ascii_digit()))
        .filter(|n| !idents.contains(n.as_str()) && idents.contains(format!("{n}_").as_str()))
        .map(|n| (format!("{n}_"), n.as_str()))
        .collect();
    if renames.is_empty() {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len());
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let w = renames
            .iter()
            .find(|(from, _)| from == word)
            .map_or(word.as_str(), |(_, to)| to);
        out.push_str(w);
        word.clear();
    };
    for c in text.chars() {
        if is_ident(c) {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// The library's `modules` (and their dependencies) in `lang`, read back and validated.
pub fn export(modules: &[Module], lang: Lang, version: Version) -> Result<Exported, CliError> {
    let mut source = wgsl::compose(modules);
    if matches!(lang, Lang::Glsl | Lang::Spirv) {
        source.push_str(&entry_point(modules));
    }
    let module = naga::front::wgsl::parse_str(&source)
        .map_err(|e| CliError::Gpu(format!("the library does not parse: {e}")))?;
    let info = validate(&module, "the library")?;
    let names: Vec<String> = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .collect();
    let fail = |what: &str, e: &dyn std::fmt::Display| CliError::Gpu(format!("{what}: {e}"));
    let text = |body: String, comment: &str| {
        let mut t = header(comment, modules, lang, version);
        t.push_str(&unmangle(&body, &names));
        t.into_bytes()
    };
    Ok(match (lang, version) {
        (Lang::Glsl, Version::Glsl(v)) => {
            let mut body = String::new();
            let options = back::glsl::Options {
                version: v,
                writer_flags: back::glsl::WriterFlags::empty(),
                ..back::glsl::Options::default()
            };
            let pipeline = back::glsl::PipelineOptions {
                shader_stage: naga::ShaderStage::Fragment,
                entry_point: ENTRY.into(),
                multiview: None,
            };
            back::glsl::Writer::new(
                &mut body,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .and_then(|mut w| w.write().map(|_| ()))
            .map_err(|e| fail("naga's GLSL backend", &e))?;
            // GLSL wants its #version line first, before any comment.
            let (version_line, rest) = body.split_once('\n').unwrap_or((&body, ""));
            let mut t = format!("{version_line}\n");
            t.push_str(&header("//", modules, lang, version));
            t.push_str(&unmangle(rest, &names));
            // Read back by naga's GLSL front end, which reads GLSL 450 only.
            let checked_by = if v != back::glsl::Version::Desktop(450) {
                "naga's validation before writing"
            } else {
                let back_in = naga::front::glsl::Frontend::default()
                    .parse(
                        &naga::front::glsl::Options::from(naga::ShaderStage::Fragment),
                        &t,
                    )
                    .map_err(|e| fail("the GLSL does not read back", &e.emit_to_string(&t)))?;
                validate(&back_in, "the GLSL, read back,")?;
                "naga's GLSL front end and validator"
            };
            Exported {
                bytes: t.into_bytes(),
                checked_by,
            }
        }
        (Lang::Hlsl, Version::Hlsl(model)) => {
            let mut body = String::new();
            let options = back::hlsl::Options {
                shader_model: model,
                ..back::hlsl::Options::default()
            };
            let pipeline = back::hlsl::PipelineOptions { entry_point: None };
            back::hlsl::Writer::new(&mut body, &options, &pipeline)
                .write(&module, &info, None)
                .map_err(|e| fail("naga's HLSL backend", &e))?;
            Exported {
                bytes: text(body, "//"),
                checked_by: "naga's validation before writing",
            }
        }
        (Lang::Msl, Version::Msl(lang_version)) => {
            let options = back::msl::Options {
                lang_version,
                ..back::msl::Options::default()
            };
            let pipeline = back::msl::PipelineOptions::default();
            let (body, _) = back::msl::write_string(&module, &info, &options, &pipeline)
                .map_err(|e| fail("naga's MSL backend", &e))?;
            Exported {
                bytes: text(body, "//"),
                checked_by: "naga's validation before writing",
            }
        }
        (Lang::Spirv, _) => {
            let options = back::spv::Options {
                flags: back::spv::WriterFlags::DEBUG | back::spv::WriterFlags::LABEL_VARYINGS,
                ..back::spv::Options::default()
            };
            let words = back::spv::write_vec(&module, &info, &options, None)
                .map_err(|e| fail("naga's SPIR-V backend", &e))?;
            let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
            let back_in = naga::front::spv::parse_u8_slice(&bytes, &Default::default())
                .map_err(|e| fail("the SPIR-V does not read back", &e))?;
            validate(&back_in, "the SPIR-V, read back,")?;
            Exported {
                bytes,
                checked_by: "naga's SPIR-V front end and validator",
            }
        }
        (Lang::Wgsl, _) => {
            let body = back::wgsl::write_string(&module, &info, back::wgsl::WriterFlags::empty())
                .map_err(|e| fail("naga's WGSL backend", &e))?;
            let bytes = text(body, "//");
            let written = String::from_utf8_lossy(&bytes);
            let back_in = naga::front::wgsl::parse_str(&written)
                .map_err(|e| fail("the WGSL does not read back", &e.emit_to_string(&written)))?;
            validate(&back_in, "the WGSL, read back,")?;
            Exported {
                bytes,
                checked_by: "naga's WGSL front end and validator",
            }
        }
        (lang, version) => unreachable!("{lang:?} with {version:?}"),
    })
}

pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let version = version(args.lang, args.version.as_deref())?;
    let modules = modules(&args.module)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Usage(format!("cannot create {}: {e}", args.out.display())))?;
    let exported = export(&modules, args.lang, version)?;
    let path = args.out.join(format!("refshade.{}", args.lang.extension()));
    std::fs::write(&path, &exported.bytes)
        .map_err(|e| CliError::Usage(format!("cannot write {}: {e}", path.display())))?;
    println!(
        "{}: {} bytes, checked by {}",
        path.display(),
        exported.bytes.len(),
        exported.checked_by
    );
    Ok(())
}
