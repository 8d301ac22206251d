//! Image-based lighting by the split-sum approximation: the Hammersley set, GGX importance
//! sampling (of the distribution and of the visible normals) and the DFG term (the BRDF
//! lookup table) [Karis 2013].
//!
//! Twin: `shaders/ibl.wgsl`.

use crate::brdf::{
    g_smith_ggx_correlated, g_smith_schlick_ggx, k_ibl, lambda_ggx, pow5, ALPHA_FLOOR,
    MIN_SHADE_N_DOT_V,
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

/// A GGX half vector in tangent space drawn from the distribution of normals visible from
/// v, D_v(h) = G1(v) max(0, v·h) D(h) / (n·v), by the spherical-cap construction
/// [Heitz 2018; Dupuy and Benyoub 2023].
///
/// v is a tangent-space direction (z along the normal) of any nonzero length; its z is
/// clamped to ≥ 0, and a zero vector is taken as the normal. ξ is clamped to `[0, 1]`, α to
/// `[ALPHA_FLOOR, 1]`. The result has unit length and v·h ≥ 0 for v above the horizon.
#[inline]
pub fn importance_sample_ggx_visible<T: Real>(xi: T::Vec2, v: T::Vec3, alpha: Alpha<T>) -> T::Vec3 {
    let a = alpha.0.clamp_to(T::lit(ALPHA_FLOOR), T::ONE);
    // v in the configuration where the microsurface is the unit hemisphere.
    let stretched = T::Vec3::new(a * v.x(), a * v.y(), v.z().max(T::ZERO));
    let len2 = stretched.dot(stretched);
    let wi = if len2 > T::ZERO {
        stretched / len2.sqrt()
    } else {
        T::Vec3::new(T::ZERO, T::ZERO, T::ONE)
    };
    // A uniform direction on the spherical cap z ≥ −wi.z, offset by wi: a visible normal.
    let phi = T::lit(2.0 * core::f64::consts::PI) * xi.x().saturate();
    // z = (1 − ξ.y)(1 + wi.z) − wi.z, written as 1 − s with s = ξ.y (1 + wi.z) so that
    // neither z nor sin²θ = s (2 − s) cancels.
    let s = xi.y().saturate() * (T::ONE + wi.z());
    let z = T::ONE - s;
    let sin_theta = (s * (T::lit(2.0) - s)).max(T::ZERO).sqrt();
    let h = T::Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), z) + wi;
    // Back to the microsurface of width α.
    let unstretched = T::Vec3::new(a * h.x(), a * h.y(), h.z().max(T::ZERO));
    let len2 = unstretched.dot(unstretched);
    if len2 > T::ZERO {
        unstretched / len2.sqrt()
    } else {
        T::Vec3::new(T::ZERO, T::ZERO, T::ONE)
    }
}

/// The split-sum second factor (scale, bias), with E_spec = f0 · scale + bias
/// [Karis 2013; Lagarde and de Rousiers 2014].
///
/// scale = ∫ (1 − F_c) f/F cos θ_l dω and bias = ∫ F_c f/F cos θ_l dω with F_c = (1 − v·h)⁵,
/// estimated from `sample_count` half vectors at the Hammersley set (shifted by half a cell),
/// importance-sampled from
/// GGX's visible normals ([`importance_sample_ggx_visible`]). With that density every weight
/// f/F cos θ_l / pdf is G2 / G1(v), bounded by 1 for the height-correlated model, which keeps
/// grazing n·v as accurate as normal incidence. The estimate is deterministic and converges
/// to the integral. n·v is clamped to `[MIN_SHADE_N_DOT_V, 1]`, r to `[0, 1]`, and
/// `sample_count` 0 is taken as 1.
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
    // 1 / G1(v) of the sampling density, G1 = 1 / (1 + Λ(v)).
    let inv_g1_v = T::ONE + lambda_ggx(nv, alpha);
    let n = sample_count.max(1);
    // The Hammersley set shifted by half a cell: a midpoint rule rather than a left-endpoint
    // one, which removes a bias of about 0.5 / n.
    let half_cell = T::lit(0.5) / T::from_u32(n);
    let (mut scale, mut bias) = (T::ZERO, T::ZERO);
    // Blocked summation: f32 sums of DFG_SUM_BLOCK terms, then a sum of the blocks, keeps
    // the rounding error near (block + n / block) ε rather than n ε.
    for first in (0..n).step_by(DFG_SUM_BLOCK as usize) {
        let (mut block_scale, mut block_bias) = (T::ZERO, T::ZERO);
        for i in first..n.min(first + DFG_SUM_BLOCK) {
            let point = hammersley::<T>(i, n);
            let xi = T::Vec2::new(point.x() + half_cell, point.y() + half_cell);
            let h = importance_sample_ggx_visible::<T>(xi, v, alpha);
            let v_dot_h = v.dot(h).saturate();
            let n_dot_l = (T::lit(2.0) * v_dot_h * h.z() - nv).min(T::ONE);
            if n_dot_l > T::ZERO {
                // f/F · cos θ_l / pdf(l) = G2 / G1(v), with pdf(l) = G1(v) D / (4 n·v).
                let g2 = match model {
                    DfgModel::SchlickGgx => g_smith_schlick_ggx(nv, n_dot_l, k),
                    DfgModel::HeightCorrelated => g_smith_ggx_correlated(nv, n_dot_l, alpha),
                };
                let weight = g2 * inv_g1_v;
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
