//! One function through every path of a plan, measured against its reference: a catalogue
//! entry, or a user's WGSL function with a reference (the catalogue's or their own).

use std::time::Instant;

use super::{Custom, Gpu, GpuError};
use crate::catalogue::{defects_for, Entry, Tolerance};
use crate::inputs::{owed, plan_inputs, Batch, HostilePolicy, Owed, Plan, Planned};
use crate::measure::evaluate;
use crate::report::{cpu_report, DefectRows, ErrorReport, FunctionReport, HostileReport, Timing};
use crate::wgsl;
use crate::wrapper::Signature;

/// The `f64` reference of every batch of a plan, flattened.
struct References {
    domain: Vec<f64>,
    edges: Vec<f64>,
    hostile: Vec<f64>,
}

impl Gpu {
    /// Runs one catalogue entry through every path of `plan` and measures it.
    pub fn check_entry(&self, entry: &Entry, plan: &Plan) -> Result<FunctionReport, GpuError> {
        let planned = plan_inputs(entry.args, plan);
        let library = wgsl::compose(&[entry.module]);
        let sig = Signature::of(entry);
        let start = Instant::now();
        let both = planned.domain_and_edges();
        let (reference, cpu) = evaluate(entry, &both);
        let (hostile, _) = evaluate(entry, &planned.hostile);
        let reference_s = start.elapsed().as_secs_f64();
        let mut report = cpu_report(entry, &both, &reference, &cpu);
        report.tolerance = entry.gpu_bound();
        report.count = planned.domain.len() + planned.edges.len();
        let split = planned.domain.len() * entry.output.len();
        let references = References {
            domain: reference[..split].to_vec(),
            edges: reference[split..].to_vec(),
            hostile,
        };
        self.measure_paths(
            &library,
            &sig,
            &planned,
            &references,
            Some(&cpu[..split]),
            Some(entry.name),
            plan,
            &mut report,
        )?;
        report.timing.reference_s = reference_s;
        Ok(report)
    }

    /// Checks a user's WGSL function against its reference, the same way.
    pub fn check_custom(
        &self,
        custom: &Custom<'_>,
        plan: &Plan,
    ) -> Result<FunctionReport, GpuError> {
        let sig = &custom.signature;
        let planned = plan_inputs(&sig.args, plan);
        let os = sig.output.len();
        let start = Instant::now();
        let reference_of = |batch: &Batch| -> Result<Vec<f64>, GpuError> {
            let mut reference = Vec::with_capacity(batch.len() * os);
            for i in 0..batch.len() {
                let (r, u) = batch.row(i);
                let v = (custom.reference)(r, u);
                if v.len() != os {
                    return Err(GpuError::ReferenceLength {
                        function: sig.name.clone(),
                        expected: os,
                        got: v.len(),
                    });
                }
                reference.extend(v);
            }
            Ok(reference)
        };
        let references = References {
            domain: reference_of(&planned.domain)?,
            edges: reference_of(&planned.edges)?,
            hostile: reference_of(&planned.hostile)?,
        };
        let reference_s = start.elapsed().as_secs_f64();
        let mut report = FunctionReport {
            name: custom.term.map_or_else(|| sig.name.clone(), str::to_string),
            count: planned.domain.len() + planned.edges.len(),
            tolerance: custom.tolerance,
            ..FunctionReport::default()
        };
        self.measure_paths(
            &custom.source,
            sig,
            &planned,
            &references,
            None,
            custom.term,
            plan,
            &mut report,
        )?;
        report.timing.reference_s = reference_s;
        Ok(report)
    }

    #[allow(clippy::too_many_arguments)]
    fn measure_paths(
        &self,
        library: &str,
        sig: &Signature,
        planned: &Planned,
        references: &References,
        cpu: Option<&[f32]>,
        term: Option<&str>,
        plan: &Plan,
        report: &mut FunctionReport,
    ) -> Result<(), GpuError> {
        let os = sig.output.len();
        // GPUs flush subnormals to zero: a subnormal reference admits an error of the
        // smallest normal f32.
        let tolerance = Tolerance::new(
            report.tolerance.ulp,
            report.tolerance.abs.max(f32::MIN_POSITIVE as f64),
        );
        // Rows a known defect of this adapter makes wrong are left out, by name.
        let defects = term.map_or_else(Vec::new, |t| defects_for(&self.adapter().name, t));
        let mut left_out = vec![0usize; defects.len()];
        let mut keep = |batch: &Batch| -> Vec<usize> {
            (0..batch.len())
                .filter(|&i| {
                    let (r, u) = batch.row(i);
                    match defects.iter().position(|d| (d.affects)(r, u)) {
                        Some(k) => {
                            left_out[k] += 1;
                            false
                        }
                        None => true,
                    }
                })
                .collect()
        };
        let (domain_rows, edge_rows) = (keep(&planned.domain), keep(&planned.edges));
        let pick = |values: &[f32], rows: &[usize]| -> Vec<f32> {
            rows.iter()
                .flat_map(|&i| values[i * os..(i + 1) * os].iter().copied())
                .collect()
        };
        let measure = |batch: &Batch, rows: &[usize], values: &[f32], reference: &[f64]| {
            ErrorReport::measure(batch, rows, os, values, reference, None, &tolerance)
        };

        // One pipeline for the domain, the edges and the hostile table.
        let hostile_runs = plan.hostile != HostilePolicy::Skip;
        let mut batches = vec![&planned.domain, &planned.edges];
        if hostile_runs {
            batches.push(&planned.hostile);
        }
        let (mut outs, timing) = self.run_compute_batches(library, sig, &batches)?;
        let hostile_values = hostile_runs.then(|| outs.pop().expect("the hostile batch"));
        let edge_values = outs.pop().expect("the edges");
        let values = outs.pop().expect("the domain");
        let mut gpu = measure(
            &planned.domain,
            &domain_rows,
            &pick(&values, &domain_rows),
            &references.domain,
        );
        if let Some(cpu) = cpu {
            let same = domain_rows
                .iter()
                .filter(|&&i| {
                    let (a, b) = (&values[i * os..(i + 1) * os], &cpu[i * os..(i + 1) * os]);
                    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
                })
                .count();
            gpu.bit_identical =
                (!domain_rows.is_empty()).then(|| same as f64 / domain_rows.len() as f64);
        }
        let edges = measure(
            &planned.edges,
            &edge_rows,
            &pick(&edge_values, &edge_rows),
            &references.edges,
        );
        let (literal_rows, literal_values) = self.run_literal(library, sig, &planned.domain)?;
        let literal_kept: Vec<usize> = literal_rows
            .iter()
            .enumerate()
            .filter(|(_, r)| domain_rows.binary_search(r).is_ok())
            .map(|(k, _)| k)
            .collect();
        let literal = measure(
            &planned.domain,
            &literal_kept
                .iter()
                .map(|&k| literal_rows[k])
                .collect::<Vec<_>>(),
            &pick(&literal_values, &literal_kept),
            &references.domain,
        );
        let fragment = if plan.fragment {
            let values = self.run_fragment(library, sig, &planned.domain)?;
            Some(measure(
                &planned.domain,
                &domain_rows,
                &pick(&values, &domain_rows),
                &references.domain,
            ))
        } else {
            None
        };
        report.hostile = if let Some(values) = hostile_values {
            let hostile = &planned.hostile;
            let mut finite = Vec::new();
            let mut ill = Vec::new();
            let mut exempt = 0;
            for i in 0..hostile.len() {
                let (r, u) = hostile.row(i);
                if owed(&sig.args, r) == Owed::Nothing {
                    exempt += 1;
                } else if defects.iter().any(|d| (d.affects)(r, u)) {
                    continue;
                } else if owed(&sig.args, r) == Owed::Finite {
                    ill.push(i);
                } else {
                    finite.push(i);
                }
            }
            // Any finite error is admitted on an ill-conditioned row; a NaN is not.
            let ill_report = ErrorReport::measure(
                hostile,
                &ill,
                os,
                &pick(&values, &ill),
                &references.hostile,
                None,
                &Tolerance::new(f64::INFINITY, f64::INFINITY),
            );
            Some(HostileReport {
                errors: measure(
                    hostile,
                    &finite,
                    &pick(&values, &finite),
                    &references.hostile,
                ),
                exempt,
                exempt_ill_conditioned: ill.len(),
                ill_conditioned_nonfinite: ill_report.nonfinite,
                ill_conditioned_nonfinite_input: ill_report.nonfinite_input,
                counts: plan.hostile == HostilePolicy::Fail,
            })
        } else {
            None
        };
        report.defects = defects
            .iter()
            .zip(left_out)
            .filter(|(_, n)| *n > 0)
            .map(|(d, rows)| DefectRows { name: d.name, rows })
            .collect();
        report.gpu = Some(gpu);
        report.edges = Some(edges);
        report.literal = Some(literal);
        report.fragment = fragment;
        report.timing = Timing {
            reference_s: report.timing.reference_s,
            ..timing
        };
        report.settle();
        Ok(())
    }
}
