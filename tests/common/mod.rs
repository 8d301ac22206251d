//! Test-only numerics: a hemisphere integrator, and naive f64 transcriptions of docs/SPEC.md's
//! formulas. None of the formulas calls refshade, so that the references are independent of
//! the code under test; the Gauss-Legendre rule is refshade::testing's, which tests/testing.rs
//! proves exact on polynomials and closed-form lobes.
#![allow(dead_code)]

use std::f64::consts::PI;

pub use refshade::testing::quadrature::{gauss_legendre, integrate_panels};

/// Panel breakpoints in θ_h ∈ [0, π/2] concentrated where a GGX lobe of width α lives.
pub fn theta_breaks(alpha: f64) -> Vec<f64> {
    let mut b = vec![0.0];
    for k in -6..=14 {
        let t = (alpha.max(1e-6) * 2f64.powi(k)).atan();
        if t > *b.last().unwrap() + 1e-12 && t < PI / 2.0 - 1e-9 {
            b.push(t);
        }
    }
    b.push(PI / 2.0);
    b
}

/// The cosines of one pair of directions about the normal z.
#[derive(Clone, Copy, Debug)]
pub struct Cosines {
    pub n_dot_v: f64,
    pub n_dot_l: f64,
    pub n_dot_h: f64,
    pub v_dot_h: f64,
}

/// ∫ f(v, l) (n·l) dω_l over the upper hemisphere, for v at cos θ_v = n_dot_v, by product
/// Gauss-Legendre quadrature in the spherical coordinates (θ_l, φ_l) of l about the normal.
/// The horizon n·l = 0 is a panel edge, and the panels narrow geometrically towards the
/// mirror direction (θ_v, π), where a lobe of width `alpha` peaks. `f` sees the cosines of
/// each direction l.
pub fn directional_albedo(n_dot_v: f64, alpha: f64, f: impl FnMut(Cosines) -> f64) -> f64 {
    directional_albedo_with(n_dot_v, alpha, 16, f)
}

/// [`directional_albedo`] with `order` Gauss-Legendre points per panel.
pub fn directional_albedo_with(
    n_dot_v: f64,
    alpha: f64,
    order: usize,
    mut f: impl FnMut(Cosines) -> f64,
) -> f64 {
    let theta_v = n_dot_v.clamp(-1.0, 1.0).acos();
    let v = [theta_v.sin(), 0.0, n_dot_v];
    let width = alpha.max(1e-7);
    let around = |centre: f64, scale: f64, lo: f64, hi: f64| {
        let mut b = vec![lo, hi, centre];
        let mut step = scale / 16.0;
        while step < hi - lo {
            b.push(centre - step);
            b.push(centre + step);
            step *= 2.0;
        }
        b.retain(|x| *x >= lo && *x <= hi);
        b.sort_by(|a, b| a.partial_cmp(b).unwrap());
        b.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
        b
    };
    // The lobe's width about the mirror direction: about 2α in θ, and in φ 2α·cos θ_v (a
    // half vector tilted out of the plane of incidence moves l less, the more grazing v is),
    // over sin θ.
    let theta_breaks = around(theta_v, width, 0.0, PI / 2.0);
    let phi_breaks = around(
        PI,
        width * n_dot_v.max(1e-7) / theta_v.sin().max(width),
        0.0,
        PI,
    );
    let rule = gauss_legendre(order);
    // Symmetric about the plane of v and n: integrate φ over [0, π] and double.
    2.0 * integrate_panels(&theta_breaks, &rule, |theta| {
        let (st, ct) = theta.sin_cos();
        st * ct
            * integrate_panels(&phi_breaks, &rule, |phi| {
                let l = [st * phi.cos(), st * phi.sin(), ct];
                let sum = [v[0] + l[0], v[1] + l[1], v[2] + l[2]];
                let len = (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]).sqrt();
                if len == 0.0 {
                    return 0.0;
                }
                let h = sum.map(|x| x / len);
                let v_dot_h = v[0] * h[0] + v[2] * h[2];
                f(Cosines {
                    n_dot_v,
                    n_dot_l: ct,
                    n_dot_h: h[2],
                    v_dot_h,
                })
            })
    })
}

// ---- naive f64 transcriptions of docs/SPEC.md ----

pub fn d_ggx(n_dot_h: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    let d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d)
}

pub fn g1_schlick(x: f64, k: f64) -> f64 {
    x / (x * (1.0 - k) + k)
}

pub fn lambda_ggx(x: f64, alpha: f64) -> f64 {
    (-1.0 + (1.0 + alpha * alpha * (1.0 - x * x) / (x * x)).sqrt()) / 2.0
}

pub fn v_correlated(nv: f64, nl: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    0.5 / (nl * (nv * nv * (1.0 - a2) + a2).sqrt() + nv * (nl * nl * (1.0 - a2) + a2).sqrt())
}

pub fn schlick(f0: f64, f90: f64, c: f64) -> f64 {
    f0 + (f90 - f0) * (1.0 - c).powi(5)
}

/// The converged split-sum DFG (scale, bias) of docs/SPEC.md's two models, by quadrature.
pub fn dfg_quadrature(n_dot_v: f64, roughness: f64, height_correlated: bool) -> (f64, f64) {
    let alpha = roughness * roughness;
    let k = roughness * roughness / 2.0;
    let spec_over_f = |c: Cosines| {
        if height_correlated {
            d_ggx(c.n_dot_h, alpha) * v_correlated(c.n_dot_v, c.n_dot_l, alpha)
        } else {
            d_ggx(c.n_dot_h, alpha) * g1_schlick(c.n_dot_v, k) * g1_schlick(c.n_dot_l, k)
                / (4.0 * c.n_dot_v * c.n_dot_l)
        }
    };
    let scale = directional_albedo(n_dot_v, alpha, |c| {
        (1.0 - (1.0 - c.v_dot_h).powi(5)) * spec_over_f(c)
    });
    let bias = directional_albedo(n_dot_v, alpha, |c| {
        (1.0 - c.v_dot_h).powi(5) * spec_over_f(c)
    });
    (scale, bias)
}

/// Proptest strategies the property tests share.
pub mod strategies {
    use glam::DVec3;
    use proptest::prelude::*;

    /// A value in [0, 1], ends included.
    pub fn unit() -> impl Strategy<Value = f64> {
        0.0..=1.0f64
    }

    /// A colour in [0, 1]³.
    pub fn rgb() -> impl Strategy<Value = DVec3> {
        (unit(), unit(), unit()).prop_map(|(r, g, b)| DVec3::new(r, g, b))
    }
}

/// A complex number, for the references with complex indices (a conductor's n + ik, waves
/// that decay past a critical angle) and the thin film's transfer matrix.
#[derive(Clone, Copy, Debug)]
pub struct Complex(pub f64, pub f64);

impl Complex {
    pub fn re(x: f64) -> Complex {
        Complex(x, 0.0)
    }
    pub fn i() -> Complex {
        Complex(0.0, 1.0)
    }
    pub fn add(self, o: Complex) -> Complex {
        Complex(self.0 + o.0, self.1 + o.1)
    }
    pub fn sub(self, o: Complex) -> Complex {
        Complex(self.0 - o.0, self.1 - o.1)
    }
    pub fn mul(self, o: Complex) -> Complex {
        Complex(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    pub fn div(self, o: Complex) -> Complex {
        let d = o.norm2();
        Complex(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    pub fn norm2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
    /// The principal square root, by half angles: Re ≥ 0, and Im ≥ 0 on the negative real
    /// axis (a wave that decays into its medium).
    pub fn sqrt(self) -> Complex {
        let r = self.norm2().sqrt();
        let re = ((r + self.0) / 2.0).max(0.0).sqrt();
        let im = ((r - self.0) / 2.0).max(0.0).sqrt();
        Complex(re, if self.1 < 0.0 { -im } else { im })
    }
    pub fn cos(self) -> Complex {
        Complex(self.0.cos() * self.1.cosh(), -self.0.sin() * self.1.sinh())
    }
    pub fn sin(self) -> Complex {
        Complex(self.0.sin() * self.1.cosh(), self.0.cos() * self.1.sinh())
    }
}
