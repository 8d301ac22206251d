//! The split-sum DFG lookup table in docs/SPEC.md's layout, baked on the CPU in parallel.
//!
//! Texel (i, j) holds (scale, bias) at n·v = (i + 0.5)/N (columns) and perceptual roughness
//! (j + 0.5)/N (rows; row 0 is roughness ≈ 0). By default each texel is
//! [`dfg_quadrature`]: deterministic Gauss-Legendre quadrature in half-vector space with the
//! horizon as a panel edge, within 1e-7 of an independent quadrature (tests/lut.rs), with a
//! per-texel error estimate from a second, lower order. [`LutMethod::MonteCarlo`] keeps the
//! Monte Carlo baker ([`dfg`] in `f64`, visible-normal sampling at a half-cell-shifted
//! Hammersley set) for comparison: at [`LUT_DEFAULT_SAMPLES`] every texel tested lies within
//! 1e-4, its error falling about as N^-0.8, set by the horizon's kink in its integrand.

use crate::ibl::{dfg, DfgModel, MAX_SAMPLES};
use crate::real::Roughness;

pub mod audit;
#[cfg(feature = "io")]
pub mod file;
mod layout;
mod quadrature;
mod sheen;
pub use quadrature::{dfg_quadrature, dfg_quadrature_nodes, LUT_QUADRATURE_ORDER};
pub use sheen::{sheen_albedo_quadrature, SheenLut, SHEEN_QUADRATURE_ORDER};

/// Samples per texel of the Monte Carlo baker by default: 32768 keeps every texel within
/// 1e-4 with a margin of 2.
pub const LUT_DEFAULT_SAMPLES: u32 = 32768;

/// The points per panel of the baker's error estimate: one below [`LUT_QUADRATURE_ORDER`].
const ESTIMATE_ORDER: usize = LUT_QUADRATURE_ORDER - 1;

/// How a LUT is baked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LutMethod {
    /// Deterministic quadrature ([`dfg_quadrature`] at [`LUT_QUADRATURE_ORDER`]).
    Quadrature,
    /// Monte Carlo with this many visible-normal samples per texel ([`dfg`]).
    MonteCarlo {
        /// Samples per texel, 1 to 2²⁴.
        samples: u32,
    },
}

pub use crate::limits::LUT_MAX_SIZE;

/// Why a LUT could not be baked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LutError {
    /// The size is 0 or above [`LUT_MAX_SIZE`].
    Size(usize),
    /// The sample count is 0 or above 2²⁴.
    Samples(u32),
}

impl core::fmt::Display for LutError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LutError::Size(n) => write!(f, "LUT size must be in [1, {LUT_MAX_SIZE}], got {n}"),
            LutError::Samples(n) => write!(f, "samples must be in [1, {MAX_SAMPLES}], got {n}"),
        }
    }
}

impl std::error::Error for LutError {}

/// A baked DFG LUT.
#[derive(Clone, Debug, PartialEq)]
pub struct DfgLut {
    /// Texels per side.
    pub size: usize,
    /// The geometry model.
    pub model: DfgModel,
    /// How it was baked.
    pub method: LutMethod,
    /// (scale, bias) per texel, row-major: index j · size + i.
    pub texels: Vec<[f64; 2]>,
    /// Per texel, for [`LutMethod::Quadrature`], the larger difference of scale and bias from
    /// the same rule one order lower: an upper bound on the error in practice (the lower
    /// order's own error is about 20 times the baker's); empty for Monte Carlo.
    pub estimated_error: Vec<f64>,
}

impl DfgLut {
    /// The coordinate of texel centre `i` of `size`: (i + 0.5) / size.
    pub fn centre(i: usize, size: usize) -> f64 {
        (i as f64 + 0.5) / size as f64
    }

    /// Bakes the LUT by quadrature on every available core. `progress` is called with the
    /// number of rows finished so far, from the baking threads.
    pub fn bake(
        model: DfgModel,
        size: usize,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<DfgLut, LutError> {
        DfgLut::bake_with(model, size, LutMethod::Quadrature, progress)
    }

    /// Bakes the LUT by `method` on every available core.
    pub fn bake_with(
        model: DfgModel,
        size: usize,
        method: LutMethod,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<DfgLut, LutError> {
        if size == 0 || size > LUT_MAX_SIZE {
            return Err(LutError::Size(size));
        }
        if let LutMethod::MonteCarlo { samples } = method {
            if samples == 0 || samples > MAX_SAMPLES {
                return Err(LutError::Samples(samples));
            }
        }
        // One texel: (scale, bias) and the error estimate.
        let texel = |nv: f64, r: f64| -> ([f64; 2], f64) {
            match method {
                LutMethod::Quadrature => {
                    let v = dfg_quadrature(nv, r, model, LUT_QUADRATURE_ORDER);
                    let low = dfg_quadrature(nv, r, model, ESTIMATE_ORDER);
                    (v, (v[0] - low[0]).abs().max((v[1] - low[1]).abs()))
                }
                LutMethod::MonteCarlo { samples } => {
                    let v = dfg::<f64>(nv, Roughness(r), model, samples);
                    ([v.x, v.y], 0.0)
                }
            }
        };
        let (texels, estimated_error): (Vec<[f64; 2]>, Vec<f64>) =
            bake_rows(size, progress, texel).into_iter().unzip();
        Ok(DfgLut {
            size,
            model,
            method,
            texels,
            estimated_error: match method {
                LutMethod::Quadrature => estimated_error,
                LutMethod::MonteCarlo { .. } => Vec::new(),
            },
        })
    }

    /// (scale, bias) of texel column `i` (n·v) and row `j` (roughness).
    pub fn get(&self, i: usize, j: usize) -> [f64; 2] {
        self.texels[j * self.size + i]
    }

    /// The CSV export: a header `i,j,n_dot_v,roughness,scale,bias`, then one line per texel,
    /// rows of roughness in order, values with 17 significant digits.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("i,j,n_dot_v,roughness,scale,bias\n");
        for j in 0..self.size {
            for i in 0..self.size {
                let [scale, bias] = self.get(i, j);
                s.push_str(&format!(
                    "{i},{j},{:.17e},{:.17e},{:.17e},{:.17e}\n",
                    Self::centre(i, self.size),
                    Self::centre(j, self.size),
                    scale,
                    bias
                ));
            }
        }
        s
    }
}

/// Every texel of a `size`² table in docs/SPEC.md's layout, `texel(n·v, roughness)` at the
/// texel centres, row-major (row j: roughness (j + 0.5) / size), each row baked by the next
/// free one of the available cores. `progress` is called with the rows finished so far.
pub(crate) fn bake_rows<T: Send>(
    size: usize,
    progress: &(dyn Fn(usize) + Sync),
    texel: impl Fn(f64, f64) -> T + Sync,
) -> Vec<T> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let (done, next) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(size.max(1));
    let mut rows: Vec<(usize, Vec<T>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let j = next.fetch_add(1, Ordering::Relaxed);
                        if j >= size {
                            break;
                        }
                        let r = DfgLut::centre(j, size);
                        let row = (0..size)
                            .map(|i| texel(DfgLut::centre(i, size), r))
                            .collect();
                        mine.push((j, row));
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                    }
                    mine
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a baking thread panicked"))
            .collect()
    });
    rows.sort_by_key(|(j, _)| *j);
    rows.into_iter().flat_map(|(_, r)| r).collect()
}
