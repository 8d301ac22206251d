//! Why a user's shader cannot be checked as given: one line each, naming what to change.

use core::fmt;

use crate::catalogue::NarrowError;
use crate::wrapper::HARNESS_PREFIX;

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
