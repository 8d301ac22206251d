//! Image-based lighting by the split-sum approximation: the Hammersley set, GGX importance
//! sampling (of the distribution and of the visible normals) and the DFG term (the BRDF
//! lookup table).
//!
//! Twin: `shaders/ibl.wgsl`.

use crate::brdf::{
    fresnel_schlick_roughness, g_smith_ggx_correlated, g_smith_schlick_ggx, k_ibl, lambda_ggx,
    pow5, ALPHA_FLOOR, MIN_SHADE_N_DOT_V,
};
use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};

/// The default sample count of [`dfg`] in the catalogue and the command line.
pub const DFG_DEFAULT_SAMPLES: u32 = 1024;

pub use crate::limits::MAX_SAMPLES;

/// Terms per partial sum in [`dfg`].
pub const DFG_SUM_BLOCK: u32 = 256;

choice! {
    /// The geometry term of the split-sum DFG integral, in the order of the WGSL `model`
    /// codes.
    pub enum DfgModel (past the last: HeightCorrelated) {
        /// Separable Schlick-GGX with k = r²/2, as most tutorials' LUTs.
        SchlickGgx = "schlick-ggx",
        /// Exact height-correlated Smith G2 [Heitz 2014], as Filament's LUT.
        HeightCorrelated = "height-correlated",
    }
}

catalogue! {
    module: Ibl;

    /// Point i of the n-point Hammersley set, (i / n, radical inverse of i in base 2).
    ///
    /// n = 0 is taken as 1. For i < n both components lie in `[0, 1)`.
    #[entry(formula = "(i / n, radical_inverse_base2(i))",
            source = "Hammersley 1964; Dammertz 2012", tolerance = Tolerance::ulp(1.0))]
    #[inline]
    pub fn hammersley<T: Real>(#[SampleIndex] i: u32, #[SampleCount] n: u32) -> T::Vec2 {
        let radical_inverse = T::from_u32(i.reverse_bits()) * T::lit(1.0 / 4_294_967_296.0);
        T::Vec2::new(T::from_u32(i) / T::from_u32(n.max(1)), radical_inverse)
    }

    /// A GGX-distributed half vector in tangent space (z along the normal), from ξ ∈ `[0, 1)²`.
    ///
    /// φ = 2π ξ.x, cos²θ = (1 − ξ.y) / (1 + (α² − 1) ξ.y). The density of the result is
    /// D(h) (n·h). sin θ is computed from its own closed form, α² ξ.y / (1 − ξ.y + α² ξ.y),
    /// rather than √(1 − cos²θ), which would lose the tiny angles of small α. ξ is clamped to
    /// `[0, 1]`, α to `[ALPHA_FLOOR, 1]`; the result has unit length.
    #[entry(formula = "φ = 2π ξ.x, cos²θ = (1 − ξ.y) / (1 + (α² − 1) ξ.y); (sinθ cosφ, sinθ sinφ, cosθ)",
            source = "Walter et al. 2007; Karis 2013", tolerance = Tolerance::new(8.0, 6e-7))]
    #[inline]
    pub fn importance_sample_ggx<T: Real>(#[UnitInterval] xi: T::Vec2, #[Alpha] alpha: Alpha<T>) -> T::Vec3 {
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
    /// v, D_v(h) = G1(v) max(0, v·h) D(h) / (n·v), by the spherical-cap construction.
    ///
    /// v is a tangent-space direction (z along the normal) of any nonzero length; its z is
    /// clamped to ≥ 0, and a zero vector is taken as the normal. ξ is clamped to `[0, 1]`, α to
    /// `[ALPHA_FLOOR, 1]`. The result has unit length and v·h ≥ 0 for v above the horizon.
    #[entry(formula = "h = unstretch(wi + uniform point on the cap z ≥ −wi.z), wi = normalize(α v.x, α v.y, v.z); density G1(v) max(0, v·h) D(h) / (n·v)",
            source = "Heitz 2018; Dupuy and Benyoub 2023", tolerance = Tolerance::new(8.0, 6e-5))]
    #[inline]
    pub fn importance_sample_ggx_visible<T: Real>(
        #[UnitInterval] xi: T::Vec2,
        #[Direction] v: T::Vec3,
        #[Alpha] alpha: Alpha<T>,
    ) -> T::Vec3 {
        // The anisotropic sampler at α_t = α_b: the same operations, so the same bits.
        crate::anisotropy::importance_sample_ggx_visible_anisotropic(xi, v, alpha, alpha)
    }

    /// The split-sum second factor (scale, bias), with E_spec = f0 · scale + bias
    /// [Karis 2013; Lagarde and de Rousiers 2014].
    ///
    /// scale = ∫ (1 − F_c) f/F cos θ_l dω and bias = ∫ F_c f/F cos θ_l dω with F_c = (1 − v·h)⁵,
    /// estimated from `samples` half vectors at the Hammersley set (shifted by half a cell),
    /// importance-sampled from
    /// GGX's visible normals ([`importance_sample_ggx_visible`]). With that density every weight
    /// f/F cos θ_l / pdf is G2 / G1(v), bounded by 1 for the height-correlated model, which keeps
    /// grazing n·v as accurate as normal incidence. The estimate is deterministic and converges
    /// to the integral. n·v is clamped to `[MIN_SHADE_N_DOT_V, 1]`, r to `[0, 1]`, and
    /// `samples` to `[1, MAX_SAMPLES]` (its cost is linear in it).
    #[entry(formula = "(scale, bias) = ∫ ((1 − F_c), F_c) f/F cos θ_l dω, F_c = (1 − v·h)⁵, by GGX visible-normal importance sampling",
            source = "Karis 2013", tolerance = Tolerance::new(64.0, 2e-5))]
    #[inline]
    pub fn dfg<T: Real>(
        #[Cosine] n_dot_v: T,
        #[Roughness] roughness: Roughness<T>,
        #[choice] model: DfgModel,
        #[option(SampleCount, DFG_DEFAULT_SAMPLES)] samples: u32,
    ) -> T::Vec2 {
        let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
        let roughness = Roughness(roughness.0.saturate());
        let alpha = roughness.alpha();
        let k = k_ibl(roughness);
        let v = T::Vec3::new(((T::ONE - nv) * (T::ONE + nv)).sqrt(), T::ZERO, nv);
        // 1 / G1(v) of the sampling density, G1 = 1 / (1 + Λ(v)).
        let inv_g1_v = T::ONE + lambda_ggx(nv, alpha);
        let n = samples.clamp(1, MAX_SAMPLES);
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

    /// The prefiltered-environment mip level for a roughness, lod = r · (levels − 1): level 0 is
    /// the mirror (the environment itself), the last level r = 1. The baker (`refshade
    /// prefilter`) and the WGSL reader both call this one function. r is clamped to `[0, 1]`;
    /// `levels` 0 is taken as 1.
    #[entry(formula = "r · (levels − 1)",
            source = "the baker's and the reader's one mapping; Karis 2013", tolerance = Tolerance::ulp(1.0))]
    #[inline]
    pub fn roughness_to_lod<T: Real>(#[Roughness] roughness: Roughness<T>, #[MipLevels] levels: u32) -> T {
        roughness.0.saturate() * T::from_u32(levels.max(1) - 1)
    }

    /// The largest radiance (and SH coefficient magnitude) the IBL readers take: ±∞ become it,
    /// so that ∞ · 0 cannot make a NaN.
    pub const RADIANCE_CAP: f64 = 1e18;

    /// Radiance clamped to `[0, RADIANCE_CAP]` per channel (NaN to 0), as the readers take it.
    #[inline]
    pub(crate) fn radiance<T: Real>(c: T::Vec3) -> T::Vec3 {
        c.map(|x| x.clamp_to(T::ZERO, T::lit(RADIANCE_CAP)))
    }

    /// The split-sum specular term, prefiltered · (F_r · scale + bias) with F_r the
    /// roughness-aware Fresnel at n·v [Karis 2013; Lagarde and de Rousiers 2014].
    ///
    /// `dfg` is the LUT's (scale, bias) at (n·v, r), clamped to `[0, 1]`; prefiltered radiance
    /// to `[0, RADIANCE_CAP]`; the Fresnel term clamps as [`fresnel_schlick_roughness`].
    #[entry(formula = "prefiltered · (F_r · scale + bias), F_r = fresnel_schlick_roughness(f0, n·v, r)",
            source = "Karis 2013", tolerance = Tolerance::ulp(16.0))]
    #[inline]
    pub fn specular_ibl<T: Real>(
        #[Radiance] prefiltered: T::Vec3,
        #[Reflectance] f0: T::Vec3,
        #[Cosine] n_dot_v: T,
        #[Roughness] roughness: Roughness<T>,
        #[Reflectance] dfg: T::Vec2,
    ) -> T::Vec3 {
        let f = fresnel_schlick_roughness::<T>(f0, n_dot_v, roughness);
        radiance::<T>(prefiltered) * (f * dfg.x().saturate() + T::Vec3::splat(dfg.y().saturate()))
    }

    /// Single- plus multiple-scattering specular energy for image-based light, FssEss + FmsEms,
    /// with FssEss = f0 · scale + bias, Ems = 1 − (scale + bias), Favg = f0 + (1 − f0) / 21 and
    /// FmsEms = Ems · FssEss · Favg / (1 − Favg · Ems).
    ///
    /// Multiplies the prefiltered radiance in place of `f0 · scale + bias`. f0 is clamped to
    /// `[0, 1]`, scale + bias to `[0, 1]`.
    #[entry(formula = "FssEss + Ems · FssEss · Favg / (1 − Favg · Ems); FssEss = f0 · scale + bias, Ems = 1 − (scale + bias), Favg = f0 + (1 − f0)/21",
            source = "Fdez-Agüera 2019", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn multiscatter_ibl<T: Real>(#[Reflectance] f0: T::Vec3, #[Reflectance] dfg: T::Vec2) -> T::Vec3 {
        let f0 = f0.saturate();
        let (scale, bias) = (dfg.x().saturate(), dfg.y().saturate());
        let ess = (scale + bias).saturate();
        let ems = T::ONE - ess;
        let fss_ess = f0 * scale + T::Vec3::splat(bias);
        let one_minus_f0 = T::Vec3::splat(T::ONE) - f0;
        let f_avg = f0 + one_minus_f0 * T::lit(1.0 / 21.0);
        // 1 − Favg · Ems = (1 − Favg) + Favg (1 − Ems) = (1 − f0) · 20/21 + Favg · Ess: a sum of
        // non-negative terms, where the subtraction would cancel for bright metals at low
        // roughness. The floor only guards f0 = 1 with scale + bias = 0.
        let denom = (one_minus_f0 * T::lit(20.0 / 21.0) + f_avg * ess).map(|d| d.max(T::lit(1e-6)));
        fss_ess + fss_ess * f_avg * ems / denom
    }

    /// Energy compensation of a single-scattering specular lobe for direct light, 1 + f0 (1/E − 1),
    /// with E = scale + bias the lobe's directional albedo at f0 = 1 [Kulla and Conty 2017;
    /// Filament]. E is clamped to `[1e-4, 1]`, f0 to `[0, 1]`.
    #[entry(formula = "1 + f0 (1/E − 1), E = scale + bias",
            source = "Kulla and Conty 2017; Filament", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn energy_compensation<T: Real>(#[Reflectance] f0: T::Vec3, #[Reflectance] e: T) -> T::Vec3 {
        let e = e.clamp_to(T::lit(1e-4), T::ONE);
        T::Vec3::splat(T::ONE) + f0.saturate() * (T::ONE / e - T::ONE)
    }

    /// The texture coordinate of the DFG LUT for (n·v, r): docs/SPEC.md's layout puts texel centres
    /// at (i + 0.5) / N, so with linear filtering and clamp-to-edge the coordinate is (n·v, r)
    /// itself, clamped to `[0, 1]`.
    #[entry(formula = "(n·v, r): texel centres at (i + 0.5)/N, linear filtering, clamp to edge",
            source = "docs/SPEC.md LUT layout", tolerance = Tolerance::ulp(0.0))]
    #[inline]
    pub fn dfg_lut_uv<T: Real>(#[Cosine] n_dot_v: T, #[Roughness] roughness: Roughness<T>) -> T::Vec2 {
        T::Vec2::new(n_dot_v.saturate(), roughness.0.saturate())
    }

    /// Irradiance E(n) from nine spherical-harmonic coefficients of radiance, in the order
    /// L00, L1−1, L10, L11, L2−2, L2−1, L20, L21, L22 of the real basis
    ///: E(n) = Σ Â_l L_lm Y_lm(n), Â = (π, 2π/3, π/4).
    ///
    /// n should have unit length; it is not normalised, but its components are clamped to
    /// `[-1, 1]`. Where a channel's largest coefficient is past `RADIANCE_CAP`, that channel's
    /// nine are scaled down together so that the largest is the cap (infinities read as the
    /// largest `f32`): the constant band keeps its weight against the rounding noise of the
    /// others, which clamping each on its own would raise to the cap too.
    #[entry(formula = "Σ Â_l L_lm Y_lm(n), Â = (π, 2π/3, π/4), real SH to l = 2",
            source = "Ramamoorthi and Hanrahan 2001", tolerance = Tolerance::new(12.0, 2e-6))]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn sh9_irradiance<T: Real>(
        #[Direction] n: T::Vec3,
        #[Radiance] c0: T::Vec3,
        #[ShCoefficient] c1: T::Vec3,
        #[ShCoefficient] c2: T::Vec3,
        #[ShCoefficient] c3: T::Vec3,
        #[ShCoefficient] c4: T::Vec3,
        #[ShCoefficient] c5: T::Vec3,
        #[ShCoefficient] c6: T::Vec3,
        #[ShCoefficient] c7: T::Vec3,
        #[ShCoefficient] c8: T::Vec3,
    ) -> T::Vec3 {
        let basis = sh9_basis::<T>(n.map(|x| x.clamp_to(-T::ONE, T::ONE)));
        let cap = T::lit(RADIANCE_CAP);
        let band = [
            T::PI,
            T::lit(2.0 * core::f64::consts::PI / 3.0),
            T::lit(core::f64::consts::PI / 4.0),
        ];
        let big = T::lit(f32::MAX as f64);
        let coefficients =
            [c0, c1, c2, c3, c4, c5, c6, c7, c8].map(|c| c.map(|x| x.clamp_to(-big, big)));
        // Per channel, the scale that brings the largest coefficient to the cap.
        let mut scale = [T::ONE; 3];
        for (ch, s) in scale.iter_mut().enumerate() {
            let largest = coefficients.iter().fold(T::ZERO, |m, c| {
                let x = [c.x(), c.y(), c.z()][ch];
                m.max(x.max(-x))
            });
            if largest > cap {
                *s = cap / largest;
            }
        }
        let scale = T::Vec3::new(scale[0], scale[1], scale[2]);
        let mut e = T::Vec3::splat(T::ZERO);
        for (k, c) in coefficients.iter().enumerate() {
            let a = band[if k == 0 {
                0
            } else if k < 4 {
                1
            } else {
                2
            }];
            e = e + (*c * scale) * (a * basis[k]);
        }
        e
    }

    /// The nine real spherical harmonics Y_lm(n), l ≤ 2, in the order of [`sh9_irradiance`].
    #[inline]
    pub(crate) fn sh9_basis<T: Real>(n: T::Vec3) -> [T; 9] {
        use core::f64::consts::PI;
        let (x, y, z) = (n.x(), n.y(), n.z());
        let y0 = T::lit(0.5 / PI.sqrt());
        let y1 = T::lit((3.0 / (4.0 * PI)).sqrt());
        let y2 = T::lit((15.0 / (4.0 * PI)).sqrt());
        let y20 = T::lit((5.0 / (16.0 * PI)).sqrt());
        let y22 = T::lit((15.0 / (16.0 * PI)).sqrt());
        [
            y0,
            y1 * y,
            y1 * z,
            y1 * x,
            y2 * x * y,
            y2 * y * z,
            y20 * (T::lit(3.0) * z * z - T::ONE),
            y2 * x * z,
            y22 * (x * x - y * y),
        ]
    }

    /// Lambertian diffuse from irradiance, albedo · E / π. albedo is clamped to `[0, 1]`,
    /// irradiance to `[0, RADIANCE_CAP]`.
    #[entry(formula = "albedo · E / π",
            source = "Lambert; Ramamoorthi and Hanrahan 2001", tolerance = Tolerance::ulp(3.0))]
    #[inline]
    pub fn diffuse_ibl<T: Real>(#[Reflectance] albedo: T::Vec3, #[Radiance] irradiance: T::Vec3) -> T::Vec3 {
        albedo.saturate() * radiance::<T>(irradiance) * T::FRAC_1_PI
    }

    /// Kulla and Conty's multiple-scattering lobe for direct light, the energy a
    /// single-scattering microfacet lobe loses, given back diffusely:
    /// f_ms = (1 − E(μ_o))(1 − E(μ_i)) / (π (1 − E_avg)) · F_avg² E_avg / (1 − F_avg (1 − E_avg)),
    /// with E(μ) the lobe's directional albedo at f0 = 1 (the DFG term's scale + bias at
    /// μ = n·v and at μ = n·l), E_avg = 2 ∫ E(μ) μ dμ its average (a 1D table over roughness,
    /// from the same rows), and F_avg the Fresnel term's hemispherical average
    /// (f0 + (1 − f0)/21 for Schlick's). Added to the single-scattering BRDF, a white lobe
    /// (F_avg = 1) reflects all it receives: ∫ f_ms μ_i dω_i = 1 − E(μ_o). The second factor
    /// sums the energy of every further bounce, each through Fresnel.
    ///
    /// Both E, E_avg and F_avg are clamped to `[0, 1]`; 1 − E_avg and the tint's denominator
    /// are floored at 1e-6 (a lobe that loses nothing, E = E_avg = 1, gives 0).
    #[entry(formula = "(1 − E(μ_o))(1 − E(μ_i)) / (π (1 − E_avg)) · F_avg² E_avg / (1 − F_avg (1 − E_avg))",
            source = "Kulla and Conty 2017, Revisiting Physically Based Shading at Imageworks", tolerance = Tolerance::ulp(16.0))]
    #[inline]
    pub fn kulla_conty_multiscatter<T: Real>(
        #[Reflectance] e_o: T,
        #[Reflectance] e_i: T,
        #[Reflectance] e_avg: T,
        #[Reflectance] f_avg: T::Vec3,
    ) -> T::Vec3 {
        let floor = T::lit(1e-6);
        let (e_o, e_i, e_avg) = (e_o.saturate(), e_i.saturate(), e_avg.saturate());
        let lost_avg = (T::ONE - e_avg).max(floor);
        let white = (T::ONE - e_o) * (T::ONE - e_i) / (T::PI * lost_avg);
        let f = f_avg.saturate();
        // 1 − F_avg (1 − E_avg) = (1 − F_avg) + F_avg E_avg: non-negative terms.
        let tint = (f * f * e_avg) / (T::Vec3::splat(T::ONE) - f + f * e_avg).map(|d| d.max(floor));
        tint * white
    }
}
