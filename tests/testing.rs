//! refshade::testing proves what it claims: its quadrature against closed forms, its χ²
//! p-values against published tables, and each check catches the defect it is for.

use std::f64::consts::PI;

use approx::assert_abs_diff_eq;
use glam::{DVec2, DVec3};
use proptest::prelude::*;
use refshade::brdf::{d_ggx, lambda_ggx, v_smith_ggx_correlated};
use refshade::ibl::importance_sample_ggx;
use refshade::testing::quadrature::cosine_weighted_hemisphere;
use refshade::testing::*;
use refshade::Alpha;

/// GGX D·V with F = 1: a lobe whose albedo is below 1 and, at normal incidence, known.
fn ggx_lobe(alpha: f64) -> impl Fn(DVec3, DVec3) -> DVec3 {
    move |v, l| {
        let g = Geometry::local(v, l);
        DVec3::splat(
            d_ggx(g.n_dot_h, Alpha(alpha))
                * v_smith_ggx_correlated(g.n_dot_v, g.n_dot_l, Alpha(alpha)),
        )
    }
}

#[test]
fn the_furnace_integrates_a_lambertian_lobe_to_its_albedo_within_1e_9() {
    for albedo in [0.18, 0.5, 1.0] {
        let report = Furnace::new().check(|_, _| DVec3::splat(albedo / PI));
        for (n_dot_v, a) in &report.albedo {
            assert_abs_diff_eq!(a.x, albedo, epsilon = 1e-9);
            assert!(*n_dot_v > 0.0);
        }
    }
}

#[test]
fn the_hemisphere_rule_is_exact_for_cosine_powers_and_azimuthal_terms() {
    // ∫ cos^k θ (n·l) dω = 2π / (k + 2); ∫ sin²θ cos²φ (n·l) dω = π / 4.
    let v = DVec3::new(0.6, 0.0, 0.8);
    let nodes = cosine_weighted_hemisphere(v, 0.01, 16);
    for k in [0, 1, 4, 17] {
        let sum: f64 = nodes.iter().map(|n| n.weight * n.direction.z.powi(k)).sum();
        assert_abs_diff_eq!(sum, 2.0 * PI / (k as f64 + 2.0), epsilon = 1e-12);
    }
    let sum: f64 = nodes.iter().map(|n| n.weight * n.direction.x.powi(2)).sum();
    assert_abs_diff_eq!(sum, PI / 4.0, epsilon = 1e-12);
}

#[test]
fn the_furnace_resolves_a_ggx_lobe_to_its_stated_error() {
    // At normal incidence, l above the horizon means θh < 45°, so the lobe D (n·h) / (4 v·h)
    // integrates to the GGX CDF there: tan²45° / (α² + tan²45°) = 1 / (1 + α²) [Walter 2007].
    for alpha in [DEFAULT_LOBE_WIDTH, 0.01, 0.1, 0.5, 1.0] {
        let lobe = |v: DVec3, l: DVec3| {
            let g = Geometry::local(v, l);
            d_ggx(g.n_dot_h, Alpha(alpha)) * g.n_dot_h / (4.0 * g.v_dot_h * g.n_dot_l)
        };
        let albedo = directional_albedo(DVec3::Z, alpha, lobe);
        assert_abs_diff_eq!(albedo, 1.0 / (1.0 + alpha * alpha), epsilon = 1e-9);
    }
    // At every view of the default furnace, against the same rule at order 40.
    for alpha in [DEFAULT_LOBE_WIDTH, 0.004, 0.006, 0.05, 0.3, 1.0] {
        let coarse = Furnace::new().check(ggx_lobe(alpha));
        let fine = Furnace {
            order: 40,
            ..Furnace::new()
        }
        .check(ggx_lobe(alpha));
        for ((n_dot_v, a), (_, b)) in coarse.albedo.iter().zip(&fine.albedo) {
            assert!(
                (a.x - b.x).abs() <= FURNACE_QUADRATURE_ERROR,
                "α {alpha} n·v {n_dot_v}: {} vs {}",
                a.x,
                b.x
            );
        }
    }
}

#[test]
fn the_furnace_passes_a_conserving_lobe_and_catches_one_that_reflects_1_percent_more() {
    let report = furnace(ggx_lobe(0.3));
    assert!(report.pass(), "{report}");
    assert!(
        report.max_albedo < 1.0 && report.max_albedo > 0.9,
        "{report}"
    );
    let bright = furnace(|_, _| DVec3::new(0.5, 1.01, 0.2) / PI);
    assert!(!bright.pass());
    assert_abs_diff_eq!(bright.max_albedo, 1.01, epsilon = 1e-9);
    assert!(
        bright
            .to_string()
            .starts_with("furnace: FAIL: max albedo 1.010000000"),
        "{bright}"
    );
    let nan = furnace(|_, l| DVec3::splat(1.0 / (l.z - l.z)) * 0.0);
    assert!(!nan.pass() && nan.nonfinite > 0, "{nan}");
}

#[test]
fn reciprocity_passes_a_reciprocal_lobe_and_catches_one_that_is_not() {
    let report = reciprocity(ggx_lobe(0.2));
    assert!(report.pass(), "{report}");
    // Burley's diffuse with its retro-reflection term on n·l only: f(v, l) ≠ f(l, v).
    let lopsided = |v: DVec3, l: DVec3| {
        let g = Geometry::local(v, l);
        let f90 = 0.5 + 2.0 * 0.5 * g.v_dot_h * g.v_dot_h;
        let s = |c: f64| 1.0 + (f90 - 1.0) * (1.0 - c).powi(5);
        DVec3::splat(s(g.n_dot_l) * s(g.n_dot_l) / PI)
    };
    let report = reciprocity(lopsided);
    assert!(!report.pass(), "{report}");
    assert!(report.max_asymmetry > 0.1, "{report}");
    assert!(report.to_string().contains("worst at θv"), "{report}");
}

#[test]
fn values_catch_nan_at_grazing_and_negative_lobes() {
    let report = values(ggx_lobe(0.2));
    assert!(report.pass(), "{report}");
    // Cook-Torrance over 4 n·v n·l, unclamped: 0/0 at the horizon.
    let unclamped = |v: DVec3, l: DVec3| {
        let g = Geometry::local(v, l);
        let g2 = g.n_dot_v * g.n_dot_l;
        DVec3::splat(d_ggx(g.n_dot_h, Alpha(0.2)) * g2 / (4.0 * g.n_dot_v * g.n_dot_l))
    };
    let report = values(unclamped);
    assert!(!report.pass() && report.nonfinite > 0, "{report}");
    let negative = values(|v, l| DVec3::splat(v.z - l.z));
    assert!(!negative.pass() && negative.negative > 0, "{negative}");
}

#[test]
fn normalisation_passes_ggx_and_catches_a_distribution_normalised_to_1_01() {
    for alpha in [DEFAULT_LOBE_WIDTH, 0.05, 0.5, 1.0] {
        let report = normalisation(alpha, |h| d_ggx(h.z, Alpha(alpha)));
        assert!(report.pass(), "{report}");
        assert_abs_diff_eq!(report.integral, 1.0, epsilon = 1e-10);
        let off = normalisation(alpha, |h| 1.01 * d_ggx(h.z, Alpha(alpha)));
        assert!(!off.pass(), "{off}");
        assert_abs_diff_eq!(off.integral, 1.01, epsilon = 1e-9);
    }
}

#[test]
fn projected_area_passes_smith_ggx_and_catches_a_wrong_lambda() {
    for alpha in [0.05, 0.3, 0.7] {
        let d = |h: DVec3| d_ggx(h.z, Alpha(alpha));
        let report = projected_area(alpha, d, |v| 1.0 / (1.0 + lambda_ggx(v.z, Alpha(alpha))));
        assert!(report.pass(), "α {alpha}: {report}");
        // Λ of α² instead of α.
        let wrong = projected_area(alpha, d, |v| {
            1.0 / (1.0 + lambda_ggx(v.z, Alpha(alpha * alpha)))
        });
        assert!(!wrong.pass(), "α {alpha}: {wrong}");
    }
}

#[test]
fn chi_square_p_values_match_published_tables() {
    // Critical values of χ² (NIST/SEMATECH e-Handbook, table 1.3.6.7.4).
    for (dof, critical, p) in [
        (1.0, 3.841, 0.05),
        (10.0, 23.209, 0.01),
        (100.0, 124.342, 0.05),
        (255.0, 310.457, 0.01),
    ] {
        let q = chi_square_survival(critical, dof);
        assert!(
            (q - p).abs() < p * 0.01,
            "dof {dof}: Q({critical}) = {q}, table {p}"
        );
    }
    assert_abs_diff_eq!(chi_square_survival(0.0, 5.0), 1.0, epsilon = 1e-15);
    assert!(chi_square_survival(1e4, 5.0) < 1e-300);
}

#[test]
fn chi_square_passes_the_ggx_sampler_and_catches_alpha_used_for_alpha_squared() {
    for alpha in [0.05, 0.3, 0.6] {
        let pdf = |h: DVec3| {
            if h.z > 0.0 {
                d_ggx(h.z, Alpha(alpha)) * h.z
            } else {
                0.0
            }
        };
        let report = chi_square(|xi| importance_sample_ggx::<f64>(xi, Alpha(alpha)), pdf);
        assert!(report.pass(), "α {alpha}: {report}");
        assert_abs_diff_eq!(report.density_integral, 1.0, epsilon = 1e-4);
        // The sampler's inversion with α where α² belongs: the lobe it draws is α² wide.
        let wrong = chi_square(
            |xi: DVec2| importance_sample_ggx::<f64>(xi, Alpha(alpha.sqrt())),
            pdf,
        );
        assert!(!wrong.pass(), "α {alpha}: {wrong}");
    }
    // Samples where the density is zero fail on their own.
    let below = chi_square(
        |_| -DVec3::Z,
        |w| if w.z > 0.0 { 1.0 / (2.0 * PI) } else { 0.0 },
    );
    assert!(!below.pass() && below.outside > 0, "{below}");
}

#[test]
fn catalogue_functions_are_brdfs_by_name() {
    let brdf = catalogue_brdf(
        "brdf_metallic_roughness(vec3(0.5), 0.0, 0.5, n_dot_v, n_dot_l, n_dot_h, v_dot_h)",
    )
    .unwrap();
    assert_furnace(&brdf);
    // The shading clamps n·v to ≥ 1e-4 and n·l to ≥ 0: reciprocal above the clamp only.
    Reciprocity::new().min_cosine(1e-4).check(&brdf).assert();
    assert!(!reciprocity(&brdf).pass());
    assert_finite_and_non_negative(&brdf);
    let lambert = catalogue_brdf("diffuse_lambert(vec3(1.0, 0.5, 0.25))").unwrap();
    assert_abs_diff_eq!(furnace(lambert).max_albedo, 1.0, epsilon = 1e-9);
    let errors = [
        (
            "d_gxx(n_dot_h, 0.5)",
            "no catalogue function is named d_gxx",
        ),
        (
            "d_ggx(n_dot_h)",
            "d_ggx takes (n_dot_h: f32, alpha: f32), 1 arguments given",
        ),
        (
            "d_ggx(v, 0.5)",
            "d_ggx's n_dot_h is a f32, the call gives a vec3<f32>",
        ),
        (
            "d_ggx(n_dot_h, roughness)",
            "`roughness` is neither a number",
        ),
        ("d_ggx n_dot_h", "expected name(arguments)"),
    ];
    for (call, message) in errors {
        let e = catalogue_brdf(call).err().expect(call).to_string();
        assert!(e.contains(message), "{call}: {e}");
    }
}

#[test]
fn every_catalogue_function_fits_a_catalogue_call() {
    for entry in refshade::catalogue::CATALOGUE {
        assert!(
            entry.real_slots() <= MAX_REALS,
            "{}: {} reals",
            entry.name,
            entry.real_slots()
        );
    }
}

#[test]
fn calls_render_as_wgsl() {
    let call =
        BrdfCall::parse("my_brdf(n_dot_v, l, 0.5, vec3<f32>(0.04), 1e-3, vec3f(1, 2, 3))").unwrap();
    assert_eq!(call.quantities(), [Quantity::NDotV, Quantity::L]);
    assert_eq!(
        call.wgsl(),
        "my_brdf(n_dot_v, l, 0.5, vec3<f32>(0.04, 0.04, 0.04), 0.001, vec3<f32>(1.0, 2.0, 3.0))"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn strategies_derive_every_cosine_from_the_same_vectors(g in strategies::back_facing_geometry(), r in strategies::perceptual_roughness(), c in strategies::display_rgb(), e in strategies::radiance()) {
        prop_assert!((g.n.length() - 1.0).abs() < 1e-12 && (g.v.length() - 1.0).abs() < 1e-12 && (g.l.length() - 1.0).abs() < 1e-12);
        prop_assert!((g.h - (g.v + g.l).normalize()).length() < 1e-12);
        prop_assert!((g.n_dot_v - g.n.dot(g.v)).abs() < 1e-15 && (g.v_dot_h - g.l.dot(g.h)).abs() < 1e-9);
        prop_assert!((0.0..=1.0).contains(&r.0) && (0.0..=1.0).contains(&r.alpha().0));
        prop_assert!(c.cmpge(DVec3::ZERO).all() && c.cmple(DVec3::ONE).all() && (c.x * 255.0).fract() == 0.0);
        prop_assert!(e == 0.0 || (1e-6..=1e6).contains(&e));
    }

    #[test]
    fn local_geometry_stays_above_the_horizon(g in strategies::local_geometry(), a in strategies::shade_alpha()) {
        prop_assert!(g.n_dot_v >= -1e-15 && g.n_dot_l >= -1e-15 && g.n == DVec3::Z);
        prop_assert!(a.0 >= 0.045 * 0.045 - 1e-18);
    }
}

#[test]
fn a_failing_strategy_shrinks_to_a_readable_counterexample() {
    use proptest::test_runner::{Config, TestError, TestRunner};
    let mut runner = TestRunner::new(Config {
        failure_persistence: None,
        ..Config::default()
    });
    let result = runner.run(&strategies::geometry(), |g| {
        prop_assert!(g.n_dot_l > 0.5);
        Ok(())
    });
    let Err(TestError::Fail(_, g)) = result else {
        panic!("the property must fail")
    };
    let text = format!("{g:?}");
    assert!(text.contains("θl") && text.contains("n·l"), "{text}");
    // Shrunk to normal incidence about the normal +Z.
    assert!(g.n_dot_l <= 0.5 && g.n_dot_v == 1.0, "{text}");
    assert!(g.n.z == 1.0, "{text}");
}

#[path = "../examples/prove_my_brdf.rs"]
mod prove_my_brdf;

#[test]
fn the_readme_example_runs() {
    prove_my_brdf::main();
}
