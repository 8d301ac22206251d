//! Image-based lighting by the split-sum approximation: the Hammersley set, GGX importance
//! sampling and the DFG term (the BRDF lookup table) [Karis 2013].
//!
//! Twin: `shaders/ibl.wgsl`.

use crate::brdf::{
    g_smith_schlick_ggx, k_ibl, pow5, v_smith_ggx_correlated, ALPHA_FLOOR, MIN_SHADE_N_DOT_V,
};
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};

/// The default sample count of [`dfg`] in the catalogue and the command line.
pub const DFG_DEFAULT_SAMPLES: u32 = 1024;

/// The largest sample count the catalogue accepts: past 2²⁴, `i / n` and the radical inverse
/// are no longer distinct in `f32`.
pub const MAX_SAMPLES: u32 = 1 << 24;

/// Terms per partial sum in [`dfg`].
pub const DFG_SUM_BLOCK: u32 = 256;

/// The geometry term of the split-sum DFG integral.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum DfgModel {
    /// Separable Schlick-GGX with k = r²/2: the seed renderer's and the common tutorial's LUT.
    SchlickGgx = 0,
    /// Exact height-correlated Smith G2 (Filament's LUT).
    HeightCorrelated = 1,
}

impl DfgModel {
    /// Every model, in the order of their `u32` codes (the WGSL `model` argument).
    pub const ALL: [DfgModel; 2] = [DfgModel::SchlickGgx, DfgModel::HeightCorrelated];

    /// The command-line name: `schlick-ggx` or `height-correlated`.
    pub fn name(self) -> &'static str {
        match self {
            DfgModel::SchlickGgx => "schlick-ggx",
            DfgModel::HeightCorrelated => "height-correlated",
        }
    }

    /// The model of a WGSL `model` code; codes past the last model select the last.
    pub fn from_code(code: u32) -> DfgModel {
        if code == 0 {
            DfgModel::SchlickGgx
        } else {
            DfgModel::HeightCorrelated
        }
    }
}

/// Point i of the n-point Hammersley set, (i / n, radical inverse of i in base 2)
/// [Hammersley 1964; Dammertz 2012].
///
/// n = 0 is taken as 1. For i < n both components lie in `[0, 1)`.
#[inline]
pub fn hammersley<T: Real>(i: u32, n: u32) -> T::Vec2 {
    let radical_inverse = T::from_u32(i.reverse_bits()) * T::lit(1.0 / 4_294_967_296.0);
    T::Vec2::new(T::from_u32(i) / T::from_u32(n.max(1)), radical_inverse)
}

/// A GGX-distributed half vector in tangent space (z along the normal), from ξ ∈ `[0, 1)²`
/// [Walter et al. 2007; Karis 2013].
///
/// φ = 2π ξ.x, cos²θ = (1 − ξ.y) / (1 + (α² − 1) ξ.y). The density of the result is
/// D(h) (n·h). sin θ is computed from its own closed form, α² ξ.y / (1 − ξ.y + α² ξ.y),
/// rather than √(1 − cos²θ), which would lose the tiny angles of small α. ξ is clamped to
/// `[0, 1]`, α to `[ALPHA_FLOOR, 1]`; the result has unit length.
#[inline]
pub fn importance_sample_ggx<T: Real>(xi: T::Vec2, alpha: Alpha<T>) -> T::Vec3 {
    let a = alpha.0.clamp_to(T::lit(ALPHA_FLOOR), T::ONE);
    let a2 = a * a;
    let u = xi.x().saturate();
    let w = xi.y().saturate();
    let phi = T::lit(2.0 * core::f64::consts::PI) * u;
    let denom = (T::ONE - w) + a2 * w;
    let cos_theta = ((T::ONE - w) / denom).sqrt();
    let sin_theta = (a2 * w / denom).sqrt();
    T::Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// The split-sum second factor (scale, bias), with E_spec = f0 · scale + bias
/// [Karis 2013; Lagarde and de Rousiers 2014].
///
/// scale = ∫ (1 − F_c) f/F cos θ_l dω and bias = ∫ F_c f/F cos θ_l dω with F_c = (1 − v·h)⁵,
/// estimated from `sample_count` GGX-importance-sampled half vectors at the Hammersley set.
/// The estimate is deterministic and converges to the integral. n·v is clamped to
/// `[MIN_SHADE_N_DOT_V, 1]`, r to `[0, 1]`, and `sample_count` 0 is taken as 1.
#[inline]
pub fn dfg<T: Real>(
    n_dot_v: T,
    roughness: Roughness<T>,
    model: DfgModel,
    sample_count: u32,
) -> T::Vec2 {
    let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
    let roughness = Roughness(roughness.0.saturate());
    let alpha = roughness.alpha();
    let k = k_ibl(roughness);
    let v = T::Vec3::new(((T::ONE - nv) * (T::ONE + nv)).sqrt(), T::ZERO, nv);
    let n = sample_count.max(1);
    let (mut scale, mut bias) = (T::ZERO, T::ZERO);
    // Blocked summation: f32 sums of DFG_SUM_BLOCK terms, then a sum of the blocks, keeps
    // the rounding error near (block + n / block) ε rather than n ε.
    for first in (0..n).step_by(DFG_SUM_BLOCK as usize) {
        let (mut block_scale, mut block_bias) = (T::ZERO, T::ZERO);
        for i in first..n.min(first + DFG_SUM_BLOCK) {
            let h = importance_sample_ggx::<T>(hammersley::<T>(i, n), alpha);
            let v_dot_h = v.dot(h).saturate();
            let l = h * (T::lit(2.0) * v_dot_h) - v;
            let (n_dot_l, n_dot_h) = (l.z(), h.z());
            if n_dot_l > T::ZERO && n_dot_h > T::ZERO {
                // f/F · cos θ_l / pdf(l), with pdf(l) = D (n·h) / (4 v·h).
                let weight = match model {
                    DfgModel::SchlickGgx => {
                        g_smith_schlick_ggx(nv, n_dot_l, k) * v_dot_h / (n_dot_h * nv)
                    }
                    DfgModel::HeightCorrelated => {
                        T::lit(4.0) * v_smith_ggx_correlated(nv, n_dot_l, alpha) * n_dot_l * v_dot_h
                            / n_dot_h
                    }
                };
                let fc = pow5(T::ONE - v_dot_h);
                block_scale = block_scale + (T::ONE - fc) * weight;
                block_bias = block_bias + fc * weight;
            }
        }
        scale = scale + block_scale;
        bias = bias + block_bias;
    }
    let n = T::from_u32(n);
    T::Vec2::new(scale / n, bias / n)
}
