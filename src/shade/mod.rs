//! The per-fragment model of a metallic-roughness renderer with glTF's material extensions:
//! indirect light by the split sum, direct light from up to [`MAX_LIGHTS`] punctual lights,
//! emission, tone mapping and the display transfer.
//!
//! Twin: `shaders/shade.wgsl`. The texture reads stay with the caller (a renderer binds its
//! own maps): [`IndirectLight`] carries what it read from the prefiltered environment, the
//! irradiance and the DFG LUT, and for the extensions the coat's reads, the sheen's and the
//! light arriving through the surface; [`shade_light`] takes the sheen table's reads.
//!
//! The layers are stacked as glTF 2.0's appendix B and its extensions order them: the
//! dielectric (with KHR_materials_specular's f0, f90 and strength, KHR_materials_ior's
//! index, its diffuse partly replaced by KHR_materials_transmission's lobe) mixed with the
//! metal by metallic, both Fresnel terms replaced in part by KHR_materials_iridescence's
//! film, the lobe made anisotropic by KHR_materials_anisotropy; then the sheen over that
//! (KHR_materials_sheen's albedo scaling), then the clear coat over everything
//! (KHR_materials_clearcoat). A layer whose strength is zero is not evaluated, so a material
//! without extensions costs what the core model costs and shades bit for bit as it does
//! (tests/absent_extensions.rs).

use crate::brdf::{d_charlie, MIN_SHADE_N_DOT_V, MIN_SHADE_ROUGHNESS};
use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::clearcoat::{specular_clearcoat, CoatVisibility, CLEARCOAT_F0};
use crate::color::{encode_color, Transfer};
use crate::ibl::{diffuse_ibl, radiance};
use crate::light::{light_incidence, Incidence, PunctualLight, MAX_LIGHTS};
use crate::material::MaterialSurface;
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};
use crate::sheen::v_sheen_charlie;
use crate::tonemap::{tonemap, Tonemapper};
use crate::transmission::volume_attenuation;

mod layers;
pub(crate) use layers::has_sheen;
use layers::{
    anisotropy_frame, base_brdf, base_reflectance, coat_fresnel, coat_normal, over_sheen,
    split_lobes, split_sum, transmitted_light, under_coat,
};

/// What a fragment read from the image-based light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndirectLight<T: Real> {
    /// Prefiltered radiance towards reflect(−v, n), at lod `roughness_to_lod(r, levels)`.
    pub prefiltered: T::Vec3,
    /// Irradiance E(n) (for instance [`sh9_irradiance`](crate::ibl::sh9_irradiance)).
    pub irradiance: T::Vec3,
    /// The DFG LUT's (scale, bias) at [`dfg_lut_uv`](crate::ibl::dfg_lut_uv)(n·v, r).
    pub dfg: T::Vec2,
    /// The coat's prefiltered radiance, towards reflect(−v, n_c) at lod
    /// `roughness_to_lod(r_c, levels)`; read only where the surface has a clear coat.
    pub clearcoat_prefiltered: T::Vec3,
    /// The DFG LUT at (n_c·v, r_c); read only where the surface has a clear coat.
    pub clearcoat_dfg: T::Vec2,
    /// The sheen's prefiltered radiance: the GGX-prefiltered environment towards
    /// reflect(−v, n) at the lod of the sheen roughness, which stands for the
    /// Charlie-prefiltered one (as Filament reads it); read only where the sheen colour is not black.
    pub sheen_prefiltered: T::Vec3,
    /// The sheen table's E(n·v, r_s) (`lut::SheenLut`); read only with sheen.
    pub sheen_albedo: T,
    /// Radiance arriving through the surface: what lies behind it along
    /// [`refraction_direction`](crate::transmission::refraction_direction)(v, n, 1 / ior)
    /// (along −v for a thin wall), at the lod of the roughness r · clamp(2 ior − 2, 0, 1);
    /// read only where the surface transmits.
    pub transmitted: T::Vec3,
}

impl<T: Real> IndirectLight<T> {
    /// The core model's reads, the extensions' left zero (what a material without them
    /// needs).
    pub fn new(prefiltered: T::Vec3, irradiance: T::Vec3, dfg: T::Vec2) -> Self {
        let zero = T::Vec3::splat(T::ZERO);
        IndirectLight {
            prefiltered,
            irradiance,
            dfg,
            clearcoat_prefiltered: zero,
            clearcoat_dfg: T::Vec2::new(T::ZERO, T::ZERO),
            sheen_prefiltered: zero,
            sheen_albedo: T::ZERO,
            transmitted: zero,
        }
    }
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

/// Radiance reflected towards `v` from one light, the layers stacked as glTF orders them
/// (module docs): the base's BRDF (the metallic-roughness BRDF of Karis 2013, Lambert plus
/// Cook-Torrance with the diffuse weighted by (1 − F)(1 − metallic), and the extensions' terms)
/// times E · n·l, the sheen's Charlie lobe (`d_charlie`, `v_sheen_charlie`) over it, and the
/// coat's lobe ([`specular_clearcoat`], height-correlated) over that.
///
/// The sheen lobe is divided by E(n·v) where that passes 1 (a departure from the extension,
/// whose Λ fit lets the lobe alone reflect up to 2.8 times what it receives), so that no
/// stack exceeds the furnace.
///
/// n and v are unit vectors. `sheen_e` is the sheen table's (E(n·v), E(n·l)) at the
/// sheen roughness, read only where the sheen colour is not black (pass zeros otherwise).
/// Light from below the surface (n·l ≤ 0) gives 0, except what transmission lets through.
#[inline]
pub fn shade_light<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    incidence: &Incidence<T>,
    sheen_e: T::Vec2,
) -> T::Vec3 {
    let l = incidence.l;
    let n_dot_l = n.dot(l);
    // Written so that a NaN cosine also leaves.
    if n_dot_l.is_nan() || n_dot_l <= T::ZERO {
        if surface.transmission > T::ZERO && n_dot_l < T::ZERO {
            return transmitted_light(surface, n, v, incidence, sheen_e);
        }
        return T::Vec3::splat(T::ZERO);
    }
    let h = (v + l).normalize_or(n);
    let cosine = n_dot_l.min(T::ONE);
    let base = base_brdf(surface, n, v, l, h) * incidence.radiance * cosine;
    let sheen = if has_sheen(surface) {
        let r = surface.sheen_roughness.saturate();
        let alpha = Alpha(r * r);
        let lobe =
            d_charlie(n.dot(h).saturate(), alpha) * v_sheen_charlie(n.dot(v), n_dot_l, alpha);
        // Where the lobe reflects more than it receives (E(n·v) > 1, Estevez and Kulla's Λ
        // at low roughness and grazing views), it is scaled to reflect what it receives, as
        // the indirect light's min(E, 1) does, so that the stack keeps to the furnace.
        let keep = T::ONE / sheen_e.x().max(T::ONE);
        surface.sheen_color.saturate() * incidence.radiance * (lobe * cosine * keep)
    } else {
        T::Vec3::splat(T::ZERO)
    };
    let layered = over_sheen(surface, base, sheen, sheen_e.x(), sheen_e.y());
    let coat = if surface.clearcoat > T::ZERO {
        let n_c = coat_normal(surface, n);
        let n_c_dot_l = n_c.dot(l);
        if n_c_dot_l > T::ZERO {
            let lobe = specular_clearcoat::<T>(
                n_c.dot(v),
                n_c_dot_l,
                n_c.dot(h).saturate(),
                v.dot(h).saturate(),
                Roughness(surface.clearcoat_roughness),
                CoatVisibility::HeightCorrelated,
            );
            incidence.radiance * (lobe * n_c_dot_l.min(T::ONE))
        } else {
            T::Vec3::splat(T::ZERO)
        }
    } else {
        T::Vec3::splat(T::ZERO)
    };
    under_coat(surface, layered, coat, coat_fresnel(surface, n, v))
}

/// Direct light from `lights` (the first [`MAX_LIGHTS`] of them), summed in order: the
/// one pass over a `LightList` that leaves the loop at its count. `sheen_e_v` is the sheen
/// table's E(n·v) at the sheen roughness and `sheen_e_l(n·l)` reads its E(n·l): the two
/// components of [`shade_light`]'s `sheen_e`, used only where the sheen colour is not black
/// (pass 0 and `|_| 0` otherwise).
///
/// Rust only: WGSL cannot pass a pointer to a uniform or storage array into a function, and
/// a by-value `LightList` is a 6.4 KB local copy indexed in a loop, which drivers lower badly
/// (see docs/pipeline.md). A shader loops over
/// its own binding instead, calling [`shade_light`] with [`light_incidence`] for each light
/// below the count, as `shaders/render.wgsl` does.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn shade_lights<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    position: T::Vec3,
    lights: &[PunctualLight<T>],
    transfer: Transfer,
    sheen_e_v: T,
    sheen_e_l: impl Fn(T) -> T,
) -> T::Vec3 {
    let count = lights.len().min(MAX_LIGHTS);
    let sheen = has_sheen(surface);
    let mut sum = T::Vec3::splat(T::ZERO);
    for light in &lights[..count] {
        let incidence = light_incidence(light, position, transfer);
        let e_l = if sheen {
            sheen_e_l(n.dot(incidence.l).saturate())
        } else {
            T::ZERO
        };
        sum = sum + shade_light(surface, n, v, &incidence, T::Vec2::new(sheen_e_v, e_l));
    }
    sum
}

/// Indirect light by the split sum, times occlusion [Karis 2013]; shade-level, so n·v is
/// clamped to ≥ 1e-4 and roughness to [0.045, 1], the values the caller's reads should use
/// too. Single scattering
/// ([`Scattering::Single`]): specular_ibl + (1 − F_r)(1 − metallic) · diffuse_ibl, F_r the
/// roughness-aware Fresnel at n·v. Multiple scattering ([`Scattering::Multiple`]): E = FssEss + FmsEms of
/// [`multiscatter_ibl`](crate::ibl::multiscatter_ibl) weights the prefiltered radiance, and (1 − E)(1 − metallic) the
/// diffuse [Fdez-Agüera 2019], which conserves energy: a white dielectric or metal in a uniform
/// environment reflects it exactly.
///
/// The extensions' layers, each only where its strength is not 0: transmission replaces
/// that share of the diffuse by the light arriving through the surface, times the albedo and
/// the volume's attenuation (as the Khronos sample implementation does, weighted by the
/// diffuse's 1 − F); a specular strength below 1 or iridescence takes the dielectric and
/// the metal apart (w E_d (1 − m) + E_m m, the diffuse weighted by 1 − w F_d); the sheen adds its prefiltered radiance times its
/// colour and E(n·v) and scales what lies beneath by 1 − max(colour) E(n·v); the coat adds
/// its albedo E_c = 0.04 scale + bias from its DFG read (at (n_c·v, r_c)) times its
/// prefiltered radiance over it all, which it scales by 1 − c E_c, conserving energy.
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
            .clamp_to(T::lit(MIN_SHADE_ROUGHNESS), T::ONE),
    );
    let mut diffuse = diffuse_ibl::<T>(surface.albedo, indirect.irradiance);
    if surface.transmission > T::ZERO {
        let t = surface.transmission.saturate();
        let through = volume_attenuation::<T>(
            surface.attenuation_color,
            surface.attenuation_distance,
            surface.thickness,
        );
        diffuse = diffuse * (T::ONE - t)
            + radiance::<T>(indirect.transmitted) * surface.albedo.saturate() * through * t;
    }
    let mut light = if surface.specular < T::ONE || surface.iridescence > T::ZERO {
        split_lobes(surface, n_dot_v, roughness, indirect, diffuse, scattering)
    } else {
        // One lobe of the mixed f0: the prefiltered radiance times E, the diffuse times
        // 1 − F (never below 0: single scattering's F_r is at most 1 already) and 1 − metallic.
        let f0 = base_reflectance(surface);
        let (e, f) = split_sum(f0, n_dot_v, roughness, indirect.dfg, scattering);
        let kept = (T::Vec3::splat(T::ONE) - f).map(|x| x.max(T::ZERO));
        radiance::<T>(indirect.prefiltered) * e
            + diffuse * kept * (T::ONE - surface.metallic.saturate())
    };
    if has_sheen(surface) {
        let e = indirect.sheen_albedo;
        let sheen = radiance::<T>(indirect.sheen_prefiltered)
            * surface.sheen_color.saturate()
            * e.clamp_to(T::ZERO, T::ONE);
        light = over_sheen(surface, light, sheen, e, e);
    }
    if surface.clearcoat > T::ZERO {
        // The coat's directional albedo from its DFG read, E_c = 0.04 scale + bias, is both
        // what it reflects of a uniform environment and what it takes from beneath, so the
        // stack conserves energy (Kulla and Conty's albedo scaling; F_c(n_c·v) in its place
        // returns up to 1.018 of a uniform environment over a white base).
        let (scale, bias) = (
            indirect.clearcoat_dfg.x().saturate(),
            indirect.clearcoat_dfg.y().saturate(),
        );
        let albedo = (T::lit(CLEARCOAT_F0) * scale + bias).saturate();
        let coat = radiance::<T>(indirect.clearcoat_prefiltered) * albedo;
        light = under_coat(surface, light, coat, albedo);
    }
    light * surface.occlusion.saturate()
}

/// The normal to read the prefiltered environment with under KHR_materials_anisotropy's
/// stretched lobe: n bent towards the normal of the plane through the anisotropy's
/// bitangent b and v, by 1 − (1 − s (1 − r))⁴ for strength s and roughness r, as the
/// Khronos sample implementation bends it (after Filament's bent reflection vector). The
/// caller reads `prefiltered` towards reflect(−v, bent). n itself where the surface has no
/// anisotropy or no tangent.
#[inline]
pub fn anisotropic_bent_normal<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
) -> T::Vec3 {
    let frame = if surface.anisotropy > T::ZERO {
        anisotropy_frame(surface, n)
    } else {
        None
    };
    let Some((_, b)) = frame else {
        return n;
    };
    let across = b.cross(v);
    let bent = across.cross(b).normalize_or(n);
    let s = surface.anisotropy.saturate();
    let r = surface
        .roughness
        .clamp_to(T::lit(MIN_SHADE_ROUGHNESS), T::ONE);
    let k = T::ONE - s * (T::ONE - r);
    let a = (k * k) * (k * k);
    (bent * (T::ONE - a) + n * a).normalize_or(n)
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
