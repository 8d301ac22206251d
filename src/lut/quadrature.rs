//! The converged split-sum DFG integrals by deterministic quadrature in half-vector space.
//!
//! With pdf D(h) (n·h) folded out, scale and bias are
//! ∫ D(h) G2(v, l) (v·h) / (n·v) {1 − F_c, F_c} dω_h over the half vectors whose reflection
//! l = 2 (v·h) h − v lies above the horizon, F_c = (1 − v·h)⁵. For v = (sin θ_v, 0, cos θ_v)
//! and h at (θ, φ), n·l = R cos(2θ − β) with β = atan2(sin θ_v cos φ, cos θ_v), so the horizon
//! is the curve θ*(φ) = (β(φ) + π/2) / 2, taken as the end of every θ integral: the kink of the
//! integrand is a panel edge, not something to resolve. The θ panels double from α/8 out (the
//! lobe of width α), and the φ panels from the point φ = π/2 where, for a grazing view, θ*
//! falls from near π/2 to near 0 over a width cos θ_v / sin θ_v.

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
    panel_nodes(&graded_breaks(FRAC_PI_2, scale, 0.0, PI), rule)
}

/// θ breaks on [0, θ*]: doubling from α/8 out (the lobe) and from `end_width` / 8 in from θ*
/// (where G2 falls to 0 at the horizon over a width set by n·v and k).
fn theta_breaks(alpha: f64, end: f64, end_width: f64, out: &mut Vec<f64>) {
    out.clear();
    out.push(0.0);
    let mut t = alpha.max(1e-7) / 4.0;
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
    // Merge breaks closer than a tenth of their panel's neighbour: the two gradings meet.
    let mut kept: Vec<f64> = Vec::with_capacity(out.len());
    for &b in out.iter() {
        match kept.last() {
            Some(&last) if b - last < 1e-12 => {}
            _ => kept.push(b),
        }
    }
    *out = kept;
}

/// (scale, bias) of the converged split sum at `n_dot_v` (clamped to ≥ 1e-4, as the Monte
/// Carlo [`crate::ibl::dfg`] does) and perceptual roughness `roughness` (α = r², k = r²/2),
/// with `order` Gauss-Legendre points per panel.
pub fn dfg_quadrature(n_dot_v: f64, roughness: f64, model: DfgModel, order: usize) -> [f64; 2] {
    let nv = n_dot_v.clamp(crate::brdf::MIN_SHADE_N_DOT_V, 1.0);
    let r = roughness.clamp(0.0, 1.0);
    let alpha = (r * r).max(crate::brdf::ALPHA_FLOOR);
    let a2 = alpha * alpha;
    let k = r * r / 2.0;
    let sin_v = (1.0 - nv * nv).max(0.0).sqrt();
    let rule = gauss_legendre(order.clamp(1, 64));
    let (mut scale, mut bias) = (0.0, 0.0);
    let mut breaks = Vec::with_capacity(64);
    for (phi, w_phi) in phi_nodes(nv, &rule) {
        let (sin_phi, cos_phi) = phi.sin_cos();
        let end = ((sin_v * cos_phi).atan2(nv) + FRAC_PI_2) / 2.0;
        // n·l ≈ 2R (θ* − θ) near the end, R = √(sin²θ_v cos²φ + cos²θ_v).
        let reach = 2.0 * (sin_v * sin_v * cos_phi * cos_phi + nv * nv).sqrt();
        theta_breaks(alpha, end, nv.min(k.max(nv)) / reach.max(1e-9), &mut breaks);
        let (mut s_phi, mut b_phi) = (0.0, 0.0);
        let nodes = breaks.windows(2).flat_map(|w| {
            let (mid, half) = ((w[0] + w[1]) / 2.0, (w[1] - w[0]) / 2.0);
            rule.iter()
                .map(move |(x, weight)| (mid + half * x, weight * half))
        });
        for (theta, w_theta) in nodes {
            let (sin_t, cos_t) = theta.sin_cos();
            let v_dot_h = sin_v * sin_t * cos_phi + nv * cos_t;
            let n_dot_l = 2.0 * v_dot_h * cos_t - nv;
            if n_dot_l <= 0.0 || v_dot_h <= 0.0 {
                continue;
            }
            // D(h) sin θ, with the denominator as a sum of non-negative terms.
            let d = {
                let t = sin_t * sin_t + cos_t * cos_t * a2;
                a2 / (PI * t * t)
            };
            let g2 = match model {
                DfgModel::SchlickGgx => {
                    let g1 = |x: f64| x / (x * (1.0 - k) + k);
                    g1(nv) * g1(n_dot_l)
                }
                DfgModel::HeightCorrelated => {
                    let lambda = |x: f64| {
                        let t = a2 * (1.0 - x * x) / (x * x);
                        t / (2.0 * (1.0 + (1.0 + t).sqrt()))
                    };
                    1.0 / (1.0 + lambda(nv) + lambda(n_dot_l))
                }
            };
            let w = w_theta * d * sin_t * g2 * v_dot_h / nv;
            let fc = (1.0 - v_dot_h).powi(5);
            s_phi += w * (1.0 - fc);
            b_phi += w * fc;
        }
        // sin φ is unused: the integrand is even in φ, and [0, π] is doubled.
        let _ = sin_phi;
        scale += w_phi * s_phi;
        bias += w_phi * b_phi;
    }
    [2.0 * scale, 2.0 * bias]
}

/// The integrand evaluations [`dfg_quadrature`] makes for one texel (what the benchmark
/// counts against the arithmetic floor).
pub fn dfg_quadrature_nodes(n_dot_v: f64, roughness: f64, order: usize) -> usize {
    let nv = n_dot_v.clamp(crate::brdf::MIN_SHADE_N_DOT_V, 1.0);
    let r = roughness.clamp(0.0, 1.0);
    let alpha = (r * r).max(crate::brdf::ALPHA_FLOOR);
    let k = r * r / 2.0;
    let sin_v = (1.0 - nv * nv).max(0.0).sqrt();
    let order = order.clamp(1, 64);
    let rule = gauss_legendre(order);
    let mut breaks = Vec::new();
    phi_nodes(nv, &rule)
        .iter()
        .map(|&(phi, _)| {
            let cos_phi = phi.cos();
            let end = ((sin_v * cos_phi).atan2(nv) + FRAC_PI_2) / 2.0;
            let reach = 2.0 * (sin_v * sin_v * cos_phi * cos_phi + nv * nv).sqrt();
            theta_breaks(alpha, end, nv.min(k.max(nv)) / reach.max(1e-9), &mut breaks);
            (breaks.len() - 1) * order
        })
        .sum()
}
