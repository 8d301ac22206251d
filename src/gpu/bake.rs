//! The DFG LUT baked on a GPU by the library's own WGSL: the `dfg` twin (Monte Carlo with
//! visible-normal samples, as an engine bakes at load time) over every texel through the
//! harness's compute path. The CPU quadrature bake is its reference (tests bound the
//! difference).

use super::{Gpu, GpuError};
use crate::catalogue;
use crate::ibl::{DfgModel, MAX_SAMPLES};
use crate::inputs::Batch;
use crate::lut::{DfgLut, LutError, LutMethod, LUT_MAX_SIZE};
use crate::wgsl;
use crate::wrapper::Signature;

/// Why a GPU bake failed: a request the baker refuses, or the GPU's own failure.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuBakeError {
    /// The size or sample count is out of range.
    Lut(LutError),
    /// The GPU refused the work.
    Gpu(GpuError),
}

impl core::fmt::Display for GpuBakeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            GpuBakeError::Lut(e) => e.fmt(f),
            GpuBakeError::Gpu(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for GpuBakeError {}

impl Gpu {
    /// Bakes a `size`² DFG LUT of `model` with `samples` visible-normal samples per texel by
    /// the WGSL `dfg` on this adapter (docs/SPEC.md's layout, as [`DfgLut::bake`]).
    pub fn bake_lut(
        &self,
        model: DfgModel,
        size: usize,
        samples: u32,
    ) -> Result<DfgLut, GpuBakeError> {
        if size == 0 || size > LUT_MAX_SIZE {
            return Err(GpuBakeError::Lut(LutError::Size(size)));
        }
        if samples == 0 || samples > MAX_SAMPLES {
            return Err(GpuBakeError::Lut(LutError::Samples(samples)));
        }
        let entry = catalogue::find("dfg").expect("the catalogue declares dfg");
        let mut batch = Batch::new(entry.args);
        for j in 0..size {
            for i in 0..size {
                batch
                    .reals
                    .extend([DfgLut::centre(i, size), DfgLut::centre(j, size)]);
                batch.uints.extend([model.code(), samples]);
            }
        }
        let (out, _) = self
            .run_compute(
                &wgsl::compose(&[entry.module]),
                &Signature::of(entry),
                &batch,
            )
            .map_err(GpuBakeError::Gpu)?;
        Ok(DfgLut {
            size,
            model,
            method: LutMethod::MonteCarlo { samples },
            texels: out
                .chunks_exact(2)
                .map(|t| [t[0] as f64, t[1] as f64])
                .collect(),
            estimated_error: Vec::new(),
        })
    }
}
