//! A catalogue entry's WGSL twin checked in a number model, without a GPU: the same rows as
//! `refshade check` (the plan's domain rows, streamed, and the edge cases), each evaluated by
//! the naga IR evaluator and measured against the `f64` reference with the entry's GPU bound.
//! The report's `gpu`, `edges` and `hostile` columns are the model's; `cpu_f32` is the Rust
//! `f32` body, and `bit_identical` says on how many rows the model's result has the Rust
//! body's bits.

use super::rows::{CompileError, Compiled, Enclosure};
use super::{EvalError, Exact};
use crate::catalogue::{Arg, Entry, Shape, Tolerance};
use crate::inputs::{owed, stream_inputs, Batch, HostilePolicy, Owed, Plan};
use crate::measure::error_of;
use crate::measure::evaluate;
use crate::report::{
    check_chunk_rows, ConformantReport, DefectRows, FunctionReport, HostileReport, Tally,
};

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

/// `row(i)` for every row of `batch`, on every available core: each row's result, `None`
/// where its loops ran past the budget.
fn run_parallel<T: Send>(
    batch: &Batch,
    row: impl Fn(usize) -> Result<T, EvalError> + Sync,
) -> Result<Vec<Option<T>>, EvalError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per_thread = batch.len().div_ceil(threads).max(1);
    let row = &row;
    let parts: Vec<Result<Vec<Option<T>>, EvalError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..batch.len())
            .step_by(per_thread)
            .map(|first| {
                scope.spawn(move || {
                    (first..batch.len().min(first + per_thread))
                        .map(|i| match row(i) {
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

/// The number model a check runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// [`crate::eval::Exact`]: every operation correctly rounded.
    Exact,
    /// [`crate::eval::Exact`] for the verdicts an ideal machine gets, and
    /// [`crate::eval::Conformant`]'s intervals for what every conformant GPU gets
    /// ([`FunctionReport::conformant`]).
    Conformant,
}

impl Model {
    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Model::Exact => "exact",
            Model::Conformant => "conformant",
        }
    }
}

/// Checks `entry`'s WGSL twin in `model` over `plan`'s domain rows, edge cases and
/// hostile table (as `plan.hostile` says), each call's loops under `budget` iterations: rows
/// past it are left out of the verdicts and counted under [`PAST_THE_BUDGET`] in the
/// report's `defects`. The report's `cpu_f32` is the Rust body's.
pub fn check_entry(
    entry: &Entry,
    plan: &Plan,
    budget: u64,
    model: Model,
) -> Result<FunctionReport, ModelError> {
    let compiled = Compiled::entry(entry).map_err(ModelError::Compile)?;
    let measured = Measured {
        name: entry.name.to_string(),
        args: entry.args,
        components: entry.output.len(),
        tolerance: entry.gpu_bound(),
        cpu_tolerance: Some(entry.tolerance),
    };
    measured.run(&compiled, plan, budget, model, |batch| {
        let (reference, cpu) = evaluate(entry, batch);
        Ok((reference, Some(cpu)))
    })
}

/// Checks a user's shader ([`crate::intake::Custom`]: WGSL, or GLSL naga translated) in
/// `model`, as [`check_entry`] does, against its reference.
pub fn check_custom(
    custom: &crate::intake::Custom<'_>,
    plan: &Plan,
    budget: u64,
    model: Model,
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
    measured.run(&compiled, plan, budget, model, |batch| {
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

/// Runs a user's shader in the `exact` model on the first `rows` domain rows of `plan` and
/// its edges, each call's loops under `budget` iterations: the first error (a loop past the
/// budget, a resource or a construct the function uses that a check cannot give it),
/// before any GPU work, where a runaway loop would hang the device and a binding crash it.
pub fn preflight(
    custom: &crate::intake::Custom<'_>,
    plan: &Plan,
    rows: usize,
    budget: u64,
) -> Result<(), ModelError> {
    let sig = &custom.signature;
    let compiled = Compiled::wgsl(&custom.source, &sig.name).map_err(ModelError::Compile)?;
    let shapes: Vec<Shape> = sig.args.iter().map(|a| a.shape).collect();
    let few = Plan {
        count: rows.max(1),
        hostile: HostilePolicy::Skip,
        ..plan.clone()
    };
    let mut streamed = stream_inputs(&sig.args, &few);
    let mut batches = Vec::new();
    while let Some((_, chunk)) = streamed.domain.next_chunk(rows.max(1)) {
        batches.push(chunk);
    }
    batches.push(streamed.edges);
    for batch in &batches {
        for i in 0..batch.len() {
            compiled
                .run_row::<Exact>(&shapes, batch, i, budget)
                .map_err(ModelError::Eval)?;
        }
    }
    Ok(())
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
    fn run(
        &self,
        compiled: &Compiled,
        plan: &Plan,
        budget: u64,
        model: Model,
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
        let mut intervals =
            (model == Model::Conformant).then(|| Intervals::new(os, self.tolerance));
        let mut model = Tally::new(os, self.tolerance);
        let mut edges = Tally::new(os, self.tolerance);
        let mut cpu = self.cpu_tolerance.map(|t| Tally::new(os, t));
        let mut left_out = 0;
        let mut add = |tally: &mut Tally, first: usize, batch: &Batch| -> Result<(), ModelError> {
            let (reference, cpu32) = reference(batch)?;
            let results = run_parallel(batch, |i| {
                compiled.run_row::<Exact>(&shapes, batch, i, budget)
            })
            .map_err(ModelError::Eval)?;
            let kept: Vec<usize> = (0..batch.len()).filter(|&i| results[i].is_some()).collect();
            left_out += batch.len() - kept.len();
            let values: Vec<f32> = results.into_iter().flatten().flatten().collect();
            tally.add(batch, first, &kept, &values, &reference, cpu32.as_deref());
            if let Some(intervals) = &mut intervals {
                let budget = budget.min(crate::limits::CONFORMANT_LOOP_BUDGET);
                let mut enclosures = run_parallel(batch, |i| {
                    if kept.binary_search(&i).is_ok() {
                        compiled.enclose_row(&shapes, batch, i, budget).map(Some)
                    } else {
                        Ok(None)
                    }
                })
                .map_err(ModelError::Eval)?;
                // A kept row whose paths ran past the budget has no interval (None).
                let enclosures: Vec<Option<Enclosure>> = kept
                    .iter()
                    .map(|&i| enclosures[i].take().flatten())
                    .collect();
                intervals.add(batch, first, &kept, &values, &enclosures, &reference);
            }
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
            let results = run_parallel(batch, |i| {
                compiled.run_row::<Exact>(&shapes, batch, i, budget)
            })
            .map_err(ModelError::Eval)?;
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
            conformant: intervals.map(Intervals::finish),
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

/// The `conformant` model's tally: each row's interval against the tolerance, classed.
struct Intervals {
    components: usize,
    tolerance: Tolerance,
    errors: Tally,
    report: ConformantReport,
    worst_ulp: f64,
    blamed: Vec<(&'static str, usize)>,
}

impl Intervals {
    fn new(components: usize, tolerance: Tolerance) -> Intervals {
        Intervals {
            components,
            tolerance,
            errors: Tally::new(components, tolerance),
            report: ConformantReport::default(),
            worst_ulp: -1.0,
            blamed: Vec::new(),
        }
    }

    /// Whether every component of `values` is within the tolerance of `reference`.
    fn passes(&self, values: &[f64], reference: &[f64]) -> bool {
        values.iter().zip(reference).all(|(v, r)| {
            let (ulp, abs, _) = error_of(*v, *r);
            self.tolerance.admits(ulp, abs)
        })
    }

    /// Rows `rows` of `batch`: their exact results `exact` and their enclosures, one for
    /// each of `rows`; `reference` holds every row of `batch`.
    fn add(
        &mut self,
        batch: &Batch,
        first: usize,
        rows: &[usize],
        exact: &[f32],
        enclosures: &[Option<Enclosure>],
        reference: &[f64],
    ) {
        let os = self.components;
        let mut farthest = Vec::with_capacity(rows.len() * os);
        let mut measured = Vec::with_capacity(rows.len());
        for (k, (&row, e)) in rows.iter().zip(enclosures).enumerate() {
            let Some(e) = e else {
                self.report.past_budget += 1;
                continue;
            };
            measured.push(row);
            let want = &reference[row * os..(row + 1) * os];
            let point: Vec<f64> = exact[k * os..(k + 1) * os]
                .iter()
                .map(|x| f64::from(*x))
                .collect();
            let far: Vec<f64> = (0..os)
                .map(|c| match e.bounds.get(c) {
                    Some(&(lo, hi)) if lo.is_finite() && hi.is_finite() => {
                        let (lo, hi) = (f64::from(lo), f64::from(hi));
                        if (lo - want[c]).abs() > (hi - want[c]).abs() {
                            lo
                        } else {
                            hi
                        }
                    }
                    _ => f64::NAN,
                })
                .collect();
            let inside = (0..os).all(|c| match e.bounds.get(c) {
                Some(&(lo, hi)) => {
                    let x = exact[k * os + c];
                    x.is_nan() || (lo <= x && x <= hi) || !(lo.is_finite() && hi.is_finite())
                }
                None => true,
            });
            self.report.exact_outside += usize::from(!inside);
            let blame = e.blame.map_or("correct rounding", |b| b.op);
            if !self.passes(&point, want) {
                self.report.fails += 1;
            } else if self.passes(&far, want) {
                self.report.every += 1;
            } else {
                self.report.may_fail += 1;
                match self.blamed.iter_mut().find(|(op, _)| *op == blame) {
                    Some((_, n)) => *n += 1,
                    None => self.blamed.push((blame, 1)),
                }
            }
            let ulp = far
                .iter()
                .zip(want)
                .map(|(v, r)| error_of(*v, *r).0)
                .fold(0.0, f64::max);
            let ulp = if ulp.is_nan() { f64::INFINITY } else { ulp };
            if ulp > self.worst_ulp {
                self.worst_ulp = ulp;
                self.report.worst_bounds = e.bounds.clone();
                self.report.worst_blame = Some(blame.to_string());
            }
            farthest.extend(far.iter().map(|x| *x as f32));
        }
        self.errors
            .add(batch, first, &measured, &farthest, reference, None);
    }

    fn finish(self) -> ConformantReport {
        let mut blamed: Vec<(String, usize)> = self
            .blamed
            .into_iter()
            .map(|(op, n)| (op.to_string(), n))
            .collect();
        blamed.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        ConformantReport {
            errors: self.errors.finish(),
            blamed,
            ..self.report
        }
    }
}
