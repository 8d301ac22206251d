//! GGX prefiltering of an environment into roughness levels, each sample read from the
//! source mip that matches its solid angle.

use core::f64::consts::PI;

use glam::{DVec2, DVec3};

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

/// Default samples per prefiltered texel.
pub const PREFILTER_DEFAULT_SAMPLES: u32 = 256;

/// GGX-prefiltered copies of `env` for `levels` roughness levels [Karis 2013]: level 0 is the
/// environment itself, level l has half the size of the one before and roughness
/// [`level_roughness`]. Each texel is the n·l-weighted mean of `samples` GGX samples around
/// its direction (n = v = r), each read from the source mip whose texel solid angle matches
/// the sample's (Colbert and Křivánek 2007), which keeps a bright texel from turning into
/// fireflies. `progress` is called with the texels finished so far.
pub fn prefilter(
    env: &Cube,
    levels: usize,
    samples: u32,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Cube>, EnvError> {
    // The request is checked before the environment is copied.
    check_levels(levels, samples)?;
    prefilter_owned(env.clone(), levels, samples, progress)
}

/// 1 to 16 levels and at least one sample.
fn check_levels(levels: usize, samples: u32) -> Result<(), EnvError> {
    if levels == 0 || levels > 16 || samples == 0 {
        return Err(EnvError::Levels { levels, samples });
    }
    Ok(())
}

/// [`prefilter`] of an environment it takes: the environment becomes level 0 of the result
/// and is read in place as the base of the source mips, so that the peak memory is the
/// output plus the source's coarser mips (a third of level 0), not three copies of level 0.
pub fn prefilter_owned(
    env: Cube,
    levels: usize,
    samples: u32,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Cube>, EnvError> {
    check_levels(levels, samples)?;
    let mut coarser: Vec<Cube> = Vec::new();
    while coarser.last().unwrap_or(&env).size > 1 {
        let next = coarser.last().unwrap_or(&env).downsample();
        coarser.push(next);
    }
    let texel_solid_angle = 4.0 * PI / (6.0 * (env.size * env.size) as f64);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut out = Vec::with_capacity(levels);
    {
        let mips = Mips {
            base: &env,
            coarser: &coarser,
        };
        for level in 1..levels {
            let size = (env.size >> level).max(1);
            let roughness = Roughness(level_roughness(level, levels));
            debug_assert_eq!(roughness_to_lod(roughness, levels as u32), level as f64);
            let alpha = Alpha(roughness.alpha().0.max(1e-4));
            let mips = &mips;
            let done = &done;
            let cube = Cube::from_fn(size, |n| {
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
                    let mip = (0.5 * (sample_solid_angle / texel_solid_angle).log2() + 1.0)
                        .clamp(0.0, mips.coarser.len() as f64);
                    let c = trilinear(mips, l, mip);
                    for k in 0..3 {
                        sum[k] += c[k] as f64 * n_dot_l;
                    }
                    weight += n_dot_l;
                }
                let n_done = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if n_done.is_multiple_of(4096) {
                    progress(n_done);
                }
                sum.map(|s| (s / weight.max(f64::MIN_POSITIVE)) as f32)
            });
            out.push(cube);
        }
    }
    progress(done.load(std::sync::atomic::Ordering::Relaxed));
    out.insert(0, env);
    Ok(out)
}

/// The source mips of the prefilter: level 0 borrowed, the coarser ones owned.
struct Mips<'a> {
    base: &'a Cube,
    coarser: &'a [Cube],
}

impl Mips<'_> {
    fn level(&self, i: usize) -> &Cube {
        if i == 0 {
            self.base
        } else {
            &self.coarser[(i - 1).min(self.coarser.len().saturating_sub(1))]
        }
    }
}

/// Texels the prefilter computes for an environment of `size` and `levels`.
pub fn prefilter_texels(size: usize, levels: usize) -> usize {
    (1..levels).map(|l| 6 * ((size >> l).max(1)).pow(2)).sum()
}

fn trilinear(mips: &Mips<'_>, d: DVec3, mip: f64) -> Rgb {
    let lo = mip.floor() as usize;
    let hi = (lo + 1).min(mips.coarser.len());
    lerp_rgb(
        mips.level(lo).sample(d),
        mips.level(hi).sample(d),
        (mip - lo as f64) as f32,
    )
}
