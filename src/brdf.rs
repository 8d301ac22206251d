//! Microfacet and diffuse BRDF terms: GGX distribution, Smith geometry, Schlick Fresnel,
//! Lambert and Burley diffuse, and their Cook-Torrance composition [Karis 2013].
//!
//! Twin: `shaders/brdf.wgsl`. Conventions (docs/SPEC.md): cosines arrive already computed and
//! are clamped to `[0, 1]` (a no-op inside the domain); `alpha` is α = r², `roughness` is
//! perceptual r. The raw terms are the exact formulas inside their domain; outside it each
//! clamps as its documentation says, so that every finite input gives a finite result.

use crate::catalogue::declare::catalogue;
use crate::real::{Alpha, Real, Roughness, Vector3};

/// The smallest α the GGX terms use (that of roughness 1e-4). Below it D(1) = 1/(π α²)
/// leaves the range of `f32`; α = 0 (a mirror) is a delta that no finite value represents.
pub const ALPHA_FLOOR: f64 = 1e-8;

/// The smallest cosine a term divides by. 1e-18² is still a normal `f32`, so Λ and V stay
/// finite where the exact value is +∞ (a cosine of 0).
pub const COSINE_FLOOR: f64 = 1e-18;

/// Shade-level clamp of perceptual roughness (docs/SPEC.md): below it `f32` highlights alias.
pub const MIN_SHADE_ROUGHNESS: f64 = 0.045;

/// Shade-level clamp of n·v (docs/SPEC.md), against the 1/(n·v) of the specular lobe.
pub const MIN_SHADE_N_DOT_V: f64 = 1e-4;

/// x⁵ by two squarings, exactly as the WGSL twin computes it.
#[inline]
pub(crate) fn pow5<T: Real>(x: T) -> T {
    let x2 = x * x;
    x2 * x2 * x
}

/// 1 − (1 − c)⁵ without the cancellation of the subtraction near c = 0:
/// with y = 1 − c it is c (1 + y + y² + y³ + y⁴), a sum of non-negative terms.
#[inline]
pub(crate) fn one_minus_pow5_complement<T: Real>(c: T) -> T {
    let y = T::ONE - c;
    c * (T::ONE + y * (T::ONE + y * (T::ONE + y * (T::ONE + y))))
}

catalogue! {
    module: Brdf;

    /// GGX / Trowbridge-Reitz normal distribution.
    ///
    /// D = α² / (π ((n·h)² (α² − 1) + 1)²), evaluated with 1 − (n·h)² = (1 − n·h)(1 + n·h) so that
    /// the highlight's peak (n·h → 1) keeps full precision. n·h is clamped to `[0, 1]`, α to
    /// `[ALPHA_FLOOR, 1]`.
    #[entry(formula = "α² / (π ((n·h)² (α² − 1) + 1)²)",
            source = "Trowbridge-Reitz 1975; Walter et al. 2007", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn d_ggx<T: Real>(#[Cosine] n_dot_h: T, #[Alpha] alpha: Alpha<T>) -> T {
        let x = n_dot_h.saturate();
        let a2 = {
            let a = alpha.0.clamp_to(T::lit(ALPHA_FLOOR), T::ONE);
            a * a
        };
        // (n·h)²(α² − 1) + 1 = (1 − (n·h)²) + (n·h)² α², a sum of non-negative terms.
        let denom = (T::ONE - x) * (T::ONE + x) + x * x * a2;
        a2 / (T::PI * denom * denom)
    }

    /// The Charlie sheen distribution, a lobe of sin^(1/α) θ_h that peaks where the half
    /// vector lies in the tangent plane: the retro-reflective rim of cloth and velvet, as
    /// glTF's KHR_materials_sheen uses it with α = (sheen roughness)².
    ///
    /// Normalised like a microfacet distribution, ∫ D cos θ_h dω = 1. sin² θ_h is evaluated as
    /// (1 − n·h)(1 + n·h), as in [`d_ggx`]. n·h is clamped to `[0, 1]`, α to
    /// `[MIN_SHADE_ROUGHNESS², 1]`: the exponent 1/(2α) multiplies the rounding of sin² θ_h,
    /// so below that floor no useful `f32` bound holds (Filament clamps sheen roughness there
    /// too).
    // The bound: 1/(2α) ≤ 247 times the rounding of sin² θ_h (332 ulp measured); and 1e-30
    // absolute, because sin^(1/α) underflows to a subnormal before the (2 + 1/α)/(2π) factor
    // lifts D back above 1.2e-38, and GPUs flush that intermediate to zero. On a GPU, WGSL's
    // pow (exp2(y log2 x)) meets the same amplification: 496 ulp on lavapipe, bound 1024.
    #[entry(formula = "(2 + 1/α) sin^(1/α)(θ_h) / (2π), sin²θ_h = 1 − (n·h)²",
            source = "Estevez and Kulla 2017", tolerance = Tolerance::new(512.0, 1e-30), gpu_tolerance = Tolerance::new(1024.0, 1e-30))]
    #[inline]
    pub fn d_charlie<T: Real>(#[Cosine] n_dot_h: T, #[Alpha] alpha: Alpha<T>) -> T {
        let x = n_dot_h.saturate();
        let floor = T::lit(MIN_SHADE_ROUGHNESS * MIN_SHADE_ROUGHNESS);
        let inv_alpha = T::ONE / alpha.0.clamp_to(floor, T::ONE);
        let sin2 = (T::ONE - x) * (T::ONE + x);
        (T::lit(2.0) + inv_alpha) * sin2.powf(T::lit(0.5) * inv_alpha) / (T::lit(2.0) * T::PI)
    }

    /// Schlick's approximation of the Smith masking term for GGX.
    ///
    /// G1 = x / (x (1 − k) + k), with x = n·x clamped to `[0, 1]` and k to `[0, 1]`. Returns 0
    /// where the denominator vanishes (x = k = 0), the limit along x → 0.
    #[entry(formula = "x / (x (1 − k) + k)",
            source = "Schlick 1994; Karis 2013", tolerance = Tolerance::ulp(3.0))]
    #[inline]
    pub fn g1_schlick_ggx<T: Real>(#[Cosine] n_dot_x: T, #[SchlickK] k: T) -> T {
        let x = n_dot_x.saturate();
        let k = k.saturate();
        let denom = x * (T::ONE - k) + k;
        if denom > T::ZERO {
            x / denom
        } else {
            T::ZERO
        }
    }

    /// Separable Smith-Schlick-GGX geometry term G = G1(n·v) G1(n·l).
    ///
    /// Clamps as [`g1_schlick_ggx`].
    #[entry(formula = "g1(n·v) · g1(n·l)",
            source = "Schlick 1994; Karis 2013", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn g_smith_schlick_ggx<T: Real>(#[Cosine] n_dot_v: T, #[Cosine] n_dot_l: T, #[SchlickK] k: T) -> T {
        g1_schlick_ggx(n_dot_v, k) * g1_schlick_ggx(n_dot_l, k)
    }

    /// Schlick k for analytic lights, k = (r + 1)² / 8. r is clamped to `[0, 1]`.
    #[entry(formula = "(r + 1)² / 8",
            source = "Karis 2013", tolerance = Tolerance::ulp(3.0))]
    #[inline]
    pub fn k_direct<T: Real>(#[Roughness] roughness: Roughness<T>) -> T {
        let r1 = roughness.0.saturate() + T::ONE;
        r1 * r1 / T::lit(8.0)
    }

    /// Schlick k for image-based lighting, k = r² / 2 = α / 2. r is clamped to `[0, 1]`.
    #[entry(formula = "r² / 2",
            source = "Karis 2013", tolerance = Tolerance::ulp(1.0))]
    #[inline]
    pub fn k_ibl<T: Real>(#[Roughness] roughness: Roughness<T>) -> T {
        let r = roughness.0.saturate();
        r * r / T::lit(2.0)
    }

    /// Smith Λ for GGX, Λ = (−1 + √(1 + α² (1 − x²) / x²)) / 2.
    ///
    /// Evaluated as t / (2 (1 + √(1 + t))) with t = α² (1 − x)(1 + x) / x², which avoids the
    /// cancellation of −1 + √(1 + t) for small t. x = n·x is clamped to `[COSINE_FLOOR, 1]`
    /// (Λ(0) = +∞), α to `[0, 1]`.
    #[entry(formula = "(−1 + √(1 + α² (1 − x²) / x²)) / 2",
            source = "Heitz 2014", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn lambda_ggx<T: Real>(#[Cosine] n_dot_x: T, #[Alpha] alpha: Alpha<T>) -> T {
        let x = n_dot_x.clamp_to(T::lit(COSINE_FLOOR), T::ONE);
        let a = alpha.0.saturate();
        // (α / x)² rather than α² / x²: α² underflows f32 for α below 1e-19, α / x does not.
        let r = a / x;
        let t = r * r * ((T::ONE - x) * (T::ONE + x));
        t / (T::lit(2.0) * (T::ONE + (T::ONE + t).sqrt()))
    }

    /// Height-correlated Smith masking-shadowing G2 = 1 / (1 + Λ(n·v) + Λ(n·l)).
    ///
    /// Clamps as [`lambda_ggx`].
    #[entry(formula = "1 / (1 + Λ(n·v) + Λ(n·l))",
            source = "Heitz 2014", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn g_smith_ggx_correlated<T: Real>(#[Cosine] n_dot_v: T, #[Cosine] n_dot_l: T, #[Alpha] alpha: Alpha<T>) -> T {
        T::ONE / (T::ONE + lambda_ggx(n_dot_v, alpha) + lambda_ggx(n_dot_l, alpha))
    }

    /// Height-correlated Smith visibility V = G2 / (4 n·v n·l) for GGX.
    ///
    /// V = 0.5 / (n·l √((n·v)² (1 − α²) + α²) + n·v √((n·l)² (1 − α²) + α²)). Both cosines are
    /// clamped to `[COSINE_FLOOR, 1]` (V → +∞ as both reach 0), α to `[0, 1]`.
    #[entry(formula = "0.5 / (n·l √((n·v)² (1 − α²) + α²) + n·v √((n·l)² (1 − α²) + α²))",
            source = "Heitz 2014; Filament", tolerance = Tolerance::ulp(6.0))]
    #[inline]
    pub fn v_smith_ggx_correlated<T: Real>(#[Cosine] n_dot_v: T, #[Cosine] n_dot_l: T, #[Alpha] alpha: Alpha<T>) -> T {
        let floor = T::lit(COSINE_FLOOR);
        let nv = n_dot_v.clamp_to(floor, T::ONE);
        let nl = n_dot_l.clamp_to(floor, T::ONE);
        let a2 = {
            let a = alpha.0.saturate();
            a * a
        };
        let one_minus_a2 = T::ONE - a2;
        let ggx_v = nl * (nv * nv * one_minus_a2 + a2).sqrt();
        let ggx_l = nv * (nl * nl * one_minus_a2 + a2).sqrt();
        T::lit(0.5) / (ggx_v + ggx_l)
    }

    /// f0 (1 − F_c) + f90 F_c with F_c = (1 − c)⁵: Schlick's interpolation written as two
    /// non-negative terms, with 1 − F_c from [`one_minus_pow5_complement`], so that neither
    /// f90 < f0 nor grazing c cancels. Equal to f0 + (f90 − f0) F_c.
    #[inline]
    fn schlick_mix<T: Real>(f0: T::Vec3, f90: T::Vec3, c: T) -> T::Vec3 {
        let c = c.saturate();
        f0 * one_minus_pow5_complement(c) + f90 * pow5(T::ONE - c)
    }

    /// Schlick's Fresnel F = f0 + (1 − f0)(1 − c)⁵ with c = v·h.
    ///
    /// c and each component of f0 are clamped to `[0, 1]`.
    #[entry(formula = "f0 + (1 − f0) (1 − v·h)⁵",
            source = "Schlick 1994", tolerance = Tolerance::ulp(10.0))]
    #[inline]
    pub fn fresnel_schlick<T: Real>(#[Reflectance] f0: T::Vec3, #[Cosine] v_dot_h: T) -> T::Vec3 {
        fresnel_schlick_f90(f0, T::ONE, v_dot_h)
    }

    /// Schlick's Fresnel with a chosen grazing reflectance, F = f0 + (f90 − f0)(1 − c)⁵.
    ///
    /// c, f90 and each component of f0 are clamped to `[0, 1]`.
    #[entry(formula = "f0 + (f90 − f0) (1 − v·h)⁵",
            source = "Schlick 1994", tolerance = Tolerance::ulp(10.0))]
    #[inline]
    pub fn fresnel_schlick_f90<T: Real>(
        #[Reflectance] f0: T::Vec3,
        #[Reflectance] f90: T,
        #[Cosine] v_dot_h: T,
    ) -> T::Vec3 {
        schlick_mix::<T>(f0.saturate(), T::Vec3::splat(f90.saturate()), v_dot_h)
    }

    /// Roughness-aware Fresnel for ambient and image-based light,
    /// F = f0 + (max(1 − r, f0) − f0)(1 − n·v)⁵ [Lagarde, after Karis 2013].
    ///
    /// Not reciprocal, by design: it stands for the average over the lobe seen from v. n·v, r
    /// and each component of f0 are clamped to `[0, 1]`.
    #[entry(formula = "f0 + (max(1 − r, f0) − f0) (1 − n·v)⁵",
            source = "Lagarde 2011, after Karis 2013; not reciprocal, by design", tolerance = Tolerance::ulp(10.0))]
    #[inline]
    pub fn fresnel_schlick_roughness<T: Real>(
        #[Reflectance] f0: T::Vec3,
        #[Cosine] n_dot_v: T,
        #[Roughness] roughness: Roughness<T>,
    ) -> T::Vec3 {
        let f0 = f0.saturate();
        let grazing = T::ONE - roughness.0.saturate();
        schlick_mix::<T>(f0, f0.map(|c| c.max(grazing)), n_dot_v)
    }

    /// Lambertian diffuse, albedo / π.
    ///
    /// Unclamped: finite for finite albedo.
    #[entry(formula = "albedo / π",
            source = "Lambert 1760", tolerance = Tolerance::ulp(2.0))]
    #[inline]
    pub fn diffuse_lambert<T: Real>(#[Reflectance] albedo: T::Vec3) -> T::Vec3 {
        albedo * T::FRAC_1_PI
    }

    /// Disney diffuse, albedo/π · S(n·l) S(n·v) with S(x) = 1 + (f90 − 1)(1 − x)⁵ and
    /// f90 = 0.5 + 2 r (l·h)².
    ///
    /// The cosines, r and albedo are clamped to `[0, 1]` (the scatter factors reach about
    /// 2, so an unclamped albedo near the largest float would overflow).
    #[entry(formula = "albedo/π · S(n·l) S(n·v), S(x) = 1 + (f90 − 1)(1 − x)⁵, f90 = 0.5 + 2 r (l·h)²",
            source = "Burley 2012", tolerance = Tolerance::ulp(12.0))]
    #[inline]
    pub fn diffuse_burley<T: Real>(
        #[Reflectance] albedo: T::Vec3,
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[Cosine] l_dot_h: T,
        #[Roughness] roughness: Roughness<T>,
    ) -> T::Vec3 {
        let lh = l_dot_h.saturate();
        let f90 = T::lit(0.5) + T::lit(2.0) * roughness.0.saturate() * lh * lh;
        let scatter = |x: T| T::ONE + (f90 - T::ONE) * pow5(T::ONE - x.saturate());
        albedo.saturate() * (scatter(n_dot_l) * scatter(n_dot_v) * T::FRAC_1_PI)
    }

    /// D · G / (4 n·v n·l) of the Cook-Torrance specular lobe [Karis 2013], with the shade-level clamps:
    /// r to `[MIN_SHADE_ROUGHNESS, 1]`, n·v to `[MIN_SHADE_N_DOT_V, 1]`, n·l and n·h to `[0, 1]`.
    ///
    /// G / (4 n·v n·l) is computed as 1 / (4 (n·v (1 − k) + k)(n·l (1 − k) + k)), which equals
    /// it for n·l > 0 and stays finite (its limit) at n·l = 0.
    #[inline]
    pub(crate) fn cook_torrance_dv<T: Real>(n_dot_v: T, n_dot_l: T, n_dot_h: T, roughness: Roughness<T>) -> T {
        let r = Roughness(roughness.0.clamp_to(T::lit(MIN_SHADE_ROUGHNESS), T::ONE));
        let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
        let nl = n_dot_l.saturate();
        let k = k_direct(r);
        let one_minus_k = T::ONE - k;
        let vis = T::ONE / (T::lit(4.0) * (nv * one_minus_k + k) * (nl * one_minus_k + k));
        d_ggx(n_dot_h, r.alpha()) * vis
    }

    /// Cook-Torrance specular with GGX, separable Schlick-GGX (k_direct) and Schlick's
    /// Fresnel: the real-time model of Karis 2013, as LearnOpenGL teaches it.
    ///
    /// Shade-level: r is clamped to `[0.045, 1]`, n·v to `[1e-4, 1]`, the other cosines and f0 to
    /// `[0, 1]`. At n·l = 0 it returns the finite limit of the BRDF, not 0/0.
    #[entry(formula = "D(α) · G_schlick_ggx(k_direct) · F / (4 n·v n·l)",
            source = "Cook and Torrance 1982; Karis 2013", tolerance = Tolerance::ulp(20.0))]
    #[inline]
    pub fn specular_cook_torrance<T: Real>(
        #[Reflectance] f0: T::Vec3,
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[Cosine] n_dot_h: T,
        #[Cosine] v_dot_h: T,
        #[Roughness] roughness: Roughness<T>,
    ) -> T::Vec3 {
        fresnel_schlick(f0, v_dot_h) * cook_torrance_dv(n_dot_v, n_dot_l, n_dot_h, roughness)
    }

    /// The metallic-roughness BRDF of Karis 2013: f0 = mix(0.04, albedo, metallic),
    /// kd = (1 − F)(1 − metallic), f = kd · albedo/π + Cook-Torrance specular.
    ///
    /// Shade-level: albedo and metallic are clamped to `[0, 1]`, and the specular lobe clamps as
    /// [`specular_cook_torrance`].
    #[entry(formula = "f0 = mix(0.04, albedo, metallic); kd = (1 − F)(1 − metallic); kd · albedo/π + specular",
            source = "Karis 2013", tolerance = Tolerance::ulp(16.0))]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn brdf_metallic_roughness<T: Real>(
        #[Reflectance] albedo: T::Vec3,
        #[Reflectance] metallic: T,
        #[Roughness] roughness: Roughness<T>,
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[Cosine] n_dot_h: T,
        #[Cosine] v_dot_h: T,
    ) -> T::Vec3 {
        brdf_metallic_roughness_specular(
            albedo,
            metallic,
            roughness,
            T::Vec3::splat(T::lit(0.04)),
            T::ONE,
            n_dot_v,
            n_dot_l,
            n_dot_h,
            v_dot_h,
        )
    }

    /// [`brdf_metallic_roughness`] with KHR_materials_specular's dielectric: its f0 is
    /// `specular` · `f0_dielectric` (min(f0_from_ior(ior) · specular colour, 1), see
    /// `fresnel::dielectric_f0`) and its f90 `specular`, so f0 = mix(specular · f0_d,
    /// albedo, metallic) and f90 = mix(specular, 1, metallic); kd = (1 − F)(1 − metallic).
    /// At (0.04, 1) it is `brdf_metallic_roughness`, bit for bit.
    ///
    /// Shade-level: albedo, metallic, f0_dielectric and specular are clamped to `[0, 1]`, and
    /// the specular lobe clamps as [`specular_cook_torrance`].
    #[entry(formula = "f0 = mix(s f0_d, albedo, m), f90 = mix(s, 1, m); kd = (1 − F)(1 − m); kd · albedo/π + F D G / (4 n·v n·l)",
            source = "Karis 2013; Khronos KHR_materials_specular", tolerance = Tolerance::ulp(16.0))]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn brdf_metallic_roughness_specular<T: Real>(
        #[Reflectance] albedo: T::Vec3,
        #[Reflectance] metallic: T,
        #[Roughness] roughness: Roughness<T>,
        #[Reflectance] f0_dielectric: T::Vec3,
        #[Reflectance] specular: T,
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[Cosine] n_dot_h: T,
        #[Cosine] v_dot_h: T,
    ) -> T::Vec3 {
        let albedo = albedo.saturate();
        let s = specular.saturate();
        let (f, kd) = metallic_fresnel::<T>(albedo, metallic, f0_dielectric.saturate() * s, s, v_dot_h);
        kd * diffuse_lambert::<T>(albedo) + f * cook_torrance_dv(n_dot_v, n_dot_l, n_dot_h, roughness)
    }
}

/// The Fresnel term F and the diffuse weight kd = (1 − F)(1 − metallic) of the
/// metallic-roughness mix, for a dielectric of f0 `dielectric_f0` and f90 `dielectric_f90`
/// (0.04 and 1 in the core model; KHR_materials_specular's weighted f0 and strength) and a
/// metal of f0 `albedo` (in `[0, 1]³`) and f90 1. Schlick's F is linear in (f0, f90), so
/// the mix of the two Fresnel terms is one Schlick term of f0 = mix(f0_d, albedo, m) and
/// f90 = mix(f90_d, 1, m), each written as non-negative terms: mix(0.04, albedo, m) as
/// 0.04 + (albedo − 0.04) m would cancel for dark metals, and f90 as f90_d (1 − m) + m,
/// where 1 − (1 − f90_d)(1 − m) would cancel for a weak dielectric specular (1.3% off at
/// f90_d = 0, m = 1e-6). At f90_d = 1 it is (1 − m) + m, exactly 1 in round-to-nearest.
/// 1 − F = (1 − f0)(1 − (1 − c)⁵) + (1 − f90)(1 − c)⁵, with 1 − f0 = mix(1 − f0_d,
/// 1 − albedo, m) and 1 − f90 = (1 − f90_d)(1 − m): no term cancels at grazing c, where
/// 1 − F itself would. At (0.04, 1) every operation is the core model's or adds an exact
/// 0, so the result is its bits.
#[inline]
pub(crate) fn metallic_fresnel<T: Real>(
    albedo: T::Vec3,
    metallic: T,
    dielectric_f0: T::Vec3,
    dielectric_f90: T,
    v_dot_h: T,
) -> (T::Vec3, T::Vec3) {
    let metallic = metallic.saturate();
    let dielectric_f0 = dielectric_f0.saturate();
    let f0 = dielectric_f0 * (T::ONE - metallic) + albedo * metallic;
    let f90_d = dielectric_f90.saturate();
    // 1 − f90, and f90 = f90_d (1 − m) + m, each without cancellation.
    let missing = (T::ONE - f90_d) * (T::ONE - metallic);
    let f90 = f90_d * (T::ONE - metallic) + metallic;
    let c = v_dot_h.saturate();
    let f = fresnel_schlick_f90(f0, f90, c);
    let one_minus_f0 = (T::Vec3::splat(T::ONE) - dielectric_f0) * (T::ONE - metallic)
        + (T::Vec3::splat(T::ONE) - albedo) * metallic;
    let kd = one_minus_f0 * (one_minus_pow5_complement(c) * (T::ONE - metallic))
        + T::Vec3::splat(missing * pow5(T::ONE - c) * (T::ONE - metallic));
    (f, kd)
}
