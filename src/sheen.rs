//! The visibility of glTF's KHR_materials_sheen lobe, whose distribution is the Charlie
//! distribution (`brdf::d_charlie`): the cheap term of Ashikhmin and Premože as Neubelt and
//! Pettineo use it, and the Smith-style term from Estevez and Kulla's fit of the Charlie Λ.
//!
//! Twin: `shaders/sheen.wgsl` (needs `brdf`, and `ibl` for the Hammersley set). α is (sheen roughness)², as the
//! extension defines it; cosines first.

use core::f64::consts::PI;

use crate::brdf::{d_charlie, COSINE_FLOOR, MIN_SHADE_N_DOT_V, MIN_SHADE_ROUGHNESS};
use crate::catalogue::declare::catalogue;
use crate::ibl::{hammersley, DFG_SUM_BLOCK, MAX_SAMPLES};
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};

/// Samples per call of [`sheen_albedo`] by default.
pub const SHEEN_DEFAULT_SAMPLES: u32 = 1024;

/// Estevez and Kulla's fit L(x) = a / (1 + b x^c) + d x + e of the Charlie ln Λ, its five
/// coefficients at α = 1 (first) and α = 0 (second), interpolated by (1 − α)².
const CHARLIE_L_FIT: [[f64; 2]; 5] = [
    [21.5473, 25.3245],
    [3.82987, 3.32435],
    [0.19823, 0.16801],
    [-1.97760, -1.27393],
    [-4.32054, -4.85967],
];

/// L(x) of [`lambda_sheen`] at the interpolation weight w = (1 − α)².
#[inline]
fn charlie_l<T: Real>(x: T, w: T) -> T {
    let coefficient = |k: usize| {
        let [one, zero] = CHARLIE_L_FIT[k];
        T::lit(one) + (T::lit(zero) - T::lit(one)) * w
    };
    let (a, b, c, d, e) = (
        coefficient(0),
        coefficient(1),
        coefficient(2),
        coefficient(3),
        coefficient(4),
    );
    a / (T::ONE + b * x.powf(c)) + d * x + e
}

/// A view of the Charlie sheen lobe: n·v, sin θ_v, Λ(n·v) and α, what every light direction
/// of its directional albedo shares.
pub(crate) struct SheenView<T: Real> {
    n_dot_v: T,
    sin_v: T,
    lambda_v: T,
    alpha: Alpha<T>,
}

impl<T: Real> SheenView<T> {
    /// The view at `n_dot_v` (in `(0, 1]`) of the lobe of `alpha`.
    pub(crate) fn new(n_dot_v: T, alpha: Alpha<T>) -> Self {
        SheenView {
            n_dot_v,
            sin_v: ((T::ONE - n_dot_v) * (T::ONE + n_dot_v)).sqrt(),
            lambda_v: lambda_sheen(n_dot_v, alpha),
            alpha,
        }
    }

    /// D V n·l for light at `n_dot_l` and the azimuth of cosine `cos_phi` from the view's:
    /// D / (4 n·v (1 + Λ(n·v) + Λ(n·l))) with n·h = (n·v + n·l) / |v + l|, the integrand of
    /// both the sheen table's quadrature and [`sheen_albedo`].
    pub(crate) fn lobe_cosine_weighted(&self, n_dot_l: T, cos_phi: T) -> T {
        let (nv, mu_l) = (self.n_dot_v, n_dot_l);
        let sin_l = ((T::ONE - mu_l) * (T::ONE + mu_l)).sqrt();
        // |v + l|² = 2 (1 + v·l).
        let v_dot_l = nv * mu_l + self.sin_v * sin_l * cos_phi;
        let n_dot_h = ((nv + mu_l) / (T::lit(2.0) * (T::ONE + v_dot_l)).sqrt()).min(T::ONE);
        d_charlie(n_dot_h, self.alpha)
            / (T::lit(4.0) * nv * (T::ONE + self.lambda_v + lambda_sheen(mu_l, self.alpha)))
    }
}

catalogue! {
    module: Sheen;

    /// The sheen visibility of Ashikhmin and Premože as Neubelt and Pettineo use it for
    /// cloth, V = 1 / (4 (n·l + n·v − n·l n·v)) (glTF-Sample-Viewer's `V_Ashikhmin`,
    /// Filament's `V_Neubelt`).
    ///
    /// Both cosines are clamped to `[COSINE_FLOOR, 1]`; the denominator is evaluated as
    /// n·l + n·v (1 − n·l), a sum of non-negative terms.
    #[entry(formula = "1 / (4 (n·l + n·v − n·l n·v))",
            source = "Ashikhmin and Premože 2007; Neubelt and Pettineo 2013", tolerance = Tolerance::ulp(4.0))]
    #[inline]
    pub fn v_neubelt<T: Real>(#[Cosine] n_dot_v: T, #[Cosine] n_dot_l: T) -> T {
        let floor = T::lit(COSINE_FLOOR);
        let nv = n_dot_v.clamp_to(floor, T::ONE);
        let nl = n_dot_l.clamp_to(floor, T::ONE);
        T::ONE / (T::lit(4.0) * (nl + nv * (T::ONE - nl)))
    }

    /// Estevez and Kulla's fit of the Charlie distribution's Smith Λ:
    /// Λ(x) = exp(L(x)) for x < 1/2 and exp(2 L(1/2) − L(1 − x)) above, with
    /// L(x) = a / (1 + b x^c) + d x + e and each coefficient interpolated between its α = 1
    /// and α = 0 fits by (1 − α)².
    ///
    /// x = n·x is clamped to `[0, 1]`, α to `[MIN_SHADE_ROUGHNESS², 1]` (as `d_charlie`). Λ
    /// is continuous at x = 1/2 by construction, 7.7e8 at grazing and 6e-9 at the normal.
    /// exp multiplies the rounding of L, which reaches 20, by as much: 48 ULP measured on
    /// the CPU, 64 on lavapipe, over 10⁶ rows.
    #[entry(formula = "exp(L(x)) if x < 1/2 else exp(2 L(1/2) − L(1 − x)), L(x) = a / (1 + b x^c) + d x + e",
            source = "Estevez and Kulla 2017, Production Friendly Microfacet Sheen BRDF", tolerance = Tolerance::ulp(64.0), gpu_tolerance = Tolerance::ulp(128.0))]
    #[inline]
    pub fn lambda_sheen<T: Real>(#[Cosine] n_dot_x: T, #[Alpha] alpha: Alpha<T>) -> T {
        let x = n_dot_x.saturate();
        let floor = T::lit(MIN_SHADE_ROUGHNESS * MIN_SHADE_ROUGHNESS);
        let a = alpha.0.clamp_to(floor, T::ONE);
        let w = (T::ONE - a) * (T::ONE - a);
        let half = T::lit(0.5);
        if x < half {
            charlie_l(x, w).exp()
        } else {
            (T::lit(2.0) * charlie_l(half, w) - charlie_l(T::ONE - x, w)).exp()
        }
    }

    /// The Charlie sheen visibility, V = 1 / ((1 + Λ(n·v) + Λ(n·l)) 4 n·v n·l), Smith's
    /// height-correlated form with [`lambda_sheen`] (glTF-Sample-Viewer's `V_Sheen`).
    ///
    /// Both cosines are clamped to `[COSINE_FLOOR, 1]`, α as [`lambda_sheen`].
    #[entry(formula = "1 / ((1 + Λ(n·v) + Λ(n·l)) 4 n·v n·l)",
            source = "Estevez and Kulla 2017", tolerance = Tolerance::ulp(96.0), gpu_tolerance = Tolerance::ulp(128.0))]
    #[inline]
    pub fn v_sheen_charlie<T: Real>(#[Cosine] n_dot_v: T, #[Cosine] n_dot_l: T, #[Alpha] alpha: Alpha<T>) -> T {
        let floor = T::lit(COSINE_FLOOR);
        let nv = n_dot_v.clamp_to(floor, T::ONE);
        let nl = n_dot_l.clamp_to(floor, T::ONE);
        let g_inverse = T::ONE + lambda_sheen(nv, alpha) + lambda_sheen(nl, alpha);
        T::ONE / (g_inverse * (T::lit(4.0) * nv * nl))
    }

    /// KHR_materials_sheen's scaling of the layer beneath the sheen, for light from l seen
    /// from v: min(1 − max(c) E(n·v), 1 − max(c) E(n·l)), with c the sheen colour and E the
    /// sheen lobe's directional albedo (`lut::SheenLut`, read at `dfg_lut_uv(n·x, r)`). For
    /// image-based light pass E(n·v) twice.
    ///
    /// c is clamped to `[0, 1]` per channel, each E to `[0, ∞)`, the result to `[0, 1]`:
    /// where the lobe itself reflects more than it receives (E > 1 at low sheen roughness
    /// and grazing views, with Estevez and Kulla's Λ) nothing is left beneath it.
    #[entry(formula = "clamp(min(1 − max(c) E(n·v), 1 − max(c) E(n·l)), 0, 1)",
            source = "Khronos KHR_materials_sheen (albedo scaling)", tolerance = Tolerance::new(2.0, 1.2e-7))]
    #[inline]
    pub fn sheen_albedo_scaling<T: Real>(
        #[Reflectance] sheen_color: T::Vec3,
        #[Factor] albedo_v: T,
        #[Factor] albedo_l: T,
    ) -> T {
        let c = sheen_color.saturate();
        let m = c.x().max(c.y()).max(c.z());
        let e = albedo_v.max(T::ZERO).max(albedo_l.max(T::ZERO));
        (T::ONE - m * e).saturate()
    }

    /// KHR_materials_sheen's directional albedo E(n·v, r) by Monte Carlo, for the sheen
    /// table's GPU baker: `samples` light directions uniform over the hemisphere (n·l and
    /// the azimuth from the Hammersley set, shifted by half a cell), E ≈ (2π / N) Σ D V n·l
    /// with D = `d_charlie`, V = `v_sheen_charlie`, in the blocked sums of `dfg`. The
    /// quadrature of `lut::SheenLut` is the converged reference; this estimate converges to
    /// it (tests/references.rs).
    ///
    /// n·v is clamped to `[MIN_SHADE_N_DOT_V, 1]`, r to `[0, 1]` (α floored as `d_charlie`
    /// floors it), `samples` to `[1, MAX_SAMPLES]` (its cost is linear in it). Its `f32`
    /// bound is `d_charlie`'s: sin^(1/α) θ_h raises the rounding of n·h to the power 1/α,
    /// up to 494 at the floor.
    #[entry(formula = "E = ∫ D_Charlie(n·h) V_Charlie(n·v, n·l) n·l dω_l ≈ (2π / N) Σ D V n·l, l uniform over the hemisphere",
            source = "Khronos KHR_materials_sheen; Estevez and Kulla 2017", tolerance = Tolerance::new(1024.0, 2e-5))]
    #[inline]
    pub fn sheen_albedo<T: Real>(
        #[Cosine] n_dot_v: T,
        #[Roughness] sheen_roughness: Roughness<T>,
        #[option(SampleCount, SHEEN_DEFAULT_SAMPLES)] samples: u32,
    ) -> T {
        let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
        let r = sheen_roughness.0.saturate();
        let view = SheenView::new(nv, Alpha(r * r));
        let n = samples.clamp(1, MAX_SAMPLES);
        let half_cell = T::lit(0.5) / T::from_u32(n);
        let mut sum = T::ZERO;
        for first in (0..n).step_by(DFG_SUM_BLOCK as usize) {
            let mut block = T::ZERO;
            for i in first..n.min(first + DFG_SUM_BLOCK) {
                let point = hammersley::<T>(i, n);
                // The azimuth from the view's, in [−π, π] where WGSL's cos is accurate.
                let phi = T::lit(PI) * (T::lit(2.0) * (point.y() + half_cell) - T::ONE);
                block = block + view.lobe_cosine_weighted(point.x() + half_cell, phi.cos());
            }
            sum = sum + block;
        }
        T::lit(2.0 * PI) * sum / T::from_u32(n)
    }
}
