//! The clear coat of glTF's KHR_materials_clearcoat: a colourless GGX lobe with its own
//! roughness and normal and the f0 of IOR 1.5, its visibility (Kelemen's, as Filament uses for
//! coats, or the height-correlated Smith term), and the layering of the base beneath it.
//!
//! Twin: `shaders/clearcoat.wgsl` (needs `brdf`). Cosines are those of the coat's normal.

use crate::brdf::{
    d_ggx, fresnel_schlick, v_smith_ggx_correlated, COSINE_FLOOR, MIN_SHADE_N_DOT_V,
    MIN_SHADE_ROUGHNESS,
};
use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::real::{Real, Roughness, Vector3};

/// The coat's normal-incidence reflectance, that of IOR 1.5 (KHR_materials_clearcoat).
pub const CLEARCOAT_F0: f64 = 0.04;

choice! {
    /// The visibility term of [`specular_clearcoat`], in the order of the WGSL `visibility`
    /// codes.
    pub enum CoatVisibility (past the last: HeightCorrelated) {
        /// [`v_kelemen`], cheap and close for a smooth coat [Kelemen and Szirmay-Kalos 2001].
        Kelemen = "kelemen",
        /// The height-correlated Smith term of the base lobe [Heitz 2014].
        HeightCorrelated = "height-correlated",
    }
}

catalogue! {
    module: Clearcoat;

    /// Kelemen's visibility V = 1 / (4 (l·h)²), an approximation of G / (4 n·v n·l) for
    /// smooth lobes that needs neither cosine with the normal.
    ///
    /// l·h is clamped to `[COSINE_FLOOR, 1]` (V → +∞ as it reaches 0; at a real half vector
    /// l·h ≥ cos 90°/2 is at least 0.707).
    #[entry(formula = "1 / (4 (l·h)²)",
            source = "Kelemen and Szirmay-Kalos 2001; Filament", tolerance = Tolerance::ulp(3.0))]
    #[inline]
    pub fn v_kelemen<T: Real>(#[Cosine] l_dot_h: T) -> T {
        let x = l_dot_h.clamp_to(T::lit(COSINE_FLOOR), T::ONE);
        T::lit(0.25) / (x * x)
    }

    /// The clear coat's specular lobe D(α_c) · V · F(v·h), with the GGX distribution of the
    /// coat's α_c = r_c², Schlick's Fresnel from f0 = 0.04 (f90 = 1), and `visibility`'s V.
    /// Colourless: one value for every channel.
    ///
    /// Shade-level clamps: r_c to `[MIN_SHADE_ROUGHNESS, 1]`, n·v (and, for Kelemen's V, whose
    /// pole at v·h = 0 times D would pass the largest `f32`, v·h) to `[MIN_SHADE_N_DOT_V, 1]`;
    /// each term clamps as documented.
    #[entry(formula = "D(n·h, r_c²) · V · (0.04 + 0.96 (1 − v·h)⁵), V = 1/(4 (v·h)²) | V_smith_correlated(n·v, n·l, r_c²)",
            source = "Khronos KHR_materials_clearcoat; Filament; Kelemen and Szirmay-Kalos 2001", tolerance = Tolerance::ulp(16.0))]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn specular_clearcoat<T: Real>(
        #[Cosine] n_dot_v: T,
        #[Cosine] n_dot_l: T,
        #[Cosine] n_dot_h: T,
        #[Cosine] v_dot_h: T,
        #[Roughness] clearcoat_roughness: Roughness<T>,
        #[choice] visibility: CoatVisibility,
    ) -> T {
        let r = Roughness(clearcoat_roughness.0.clamp_to(T::lit(MIN_SHADE_ROUGHNESS), T::ONE));
        let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
        let v = match visibility {
            // v·h is floored like n·v: Kelemen's pole at v·h = 0 times D would leave f32.
            CoatVisibility::Kelemen => v_kelemen(v_dot_h.max(T::lit(MIN_SHADE_N_DOT_V))),
            CoatVisibility::HeightCorrelated => v_smith_ggx_correlated(nv, n_dot_l, r.alpha()),
        };
        let f = fresnel_schlick(T::Vec3::splat(T::lit(CLEARCOAT_F0)), v_dot_h).x();
        d_ggx(n_dot_h, r.alpha()) * v * f
    }

    /// The base beneath a clear coat of strength `clearcoat`:
    /// base (1 − clearcoat · E) + clearcoat · coat, where `coat` is the coat lobe's radiance
    /// (or [`specular_clearcoat`] itself) and E the share of light the coat takes from the
    /// base, its albedo seen from v. Two choices of E:
    /// - F_c = 0.04 + 0.96 (1 − n_c·v)⁵, the coat's Fresnel at its normal (`fresnel_schlick`),
    ///   as KHR_materials_clearcoat's sample implementation and Filament layer it. Over a
    ///   white base the stack then reflects up to 1.0003 of what it receives (at coat
    ///   roughness 0.2, n·v = 0.7; tests/clearcoat.rs), since the lobe's Fresnel at v·h
    ///   exceeds the one at n_c·v;
    /// - E_c(v) = 0.04 · scale + bias, the coat lobe's directional albedo from the
    ///   height-correlated DFG table at (n_c·v, r_c) ([`crate::ibl::dfg`]), which conserves
    ///   energy: a white base's stack reflects 1 to the table's accuracy.
    ///
    /// E and `clearcoat` are clamped to `[0, 1]`, `base` and `coat` to `[0, 1e18]` per
    /// channel (radiance, as the tone mappers take it). At clearcoat 0 the result is the
    /// base, bit for bit.
    #[entry(formula = "base (1 − clearcoat · E) + clearcoat · coat, E = F_c(n_c·v) or the coat's albedo E_c(v)",
            source = "Khronos KHR_materials_clearcoat (fresnel_coat); Kulla and Conty 2017 (albedo scaling)", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn clearcoat_layer<T: Real>(
        #[Radiance] base: T::Vec3,
        #[Radiance] coat: T,
        #[Reflectance] clearcoat: T,
        #[Reflectance] coat_albedo: T,
    ) -> T::Vec3 {
        let cap = T::lit(1e18);
        let base = base.map(|c| c.clamp_to(T::ZERO, cap));
        let coat = coat.clamp_to(T::ZERO, cap);
        let c = clearcoat.saturate();
        if c == T::ZERO {
            return base;
        }
        // 1 − c E as (1 − c) + c (1 − E): non-negative terms, so c = 1 does not cancel.
        let kept = (T::ONE - c) + c * (T::ONE - coat_albedo.saturate());
        base * kept + T::Vec3::splat(c * coat)
    }
}
