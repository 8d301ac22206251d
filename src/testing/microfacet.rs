//! Checks of a microfacet distribution D(h) and its masking G1: normalisation
//! ∫ D(h) (n·h) dω_h = 1, and Smith's projected-area identity
//! ∫ G1(v) max(0, v·h) D(h) dω_h = n·v [Heitz 2014, eq. 20].

use std::fmt;

use glam::DVec3;

use super::quadrature::{hemisphere_of_half_vectors, DEFAULT_ORDER};
use super::Check;

/// The default bound on |∫ D (n·h) dω_h − 1|: the quadrature resolves GGX lobes of the stated
/// width to 1e-10, so 1e-6 is the distribution's error, not the rule's.
pub const DEFAULT_NORMALISATION_TOLERANCE: f64 = 1e-6;

/// The default bound on |∫ G1 max(0, v·h) D dω_h − n·v|: the integrand's kink at v·h = 0
/// lies across the panels, which costs the rule about 1e-5.
pub const DEFAULT_PROJECTED_AREA_TOLERANCE: f64 = 5e-5;

/// A microfacet check's finding: the worst error over its views.
#[derive(Clone, Debug, PartialEq)]
pub struct MicrofacetReport {
    /// Which identity: "normalisation" or "projected area".
    pub identity: &'static str,
    /// The integral at the worst view.
    pub integral: f64,
    /// What it must equal there.
    pub expected: f64,
    /// The worst view's n·v (1 for the normalisation, which has no view).
    pub worst_n_dot_v: f64,
    /// The bound on |integral − expected|.
    pub tolerance: f64,
}

/// ∫ D(h) (n·h) dω_h over the upper hemisphere for `d(h)` (local frame, n = +Z), resolving
/// lobes down to `width` (GGX α), against 1 within `tolerance`.
pub fn normalisation_within(
    tolerance: f64,
    width: f64,
    d: impl Fn(DVec3) -> f64,
) -> MicrofacetReport {
    let integral = hemisphere_of_half_vectors(width, DEFAULT_ORDER)
        .iter()
        .map(|n| n.weight * d(n.direction) * n.direction.z)
        .sum();
    MicrofacetReport {
        identity: "normalisation",
        integral,
        expected: 1.0,
        worst_n_dot_v: 1.0,
        tolerance,
    }
}

/// [`normalisation_within`] at [`DEFAULT_NORMALISATION_TOLERANCE`].
pub fn normalisation(width: f64, d: impl Fn(DVec3) -> f64) -> MicrofacetReport {
    normalisation_within(DEFAULT_NORMALISATION_TOLERANCE, width, d)
}

/// Panics with the report unless `d` is normalised within the default tolerance.
pub fn assert_normalised(width: f64, d: impl Fn(DVec3) -> f64) {
    normalisation(width, d).assert();
}

/// Smith's projected-area identity for a distribution `d(h)` and its masking `g1(v)` (the
/// factor 1 / (1 + Λ(v)); the check applies max(0, v·h) itself), at 16 views from n·v = 1
/// to 0.05, against n·v within `tolerance`.
pub fn projected_area_within(
    tolerance: f64,
    width: f64,
    d: impl Fn(DVec3) -> f64,
    g1: impl Fn(DVec3) -> f64,
) -> MicrofacetReport {
    let nodes = hemisphere_of_half_vectors(width, DEFAULT_ORDER);
    let mut worst = MicrofacetReport {
        identity: "projected area",
        integral: 1.0,
        expected: 1.0,
        worst_n_dot_v: 1.0,
        tolerance,
    };
    let mut worst_error = -1.0;
    for i in 0..16 {
        let n_dot_v = 1.0 - 0.95 * i as f64 / 15.0;
        let v = DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
        let g = g1(v);
        let integral: f64 = nodes
            .iter()
            .map(|n| n.weight * g * v.dot(n.direction).max(0.0) * d(n.direction))
            .sum();
        let error = (integral - n_dot_v).abs();
        let error = if error.is_nan() { f64::INFINITY } else { error };
        if error > worst_error {
            worst_error = error;
            worst.integral = integral;
            worst.expected = n_dot_v;
            worst.worst_n_dot_v = n_dot_v;
        }
    }
    worst
}

/// [`projected_area_within`] at [`DEFAULT_PROJECTED_AREA_TOLERANCE`].
pub fn projected_area(
    width: f64,
    d: impl Fn(DVec3) -> f64,
    g1: impl Fn(DVec3) -> f64,
) -> MicrofacetReport {
    projected_area_within(DEFAULT_PROJECTED_AREA_TOLERANCE, width, d, g1)
}

/// Panics with the report unless `g1` is the Smith masking of `d` within the default
/// tolerance.
pub fn assert_projected_area(width: f64, d: impl Fn(DVec3) -> f64, g1: impl Fn(DVec3) -> f64) {
    projected_area(width, d, g1).assert();
}

impl Check for MicrofacetReport {
    fn pass(&self) -> bool {
        (self.integral - self.expected).abs() <= self.tolerance
    }
}

impl fmt::Display for MicrofacetReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.pass() { "pass" } else { "FAIL" };
        write!(
            f,
            "{}: {verdict}: integral {:.9}, expected {:.9} (error {:.3e}, bound {:e})",
            self.identity,
            self.integral,
            self.expected,
            (self.integral - self.expected).abs(),
            self.tolerance
        )?;
        if self.identity == "projected area" {
            write!(f, " at n·v = {:.4}", self.worst_n_dot_v)?;
        }
        Ok(())
    }
}
