//! Punctual lights: distance and cone falloffs.
//!
//! Twin: `shaders/light.wgsl`.

use crate::real::Real;

/// Windowed inverse-square falloff of a point or spot light of influence `radius`,
/// saturate(1 − (d/r)⁴)² / (d² + 1) [Karis 2013]: 1/d² far inside the radius, exactly 0
/// at and beyond it, and finite at d = 0 (the + 1 stands for a light 1 unit across).
///
/// d is clamped to ≥ 0 and to at most 1e18, r to ≥ 1e-18. The window is evaluated as
/// (1 − d/r)(1 + d/r)(1 + (d/r)²) so that it keeps its precision as d approaches r.
#[inline]
pub fn distance_falloff<T: Real>(distance: T, radius: T) -> T {
    let d = distance.clamp_to(T::ZERO, T::lit(1e18));
    let r = radius.max(T::lit(1e-18));
    let x = (d / r).min(T::ONE);
    // 1 − x⁴ = (1 − x)(1 + x)(1 + x²), with 1 − x = (r − d)/r exact near the edge, where
    // the subtraction from 1 would cancel.
    let window = ((r - d).max(T::ZERO) / r * (T::ONE + x) * (T::ONE + x * x)).saturate();
    window * window / (d * d + T::ONE)
}

/// Smooth cone falloff of a spot light, t² with t = saturate((cos θ − cos_outer) /
/// (cos_inner − cos_outer)) [Frostbite, Lagarde and de Rousiers 2014]: 1 inside the inner
/// cone, 0 outside the outer one.
///
/// The cosines are clamped to [−1, 1]; the denominator to ≥ 1e-4, so equal cones give a
/// hard edge.
#[inline]
pub fn spot_falloff<T: Real>(cos_theta: T, cos_outer: T, cos_inner: T) -> T {
    let c = cos_theta.clamp_to(-T::ONE, T::ONE);
    let outer = cos_outer.clamp_to(-T::ONE, T::ONE);
    let inner = cos_inner.clamp_to(-T::ONE, T::ONE);
    let t = ((c - outer) / (inner - outer).max(T::lit(1e-4))).saturate();
    t * t
}
