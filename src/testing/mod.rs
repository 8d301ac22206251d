//! Property testing for anyone's shading code (feature `testing`): proptest strategies that
//! generate what shading functions receive, and physics checks that take any BRDF.
//!
//! A BRDF is a closure `f(v, l) -> RGB` in the local frame (n = +Z, v and l unit), or a
//! catalogue function called by name with its cosines bound ([`catalogue_brdf`]), or, with
//! feature `gpu` as well, a WGSL function run on a GPU ([`gpu`]). Each check returns a report
//! (its statistic, the worst input, the bound, and [`Check::pass`]) and has an `assert_*` form
//! that panics with the report:
//!
//! | check | identity | report |
//! |---|---|---|
//! | [`furnace`] | ∫ f (n·l) dω_l ≤ 1 for every v (quadrature error [`FURNACE_QUADRATURE_ERROR`]) | [`FurnaceReport`] |
//! | [`reciprocity`] | f(v, l) = f(l, v) | [`ReciprocityReport`] |
//! | [`values`] | f finite everywhere, ≥ 0 above the horizon | [`ValuesReport`] |
//! | [`normalisation`] | ∫ D(h) (n·h) dω_h = 1 | [`MicrofacetReport`] |
//! | [`projected_area`] | ∫ G1(v) max(0, v·h) D(h) dω_h = n·v | [`MicrofacetReport`] |
//! | [`chi_square`] | a sampler's histogram fits its stated density | [`ChiSquareReport`] |
//!
//! ```
//! use glam::DVec3;
//! use refshade::testing::{assert_furnace, assert_reciprocal, furnace, Check};
//!
//! // Lambert with albedo 0.8: reflects 0.8 of what it receives, from every direction.
//! let lambert = |_v: DVec3, _l: DVec3| DVec3::splat(0.8 / std::f64::consts::PI);
//! assert_furnace(lambert);
//! assert_reciprocal(lambert);
//! // A lobe that reflects 1% more than it receives fails, and says where.
//! let bright = |_v: DVec3, _l: DVec3| DVec3::splat(1.01 / std::f64::consts::PI);
//! assert!(!furnace(bright).pass());
//! ```

use std::fmt;

use glam::DVec3;

mod call;
mod chi_square;
mod energy;
mod microfacet;
pub mod quadrature;
pub mod strategies;
mod values;

#[cfg(feature = "gpu")]
pub mod gpu;

pub use call::{catalogue_brdf, BrdfCall, CallError, Operand, Quantity, MAX_REALS};
pub use chi_square::{
    assert_sampler_matches, chi_square, chi_square_survival, ChiSquare, ChiSquareReport,
};
pub use energy::{
    assert_furnace, directional_albedo, furnace, Furnace, FurnaceReport, DEFAULT_ENERGY_TOLERANCE,
    DEFAULT_LOBE_WIDTH, FURNACE_QUADRATURE_ERROR,
};
pub use microfacet::{
    assert_normalised, assert_projected_area, normalisation, normalisation_within, projected_area,
    projected_area_within, MicrofacetReport, DEFAULT_NORMALISATION_TOLERANCE,
    DEFAULT_PROJECTED_AREA_TOLERANCE,
};
pub use values::{
    assert_finite_and_non_negative, assert_reciprocal, configurations, default_configurations,
    pairs, reciprocity, values, Configuration, Reciprocity, ReciprocityReport, ValuesReport,
    DEFAULT_CONFIGURATIONS, DEFAULT_RECIPROCITY_TOLERANCE, GPU_RECIPROCITY_TOLERANCE,
};

/// A check's report: whether it passed, and (through `Display`) what it found.
pub trait Check: fmt::Display {
    /// True when the check holds within its bound.
    fn pass(&self) -> bool;

    /// Panics with the report unless the check passed.
    #[track_caller]
    fn assert(&self) {
        if !self.pass() {
            panic!("{self}");
        }
    }
}

/// One configuration of shading geometry: the normal, the view and light directions, the
/// half vector, and every cosine of them, all derived from the same vectors.
#[derive(Clone, Copy, PartialEq)]
pub struct Geometry {
    /// The surface normal.
    pub n: DVec3,
    /// The direction towards the viewer.
    pub v: DVec3,
    /// The direction towards the light.
    pub l: DVec3,
    /// The half vector normalize(v + l) (zero when v = −l).
    pub h: DVec3,
    /// n·v.
    pub n_dot_v: f64,
    /// n·l.
    pub n_dot_l: f64,
    /// n·h.
    pub n_dot_h: f64,
    /// v·h (equal to l·h).
    pub v_dot_h: f64,
}

impl Geometry {
    /// The geometry of unit vectors `n`, `v` and `l`.
    pub fn new(n: DVec3, v: DVec3, l: DVec3) -> Geometry {
        let h = (v + l).normalize_or_zero();
        Geometry {
            n,
            v,
            l,
            h,
            n_dot_v: n.dot(v),
            n_dot_l: n.dot(l),
            n_dot_h: n.dot(h),
            v_dot_h: v.dot(h),
        }
    }

    /// The geometry of `v` and `l` in the local frame, n = +Z.
    pub fn local(v: DVec3, l: DVec3) -> Geometry {
        Geometry::new(DVec3::Z, v, l)
    }

    /// v and l in the frame of n (n = +Z), for a BRDF written in the local frame.
    pub fn to_local(&self) -> (DVec3, DVec3) {
        let t = self.n.any_orthonormal_vector();
        let b = self.n.cross(t);
        let local = |d: DVec3| DVec3::new(d.dot(t), d.dot(b), d.dot(self.n));
        (local(self.v), local(self.l))
    }
}

/// The angle of a cosine, in degrees.
fn degrees(c: f64) -> f64 {
    c.clamp(-1.0, 1.0).acos().to_degrees()
}

impl fmt::Display for Geometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (v, l) = self.to_local();
        let azimuth = (l.y.atan2(l.x) - v.y.atan2(v.x))
            .to_degrees()
            .rem_euclid(360.0);
        write!(
            f,
            "θv {:.2}°, θl {:.2}°, Δφ {:.2}° (n·v {:.6}, n·l {:.6}, n·h {:.6}, v·h {:.6})",
            degrees(self.n_dot_v),
            degrees(self.n_dot_l),
            azimuth,
            self.n_dot_v,
            self.n_dot_l,
            self.n_dot_h,
            self.v_dot_h
        )
    }
}

impl fmt::Debug for Geometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Geometry {{ {self}, n {}, v {}, l {} }}",
            self.n, self.v, self.l
        )
    }
}
