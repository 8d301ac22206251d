//! Anisotropic GGX for glTF's KHR_materials_anisotropy: the roughness the extension stretches
//! along its direction, the anisotropic distribution, and its height-correlated visibility
//! [Heitz 2014], in a tangent frame (t, b, n) whose t is the anisotropy direction.
//!
//! Twin: `shaders/anisotropy.wgsl` (needs `brdf` for its floors). Cosines come first (n·x,
//! then t·x and b·x for each direction), then α along t and along b; docs/SPEC.md's
//! conventions. At α_t = α_b the terms are `d_ggx` and `v_smith_ggx_correlated`.

use crate::brdf::{ALPHA_FLOOR, COSINE_FLOOR};
use crate::catalogue::declare::catalogue;
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};

catalogue! {
    module: Anisotropy;

    /// KHR_materials_anisotropy's roughness along and across its direction:
    /// α_t = mix(r², 1, s²) along t and α_b = r² across it, for perceptual roughness r and
    /// anisotropy strength s (the extension's `anisotropyStrength` times its texture's blue
    /// channel). r and s are clamped to `[0, 1]`.
    #[entry(formula = "(mix(r², 1, s²), r²)",
            source = "Khronos KHR_materials_anisotropy; Kulla and Conty 2017", tolerance = Tolerance::ulp(3.0))]
    #[inline]
    pub fn anisotropic_alphas<T: Real>(
        #[Roughness] roughness: Roughness<T>,
        #[Reflectance] anisotropy: T,
    ) -> T::Vec2 {
        let r = roughness.0.saturate();
        let a = r * r;
        let s = anisotropy.saturate();
        // mix(a, 1, s²) as a (1 − s²) + s², two non-negative terms; 1 − s² = (1 − s)(1 + s).
        let along = a * ((T::ONE - s) * (T::ONE + s)) + s * s;
        T::Vec2::new(along, a)
    }

    /// The anisotropic GGX distribution D = 1 / (π α_t α_b x⁴), with
    /// x² = (t·h / α_t)² + (b·h / α_b)² + (n·h)², a sum of non-negative terms.
    ///
    /// n·h is clamped to `[0, 1]`, t·h and b·h to `[−1, 1]`, both α to `[ALPHA_FLOOR, 1]`
    /// (as `d_ggx`); x² is floored at 1, its least value for a unit h (α ≤ 1 makes each
    /// term at least the square of its cosine), which leaves consistent cosines alone and
    /// keeps D finite where all three vanish. Dividing each cosine by its α, rather than
    /// scaling by α_t α_b, keeps α³ from underflowing `f32`.
    #[entry(formula = "1 / (π α_t α_b ((t·h/α_t)² + (b·h/α_b)² + (n·h)²)²)",
            source = "Burley 2012, appendix B.2; Heitz 2014, eq. 83", tolerance = Tolerance::ulp(12.0))]
    #[inline]
    pub fn d_ggx_anisotropic<T: Real>(
        #[Cosine] n_dot_h: T,
        #[SignedCosine] t_dot_h: T,
        #[SignedCosine] b_dot_h: T,
        #[Alpha] alpha_t: Alpha<T>,
        #[Alpha] alpha_b: Alpha<T>,
    ) -> T {
        let floor = T::lit(ALPHA_FLOOR);
        let at = alpha_t.0.clamp_to(floor, T::ONE);
        let ab = alpha_b.0.clamp_to(floor, T::ONE);
        let nh = n_dot_h.saturate();
        let th = t_dot_h.clamp_to(-T::ONE, T::ONE) / at;
        let bh = b_dot_h.clamp_to(-T::ONE, T::ONE) / ab;
        let x2 = (th * th + bh * bh + nh * nh).max(T::ONE);
        T::ONE / (T::PI * at * ab * x2 * x2)
    }

    /// Height-correlated Smith visibility for anisotropic GGX, V = G2 / (4 n·v n·l):
    /// V = 0.5 / (n·l |(α_t t·v, α_b b·v, n·v)| + n·v |(α_t t·l, α_b b·l, n·l)|).
    ///
    /// n·v and n·l are clamped to `[COSINE_FLOOR, 1]` (as `v_smith_ggx_correlated`), the
    /// tangent cosines to `[−1, 1]`, both α to `[0, 1]`.
    #[entry(formula = "0.5 / (n·l |(α_t t·v, α_b b·v, n·v)| + n·v |(α_t t·l, α_b b·l, n·l)|)",
            source = "Heitz 2014, eq. 99; Filament", tolerance = Tolerance::ulp(8.0))]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn v_smith_ggx_correlated_anisotropic<T: Real>(
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[SignedCosine] t_dot_v: T,
        #[SignedCosine] b_dot_v: T,
        #[SignedCosine] t_dot_l: T,
        #[SignedCosine] b_dot_l: T,
        #[Alpha] alpha_t: Alpha<T>,
        #[Alpha] alpha_b: Alpha<T>,
    ) -> T {
        let floor = T::lit(COSINE_FLOOR);
        let nv = n_dot_v.clamp_to(floor, T::ONE);
        let nl = n_dot_l.clamp_to(floor, T::ONE);
        let at = alpha_t.0.saturate();
        let ab = alpha_b.0.saturate();
        let length = |t: T, b: T, n: T| {
            let (x, y) = (at * t.clamp_to(-T::ONE, T::ONE), ab * b.clamp_to(-T::ONE, T::ONE));
            (x * x + y * y + n * n).sqrt()
        };
        T::lit(0.5) / (nl * length(t_dot_v, b_dot_v, nv) + nv * length(t_dot_l, b_dot_l, nl))
    }

    /// A half vector in the tangent frame (x along t, y along b, z along n) drawn from the
    /// anisotropic GGX distribution of normals visible from v,
    /// D_v(h) = G1(v) max(0, v·h) D(h) / (n·v), by the spherical-cap construction: v stretched
    /// by (α_t, α_b, 1) to the configuration where the microsurface is the unit hemisphere, a
    /// uniform point on the cap z ≥ −wi.z offset by wi, and the result unstretched.
    ///
    /// v is a direction of any nonzero length; its z is clamped to ≥ 0, and a zero vector is
    /// taken as the normal. ξ is clamped to `[0, 1]`, both α to `[ALPHA_FLOOR, 1]`. The
    /// result has unit length and v·h ≥ 0 for v above the horizon. D is even in t·h and b·h,
    /// so one octant of v stands for all in the measured domain. At α_t = α_b it is
    /// `importance_sample_ggx_visible`, bit for bit.
    #[entry(formula = "h = unstretch(wi + uniform point on the cap z ≥ −wi.z), wi = normalize(α_t v.x, α_b v.y, v.z); density G1(v) max(0, v·h) D(h) / (n·v)",
            source = "Heitz 2018; Dupuy and Benyoub 2023", tolerance = Tolerance::new(8.0, 6e-5))]
    #[inline]
    pub fn importance_sample_ggx_visible_anisotropic<T: Real>(
        #[UnitInterval] xi: T::Vec2,
        #[Direction] v: T::Vec3,
        #[Alpha] alpha_t: Alpha<T>,
        #[Alpha] alpha_b: Alpha<T>,
    ) -> T::Vec3 {
        let floor = T::lit(ALPHA_FLOOR);
        let at = alpha_t.0.clamp_to(floor, T::ONE);
        let ab = alpha_b.0.clamp_to(floor, T::ONE);
        // v in the configuration where the microsurface is the unit hemisphere.
        let stretched = T::Vec3::new(at * v.x(), ab * v.y(), v.z().max(T::ZERO));
        let len2 = stretched.dot(stretched);
        let wi = if len2 > T::ZERO {
            stretched / len2.sqrt()
        } else {
            T::Vec3::new(T::ZERO, T::ZERO, T::ONE)
        };
        // A uniform direction on the spherical cap z ≥ −wi.z, offset by wi: a visible normal.
        let phi = T::lit(2.0 * core::f64::consts::PI) * xi.x().saturate();
        // The cap's z = (1 − ξ.y)(1 + wi.z) − wi.z = 1 − s with s = ξ.y (1 + wi.z), and
        // sin²θ = s (2 − s). Near ξ.y = 1 both h.z = z + wi.z and 2 − s cancel (500-fold at
        // ξ.y = 0.999, wi.z = 0.994), so each comes from a sum of non-negative terms:
        // h.z = (1 + wi.z)(1 − ξ.y), and 2 − s = h.z + (1 − wi.z) with
        // 1 − wi.z = (wi.x² + wi.y²) / (1 + wi.z).
        let s = xi.y().saturate() * (T::ONE + wi.z());
        let hz = (T::ONE + wi.z()) * (T::ONE - xi.y().saturate());
        let two_minus_s = hz + (wi.x() * wi.x() + wi.y() * wi.y()) / (T::ONE + wi.z());
        let sin_theta = (s * two_minus_s).max(T::ZERO).sqrt();
        let h = T::Vec3::new(sin_theta * phi.cos() + wi.x(), sin_theta * phi.sin() + wi.y(), hz);
        // Back to the microsurface of widths α_t, α_b.
        let unstretched = T::Vec3::new(at * h.x(), ab * h.y(), h.z().max(T::ZERO));
        let len2 = unstretched.dot(unstretched);
        if len2 > T::ZERO {
            unstretched / len2.sqrt()
        } else {
            T::Vec3::new(T::ZERO, T::ZERO, T::ONE)
        }
    }
}
