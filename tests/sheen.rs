//! The sheen lobe's physics: the Charlie Λ fit is continuous where its two branches meet and
//! falls from grazing to the normal; against Λ from its definition (the projected area, by
//! quadrature) it holds at α = 1 and departs towards small α; its G lies in (0, 1]; both
//! visibilities are reciprocal; and what the Charlie lobe reflects with each visibility, by
//! quadrature over the hemisphere: no more than it receives from sheen roughness 0.3 with
//! the Smith form, more below it and with Neubelt's at grazing views.

mod common;

use common::directional_albedo;
use refshade::brdf::d_charlie;
use refshade::sheen::*;
use refshade::Alpha;

#[test]
fn lambda_is_continuous_at_one_half_and_falls_towards_the_normal() {
    for alpha in [0.045 * 0.045, 0.1, 0.5, 1.0] {
        let a = Alpha(alpha);
        let below = lambda_sheen::<f64>(0.5 - 1e-12, a);
        let above = lambda_sheen::<f64>(0.5, a);
        assert!(
            (below - above).abs() <= 1e-9 * above,
            "α {alpha}: {below} {above}"
        );
        let mut last = f64::INFINITY;
        for i in 0..=1000 {
            let l = lambda_sheen::<f64>(i as f64 / 1000.0, a);
            assert!(
                l > 0.0 && l <= last,
                "α {alpha}: Λ rises at {}",
                i as f64 / 1000.0
            );
            last = l;
        }
    }
}

#[test]
fn visibilities_are_reciprocal_and_g_lies_in_the_unit_interval() {
    for (nv, nl) in [(0.9, 0.2), (0.01, 0.7), (1.0, 1.0), (0.3, 0.3)] {
        for alpha in [0.01, 0.3, 1.0] {
            let v = v_sheen_charlie::<f64>(nv, nl, Alpha(alpha));
            let w = v_sheen_charlie::<f64>(nl, nv, Alpha(alpha));
            assert!((v - w).abs() <= 1e-15 * v, "{v} {w}");
            let g = v * 4.0 * nv * nl;
            assert!(g > 0.0 && g <= 1.0, "{g}");
        }
        let (a, b) = (v_neubelt::<f64>(nv, nl), v_neubelt::<f64>(nl, nv));
        assert!((a - b).abs() <= 1e-15 * a, "{a} {b}");
    }
}

/// The Charlie lobe's largest directional albedo with visibility `v`, over roughness and
/// views: (albedo, roughness, n·v).
fn largest_albedo(roughnesses: &[f64], v: impl Fn(f64, f64, f64) -> f64) -> (f64, f64, f64) {
    let mut worst = (0.0f64, 0.0, 0.0);
    for &roughness in roughnesses {
        let alpha = roughness * roughness;
        for n_dot_v in [1.0, 0.7, 0.3, 0.1, 0.02] {
            // The lobe's width is that of sin θ_h, wide for every α: a GGX width of 1
            // resolves it.
            let e = directional_albedo(n_dot_v, 1.0, |c| {
                d_charlie::<f64>(c.n_dot_h, Alpha(alpha)) * v(c.n_dot_v, c.n_dot_l, alpha)
            });
            if e > worst.0 {
                worst = (e, roughness, n_dot_v);
            }
        }
    }
    worst
}

#[test]
fn the_charlie_lobe_with_its_smith_visibility_conserves_energy_above_roughness_0_3() {
    // From sheen roughness 0.3 up the lobe reflects at most 0.92 of what it receives; below,
    // the Λ fit's departure (charlie_lambda_fit_against_its_definition) leaves G too large,
    // and at roughness 0.045 the lobe returns 2.43 times it at n·v = 0.02.
    let worst = largest_albedo(&[0.3, 0.6, 1.0], |nv, nl, alpha| {
        v_sheen_charlie::<f64>(nv, nl, Alpha(alpha))
    });
    println!(
        "Charlie V from roughness 0.3: largest albedo {:.5} at roughness {}, n·v {}",
        worst.0, worst.1, worst.2
    );
    assert!(worst.0 <= 1.0, "{worst:?}");
    let smooth = largest_albedo(&[0.045], |nv, nl, alpha| {
        v_sheen_charlie::<f64>(nv, nl, Alpha(alpha))
    });
    println!(
        "Charlie V at roughness 0.045: largest albedo {:.5} at n·v {}",
        smooth.0, smooth.2
    );
    assert!(smooth.0 > 2.0, "{smooth:?}");
}

#[test]
fn neubelts_visibility_overshoots_at_grazing_views() {
    // Ashikhmin and Premože's V has no masking: at n·v = 0.02 under the smoothest sheen the
    // lobe returns 4.1 times what it receives (glTF-Sample-Viewer clamps that V to 1).
    let worst = largest_albedo(&[0.045, 0.3, 0.6, 1.0], |nv, nl, _| {
        v_neubelt::<f64>(nv, nl)
    });
    println!(
        "Neubelt V: largest albedo {:.5} at roughness {}, n·v {}",
        worst.0, worst.1, worst.2
    );
    assert!(worst.0 > 4.0 && worst.0 < 4.2, "{worst:?}");
    assert_eq!((worst.1, worst.2), (0.045, 0.02));
}

/// Smith's Λ of the Charlie distribution from its definition, by quadrature over half
/// vectors: ∫ D(h) ⟨v·h⟩ dω_h = (1 + Λ(v)) n·v (the projected area of the microsurface).
fn lambda_by_quadrature(mu: f64, alpha: f64) -> f64 {
    use std::f64::consts::PI;
    let v = [(1.0 - mu * mu).sqrt(), 0.0, mu];
    let (nt, np) = (2048, 256);
    let mut sum = 0.0;
    for i in 0..nt {
        let theta = (i as f64 + 0.5) / nt as f64 * PI / 2.0;
        for j in 0..np {
            let phi = (j as f64 + 0.5) / np as f64 * 2.0 * PI;
            let h = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            let vh = (v[0] * h[0] + v[2] * h[2]).max(0.0);
            sum += d_charlie::<f64>(h[2], Alpha(alpha)) * vh * theta.sin();
        }
    }
    sum * (PI / 2.0 / nt as f64) * (2.0 * PI / np as f64) / mu - 1.0
}

#[test]
fn charlie_lambda_fit_against_its_definition() {
    // At α = 1 the fit is within 6% of Λ from its definition; towards small α it departs
    // (the definition's Λ grows without bound as the normals turn horizontal, the fit's
    // α = 0 end is finite): 14-20% high at α = 0.25, 5 times low at α = 0.045².
    for mu in [0.02, 0.1, 0.3, 0.7, 0.95] {
        let ratio =
            |alpha: f64| lambda_sheen::<f64>(mu, Alpha(alpha)) / lambda_by_quadrature(mu, alpha);
        let (smooth, mid, rough) = (ratio(0.045 * 0.045), ratio(0.25), ratio(1.0));
        println!("n·v {mu}: fit / definition {smooth:.3} at α = 0.002, {mid:.3} at 0.25, {rough:.3} at 1");
        assert!((rough - 1.0).abs() < 0.06, "{rough}");
        assert!(smooth < 0.2, "{smooth}");
    }
}

/// The sheen lobe's directional albedo by an independent quadrature: tests/common's
/// integrator over half vectors (the baker integrates over light directions).
fn sheen_albedo_by_half_vectors(n_dot_v: f64, roughness: f64) -> f64 {
    let alpha = roughness.max(0.045).powi(2);
    directional_albedo(n_dot_v, 1.0, |c| {
        d_charlie::<f64>(c.n_dot_h, Alpha(alpha))
            * v_sheen_charlie::<f64>(c.n_dot_v, c.n_dot_l, Alpha(alpha))
    })
}

#[test]
fn the_sheen_table_is_the_lobes_albedo() {
    use refshade::lut::SheenLut;
    let lut = SheenLut::bake(16, &|_| {}).unwrap();
    let (mut worst, mut worst_estimate, mut largest) = (0.0f64, 0.0f64, 0.0f64);
    for j in 0..16 {
        for i in 0..16 {
            let (nv, r) = ((i as f64 + 0.5) / 16.0, (j as f64 + 0.5) / 16.0);
            let reference = sheen_albedo_by_half_vectors(nv, r);
            let e = lut.get(i, j);
            worst = worst.max((e - reference).abs() / reference.max(1.0));
            worst_estimate = worst_estimate.max(lut.estimated_error[j * 16 + i]);
            largest = largest.max(e);
        }
    }
    println!("sheen table against half-vector quadrature: {worst:.2e} (estimate {worst_estimate:.2e}), largest E {largest:.4}");
    assert!(worst < 2e-6, "{worst}");
}

/// The sheen over a white Lambertian base, layered as KHR_materials_sheen does, in a white
/// furnace: c E(n·v) from the lobe plus the base's (1/π) · scaling(c, E(n·v), E(n·l)) over the
/// hemisphere. Since the scaling is at most 1 − c E(n·v), the stack returns at most 1 wherever
/// the lobe alone does (c E(n·v) ≤ 1); where the lobe exceeds 1 the base is gone and the
/// stack returns the lobe's excess. With E from the table (bilinear, 32² texels) the stack
/// keeps within 1 + c times the table's interpolation error at n·v.
#[test]
fn sheen_over_a_white_base_keeps_to_the_furnace() {
    use refshade::lut::{sheen_albedo_quadrature, SheenLut, SHEEN_QUADRATURE_ORDER};
    use refshade::quadrature::{gauss_legendre, integrate_panels};
    let lut = SheenLut::bake(32, &|_| {}).unwrap();
    let rule = gauss_legendre(12);
    let breaks = [0.0, 0.01, 0.05, 0.2, 0.5, 1.0];
    let exact = |mu: f64, r: f64| sheen_albedo_quadrature(mu, r, SHEEN_QUADRATURE_ORDER);
    let (mut worst_exact, mut worst_table, mut overshoot) = (0.0f64, 0.0f64, (0.0f64, 0.0, 0.0));
    for colour in [1.0, 0.6] {
        let c = glam::DVec3::new(colour, 0.3, 0.1);
        for r in [0.045, 0.1, 0.3, 0.5, 0.8, 1.0] {
            for nv in [1.0, 0.7, 0.4, 0.2, 0.05, 0.02] {
                // The lobe reflects its own albedo whatever the table says; the table only
                // scales the base.
                let lobe = colour * exact(nv, r);
                let stack = |albedo: &dyn Fn(f64) -> f64| {
                    let ev = albedo(nv);
                    let base = integrate_panels(&breaks, &rule, |mu_l| {
                        2.0 * mu_l * sheen_albedo_scaling::<f64>(c, ev, albedo(mu_l))
                    });
                    (lobe + base, lobe)
                };
                let (total, lobe) = stack(&|mu| exact(mu, r));
                if lobe <= 1.0 {
                    worst_exact = worst_exact.max(total - 1.0);
                    let (table_total, _) = stack(&|mu| lut.sample(mu, r));
                    worst_table = worst_table.max(table_total - 1.0);
                } else {
                    // Nothing is left beneath a lobe that returns more than it receives.
                    assert!((total - lobe).abs() < 1e-12, "{total} {lobe}");
                    if total > overshoot.0 {
                        overshoot = (total, r, nv);
                    }
                }
            }
        }
    }
    println!("sheen over white: {worst_exact:.1e} past 1 with the exact E, {worst_table:.1e} with the table's; where the lobe exceeds 1, {:.3} at roughness {}, n·v {}", overshoot.0, overshoot.1, overshoot.2);
    assert!(worst_exact <= 1e-12, "{worst_exact}");
    assert!(worst_table <= 3e-4, "{worst_table}");
}

#[test]
fn the_sheen_table_reads_as_a_clamped_bilinear_sampler() {
    use refshade::lut::SheenLut;
    let lut = SheenLut::bake(8, &|_| {}).unwrap();
    let centre = |i: usize| (i as f64 + 0.5) / 8.0;
    for j in 0..8 {
        for i in 0..8 {
            assert_eq!(lut.sample(centre(i), centre(j)), lut.get(i, j));
        }
    }
    // Past the outer centres the edge texels hold; halfway between two, their mean.
    assert_eq!(lut.sample(0.0, 1.0), lut.get(0, 7));
    assert_eq!(lut.sample(-3.0, f64::NAN), lut.get(0, 0));
    let mid = lut.sample((centre(2) + centre(3)) / 2.0, centre(5));
    assert!((mid - (lut.get(2, 5) + lut.get(3, 5)) / 2.0).abs() < 1e-15);
    assert!(SheenLut::bake(0, &|_| {}).is_err());
}
