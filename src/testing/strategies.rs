//! Proptest strategies that generate what shading code receives. Each shrinks towards the
//! simplest case (normal incidence, roughness 0, black) and prints readably: a failing
//! [`Geometry`] shows its angles in degrees and every cosine.

use glam::DVec3;
use proptest::prelude::*;

use super::Geometry;
use crate::brdf::MIN_SHADE_ROUGHNESS;
use crate::catalogue::Domain;
use crate::{Alpha, Roughness};

/// A polar angle in degrees in `[0, max]`: mostly uniform, with a share exactly at `max`
/// (grazing, for 90) and within a degree of it.
fn polar(max: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.0..=max,
        1 => Just(max),
        1 => (max - 1.0)..=max,
    ]
}

/// The geometry of angles (degrees) about `n`: v at θv in the plane of the frame's tangent,
/// l at θl and azimuth Δφ from it.
fn about(n: DVec3, theta_v: f64, theta_l: f64, delta_phi: f64) -> Geometry {
    let t = n.any_orthonormal_vector();
    let b = n.cross(t);
    let (sv, cv) = theta_v.to_radians().sin_cos();
    let (sl, cl) = theta_l.to_radians().sin_cos();
    let (sp, cp) = delta_phi.to_radians().sin_cos();
    let v = t * sv + n * cv;
    let l = (t * cp + b * sp) * sl + n * cl;
    Geometry::new(n, v.normalize(), l.normalize())
}

fn defined(g: &Geometry) -> bool {
    g.h != DVec3::ZERO
}

/// A unit normal: shrinks to +Z.
pub fn normal() -> impl Strategy<Value = DVec3> {
    (0.0..=180.0f64, 0.0..360.0f64).prop_map(|(theta, phi)| {
        let (st, ct) = theta.to_radians().sin_cos();
        let (sp, cp) = phi.to_radians().sin_cos();
        DVec3::new(st * cp, st * sp, ct)
    })
}

/// v and l above the horizon of n = +Z (the local frame of a BRDF closure), grazing ones
/// included (n·v or n·l exactly 0).
pub fn local_geometry() -> impl Strategy<Value = Geometry> {
    (polar(90.0), polar(90.0), 0.0..=360.0f64)
        .prop_map(|(tv, tl, dp)| about(DVec3::Z, tv, tl, dp))
        .prop_filter("v = -l has no half vector", defined)
}

/// v and l above the horizon of a normal of any orientation, grazing ones included.
pub fn geometry() -> impl Strategy<Value = Geometry> {
    (normal(), polar(90.0), polar(90.0), 0.0..=360.0f64)
        .prop_map(|(n, tv, tl, dp)| about(n, tv, tl, dp))
        .prop_filter("v = -l has no half vector", defined)
}

/// v and l anywhere on the sphere about a normal of any orientation: back-facing (n·v < 0 or
/// n·l < 0) as often as not, which shading code receives from interpolated normals.
pub fn back_facing_geometry() -> impl Strategy<Value = Geometry> {
    (normal(), polar(180.0), polar(180.0), 0.0..=360.0f64)
        .prop_map(|(n, tv, tl, dp)| about(n, tv, tl, dp))
        .prop_filter("v = -l has no half vector", defined)
}

/// Perceptual roughness in `[0, 1]`, both ends included.
pub fn perceptual_roughness() -> impl Strategy<Value = Roughness<f64>> {
    prop_oneof![6 => 0.0..=1.0f64, 1 => Just(0.0), 1 => Just(1.0)].prop_map(Roughness)
}

/// Perceptual roughness in `[0.045, 1]`: what the shade-level functions clamp it to.
pub fn shade_roughness() -> impl Strategy<Value = Roughness<f64>> {
    prop_oneof![6 => MIN_SHADE_ROUGHNESS..=1.0f64, 1 => Just(MIN_SHADE_ROUGHNESS), 1 => Just(1.0)]
        .prop_map(Roughness)
}

/// GGX α = r² of [`perceptual_roughness`], 0 included.
pub fn alpha() -> impl Strategy<Value = Alpha<f64>> {
    perceptual_roughness().prop_map(|r| r.alpha())
}

/// GGX α of [`shade_roughness`], from 0.045² = 0.002025.
pub fn shade_alpha() -> impl Strategy<Value = Alpha<f64>> {
    shade_roughness().prop_map(|r| r.alpha())
}

/// A reflectance or factor in `[0, 1]` (f0, f90, metallic), both ends included.
pub fn reflectance() -> impl Strategy<Value = f64> {
    prop_oneof![6 => 0.0..=1.0f64, 1 => Just(0.0), 1 => Just(1.0)]
}

/// A linear colour in `[0, 1]³` (albedo, f0).
pub fn linear_rgb() -> impl Strategy<Value = DVec3> {
    (reflectance(), reflectance(), reflectance()).prop_map(|(r, g, b)| DVec3::new(r, g, b))
}

/// A display-referred colour: an 8-bit code per channel over 255, as a texture holds it.
pub fn display_rgb() -> impl Strategy<Value = DVec3> {
    (any::<u8>(), any::<u8>(), any::<u8>())
        .prop_map(|(r, g, b)| DVec3::new(r as f64, g as f64, b as f64) / 255.0)
}

/// Linear radiance from 1e-6 to 1e6, evenly in its logarithm, and exactly 0.
pub fn radiance() -> impl Strategy<Value = f64> {
    prop_oneof![6 => (-6.0..=6.0f64).prop_map(|e| 10f64.powf(e)), 1 => Just(0.0)]
}

/// An RGB radiance, each channel from [`radiance`].
pub fn radiance_rgb() -> impl Strategy<Value = DVec3> {
    (radiance(), radiance(), radiance()).prop_map(|(r, g, b)| DVec3::new(r, g, b))
}

/// A value of the hostile table of `domain` (NaN, infinities, values just outside the
/// domain and far beyond it), which [`crate::inputs::hostile`] feeds the GPU check.
pub fn hostile(domain: Domain) -> impl Strategy<Value = f64> {
    proptest::sample::select(domain.hostile().to_vec())
}
