//! Reading a user's shader with naga: its language, the lines no front end reads, GLSL made
//! parseable, the names and bind groups it takes, its function's signature against a catalogue
//! term, and the probe function that the harness calls.

use super::custom::PROBE;
use super::shader_error::ShaderError;
use crate::catalogue::{Entry, Shape};
use crate::wrapper::HARNESS_PREFIX;

/// The language of a user's shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Language {
    /// WGSL, used as it is.
    Wgsl,
    /// GLSL (450), parsed by naga for this stage and translated to WGSL.
    Glsl(naga::ShaderStage),
}

impl Language {
    /// The language of a file name's extension: `.wgsl`; `.glsl` and `.frag` (fragment),
    /// `.vert`, `.comp`.
    pub fn of_path(path: &str) -> Option<Language> {
        let ext = path.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase())?;
        match ext.as_str() {
            "wgsl" => Some(Language::Wgsl),
            "glsl" | "frag" => Some(Language::Glsl(naga::ShaderStage::Fragment)),
            "vert" => Some(Language::Glsl(naga::ShaderStage::Vertex)),
            "comp" => Some(Language::Glsl(naga::ShaderStage::Compute)),
            _ => None,
        }
    }

    fn is_glsl(self) -> bool {
        matches!(self, Language::Glsl(_))
    }

    /// The type of a shape, as this language spells it.
    fn type_name(self, shape: Shape) -> &'static str {
        match (self, shape) {
            (Language::Wgsl, s) => s.wgsl(),
            (Language::Glsl(_), Shape::Scalar) => "float",
            (Language::Glsl(_), Shape::Uint) => "uint",
            (Language::Glsl(_), Shape::Vec2) => "vec2",
            (Language::Glsl(_), Shape::Vec3) => "vec3",
        }
    }
}

/// Refuses the lines a module system adds, which neither naga front end reads.
pub(crate) fn module_syntax(source: &str, language: Language) -> Result<(), ShaderError> {
    for (i, line) in source.lines().enumerate() {
        let t = line.trim_start();
        let word = t.split_whitespace().next().unwrap_or("");
        let system = match word {
            "#import" | "#define_import_path" => Some("naga_oil"),
            "#ifdef" | "#ifndef" | "#else" | "#endif" | "#if" if !language.is_glsl() => {
                Some("naga_oil")
            }
            "import" if !language.is_glsl() => Some("WESL"),
            "#include" if language.is_glsl() => Some("GLSL #include (GL_GOOGLE_include_directive)"),
            _ => None,
        };
        if let Some(system) = system {
            return Err(ShaderError::ModuleSyntax {
                line: i + 1,
                text: t.trim_end().to_string(),
                system,
            });
        }
    }
    Ok(())
}

pub(crate) fn parse_wgsl(source: &str) -> Result<naga::Module, ShaderError> {
    naga::front::wgsl::parse_str(source).map_err(|e| ShaderError::Parse {
        language: "WGSL",
        line: e.location(source).map(|l| l.line_number),
        message: e.message().to_string(),
    })
}

pub(crate) fn validate(
    module: &naga::Module,
    source: &str,
) -> Result<naga::valid::ModuleInfo, ShaderError> {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(module)
    .map_err(|e| {
        // The innermost cause says what is wrong ("expected 2 arguments"), the outer ones where.
        let mut message = one_line(&e.as_inner().to_string());
        let mut cause = std::error::Error::source(e.as_inner());
        while let Some(c) = cause {
            message = format!("{message}: {}", one_line(&c.to_string()));
            cause = c.source();
        }
        ShaderError::Parse {
            language: "WGSL",
            line: e.location(source).map(|l| l.line_number),
            message,
        }
    })
}

fn one_line(s: &str) -> String {
    s.lines().next().unwrap_or("").trim().to_string()
}

/// A failure of the probe, reported as the call's.
pub(crate) fn probe_failure(call: &str, e: ShaderError) -> ShaderError {
    match e {
        ShaderError::Parse { message, .. } => ShaderError::Call {
            call: call.to_string(),
            message,
        },
        other => other,
    }
}

/// A failure of the probe's validation: a result of the wrong type said as such.
pub(super) fn result_failure(
    call: &str,
    entry: &Entry,
    language: Language,
    e: ShaderError,
) -> ShaderError {
    match e {
        ShaderError::Parse { message, .. }
            if message.contains("does not match the declared return type") =>
        {
            ShaderError::ResultType {
                function: format!("--call '{call}'"),
                expected: language.type_name(entry.output),
                got: "another type".into(),
                term: entry.name,
            }
        }
        other => probe_failure(call, other),
    }
}

/// The GLSL to parse: one `#version 450`, the user's `main` renamed out of the way, and an
/// empty entry point for the stage (naga's GLSL front end needs one).
pub(super) fn prepare_glsl(source: &str, stage: naga::ShaderStage) -> String {
    let mut out = String::from("#version 450\n");
    for line in source.lines() {
        if line.trim_start().starts_with("#version") {
            // Keep the line numbers: the version line becomes a blank one.
            out.push('\n');
            continue;
        }
        out.push_str(&rename_main(line));
        out.push('\n');
    }
    if stage == naga::ShaderStage::Compute {
        out.push_str("layout(local_size_x = 1) in;\n");
    }
    out.push_str("void main() {}\n");
    out
}

/// `main` as a whole word becomes `refshade_harness_user_main`.
fn rename_main(line: &str) -> String {
    let mut out = String::new();
    let bytes = line.as_bytes();
    let mut i = 0;
    while i < line.len() {
        let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
        if line[i..].starts_with("main")
            && (i == 0 || !word(bytes[i - 1]))
            && bytes.get(i + 4).is_none_or(|c| !word(*c))
        {
            out.push_str("refshade_harness_user_main");
            i += 4;
        } else {
            let c = line[i..].chars().next().expect("in bounds");
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

pub(super) fn parse_glsl(
    prepared: &str,
    stage: naga::ShaderStage,
    original: &str,
) -> Result<naga::Module, ShaderError> {
    let mut module = naga::front::glsl::Frontend::default()
        .parse(&naga::front::glsl::Options::from(stage), prepared)
        .map_err(|errors| {
            if let Some(function) = const_in_function(original) {
                return ShaderError::Qualifier {
                    function,
                    qualifier: "const in",
                };
            }
            let first = errors.errors.first();
            ShaderError::Parse {
                language: "GLSL",
                // One line was prepended (`#version 450`).
                line: first.map(|e| e.meta.location(prepared).line_number.saturating_sub(1)),
                message: first.map_or_else(String::new, |e| one_line(&e.kind.to_string())),
            }
        })?;
    end_terminated_cases(&mut module);
    Ok(module)
}

/// Marks every `switch` case that ends in `return`, `discard`, `break` or `continue` as not
/// falling through. naga 30's GLSL front end marks a case that ends in `return` as falling
/// through (its own GLSL backend writes `case 0u: { ...; return x; }`), which its WGSL
/// backend then refuses ("fall-through switch case block"); control cannot fall through
/// such a case, so the mark changes nothing else.
fn end_terminated_cases(module: &mut naga::Module) {
    use naga::Statement;
    fn terminated(block: &naga::Block) -> bool {
        match block.last() {
            Some(
                Statement::Return { .. } | Statement::Kill | Statement::Break | Statement::Continue,
            ) => true,
            Some(Statement::Block(inner)) => terminated(inner),
            _ => false,
        }
    }
    fn walk(block: &mut naga::Block) {
        for statement in block.iter_mut() {
            match statement {
                Statement::Switch { cases, .. } => {
                    for case in cases.iter_mut() {
                        walk(&mut case.body);
                        if terminated(&case.body) {
                            case.fall_through = false;
                        }
                    }
                }
                Statement::Block(b) => walk(b),
                Statement::If { accept, reject, .. } => {
                    walk(accept);
                    walk(reject);
                }
                Statement::Loop {
                    body, continuing, ..
                } => {
                    walk(body);
                    walk(continuing);
                }
                _ => {}
            }
        }
    }
    for (_, f) in module.functions.iter_mut() {
        walk(&mut f.body);
    }
    for ep in module.entry_points.iter_mut() {
        walk(&mut ep.function.body);
    }
}

/// The function with a `const in` parameter, if any: the identifier before the `(` that
/// opens the parameter list holding it.
fn const_in_function(source: &str) -> Option<String> {
    let at = source.find("const in ")?;
    let open = source[..at].rfind('(')?;
    let before = source[..open].trim_end();
    let start = before
        .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .map_or(0, |i| i + 1);
    Some(before[start..].to_string())
}

/// Refuses names with the harness's prefix.
pub(crate) fn reserved(module: &naga::Module) -> Result<(), ShaderError> {
    let names = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .chain(
            module
                .global_variables
                .iter()
                .filter_map(|(_, g)| g.name.clone()),
        )
        .chain(module.constants.iter().filter_map(|(_, c)| c.name.clone()))
        .chain(module.types.iter().filter_map(|(_, t)| t.name.clone()))
        .chain(module.entry_points.iter().map(|e| e.name.clone()));
    for name in names {
        if name.starts_with(HARNESS_PREFIX) && !name.starts_with("refshade_harness_user_") {
            return Err(ShaderError::Reserved { name });
        }
    }
    Ok(())
}

/// The first bind group (0 to 3) the source declares no binding in.
pub(crate) fn free_group(module: &naga::Module) -> Result<u32, ShaderError> {
    let used: Vec<u32> = module
        .global_variables
        .iter()
        .filter_map(|(_, g)| g.binding.as_ref().map(|b| b.group))
        .collect();
    (0..4)
        .find(|g| !used.contains(g))
        .ok_or(ShaderError::NoFreeGroup)
}

/// The shape of a naga type, if it is one the catalogue has.
fn shape_of(module: &naga::Module, ty: naga::Handle<naga::Type>) -> Option<Shape> {
    use naga::{ScalarKind, TypeInner, VectorSize};
    let float = |s: naga::Scalar| s.kind == ScalarKind::Float && s.width == 4;
    match module.types[ty].inner {
        TypeInner::Scalar(s) if float(s) => Some(Shape::Scalar),
        TypeInner::Scalar(s) if s.kind == ScalarKind::Uint && s.width == 4 => Some(Shape::Uint),
        TypeInner::Vector {
            size: VectorSize::Bi,
            scalar,
        } if float(scalar) => Some(Shape::Vec2),
        TypeInner::Vector {
            size: VectorSize::Tri,
            scalar,
        } if float(scalar) => Some(Shape::Vec3),
        _ => None,
    }
}

/// How a naga type reads in `language`.
fn type_text(module: &naga::Module, ty: naga::Handle<naga::Type>, language: Language) -> String {
    match shape_of(module, ty) {
        Some(s) => language.type_name(s).to_string(),
        None => {
            let t = &module.types[ty];
            t.name
                .clone()
                .unwrap_or_else(|| format!("{:?}", t.inner).to_lowercase())
        }
    }
}

/// `name(args…)` after checking that some function `name` in the module takes the entry's
/// arguments and returns its result.
pub(super) fn default_call(
    module: &naga::Module,
    name: &str,
    entry: &Entry,
    language: Language,
) -> Result<String, ShaderError> {
    let candidates: Vec<&naga::Function> = module
        .functions
        .iter()
        .map(|(_, f)| f)
        .filter(|f| f.name.as_deref() == Some(name))
        .collect();
    let expected = entry
        .args
        .iter()
        .map(|a| format!("{}: {}", a.name, language.type_name(a.shape)))
        .collect::<Vec<_>>()
        .join(", ");
    let fits = |f: &naga::Function| {
        f.arguments.len() == entry.args.len()
            && f.arguments
                .iter()
                .zip(entry.args)
                .all(|(p, a)| shape_of(module, p.ty) == Some(a.shape))
    };
    let function = match candidates.as_slice() {
        [] => {
            return Err(ShaderError::NoFunction {
                function: name.to_string(),
                found: module
                    .functions
                    .iter()
                    .filter_map(|(_, f)| f.name.clone())
                    .filter(|n| !n.starts_with(HARNESS_PREFIX))
                    .collect(),
            })
        }
        [one] => *one,
        many => match many.iter().find(|f| fits(f)) {
            Some(f) => *f,
            None => {
                return Err(ShaderError::Overload {
                    function: name.to_string(),
                    overloads: many
                        .iter()
                        .map(|f| {
                            let params: Vec<String> = f
                                .arguments
                                .iter()
                                .map(|p| type_text(module, p.ty, language))
                                .collect();
                            format!("{name}({})", params.join(", "))
                        })
                        .collect(),
                    expected,
                })
            }
        },
    };
    if function.arguments.len() != entry.args.len() {
        return Err(ShaderError::Arity {
            function: name.to_string(),
            got: function.arguments.len(),
            term: entry.name,
            expected,
        });
    }
    for (k, (p, a)) in function.arguments.iter().zip(entry.args).enumerate() {
        if shape_of(module, p.ty) != Some(a.shape) {
            return Err(ShaderError::ParamType {
                function: name.to_string(),
                param: p.name.clone().unwrap_or_else(|| format!("#{}", k + 1)),
                arg: a.name,
                expected: language.type_name(a.shape),
                got: type_text(module, p.ty, language),
            });
        }
    }
    let result = function.result.as_ref().map(|r| r.ty);
    if result.and_then(|t| shape_of(module, t)) != Some(entry.output) {
        return Err(ShaderError::ResultType {
            function: name.to_string(),
            expected: language.type_name(entry.output),
            got: result.map_or("nothing".to_string(), |t| type_text(module, t, language)),
            term: entry.name,
        });
    }
    let names: Vec<&str> = entry.args.iter().map(|a| a.name).collect();
    Ok(format!("{name}({})", names.join(", ")))
}

/// The probe function: the entry's arguments by name, the call as its result.
pub(super) fn probe(entry: &Entry, language: Language, call: &str) -> String {
    match language {
        Language::Wgsl => format!(
            "fn {PROBE}({}) -> {} {{\n    return {call};\n}}\n",
            entry.wgsl_params(),
            entry.output.wgsl()
        ),
        Language::Glsl(_) => {
            let params: Vec<String> = entry
                .args
                .iter()
                .map(|a| format!("{} {}", language.type_name(a.shape), a.name))
                .collect();
            format!(
                "{} {PROBE}({}) {{\n    return {call};\n}}\n",
                language.type_name(entry.output),
                params.join(", ")
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn main_is_renamed_as_a_word_only() {
        assert_eq!(
            rename_main("void main() { domain(); main_x; }"),
            "void refshade_harness_user_main() { domain(); main_x; }"
        );
    }

    #[test]
    fn const_in_names_its_function() {
        let src = "float F_Schlick(const in float f0, float v) { return f0; }";
        assert_eq!(const_in_function(src).as_deref(), Some("F_Schlick"));
    }
}
