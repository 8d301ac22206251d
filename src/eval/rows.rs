//! A WGSL function over a batch of rows, as the GPU harness runs it: each row's reals as
//! `f32` (vectors composed from consecutive slots), its integers as `u32`, the result
//! flattened, [`Shape::len`] components a row.

use naga::{Function, Handle};

use super::conformant::{worst_blame, Blame};
use super::paths::every_path;
use super::{Conformant, EvalError, Evaluator, Float, Value};
use crate::catalogue::{Entry, Shape};
use crate::inputs::Batch;

/// A parsed and validated module with one function of it to run.
pub struct Compiled {
    module: naga::Module,
    function: Handle<Function>,
}

/// One row in the `conformant` model ([`Compiled::enclose_row`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Enclosure {
    /// Each component's lowest and highest value; empty where the paths were too many to
    /// follow (the row may be anything).
    pub bounds: Vec<(f32, f32)>,
    /// The operation whose allowance was widest on the way (or that made a value anything).
    pub blame: Option<Blame>,
    /// Paths of undecided comparisons followed.
    pub paths: usize,
}

/// Why a source could not be made ready to evaluate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompileError(pub String);

impl core::fmt::Display for CompileError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CompileError {}

impl Compiled {
    /// `function` of the WGSL `source`, parsed and validated by naga.
    pub fn wgsl(source: &str, function: &str) -> Result<Compiled, CompileError> {
        let module = naga::front::wgsl::parse_str(source)
            .map_err(|e| CompileError(e.emit_to_string(source)))?;
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .map_err(|e| CompileError(e.emit_to_string(source)))?;
        let handle = Evaluator::new(&module)
            .function(function)
            .map_err(|e| CompileError(e.to_string()))?;
        Ok(Compiled {
            module,
            function: handle,
        })
    }

    /// A catalogue entry's WGSL twin (its module composed with its dependencies).
    pub fn entry(entry: &Entry) -> Result<Compiled, CompileError> {
        Compiled::wgsl(&crate::wgsl::compose(&[entry.module]), entry.name)
    }

    /// The module.
    pub fn module(&self) -> &naga::Module {
        &self.module
    }

    /// The function's value on row `i` of `batch`, whose arguments have the shapes `args`,
    /// in the model `F`, its loops under `budget` iterations.
    fn call_row<F: Float>(
        &self,
        args: &[Shape],
        batch: &Batch,
        i: usize,
        budget: u64,
    ) -> Result<(Value<F>, u64), EvalError> {
        let (reals, uints) = batch.row(i);
        let (mut r, mut u) = (reals.iter(), uints.iter());
        let mut real = || Value::F32(F::from_f32(r.next().copied().unwrap_or(0.0) as f32));
        let values = args
            .iter()
            .map(|shape| match shape {
                Shape::Scalar => real(),
                Shape::Vec2 => Value::Composite(vec![real(), real()]),
                Shape::Vec3 => Value::Composite(vec![real(), real(), real()]),
                Shape::Uint => Value::U32(u.next().copied().unwrap_or(0)),
            })
            .collect();
        let (v, iterations) = Evaluator::new(&self.module)
            .with_budget(budget)
            .call_counting::<F>(self.function, values)?;
        Ok((v.ok_or_else(|| self.no_numbers())?, iterations))
    }

    fn no_numbers(&self) -> EvalError {
        EvalError::Invalid {
            function: self.module.functions[self.function]
                .name
                .clone()
                .unwrap_or_default(),
            message: "no result of numbers".into(),
        }
    }

    /// Runs the function on row `i` of `batch`, whose arguments have the shapes `args`, in
    /// the model `F`, its loops under `budget` iterations: the result's components, integers
    /// as `f32`.
    pub fn run_row<F: Float>(
        &self,
        args: &[Shape],
        batch: &Batch,
        i: usize,
        budget: u64,
    ) -> Result<Vec<f32>, EvalError> {
        self.call_row::<F>(args, batch, i, budget)?
            .0
            .flatten()
            .ok_or_else(|| self.no_numbers())
    }

    /// Row `i` of `batch` in the `conformant` model: for each component, the interval that
    /// holds what every conformant implementation returns, over every way its undecided
    /// comparisons can go (at most [`crate::limits::CONFORMANT_PATHS`] of them; past that,
    /// anything). The paths share `budget`: a row costs at most the loop iterations of one
    /// call, however many ways it goes.
    pub fn enclose_row(
        &self,
        args: &[Shape],
        batch: &Batch,
        i: usize,
        budget: u64,
    ) -> Result<Enclosure, EvalError> {
        let mut left = budget;
        let runs = every_path(crate::limits::CONFORMANT_PATHS, || {
            match self.call_row::<Conformant>(args, batch, i, left) {
                Ok((v, used)) => {
                    left -= used;
                    Ok(v)
                }
                Err(e) => {
                    // One path past the budget puts the row past it: the others stop at once.
                    left = 0;
                    Err(e)
                }
            }
        });
        let Ok(runs) = runs else {
            return Ok(Enclosure {
                bounds: Vec::new(),
                blame: Some(Blame {
                    op: "comparisons the model cannot decide, on more paths than it follows",
                    ulps: f32::INFINITY,
                }),
                paths: crate::limits::CONFORMANT_PATHS,
            });
        };
        let paths = runs.len();
        let mut out = Enclosure {
            bounds: Vec::new(),
            blame: None,
            paths,
        };
        for run in runs {
            let v = run?;
            out.blame = worst_blame(&v, out.blame);
            let b = v.bounds().ok_or_else(|| self.no_numbers())?;
            if out.bounds.is_empty() {
                out.bounds = b;
            } else {
                for (o, (lo, hi)) in out.bounds.iter_mut().zip(b) {
                    *o = (o.0.min(lo), o.1.max(hi));
                }
            }
        }
        Ok(out)
    }

    /// [`Compiled::run_row`] on every row under [`crate::limits::EVAL_LOOP_BUDGET`],
    /// flattened.
    pub fn run_batch<F: Float>(
        &self,
        args: &[Shape],
        batch: &Batch,
    ) -> Result<Vec<f32>, EvalError> {
        let mut out = Vec::new();
        for i in 0..batch.len() {
            out.extend(self.run_row::<F>(args, batch, i, crate::limits::EVAL_LOOP_BUDGET)?);
        }
        Ok(out)
    }
}

impl Compiled {
    /// [`crate::eval::transcendentals`] of the function.
    pub fn transcendentals(&self) -> Vec<naga::MathFunction> {
        super::transcendentals(&self.module, self.function)
    }
}
