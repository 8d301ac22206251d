//! Thin-film iridescence for glTF's KHR_materials_iridescence: the Fresnel reflectance of a
//! dielectric film over a base, in the approximate form of Belcour and Barla 2017 that the
//! extension specifies (Schlick's reflectance at each interface, phase shifts of 0 or π, the
//! spectral integral evaluated in Fourier space against Gaussian fits of the CIE 1931 colour
//! matching functions, and the series cut after its second order).
//!
//! Twin: `shaders/iridescence.wgsl` (needs `brdf` and `fresnel`). Lengths are in
//! nanometres, indices are absolute (against vacuum), the cosine comes first. tests/iridescence.rs
//! measures the approximation against the film's exact reflectance (a transfer-matrix
//! computation, integrated over the spectrum).

use crate::brdf::{one_minus_pow5_complement, pow5};
use crate::catalogue::declare::catalogue;
use crate::fresnel::{f0_quotient, CRITICAL_ANGLE_ABS, IOR_MAX};
use crate::real::{Components, Real, Vector3};
use core::f64::consts::{PI, TAU};

/// The thickest film the term distinguishes, 1 mm. Far below it (past about 10 µm) the
/// Fourier terms have decayed to 0 in `f64` and the film reflects its incoherent sum.
pub const THICKNESS_MAX: f64 = 1e6;

/// The longest optical path difference [`iridescence_sensitivity`] distinguishes: the second
/// order's through the thickest film at the largest index.
pub const OPD_MAX: f64 = 4.0 * IOR_MAX * THICKNESS_MAX;

/// The largest base f0 the film term reads; the base's index (1 + √f0) / (1 − √f0) is
/// 4e4 there, where f0 = 1 would make it infinite.
pub const BASE_F0_MAX: f64 = 0.9999;

/// One Gaussian of the fit: its amplitude √(2π var) · val / ∫ȳ (normalised so that a
/// constant spectrum of 1 gives Y = 1), its mean frequency `pos` in cycles per nanometre
/// (the fit's 1/m scaled by 1e-9) and the `var` that sets its decay with the path.
struct Lobe {
    val: f64,
    pos: f64,
    var: f64,
}

/// The fit's normalisation, ∫ȳ(λ) dλ in metres.
const Y_INTEGRAL: f64 = 1.0685e-7;

/// The fits of x̄, ȳ, z̄ in Fourier space, and the second lobe of x̄ [Belcour and Barla 2017,
/// supplemental; KHR_materials_iridescence].
const LOBES: [Lobe; 4] = [
    Lobe {
        val: 5.4856e-13,
        pos: 1.6810e6,
        var: 4.3278e9,
    },
    Lobe {
        val: 4.4201e-13,
        pos: 1.7953e6,
        var: 9.3046e9,
    },
    Lobe {
        val: 5.2481e-13,
        pos: 2.2084e6,
        var: 6.6121e9,
    },
    Lobe {
        val: 9.7470e-14,
        pos: 2.2399e6,
        var: 4.5282e9,
    },
];

/// CIE XYZ to linear Rec. 709 (sRGB) primaries, D65 white, by rows (the extension's
/// `XYZ_TO_REC709`, transposed from GLSL's columns).
pub const XYZ_TO_REC709: [[f64; 3]; 3] = [
    [3.2404542, -1.5371385, -0.4985314],
    [-0.9692660, 1.8760108, 0.0415560],
    [0.0556434, -0.2040259, 1.0572252],
];

/// One lobe of the sensitivity at optical path `opd` nm, shifted by `shift` radians:
/// a · cos(2π (pos · opd + shift / 2π)) · exp(−(2π opd)² var), with the cosine's argument
/// reduced to a whole number of cycles first (so that it stays within [−π, π], where WGSL's
/// `cos` is accurate, however long the path).
#[inline]
fn lobe<T: Real>(lobe: &Lobe, opd: T, shift: T) -> T {
    let amplitude = T::lit(lobe.val * (TAU * lobe.var).sqrt() / Y_INTEGRAL);
    let cycles = T::lit(lobe.pos * 1e-9) * opd + shift * T::lit(1.0 / TAU);
    let turn = cycles - (cycles + T::lit(0.5)).floor();
    let decay = T::lit((TAU * 1e-9).powi(2) * lobe.var) * opd * opd;
    amplitude * (T::lit(TAU) * turn).cos() * (T::ZERO - decay).exp()
}

/// n₂² cos² θ₂ = n₂² − n₁² sin² θ₁ for light entering the film (negative under total
/// internal reflection), from whichever of that form and (n₂ − n₁)(n₂ + n₁) + (n₁ c)² cancels
/// less: both cancel near the critical angle, the first between terms of size n₂², the second
/// between terms of size (n₁ c)². Without a division by n₂ first, whose rounding near the
/// critical angle moved the film's phase by 3e-4 in f32.
#[inline]
fn film_cosine_squared_scaled<T: Real>(n1: T, n2: T, c: T) -> T {
    let nc = n1 * c;
    if n2 * n2 < nc * nc {
        n2 * n2 - n1 * n1 * ((T::ONE - c) * (T::ONE + c))
    } else {
        (n2 - n1) * (n2 + n1) + nc * nc
    }
}

catalogue! {
    module: Iridescence;

    /// The colour of the interference term cos(2π · opd / λ + shift) seen through the CIE
    /// 1931 colour matching functions, in linear Rec. 709: the Fourier transform of each
    /// matching function, fitted by Gaussians, at the optical path difference `opd`
    /// (nanometres), with XYZ normalised so that a constant spectrum has Y = 1
    /// (KHR_materials_iridescence's `evalSensitivity`). The shift is per XYZ component, as
    /// the extension passes it.
    ///
    /// `opd` is clamped to `[0, OPD_MAX]`, each shift to `[0, 8π]`; NaN reads as 0. At
    /// opd = 0 and no shift it is the equal-energy white, (1.2054, 0.9483, 0.9100); it decays
    /// as exp(−(2π opd)² var), below 1e-15 past opd = 15 µm.
    #[entry(formula = "M_709 · Σ_k val_k √(2π var_k) cos(2π pos_k opd + shift) exp(−(2π opd)² var_k) / ∫ȳ",
            source = "Belcour and Barla 2017, §4 and supplemental; Khronos KHR_materials_iridescence", tolerance = Tolerance::new(16.0, 8e-6))]
    #[inline]
    pub fn iridescence_sensitivity<T: Real>(
        #[Nanometres] opd: T,
        #[Phase] shift: T::Vec3,
    ) -> T::Vec3 {
        let opd = opd.clamp_to(T::ZERO, T::lit(OPD_MAX));
        let [sx, sy, sz] = shift.components().map(|s| s.clamp_to(T::ZERO, T::lit(8.0 * PI)));
        let xyz = [
            lobe(&LOBES[0], opd, sx) + lobe(&LOBES[3], opd, sx),
            lobe(&LOBES[1], opd, sy),
            lobe(&LOBES[2], opd, sz),
        ];
        let row = |m: [f64; 3]| T::lit(m[0]) * xyz[0] + T::lit(m[1]) * xyz[1] + T::lit(m[2]) * xyz[2];
        T::Vec3::new(row(XYZ_TO_REC709[0]), row(XYZ_TO_REC709[1]), row(XYZ_TO_REC709[2]))
    }

    /// The Fresnel reflectance of a thin dielectric film (index `film_ior`, `thickness` nm)
    /// between an outside medium (`outside_ior`, 1 for air) and a base of normal-incidence
    /// reflectance `base_f0`, seen at cos θ₁ = `cos_theta_i`: the Airy series of the film's
    /// inner reflections, I = R₁₂ + R_s + Σ_{m=1,2} 2 C_m S_m, with the interfaces' Schlick
    /// reflectances R₁₂ = F(R₀, cos θ₁) and R₂₃ = F(R₁, cos θ₂), R_s = T₁₂₁² R₂₃ / (1 − R₁₂₃),
    /// C_m = (R_s − T₁₂₁) √R₁₂₃^m and S_m = `iridescence_sensitivity`(m · OPD, m φ), where
    /// OPD = 2 n_film d cos θ₂ and φ = φ₂₁ + φ₂₃, each π where the light reflects off a
    /// lower index (KHR_materials_iridescence, "Iridescence Fresnel"). The base's index is
    /// (1 + √f0) / (1 − √f0), real, for metals too (the extension's reading). 1 under total
    /// internal reflection in the film. Each channel is clamped to `[0, 1]`: the extension
    /// raises negative channels to 0, and its series also passes 1 where both interfaces
    /// reflect strongly (up to 1.93, for a film of index 3 over air at cos θ 0.23, where the
    /// exact film reflects 0.53), which refshade caps.
    ///
    /// c is clamped to `[0, 1]`, both indices to `[1, IOR_MAX]`, `thickness` to
    /// `[0, THICKNESS_MAX]`, `base_f0` to `[0, BASE_F0_MAX]` per channel (the extension adds
    /// 1e-4, which at f0 = 1 makes the index negative), R₁₂₃ to `[1e-5, 0.9999]` as the
    /// extension clamps it. At thickness 0 the film is still there as an interface of
    /// index `film_ior`; the extension's factor, not the thickness, removes it.
    #[entry(formula = "clamp(R₁₂ + R_s + Σ_{m=1,2} 2 (R_s − T₁₂₁) √R₁₂₃^m S_m(m OPD, m φ), 0, 1), R_s = T₁₂₁² R₂₃ / (1 − R₁₂₃), OPD = 2 n₂ d cos θ₂",
            source = "Belcour and Barla 2017, A Practical Extension to Microfacet Theory for the Modeling of Varying Iridescence; Khronos KHR_materials_iridescence", tolerance = Tolerance::new(16.0, CRITICAL_ANGLE_ABS))]
    #[inline]
    pub fn fresnel_iridescence<T: Real>(
        #[Cosine] cos_theta_i: T,
        #[Ior] outside_ior: T,
        #[Ior] film_ior: T,
        #[Nanometres] thickness: T,
        #[Reflectance] base_f0: T::Vec3,
    ) -> T::Vec3 {
        let c1 = cos_theta_i.saturate();
        let n1 = outside_ior.clamp_to(T::ONE, T::lit(IOR_MAX));
        let n2 = film_ior.clamp_to(T::ONE, T::lit(IOR_MAX));
        let d = thickness.clamp_to(T::ZERO, T::lit(THICKNESS_MAX));
        // Snell's law into the film: cos θ₂ = √g / n₂ with g = n₂² − n₁² sin² θ₁.
        let g = film_cosine_squared_scaled(n1, n2, c1);
        if g < T::ZERO {
            return T::Vec3::splat(T::ONE);
        }
        let c2 = g.sqrt() / n2;
        // The outside-film interface: Schlick's R₁₂, and its complement T₁₂₁ as
        // (1 − R₀)(1 − (1 − c)⁵) (no cancellation where R₁₂ is near 1).
        let q12 = (n2 - n1) / (n2 + n1);
        let r0 = q12 * q12;
        let r12 = r0 + (T::ONE - r0) * pow5(T::ONE - c1);
        let t121 = (T::ONE - r0) * one_minus_pow5_complement(c1);
        let phi21 = if n2 < n1 { T::ZERO } else { T::lit(PI) };
        // 2 n₂ d cos θ₂, with n₂ cos θ₂ = √g.
        let opd = T::lit(2.0) * d * g.sqrt();
        // The film's own f0 against air: the base's index is below the film's exactly where
        // its f0 is below this (compared in f0, where f32 and f64 agree at glTF's default
        // dielectric under a film of index 1.5, rather than in the rounded index).
        let film_f0 = f0_quotient(n2);
        let pi = T::lit(PI);
        let channel = |f0: T| {
            // The film-base interface, the base's index from its f0 against air.
            let f0 = f0.clamp_to(T::ZERO, T::lit(BASE_F0_MAX));
            let s = f0.sqrt();
            let n3 = (T::ONE + s) / (T::ONE - s);
            let q3 = (n3 - n2) / (n3 + n2);
            let r1 = q3 * q3;
            let r23 = r1 + (T::ONE - r1) * pow5(T::ONE - c2);
            let phi = phi21 + if f0 < film_f0 { pi } else { T::ZERO };
            (r23, phi)
        };
        let [(r23x, px), (r23y, py), (r23z, pz)] = base_f0.components().map(channel);
        let r23 = T::Vec3::new(r23x, r23y, r23z);
        let phi = T::Vec3::new(px, py, pz);
        let r123 = (r23 * r12).map(|r| r.clamp_to(T::lit(1e-5), T::lit(0.9999)));
        let root = r123.map(|r| r.sqrt());
        let rs = r23 * (t121 * t121) / (T::Vec3::splat(T::ONE) - r123);
        // The series: its constant term, then the first two orders of the inner reflections.
        let mut sum = rs + T::Vec3::splat(r12);
        let mut cm = rs - T::Vec3::splat(t121);
        for m in 1..=2 {
            let m = T::lit(m as f64);
            cm = cm * root;
            let sm = iridescence_sensitivity(m * opd, phi * m);
            sum = sum + cm * sm * T::lit(2.0);
        }
        // The series overshoots where both interfaces reflect strongly (1.93 for a film of
        // index 3 over air at cos θ 0.23, where the exact film reflects 0.53): a reflectance is a share.
        sum.map(|i| i.saturate())
    }
}
