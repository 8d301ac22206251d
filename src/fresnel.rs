//! Fresnel reflectance beyond Schlick's approximation: f0 from an index of refraction and the
//! specular colour of glTF's KHR_materials_ior and KHR_materials_specular, the exact
//! unpolarised Fresnel equations of a dielectric (with total internal reflection) and of a
//! conductor (complex index of refraction n + ik per channel), and the F82-tint model that
//! fits a metal's measured dip near grazing.
//!
//! Twin: `shaders/fresnel.wgsl`. The cosine comes first, then the indices (docs/SPEC.md).
//! Every index is a ratio of the medium on the far side to the incident one. Schlick's terms
//! stay in `brdf`; these sit beside them so that a renderer can measure what Schlick costs
//! (tests/physics.rs does, for glass).

use crate::brdf::fresnel_schlick;
use crate::catalogue::declare::catalogue;
use crate::real::{Components, Real, Vector3};

/// The largest index of refraction the terms distinguish. Squares and fourth powers of
/// indices up to it stay finite in `f32`; f0 at 1e4 is 1 − 4e-4, already a mirror.
pub const IOR_MAX: f64 = 1e4;

/// The smallest relative index the exact terms use, 1 / [`IOR_MAX`]; a ratio of 0 is no
/// medium at all.
pub const ETA_MIN: f64 = 1.0 / IOR_MAX;

/// The largest extinction coefficient k the conductor term uses: 4 η² k² stays finite in
/// `f32` at [`IOR_MAX`]. Metals in the visible range have k below 10.
pub const EXTINCTION_MAX: f64 = 1e4;

/// glTF's default index of refraction, that of f0 = 0.04 (KHR_materials_ior).
pub const DEFAULT_IOR: f64 = 1.5;

/// The cosine at which the F82-tint model sets its tint, 1/7 (θ ≈ 81.8°): where
/// μ (1 − μ)⁶ peaks, so the correction is strongest where measured metals dip [Hoffman 2019].
pub const F82_COSINE: f64 = 1.0 / 7.0;

/// The absolute part of the exact terms' `f32` bound, for the neighbourhood of the critical
/// angle (η < 1, sin θ_i → η), where F has a square-root singularity in η² − sin² θ_i. That
/// difference of two rounded squares keeps an error of a part in 2²⁴ of η², so F moves by up
/// to 5e-3 there (measured at η = 0.08, 2·10⁷ rows near the critical cosine) in any `f32`
/// evaluation without exact products. Away from it (|η² − sin² θ_i| above 5% of the larger
/// of η² and cos² θ_i) the ULP bound holds alone; tests/fresnel.rs checks both.
pub const CRITICAL_ANGLE_ABS: f64 = 6e-3;

catalogue! {
    module: Fresnel;

    /// Normal-incidence reflectance of a dielectric of index `ior` in air,
    /// f0 = ((ior − 1) / (ior + 1))² (KHR_materials_ior).
    ///
    /// `ior` is clamped to `[1, IOR_MAX]`: the extension's indices are at least 1; NaN reads
    /// as 1 (f0 = 0). At 1.5, the extension's default, it returns 0.04 correctly rounded,
    /// the core model's f0, so that a material without KHR_materials_ior shades bit for bit
    /// as the core model does on every device (the quotient squared rounds to 0.040000003 in
    /// `f32`, and a GPU's division is not correctly rounded).
    #[entry(formula = "((ior − 1) / (ior + 1))²",
            source = "Khronos KHR_materials_ior; Fresnel 1823 at normal incidence", tolerance = Tolerance::ulp(4.0))]
    #[inline]
    pub fn f0_from_ior<T: Real>(#[Ior] ior: T) -> T {
        if ior == T::lit(DEFAULT_IOR) {
            return T::lit(0.04);
        }
        f0_quotient(ior)
    }

    /// The dielectric f0 of KHR_materials_specular,
    /// min(f0_from_ior(ior) · specular_color, 1) · specular. Its f90 is `specular` itself.
    ///
    /// `ior` clamps as [`f0_from_ior`], `specular_color` to `[0, 1e18]` per channel (the
    /// extension lets it pass 1 so that f0 can reach 1 at any ior), `specular` to `[0, 1]`.
    #[entry(formula = "min(((ior − 1) / (ior + 1))² · specular_color, 1) · specular",
            source = "Khronos KHR_materials_specular", tolerance = Tolerance::ulp(6.0))]
    #[inline]
    pub fn dielectric_f0<T: Real>(
        #[Ior] ior: T,
        #[Factor] specular_color: T::Vec3,
        #[Reflectance] specular: T,
    ) -> T::Vec3 {
        let f0 = f0_from_ior(ior);
        let colour = specular_color.map(|c| c.clamp_to(T::ZERO, T::lit(1e18)));
        (colour * f0).map(|c| c.min(T::ONE)) * specular.saturate()
    }

    /// The exact Fresnel reflectance of a smooth dielectric interface for unpolarised light,
    /// F = (R_s² + R_p²) / 2, with η the index of the far medium over the incident one and
    /// c = cos θ_i; 1 under total internal reflection (η < 1 past the critical angle).
    ///
    /// With g = η cos θ_t = √(η² − 1 + c²), the amplitudes are written so that neither
    /// cancels as η → 1 (where F → 0): R_s = (1 − η²) / (c + g)² and
    /// R_p = (η² − 1)(c² η² − sin² θ_i) / (η² c + g)², equal to the textbook
    /// (c − g) / (c + g) and (η² c − g) / (η² c + g). c is clamped to `[0, 1]`, η to
    /// `[ETA_MIN, IOR_MAX]`, the result to at most 1. At η = 1 there is no interface and
    /// F = 0, also at c = 0 where every other η gives 1.
    #[entry(formula = "(R_s² + R_p²) / 2, R_s = (c − g) / (c + g), R_p = (η² c − g) / (η² c + g), g = √(η² − 1 + c²); 1 if η² − 1 + c² < 0",
            source = "Fresnel 1823; Born and Wolf, Principles of Optics §1.5; Walter et al. 2007, eq. 22", tolerance = Tolerance::new(16.0, CRITICAL_ANGLE_ABS))]
    #[inline]
    pub fn fresnel_dielectric<T: Real>(#[Cosine] cos_theta_i: T, #[RelativeIor] eta: T) -> T {
        let c = cos_theta_i.saturate();
        let e = eta.clamp_to(T::lit(ETA_MIN), T::lit(IOR_MAX));
        let e2 = e * e;
        // η² − sin² θ_i, with sin² θ_i = (1 − c)(1 + c): η² cos² θ_t.
        let s2 = (T::ONE - c) * (T::ONE + c);
        let g2 = eta_squared_less_sine_squared(e, c, s2);
        if g2 < T::ZERO {
            return T::ONE;
        }
        let g = g2.sqrt();
        let (ds, dp) = (c + g, e2 * c + g);
        if !(ds > T::ZERO && dp > T::ZERO) {
            return T::ZERO;
        }
        // 1 − η² and η² − 1 as products, exact for η near 1.
        let one_minus_e2 = (T::ONE - e) * (T::ONE + e);
        let rs = one_minus_e2 / (ds * ds);
        // c² (η² + 1) − 1 as c² η² − s², which cancels only where it vanishes (Brewster's
        // angle), not as η → 0 at normal incidence.
        let rp = -one_minus_e2 * (c * c * e2 - s2) / (dp * dp);
        // Rounding can lift the sum past 1 at grazing c (by an ULP): F is a share.
        (T::lit(0.5) * (rs * rs + rp * rp)).min(T::ONE)
    }

    /// The exact Fresnel reflectance of a conductor for unpolarised light, per channel, for a
    /// complex index n = η + i k relative to the incident medium (for a metal in air, its
    /// measured n and k at the channel's wavelength).
    ///
    /// With a + i b = √(n² − sin² θ_i) (the principal root, a ≥ 0),
    /// R_s = ((a − c)² + b²) / ((a + c)² + b²) and
    /// R_p = R_s ((a c − s²)² + (b c)²) / ((a c + s²)² + (b c)²), s² = 1 − c². a² and b² are
    /// (t ± x) / 2 with x = η² − k² − s² and t = √(x² + 4 η² k²), each taken from whichever of
    /// that form and 2 η² k² / (t ∓ x) does not cancel. At k = 0 this is
    /// [`fresnel_dielectric`]. c is clamped to `[0, 1]`, η to `[ETA_MIN, IOR_MAX]`, k to
    /// `[0, EXTINCTION_MAX]`, the result to at most 1; where both denominators vanish (η = 1,
    /// k = 0, c = 0) F = 0.
    #[entry(formula = "(R_s + R_p) / 2, R_s = |c − w|² / |c + w|², R_p = |n² c − w|² / |n² c + w|², w = √(n² − 1 + c²), n = η + i k",
            source = "Born and Wolf, Principles of Optics §14.2; Lagarde 2013, Memo on Fresnel equations", tolerance = Tolerance::new(24.0, CRITICAL_ANGLE_ABS))]
    #[inline]
    pub fn fresnel_conductor<T: Real>(
        #[Cosine] cos_theta_i: T,
        #[RelativeIor] eta: T::Vec3,
        #[Extinction] k: T::Vec3,
    ) -> T::Vec3 {
        let c = cos_theta_i.saturate();
        let (eta, k) = (eta.components(), k.components());
        let channel = |i: usize| {
            let n = eta[i].clamp_to(T::lit(ETA_MIN), T::lit(IOR_MAX));
            let k = k[i].clamp_to(T::ZERO, T::lit(EXTINCTION_MAX));
            conductor_channel(c, n, k)
        };
        T::Vec3::new(channel(0), channel(1), channel(2))
    }

    /// The F82-tint model of a metal's Fresnel reflectance: Schlick's curve from f0, less
    /// b μ (1 − μ)⁶ with b chosen so that F(1/7) is `f82_tint` times Schlick's value there,
    /// b = F_s(1/7) (1 − tint) / ((1/7) (6/7)⁶). A tint of 1 is Schlick's curve; below 1 it
    /// dips near grazing as measured metals do.
    ///
    /// μ, f0 and the tint are clamped to `[0, 1]`. The result is clamped below at 0: for a
    /// dark f0 with a dark tint the correction passes Schlick's value (f0 = tint = 0 at μ =
    /// 0.5 would give −0.5 (1/2)⁵ ≈ −0.016); it is at most 1. Where the two terms nearly
    /// cancel, both up to 1, the `f32` error is a few roundings of them (6e-7 absolute
    /// bounds it, 4e-7 measured), whatever the result's own size.
    #[entry(formula = "max(F_s(μ) − b μ (1 − μ)⁶, 0), F_s = f0 + (1 − f0)(1 − μ)⁵, b = F_s(1/7) (1 − f82_tint) / ((1/7)(6/7)⁶)",
            source = "Hoffman 2019, Fresnel Equations Considered Harmful; Kutz et al. 2021 (Adobe Standard Material); OpenPBR 2024", tolerance = Tolerance::new(16.0, 6e-7))]
    #[inline]
    pub fn fresnel_f82_tint<T: Real>(
        #[Cosine] cos_theta_i: T,
        #[Reflectance] f0: T::Vec3,
        #[Reflectance] f82_tint: T::Vec3,
    ) -> T::Vec3 {
        let mu = cos_theta_i.saturate();
        let mu_bar = T::lit(F82_COSINE);
        // b / F_s(1/7) = (1 − tint) / ((1/7)(6/7)⁶): a constant times 1 − tint.
        let scale = T::lit(1.0 / (F82_COSINE * (1.0 - F82_COSINE).powi(6)));
        let b = fresnel_schlick(f0, mu_bar) * (T::Vec3::splat(T::ONE) - f82_tint.saturate()) * scale;
        let y = T::ONE - mu;
        let y3 = y * y * y;
        let dip = b * (mu * y3 * y3);
        (fresnel_schlick(f0, mu) - dip).map(|f| f.max(T::ZERO))
    }
}

/// ((n − 1) / (n + 1))² with n clamped to `[1, IOR_MAX]`: [`f0_from_ior`] without its
/// default's correctly rounded 0.04. The iridescent film compares its base's f0 against
/// this, where `f32` and `f64` then agree that glTF's default dielectric lies below a film
/// of index 1.5 (both round the quotient's square above 0.04).
#[inline]
pub(crate) fn f0_quotient<T: Real>(ior: T) -> T {
    let n = ior.clamp_to(T::ONE, T::lit(IOR_MAX));
    let r = (n - T::ONE) / (n + T::ONE);
    r * r
}

/// η² − sin² θ_i (η² cos² θ_t), from whichever of η² − s² and (η − 1)(η + 1) + c² rounds
/// less: the first where η² < c², the second elsewhere. At η = 1 + 1e-6 and grazing c, η² − s²
/// would leave only the roundings of its two terms; at η = 1e-4 and c = 1, (η − 1)(η + 1) + c²
/// would. Where the two terms of the chosen form cancel (the critical angle, for η < 1), the
/// result keeps an absolute error of a few parts in 2²⁴ of c², as in any `f32` evaluation.
#[inline]
pub(crate) fn eta_squared_less_sine_squared<T: Real>(e: T, c: T, s2: T) -> T {
    if e * e < c * c {
        e * e - s2
    } else {
        (e - T::ONE) * (e + T::ONE) + c * c
    }
}

/// One channel of [`fresnel_conductor`], n and k already clamped.
#[inline]
fn conductor_channel<T: Real>(c: T, n: T, k: T) -> T {
    let s2 = (T::ONE - c) * (T::ONE + c);
    let x = eta_squared_less_sine_squared(n, c, s2) - k * k;
    let nk2 = T::lit(4.0) * n * n * k * k;
    let t = (x * x + nk2).sqrt();
    // a² = (t + x) / 2 and b² = (t − x) / 2; where one of the sums cancels, its product
    // form (t² − x²) / (2 (t ∓ x)) = 2 η² k² / (t ∓ x) does not.
    let (a2, b2) = if x >= T::ZERO {
        let a2 = T::lit(0.5) * (t + x);
        let b2 = if a2 > T::ZERO {
            T::lit(0.5) * nk2 / (t + x)
        } else {
            T::ZERO
        };
        (a2, b2)
    } else {
        let b2 = T::lit(0.5) * (t - x);
        (T::lit(0.5) * nk2 / (t - x), b2)
    };
    let a = a2.sqrt();
    let rs_num = (a - c) * (a - c) + b2;
    let rs_den = (a + c) * (a + c) + b2;
    let (ac, bc2) = (a * c, b2 * c * c);
    let rp_num = (ac - s2) * (ac - s2) + bc2;
    let rp_den = (ac + s2) * (ac + s2) + bc2;
    if rs_den <= T::ZERO {
        return T::ZERO;
    }
    let rs = rs_num / rs_den;
    let rp = if rp_den > T::ZERO {
        rs * (rp_num / rp_den)
    } else {
        rs
    };
    (T::lit(0.5) * (rs + rp)).min(T::ONE)
}
