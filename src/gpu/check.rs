//! One function through every path of a plan, measured against its reference: a catalogue
//! entry, or a user's WGSL function with a reference (the catalogue's or their own).
//!
//! The domain rows stream through in chunks of [`check_chunk_rows`] rows: each chunk is
//! made, evaluated by the reference, run on the GPU and tallied before the next is made, so
//! that memory does not grow with the count.

use std::time::Instant;

use super::{Custom, Gpu, GpuError, LITERAL_ROWS};
use crate::catalogue::{defects_for, Entry, KnownDefect, Tolerance};
use crate::inputs::{owed, stream_inputs, Batch, HostilePolicy, Owed, Plan};
use crate::measure::evaluate;
use crate::report::{check_chunk_rows, DefectRows, FunctionReport, HostileReport, Tally, Timing};
use crate::wgsl;
use crate::wrapper::{compute_wrapper, Signature};

/// Where a check's reference comes from.
#[derive(Clone, Copy)]
enum Source<'r, 'c> {
    /// A catalogue entry: its `f64` reference, and its CPU `f32` evaluation beside it.
    Entry(&'r Entry),
    /// A user's reference.
    Custom(&'r Custom<'c>),
}

impl Source<'_, '_> {
    /// The reference of every row of `batch` (flattened), and the CPU `f32` results where
    /// there is a CPU evaluation.
    fn evaluate(&self, batch: &Batch) -> Result<(Vec<f64>, Option<Vec<f32>>), GpuError> {
        match self {
            Source::Entry(entry) => {
                let (reference, cpu) = evaluate(entry, batch);
                Ok((reference, Some(cpu)))
            }
            Source::Custom(custom) => {
                let sig = &custom.signature;
                let os = sig.output.len();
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
                Ok((reference, None))
            }
        }
    }
}

impl Gpu {
    /// Runs one catalogue entry through every path of `plan` and measures it.
    pub fn check_entry(&self, entry: &Entry, plan: &Plan) -> Result<FunctionReport, GpuError> {
        let library = wgsl::compose(&[entry.module]);
        let mut report = FunctionReport {
            name: entry.name.to_string(),
            tolerance: entry.gpu_bound(),
            ..FunctionReport::default()
        };
        let sig = Signature::of(entry);
        self.measure_paths(
            &library,
            &sig,
            Source::Entry(entry),
            Some(entry.name),
            plan,
            &mut report,
        )?;
        Ok(report)
    }

    /// Checks a user's WGSL function against its reference, the same way.
    pub fn check_custom(
        &self,
        custom: &Custom<'_>,
        plan: &Plan,
    ) -> Result<FunctionReport, GpuError> {
        let sig = &custom.signature;
        let mut report = FunctionReport {
            name: custom.term.map_or_else(|| sig.name.clone(), str::to_string),
            tolerance: custom.tolerance,
            ..FunctionReport::default()
        };
        self.measure_paths(
            &custom.source,
            sig,
            Source::Custom(custom),
            custom.term,
            plan,
            &mut report,
        )?;
        Ok(report)
    }

    fn measure_paths(
        &self,
        library: &str,
        sig: &Signature,
        source: Source<'_, '_>,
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
        let defects = term.map_or_else(Vec::new, |t| defects_for(self.adapter().id(), t));
        let mut rows = Rows {
            defects: &defects,
            left_out: vec![0; defects.len()],
        };
        let streamed = stream_inputs(&sig.args, plan);
        for batch in [&streamed.edges, &streamed.hostile] {
            self.check_batch(sig, batch)?;
        }

        let start = Instant::now();
        let compute = self.compute_pipeline(&sig.name, &compute_wrapper(library, sig))?;
        let fragment = if plan.fragment {
            Some(self.fragment_pipeline(library, sig)?)
        } else {
            None
        };
        let mut timing = Timing {
            build_s: start.elapsed().as_secs_f64(),
            ..Timing::default()
        };
        let cpu_tolerance = match source {
            Source::Entry(entry) => Some(entry.tolerance),
            Source::Custom(_) => None,
        };
        let mut gpu = Tally::new(os, tolerance);
        let mut edges = Tally::new(os, tolerance);
        let mut fragment_tally = Tally::new(os, tolerance);
        let mut cpu_tally = cpu_tolerance.map(|t| Tally::new(os, t));

        // The literal path spells out LITERAL_ROWS rows spread evenly over the domain,
        // gathered with their reference as the chunks pass.
        let domain_len = streamed.domain.len();
        let step = (domain_len / LITERAL_ROWS).max(1);
        let mut literal_batch = Batch::new(&sig.args);
        let mut literal_reference = Vec::new();

        // A second thread makes each chunk and, for a catalogue entry, its reference, its
        // CPU f32 results and their tally, while this one runs the previous chunk on the GPU
        // and tallies it: at most three chunks are in memory.
        let chunk_rows = check_chunk_rows(sig.real_slots(), sig.uint_slots(), os);
        let entry = match source {
            Source::Entry(entry) => Some(entry),
            Source::Custom(_) => None,
        };
        let mut domain = streamed.domain.clone();
        let (made, producer_state) = std::thread::scope(|scope| {
            let (send, receive) = std::sync::mpsc::sync_channel::<Made>(1);
            let producer = scope.spawn(move || {
                let mut reference_s = 0.0;
                while let Some((first, chunk)) = domain.next_chunk(chunk_rows) {
                    let evaluated = entry.map(|entry| {
                        let start = Instant::now();
                        let (reference, cpu) = evaluate(entry, &chunk);
                        if let Some(tally) = &mut cpu_tally {
                            let all: Vec<usize> = (0..chunk.len()).collect();
                            tally.add(&chunk, first, &all, &cpu, &reference, None);
                        }
                        reference_s += start.elapsed().as_secs_f64();
                        (reference, cpu)
                    });
                    let made = Made {
                        first,
                        chunk,
                        evaluated,
                    };
                    if send.send(made).is_err() {
                        break;
                    }
                }
                (cpu_tally, reference_s)
            });
            let consumed = (|| -> Result<(), GpuError> {
                for Made {
                    first,
                    chunk,
                    evaluated,
                } in receive.iter()
                {
                    let (reference, cpu) = match evaluated {
                        Some((reference, cpu)) => (reference, Some(cpu)),
                        None => {
                            let start = Instant::now();
                            let (reference, _) = source.evaluate(&chunk)?;
                            timing.reference_s += start.elapsed().as_secs_f64();
                            (reference, None)
                        }
                    };
                    let start = Instant::now();
                    let values = self.dispatch_rows(&compute, sig, &chunk)?;
                    let drawn = match &fragment {
                        Some(p) => Some(self.draw_rows(p, sig, &chunk)?),
                        None => None,
                    };
                    timing.run_s += start.elapsed().as_secs_f64();
                    let kept = rows.kept(&chunk);
                    gpu.add(
                        &chunk,
                        first,
                        &kept,
                        &pick(&values, &kept, os),
                        &reference,
                        cpu.as_deref(),
                    );
                    if let Some(drawn) = drawn {
                        let values = pick(&drawn, &kept, os);
                        fragment_tally.add(&chunk, first, &kept, &values, &reference, None);
                    }
                    let next = first + chunk.len();
                    let picked = (first.div_ceil(step) * step..next)
                        .step_by(step)
                        .take_while(|g| g / step < LITERAL_ROWS);
                    for g in picked {
                        let (r, u) = chunk.row(g - first);
                        literal_batch.reals.extend_from_slice(r);
                        literal_batch.uints.extend_from_slice(u);
                        literal_reference.extend_from_slice(&reference[(g - first) * os..][..os]);
                    }
                }
                Ok(())
            })();
            // On an error the receiver is gone, so the producer's next send ends it.
            drop(receive);
            (
                consumed,
                producer.join().expect("the input thread panicked"),
            )
        });
        made?;
        let (cpu_tally_made, producer_reference_s) = producer_state;
        cpu_tally = cpu_tally_made;
        timing.reference_s += producer_reference_s;

        let start = Instant::now();
        let (edge_reference, edge_cpu) = source.evaluate(&streamed.edges)?;
        timing.reference_s += start.elapsed().as_secs_f64();
        let start = Instant::now();
        let edge_values = self.dispatch_rows(&compute, sig, &streamed.edges)?;
        timing.run_s += start.elapsed().as_secs_f64();
        let kept = rows.kept(&streamed.edges);
        edges.add(
            &streamed.edges,
            0,
            &kept,
            &pick(&edge_values, &kept, os),
            &edge_reference,
            None,
        );
        if let (Some(tally), Some(cpu)) = (&mut cpu_tally, &edge_cpu) {
            let all: Vec<usize> = (0..streamed.edges.len()).collect();
            tally.add(
                &streamed.edges,
                domain_len,
                &all,
                cpu,
                &edge_reference,
                None,
            );
        }

        let start = Instant::now();
        let (literal_rows, literal_values) = self.run_literal(library, sig, &literal_batch)?;
        timing.run_s += start.elapsed().as_secs_f64();
        let literal_kept: Vec<usize> = literal_rows
            .iter()
            .enumerate()
            .filter(|(_, &r)| {
                let (reals, uints) = literal_batch.row(r);
                !defects.iter().any(|d| (d.affects)(reals, uints))
            })
            .map(|(k, _)| k)
            .collect();
        let mut literal = Tally::new(os, tolerance);
        literal.add(
            &literal_batch,
            0,
            &literal_kept
                .iter()
                .map(|&k| literal_rows[k])
                .collect::<Vec<_>>(),
            &pick(&literal_values, &literal_kept, os),
            &literal_reference,
            None,
        );

        report.hostile = if plan.hostile == HostilePolicy::Skip {
            None
        } else {
            let hostile = &streamed.hostile;
            let start = Instant::now();
            let (reference, _) = source.evaluate(hostile)?;
            timing.reference_s += start.elapsed().as_secs_f64();
            let start = Instant::now();
            let values = self.dispatch_rows(&compute, sig, hostile)?;
            timing.run_s += start.elapsed().as_secs_f64();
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
            let mut ill_tally = Tally::new(os, Tolerance::new(f64::INFINITY, f64::INFINITY));
            ill_tally.add(hostile, 0, &ill, &pick(&values, &ill, os), &reference, None);
            let ill_report = ill_tally.finish();
            let mut errors = Tally::new(os, tolerance);
            errors.add(
                hostile,
                0,
                &finite,
                &pick(&values, &finite, os),
                &reference,
                None,
            );
            Some(HostileReport {
                errors: errors.finish(),
                exempt,
                exempt_ill_conditioned: ill.len(),
                ill_conditioned_nonfinite: ill_report.nonfinite,
                ill_conditioned_nonfinite_input: ill_report.nonfinite_input,
                counts: plan.hostile == HostilePolicy::Fail,
            })
        };
        report.count = domain_len + streamed.edges.len();
        report.defects = defects
            .iter()
            .zip(rows.left_out)
            .filter(|(_, n)| *n > 0)
            .map(|(d, rows)| DefectRows { name: d.name, rows })
            .collect();
        report.gpu = Some(gpu.finish());
        report.edges = Some(edges.finish());
        report.literal = Some(literal.finish());
        report.fragment = fragment.map(|_| fragment_tally.finish());
        report.cpu_f32 = cpu_tally.map(Tally::finish);
        report.timing = timing;
        report.settle();
        Ok(())
    }
}

/// A chunk of domain rows, made by the input thread: the index of its first row, its rows,
/// and for a catalogue entry their reference and CPU `f32` results.
struct Made {
    first: usize,
    chunk: Batch,
    evaluated: Option<(Vec<f64>, Vec<f32>)>,
}

/// The rows a known defect leaves out, counted by defect.
struct Rows<'d> {
    defects: &'d [&'static KnownDefect],
    left_out: Vec<usize>,
}

impl Rows<'_> {
    /// The rows of `batch` no defect affects; those it does are counted out.
    fn kept(&mut self, batch: &Batch) -> Vec<usize> {
        (0..batch.len())
            .filter(|&i| {
                let (r, u) = batch.row(i);
                match self.defects.iter().position(|d| (d.affects)(r, u)) {
                    Some(k) => {
                        self.left_out[k] += 1;
                        false
                    }
                    None => true,
                }
            })
            .collect()
    }
}

/// The results of `rows`, from `values` holding `os` components for every row.
fn pick(values: &[f32], rows: &[usize], os: usize) -> Vec<f32> {
    rows.iter()
        .flat_map(|&i| values[i * os..(i + 1) * os].iter().copied())
        .collect()
}
