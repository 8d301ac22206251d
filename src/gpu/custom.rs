//! A user's shader checked against a catalogue term: reading the user's WGSL or GLSL with naga,
//! the call that the harness makes into it, and the errors that say what to change.
//!
//! Whatever the language, the harness appends one probe function,
//! `refshade_harness_call(<the term's arguments>) -> <the term's result>`, whose body is the
//! call (`--call`, or the function called with the term's arguments in catalogue order). GLSL
//! is translated to WGSL by naga with the probe already in it, so the wrappers of
//! [`crate::wrapper`] serve both languages unchanged.

use std::borrow::Cow;
use std::fmt;

use crate::catalogue::{Entry, NarrowError, Shape, Tolerance};
use crate::wrapper::{Signature, HARNESS_PREFIX};

/// A reference implementation: one row's flattened reals and integers in, the result's
/// components out. It may borrow what it reads (a LUT loaded at run time, say).
pub type Reference<'a> = dyn Fn(&[f64], &[u32]) -> Vec<f64> + 'a;

/// The probe function the harness appends and calls.
pub const PROBE: &str = "refshade_harness_call";

/// A user's WGSL function and the reference it is checked against.
pub struct Custom<'a> {
    /// WGSL source that defines the function (and whatever it calls).
    pub source: Cow<'a, str>,
    /// The function's name, arguments (with domains), result type and harness group.
    pub signature: Signature,
    /// The reference: flattened reals and integers of one row in, exactly the result's
    /// components out (the check fails with [`super::GpuError::ReferenceLength`] otherwise).
    pub reference: Box<Reference<'a>>,
    /// The bound on the GPU's error against the reference.
    pub tolerance: Tolerance,
    /// The catalogue term checked against, whose known driver defects apply; `None` for a
    /// reference of your own.
    pub term: Option<&'static str>,
}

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

/// Why a user's shader cannot be checked as given. Each message is one line that names what
/// to change.
#[derive(Clone, Debug, PartialEq)]
pub enum ShaderError {
    /// A line of a shader module system (naga_oil's `#import`, WESL's `import`).
    ModuleSyntax {
        /// 1-based line.
        line: usize,
        /// The line.
        text: String,
        /// Which module system writes it.
        system: &'static str,
    },
    /// naga could not parse or validate the source.
    Parse {
        /// `WGSL` or `GLSL`.
        language: &'static str,
        /// 1-based line, where naga gave one.
        line: Option<u32>,
        /// naga's message.
        message: String,
    },
    /// The source declares a name the harness reserves.
    Reserved {
        /// The name.
        name: String,
    },
    /// No function of this name in the source.
    NoFunction {
        /// The name looked for.
        function: String,
        /// The functions the source has.
        found: Vec<String>,
    },
    /// The function takes another number of arguments than the term.
    Arity {
        /// The user's function.
        function: String,
        /// How many it takes.
        got: usize,
        /// The term.
        term: &'static str,
        /// The term's arguments, typed.
        expected: String,
    },
    /// A parameter of another type than the term's argument in its place.
    ParamType {
        /// The user's function.
        function: String,
        /// The parameter's name.
        param: String,
        /// The term's argument in that place.
        arg: &'static str,
        /// The type it must have.
        expected: &'static str,
        /// The type it has.
        got: String,
    },
    /// A result of another type than the term's.
    ResultType {
        /// The user's function (or `--call`).
        function: String,
        /// The term's result type.
        expected: &'static str,
        /// The function's.
        got: String,
        /// The term.
        term: &'static str,
    },
    /// A GLSL function overloaded with no overload of the term's argument types.
    Overload {
        /// The function.
        function: String,
        /// Its overloads' parameter lists.
        overloads: Vec<String>,
        /// The term's argument types.
        expected: String,
    },
    /// A GLSL parameter qualifier naga does not take.
    Qualifier {
        /// The function whose parameter has it.
        function: String,
        /// The qualifier.
        qualifier: &'static str,
    },
    /// The call does not compile against the source.
    Call {
        /// The call.
        call: String,
        /// The compiler's message.
        message: String,
    },
    /// Every bind group the harness could use (0 to 3) is taken by the source.
    NoFreeGroup,
    /// A `--domain` argument that the term does not have.
    UnknownArg {
        /// The name given.
        arg: String,
        /// The term.
        term: &'static str,
        /// Its arguments.
        args: Vec<&'static str>,
    },
    /// A narrowing outside the argument's domain.
    Narrow(NarrowError),
}

impl fmt::Display for ShaderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShaderError::ModuleSyntax { line, text, system } => write!(
                f,
                "line {line}: `{text}` is {system} module syntax, which the checker does not \
                 resolve; give the composed source (what your composer hands to the GPU), or \
                 prepend refshade's modules with refshade::wgsl::compose"
            ),
            ShaderError::Parse {
                language,
                line,
                message,
            } => match line {
                Some(l) => write!(f, "{language} does not parse at line {l}: {message}"),
                None => write!(f, "{language} does not parse: {message}"),
            },
            ShaderError::Reserved { name } => write!(
                f,
                "`{name}` starts with `{HARNESS_PREFIX}`, which the harness reserves; rename it"
            ),
            ShaderError::NoFunction { function, found } => write!(
                f,
                "no function `{function}` in the shader; it has: {} (name one with --function, \
                 or write --call)",
                if found.is_empty() {
                    "none".to_string()
                } else {
                    found.join(", ")
                }
            ),
            ShaderError::Arity {
                function,
                got,
                term,
                expected,
            } => write!(
                f,
                "`{function}` takes {got} argument(s) but {term} takes ({expected}); write \
                 --call with your argument order, e.g. --call '{function}(...)'"
            ),
            ShaderError::ParamType {
                function,
                param,
                arg,
                expected,
                got,
            } => write!(
                f,
                "parameter `{param}` of `{function}` is {got}, but {arg} in its place is \
                 {expected}; write --call to map the arguments"
            ),
            ShaderError::ResultType {
                function,
                expected,
                got,
                term,
            } => write!(
                f,
                "`{function}` returns {got} but {term} returns {expected}; write --call to \
                 build a {expected} (for a scalar per channel: vec3<f32>(f(x.x, ..), f(x.y, \
                 ..), f(x.z, ..)))"
            ),
            ShaderError::Overload {
                function,
                overloads,
                expected,
            } => write!(
                f,
                "GLSL `{function}` is overloaded ({}) and none takes ({expected}); pick one \
                 with --call",
                overloads.join("; ")
            ),
            ShaderError::Qualifier {
                function,
                qualifier,
            } => write!(
                f,
                "a parameter of `{function}` is `{qualifier}`, which naga's GLSL front end \
                 rejects; write `in` instead"
            ),
            ShaderError::Call { call, message } => {
                write!(f, "--call '{call}' does not compile: {message}")
            }
            ShaderError::NoFreeGroup => f.write_str(
                "the shader declares bindings in groups 0 to 3; leave one free for the harness",
            ),
            ShaderError::UnknownArg { arg, term, args } => write!(
                f,
                "--domain: {term} has no argument `{arg}`; it has {}",
                args.join(", ")
            ),
            ShaderError::Narrow(e) => write!(f, "--domain: {e}"),
        }
    }
}

impl std::error::Error for ShaderError {}

/// A user's shader to check against a catalogue entry; [`Against::build`] makes the
/// [`Custom`].
#[derive(Clone, Debug)]
pub struct Against<'a> {
    entry: &'static Entry,
    source: &'a str,
    language: Language,
    function: Option<String>,
    call: Option<String>,
    tolerance: Option<Tolerance>,
    narrowed: Vec<(String, f64, f64)>,
}

impl<'a> Custom<'a> {
    /// A check of `source` against `entry`: the reference, the domains and the tolerance (the
    /// GPU bound) come from the entry. By default the WGSL function named like the entry is
    /// called with the entry's arguments in catalogue order.
    pub fn against(entry: &'static Entry, source: &'a str) -> Against<'a> {
        Against {
            entry,
            source,
            language: Language::Wgsl,
            function: None,
            call: None,
            tolerance: None,
            narrowed: Vec::new(),
        }
    }
}

impl<'a> Against<'a> {
    /// The source's language (WGSL unless set).
    pub fn language(mut self, language: Language) -> Self {
        self.language = language;
        self
    }

    /// The function to call with the entry's arguments, in catalogue order.
    pub fn function(mut self, name: &str) -> Self {
        self.function = Some(name.to_string());
        self
    }

    /// The call, an expression in the shader's language over the entry's argument names
    /// (`D_GGX(alpha, n_dot_h)`), of the entry's result type.
    pub fn call(mut self, expression: &str) -> Self {
        self.call = Some(expression.to_string());
        self
    }

    /// A bound other than the entry's.
    pub fn tolerance(mut self, tolerance: Tolerance) -> Self {
        self.tolerance = Some(tolerance);
        self
    }

    /// Draws the argument `arg` from `[lo, hi]` only (what your renderer guarantees).
    pub fn narrow(mut self, arg: &str, lo: f64, hi: f64) -> Self {
        self.narrowed.push((arg.to_string(), lo, hi));
        self
    }

    /// Reads the source, checks the function or the call against the entry, and makes the
    /// check.
    pub fn build(self) -> Result<Custom<'static>, ShaderError> {
        let entry = self.entry;
        let mut args = entry.args.to_vec();
        for (name, lo, hi) in &self.narrowed {
            let arg = args.iter_mut().find(|a| a.name == name).ok_or_else(|| {
                ShaderError::UnknownArg {
                    arg: name.clone(),
                    term: entry.name,
                    args: entry.args.iter().map(|a| a.name).collect(),
                }
            })?;
            *arg = arg.narrow(*lo, *hi).map_err(ShaderError::Narrow)?;
        }
        module_syntax(self.source, self.language)?;
        let lang = self.language;
        let (source, group) = match lang {
            Language::Wgsl => {
                let module = parse_wgsl(self.source)?;
                reserved(&module)?;
                let call = match &self.call {
                    Some(c) => c.clone(),
                    None => {
                        let name = self.function.as_deref().unwrap_or(entry.name);
                        default_call(&module, name, entry, lang)?
                    }
                };
                let source = format!("{}\n{}", self.source, probe(entry, lang, &call));
                let probed = parse_wgsl(&source).map_err(|e| call_error(&call, e))?;
                validate(&probed, &source).map_err(|e| result_error(&call, entry, lang, e))?;
                (source, free_group(&module)?)
            }
            Language::Glsl(stage) => {
                let prepared = prepare_glsl(self.source, stage);
                let module = parse_glsl(&prepared, stage, self.source)?;
                reserved(&module)?;
                let call = match &self.call {
                    Some(c) => c.clone(),
                    None => {
                        let name = self.function.as_deref().unwrap_or(entry.name);
                        default_call(&module, name, entry, lang)?
                    }
                };
                let probed_text = format!("{prepared}\n{}", probe(entry, lang, &call));
                let probed = parse_glsl(&probed_text, stage, self.source)
                    .map_err(|e| call_error(&call, e))?;
                let info =
                    validate(&probed, "").map_err(|e| result_error(&call, entry, lang, e))?;
                let wgsl = naga::back::wgsl::write_string(
                    &probed,
                    &info,
                    naga::back::wgsl::WriterFlags::empty(),
                )
                .map_err(|e| ShaderError::Parse {
                    language: "GLSL",
                    line: None,
                    message: format!("naga cannot write it as WGSL: {e}"),
                })?;
                (wgsl, free_group(&probed)?)
            }
        };
        let mut signature = Signature::new(PROBE, args, entry.output);
        signature.group = group;
        Ok(Custom {
            source: Cow::Owned(source),
            signature,
            reference: Box::new(move |r, u| {
                entry
                    .eval_slices::<f64>(r, u)
                    .map_or_else(|_| Vec::new(), |v| v[..entry.output.len()].to_vec())
            }),
            tolerance: self.tolerance.unwrap_or(entry.gpu_bound()),
            term: Some(entry.name),
        })
    }
}

/// Refuses the lines a module system adds, which neither naga front end reads.
fn module_syntax(source: &str, language: Language) -> Result<(), ShaderError> {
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

fn parse_wgsl(source: &str) -> Result<naga::Module, ShaderError> {
    naga::front::wgsl::parse_str(source).map_err(|e| ShaderError::Parse {
        language: "WGSL",
        line: e.location(source).map(|l| l.line_number),
        message: e.message().to_string(),
    })
}

fn validate(module: &naga::Module, source: &str) -> Result<naga::valid::ModuleInfo, ShaderError> {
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
fn call_error(call: &str, e: ShaderError) -> ShaderError {
    match e {
        ShaderError::Parse { message, .. } => ShaderError::Call {
            call: call.to_string(),
            message,
        },
        other => other,
    }
}

/// A failure of the probe's validation: a result of the wrong type said as such.
fn result_error(call: &str, entry: &Entry, language: Language, e: ShaderError) -> ShaderError {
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
        other => call_error(call, other),
    }
}

/// The GLSL to parse: one `#version 450`, the user's `main` renamed out of the way, and an
/// empty entry point for the stage (naga's GLSL front end needs one).
fn prepare_glsl(source: &str, stage: naga::ShaderStage) -> String {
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

fn parse_glsl(
    prepared: &str,
    stage: naga::ShaderStage,
    original: &str,
) -> Result<naga::Module, ShaderError> {
    naga::front::glsl::Frontend::default()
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
        })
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
fn reserved(module: &naga::Module) -> Result<(), ShaderError> {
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
        if name.starts_with(HARNESS_PREFIX) && !name.starts_with("refshade_harness_user_main") {
            return Err(ShaderError::Reserved { name });
        }
    }
    Ok(())
}

/// The first bind group (0 to 3) the source declares no binding in.
fn free_group(module: &naga::Module) -> Result<u32, ShaderError> {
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
fn default_call(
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
                    .take(12)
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
fn probe(entry: &Entry, language: Language, call: &str) -> String {
    match language {
        Language::Wgsl => {
            let params: Vec<String> = entry
                .args
                .iter()
                .map(|a| format!("{}: {}", a.name, a.shape.wgsl()))
                .collect();
            format!(
                "fn {PROBE}({}) -> {} {{\n    return {call};\n}}\n",
                params.join(", "),
                entry.output.wgsl()
            )
        }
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
