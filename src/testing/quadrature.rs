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

pub use crate::quadrature::{gauss_legendre, graded_breaks, integrate_panels, panel_nodes};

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
