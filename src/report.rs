//! What the parity harness reports of one function: the error of each path against the `f64`
//! reference, built on [`crate::measure`]'s statistics, and the CPU column, which needs no
//! adapter.

use crate::catalogue::{Entry, Tolerance};
use crate::inputs::Batch;
use crate::measure::compare;

/// Largest error between two sets of results, in the terms of [`crate::measure`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorReport {
    /// Largest absolute error.
    pub max_abs: f64,
    /// Largest relative error over components with a nonzero reference.
    pub max_rel: f64,
    /// Largest error in ULPs of `f32`, over finite components the absolute bound does not
    /// admit.
    pub max_ulp: f64,
    /// Median of the rows' ULP errors (finite rows).
    pub p50_ulp: f64,
    /// 99th percentile of the rows' ULP errors.
    pub p99_ulp: f64,
    /// 99.9th percentile of the rows' ULP errors.
    pub p999_ulp: f64,
    /// Mean signed error as a share of the bound, each component clipped to ±1
    /// ([`crate::measure::Stats::bias`]).
    pub bias: f64,
    /// Share of results bit-identical to the CPU `f32` evaluation, when there is one.
    pub bit_identical: Option<f64>,
    /// The input row (reals, then integers) of the largest finite error.
    pub worst_input: Vec<f64>,
    /// Rows with a finite result outside the tolerance.
    pub failures: usize,
    /// Rows whose result is non-finite where the reference is finite (or the reverse).
    pub nonfinite: usize,
    /// The input row of the first of them.
    pub nonfinite_input: Vec<f64>,
    /// Rows compared.
    pub count: usize,
}

impl ErrorReport {
    /// Compares `values` (flattened, `components` per row, one row per entry of `rows`)
    /// with `reference` (flattened over all of `batch`), through [`compare`].
    pub(crate) fn measure(
        batch: &Batch,
        rows: &[usize],
        components: usize,
        values: &[f32],
        reference: &[f64],
        cpu_f32: Option<&[f32]>,
        tolerance: &Tolerance,
    ) -> ErrorReport {
        let stats = compare(
            rows.iter().copied(),
            components,
            values,
            reference,
            tolerance,
        );
        let identical = cpu_f32.map_or(0, |cpu| {
            rows.iter()
                .enumerate()
                .filter(|&(k, &row)| {
                    let got = &values[k * components..(k + 1) * components];
                    let cpu = &cpu[row * components..(row + 1) * components];
                    cpu.iter().zip(got).all(|(a, b)| a.to_bits() == b.to_bits())
                })
                .count()
        });
        let input = |row: Option<usize>| {
            row.map_or_else(Vec::new, |row| {
                let (reals, uints) = batch.row(row);
                reals
                    .iter()
                    .copied()
                    .chain(uints.iter().map(|u| *u as f64))
                    .collect()
            })
        };
        let [p50_ulp, p99_ulp, p999_ulp] = stats.percentiles([0.5, 0.99, 0.999]);
        ErrorReport {
            max_abs: stats.max_abs,
            max_rel: stats.max_rel,
            max_ulp: stats.max_ulp_beyond_abs,
            p50_ulp,
            p99_ulp,
            p999_ulp,
            bias: stats.bias(),
            bit_identical: (cpu_f32.is_some() && !rows.is_empty())
                .then(|| identical as f64 / rows.len() as f64),
            worst_input: input(stats.worst_row),
            failures: stats.failures,
            nonfinite: stats.nonfinite,
            nonfinite_input: input(stats.first_nonfinite),
            count: rows.len(),
        }
    }

    /// Whether every row was finite where the reference is, and within the tolerance.
    pub fn pass(&self) -> bool {
        self.failures == 0 && self.nonfinite == 0
    }
}

/// How long the GPU took for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timing {
    /// Shader compilation and pipeline creation, seconds.
    pub build_s: f64,
    /// Upload, dispatch and read-back of every row, seconds.
    pub run_s: f64,
    /// The `f64` reference (and the CPU `f32` column, for a catalogue entry), seconds.
    pub reference_s: f64,
}

/// One verdict of a check: which inputs or path, and whether it passed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The compute path's finite results in the domain, within the tolerance.
    Accuracy,
    /// The mean signed error over the domain, as a share of the tolerance, within
    /// [`Tolerance::bias`]: no systematic shift hides inside the bound.
    Bias,
    /// No non-finite result in the domain (or at its edges) where the reference is finite.
    Finite,
    /// The edge cases, within the tolerance.
    Edges,
    /// The same inputs spelled as WGSL literals (constant evaluation), within the tolerance.
    Literal,
    /// The fragment-stage path, within the tolerance.
    Fragment,
    /// The hostile table's finite inputs against the reference, which clamps them.
    Hostile,
    /// The CPU `f32` evaluation (a catalogue entry without an adapter).
    CpuF32,
}

impl Verdict {
    /// The verdict's name in the table and the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Accuracy => "accuracy",
            Verdict::Bias => "bias",
            Verdict::Finite => "finite",
            Verdict::Edges => "edges",
            Verdict::Literal => "literal",
            Verdict::Fragment => "fragment",
            Verdict::Hostile => "hostile",
            Verdict::CpuF32 => "cpu_f32",
        }
    }
}

/// The hostile table against the reference.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HostileReport {
    /// The rows with finite inputs, against the `f64` reference (whose clamps define the
    /// result of an out-of-domain input).
    pub errors: ErrorReport,
    /// Rows not compared: owed nothing ([`crate::inputs::Owed::Nothing`], a NaN or infinite
    /// input).
    pub exempt: usize,
    /// Rows whose accuracy is not compared: owed a finite result alone
    /// ([`crate::inputs::Owed::Finite`], ill-conditioned in `f32` whatever the code).
    pub exempt_ill_conditioned: usize,
    /// Of those, the rows whose result is NaN or infinite where the reference is finite:
    /// accuracy is not owed there, a finite result is.
    pub ill_conditioned_nonfinite: usize,
    /// The input row of the first of them.
    pub ill_conditioned_nonfinite_input: Vec<f64>,
    /// Whether the verdict counts towards the overall pass ([`HostilePolicy::Fail`]).
    ///
    /// [`HostilePolicy::Fail`]: crate::inputs::HostilePolicy::Fail
    pub counts: bool,
}

/// Rows a known defect of the adapter makes wrong, left out of every verdict.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DefectRows {
    /// The defect's name (see [`crate::catalogue::KNOWN_DEFECTS`]).
    pub name: &'static str,
    /// Rows left out.
    pub rows: usize,
}

/// The harness's results for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FunctionReport {
    /// The function.
    pub name: String,
    /// Input rows measured (domain and edges; the hostile table comes on top).
    pub count: usize,
    /// The bound the GPU paths are held to (the CPU `f32` column is held to the catalogue's
    /// `tolerance`).
    pub tolerance: Tolerance,
    /// Every verdict that counts passed ([`FunctionReport::verdicts`]).
    pub pass: bool,
    /// The compute path against the `f64` reference over the domain rows; `None` without
    /// an adapter.
    pub gpu: Option<ErrorReport>,
    /// The compute path over the edge cases.
    pub edges: Option<ErrorReport>,
    /// Arguments as WGSL literals against the reference; `None` without an adapter.
    pub literal: Option<ErrorReport>,
    /// The fragment-stage path against the reference, where it was run.
    pub fragment: Option<ErrorReport>,
    /// The CPU `f32` evaluation against the reference (domain and edges); `None` for a
    /// user's function.
    pub cpu_f32: Option<ErrorReport>,
    /// The hostile table, where it was run on an adapter.
    pub hostile: Option<HostileReport>,
    /// Rows left out because of a known defect of this adapter.
    pub defects: Vec<DefectRows>,
    /// GPU and reference time.
    pub timing: Timing,
}

impl FunctionReport {
    /// Every verdict that was measured: whether it passed, and whether it counts towards
    /// [`FunctionReport::pass`] (all do but a hostile verdict under the `report` policy).
    pub fn verdicts(&self) -> Vec<(Verdict, bool, bool)> {
        let mut v = Vec::new();
        if let Some(g) = &self.gpu {
            v.push((Verdict::Accuracy, g.failures == 0, true));
            let bias = g.bias.abs() <= self.tolerance.bias();
            v.push((Verdict::Bias, bias, true));
            let edges_nonfinite = self.edges.as_ref().map_or(0, |e| e.nonfinite);
            v.push((Verdict::Finite, g.nonfinite + edges_nonfinite == 0, true));
        }
        if let Some(e) = &self.edges {
            v.push((Verdict::Edges, e.failures == 0, true));
        }
        for (kind, path) in [
            (Verdict::Literal, &self.literal),
            (Verdict::Fragment, &self.fragment),
        ] {
            if let Some(p) = path {
                v.push((kind, p.pass(), true));
            }
        }
        if let Some(h) = &self.hostile {
            let pass = h.errors.pass() && h.ill_conditioned_nonfinite == 0;
            v.push((Verdict::Hostile, pass, h.counts));
        }
        if self.gpu.is_none() {
            if let Some(c) = &self.cpu_f32 {
                v.push((Verdict::CpuF32, c.pass(), true));
            }
        }
        v
    }

    /// Sets [`FunctionReport::pass`] from the verdicts.
    pub fn settle(&mut self) {
        self.pass = self
            .verdicts()
            .iter()
            .all(|(_, pass, counts)| *pass || !counts);
    }
}

/// A report with the CPU column alone (what `refshade check` shows without an adapter).
pub fn cpu_report(entry: &Entry, batch: &Batch, reference: &[f64], cpu: &[f32]) -> FunctionReport {
    let all: Vec<usize> = (0..batch.len()).collect();
    let cpu_f32 = ErrorReport::measure(
        batch,
        &all,
        entry.output.len(),
        cpu,
        reference,
        None,
        &entry.tolerance,
    );
    let mut report = FunctionReport {
        name: entry.name.to_string(),
        count: batch.len(),
        tolerance: entry.tolerance,
        cpu_f32: Some(cpu_f32),
        ..FunctionReport::default()
    };
    report.settle();
    report
}

/// What the adapter says of itself.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct AdapterReport {
    /// The adapter's name (lavapipe: `llvmpipe (LLVM …)`).
    pub name: String,
    /// `Vulkan`, `Gl`, `Metal` or `Dx12`.
    pub backend: String,
    /// The driver and its version.
    pub driver: String,
}
