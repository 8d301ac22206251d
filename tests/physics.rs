//! Property tests of the physics: energy conservation, reciprocity, normalisation, bounds,
//! monotonicity, the sRGB round trip, and goodness of fit of the GGX samplers.
//!
//! The BRDF checks are `refshade::testing`'s, the ones users run on their own BRDFs: its
//! quadrature is proven against closed forms in tests/testing.rs (a furnace error of 1e-7 at
//! most, 1e-9 on normalisations), so the stated tolerances are the physics' own. The
//! densities the samplers are tested against are tests/common's transcriptions, not
//! refshade's.

mod common;

use approx::assert_abs_diff_eq;

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use refshade::brdf::*;
use refshade::color::*;
use refshade::ibl::*;
use refshade::testing::strategies::{normal, perceptual_roughness, reflectance};
use refshade::testing::{
    directional_albedo, normalisation_within, projected_area_within, Check, ChiSquare, Furnace,
    Geometry, Reciprocity,
};
use refshade::tonemap::*;
use refshade::{Alpha, Roughness};

/// How far a channel of AgX can fall as exposure rises, at the top of its range: 1 (a channel
/// clipped there) less white's 0.997 (0.995 with the punchy look), with a margin.
const AGX_TOP_DIP: f64 = 6e-3;

/// Allowance on a directional albedo for quadrature error (the furnace's is 1e-7).
const QUADRATURE_TOLERANCE: f64 = 1e-6;

/// The brightest base colour for which the metallic-roughness BRDF of Karis 2013 conserves
/// energy from every direction. Its diffuse weight 1 − F(v·h) ignores how much the specular
/// lobe took, so a white dielectric reflects up to 9.5% more than it receives near grazing
/// (see `karis_model_overshoots_for_white_dielectrics_near_grazing`); at base colour 0.9 the
/// excess is 2e-4. Real dielectrics stay below (fresh snow, the brightest, is about 0.9).
const MAX_CONSERVING_BASE_COLOUR: f64 = 0.89;

type Scalar = fn(f64) -> f64;
type Colour = fn(DVec3) -> DVec3;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

/// The view at cos θ = n_dot_v in the local frame.
fn view(n_dot_v: f64) -> DVec3 {
    DVec3::new((1.0 - n_dot_v * n_dot_v).max(0.0).sqrt(), 0.0, n_dot_v)
}

/// The full metallic-roughness BRDF's red channel as a lobe of (v, l).
fn metallic_roughness(base: f64, metallic: f64, r: f64) -> impl Fn(DVec3, DVec3) -> DVec3 {
    move |v, l| {
        let g = Geometry::local(v, l);
        brdf_metallic_roughness::<f64>(
            DVec3::splat(base),
            metallic,
            Roughness(r),
            g.n_dot_v,
            g.n_dot_l,
            g.n_dot_h,
            g.v_dot_h,
        )
    }
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn metallic_roughness_brdf_conserves_energy(n_dot_v in 0.01..=1.0f64, metallic in reflectance(), r in perceptual_roughness(), base in 0.0..=MAX_CONSERVING_BASE_COLOUR) {
        let brdf = metallic_roughness(base, metallic, r.0);
        let albedo = directional_albedo(view(n_dot_v), (r.0 * r.0).max(0.045 * 0.045), |v, l| brdf(v, l).x);
        prop_assert!(albedo <= 1.0 + QUADRATURE_TOLERANCE, "albedo {albedo}");
        prop_assert!(albedo > 0.0 || base == 0.0);
    }

    #[test]
    fn specular_lobes_with_unit_fresnel_conserve_energy(n_dot_v in 0.01..=1.0f64, r in perceptual_roughness()) {
        // F = 1 (f0 = 1): what remains is D G / (4 n·v n·l), for both geometry terms.
        let width = (r.0 * r.0).max(0.045 * 0.045);
        let schlick = directional_albedo(view(n_dot_v), width, |v, l| {
            let c = Geometry::local(v, l);
            specular_cook_torrance::<f64>(DVec3::ONE, c.n_dot_v, c.n_dot_l, c.n_dot_h, c.v_dot_h, r).x
        });
        let alpha = Alpha(width);
        let correlated = directional_albedo(view(n_dot_v), width, |v, l| {
            let c = Geometry::local(v, l);
            d_ggx(c.n_dot_h, alpha) * v_smith_ggx_correlated(c.n_dot_v, c.n_dot_l, alpha)
        });
        prop_assert!(schlick <= 1.0 + QUADRATURE_TOLERANCE, "Schlick-GGX lobe {schlick}");
        prop_assert!(correlated <= 1.0 + QUADRATURE_TOLERANCE, "height-correlated lobe {correlated}");
    }
}

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn brdfs_are_reciprocal(r in perceptual_roughness(), metallic in reflectance(), f0 in reflectance()) {
        // 4,096 pairs per case, grazing ones included; relative asymmetry ≤ 1e-9 (at grazing,
        // v·h and l·h round apart by 1e-16, which (1 − v·h)⁵ amplifies to 1e-11).
        let exact = Reciprocity::new();
        let albedo = DVec3::new(0.9, 0.5, 0.1);
        let f0 = DVec3::splat(f0);
        let burley = move |v, l| {
            let c = Geometry::local(v, l);
            diffuse_burley::<f64>(albedo, c.n_dot_v, c.n_dot_l, c.v_dot_h, r)
        };
        let cook_torrance = move |v, l| {
            let c = Geometry::local(v, l);
            specular_cook_torrance::<f64>(f0, c.n_dot_v, c.n_dot_l, c.n_dot_h, c.v_dot_h, r)
        };
        let alpha = r.alpha();
        let correlated = move |v, l| {
            let c = Geometry::local(v, l);
            fresnel_schlick::<f64>(f0, c.v_dot_h) * d_ggx(c.n_dot_h, alpha) * v_smith_ggx_correlated(c.n_dot_v, c.n_dot_l, alpha)
        };
        // The shade-level terms clamp n·v to ≥ 1e-4 and n·l to ≥ 0: reciprocal above the clamp.
        let shade_level = exact.clone().min_cosine(1e-4);
        for (name, report) in [
            ("Lambert", exact.check(|_, _| diffuse_lambert::<f64>(albedo))),
            ("Burley", exact.check(burley)),
            ("height-correlated GGX", exact.check(correlated)),
            ("Cook-Torrance", shade_level.check(cook_torrance)),
            ("metallic-roughness", shade_level.check(metallic_roughness(0.7, metallic, r.0))),
        ] {
            prop_assert!(report.pass(), "{name}: {report}");
        }
    }
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn charlie_sheen_is_normalised(alpha in 0.002..=1.0f64) {
        // ∫ D(h) (n·h) dω_h = 1 [Estevez and Kulla 2017].
        let report = normalisation_within(1e-9, alpha, |h| d_charlie(h.z, Alpha(alpha)));
        prop_assert!(report.pass(), "{report}");
    }

    #[test]
    fn ggx_is_normalised_and_smith_lambda_matches_its_projected_area(alpha in 0.002..=1.0f64) {
        let d = |h: DVec3| d_ggx(h.z, Alpha(alpha));
        let report = normalisation_within(1e-9, alpha, d);
        prop_assert!(report.pass(), "{report}");
        // Smith's projected-area identity with G1 = 1 / (1 + Λ(n·v)) [Heitz 2014, eq. 20].
        let report = projected_area_within(2e-5, alpha, d, |v| 1.0 / (1.0 + lambda_ggx(v.z, Alpha(alpha))));
        prop_assert!(report.pass(), "{report}");
    }

    #[test]
    fn geometry_terms_are_bounded(nv in 0.0..=1.0f64, nl in 0.0..=1.0f64, r in 0.0..=1.0f64, k in 0.0..=1.0f64) {
        let alpha = Roughness(r).alpha();
        for g in [g1_schlick_ggx(nv, k), g_smith_schlick_ggx(nv, nl, k), g_smith_ggx_correlated(nv, nl, alpha)] {
            prop_assert!((0.0..=1.0).contains(&g), "{g}");
        }
        let v = v_smith_ggx_correlated(nv, nl, alpha);
        prop_assert!(v >= 0.0);
        if nv > 1e-6 && nl > 1e-6 {
            // V = G2 / (4 n·v n·l): the two correlated forms agree, so 4 n·v n·l V ≤ 1.
            let g2 = 4.0 * nv * nl * v;
            prop_assert!(g2 <= 1.0 + 1e-12);
            prop_assert!((g2 - g_smith_ggx_correlated(nv, nl, alpha)).abs() <= 1e-12, "{g2}");
        }
        // Masking never exceeds the separable product's bound, and both are 1 at normal incidence.
        assert_abs_diff_eq!(g_smith_ggx_correlated(1.0, 1.0, alpha), 1.0, epsilon = 1e-15);
        prop_assert!(k_direct(Roughness(r)) >= k_ibl(Roughness(r)));
    }

    #[test]
    fn fresnel_lies_between_its_ends_and_rises_towards_grazing(f0 in 0.0..=1.0f64, f90 in 0.0..=1.0f64, r in 0.0..=1.0f64, c1 in 0.0..=1.0f64, c2 in 0.0..=1.0f64) {
        let (lo, hi) = if c1 < c2 { (c1, c2) } else { (c2, c1) };
        let f = |c: f64| fresnel_schlick::<f64>(DVec3::splat(f0), c).x;
        prop_assert!(f(lo) >= f(hi), "F must not fall as v·h falls");
        prop_assert!(f(lo) <= 1.0 && f(hi) >= f0 - 1e-15);
        let g = fresnel_schlick_f90::<f64>(DVec3::splat(f0), f90, c1).x;
        prop_assert!(g >= f0.min(f90) - 1e-15 && g <= f0.max(f90) + 1e-15);
        let grazing = (1.0 - r).max(f0);
        let h = fresnel_schlick_roughness::<f64>(DVec3::splat(f0), c1, Roughness(r)).x;
        prop_assert!(h >= f0 - 1e-15 && h <= grazing + 1e-15);
        assert_abs_diff_eq!(fresnel_schlick::<f64>(DVec3::splat(f0), 1.0).x, f0, epsilon = 1e-15);
        assert_abs_diff_eq!(fresnel_schlick::<f64>(DVec3::splat(f0), 0.0).x, 1.0, epsilon = 1e-15);
    }

    #[test]
    fn tonemappers_are_monotone_and_within_unit_range(x in 0.0..1e4f64, step in 0.0..10.0f64, grey in 0.0..1e3f64, tint in (0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64), scale in 1.0..4.0f64) {
        let y = x + step;
        let scalar: [(&str, Scalar); 5] = [
            ("uncharted2", uncharted2),
            ("aces_narkowicz", aces_narkowicz),
            ("reinhard", reinhard),
            ("reinhard_extended", |x| reinhard_extended(x, 4.0)),
            ("hable", hable),
        ];
        for (name, f) in scalar {
            prop_assert!(f(x) <= f(y), "{name} falls between {x} and {y}");
            prop_assert!((0.0..=1.0).contains(&f(x)), "{name}({x}) = {}", f(x));
        }
        // Every channel rises with exposure, but for AgX near its top: a bright colour's
        // channel that the outset lifts past 1 is clipped there, and settles to white's
        // 0.997 as the others catch up (pure blue at 105 gives (0.935, 0.935, 1), at 254
        // (0.997, 0.997, 0.997)). AGX_TOP_DIP bounds that fall.
        let vector: [(&str, Colour, f64); 4] = [
            ("aces_hill", aces_hill::<f64>, 1e-12),
            ("khr_pbr_neutral", khr_pbr_neutral::<f64>, 1e-12),
            ("agx", agx::<f64>, AGX_TOP_DIP),
            ("agx_punchy", agx_punchy::<f64>, AGX_TOP_DIP),
        ];
        let rgb = DVec3::new(tint.0, tint.1, tint.2) * grey;
        for (name, f, dip) in vector {
            let (a, b) = (f(rgb), f(rgb * scale));
            prop_assert!(a.min_element() >= 0.0 && a.max_element() <= 1.0, "{name}({rgb}) = {a}");
            prop_assert!(b.cmpge(a - DVec3::splat(dip)).all(), "{name} falls from {rgb} to {}: {a} then {b}", rgb * scale);
            if dip > 1e-12 {
                // Only at the top: where the brighter colour is still below white's 0.99.
                prop_assert!(b.max_element() > 0.99 || b.cmpge(a - DVec3::splat(1e-12)).all(), "{name} falls below its top: {a} then {b}");
            }
            let (g1, g2) = (f(DVec3::splat(x)), f(DVec3::splat(y)));
            prop_assert!(g2.cmpge(g1 - DVec3::splat(1e-12)).all(), "{name} falls along grey");
        }
    }
}

#[test]
fn metallic_roughness_brdf_passes_the_furnace_through_its_worst_cases() {
    // The random cases above, plus the white furnace at 32 views down to n·v = 0.01 through
    // low roughness and dielectrics, where the model comes closest to 1.
    for r in [0.0f64, 0.1, 0.3, 0.6, 1.0] {
        for metallic in [0.0, 0.25, 1.0] {
            let report = Furnace::new()
                .width((r * r).max(0.045 * 0.045))
                .tolerance(QUADRATURE_TOLERANCE)
                .check(metallic_roughness(MAX_CONSERVING_BASE_COLOUR, metallic, r));
            assert!(report.pass(), "r {r} metallic {metallic}: {report}");
        }
    }
}

#[test]
fn karis_model_overshoots_for_white_dielectrics_near_grazing() {
    // A known property of docs/SPEC.md's model, pinned so that a change to it is noticed: the
    // worst case over n·v and r is n·v ≈ 0.175 at the smallest roughness.
    let albedo = |base: f64| {
        let brdf = metallic_roughness(base, 0.0, 0.0);
        directional_albedo(view(0.175), 0.045 * 0.045, |v, l| brdf(v, l).x)
    };
    let white = albedo(1.0);
    assert!(white > 1.09 && white < 1.095, "{white}");
    assert!(albedo(MAX_CONSERVING_BASE_COLOUR) < 1.0);
    let report = Furnace::new().check(metallic_roughness(1.0, 0.0, 0.0));
    assert!(!report.pass() && report.max_albedo > 1.09, "{report}");
}

#[test]
fn uncharted2_maps_its_white_point_to_one() {
    // hable(2 · W/2) / hable(W) = 1 at the white point W = 11.2, and stays there.
    assert_abs_diff_eq!(uncharted2(11.2f64 / 2.0), 1.0, epsilon = 1e-15);
    assert!(uncharted2(11.2f64 / 2.0 - 1e-3) < 1.0);
    assert_eq!(uncharted2(1e6f64), 1.0);
    assert_abs_diff_eq!(reinhard_extended(7.0f64, 7.0), 1.0, epsilon = 1e-15);
    assert_eq!(hable(0.0f64), 0.0);
}

#[test]
fn srgb_round_trips_every_8_bit_code_in_both_precisions() {
    for code in 0..=255u32 {
        let c = code as f64 / 255.0;
        let back64 = linear_to_srgb(srgb_to_linear(c));
        let back32 = linear_to_srgb(srgb_to_linear(c as f32));
        assert_eq!((back64 * 255.0).round() as u32, code);
        assert_eq!((back32 * 255.0).round() as u32, code);
        assert!((back64 - c).abs() < 1e-12, "{code}: {back64}");
        let gamma = linear_to_gamma(gamma_to_linear(c as f32));
        assert_eq!((gamma * 255.0).round() as u32, code);
    }
}

#[test]
fn srgb_curves_are_continuous_and_monotone_at_their_thresholds() {
    // The standard's rounded constants leave jumps of 2.3e-9 (decode) and 2.9e-8 (encode) at
    // the thresholds, under 1e-5 of an 8-bit step; a wrong slope or offset leaves ~1e-4.
    let (t_dec, t_enc) = (0.04045f64, 0.0031308f64);
    let step = |f: fn(f64) -> f64, t: f64| f(t + 1e-12) - f(t);
    assert!(
        step(srgb_to_linear, t_dec).abs() < 5e-9,
        "{}",
        step(srgb_to_linear, t_dec)
    );
    assert!(
        step(linear_to_srgb, t_enc).abs() < 5e-8,
        "{}",
        step(linear_to_srgb, t_enc)
    );
    for f in [srgb_to_linear as fn(f64) -> f64, linear_to_srgb] {
        let mut last = f(0.0);
        for i in 1..=10_000 {
            let y = f(i as f64 / 10_000.0);
            assert!(y >= last);
            last = y;
        }
    }
    assert_eq!(srgb_to_linear(1.0f64), 1.0);
    assert_abs_diff_eq!(linear_to_srgb(1.0f64), 1.0, epsilon = 1e-15);
}

/// The samplers' test: 256 bins at equal probability of the stated density, 200,000
/// samples, significance 1e-4.
fn chi_square_test(seed: u64) -> ChiSquare {
    ChiSquare::new().seed(seed).significance(1e-4)
}

#[test]
fn importance_sample_ggx_fits_the_ggx_density() {
    // The density of half vectors is D(h) (n·h), D by tests/common's transcription.
    for (i, alpha) in [0.05, 0.3, 0.7, 1.0].into_iter().enumerate() {
        let pdf = |h: DVec3| {
            if h.z > 0.0 {
                common::d_ggx(h.z, alpha) * h.z
            } else {
                0.0
            }
        };
        let report = chi_square_test(17 + i as u64)
            .check(|xi| importance_sample_ggx::<f64>(xi, Alpha(alpha)), pdf);
        assert!(report.pass(), "α {alpha}: {report}");
    }
}

#[test]
fn importance_sample_ggx_visible_fits_the_visible_normal_density() {
    // D_v(h) = G1(v) max(0, v·h) D(h) / (n·v), with G1 = 1 / (1 + Λ) in closed form from its
    // definition (tests/common's, not refshade's).
    let mut seed = 101;
    for alpha in [0.1, 0.5, 1.0] {
        for n_dot_v in [0.2f64, 0.7, 1.0] {
            let v = view(n_dot_v);
            let g1 = 1.0 / (1.0 + common::lambda_ggx(n_dot_v, alpha));
            let pdf = |h: DVec3| {
                if h.z > 0.0 {
                    g1 * v.dot(h).max(0.0) * common::d_ggx(h.z, alpha) / n_dot_v
                } else {
                    0.0
                }
            };
            seed += 1;
            let report = chi_square_test(seed).check(
                |xi: DVec2| importance_sample_ggx_visible::<f64>(xi, v, Alpha(alpha)),
                pdf,
            );
            assert!(report.pass(), "α {alpha} n·v {n_dot_v}: {report}");
            assert!((report.density_integral - 1.0).abs() < 1e-3, "{report}");
        }
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn perturbed_normals_are_unit_and_flat_maps_change_nothing(
        n in normal(), a in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), tex in (0.0..=1.0f64, 0.0..=1.0f64, 0.3..=1.0f64), w in -1.0..1.0f64,
    ) {
        use refshade::normal::{perturb_normal, perturb_normal_tangent, GreenConvention};
        // A surface patch through the origin: tangent axes t, b ⟂ n; positions p = s t + u b.
        let t = n.any_orthonormal_vector();
        let b = n.cross(t);
        let (dp_dx, dp_dy) = (t * 0.01 + b * 0.002 * a.0, b * 0.01 + t * 0.002 * a.1);
        // uv = (s, u) exactly, so duv = the (s, u) components of dp.
        let uv = |dp: DVec3| DVec2::new(dp.dot(t), dp.dot(b));
        let texel = DVec3::new(tex.0, tex.1, tex.2);
        let p = perturb_normal::<f64>(n, dp_dx, dp_dy, uv(dp_dx), uv(dp_dy), texel, GreenConvention::OpenGl);
        assert_abs_diff_eq!(p.length(), 1.0, epsilon = 1e-12);
        // The cotangent frame of this patch is (t, b, n): the vertex-tangent form agrees.
        let q = perturb_normal_tangent::<f64>(n, t + n * a.2, 1.0, texel, GreenConvention::OpenGl);
        prop_assert!((p - q).length() < 1e-9, "{p} vs {q}");
        // A flat texel leaves n alone; a degenerate UV mapping returns n.
        let flat = DVec3::new(0.5, 0.5, 1.0);
        prop_assert!((perturb_normal::<f64>(n, dp_dx, dp_dy, uv(dp_dx), uv(dp_dy), flat, GreenConvention::OpenGl) - n).length() < 1e-12);
        prop_assert_eq!(perturb_normal::<f64>(n, dp_dx, dp_dy, DVec2::ZERO, DVec2::new(0.3, 0.1), texel, GreenConvention::OpenGl), n);
        // DirectX maps store green flipped.
        let dx = perturb_normal::<f64>(n, dp_dx, dp_dy, uv(dp_dx), uv(dp_dy), DVec3::new(tex.0, 1.0 - tex.1, tex.2), GreenConvention::DirectX);
        prop_assert!((dx - p).length() < 1e-9);
        // Handedness flips the bitangent.
        let mirrored = perturb_normal_tangent::<f64>(n, t, -w.abs() - 1e-3, texel, GreenConvention::OpenGl);
        let mirrored_texel = perturb_normal_tangent::<f64>(n, t, 1.0, DVec3::new(tex.0, 1.0 - tex.1, tex.2), GreenConvention::OpenGl);
        prop_assert!((mirrored - mirrored_texel).length() < 1e-9);
    }

    #[test]
    fn light_falloffs_are_windowed_and_monotone(d in 0.0..50.0f64, step in 0.0..5.0f64, r in 0.5..40.0f64, c in -1.0..1.0f64, outer in -1.0..0.9f64, width in 0.0..0.1f64) {
        use refshade::light::{distance_falloff, spot_falloff};
        prop_assert!(distance_falloff(d + step, r) <= distance_falloff(d, r));
        prop_assert_eq!(distance_falloff(r + step, r), 0.0);
        prop_assert!(distance_falloff(d, r) <= 1.0 / (d * d + 1.0));
        if d < 0.1 * r {
            // Far inside the radius the window is within 1e-4 of 1: inverse-square.
            assert_abs_diff_eq!(distance_falloff(d, r) * (d * d + 1.0), 1.0, epsilon = 1e-3);
        }
        let inner = (outer + width).min(1.0);
        let f = spot_falloff(c, outer, inner);
        prop_assert!((0.0..=1.0).contains(&f));
        prop_assert!(spot_falloff((c + 0.01).min(1.0), outer, inner) >= f);
        if c >= inner && width > 1e-3 { prop_assert_eq!(f, 1.0); }
        if c <= outer { prop_assert_eq!(f, 0.0); }
    }
}
