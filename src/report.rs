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
    /// Largest error in ULPs of `f32`, over components the absolute bound does not admit.
    pub max_ulp: f64,
    /// Share of results bit-identical to the CPU `f32` evaluation, when there is one.
    pub bit_identical: Option<f64>,
    /// The input row (reals, then integers) of the largest error.
    pub worst_input: Vec<f64>,
    /// Rows outside the tolerance.
    pub failures: usize,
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
        let worst_input = stats.worst_row.map_or_else(Vec::new, |row| {
            let (reals, uints) = batch.row(row);
            reals
                .iter()
                .copied()
                .chain(uints.iter().map(|u| *u as f64))
                .collect()
        });
        ErrorReport {
            max_abs: stats.max_abs,
            max_rel: stats.max_rel,
            max_ulp: stats.max_ulp_beyond_abs,
            bit_identical: (cpu_f32.is_some() && !rows.is_empty())
                .then(|| identical as f64 / rows.len() as f64),
            worst_input,
            failures: stats.failures,
            count: rows.len(),
        }
    }

    /// Whether every row was within the tolerance.
    pub fn pass(&self) -> bool {
        self.failures == 0
    }
}

/// How long the GPU took for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timing {
    /// Shader compilation and pipeline creation, seconds.
    pub build_s: f64,
    /// Upload, dispatch and read-back of every row, seconds.
    pub run_s: f64,
}

/// The harness's results for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FunctionReport {
    /// The function.
    pub name: String,
    /// Input rows measured.
    pub count: usize,
    /// The bound the GPU paths are held to (the CPU `f32` column is held to the catalogue's
    /// `tolerance`).
    pub tolerance: Tolerance,
    /// Every measured path within the bound, and every finite hostile input gave a finite
    /// result on the GPU.
    pub pass: bool,
    /// The compute path against the `f64` reference; `None` without an adapter.
    pub gpu: Option<ErrorReport>,
    /// Arguments as WGSL literals against the reference; `None` without an adapter.
    pub literal: Option<ErrorReport>,
    /// The fragment-stage path against the reference, where it was run.
    pub fragment: Option<ErrorReport>,
    /// The CPU `f32` evaluation against the reference; `None` for a user's function.
    pub cpu_f32: Option<ErrorReport>,
    /// Finite hostile inputs for which the GPU returned a non-finite result.
    pub hostile_nonfinite: usize,
    /// GPU time.
    pub timing: Timing,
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
    FunctionReport {
        name: entry.name.to_string(),
        count: batch.len(),
        tolerance: entry.tolerance,
        pass: cpu_f32.pass(),
        cpu_f32: Some(cpu_f32),
        ..FunctionReport::default()
    }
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
