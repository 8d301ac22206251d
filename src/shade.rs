//! The per-fragment model of a metallic-roughness renderer: indirect light by the split sum,
//! direct light from up to [`MAX_LIGHTS`] punctual lights, emission, tone mapping and the
//! display transfer.
//!
//! Twin: `shaders/shade.wgsl`. The texture reads stay with the caller (a renderer binds its
//! own maps): [`IndirectLight`] carries what it read from the prefiltered environment, the
//! irradiance and the DFG LUT.

use crate::brdf::{brdf_metallic_roughness, fresnel_schlick_roughness, MIN_SHADE_N_DOT_V};
use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::color::{encode_color, Transfer};
use crate::ibl::{diffuse_ibl, multiscatter_ibl, specular_ibl};
use crate::light::{light_incidence, Incidence, PunctualLight, MAX_LIGHTS};
use crate::material::MaterialSurface;
use crate::real::{Real, Roughness, Vector3};
use crate::tonemap::{tonemap, Tonemapper};

/// What a fragment read from the image-based light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndirectLight<T: Real> {
    /// Prefiltered radiance towards reflect(−v, n), at lod `roughness_to_lod(r, levels)`.
    pub prefiltered: T::Vec3,
    /// Irradiance E(n) (for instance [`sh9_irradiance`](crate::ibl::sh9_irradiance)).
    pub irradiance: T::Vec3,
    /// The DFG LUT's (scale, bias) at [`dfg_lut_uv`](crate::ibl::dfg_lut_uv)(n·v, r).
    pub dfg: T::Vec2,
}

choice! {
    /// The split sum of the indirect specular light, in the order of the WGSL `multiscatter`
    /// codes.
    pub enum Scattering (past the last: Single) {
        /// Single scattering: prefiltered · (F_r · scale + bias) [Karis 2013].
        Single = "single",
        /// Multiple scattering, which conserves energy [Fdez-Agüera 2019].
        Multiple = "multiple",
    }
}

/// How a fragment is shaded and written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShadeOptions {
    /// Transfer of the authored colours (material and light colours).
    pub transfer: Transfer,
    /// The split sum of the indirect light.
    pub scattering: Scattering,
    /// The tone mapper.
    pub tonemap: Tonemapper,
    /// Transfer of the output.
    pub output: Transfer,
}

impl Default for ShadeOptions {
    /// Display gamma 2.2 in and out, Uncharted 2 [Hable 2010], multiple scattering.
    fn default() -> Self {
        ShadeOptions {
            transfer: Transfer::Gamma,
            scattering: Scattering::Multiple,
            tonemap: Tonemapper::Uncharted2,
            output: Transfer::Gamma,
        }
    }
}

/// A shaded fragment: display colour and alpha, the RGBA a renderer writes and blends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment<T: Real> {
    /// Display-encoded colour (linear for the output transfer `linear`).
    pub color: T::Vec3,
    /// Alpha: opacity × base alpha.
    pub alpha: T,
}

/// f0 = mix(0.04, albedo, metallic), as two non-negative terms (as in
/// [`brdf_metallic_roughness`]).
#[inline]
fn base_reflectance<T: Real>(surface: &MaterialSurface<T>) -> T::Vec3 {
    let m = surface.metallic.saturate();
    T::Vec3::splat(T::lit(0.04) * (T::ONE - m)) + surface.albedo.saturate() * m
}

/// Radiance reflected towards `v` from one light: the metallic-roughness BRDF (Lambert plus
/// Cook-Torrance, diffuse weighted by (1 − F)(1 − metallic)) times E · n·l [Karis 2013].
///
/// n and v are unit vectors; light from below the surface (n·l ≤ 0) gives 0.
#[inline]
pub fn shade_light<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    incidence: &Incidence<T>,
) -> T::Vec3 {
    let l = incidence.l;
    let n_dot_l = n.dot(l);
    // Written so that a NaN cosine also leaves.
    if n_dot_l.is_nan() || n_dot_l <= T::ZERO {
        return T::Vec3::splat(T::ZERO);
    }
    let h = (v + l).normalize_or(n);
    let f = brdf_metallic_roughness::<T>(
        surface.albedo,
        surface.metallic,
        Roughness(surface.roughness),
        n.dot(v),
        n_dot_l,
        n.dot(h).saturate(),
        v.dot(h).saturate(),
    );
    f * incidence.radiance * n_dot_l.min(T::ONE)
}

/// Direct light from `lights` (the first [`MAX_LIGHTS`] of them), summed in order: the
/// one pass over a `LightList` that leaves the loop at its count.
///
/// Rust only: WGSL cannot pass a pointer to a uniform or storage array into a function, and
/// a by-value `LightList` is a 6.4 KB local copy indexed in a loop, which drivers lower badly
/// (see docs/pipeline.md). A shader loops over
/// its own binding instead, calling [`shade_light`] with [`light_incidence`] for each light
/// below the count, as `shaders/render.wgsl` does.
#[inline]
pub fn shade_lights<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    position: T::Vec3,
    lights: &[PunctualLight<T>],
    transfer: Transfer,
) -> T::Vec3 {
    let count = lights.len().min(MAX_LIGHTS);
    let mut sum = T::Vec3::splat(T::ZERO);
    for light in &lights[..count] {
        sum = sum + shade_light(surface, n, v, &light_incidence(light, position, transfer));
    }
    sum
}

/// Indirect light by the split sum, times occlusion [Karis 2013]; shade-level, so n·v is
/// clamped to ≥ 1e-4 and roughness to [0.045, 1], the values the caller's reads should use
/// too. Single scattering
/// ([`Scattering::Single`]): specular_ibl + (1 − F_r)(1 − metallic) · diffuse_ibl, F_r the
/// roughness-aware Fresnel at n·v. Multiple scattering ([`Scattering::Multiple`]): E = FssEss + FmsEms of
/// [`multiscatter_ibl`] weights the prefiltered radiance, and (1 − E)(1 − metallic) the
/// diffuse [Fdez-Agüera 2019], which conserves energy: a white dielectric or metal in a uniform
/// environment reflects it exactly.
#[inline]
pub fn shade_indirect<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    indirect: &IndirectLight<T>,
    scattering: Scattering,
) -> T::Vec3 {
    let n_dot_v = n.dot(v).clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
    // Shade-level: the roughness that the LUT and the prefiltered level were read at.
    let roughness = Roughness(
        surface
            .roughness
            .clamp_to(T::lit(crate::brdf::MIN_SHADE_ROUGHNESS), T::ONE),
    );
    let f0 = base_reflectance(surface);
    let one = T::Vec3::splat(T::ONE);
    let diffuse_weight = T::ONE - surface.metallic.saturate();
    let diffuse = diffuse_ibl::<T>(surface.albedo, indirect.irradiance);
    let light = if scattering == Scattering::Multiple {
        let e = multiscatter_ibl::<T>(f0, indirect.dfg);
        let prefiltered = indirect
            .prefiltered
            .map(|x| x.clamp_to(T::ZERO, T::lit(crate::ibl::RADIANCE_CAP)));
        prefiltered * e + diffuse * (one - e).map(|x| x.max(T::ZERO)) * diffuse_weight
    } else {
        let f = fresnel_schlick_roughness::<T>(f0, n_dot_v, roughness);
        specular_ibl::<T>(indirect.prefiltered, f0, n_dot_v, roughness, indirect.dfg)
            + diffuse * (one - f) * diffuse_weight
    };
    light * surface.occlusion.saturate()
}

catalogue! {
    module: Shade;

    /// A linear colour for display: [`tonemap`] with `tonemap`, then [`encode_color`] with
    /// `transfer`.
    // The absolute bound: aces_hill and khr_pbr_neutral err by up to 6e-7 near 0, which
    // the display curve's slope there (c^(1/2.2) is steep near 0) multiplies; 1M random
    // inputs reached 6.5e-7 (aces-hill, gamma), far below an 8-bit step (2e-3).
    #[entry(formula = "encode_color(tonemap(rgb, tonemapper), transfer)",
            source = "Hable 2010 (Uncharted 2); display gamma 2.2", tolerance = Tolerance::new(24.0, 1e-5), gpu_tolerance = Tolerance::new(48.0, 1e-5))]
    #[inline]
    pub fn display_color<T: Real>(
        #[Radiance] rgb: T::Vec3,
        #[choice] tonemapper: Tonemapper,
        #[choice] transfer: Transfer,
    ) -> T::Vec3 {
        encode_color::<T>(tonemap::<T>(rgb, tonemapper), transfer)
    }
}

/// The linear radiance leaving a fragment towards `v`: [`shade_indirect`] + `direct` (the
/// lights' sum, [`shade_lights`]) + emission.
#[inline]
pub fn shade_radiance<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    indirect: &IndirectLight<T>,
    direct: T::Vec3,
    scattering: Scattering,
) -> T::Vec3 {
    shade_indirect(surface, n, v, indirect, scattering) + direct + surface.emissive
}

/// A whole fragment: [`shade_radiance`] through [`display_color`], with the surface's alpha.
#[inline]
pub fn shade_fragment<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    indirect: &IndirectLight<T>,
    direct: T::Vec3,
    options: &ShadeOptions,
) -> Fragment<T> {
    let radiance = shade_radiance(surface, n, v, indirect, direct, options.scattering);
    Fragment {
        color: display_color::<T>(radiance, options.tonemap, options.output),
        alpha: surface.alpha.saturate(),
    }
}
