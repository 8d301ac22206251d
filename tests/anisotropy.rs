//! Anisotropic GGX's physics: its distribution is normalised (∫ D n·h dω = 1) and its
//! visibility's masking projects the microsurface onto the view (∫ D G1(v) ⟨v·h⟩ dω = n·v,
//! Heitz 2014, eq. 4), by quadrature over the hemisphere; at α_t = α_b both are the isotropic
//! terms; the visibility is reciprocal; and the extension's alphas meet their ends.

use approx::assert_relative_eq;
use glam::DVec3;
use refshade::anisotropy::*;
use refshade::brdf::{d_ggx, v_smith_ggx_correlated};
use refshade::quadrature::gauss_legendre;
use refshade::{Alpha, Roughness};

/// ∫ f(h) dω over the hemisphere, with tan θ = a tan u (u ∈ [0, π/2)) so that a lobe of
/// width a is resolved, and φ in panels.
fn hemisphere(a: f64, f: impl Fn(DVec3) -> f64) -> f64 {
    let (nu, nphi) = (96, 128);
    let half_pi = std::f64::consts::FRAC_PI_2;
    let rule = gauss_legendre(8);
    let mut sum = 0.0;
    for i in 0..nu {
        for &(x, w) in &rule {
            let u = (i as f64 + 0.5 + 0.5 * x) * half_pi / nu as f64;
            let du = 0.5 * w * half_pi / nu as f64;
            let theta = (a * u.tan()).atan();
            let dtheta = a / (u.cos().powi(2) + (a * u.sin()).powi(2));
            for j in 0..nphi {
                for &(y, wy) in &rule {
                    let phi = (j as f64 + 0.5 + 0.5 * y) * 4.0 * half_pi / nphi as f64;
                    let dphi = 0.5 * wy * 4.0 * half_pi / nphi as f64;
                    let h = DVec3::new(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    );
                    sum += f(h) * theta.sin() * dtheta * du * dphi;
                }
            }
        }
    }
    sum
}

fn d(h: DVec3, at: f64, ab: f64) -> f64 {
    d_ggx_anisotropic::<f64>(h.z, h.x, h.y, Alpha(at), Alpha(ab))
}

/// G1(v) = 4 n·v V(v, n): with l = n, Λ(l) = 0 and G2 = 1 / (1 + Λ(v)).
fn g1(v: DVec3, at: f64, ab: f64) -> f64 {
    4.0 * v.z
        * v_smith_ggx_correlated_anisotropic::<f64>(
            v.z,
            1.0,
            v.x,
            v.y,
            0.0,
            0.0,
            Alpha(at),
            Alpha(ab),
        )
}

const ALPHAS: [(f64, f64); 4] = [(0.5, 0.5), (0.6, 0.15), (0.1, 0.4), (1.0, 0.05)];

#[test]
fn distribution_is_normalised() {
    for (at, ab) in ALPHAS {
        let total = hemisphere((at * ab).sqrt(), |h| d(h, at, ab) * h.z);
        assert_relative_eq!(total, 1.0, max_relative = 1e-6);
    }
}

#[test]
fn masking_projects_the_microsurface_onto_the_view() {
    for (at, ab) in ALPHAS {
        for v in [
            DVec3::new(0.6, 0.0, 0.8),
            DVec3::new(0.3, -0.7, 0.2),
            DVec3::Z,
        ] {
            let v = v.normalize();
            let projected = hemisphere((at * ab).sqrt(), |h| {
                d(h, at, ab) * g1(v, at, ab) * v.dot(h).max(0.0)
            });
            assert_relative_eq!(projected, v.z, max_relative = 1e-5);
        }
    }
}

#[test]
fn equal_alphas_give_the_isotropic_terms_and_the_visibility_is_reciprocal() {
    let dirs = [
        DVec3::new(0.2, 0.3, 0.9),
        DVec3::new(-0.7, 0.1, 0.3),
        DVec3::new(0.0, -0.95, 0.05),
    ];
    for a in [0.05, 0.3, 1.0] {
        for h in dirs.map(DVec3::normalize) {
            let iso = d_ggx::<f64>(h.z, Alpha(a));
            assert_relative_eq!(d(h, a, a), iso, max_relative = 1e-12);
        }
        for v in dirs.map(DVec3::normalize) {
            for l in dirs.map(DVec3::normalize) {
                let va = |v: DVec3, l: DVec3, at: f64, ab: f64| {
                    v_smith_ggx_correlated_anisotropic::<f64>(
                        v.z,
                        l.z,
                        v.x,
                        v.y,
                        l.x,
                        l.y,
                        Alpha(at),
                        Alpha(ab),
                    )
                };
                let iso = v_smith_ggx_correlated::<f64>(v.z, l.z, Alpha(a));
                assert_relative_eq!(va(v, l, a, a), iso, max_relative = 1e-12);
                assert_eq!(va(v, l, 0.7, a), va(l, v, 0.7, a));
            }
        }
    }
}

#[test]
fn alphas_meet_their_ends() {
    for r in [0.0, 0.3, 1.0] {
        let iso = anisotropic_alphas::<f64>(Roughness(r), 0.0);
        assert_eq!((iso.x, iso.y), (r * r, r * r));
        let full = anisotropic_alphas::<f64>(Roughness(r), 1.0);
        assert_eq!((full.x, full.y), (1.0, r * r));
    }
}

#[test]
fn visible_normal_sampler_fits_the_anisotropic_visible_density() {
    // D_v(h) = G1(v) max(0, v·h) D(h) / (n·v), with D and G1 transcribed here from Heitz
    // 2014 (eq. 83 and Λ of eq. 86), not refshade's.
    use refshade::testing::{Check, ChiSquare};
    let mut seed = 7;
    for (at, ab) in [(0.5, 0.1), (0.1, 0.6), (1.0, 0.3)] {
        for v in [
            DVec3::new(0.5, 0.2, 0.84),
            DVec3::new(-0.3, 0.9, 0.3),
            DVec3::Z,
        ] {
            let v = v.normalize();
            let d = |h: DVec3| {
                let x2 = (h.x / at).powi(2) + (h.y / ab).powi(2) + h.z * h.z;
                1.0 / (std::f64::consts::PI * at * ab * x2 * x2)
            };
            let lambda = (-1.0
                + (1.0 + ((at * v.x).powi(2) + (ab * v.y).powi(2)) / (v.z * v.z)).sqrt())
                / 2.0;
            let g1 = 1.0 / (1.0 + lambda);
            let pdf = |h: DVec3| {
                if h.z > 0.0 {
                    g1 * v.dot(h).max(0.0) * d(h) / v.z
                } else {
                    0.0
                }
            };
            seed += 1;
            let report = ChiSquare::new().seed(seed).significance(1e-4).check(
                |xi: glam::DVec2| {
                    importance_sample_ggx_visible_anisotropic::<f64>(xi, v, Alpha(at), Alpha(ab))
                },
                pdf,
            );
            assert!(report.pass(), "α ({at}, {ab}), v {v}: {report}");
            assert!((report.density_integral - 1.0).abs() < 1e-3, "{report}");
        }
    }
}
