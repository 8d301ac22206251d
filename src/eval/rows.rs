//! A WGSL function over a batch of rows, as the GPU harness runs it: each row's reals as
//! `f32` (vectors composed from consecutive slots), its integers as `u32`, the result
//! flattened, [`Shape::len`] components a row.

use naga::{Function, Handle};

use super::{EvalError, Evaluator, Float, Value};
use crate::catalogue::{Entry, Shape};
use crate::inputs::Batch;

/// A parsed and validated module with one function of it to run.
pub struct Compiled {
    module: naga::Module,
    function: Handle<Function>,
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
        let result = Evaluator::new(&self.module)
            .with_budget(budget)
            .call::<F>(self.function, values)?;
        let function = || {
            self.module.functions[self.function]
                .name
                .clone()
                .unwrap_or_default()
        };
        result
            .and_then(|v| v.flatten())
            .ok_or_else(|| EvalError::Invalid {
                function: function(),
                message: "no result of numbers".into(),
            })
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
