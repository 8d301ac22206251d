//! Punctual lights: distance and cone falloffs.
//!
//! Twin: `shaders/light.wgsl`.

use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::color::Transfer;
use crate::real::{Real, Vector3};

catalogue! {
    module: Light;

    /// Windowed inverse-square falloff of a point or spot light of influence `radius`,
    /// saturate(1 − (d/r)⁴)² / (d² + 1): 1/d² far inside the radius, exactly 0
    /// at and beyond it, and finite at d = 0 (the + 1 stands for a light 1 unit across).
    ///
    /// d is clamped to ≥ 0 and to at most 1e18, r to ≥ 1e-18. The window is evaluated as
    /// (1 − d/r)(1 + d/r)(1 + (d/r)²) so that it keeps its precision as d approaches r.
    #[entry(formula = "saturate(1 − (d/r)⁴)² / (d² + 1)",
            source = "Karis 2013", tolerance = Tolerance::ulp(12.0))]
    #[inline]
    pub fn distance_falloff<T: Real>(#[Distance] distance: T, #[Distance] radius: T) -> T {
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
    #[entry(formula = "t², t = saturate((cos θ − cos_outer) / (cos_inner − cos_outer))",
            source = "Lagarde and de Rousiers 2014", tolerance = Tolerance::new(8.0, 1e-6))]
    #[inline]
    pub fn spot_falloff<T: Real>(
        #[SignedCosine] cos_theta: T,
        #[SignedCosine] cos_outer: T,
        #[SignedCosine] cos_inner: T,
    ) -> T {
        let c = cos_theta.clamp_to(-T::ONE, T::ONE);
        let outer = cos_outer.clamp_to(-T::ONE, T::ONE);
        let inner = cos_inner.clamp_to(-T::ONE, T::ONE);
        let t = ((c - outer) / (inner - outer).max(T::lit(1e-4))).saturate();
        t * t
    }
}

choice! {
    /// The kind of a [`PunctualLight`] (glTF KHR_lights_punctual), in the order of the WGSL
    /// `kind` codes; the WGSL twin sends no light for a code past the last.
    pub enum LightKind {
        /// Parallel light from infinitely far along `direction`.
        Directional = "directional",
        /// Light from `position` in every direction.
        Point = "point",
        /// Light from `position` within a cone about `direction`.
        Spot = "spot",
    }
}

pub use crate::limits::MAX_LIGHTS;

/// A punctual light (glTF KHR_lights_punctual).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PunctualLight<T: Real> {
    /// World position (point and spot lights).
    pub position: T::Vec3,
    /// Directional, point or spot.
    pub kind: LightKind,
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
    transfer: Transfer,
) -> Incidence<T> {
    let zero = T::Vec3::splat(T::ZERO);
    let emitted = crate::color::decode_color::<T>(light.color, transfer)
        * light.intensity.clamp_to(T::ZERO, T::lit(1e18));
    let axis = light.direction.normalize_or(zero);
    match light.kind {
        LightKind::Directional => Incidence {
            l: axis * -T::ONE,
            radiance: emitted,
        },
        LightKind::Point | LightKind::Spot => {
            let to_light = light.position - position;
            let d2 = to_light.dot(to_light);
            let l = to_light.normalize_or(zero);
            let mut attenuation = distance_falloff(d2.sqrt(), light.range);
            if light.kind == LightKind::Spot {
                attenuation =
                    attenuation * spot_falloff(-l.dot(axis), light.cos_outer, light.cos_inner);
            }
            Incidence {
                l,
                radiance: emitted * attenuation,
            }
        }
    }
}
