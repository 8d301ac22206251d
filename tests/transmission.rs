//! Transmission's physics: the refracted direction obeys Snell's law (in the plane of v and n,
//! sin θ_t = sin θ_i / η, into the surface), reflects totally past the critical angle, and
//! retraces itself from the far side; a thin wall's transmission and reflection together
//! return no more than they receive (quadrature over the hemisphere); Beer-Lambert
//! attenuation multiplies over distances and meets its colour at its distance.

mod common;

use common::{d_ggx, directional_albedo, schlick, v_correlated};
use glam::DVec3;
use proptest::prelude::*;
use refshade::transmission::*;
use refshade::Roughness;

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn refraction_obeys_snells_law(theta in 0.0..std::f64::consts::FRAC_PI_2, phi in 0.0..std::f64::consts::TAU, eta in 0.2..5.0f64) {
        let v = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let n = DVec3::Z;
        let t = refraction_direction::<f64>(v, n, eta);
        if theta.sin() > eta {
            prop_assert_eq!(t, DVec3::ZERO, "total internal reflection at θ {}, η {}", theta, eta);
        } else if eta - theta.sin() > 1e-9 {
            prop_assert!((t.length() - 1.0).abs() < 1e-12);
            prop_assert!(t.z < 0.0, "into the surface: {t}");
            prop_assert!(v.cross(n).dot(t).abs() < 1e-12, "in the plane of v and n");
            let sin_t = t.cross(n).length();
            prop_assert!((sin_t * eta - theta.sin()).abs() < 1e-12, "sin θ_t η = {} against sin θ_i = {}", sin_t * eta, theta.sin());
            // Seen from the far side (the view along t, the normal −n, the ratio 1/η), the ray
            // retraces v.
            let back = refraction_direction::<f64>(t, -n, 1.0 / eta);
            prop_assert!((back - v).length() < 1e-9, "{back} against {v}");
        }
    }

    #[test]
    fn attenuation_multiplies_over_distances(c in 0.0..=1.0f64, d_att in 0.01..10.0f64, d1 in 0.0..20.0f64, d2 in 0.0..20.0f64) {
        let colour = DVec3::new(c, 0.5, 1.0);
        let t = |d: f64| volume_attenuation::<f64>(colour, d_att, d);
        let (a, b, ab) = (t(d1), t(d2), t(d1 + d2));
        prop_assert!((ab - a * b).abs().max_element() <= 1e-12, "{ab} against {}", a * b);
        prop_assert!((t(d_att) - colour).abs().max_element() <= 1e-12);
        prop_assert_eq!(t(0.0), DVec3::ONE);
        prop_assert_eq!(volume_attenuation::<f64>(colour, f64::INFINITY, d1), DVec3::ONE);
        prop_assert!(ab.cmple(a + DVec3::splat(1e-15)).all(), "attenuation grows with distance");
    }
}

/// The largest albedo of a thin wall of each ior: reflection (GGX at α, Schlick's F from f0)
/// plus transmission (the mirrored lobe at α_t, weighted by 1 − F) of white light, over
/// roughness and views: (albedo, roughness, n·v).
fn thin_wall_albedo(ior: f64) -> (f64, f64, f64) {
    let f0 = ((ior - 1.0) / (ior + 1.0)).powi(2);
    let mut worst = (0.0f64, 0.0, 0.0);
    for roughness in [0.1f64, 0.3, 0.6, 1.0] {
        let alpha = roughness * roughness;
        let alpha_t = (alpha * (2.0 * (ior - 1.0)).clamp(0.0, 1.0)).max(1e-8);
        for n_dot_v in [1.0, 0.7, 0.3, 0.1] {
            let reflected = directional_albedo(n_dot_v, alpha, |c| {
                d_ggx(c.n_dot_h, alpha)
                    * v_correlated(c.n_dot_v, c.n_dot_l, alpha)
                    * schlick(f0, 1.0, c.v_dot_h)
            });
            let transmitted = directional_albedo(n_dot_v, alpha_t, |c| {
                specular_transmission_thin::<f64>(
                    DVec3::ONE,
                    DVec3::splat(f0),
                    c.n_dot_v,
                    c.n_dot_l,
                    c.n_dot_h,
                    c.v_dot_h,
                    Roughness(roughness),
                    ior,
                )
                .x
            });
            if reflected + transmitted > worst.0 {
                worst = (reflected + transmitted, roughness, n_dot_v);
            }
        }
    }
    worst
}

#[test]
fn a_thin_wall_returns_no_more_than_it_receives_unless_its_roughness_is_narrowed() {
    // From ior 1.5 up the two lobes share one roughness and the wall keeps within 1. Below,
    // the sample viewer's α_t = α clamp(2 ior − 2, 0, 1) narrows the transmission lobe, whose
    // 1 − F is then taken at half vectors nearer v than the reflection's F: at ior 1.05 the
    // wall returns up to 1.0011 of the light (at 1.33, 0.99996).
    for ior in [1.5, 2.4] {
        let worst = thin_wall_albedo(ior);
        println!(
            "ior {ior}: largest albedo {:.5} at roughness {}, n·v {}",
            worst.0, worst.1, worst.2
        );
        assert!(worst.0 <= 1.0, "ior {ior}: {worst:?}");
    }
    for ior in [1.05, 1.33] {
        let worst = thin_wall_albedo(ior);
        println!(
            "ior {ior}: largest albedo {:.5} at roughness {}, n·v {}",
            worst.0, worst.1, worst.2
        );
        assert!(worst.0 <= 1.0015, "ior {ior}: {worst:?}");
    }
}
