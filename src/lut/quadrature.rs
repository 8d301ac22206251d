//! The converged split-sum DFG integrals by deterministic quadrature in half-vector space.
//!
//! With pdf D(h) (n·h) folded out, scale and bias are
//! ∫ D(h) G2(v, l) (v·h) / (n·v) {1 − F_c, F_c} dω_h over the half vectors whose reflection
//! l = 2 (v·h) h − v lies above the horizon, F_c = (1 − v·h)⁵. For v = (sin θ_v, 0, cos θ_v)
//! and h at (θ, φ), n·l = R cos(2θ − β) with β = atan2(sin θ_v cos φ, cos θ_v), so the horizon
//! is the curve θ*(φ) = (β(φ) + π/2) / 2, taken as the end of every θ integral: the kink of the
//! integrand is a panel edge, not something to resolve. The θ panels double from α/4 out (the
//! lobe of width α) and from n·v / (16 R) in from θ* (where G2 falls to 0), and the φ panels
//! from π/2, where, for a grazing view, θ* falls from near π/2 to near 0 over a width
//! cos θ_v / sin θ_v.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::ibl::DfgModel;
use crate::quadrature::{gauss_legendre, graded_breaks, panel_nodes};

/// Gauss-Legendre points per panel of the baker, in θ and in φ.
pub const LUT_QUADRATURE_ORDER: usize = 5;

/// The rule's nodes for one view: φ nodes (angle, weight) on [0, π].
fn phi_nodes(n_dot_v: f64, rule: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let sin_v = (1.0 - n_dot_v * n_dot_v).max(0.0).sqrt();
    let scale = if sin_v > 0.0 {
        (n_dot_v / sin_v).min(1.0)
    } else {
        1.0
    };
    // The first panels are scale / 4 wide (graded_breaks starts at an eighth of its scale).
    panel_nodes(&graded_breaks(FRAC_PI_2, 2.0 * scale, 0.0, PI), rule)
}

/// θ breaks on [0, θ*]: doubling from α/4 out (the lobe) and from `end_width` / 8 in from θ*
/// (where G2 falls to 0 at the horizon over a width set by n·v).
fn theta_breaks(alpha: f64, end: f64, end_width: f64, out: &mut Vec<f64>) {
    out.clear();
    out.push(0.0);
    // α is at least ALPHA_FLOOR (View::new): the first panel is a quarter of the lobe
    // however narrow, so that a mirror-like texel is as well resolved as a rough one.
    let mut t = alpha.max(crate::brdf::ALPHA_FLOOR) / 4.0;
    while t < end {
        out.push(t);
        t *= 2.0;
    }
    let mut t = end_width.max(1e-9) / 8.0;
    while t < end {
        out.push(end - t);
        t *= 2.0;
    }
    out.push(end);
    out.sort_by(f64::total_cmp);
    // Where the two gradings meet, breaks closer than 1e-12 are one.
    out.dedup_by(|b, last| *b - *last < 1e-12);
}

/// A texel's view and lobe: n·v (clamped to ≥ 1e-4, as the Monte Carlo [`crate::ibl::dfg`]
/// does), sin θ_v, α = r² (floored as `d_ggx` floors it) and k = r²/2.
struct View {
    nv: f64,
    sin_v: f64,
    alpha: f64,
    k: f64,
}

impl View {
    fn new(n_dot_v: f64, roughness: f64) -> View {
        let nv = n_dot_v.clamp(crate::brdf::MIN_SHADE_N_DOT_V, 1.0);
        let r = roughness.clamp(0.0, 1.0);
        View {
            nv,
            sin_v: (1.0 - nv * nv).max(0.0).sqrt(),
            alpha: (r * r).max(crate::brdf::ALPHA_FLOOR),
            k: r * r / 2.0,
        }
    }

    /// The θ breaks at azimuth φ into `breaks`; returns cos φ.
    fn theta_breaks_at(&self, phi: f64, breaks: &mut Vec<f64>) -> f64 {
        let cos_phi = phi.cos();
        let end = ((self.sin_v * cos_phi).atan2(self.nv) + FRAC_PI_2) / 2.0;
        // n·l ≈ 2R (θ* − θ) near the end, R = √(sin²θ_v cos²φ + cos²θ_v).
        let reach = 2.0 * (self.sin_v * self.sin_v * cos_phi * cos_phi + self.nv * self.nv).sqrt();
        theta_breaks(self.alpha, end, self.nv / reach.max(1e-9), breaks);
        cos_phi
    }
}

/// (scale, bias) of the converged split sum at `n_dot_v` (clamped to ≥ 1e-4, as the Monte
/// Carlo [`crate::ibl::dfg`] does) and perceptual roughness `roughness` (α = r², k = r²/2),
/// with `order` Gauss-Legendre points per panel.
pub fn dfg_quadrature(n_dot_v: f64, roughness: f64, model: DfgModel, order: usize) -> [f64; 2] {
    let view = View::new(n_dot_v, roughness);
    let (nv, k, a2) = (view.nv, view.k, view.alpha * view.alpha);
    let rule = gauss_legendre(order.clamp(1, 64));
    match model {
        DfgModel::SchlickGgx => {
            // G2 = G1(n·v) G1(n·l), the first constant over the texel; as a fraction.
            let g1_v = nv / (nv * (1.0 - k) + k);
            integrate(&view, &rule, |x| (g1_v * x, x * (1.0 - k) + k))
        }
        DfgModel::HeightCorrelated => {
            // G2 = 1 / (1 + Λ(n·v) + Λ(n·l)), Λ(x) = t / (2 (1 + √(1 + t))) with
            // t = α² (1 − x²) / x² (the form without the cancellation of (√(1 + t) − 1) / 2).
            // With q = x + √(x² + α² (1 − x²)) = x (1 + √(1 + t)), Λ(x) = α² (1 − x²) / (2 q x),
            // so G2 = 2 q x / (2 A q x + α² (1 − x²)), A = 1 + Λ(n·v): one root, no division.
            let lambda_v = {
                let t = a2 * (1.0 - nv * nv) / (nv * nv);
                t / (2.0 * (1.0 + (1.0 + t).sqrt()))
            };
            let a = 1.0 + lambda_v;
            integrate(&view, &rule, |x| {
                let q = x + (x * x + a2 * (1.0 - x * x)).sqrt();
                let two_qx = 2.0 * q * x;
                (two_qx, a * two_qx + a2 * (1.0 - x * x))
            })
        }
    }
}

/// The split-sum integrals of a view with the geometry term G2(n·l) given as a fraction
/// (numerator, denominator), so that each node divides once.
fn integrate(view: &View, rule: &[(f64, f64)], g2: impl Fn(f64) -> (f64, f64)) -> [f64; 2] {
    let (nv, sin_v) = (view.nv, view.sin_v);
    let a2 = view.alpha * view.alpha;
    // D's α² / π and the 1 / (n·v), outside the sums.
    let constant = a2 / (PI * nv);
    let (mut scale, mut bias) = (0.0, 0.0);
    let mut breaks = Vec::with_capacity(64);
    for (phi, w_phi) in phi_nodes(nv, rule) {
        let cos_phi = view.theta_breaks_at(phi, &mut breaks);
        let (mut s_phi, mut b_phi) = (0.0, 0.0);
        for w in breaks.windows(2) {
            let (mid, half) = ((w[0] + w[1]) / 2.0, (w[1] - w[0]) / 2.0);
            for &(x, weight) in rule {
                let (sin_t, cos_t) = (mid + half * x).sin_cos();
                let v_dot_h = sin_v * sin_t * cos_phi + nv * cos_t;
                let n_dot_l = 2.0 * v_dot_h * cos_t - nv;
                if n_dot_l <= 0.0 || v_dot_h <= 0.0 {
                    continue;
                }
                // D(h) sin θ / (α² / π), its denominator a sum of non-negative terms.
                let t = sin_t * sin_t + cos_t * cos_t * a2;
                let (g_num, g_den) = g2(n_dot_l);
                let w = weight * half * sin_t * v_dot_h * g_num / (t * t * g_den);
                let c = 1.0 - v_dot_h;
                let fc = (c * c) * (c * c) * c;
                s_phi += w * (1.0 - fc);
                b_phi += w * fc;
            }
        }
        // The integrand is even in φ: [0, π] is doubled.
        scale += w_phi * s_phi;
        bias += w_phi * b_phi;
    }
    [2.0 * constant * scale, 2.0 * constant * bias]
}

/// The integrand evaluations [`dfg_quadrature`] makes for one texel (what the benchmark
/// counts against the arithmetic floor).
pub fn dfg_quadrature_nodes(n_dot_v: f64, roughness: f64, order: usize) -> usize {
    let view = View::new(n_dot_v, roughness);
    let order = order.clamp(1, 64);
    let mut breaks = Vec::new();
    phi_nodes(view.nv, &gauss_legendre(order))
        .iter()
        .map(|&(phi, _)| {
            view.theta_breaks_at(phi, &mut breaks);
            (breaks.len() - 1) * order
        })
        .sum()
}
