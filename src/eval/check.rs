//! A catalogue entry's WGSL twin checked in a number model, without a GPU: the same rows as
//! `refshade check` (the plan's domain rows, streamed, and the edge cases), each evaluated by
//! the naga IR evaluator and measured against the `f64` reference with the entry's GPU bound.
//! The report's `gpu`, `edges` and `hostile` columns are the model's; `cpu_f32` is the Rust
//! `f32` body, and `bit_identical` says on how many rows the model's result has the Rust
//! body's bits.

use super::rows::{CompileError, Compiled};
use super::{EvalError, Float};
use crate::catalogue::{Arg, Entry, Shape, Tolerance};
use crate::inputs::{owed, stream_inputs, Batch, HostilePolicy, Owed, Plan};
use crate::measure::evaluate;
use crate::report::{check_chunk_rows, DefectRows, FunctionReport, HostileReport, Tally};

/// Why a model check did not run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// The twin did not parse or validate.
    Compile(CompileError),
    /// A row could not be evaluated.
    Eval(EvalError),
    /// A user's reference returned another number of components than the result has.
    ReferenceLength {
        /// Components of the result.
        expected: usize,
        /// Components the reference returned.
        got: usize,
    },
}

impl core::fmt::Display for ModelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ModelError::Compile(e) => write!(f, "{e}"),
            ModelError::Eval(e) => write!(f, "{e}"),
            ModelError::ReferenceLength { expected, got } => write!(
                f,
                "the reference returned {got} value(s) for a row; the result has {expected}"
            ),
        }
    }
}

impl std::error::Error for ModelError {}

/// Every row of `batch` through `compiled` under `budget`, on every available core: each
/// row's result, `None` where its loops ran past the budget.
fn run_parallel<F: Float>(
    compiled: &Compiled,
    shapes: &[Shape],
    batch: &Batch,
    budget: u64,
) -> Result<Vec<Option<Vec<f32>>>, EvalError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per_thread = batch.len().div_ceil(threads).max(1);
    let parts: Vec<Result<Vec<Option<Vec<f32>>>, EvalError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..batch.len())
            .step_by(per_thread)
            .map(|first| {
                scope.spawn(move || {
                    (first..batch.len().min(first + per_thread))
                        .map(|i| match compiled.run_row::<F>(shapes, batch, i, budget) {
                            Ok(v) => Ok(Some(v)),
                            Err(EvalError::LoopBudget { .. }) => Ok(None),
                            Err(e) => Err(e),
                        })
                        .collect()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("an evaluator thread panicked"))
            .collect()
    });
    let mut out = Vec::new();
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// The name under which rows past the loop budget are left out of a model check's verdicts.
pub const PAST_THE_BUDGET: &str = "past-the-loop-budget";

/// Checks `entry`'s WGSL twin in the model `F` over `plan`'s domain rows, edge cases and
/// hostile table (as `plan.hostile` says), each call's loops under `budget` iterations: rows
/// past it are left out of the verdicts and counted under [`PAST_THE_BUDGET`] in the
/// report's `defects`. The report's `cpu_f32` is the Rust body's.
pub fn check_entry<F: Float>(
    entry: &Entry,
    plan: &Plan,
    budget: u64,
) -> Result<FunctionReport, ModelError> {
    let compiled = Compiled::entry(entry).map_err(ModelError::Compile)?;
    let measured = Measured {
        name: entry.name.to_string(),
        args: entry.args,
        components: entry.output.len(),
        tolerance: entry.gpu_bound(),
        cpu_tolerance: Some(entry.tolerance),
    };
    measured.run::<F>(&compiled, plan, budget, |batch| {
        let (reference, cpu) = evaluate(entry, batch);
        Ok((reference, Some(cpu)))
    })
}

/// Checks a user's shader ([`crate::intake::Custom`]: WGSL, or GLSL naga translated) in the
/// model `F`, as [`check_entry`] does, against its reference.
pub fn check_custom<F: Float>(
    custom: &crate::intake::Custom<'_>,
    plan: &Plan,
    budget: u64,
) -> Result<FunctionReport, ModelError> {
    let sig = &custom.signature;
    let compiled = Compiled::wgsl(&custom.source, &sig.name).map_err(ModelError::Compile)?;
    let measured = Measured {
        name: custom.term.map_or_else(|| sig.name.clone(), str::to_string),
        args: &sig.args,
        components: sig.output.len(),
        tolerance: custom.tolerance,
        cpu_tolerance: None,
    };
    measured.run::<F>(&compiled, plan, budget, |batch| {
        let mut reference = Vec::with_capacity(batch.len() * measured.components);
        for i in 0..batch.len() {
            let (r, u) = batch.row(i);
            let v = (custom.reference)(r, u);
            if v.len() != measured.components {
                return Err(ModelError::ReferenceLength {
                    expected: measured.components,
                    got: v.len(),
                });
            }
            reference.extend(v);
        }
        Ok((reference, None))
    })
}

/// What a model check measures: a function's name, arguments, result size and bounds.
struct Measured<'a> {
    name: String,
    args: &'a [Arg],
    components: usize,
    tolerance: Tolerance,
    cpu_tolerance: Option<Tolerance>,
}

impl Measured<'_> {
    /// The plan's rows through `compiled`, measured against `reference(batch)` (the `f64`
    /// reference, and the CPU `f32` results where there are some).
    fn run<F: Float>(
        &self,
        compiled: &Compiled,
        plan: &Plan,
        budget: u64,
        reference: impl Fn(&Batch) -> Result<(Vec<f64>, Option<Vec<f32>>), ModelError>,
    ) -> Result<FunctionReport, ModelError> {
        let shapes: Vec<Shape> = self.args.iter().map(|a| a.shape).collect();
        let os = self.components;
        let mut streamed = stream_inputs(self.args, plan);
        let chunk_rows = check_chunk_rows(
            crate::catalogue::real_slots(self.args),
            crate::catalogue::uint_slots(self.args),
            os,
        );
        let mut model = Tally::new(os, self.tolerance);
        let mut edges = Tally::new(os, self.tolerance);
        let mut cpu = self.cpu_tolerance.map(|t| Tally::new(os, t));
        let mut left_out = 0;
        let mut add = |tally: &mut Tally, first: usize, batch: &Batch| -> Result<(), ModelError> {
            let (reference, cpu32) = reference(batch)?;
            let results =
                run_parallel::<F>(compiled, &shapes, batch, budget).map_err(ModelError::Eval)?;
            let kept: Vec<usize> = (0..batch.len()).filter(|&i| results[i].is_some()).collect();
            left_out += batch.len() - kept.len();
            let values: Vec<f32> = results.into_iter().flatten().flatten().collect();
            tally.add(batch, first, &kept, &values, &reference, cpu32.as_deref());
            if let (Some(cpu), Some(cpu32)) = (&mut cpu, &cpu32) {
                let all: Vec<usize> = (0..batch.len()).collect();
                cpu.add(batch, first, &all, cpu32, &reference, None);
            }
            Ok(())
        };
        while let Some((first, chunk)) = streamed.domain.next_chunk(chunk_rows) {
            add(&mut model, first, &chunk)?;
        }
        add(&mut edges, streamed.domain.len(), &streamed.edges)?;
        let hostile = if plan.hostile == HostilePolicy::Skip {
            None
        } else {
            let batch = &streamed.hostile;
            let (reference, _) = reference(batch)?;
            let results =
                run_parallel::<F>(compiled, &shapes, batch, budget).map_err(ModelError::Eval)?;
            Some(self.hostile(batch, &results, &reference, plan.hostile, &mut left_out))
        };
        let mut report = FunctionReport {
            name: self.name.clone(),
            count: model.count() + edges.count(),
            tolerance: self.tolerance,
            gpu: Some(model.finish()),
            edges: Some(edges.finish()),
            cpu_f32: cpu.map(Tally::finish),
            hostile,
            defects: (left_out > 0)
                .then_some(DefectRows {
                    name: PAST_THE_BUDGET,
                    rows: left_out,
                })
                .into_iter()
                .collect(),
            ..FunctionReport::default()
        };
        report.settle();
        Ok(report)
    }

    /// The hostile table's verdict, as the GPU check gives it: rows with a non-finite input
    /// are owed nothing, ill-conditioned rows a finite result, the others the tolerance.
    fn hostile(
        &self,
        batch: &Batch,
        results: &[Option<Vec<f32>>],
        reference: &[f64],
        policy: HostilePolicy,
        left_out: &mut usize,
    ) -> HostileReport {
        let os = self.components;
        let mut values = vec![f32::NAN; batch.len() * os];
        let (mut finite, mut ill, mut exempt) = (Vec::new(), Vec::new(), 0);
        for i in 0..batch.len() {
            let Some(v) = &results[i] else {
                *left_out += 1;
                continue;
            };
            values[i * os..(i + 1) * os].copy_from_slice(v);
            match owed(self.args, batch.row(i).0) {
                Owed::Nothing => exempt += 1,
                Owed::Finite => ill.push(i),
                Owed::Tolerance => finite.push(i),
            }
        }
        let pick = |rows: &[usize]| -> Vec<f32> {
            rows.iter()
                .flat_map(|&i| values[i * os..(i + 1) * os].iter().copied())
                .collect()
        };
        let mut ill_tally = Tally::new(os, Tolerance::new(f64::INFINITY, f64::INFINITY));
        ill_tally.add(batch, 0, &ill, &pick(&ill), reference, None);
        let ill_report = ill_tally.finish();
        let mut errors = Tally::new(os, self.tolerance);
        errors.add(batch, 0, &finite, &pick(&finite), reference, None);
        HostileReport {
            errors: errors.finish(),
            exempt,
            exempt_ill_conditioned: ill.len(),
            ill_conditioned_nonfinite: ill_report.nonfinite,
            ill_conditioned_nonfinite_input: ill_report.nonfinite_input,
            counts: policy == HostilePolicy::Fail,
        }
    }
}
