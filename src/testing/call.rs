//! A BRDF as a call: `name(n_dot_v, n_dot_l, n_dot_h, v_dot_h, 0.5, vec3(0.04))`, each
//! argument a quantity of the shading geometry or a constant. The same call binds a
//! catalogue function ([`catalogue_brdf`]) and a user's WGSL function (`testing::gpu`).

use std::fmt;

use glam::DVec3;

use super::Geometry;
use crate::catalogue::{self, Shape};

/// A quantity of the shading geometry a call can pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// n·v.
    NDotV,
    /// n·l.
    NDotL,
    /// n·h.
    NDotH,
    /// v·h.
    VDotH,
    /// l·h (equal to v·h).
    LDotH,
    /// The normal, +Z in the local frame.
    N,
    /// The view direction.
    V,
    /// The light direction.
    L,
    /// The half vector.
    H,
}

impl Quantity {
    /// Every quantity, in the order a generated probe takes them.
    pub const ALL: [Quantity; 9] = [
        Quantity::NDotV,
        Quantity::NDotL,
        Quantity::NDotH,
        Quantity::VDotH,
        Quantity::LDotH,
        Quantity::N,
        Quantity::V,
        Quantity::L,
        Quantity::H,
    ];

    /// Its name in a call (the catalogue's argument name).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::NDotV => "n_dot_v",
            Quantity::NDotL => "n_dot_l",
            Quantity::NDotH => "n_dot_h",
            Quantity::VDotH => "v_dot_h",
            Quantity::LDotH => "l_dot_h",
            Quantity::N => "n",
            Quantity::V => "v",
            Quantity::L => "l",
            Quantity::H => "h",
        }
    }

    /// A cosine or a vector.
    pub fn shape(self) -> Shape {
        match self {
            Quantity::N | Quantity::V | Quantity::L | Quantity::H => Shape::Vec3,
            _ => Shape::Scalar,
        }
    }

    /// Its value in `g`, as reals (one for a cosine, three for a vector).
    pub fn value(self, g: &Geometry) -> impl Iterator<Item = f64> {
        let (components, n) = match self {
            Quantity::NDotV => ([g.n_dot_v, 0.0, 0.0], 1),
            Quantity::NDotL => ([g.n_dot_l, 0.0, 0.0], 1),
            Quantity::NDotH => ([g.n_dot_h, 0.0, 0.0], 1),
            Quantity::VDotH | Quantity::LDotH => ([g.v_dot_h, 0.0, 0.0], 1),
            Quantity::N => (g.n.to_array(), 3),
            Quantity::V => (g.v.to_array(), 3),
            Quantity::L => (g.l.to_array(), 3),
            Quantity::H => (g.h.to_array(), 3),
        };
        components.into_iter().take(n)
    }

    fn from_name(name: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == name)
    }
}

/// One argument of a call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    /// A quantity of the geometry.
    Quantity(Quantity),
    /// A scalar constant.
    Scalar(f64),
    /// A vec3 constant (`vec3(x)` splats).
    Vector(DVec3),
}

impl Operand {
    /// Its shape.
    pub fn shape(&self) -> Shape {
        match self {
            Operand::Quantity(q) => q.shape(),
            Operand::Scalar(_) => Shape::Scalar,
            Operand::Vector(_) => Shape::Vec3,
        }
    }
}

/// A parsed call `function(operand, ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct BrdfCall {
    /// The function called.
    pub function: String,
    /// Its arguments.
    pub operands: Vec<Operand>,
}

/// Why a call cannot be made.
#[derive(Clone, Debug, PartialEq)]
pub enum CallError {
    /// The text is not `name(arg, ...)`.
    Syntax {
        /// The call as given.
        call: String,
        /// What is wrong.
        message: String,
    },
    /// A catalogue call names no catalogue function.
    UnknownFunction {
        /// The name.
        name: String,
    },
    /// A catalogue call with the wrong number of arguments.
    Arity {
        /// The function.
        function: &'static str,
        /// Its parameters, `name: type`.
        expected: String,
        /// Arguments given.
        got: usize,
    },
    /// An argument of the wrong shape for its parameter.
    Shape {
        /// The function.
        function: String,
        /// The parameter's name.
        param: String,
        /// The shape it takes.
        expected: &'static str,
        /// The shape given.
        got: &'static str,
    },
    /// A function whose result is not a scalar or a vec3.
    Result {
        /// The function.
        function: String,
        /// Its result type.
        got: &'static str,
    },
}

impl fmt::Display for CallError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CallError::Syntax { call, message } => {
                write!(f, "cannot read the call `{call}`: {message}")
            }
            CallError::UnknownFunction { name } => {
                write!(
                    f,
                    "no catalogue function is named {name} (see `refshade list`)"
                )
            }
            CallError::Arity {
                function,
                expected,
                got,
            } => {
                write!(f, "{function} takes ({expected}), {got} arguments given")
            }
            CallError::Shape {
                function,
                param,
                expected,
                got,
            } => {
                write!(
                    f,
                    "{function}'s {param} is a {expected}, the call gives a {got}"
                )
            }
            CallError::Result { function, got } => {
                write!(
                    f,
                    "{function} returns {got}; a BRDF returns f32 or vec3<f32>"
                )
            }
        }
    }
}

impl std::error::Error for CallError {}

/// Splits `text` at top-level commas.
fn split_arguments(text: &str) -> Vec<&str> {
    let (mut depth, mut start, mut out) = (0i32, 0, Vec::new());
    for (i, c) in text.char_indices() {
        match c {
            '(' | '<' => depth += 1,
            ')' | '>' => depth -= 1,
            ',' if depth == 0 => {
                out.push(text[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(text[start..].trim());
    out
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn parse_number(s: &str) -> Option<f64> {
    let s = s.trim().trim_end_matches('f');
    s.parse::<f64>().ok().filter(|x| x.is_finite())
}

fn parse_operand(call: &str, text: &str) -> Result<Operand, CallError> {
    let syntax = |message: String| CallError::Syntax {
        call: call.to_string(),
        message,
    };
    if let Some(q) = Quantity::from_name(text) {
        return Ok(Operand::Quantity(q));
    }
    if let Some(x) = parse_number(text) {
        return Ok(Operand::Scalar(x));
    }
    for head in ["vec3<f32>(", "vec3f(", "vec3("] {
        if let Some(inner) = text.strip_prefix(head).and_then(|t| t.strip_suffix(')')) {
            let parts: Option<Vec<f64>> = split_arguments(inner)
                .into_iter()
                .map(parse_number)
                .collect();
            return match parts.as_deref() {
                Some([x]) => Ok(Operand::Vector(DVec3::splat(*x))),
                Some([x, y, z]) => Ok(Operand::Vector(DVec3::new(*x, *y, *z))),
                _ => Err(syntax(format!(
                    "`{text}` is not a vec3 of one or three numbers"
                ))),
            };
        }
    }
    let names: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
    Err(syntax(format!(
        "`{text}` is neither a number, a vec3(...) of numbers, nor one of {}",
        names.join(", ")
    )))
}

/// A number as a WGSL `f32` literal.
fn wgsl_number(x: f64) -> String {
    let s = format!("{:?}", x as f32);
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

impl BrdfCall {
    /// Parses `name(arg, ...)`; each argument is a quantity (`n_dot_v`, `n_dot_l`, `n_dot_h`,
    /// `v_dot_h`, `l_dot_h`, `n`, `v`, `l`, `h`), a number, or `vec3(x, y, z)` / `vec3(x)`.
    pub fn parse(text: &str) -> Result<BrdfCall, CallError> {
        let call = text.trim();
        let syntax = |message: &str| CallError::Syntax {
            call: call.to_string(),
            message: message.to_string(),
        };
        let open = call
            .find('(')
            .ok_or_else(|| syntax("expected name(arguments)"))?;
        let inner = call[open + 1..]
            .strip_suffix(')')
            .ok_or_else(|| syntax("expected a closing `)`"))?;
        let function = call[..open].trim();
        if !is_identifier(function) {
            return Err(syntax("the function's name is not an identifier"));
        }
        let operands = if inner.trim().is_empty() {
            Vec::new()
        } else {
            split_arguments(inner)
                .into_iter()
                .map(|a| parse_operand(call, a))
                .collect::<Result<_, _>>()?
        };
        Ok(BrdfCall {
            function: function.to_string(),
            operands,
        })
    }

    /// The quantities the call uses, in [`Quantity::ALL`]'s order.
    pub fn quantities(&self) -> Vec<Quantity> {
        Quantity::ALL
            .into_iter()
            .filter(|q| self.operands.contains(&Operand::Quantity(*q)))
            .collect()
    }

    /// The call in WGSL, with the quantities by name and the constants as literals.
    pub fn wgsl(&self) -> String {
        let args: Vec<String> = self
            .operands
            .iter()
            .map(|o| match o {
                Operand::Quantity(q) => q.name().to_string(),
                Operand::Scalar(x) => wgsl_number(*x),
                Operand::Vector(v) => {
                    format!(
                        "vec3<f32>({}, {}, {})",
                        wgsl_number(v.x),
                        wgsl_number(v.y),
                        wgsl_number(v.z)
                    )
                }
            })
            .collect();
        format!("{}({})", self.function, args.join(", "))
    }
}

pub use crate::limits::MAX_REALS;

/// A catalogue function as a BRDF closure `f(v, l) -> RGB` in the local frame: `call` names
/// it and binds each argument (for example
/// `brdf_metallic_roughness(vec3(0.9), 0.0, 0.5, n_dot_v, n_dot_l, n_dot_h, v_dot_h)`). It is
/// evaluated in `f64`; a scalar result is splatted.
pub fn catalogue_brdf(call: &str) -> Result<impl Fn(DVec3, DVec3) -> DVec3, CallError> {
    let call = BrdfCall::parse(call)?;
    let entry = catalogue::find(&call.function).map_err(|_| CallError::UnknownFunction {
        name: call.function.clone(),
    })?;
    if call.operands.len() != entry.args.len() {
        return Err(CallError::Arity {
            function: entry.name,
            expected: entry.wgsl_params(),
            got: call.operands.len(),
        });
    }
    for (o, a) in call.operands.iter().zip(entry.args) {
        let fits = o.shape() == a.shape
            || (a.shape == Shape::Uint
                && matches!(o, Operand::Scalar(x) if *x >= 0.0 && x.fract() == 0.0));
        if !fits {
            return Err(CallError::Shape {
                function: entry.name.to_string(),
                param: a.name.to_string(),
                expected: a.shape.wgsl(),
                got: o.shape().wgsl(),
            });
        }
    }
    if !matches!(entry.output, Shape::Scalar | Shape::Vec3) {
        return Err(CallError::Result {
            function: entry.name.to_string(),
            got: entry.output.wgsl(),
        });
    }
    // The constants in place once; each call writes only the quantities, into buffers on
    // the stack (the catalogue's widest function takes 30 reals and 2 integers).
    let (mut reals, mut uints) = (Vec::new(), Vec::new());
    let mut slots = Vec::new();
    for (o, a) in call.operands.iter().zip(entry.args) {
        match o {
            Operand::Quantity(q) => {
                slots.push((reals.len(), *q));
                reals.extend(std::iter::repeat_n(0.0, a.shape.len()));
            }
            Operand::Scalar(x) if a.shape == Shape::Uint => uints.push(*x as u32),
            Operand::Scalar(x) => reals.push(*x),
            Operand::Vector(d) => reals.extend(d.to_array()),
        }
    }
    // A property of the static catalogue (tests/testing.rs checks every entry), not of the call.
    assert!(
        reals.len() <= MAX_REALS,
        "{} takes more than {MAX_REALS} reals",
        entry.name
    );
    let mut template = [0.0f64; MAX_REALS];
    template[..reals.len()].copy_from_slice(&reals);
    let len = reals.len();
    Ok(move |v: DVec3, l: DVec3| {
        let g = Geometry::local(v, l);
        let mut row = template;
        for &(at, q) in &slots {
            for (k, x) in q.value(&g).enumerate() {
                row[at + k] = x;
            }
        }
        match entry.eval_slices::<f64>(&row[..len], &uints) {
            Ok(out) if entry.output == Shape::Vec3 => DVec3::from_array(out),
            Ok(out) => DVec3::splat(out[0]),
            Err(_) => DVec3::NAN,
        }
    })
}
