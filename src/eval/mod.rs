//! An evaluator of naga IR (feature `eval`): runs one function of a validated
//! [`naga::Module`] on given arguments in a number model ([`number`]), without a GPU.
//!
//! It takes what shading functions are made of: scalars, vectors, matrices, structs and
//! arrays by value, pointer parameters to function-local storage (glslang's HLSL and SPIR-V
//! output passes them), local variables, `if`, `switch`, `loop` with `break`, `continue` and
//! `break if`, calls, and WGSL's numeric, integer and bit builtins. A loop runs under an
//! iteration budget shared by the whole call ([`Evaluator::with_budget`]): a runaway loop is an
//! error naming the function and the budget, never a hang. Textures, samplers, atomics,
//! barriers, derivatives and global variables other than constants are refused with one line
//! naming the construct and the function.
//!
//! [`rows`] runs a catalogue entry's WGSL twin over a batch of rows, as the GPU harness does.

use core::fmt;

mod builtins;
pub mod check;
pub mod conformant;
pub mod number;
mod paths;
pub mod rows;
mod run;
mod values;

pub use conformant::Conformant;
pub use number::{Exact, Float};
pub use paths::TooManyPaths;
pub use run::{Evaluator, MAX_CALL_DEPTH};

/// A value of the evaluated program: `f32`s in the model `F`, integers and booleans exactly.
#[derive(Clone, Debug, PartialEq)]
pub enum Value<F> {
    /// An `f32`.
    F32(F),
    /// An `i32`.
    I32(i32),
    /// A `u32`.
    U32(u32),
    /// A `bool`.
    Bool(bool),
    /// A vector, a matrix (its columns), a struct (its members) or an array (its elements).
    Composite(Vec<Value<F>>),
    /// A pointer into a local variable of a frame of the call stack.
    Pointer(Place),
}

/// Where a pointer points: a local variable of one frame, and the path of member and element
/// indices inside it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Place {
    pub(crate) frame: usize,
    pub(crate) local: usize,
    pub(crate) path: Vec<usize>,
}

impl<F: Float> Value<F> {
    /// A vector of `f32`s.
    pub fn vector(xs: &[f32]) -> Value<F> {
        Value::Composite(xs.iter().map(|x| Value::F32(F::from_f32(*x))).collect())
    }

    /// The value's `f32`s in order (a vector's components, a matrix's columns one after the
    /// other; integers as `f32`), or `None` for a value holding a pointer.
    pub fn flatten(&self) -> Option<Vec<f32>> {
        let mut out = Vec::new();
        self.flatten_into(&mut out).then_some(out)
    }

    /// The value's lowest and highest `f32`s in the order of [`Value::flatten`] (each value
    /// twice in a model of points), or `None` for a value holding a pointer.
    pub fn bounds(&self) -> Option<Vec<(f32, f32)>> {
        let mut out = Vec::new();
        self.each_float(&mut |x| out.push(x)).then_some(out)
    }

    fn each_float(&self, out: &mut impl FnMut((f32, f32))) -> bool {
        match self {
            Value::F32(x) => out(x.bounds()),
            Value::I32(x) => out((*x as f32, *x as f32)),
            Value::U32(x) => out((*x as f32, *x as f32)),
            Value::Bool(b) => out((f32::from(u8::from(*b)), f32::from(u8::from(*b)))),
            Value::Composite(parts) => return parts.iter().all(|p| p.each_float(out)),
            Value::Pointer(_) => return false,
        }
        true
    }

    fn flatten_into(&self, out: &mut Vec<f32>) -> bool {
        match self {
            Value::F32(x) => out.push(x.to_f32()),
            Value::I32(x) => out.push(*x as f32),
            Value::U32(x) => out.push(*x as f32),
            Value::Bool(b) => out.push(f32::from(u8::from(*b))),
            Value::Composite(parts) => return parts.iter().all(|p| p.flatten_into(out)),
            Value::Pointer(_) => return false,
        }
        true
    }
}

/// Why an evaluation did not return a value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// The module has no function of that name.
    NoFunction {
        /// The name asked for.
        name: String,
        /// The functions it has.
        available: Vec<String>,
    },
    /// The arguments do not fit the function's parameters.
    Arguments {
        /// The function.
        function: String,
        /// What is wrong.
        message: String,
    },
    /// A construct the evaluator does not run (a texture, an atomic, a derivative, …).
    Unsupported {
        /// The construct.
        construct: String,
        /// The function that uses it.
        function: String,
    },
    /// The loops of one call ran more iterations than the budget.
    LoopBudget {
        /// The function whose loop passed it.
        function: String,
        /// The budget.
        budget: u64,
    },
    /// Calls nested deeper than [`MAX_CALL_DEPTH`].
    CallDepth {
        /// The function whose call passed it.
        function: String,
    },
    /// The model could not decide a comparison or a conversion (see [`number::Undecided`]).
    Undecided {
        /// The function.
        function: String,
        /// What could not be decided.
        what: &'static str,
    },
    /// The IR is not what a validated module holds (an index out of range, a type mismatch).
    Invalid {
        /// The function.
        function: String,
        /// What was found.
        message: String,
    },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::NoFunction { name, available } => write!(
                f,
                "no function '{name}' in the module; it has: {}",
                available.join(", ")
            ),
            EvalError::Arguments { function, message } => write!(f, "{function}: {message}"),
            EvalError::Unsupported {
                construct,
                function,
            } => write!(
                f,
                "{function} uses {construct}, which the evaluator does not run (it evaluates \
                 pure functions of their arguments)"
            ),
            EvalError::LoopBudget { function, budget } => write!(
                f,
                "{function}: its loops ran past the budget of {budget} iterations in one call"
            ),
            EvalError::CallDepth { function } => write!(
                f,
                "{function}: calls nested deeper than {}",
                run::MAX_CALL_DEPTH
            ),
            EvalError::Undecided { function, what } => {
                write!(f, "{function}: the number model cannot decide {what}")
            }
            EvalError::Invalid { function, message } => {
                write!(f, "{function}: not a validated module: {message}")
            }
        }
    }
}

impl std::error::Error for EvalError {}

/// The builtins a function calls, its callees' included, that WGSL gives an accuracy of
/// their own beyond correct rounding (`exp2`, `pow`, `sin`, `inverseSqrt`, …): where the
/// `exact` model rounds an `f64` evaluation, and where a Rust `f32` body's libm may differ
/// from it in the last bit.
pub fn transcendentals(
    module: &naga::Module,
    function: naga::Handle<naga::Function>,
) -> Vec<naga::MathFunction> {
    use naga::MathFunction as M;
    let mut found = Vec::new();
    let mut seen = vec![function];
    let mut next = vec![function];
    while let Some(h) = next.pop() {
        let f = &module.functions[h];
        for (_, e) in f.expressions.iter() {
            if let naga::Expression::Math { fun, .. } = e {
                let costly = matches!(
                    fun,
                    M::Exp
                        | M::Exp2
                        | M::Log
                        | M::Log2
                        | M::Pow
                        | M::Sin
                        | M::Cos
                        | M::Tan
                        | M::Asin
                        | M::Acos
                        | M::Atan
                        | M::Atan2
                        | M::Sinh
                        | M::Cosh
                        | M::Tanh
                        | M::Asinh
                        | M::Acosh
                        | M::Atanh
                        | M::InverseSqrt
                );
                if costly && !found.contains(fun) {
                    found.push(*fun);
                }
            }
            if let naga::Expression::CallResult(callee) = e {
                if !seen.contains(callee) {
                    seen.push(*callee);
                    next.push(*callee);
                }
            }
        }
        calls_in(&f.body, &mut |callee| {
            if !seen.contains(&callee) {
                seen.push(callee);
                next.push(callee);
            }
        });
    }
    found
}

fn calls_in(block: &naga::Block, each: &mut impl FnMut(naga::Handle<naga::Function>)) {
    for s in block.iter() {
        match s {
            naga::Statement::Call { function, .. } => each(*function),
            naga::Statement::Block(b) => calls_in(b, each),
            naga::Statement::If { accept, reject, .. } => {
                calls_in(accept, each);
                calls_in(reject, each);
            }
            naga::Statement::Switch { cases, .. } => {
                for c in cases {
                    calls_in(&c.body, each);
                }
            }
            naga::Statement::Loop {
                body, continuing, ..
            } => {
                calls_in(body, each);
                calls_in(continuing, each);
            }
            _ => {}
        }
    }
}
