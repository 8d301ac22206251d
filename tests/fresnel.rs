//! The Fresnel terms' physics and their `f32` accuracy away from the critical angle: the
//! exact dielectric at normal and grazing incidence and across the interface (the same
//! reflectance seen from either side), total internal reflection, the conductor's closed form
//! at normal incidence and its dielectric limit, the F82-tint model's defining point and its
//! hemispherical average (Hoffman's closed form against quadrature), and what Schlick's
//! approximation costs on glass.

use approx::assert_abs_diff_eq;
use glam::DVec3;
use proptest::prelude::*;
use refshade::brdf::fresnel_schlick;
use refshade::fresnel::*;
use refshade::quadrature::{gauss_legendre, integrate_panels};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

/// The ULPs of `f32` between `got` and the reference `want`, at `want`.
fn ulps(got: f32, want: f64) -> f64 {
    let w = want as f32;
    let spacing = (f32::from_bits(w.abs().to_bits() + 1) - w.abs()).max(f32::MIN_POSITIVE) as f64;
    (got as f64 - want).abs() / spacing
}

/// SplitMix64's next value in `[0, 1)`.
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// How far (c, η) lies from the critical angle, as η² − sin² θ_i over the larger of η² and
/// c² (the size of the rounding that the difference keeps).
fn from_critical(c: f64, eta: f64) -> f64 {
    (eta * eta - (1.0 - c * c)).abs() / (eta * eta).max(c * c)
}

#[test]
fn exact_terms_keep_their_ulp_bound_away_from_the_critical_angle() {
    let mut state = 0xF2E5_2026;
    let (mut worst_d, mut worst_c) = (0.0f64, 0.0f64);
    for _ in 0..400_000 {
        let c = uniform(&mut state) as f32;
        let eta = (0.05 + 4.95 * uniform(&mut state)) as f32;
        let k = (10.0 * uniform(&mut state)) as f32;
        let (c64, eta64, k64) = (c as f64, eta as f64, k as f64);
        if from_critical(c64, eta64) > 0.05 {
            let want = fresnel_dielectric::<f64>(c64, eta64);
            worst_d = worst_d.max(ulps(fresnel_dielectric::<f32>(c, eta), want));
        }
        // A conductor near no interface (η ≈ 1, k ≈ 0) reflects almost nothing, and its F
        // is a difference of nearly equal terms: 4e-7 absolute covers it.
        let v = |x: f32| glam::Vec3::splat(x);
        let want = fresnel_conductor::<f64>(c64, DVec3::splat(eta64), DVec3::splat(k64)).x;
        let got = fresnel_conductor::<f32>(c, v(eta), v(k)).x;
        let near_critical = k64 < 1e-2 && from_critical(c64, eta64) <= 0.05;
        if !near_critical && (got as f64 - want).abs() > 4e-7 {
            worst_c = worst_c.max(ulps(got, want));
        }
    }
    println!(
        "away from the critical angle: dielectric {worst_d:.1} ULP, conductor {worst_c:.1} ULP"
    );
    assert!(worst_d <= 16.0, "fresnel_dielectric: {worst_d} ULP");
    assert!(worst_c <= 24.0, "fresnel_conductor: {worst_c} ULP");
}

#[test]
fn critical_angle_error_is_within_the_declared_absolute_bound() {
    let mut state = 0xC217_1CA1;
    let mut worst = 0.0f64;
    for _ in 0..400_000 {
        let eta = (0.05 + 0.95 * uniform(&mut state)) as f32;
        let critical = (1.0 - (eta as f64).powi(2)).sqrt();
        let c = (critical * (1.0 + (uniform(&mut state) - 0.5) * 1e-4)) as f32;
        let want = fresnel_dielectric::<f64>(c as f64, eta as f64);
        worst = worst.max((fresnel_dielectric::<f32>(c, eta) as f64 - want).abs());
    }
    println!("near the critical angle: {worst:.2e} absolute");
    assert!(worst <= CRITICAL_ANGLE_ABS, "{worst}");
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn dielectric_meets_its_limits_and_is_the_same_from_either_side(c in 0.0..=1.0f64, eta in 0.05..5.0f64) {
        let f = fresnel_dielectric::<f64>(c, eta);
        prop_assert!((0.0..=1.0).contains(&f), "F({c}, {eta}) = {f}");
        // Normal incidence: ((η − 1)/(η + 1))², from either side.
        let f0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
        prop_assert!((fresnel_dielectric::<f64>(1.0, eta) - f0).abs() < 1e-15);
        if eta > 1.0 {
            prop_assert!((fresnel_dielectric::<f64>(1.0, eta) - f0_from_ior::<f64>(eta)).abs() < 1e-15);
        }
        // Grazing incidence reflects everything, except at η = 1 (no interface).
        if (eta - 1.0).abs() > 1e-9 {
            prop_assert!((fresnel_dielectric::<f64>(0.0, eta) - 1.0).abs() < 1e-12);
        }
        // Snell's law gives the transmitted cosine; seen from the far side, with 1/η, the
        // interface reflects the same share (Stokes relations).
        // From the far side the incidence lies c² (relative) from its critical angle, where
        // F's square root amplifies the rounding of c_t even in f64: c > 0.05 keeps the two
        // within 1e-10.
        let sin2_t = (1.0 - c * c) / (eta * eta);
        if sin2_t < 1.0 && c > 0.05 {
            let c_t = (1.0 - sin2_t).sqrt();
            let back = fresnel_dielectric::<f64>(c_t, 1.0 / eta);
            prop_assert!((f - back).abs() < 1e-10, "F = {f} from the near side, {back} from the far side");
        } else if sin2_t > 1.0 {
            prop_assert_eq!(f, 1.0, "total internal reflection at c = {}, η = {}", c, eta);
        }
    }

    #[test]
    fn conductor_has_its_closed_form_at_normal_incidence_and_is_the_dielectric_at_k_0(c in 0.0..=1.0f64, eta in 0.05..5.0f64, k in 0.0..10.0f64) {
        let f = fresnel_conductor::<f64>(c, DVec3::splat(eta), DVec3::splat(k)).x;
        prop_assert!((0.0..=1.0 + 1e-15).contains(&f), "F = {f}");
        let normal = fresnel_conductor::<f64>(1.0, DVec3::splat(eta), DVec3::splat(k)).x;
        let closed = ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
        prop_assert!((normal - closed).abs() < 1e-14, "{normal} against {closed}");
        let dielectric = fresnel_conductor::<f64>(c, DVec3::splat(eta), DVec3::ZERO).x;
        prop_assert!((dielectric - fresnel_dielectric::<f64>(c, eta)).abs() < 1e-12);
        // Each channel on its own.
        let rgb = fresnel_conductor::<f64>(c, DVec3::new(eta, 1.5, 0.2), DVec3::new(k, 0.0, 3.0));
        prop_assert_eq!(rgb.x, f);
        prop_assert!((rgb.y - fresnel_dielectric::<f64>(c, 1.5)).abs() < 1e-12);
    }

    #[test]
    fn f82_tint_meets_its_tint_at_one_seventh(f0 in 0.0..=1.0f64, tint in 0.0..=1.0f64, mu in 0.0..=1.0f64) {
        let f = |m: f64, t: f64| fresnel_f82_tint::<f64>(m, DVec3::splat(f0), DVec3::splat(t)).x;
        let schlick = |m: f64| fresnel_schlick::<f64>(DVec3::splat(f0), m).x;
        prop_assert!((f(1.0 / 7.0, tint) - (tint * schlick(1.0 / 7.0))).abs() < 1e-15);
        prop_assert!((f(mu, 1.0) - schlick(mu)).abs() < 1e-15, "a tint of 1 is Schlick's curve");
        prop_assert!((f(1.0, tint) - f0).abs() < 1e-15);
        prop_assert!((f(0.0, tint) - 1.0).abs() < 1e-15);
        prop_assert!((0.0..=1.0).contains(&f(mu, tint)));
        // A darker tint never brightens.
        prop_assert!(f(mu, tint * 0.5) <= f(mu, tint) + 1e-15);
    }
}

/// The cosine-weighted average 2 ∫ F(μ) μ dμ by 5-point Gauss-Legendre quadrature on 64
/// panels.
fn hemispherical_average(f: impl Fn(f64) -> f64) -> f64 {
    let breaks: Vec<f64> = (0..=64).map(|p| p as f64 / 64.0).collect();
    integrate_panels(&breaks, &gauss_legendre(5), |mu| 2.0 * f(mu) * mu)
}

#[test]
fn f82_tint_average_is_hoffmans_closed_form() {
    // r + (1 − r)/21 − b/126 (the cosine-weighted average of F_s − b μ (1 − μ)⁶), where no
    // clamping occurs: metals' f0 and tints.
    for (f0, tint) in [(0.95, 0.9), (0.56, 0.7), (0.9, 0.5), (0.5, 0.6)] {
        let mu_bar: f64 = 1.0 / 7.0;
        let schlick_bar = f0 + (1.0 - f0) * (1.0 - mu_bar).powi(5);
        let b = schlick_bar * (1.0 - tint) / (mu_bar * (1.0 - mu_bar).powi(6));
        let closed = f0 + (1.0 - f0) / 21.0 - b / 126.0;
        let quad = hemispherical_average(|mu| {
            fresnel_f82_tint::<f64>(mu, DVec3::splat(f0), DVec3::splat(tint)).x
        });
        assert_abs_diff_eq!(quad, closed, epsilon = 1e-12);
    }
}

#[test]
fn schlicks_error_on_glass_is_measured() {
    // Schlick's curve from f0 = f0_from_ior(1.5) = 0.04 against the exact reflectance of
    // glass: the largest error over the hemisphere, and its cosine-weighted average.
    let f0 = DVec3::splat(f0_from_ior::<f64>(DEFAULT_IOR));
    let mut worst: (f64, f64) = (0.0, 0.0);
    for i in 0..=10_000 {
        let c = i as f64 / 10_000.0;
        let e = fresnel_schlick::<f64>(f0, c).x - fresnel_dielectric::<f64>(c, DEFAULT_IOR);
        if e.abs() > worst.0.abs() {
            worst = (e, c);
        }
    }
    let mean_exact = hemispherical_average(|c| fresnel_dielectric::<f64>(c, DEFAULT_IOR));
    let mean_schlick = hemispherical_average(|c| fresnel_schlick::<f64>(f0, c).x);
    println!(
        "glass: Schlick's largest error {:+.4} at cos θ = {:.3}; hemispherical albedo {:.5} exact, {:.5} Schlick",
        worst.0, worst.1, mean_exact, mean_schlick
    );
    // The exact albedo of glass in air is 0.0918 (Born and Wolf); Schlick's is
    // f0 + (1 − f0)/21 = 0.0857.
    assert_abs_diff_eq!(mean_exact, 0.0918, epsilon = 1e-4);
    assert_abs_diff_eq!(mean_schlick, 0.04 + 0.96 / 21.0, epsilon = 1e-12);
    assert!(worst.0.abs() > 1e-3 && worst.0.abs() < 0.05, "{worst:?}");
}

#[test]
fn dielectric_f0_defaults_to_glass() {
    let f0 = dielectric_f0::<f64>(DEFAULT_IOR, DVec3::ONE, 1.0);
    assert_abs_diff_eq!(f0.x, 0.04, epsilon = 1e-15);
    // A specular colour of 25 lifts glass to a mirror, and no further.
    assert_eq!(
        dielectric_f0::<f64>(DEFAULT_IOR, DVec3::splat(30.0), 0.5),
        DVec3::splat(0.5)
    );
    assert_eq!(
        dielectric_f0::<f64>(DEFAULT_IOR, DVec3::ONE, 0.0),
        DVec3::ZERO
    );
}
