//! The split-sum DFG lookup table in docs/SPEC.md's layout, baked on the CPU in parallel.
//!
//! Texel (i, j) holds (scale, bias) at n·v = (i + 0.5)/N (columns) and perceptual roughness
//! (j + 0.5)/N (rows; row 0 is roughness ≈ 0). Each texel is [`dfg`] in `f64` with
//! visible-normal importance sampling at a half-cell-shifted Hammersley set: its weights are
//! bounded by 1, so grazing texels converge as fast as the rest. At the default
//! [`LUT_DEFAULT_SAMPLES`] every texel tested lies within 1e-4 of the quadrature integral
//! (tests/lut.rs; the error falls about as N^-0.8, set by the horizon's kink in the integrand).

use crate::ibl::{dfg, DfgModel, MAX_SAMPLES};
use crate::real::Roughness;

/// Samples per texel by default: 32768 keeps every texel within 1e-4 with a margin of 2.
pub const LUT_DEFAULT_SAMPLES: u32 = 32768;

/// The largest LUT side the baker accepts.
pub const LUT_MAX_SIZE: usize = 4096;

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
    /// Samples per texel.
    pub samples: u32,
    /// (scale, bias) per texel, row-major: index j · size + i.
    pub texels: Vec<[f64; 2]>,
}

impl DfgLut {
    /// The coordinate of texel centre `i` of `size`: (i + 0.5) / size.
    pub fn centre(i: usize, size: usize) -> f64 {
        (i as f64 + 0.5) / size as f64
    }

    /// Bakes the LUT on every available core. `progress` is called with the number of rows
    /// finished so far, from the baking threads.
    pub fn bake(
        model: DfgModel,
        size: usize,
        samples: u32,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<DfgLut, LutError> {
        if size == 0 || size > LUT_MAX_SIZE {
            return Err(LutError::Size(size));
        }
        if samples == 0 || samples > MAX_SAMPLES {
            return Err(LutError::Samples(samples));
        }
        let done = std::sync::atomic::AtomicUsize::new(0);
        let next = std::sync::atomic::AtomicUsize::new(0);
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(size);
        let mut rows: Vec<(usize, Vec<[f64; 2]>)> = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(|| {
                        let mut mine = Vec::new();
                        loop {
                            let j = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            if j >= size {
                                break;
                            }
                            let r = Roughness(Self::centre(j, size));
                            let row: Vec<[f64; 2]> = (0..size)
                                .map(|i| {
                                    let v = dfg::<f64>(Self::centre(i, size), r, model, samples);
                                    [v.x, v.y]
                                })
                                .collect();
                            mine.push((j, row));
                            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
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
        Ok(DfgLut {
            size,
            model,
            samples,
            texels: rows.into_iter().flat_map(|(_, r)| r).collect(),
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
