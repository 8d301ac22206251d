//! Deterministic quadrature over directions: Gauss-Legendre rules on panels in spherical
//! coordinates, graded towards where a lobe of a stated width peaks.
//!
//! The rules are exact for polynomials of degree 2·order − 1 on each panel, so their error
//! on a smooth integrand falls geometrically with the order; on a GGX lobe it is set by how
//! finely the panels resolve the lobe's width, which is why each rule takes that width. The
//! accuracy each check claims is tested against closed forms (`tests/testing.rs`).

use std::f64::consts::PI;

use glam::DVec3;

/// Gauss-Legendre points per panel in both angles: enough for 1e-9 on GGX lobes with the
/// panels below (measured against order 32 in the tests).
pub const DEFAULT_ORDER: usize = 16;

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

/// One node of a rule over directions: a unit direction and its weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// The direction, in the local frame (n = +Z).
    pub direction: DVec3,
    /// Its weight: the solid angle it stands for, times what the rule folds in.
    pub weight: f64,
}

/// The rule for ∫ g(l) (n·l) dω_l over the upper hemisphere, seen from `v` (in the local
/// frame, n = +Z): the weights include n·l. Panels in θ_l and φ_l narrow towards the mirror
/// direction of v, where a lobe of width `width` (GGX α) peaks; the horizon is a panel edge.
/// `order` points per panel in each angle.
pub fn cosine_weighted_hemisphere(v: DVec3, width: f64, order: usize) -> Vec<Node> {
    let v = v.normalize();
    let theta_v = v.z.clamp(-1.0, 1.0).acos();
    let phi_mirror = (v.y.atan2(v.x) + PI).rem_euclid(2.0 * PI);
    let width = width.max(1e-7);
    // The lobe's width about the mirror direction: about 2α in θ; in φ, 2α cos θ_v over
    // sin θ (a half vector tilted out of the plane of incidence moves l less, the more
    // grazing v is).
    let theta = graded_breaks(theta_v.min(PI / 2.0), width, 0.0, PI / 2.0);
    let phi_scale = width * v.z.abs().max(1e-7) / theta_v.sin().max(width);
    // φ is periodic: grade about π and shift, so that the mirror azimuth is a panel centre.
    let phi = graded_breaks(PI, phi_scale, 0.0, 2.0 * PI);
    // Each node's weight includes sin θ (the solid angle) and cos θ (n·l).
    product_nodes(&theta, &phi, order, phi_mirror - PI, |st, ct| st * ct)
}

/// The product rule over panels `theta` × `phi` (φ shifted by `phi_shift`), each node's
/// weight the product of the two rules' times `jacobian(sin θ, cos θ)`.
fn product_nodes(
    theta: &[f64],
    phi: &[f64],
    order: usize,
    phi_shift: f64,
    jacobian: impl Fn(f64, f64) -> f64,
) -> Vec<Node> {
    let rule = gauss_legendre(order);
    let (theta_nodes, phi_nodes) = (panel_nodes(theta, &rule), panel_nodes(phi, &rule));
    let mut nodes = Vec::with_capacity(theta_nodes.len() * phi_nodes.len());
    for &(t, wt) in &theta_nodes {
        let (st, ct) = t.sin_cos();
        for &(p, wp) in &phi_nodes {
            let p = p + phi_shift;
            nodes.push(Node {
                direction: DVec3::new(st * p.cos(), st * p.sin(), ct),
                weight: wt * wp * jacobian(st, ct),
            });
        }
    }
    nodes
}

/// The rule for ∫ g(h) dω_h over the upper hemisphere of half vectors: panels in θ_h graded
/// from the normal out at the scale of `width` (GGX α), uniform panels in φ_h.
pub fn hemisphere_of_half_vectors(width: f64, order: usize) -> Vec<Node> {
    let width = width.max(1e-7);
    // A lobe of width α about n has its mass within tan θ ∈ [α/64, 64α]: panels that double
    // in tan θ through that range, and geometric ones in θ beyond.
    let mut theta = vec![0.0, PI / 2.0];
    for k in -7..=14 {
        let t = (width * 2f64.powi(k)).atan();
        if t < PI / 2.0 - 1e-9 {
            theta.push(t);
        }
    }
    theta.sort_by(f64::total_cmp);
    theta.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
    let phi: Vec<f64> = (0..=8).map(|i| 2.0 * PI * i as f64 / 8.0).collect();
    product_nodes(&theta, &phi, order, 0.0, |st, _| st)
}
