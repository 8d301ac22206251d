//! Gauss-Legendre quadrature on panels: the deterministic integrator of the DFG baker and of
//! `refshade::testing`'s checks.
//!
//! A rule of n points is exact for polynomials of degree 2n − 1 on each panel, so its error
//! on a smooth integrand falls geometrically with n; panels put the breaks where an integrand
//! is not smooth (a horizon, a narrow lobe) at panel edges.

use std::f64::consts::PI;

/// Gauss-Legendre nodes and weights on `[-1, 1]`, by Newton's method on the Legendre
/// polynomial P_n (Golub and Welsch's weights 2 / ((1 − x²) P_n'(x)²)). Requires `n ≥ 1`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            // Tricomi's first guess of the i-th root, then Newton on P_n.
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// ∫ f over `[breaks[0], breaks[last]]`, with `rule` (from [`gauss_legendre`]) on each panel.
pub fn integrate_panels(breaks: &[f64], rule: &[(f64, f64)], mut f: impl FnMut(f64) -> f64) -> f64 {
    breaks
        .windows(2)
        .map(|w| {
            let (mid, half) = ((w[0] + w[1]) / 2.0, (w[1] - w[0]) / 2.0);
            rule.iter()
                .map(|(x, weight)| weight * half * f(mid + half * x))
                .sum::<f64>()
        })
        .sum()
}

/// The nodes and weights of `rule` mapped onto the panels `breaks`.
pub fn panel_nodes(breaks: &[f64], rule: &[(f64, f64)]) -> Vec<(f64, f64)> {
    breaks
        .windows(2)
        .flat_map(|w| {
            let (mid, half) = ((w[0] + w[1]) / 2.0, (w[1] - w[0]) / 2.0);
            rule.iter()
                .map(move |(x, weight)| (mid + half * x, weight * half))
        })
        .collect()
}

/// Breakpoints on `[lo, hi]` that narrow geometrically towards `centre`: the panels next to
/// it are `scale / 8` wide and each one further out twice the last.
pub fn graded_breaks(centre: f64, scale: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut b = vec![lo, hi];
    if centre > lo && centre < hi {
        b.push(centre);
    }
    let mut step = scale.max(1e-9) / 8.0;
    while step < hi - lo {
        b.push(centre - step);
        b.push(centre + step);
        step *= 2.0;
    }
    b.retain(|x| *x >= lo && *x <= hi);
    b.sort_by(f64::total_cmp);
    b.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
    b
}
