//! Transmission and volume for glTF's KHR_materials_transmission and KHR_materials_volume:
//! the refracted direction, the thin-walled microfacet transmission lobe, and Beer-Lambert
//! attenuation through the volume.
//!
//! Twin: `shaders/transmission.wgsl` (needs `brdf`, `fresnel` and `normal`). η is the far medium's index
//! over the incident one's, as in `fresnel`.

use crate::brdf::{
    d_ggx, one_minus_pow5_complement, v_smith_ggx_correlated, MIN_SHADE_N_DOT_V,
    MIN_SHADE_ROUGHNESS,
};
use crate::catalogue::declare::catalogue;
use crate::fresnel::{eta_squared_less_sine_squared, ETA_MIN, IOR_MAX};
use crate::real::{Real, Roughness, Vector3};

/// The longest optical depth ratio d / d_att the attenuation distinguishes; past it every
/// colour below 1 has gone to 0 in `f64` as in `f32`.
const MAX_DEPTH_RATIO: f64 = 1e18;

catalogue! {
    module: Transmission;

    /// The direction light takes into a medium of relative index η, seen from v: Snell's law
    /// t = (−v + (c − g) n) / η with c = n·v and g = η cos θ_t = √(η² − 1 + c²), returned
    /// normalised; the zero vector under total internal reflection (η < 1 past the critical
    /// angle), as WGSL's `refract` gives. t points into the surface (t·n < 0).
    ///
    /// v and n are normalised first (a zero vector reads as n = (0, 0, 1), v = n); c is
    /// clamped to `[0, 1]` (a view below the surface reads as grazing), η to
    /// `[ETA_MIN, IOR_MAX]`. c − g is evaluated as (1 − η²) / (c + g), which does not cancel
    /// as η → 1, and η² − 1 + c² as `fresnel_dielectric` does. Near the critical angle t
    /// turns towards the tangent plane with the square root of the distance to it, which
    /// amplifies the rounding of η² − sin² θ_i there (the absolute part of the bound).
    #[entry(formula = "normalize(−v + (c − g) n), c = n·v, g = √(η² − 1 + c²); 0 if η² − 1 + c² < 0",
            source = "Snell 1621; Khronos KHR_materials_transmission", tolerance = Tolerance::new(16.0, 2e-3))]
    #[inline]
    pub fn refraction_direction<T: Real>(
        #[Direction] v: T::Vec3,
        #[Direction] n: T::Vec3,
        #[RelativeIor] eta: T,
    ) -> T::Vec3 {
        let z = T::Vec3::new(T::ZERO, T::ZERO, T::ONE);
        let n = n.normalize_or(z);
        let v = v.normalize_or(n);
        let nv = n.dot(v);
        let c = nv.saturate();
        let e = eta.clamp_to(T::lit(ETA_MIN), T::lit(IOR_MAX));
        // sin² θ_i as |n × v|², which keeps its precision for v near n, where (1 − c)(1 + c)
        // would round c to 1 first (and at η = 1e-4 turn a refraction into total internal
        // reflection); 1 for a view below the surface, as c = 0.
        let s2 = if nv > T::ZERO {
            let x = n.cross(v);
            x.dot(x).min(T::ONE)
        } else {
            T::ONE
        };
        let g2 = eta_squared_less_sine_squared(e, c, s2);
        if g2 < T::ZERO {
            return T::Vec3::splat(T::ZERO);
        }
        let g = g2.sqrt();
        let sum = c + g;
        // c − g = (1 − η²) / (c + g); at c + g = 0 (η = 1 at grazing) the ray goes on: −v.
        let along = if sum > T::ZERO { (T::ONE - e) * (T::ONE + e) / sum } else { T::ZERO };
        let back = T::Vec3::splat(T::ZERO) - v;
        (n * along - v).normalize_or(back)
    }

    /// The thin-walled transmission lobe of KHR_materials_transmission: the specular lobe
    /// mirrored through the surface, (1 − F(v·h)) · base colour · D · V, with l mirrored to
    /// the viewer's side (the cosines are those of the mirrored l and its half vector) and
    /// the roughness that the Khronos sample viewer narrows as the index nears 1,
    /// α_t = r² · clamp(2 ior − 2, 0, 1). F is Schlick's from f0, its complement
    /// (1 − f0)(1 − (1 − v·h)⁵) taken without cancellation.
    ///
    /// Shade-level: r to `[MIN_SHADE_ROUGHNESS, 1]`, n·v to `[MIN_SHADE_N_DOT_V, 1]`, ior to
    /// `[1, IOR_MAX]`, base colour and f0 to `[0, 1]`; the terms clamp as documented. α_t is
    /// floored as `d_ggx` floors α.
    #[entry(formula = "(1 − F(v·h)) · base · D(n·h, α_t) · V(n·v, n·l, α_t), α_t = r² clamp(2 ior − 2, 0, 1), l mirrored",
            source = "Khronos KHR_materials_transmission; glTF-Sample-Viewer (applyIorToRoughness)", tolerance = Tolerance::ulp(24.0))]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn specular_transmission_thin<T: Real>(
        #[Reflectance] base_color: T::Vec3,
        #[Reflectance] f0: T::Vec3,
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[Cosine] n_dot_h: T,
        #[Cosine] v_dot_h: T,
        #[Roughness] roughness: Roughness<T>,
        #[Ior] ior: T,
    ) -> T::Vec3 {
        let r = roughness.0.clamp_to(T::lit(MIN_SHADE_ROUGHNESS), T::ONE);
        let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
        let n = ior.clamp_to(T::ONE, T::lit(IOR_MAX));
        let alpha = crate::real::Alpha(r * r * (T::lit(2.0) * (n - T::ONE)).saturate());
        let kept = (T::Vec3::splat(T::ONE) - f0.saturate()) * one_minus_pow5_complement(v_dot_h.saturate());
        let lobe = d_ggx(n_dot_h, alpha) * v_smith_ggx_correlated(nv, n_dot_l, alpha);
        kept * base_color.saturate() * lobe
    }

    /// Beer-Lambert attenuation through a KHR_materials_volume medium:
    /// T = c^(d / d_att) = exp(−σ d) with σ = −ln(c) / d_att, for attenuation colour c (the
    /// colour white light takes after d_att) and distance d.
    ///
    /// c is clamped to `[0, 1]` per channel, d to `[0, ∞)`, d_att to `(0, ∞]` (+∞, the
    /// extension's default, attenuates nothing; 0 reads as the smallest positive `f32`), and
    /// d / d_att to at most 1e18. Evaluated as 2^((d / d_att) log2 c) with c = 0 taken
    /// apart (0^0 = 1, 0^x = 0), where WGSL leaves pow undefined.
    #[entry(formula = "c^(d / d_att)",
            source = "Beer 1852; Lambert 1760; Khronos KHR_materials_volume", tolerance = Tolerance::new(64.0, 1e-7), gpu_tolerance = Tolerance::new(4096.0, 1e-6))]
    #[inline]
    pub fn volume_attenuation<T: Real>(
        #[Reflectance] attenuation_color: T::Vec3,
        #[Distance] attenuation_distance: T,
        #[Distance] distance: T,
    ) -> T::Vec3 {
        let d = distance.max(T::ZERO);
        let d_att = attenuation_distance.max(T::lit(f32::MIN_POSITIVE as f64));
        let ratio = (d / d_att).clamp_to(T::ZERO, T::lit(MAX_DEPTH_RATIO));
        attenuation_color.map(|c| {
            let c = c.saturate();
            if c > T::ZERO {
                T::lit(2.0).powf(ratio * c.log2())
            } else if ratio > T::ZERO {
                T::ZERO
            } else {
                T::ONE
            }
        })
    }
}
