//! GGX prefiltering of an environment into roughness levels: by direct convolution over the
//! source mips (`convolve`), or by Karis's importance-sampled estimator for comparison.

use core::f64::consts::PI;

use glam::{DVec2, DVec3};

use std::sync::atomic::{AtomicUsize, Ordering};

use super::convolve::Pyramid;
use super::{lerp_rgb, Cube, EnvError, Rgb};
use crate::ibl::{hammersley, importance_sample_ggx, roughness_to_lod};
use crate::real::{Alpha, Roughness};

/// The roughness of prefiltered level `level` of `levels`: the inverse of
/// [`roughness_to_lod`], so that `roughness_to_lod(level_roughness(l, n), n) == l`.
pub fn level_roughness(level: usize, levels: usize) -> f64 {
    if levels <= 1 {
        0.0
    } else {
        level as f64 / (levels - 1) as f64
    }
}

/// The GGX α of level `level` of `levels`: that of [`level_roughness`], at least 10⁻⁴.
pub(crate) fn level_alpha(level: usize, levels: usize) -> Alpha<f64> {
    let roughness = Roughness(level_roughness(level, levels));
    debug_assert_eq!(roughness_to_lod(roughness, levels as u32), level as f64);
    Alpha(roughness.alpha().0.max(1e-4))
}

/// Samples per texel of [`PrefilterMethod::ImportanceSampled`] by default.
pub const PREFILTER_DEFAULT_SAMPLES: u32 = 256;

/// How the prefilter convolves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrefilterMethod {
    /// The GGX kernel summed directly over the source texels, fine ones near the lobe's peak
    /// and coarse mips in its tail: every level keeps the environment's mean (within 0.1%
    /// for suns anywhere on the cube, tests/env.rs), a uniform environment comes back to
    /// rounding, and a single bright texel spreads into a smooth lobe.
    Convolution,
    /// Karis's estimator for comparison: `samples` GGX samples per texel (Hammersley), each
    /// read from the source mip whose texel solid angle matches the sample's (Colbert and
    /// Křivánek 2007). Its levels' means drift from the environment's by percents for a sun
    /// (the mip choice is not zonal and the per-texel normalisation is biased).
    ImportanceSampled {
        /// Samples per texel, 1 to 2²⁴.
        samples: u32,
    },
}

/// GGX-prefiltered copies of `env` for `levels` roughness levels [Karis 2013]: level 0 is the
/// environment itself, level l has half the size of the one before and roughness
/// [`level_roughness`]; each texel is the environment convolved with the split-sum kernel
/// D(h) (n·l) / 4 around its direction (n = v = r), normalised, by `method`. `env.size` must
/// be a power of two and `levels` in `[1, 16]`. `progress` is called with the texels
/// finished so far.
pub fn prefilter(
    env: &Cube,
    levels: usize,
    method: PrefilterMethod,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Cube>, EnvError> {
    // The request is checked before the environment is copied.
    check_prefilter(env.size, levels, method)?;
    prefilter_owned(env.clone(), levels, method, progress)
}

/// The checks [`prefilter`] makes of its request, for a caller that would rather make them
/// before it builds the cube of `size`: `levels` in `[1, 16]`, 1 to 2²⁴ samples for
/// [`PrefilterMethod::ImportanceSampled`], and a power-of-two `size`.
pub fn check_prefilter(
    size: usize,
    levels: usize,
    method: PrefilterMethod,
) -> Result<(), EnvError> {
    if levels == 0 || levels > crate::limits::PREFILTER_MAX_LEVELS {
        return Err(EnvError::Levels(levels));
    }
    if let PrefilterMethod::ImportanceSampled { samples } = method {
        if samples == 0 || samples > crate::ibl::MAX_SAMPLES {
            return Err(EnvError::Samples(samples));
        }
    }
    if !size.is_power_of_two() {
        return Err(EnvError::Size(size));
    }
    Ok(())
}

/// [`prefilter`] of an environment it takes: the environment becomes level 0 of the result
/// and is read in place as the base of the source mips, so that the peak memory is the
/// output plus the source's coarser mips (a third of level 0) and one face's texel table
/// per mip (a ninth of level 0), not three copies of level 0.
pub fn prefilter_owned(
    env: Cube,
    levels: usize,
    method: PrefilterMethod,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Cube>, EnvError> {
    check_prefilter(env.size, levels, method)?;
    let done = AtomicUsize::new(0);
    let tick = || {
        let n_done = done.fetch_add(1, Ordering::Relaxed) + 1;
        if n_done.is_multiple_of(4096) {
            progress(n_done);
        }
    };
    let mut out = Vec::with_capacity(levels);
    {
        let pyramid = Pyramid::new(&env);
        for level in 1..levels {
            let size = (env.size >> level).max(1);
            let alpha = level_alpha(level, levels);
            let cube = match method {
                PrefilterMethod::Convolution => Cube::from_fn_texel(size, |face, x, y| {
                    tick();
                    pyramid.texel(size, face, x, y, alpha)
                }),
                PrefilterMethod::ImportanceSampled { samples } => Cube::from_fn(size, |n| {
                    tick();
                    importance_sampled(&pyramid, n, alpha, samples)
                }),
            };
            out.push(cube);
        }
    }
    progress(done.load(Ordering::Relaxed));
    out.insert(0, env);
    Ok(out)
}

/// The n·l-weighted mean of `samples` GGX samples around `n`, each read from the mip whose
/// texel solid angle matches the sample's.
fn importance_sampled(pyramid: &Pyramid<'_>, n: DVec3, alpha: Alpha<f64>, samples: u32) -> Rgb {
    let texel_solid_angle = 4.0 * PI / (6.0 * (pyramid.mip(0).size.pow(2)) as f64);
    let up = if n.y.abs() < 0.999 {
        DVec3::Y
    } else {
        DVec3::X
    };
    let t = up.cross(n).normalize();
    let b = n.cross(t);
    let (mut sum, mut weight) = ([0.0f64; 3], 0.0);
    for i in 0..samples {
        let xi = hammersley::<f64>(i, samples) + DVec2::splat(0.5 / samples as f64);
        let h_t = importance_sample_ggx::<f64>(xi, alpha);
        let h = t * h_t.x + b * h_t.y + n * h_t.z;
        let n_dot_h = h_t.z;
        let l = h * (2.0 * n_dot_h) - n;
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 {
            continue;
        }
        // pdf(l) = D (n·h) / (4 v·h) = D / 4 with v = n.
        let pdf = crate::brdf::d_ggx(n_dot_h, alpha) / 4.0;
        let sample_solid_angle = 1.0 / (samples as f64 * pdf);
        let coarsest = (pyramid.len() - 1) as f64;
        let mip =
            (0.5 * (sample_solid_angle / texel_solid_angle).log2() + 1.0).clamp(0.0, coarsest);
        let c = trilinear(pyramid, l, mip);
        for k in 0..3 {
            sum[k] += c[k] as f64 * n_dot_l;
        }
        weight += n_dot_l;
    }
    sum.map(|s| (s / weight.max(f64::MIN_POSITIVE)) as f32)
}

/// The cells [`PrefilterMethod::Convolution`] reads for a cube of `size` (a power of two)
/// and `levels`: the traversal depends on the geometry alone, so this is its work for any
/// environment (what the benchmark counts against the arithmetic floor). It takes about as
/// long as the prefilter.
pub fn prefilter_cells(size: usize, levels: usize) -> Result<u64, EnvError> {
    check_prefilter(size, levels, PrefilterMethod::Convolution)?;
    let flat = Cube::from_fn(size, |_| [1.0; 3]);
    let pyramid = Pyramid::new(&flat);
    let cells = std::sync::atomic::AtomicU64::new(0);
    for level in 1..levels {
        let alpha = level_alpha(level, levels);
        let size = (size >> level).max(1);
        Cube::from_fn_texel(size, |face, x, y| {
            let n: usize = super::convolve::output_points(size, face, x, y, alpha)
                .map(|(n, w)| pyramid.cells(n, alpha, w))
                .sum();
            cells.fetch_add(n as u64, Ordering::Relaxed);
            [0.0; 3]
        });
    }
    Ok(cells.into_inner())
}

/// Texels the prefilter computes for an environment of `size` and `levels`.
pub fn prefilter_texels(size: usize, levels: usize) -> usize {
    (1..levels).map(|l| 6 * ((size >> l).max(1)).pow(2)).sum()
}

fn trilinear(pyramid: &Pyramid<'_>, d: DVec3, mip: f64) -> Rgb {
    let lo = mip.floor() as usize;
    let hi = (lo + 1).min(pyramid.len() - 1);
    lerp_rgb(
        pyramid.mip(lo).sample(d),
        pyramid.mip(hi).sample(d),
        (mip - lo as f64) as f32,
    )
}
