//! The visibility of glTF's KHR_materials_sheen lobe, whose distribution is the Charlie
//! distribution (`brdf::d_charlie`): the cheap term of Ashikhmin and Premože as Neubelt and
//! Pettineo use it, and the Smith-style term from Estevez and Kulla's fit of the Charlie Λ.
//!
//! Twin: `shaders/sheen.wgsl` (needs `brdf` for its floors). α is (sheen roughness)², as the
//! extension defines it; cosines first.

use crate::brdf::{COSINE_FLOOR, MIN_SHADE_ROUGHNESS};
use crate::catalogue::declare::catalogue;
use crate::real::{Alpha, Real, Vector3};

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
}
