//! Punctual lights: distance and cone falloffs.
//!
//! Twin: `shaders/light.wgsl`.

use crate::real::{Real, Vector3};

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

/// The light kinds of [`PunctualLight::kind`], by code.
pub const LIGHT_KINDS: &[&str] = &["directional", "point", "spot"];

/// The most lights one shading pass takes: the length of the WGSL `LightList` array.
pub const MAX_LIGHTS: usize = 100;

/// A punctual light (glTF KHR_lights_punctual).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PunctualLight<T: Real> {
    /// World position (point and spot lights).
    pub position: T::Vec3,
    /// 0 directional, 1 point, 2 spot (see [`LIGHT_KINDS`]); codes past 2 emit nothing.
    pub kind: u32,
    /// The direction the light travels (directional and spot lights); need not be unit length.
    pub direction: T::Vec3,
    /// Influence radius of the windowed falloff, [`distance_falloff`] (point and spot).
    pub range: T,
    /// Colour, display-encoded like the material's colours, in `[0, 1]³`.
    pub color: T::Vec3,
    /// Linear intensity, ≥ 0: irradiance at normal incidence for a directional light, radiant
    /// intensity (at 1 unit, before the falloff's + 1) for the others.
    pub intensity: T,
    /// Cosine of the spot's outer cone angle.
    pub cos_outer: T,
    /// Cosine of the spot's inner cone angle.
    pub cos_inner: T,
}

/// Light arriving at a point: the unit direction towards the light and the radiance-like
/// quantity E (irradiance at normal incidence) that the BRDF times n·l turns into radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incidence<T: Real> {
    /// Unit direction from the point towards the light; zero when there is none (a point
    /// light at the point itself, a zero direction).
    pub l: T::Vec3,
    /// Linear irradiance at normal incidence, per channel.
    pub radiance: T::Vec3,
}

/// The light that `light` sends to `position`: colour decoded by `transfer`
/// ([`decode_color`](crate::color::decode_color)) times intensity, times
/// [`distance_falloff`] for point and spot lights, times [`spot_falloff`] of the angle to the
/// spot's axis. Intensity is clamped to `[0, 1e18]`.
#[inline]
pub fn light_incidence<T: Real>(
    light: &PunctualLight<T>,
    position: T::Vec3,
    transfer: u32,
) -> Incidence<T> {
    let zero = T::Vec3::splat(T::ZERO);
    let emitted = crate::color::decode_color::<T>(light.color, transfer)
        * light.intensity.clamp_to(T::ZERO, T::lit(1e18));
    let axis = light.direction.normalize_or(zero);
    match light.kind {
        0 => Incidence {
            l: axis * -T::ONE,
            radiance: emitted,
        },
        1 | 2 => {
            let to_light = light.position - position;
            let d2 = to_light.dot(to_light);
            let l = to_light.normalize_or(zero);
            let mut attenuation = distance_falloff(d2.sqrt(), light.range);
            if light.kind == 2 {
                attenuation =
                    attenuation * spot_falloff(-l.dot(axis), light.cos_outer, light.cos_inner);
            }
            Incidence {
                l,
                radiance: emitted * attenuation,
            }
        }
        _ => Incidence {
            l: zero,
            radiance: zero,
        },
    }
}
