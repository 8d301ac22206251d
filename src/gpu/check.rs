//! One function through every path of a plan, measured against its reference: a catalogue
//! entry, or a user's WGSL function with a Rust reference.

use super::{Gpu, GpuError};
use crate::catalogue::{Entry, Tolerance};
use crate::inputs::{plan_inputs, Batch, Plan};
use crate::measure::evaluate;
use crate::report::{cpu_report, ErrorReport, FunctionReport};
use crate::wgsl;
use crate::wrapper::Signature;

/// A reference implementation: one row's flattened reals and integers in, the result's
/// components out.
pub type Reference = dyn Fn(&[f64], &[u32]) -> Vec<f64>;

/// A user's WGSL function and the Rust reference it is checked against.
pub struct Custom<'a> {
    /// WGSL source that defines the function (and whatever it calls).
    pub source: &'a str,
    /// The function's name, arguments (with domains) and result type.
    pub signature: Signature,
    /// The reference: flattened reals and integers of one row in, the result's components
    /// out (an `f64` implementation, for instance).
    pub reference: &'a Reference,
    /// The bound on the GPU's error against the reference.
    pub tolerance: Tolerance,
}

impl Gpu {
    /// Runs one catalogue entry through every path of `plan` and measures it.
    pub fn check_entry(&self, entry: &Entry, plan: &Plan) -> Result<FunctionReport, GpuError> {
        let (batch, hostile) = plan_inputs(entry.args, plan);
        let library = wgsl::compose(&[entry.module]);
        let sig = Signature::of(entry);
        let (reference, cpu) = evaluate(entry, &batch);
        let mut report = cpu_report(entry, &batch, &reference, &cpu);
        report.tolerance = entry.gpu_bound();
        self.measure_paths(
            &library,
            &sig,
            &batch,
            &hostile,
            &reference,
            Some(&cpu),
            plan,
            &mut report,
        )?;
        Ok(report)
    }

    /// Checks a user's WGSL function against their Rust reference, the same way.
    pub fn check_custom(
        &self,
        custom: &Custom<'_>,
        plan: &Plan,
    ) -> Result<FunctionReport, GpuError> {
        let sig = &custom.signature;
        let (batch, hostile) = plan_inputs(&sig.args, plan);
        let os = sig.output.len();
        let mut reference = Vec::with_capacity(batch.len() * os);
        for i in 0..batch.len() {
            let (r, u) = batch.row(i);
            let mut v = (custom.reference)(r, u);
            v.resize(os, f64::NAN);
            reference.extend(v);
        }
        let mut report = FunctionReport {
            name: sig.name.clone(),
            count: batch.len(),
            tolerance: custom.tolerance,
            pass: true,
            ..FunctionReport::default()
        };
        self.measure_paths(
            custom.source,
            sig,
            &batch,
            &hostile,
            &reference,
            None,
            plan,
            &mut report,
        )?;
        Ok(report)
    }

    #[allow(clippy::too_many_arguments)]
    fn measure_paths(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
        hostile: &Batch,
        reference: &[f64],
        cpu: Option<&[f32]>,
        plan: &Plan,
        report: &mut FunctionReport,
    ) -> Result<(), GpuError> {
        let os = sig.output.len();
        let all: Vec<usize> = (0..batch.len()).collect();
        // GPUs flush subnormals to zero: a subnormal reference admits an error of the
        // smallest normal f32.
        let tolerance = Tolerance::new(
            report.tolerance.ulp,
            report.tolerance.abs.max(f32::MIN_POSITIVE as f64),
        );
        let (values, timing) = self.run_compute(library, sig, batch)?;
        let gpu = ErrorReport::measure(batch, &all, os, &values, reference, cpu, &tolerance);
        let (rows, literal_values) = self.run_literal(library, sig, batch)?;
        let literal = ErrorReport::measure(
            batch,
            &rows,
            os,
            &literal_values,
            reference,
            None,
            &tolerance,
        );
        let fragment = if plan.fragment {
            let values = self.run_fragment(library, sig, batch)?;
            Some(ErrorReport::measure(
                batch, &all, os, &values, reference, None, &tolerance,
            ))
        } else {
            None
        };
        let (hostile_values, _) = self.run_compute(library, sig, hostile)?;
        report.hostile_nonfinite = (0..hostile.len())
            .filter(|&i| {
                let (r, _) = hostile.row(i);
                r.iter().all(|x| (*x as f32).is_finite())
                    && hostile_values[i * os..(i + 1) * os]
                        .iter()
                        .any(|v| !v.is_finite())
            })
            .count();
        report.pass &= gpu.pass()
            && literal.pass()
            && fragment.as_ref().is_none_or(|f| f.pass())
            && report.hostile_nonfinite == 0;
        report.gpu = Some(gpu);
        report.literal = Some(literal);
        report.fragment = fragment;
        report.timing = timing;
        Ok(())
    }
}
