//! The white furnace: a BRDF's directional albedo ∫ f(v, l) (n·l) dω_l, which a BRDF that
//! conserves energy keeps at or below 1 for every view direction v.

use std::fmt;

use glam::DVec3;

use super::quadrature::{cosine_weighted_hemisphere, Node, DEFAULT_ORDER};
use super::Check;

/// The furnace's quadrature error on the lobes it is meant for (GGX lobes of α ≥ the stated
/// width, Lambert, Burley and their sums): 1e-12 on Lambert and 1e-9 on a GGX lobe at normal
/// incidence against closed forms, and at most 1.1e-8 against order 40 over α ∈ [0.002, 1]
/// and n·v ∈ [0.01, 1] (worst near α = 0.004 at grazing views); stated with a margin.
pub const FURNACE_QUADRATURE_ERROR: f64 = 1e-7;

/// The default bound on the albedo's excess over 1.
pub const DEFAULT_ENERGY_TOLERANCE: f64 = 1e-4;

/// The default narrowest lobe: GGX α at the shading floor of roughness 0.045.
pub const DEFAULT_LOBE_WIDTH: f64 =
    crate::brdf::MIN_SHADE_ROUGHNESS * crate::brdf::MIN_SHADE_ROUGHNESS;

/// The white-furnace check: directional albedo at `view_angles` view directions, from normal
/// incidence to n·v = `min_n_dot_v`, in the plane y = 0 of the local frame (n = +Z).
#[derive(Clone, Debug, PartialEq)]
pub struct Furnace {
    /// How many view directions (at θ_v evenly spaced), 1 to 1,024 (others are clamped).
    pub view_angles: usize,
    /// The most grazing view's n·v, in `(0, 1]` (clamped to at least 1e-6; NaN is 0.01).
    pub min_n_dot_v: f64,
    /// The narrowest lobe the BRDF can have (GGX α): the quadrature resolves lobes this
    /// narrow about the mirror direction. Wider is cheaper, narrower is finer.
    pub width: f64,
    /// Gauss-Legendre points per panel and angle, 1 to 64 (others are clamped).
    pub order: usize,
    /// The albedo may exceed 1 by this much (it must be at least the quadrature error).
    pub tolerance: f64,
}

impl Default for Furnace {
    fn default() -> Furnace {
        Furnace {
            view_angles: 32,
            min_n_dot_v: 0.01,
            width: DEFAULT_LOBE_WIDTH,
            order: DEFAULT_ORDER,
            tolerance: DEFAULT_ENERGY_TOLERANCE,
        }
    }
}

/// The furnace's finding.
#[derive(Clone, Debug, PartialEq)]
pub struct FurnaceReport {
    /// Each view's n·v and its albedo per channel.
    pub albedo: Vec<(f64, DVec3)>,
    /// The largest albedo of any channel and view.
    pub max_albedo: f64,
    /// The view's n·v where it is reached.
    pub worst_n_dot_v: f64,
    /// The BRDF values that were NaN or infinite (they make the albedo meaningless).
    pub nonfinite: usize,
    /// The bound on the excess over 1.
    pub tolerance: f64,
    /// The quadrature's own error, included in the tolerance.
    pub quadrature_error: f64,
}

impl Furnace {
    /// The default furnace: 32 views down to n·v = 0.01, lobes down to α = 0.045², order 16,
    /// albedo ≤ 1 + 1e-4.
    pub fn new() -> Furnace {
        Furnace::default()
    }

    /// Sets the bound on the albedo's excess over 1.
    pub fn tolerance(mut self, tolerance: f64) -> Furnace {
        self.tolerance = tolerance;
        self
    }

    /// Sets the narrowest lobe width (GGX α) to resolve.
    pub fn width(mut self, width: f64) -> Furnace {
        self.width = width;
        self
    }

    /// Sets the number of view directions.
    pub fn view_angles(mut self, view_angles: usize) -> Furnace {
        self.view_angles = view_angles;
        self
    }

    /// The view directions, normal incidence first.
    pub fn views(&self) -> Vec<DVec3> {
        let n = self.view_angles.clamp(1, 1024);
        let min = if self.min_n_dot_v.is_nan() {
            0.01
        } else {
            self.min_n_dot_v
        };
        let theta_max = min.clamp(1e-6, 1.0).acos();
        (0..n)
            .map(|i| {
                let t = if n == 1 {
                    0.0
                } else {
                    theta_max * i as f64 / (n - 1) as f64
                };
                DVec3::new(t.sin(), 0.0, t.cos())
            })
            .collect()
    }

    /// The quadrature nodes (directions l and weights including n·l) for the view `v`.
    pub fn nodes(&self, v: DVec3) -> Vec<Node> {
        cosine_weighted_hemisphere(v, self.width, self.order.clamp(1, 64))
    }

    /// Runs the furnace on `brdf(v, l)` (local frame, n = +Z; both unit, both above the
    /// horizon), returning RGB.
    pub fn check(&self, brdf: impl Fn(DVec3, DVec3) -> DVec3) -> FurnaceReport {
        let mut nonfinite = 0;
        let albedo = self
            .views()
            .into_iter()
            .map(|v| {
                let nodes = self.nodes(v);
                let (sum, bad) =
                    weighted_sum(nodes.iter().map(|n| (n.weight, brdf(v, n.direction))));
                nonfinite += bad;
                (v.z, sum)
            })
            .collect();
        self.report(albedo, nonfinite)
    }

    /// The report of albedos measured elsewhere (on a GPU, say), one per view of
    /// [`Furnace::views`].
    pub fn report(&self, albedo: Vec<(f64, DVec3)>, nonfinite: usize) -> FurnaceReport {
        let (mut max_albedo, mut worst_n_dot_v) = (f64::NEG_INFINITY, 1.0);
        for (n_dot_v, a) in &albedo {
            if a.max_element() > max_albedo {
                max_albedo = a.max_element();
                worst_n_dot_v = *n_dot_v;
            }
        }
        FurnaceReport {
            albedo,
            max_albedo,
            worst_n_dot_v,
            nonfinite,
            tolerance: self.tolerance.max(FURNACE_QUADRATURE_ERROR),
            quadrature_error: FURNACE_QUADRATURE_ERROR,
        }
    }
}

/// Σ weight · f over the finite values, and how many were not finite (the furnace's sum,
/// whether the values come from a closure or a GPU).
pub(crate) fn weighted_sum(terms: impl Iterator<Item = (f64, DVec3)>) -> (DVec3, usize) {
    let (mut sum, mut nonfinite) = (DVec3::ZERO, 0);
    for (weight, f) in terms {
        if f.is_finite() {
            sum += f * weight;
        } else {
            nonfinite += 1;
        }
    }
    (sum, nonfinite)
}

/// [`Furnace::check`] with the default furnace.
pub fn furnace(brdf: impl Fn(DVec3, DVec3) -> DVec3) -> FurnaceReport {
    Furnace::new().check(brdf)
}

/// Panics with the report unless `brdf` passes the default furnace.
pub fn assert_furnace(brdf: impl Fn(DVec3, DVec3) -> DVec3) {
    furnace(brdf).assert();
}

/// The directional albedo of a scalar `lobe(v, l)` from one view `v`, by the furnace's
/// quadrature with lobes down to `width` resolved.
pub fn directional_albedo(v: DVec3, width: f64, lobe: impl Fn(DVec3, DVec3) -> f64) -> f64 {
    cosine_weighted_hemisphere(v, width, DEFAULT_ORDER)
        .iter()
        .map(|n| n.weight * lobe(v, n.direction))
        .sum()
}

impl Check for FurnaceReport {
    fn pass(&self) -> bool {
        self.nonfinite == 0 && self.max_albedo <= 1.0 + self.tolerance
    }
}

impl fmt::Display for FurnaceReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.pass() { "pass" } else { "FAIL" };
        write!(
            f,
            "furnace: {verdict}: max albedo {:.9} at n·v = {:.4} over {} views (bound 1 + {:e}, quadrature error {:e})",
            self.max_albedo,
            self.worst_n_dot_v,
            self.albedo.len(),
            self.tolerance,
            self.quadrature_error
        )?;
        if self.nonfinite > 0 {
            write!(f, "; {} BRDF values were NaN or infinite", self.nonfinite)?;
        }
        Ok(())
    }
}
