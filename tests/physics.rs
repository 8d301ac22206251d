//! Property tests of the physics: energy conservation, reciprocity, normalisation, bounds,
//! monotonicity, the sRGB round trip, and goodness of fit of the GGX samplers.
//!
//! Integrals are f64 product Gauss-Legendre quadrature (tests/common), accurate to about
//! 1e-9 on these integrands, so the stated tolerances are the physics' own.

mod common;

use approx::assert_abs_diff_eq;
use std::f64::consts::PI;

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use refshade::brdf::*;
use refshade::color::*;
use refshade::ibl::*;
use refshade::inputs::SplitMix64;
use refshade::tonemap::*;
use refshade::{Alpha, Roughness};

/// Allowance on a directional albedo for quadrature error.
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

/// A unit direction in the upper hemisphere with cos θ ≥ `min_cos`.
fn direction(min_cos: f64) -> impl Strategy<Value = DVec3> {
    (min_cos..=1.0f64, 0.0..(2.0 * PI)).prop_map(|(c, phi)| {
        let s = (1.0 - c * c).max(0.0).sqrt();
        DVec3::new(s * phi.cos(), s * phi.sin(), c)
    })
}

/// The cosines of a pair (v, l) about the normal z, in docs/SPEC.md's names.
fn cosines(v: DVec3, l: DVec3) -> (f64, f64, f64, f64) {
    let h = (v + l).normalize();
    (v.z, l.z, h.z, v.dot(h))
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn metallic_roughness_brdf_conserves_energy(n_dot_v in 0.01..=1.0f64, metallic in 0.0..=1.0f64, r in 0.0..=1.0f64, base in 0.0..=MAX_CONSERVING_BASE_COLOUR) {
        let albedo = common::directional_albedo(n_dot_v, (r * r).max(0.045 * 0.045), |c| {
            brdf_metallic_roughness::<f64>(DVec3::splat(base), metallic, Roughness(r), c.n_dot_v, c.n_dot_l, c.n_dot_h, c.v_dot_h).x
        });
        prop_assert!(albedo <= 1.0 + QUADRATURE_TOLERANCE, "albedo {albedo}");
        prop_assert!(albedo > 0.0 || base == 0.0);
    }

    #[test]
    fn specular_lobes_with_unit_fresnel_conserve_energy(n_dot_v in 0.01..=1.0f64, r in 0.0..=1.0f64) {
        // F = 1 (f0 = 1): what remains is D G / (4 n·v n·l), for both geometry terms.
        let schlick = common::directional_albedo(n_dot_v, (r * r).max(0.045 * 0.045), |c| {
            specular_cook_torrance::<f64>(DVec3::ONE, c.n_dot_v, c.n_dot_l, c.n_dot_h, c.v_dot_h, Roughness(r)).x
        });
        let alpha = Alpha((r * r).max(0.045 * 0.045));
        let correlated = common::directional_albedo(n_dot_v, alpha.0, |c| {
            d_ggx(c.n_dot_h, alpha) * v_smith_ggx_correlated(c.n_dot_v, c.n_dot_l, alpha)
        });
        prop_assert!(schlick <= 1.0 + QUADRATURE_TOLERANCE, "Schlick-GGX lobe {schlick}");
        prop_assert!(correlated <= 1.0 + QUADRATURE_TOLERANCE, "height-correlated lobe {correlated}");
    }

    #[test]
    fn brdfs_are_reciprocal(v in direction(1e-3), l in direction(1e-3), r in 0.0..=1.0f64, metallic in 0.0..=1.0f64, f0 in 0.0..=1.0f64) {
        let (nv, nl, nh, vh) = cosines(v, l);
        let close = |a: DVec3, b: DVec3| (a - b).abs().max_element() <= 1e-12 * a.abs().max_element().max(1e-300);
        let albedo = DVec3::new(0.9, 0.5, 0.1);
        let f0 = DVec3::splat(f0);
        prop_assert!(close(diffuse_lambert::<f64>(albedo), diffuse_lambert::<f64>(albedo)));
        prop_assert!(close(
            diffuse_burley::<f64>(albedo, nv, nl, vh, Roughness(r)),
            diffuse_burley::<f64>(albedo, nl, nv, vh, Roughness(r))
        ));
        prop_assert!(close(
            specular_cook_torrance::<f64>(f0, nv, nl, nh, vh, Roughness(r)),
            specular_cook_torrance::<f64>(f0, nl, nv, nh, vh, Roughness(r))
        ));
        let alpha = Roughness(r).alpha();
        let correlated = |a: f64, b: f64| fresnel_schlick::<f64>(f0, vh) * d_ggx(nh, alpha) * v_smith_ggx_correlated(a, b, alpha);
        prop_assert!(close(correlated(nv, nl), correlated(nl, nv)));
        prop_assert!(close(
            brdf_metallic_roughness::<f64>(albedo, metallic, Roughness(r), nv, nl, nh, vh),
            brdf_metallic_roughness::<f64>(albedo, metallic, Roughness(r), nl, nv, nh, vh)
        ));
    }

    #[test]
    fn charlie_sheen_is_normalised(alpha in 0.002..=1.0f64) {
        // ∫ D(h) (n·h) dω_h = 1 [Estevez and Kulla 2017]: the lobe sin^(1/α) θ peaks at the
        // horizon, so the panels are even in θ and fine enough for its width √α there.
        let rule = common::gauss_legendre(24);
        let breaks: Vec<f64> = (0..=64).map(|i| PI / 2.0 * i as f64 / 64.0).collect();
        let total = 2.0 * PI * common::integrate_panels(&breaks, &rule, |t| {
            d_charlie(t.cos(), Alpha(alpha)) * t.cos() * t.sin()
        });
        prop_assert!((total - 1.0).abs() < 1e-9, "∫ D cos = {total}");
    }

    #[test]
    fn ggx_is_normalised_and_smith_lambda_matches_its_projected_area(alpha in 0.002..=1.0f64, n_dot_v in 0.05..=1.0f64) {
        let alpha = Alpha(alpha);
        let rule = common::gauss_legendre(24);
        // ∫ D(h) (n·h) dω_h = 1 over the hemisphere.
        let total = 2.0 * PI * common::integrate_panels(&common::theta_breaks(alpha.0), &rule, |t| {
            d_ggx(t.cos(), alpha) * t.cos() * t.sin()
        });
        prop_assert!((total - 1.0).abs() < 1e-9, "∫ D cos = {total}");
        // Smith's projected-area identity: ∫ G1(v) max(0, v·h) D(h) dω_h = n·v, with
        // G1 = 1 / (1 + Λ(n·v)) [Heitz 2014, eq. 20].
        let v = DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
        let g1 = 1.0 / (1.0 + lambda_ggx(n_dot_v, alpha));
        let phi_rule = common::gauss_legendre(32);
        let phi_breaks: Vec<f64> = (0..=8).map(|i| PI * i as f64 / 8.0).collect();
        let projected = 2.0 * common::integrate_panels(&common::theta_breaks(alpha.0), &rule, |t| {
            let (st, ct) = t.sin_cos();
            st * common::integrate_panels(&phi_breaks, &phi_rule, |phi| {
                let h = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                d_ggx(ct, alpha) * v.dot(h).max(0.0)
            })
        }) * g1;
        prop_assert!((projected - n_dot_v).abs() < 2e-5, "{projected} vs n·v {n_dot_v}");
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
        let vector: [(&str, Colour); 2] = [("aces_hill", aces_hill::<f64>), ("khr_pbr_neutral", khr_pbr_neutral::<f64>)];
        let rgb = DVec3::new(tint.0, tint.1, tint.2) * grey;
        for (name, f) in vector {
            let (a, b) = (f(rgb), f(rgb * scale));
            prop_assert!(a.min_element() >= 0.0 && a.max_element() <= 1.0, "{name}({rgb}) = {a}");
            prop_assert!(b.cmpge(a - DVec3::splat(1e-12)).all(), "{name} falls from {rgb} to {}: {a} then {b}", rgb * scale);
            let (g1, g2) = (f(DVec3::splat(x)), f(DVec3::splat(y)));
            prop_assert!(g2.cmpge(g1 - DVec3::splat(1e-12)).all(), "{name} falls along grey");
        }
    }
}

#[test]
fn metallic_roughness_brdf_conserves_energy_on_a_sweep_through_its_worst_cases() {
    // The random cases above, plus a deterministic sweep through grazing n·v, low roughness
    // and dielectrics, where the model comes closest to 1.
    for n_dot_v in [0.02, 0.1, 0.175, 0.3, 0.5, 0.8, 1.0] {
        for r in [0.0f64, 0.1, 0.3, 0.6, 1.0] {
            for metallic in [0.0, 0.25, 1.0] {
                let albedo = common::directional_albedo(n_dot_v, (r * r).max(0.045 * 0.045), |c| {
                    let base = DVec3::splat(MAX_CONSERVING_BASE_COLOUR);
                    brdf_metallic_roughness::<f64>(
                        base,
                        metallic,
                        Roughness(r),
                        c.n_dot_v,
                        c.n_dot_l,
                        c.n_dot_h,
                        c.v_dot_h,
                    )
                    .x
                });
                assert!(
                    albedo <= 1.0 + QUADRATURE_TOLERANCE,
                    "n·v {n_dot_v} r {r} metallic {metallic}: {albedo}"
                );
            }
        }
    }
}

#[test]
fn karis_model_overshoots_for_white_dielectrics_near_grazing() {
    // A known property of docs/SPEC.md's model, pinned so that a change to it is noticed: the
    // worst case over n·v and r is n·v ≈ 0.175 at the smallest roughness.
    let albedo = |base: f64| {
        common::directional_albedo(0.175, 0.045 * 0.045, |c| {
            brdf_metallic_roughness::<f64>(
                DVec3::splat(base),
                0.0,
                Roughness(0.0),
                c.n_dot_v,
                c.n_dot_l,
                c.n_dot_h,
                c.v_dot_h,
            )
            .x
        })
    };
    let white = albedo(1.0);
    assert!(white > 1.09 && white < 1.095, "{white}");
    assert!(albedo(MAX_CONSERVING_BASE_COLOUR) < 1.0);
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

/// The upper tail of χ² with `dof` degrees of freedom at probability 1e-4, by the
/// Wilson-Hilferty approximation.
fn chi_square_critical(dof: f64) -> f64 {
    let z = 3.719; // one-sided normal quantile of 1e-4
    let a = 2.0 / (9.0 * dof);
    dof * (1.0 - a + z * a.sqrt()).powi(3)
}

/// Pearson's χ² of observed counts against expected probabilities, pooling the bins whose
/// expected count is below 5 into one; returns (statistic, degrees of freedom).
fn chi_square(observed: &[u64], expected_probability: &[f64], samples: u64) -> (f64, f64) {
    let (mut chi2, mut dof) = (0.0, 0.0);
    let (mut pooled_o, mut pooled_e) = (0.0, 0.0);
    for (o, p) in observed.iter().zip(expected_probability) {
        let e = p * samples as f64;
        if e < 5.0 {
            pooled_o += *o as f64;
            pooled_e += e;
        } else {
            chi2 += (*o as f64 - e).powi(2) / e;
            dof += 1.0;
        }
    }
    if pooled_e >= 5.0 {
        chi2 += (pooled_o - pooled_e).powi(2) / pooled_e;
        dof += 1.0;
    }
    (chi2, dof - 1.0)
}

const THETA_BINS: usize = 16;
const PHI_BINS: usize = 16;

/// Bin edges in θ_h at equal GGX probability, from the closed-form CDF
/// P(θ_h ≤ θ) = tan²θ / (α² + tan²θ), inverted: tan²θ = α² P / (1 − P).
fn ggx_theta_edges(alpha: f64) -> Vec<f64> {
    (0..=THETA_BINS)
        .map(|i| {
            let p = i as f64 / THETA_BINS as f64;
            if i == THETA_BINS {
                PI / 2.0
            } else {
                (alpha * (p / (1.0 - p)).sqrt()).atan()
            }
        })
        .collect()
}

fn bin_of(h: DVec3, theta_edges: &[f64]) -> usize {
    let theta = h.z.clamp(-1.0, 1.0).acos();
    let t = theta_edges
        .partition_point(|e| *e <= theta)
        .clamp(1, THETA_BINS)
        - 1;
    let phi = h.y.atan2(h.x).rem_euclid(2.0 * PI);
    let p = ((phi / (2.0 * PI)) * PHI_BINS as f64) as usize;
    t * PHI_BINS + p.min(PHI_BINS - 1)
}

fn histogram(
    samples: u64,
    seed: u64,
    theta_edges: &[f64],
    mut sample: impl FnMut(DVec2) -> DVec3,
) -> Vec<u64> {
    let mut rng = SplitMix64::new(seed);
    let mut counts = vec![0u64; THETA_BINS * PHI_BINS];
    for _ in 0..samples {
        let h = sample(DVec2::new(rng.next_f64(), rng.next_f64()));
        assert!(
            (h.length() - 1.0).abs() < 1e-12,
            "sample {h} is not unit length"
        );
        counts[bin_of(h, theta_edges)] += 1;
    }
    counts
}

#[test]
fn importance_sample_ggx_fits_the_ggx_density() {
    // Equal-probability θ bins from the CDF and uniform φ bins: each of the 256 bins expects
    // 1/256 of the samples, independently of the sampler's own inversion.
    let samples = 200_000;
    for (i, alpha) in [0.05, 0.3, 0.7, 1.0].into_iter().enumerate() {
        let edges = ggx_theta_edges(alpha);
        let counts = histogram(samples, 17 + i as u64, &edges, |xi| {
            importance_sample_ggx::<f64>(xi, Alpha(alpha))
        });
        let expected = vec![1.0 / (THETA_BINS * PHI_BINS) as f64; THETA_BINS * PHI_BINS];
        let (chi2, dof) = chi_square(&counts, &expected, samples);
        assert!(
            chi2 < chi_square_critical(dof),
            "α {alpha}: χ² {chi2:.1} with {dof} dof"
        );
    }
}

#[test]
fn importance_sample_ggx_visible_fits_the_visible_normal_density() {
    // Expected bin probabilities by quadrature of D_v(h) = G1(v) max(0, v·h) D(h) / (n·v),
    // with G1 = 1 / (1 + Λ) in closed form from its definition (not refshade's).
    let samples = 200_000;
    let rule = common::gauss_legendre(8);
    let mut seed = 101;
    for alpha in [0.1, 0.5, 1.0] {
        for n_dot_v in [0.2f64, 0.7, 1.0] {
            let v = DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
            let g1 = 1.0 / (1.0 + common::lambda_ggx(n_dot_v, alpha));
            let edges = ggx_theta_edges(alpha);
            let mut expected = Vec::with_capacity(THETA_BINS * PHI_BINS);
            for t in 0..THETA_BINS {
                for p in 0..PHI_BINS {
                    let phi_edges = [
                        2.0 * PI * p as f64 / PHI_BINS as f64,
                        2.0 * PI * (p + 1) as f64 / PHI_BINS as f64,
                    ];
                    let theta_sub: Vec<f64> = (0..=4)
                        .map(|k| edges[t] + (edges[t + 1] - edges[t]) * k as f64 / 4.0)
                        .collect();
                    let phi_sub: Vec<f64> = (0..=4)
                        .map(|k| phi_edges[0] + (phi_edges[1] - phi_edges[0]) * k as f64 / 4.0)
                        .collect();
                    expected.push(common::integrate_panels(&theta_sub, &rule, |theta| {
                        let (st, ct) = theta.sin_cos();
                        st * common::integrate_panels(&phi_sub, &rule, |phi| {
                            let h = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                            g1 * v.dot(h).max(0.0) * common::d_ggx(ct, alpha) / n_dot_v
                        })
                    }));
                }
            }
            let total: f64 = expected.iter().sum();
            assert!(
                (total - 1.0).abs() < 1e-3,
                "α {alpha} n·v {n_dot_v}: the density integrates to {total}"
            );
            seed += 1;
            let counts = histogram(samples, seed, &edges, |xi| {
                importance_sample_ggx_visible::<f64>(xi, v, Alpha(alpha))
            });
            let (chi2, dof) = chi_square(&counts, &expected, samples);
            assert!(
                chi2 < chi_square_critical(dof),
                "α {alpha} n·v {n_dot_v}: χ² {chi2:.1} with {dof} dof"
            );
        }
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn perturbed_normals_are_unit_and_flat_maps_change_nothing(
        n in direction(0.0), a in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), tex in (0.0..=1.0f64, 0.0..=1.0f64, 0.3..=1.0f64), w in -1.0..1.0f64,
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
