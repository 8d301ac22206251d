//! docs/SPEC.md's hostile inputs through every catalogue function, in both precisions: every
//! finite input gives a finite result, and no NaN-free input gives a NaN.

use refshade::catalogue::{Precision, CATALOGUE};
use refshade::inputs;

fn check<T: Precision>(failures: &mut Vec<String>) {
    for entry in CATALOGUE {
        let batch = inputs::hostile(entry.args, 0xBAD_1A9u64, 4000);
        for i in 0..batch.len() {
            let (reals, uints) = batch.row(i);
            let values: Vec<T> = reals.iter().map(|x| T::lit(*x)).collect();
            let out = entry
                .eval_slices::<T>(&values, uints)
                .expect("rows match the entry");
            let out = &out[..entry.output.len()];
            let finite_in = values.iter().all(|v| v.is_finite());
            let nan_free_in = !values.iter().any(|v| v.is_nan());
            if (finite_in && !out.iter().all(|v| v.is_finite()))
                || (nan_free_in && out.iter().any(|v| v.is_nan()))
            {
                failures.push(format!(
                    "{} ({}): {:?} {:?} -> {:?}",
                    entry.name,
                    std::any::type_name::<T>(),
                    reals,
                    uints,
                    out
                ));
            }
        }
    }
}

#[test]
fn hostile_inputs_give_finite_results() {
    let mut failures = Vec::new();
    check::<f32>(&mut failures);
    check::<f64>(&mut failures);
    let shown: Vec<&String> = failures.iter().take(20).collect();
    assert!(
        failures.is_empty(),
        "{} hostile rows broke the promise:\n{:#?}",
        failures.len(),
        shown
    );
}

#[test]
fn hostile_table_covers_spec_values() {
    // docs/SPEC.md's table: roughness 0, 1e-4, 0.045, 1; cosines -1e-3, 0, 1e-6, 1, 1 + 1 ulp;
    // f0 of 0 and 1; NaN, ±∞, 1e30.
    use refshade::catalogue::Domain;
    for v in [0.0, 1e-4, 0.045, 1.0] {
        assert!(Domain::Roughness.edges().contains(&v));
    }
    let hostile = Domain::Cosine.hostile();
    for v in [
        -1e-3,
        0.0,
        1e-6,
        1.0,
        1.0 + f32::EPSILON as f64,
        1e30,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        assert!(hostile.contains(&v), "{v}");
    }
    assert!(hostile.iter().any(|v| v.is_nan()));
    for v in [0.0, 1.0] {
        assert!(Domain::Reflectance.edges().contains(&v));
    }
}

#[test]
fn hostile_values_test_the_clamps_and_the_cap() {
    use refshade::catalogue::Domain;
    // ±2 is out of range and well-conditioned; 1e19 is past the 1e18 radiance cap with a
    // square that is still a finite f32. Directions and derivatives do not take 1e19: a
    // product of two such vectors overflows.
    for d in [Domain::Cosine, Domain::Radiance, Domain::ShCoefficient] {
        for v in [2.0, -2.0, 1e19] {
            assert!(d.hostile().contains(&v), "{d:?} {v}");
        }
    }
    assert!((1e19f32 * 1e19f32).is_finite());
    assert!(!Domain::Direction.hostile().contains(&1e19));
    assert!(Domain::Direction.hostile().contains(&2.0));
}

#[test]
fn hostile_rows_vary_one_slot_around_an_interior_point() {
    // The middle base of the hostile table is not an edge: at α = 1e-8 (an edge of α) the
    // visible-normal sampler returns the normal whatever ξ is, which hid a removed clamp of ξ.
    let entry = refshade::catalogue::find("importance_sample_ggx_visible").unwrap();
    let batch = inputs::hostile(entry.args, 1, 0);
    let (lo, hi) = entry.args[2].range();
    let interior = (lo + 0.625 * (hi - lo)) as f32 as f64;
    let rows: Vec<&[f64]> = (0..batch.len()).map(|i| batch.row(i).0).collect();
    assert!(
        rows.iter()
            .any(|r| r[0] == -1e-3f32 as f64 && r[1] > 0.0 && r[5] == interior),
        "no row with ξ.x = -1e-3 at an interior α"
    );
}

#[test]
fn sh_coefficients_past_the_cap_keep_the_constant_band_s_weight() {
    // A uniform radiance of 1e34 projects to L00 = 1e34 √(4π) and rounding noise of about
    // 1e27 in the other bands. Clamping each coefficient to the 1e18 cap on its own gave the
    // noise the constant band's weight (an irradiance of -2.6e17 upwards); scaled together,
    // the constant band is the cap and E = π Y00 · 1e18 in every direction.
    use glam::DVec3;
    use refshade::ibl::sh9_irradiance;
    let l00 = 1e34 * (4.0 * std::f64::consts::PI).sqrt();
    let noise = [1e27, -1e27, 1e27, -1e27, 1e27, -1e27, 1e27, -1e27];
    let c = |x: f64| DVec3::splat(x);
    let want = std::f64::consts::PI * 0.28209479177387814 * 1e18;
    for n in [DVec3::Y, DVec3::X, -DVec3::Z, DVec3::new(0.6, -0.8, 0.0)] {
        let e = sh9_irradiance::<f64>(
            n,
            c(l00),
            c(noise[0]),
            c(noise[1]),
            c(noise[2]),
            c(noise[3]),
            c(noise[4]),
            c(noise[5]),
            c(noise[6]),
            c(noise[7]),
        );
        assert!((e.x / want - 1.0).abs() < 1e-6, "{n}: {e}");
        let f = sh9_irradiance::<f32>(
            n.as_vec3(),
            glam::Vec3::splat(l00 as f32),
            glam::Vec3::splat(1e27),
            glam::Vec3::splat(-1e27),
            glam::Vec3::splat(1e27),
            glam::Vec3::splat(-1e27),
            glam::Vec3::splat(1e27),
            glam::Vec3::splat(-1e27),
            glam::Vec3::splat(1e27),
            glam::Vec3::splat(-1e27),
        );
        assert!((f.x as f64 / want - 1.0).abs() < 1e-5, "{n}: {f}");
    }
}

#[test]
fn perturbed_normals_have_unit_length_for_any_finite_nonzero_n() {
    // n = 1e20 x overflowed the frame in f32 and the fallback returned n as it was.
    use refshade::normal::{perturb_normal, perturb_normal_tangent, GreenConvention};
    for scale in [1e-30f32, 1e-6, 1.0, 1e20, 3e38] {
        for n in [glam::Vec3::X, glam::Vec3::new(0.6, 0.0, -0.8)] {
            let n = n * scale;
            let texel = glam::Vec3::new(0.5, 0.5, 1.0);
            let a = perturb_normal::<f32>(
                n,
                glam::Vec3::X,
                glam::Vec3::Y,
                glam::Vec2::X,
                glam::Vec2::Y,
                texel,
                GreenConvention::OpenGl,
            );
            let b = perturb_normal_tangent::<f32>(
                n,
                glam::Vec3::Y,
                1.0,
                texel,
                GreenConvention::OpenGl,
            );
            for v in [a, b] {
                assert!((v.length() - 1.0).abs() < 1e-6, "{n}: {v}");
            }
        }
    }
}
