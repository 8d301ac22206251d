//! Metallic-roughness material inputs: authored factors, sampled maps, and the linear surface
//! the shading functions take.
//!
//! Twin: `shaders/material.wgsl`. The maps follow glTF 2.0: every map multiplies its factor,
//! so a missing map is the texel 1 (white), and the default factors (glTF's) give a rough
//! white metal with no emission. The neutral texels are [`neutral_material_texels`]; a renderer that substitutes it for a missing map renders
//! exactly as with an explicit neutral map. Colour-like inputs (base colour and emissive, factor
//! and texel) are display-encoded and made linear by [`decode_color`] with the caller's
//! transfer; alpha, metallic, roughness, occlusion and opacity are linear.

use crate::catalogue::declare::catalogue;
use crate::color::{decode_color, Transfer};
use crate::real::{Real, Vector2, Vector3};

/// A material's authored constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialFactors<T: Real> {
    /// Base colour, display-encoded, in `[0, 1]³`.
    pub base_color: T::Vec3,
    /// Base alpha (coverage), linear, in `[0, 1]`.
    pub base_alpha: T,
    /// Emissive colour, display-encoded, in `[0, 1]³`.
    pub emissive: T::Vec3,
    /// Metallic factor in `[0, 1]`.
    pub metallic: T,
    /// Perceptual roughness factor in `[0, 1]`.
    pub roughness: T,
    /// Linear multiplier of the emission (KHR_materials_emissive_strength), ≥ 0.
    pub emissive_strength: T,
}

impl<T: Real> Default for MaterialFactors<T> {
    /// glTF's defaults: white, opaque, metallic 1, roughness 1, no emission.
    fn default() -> Self {
        MaterialFactors {
            base_color: T::Vec3::splat(T::ONE),
            base_alpha: T::ONE,
            emissive: T::Vec3::splat(T::ZERO),
            metallic: T::ONE,
            roughness: T::ONE,
            emissive_strength: T::ONE,
        }
    }
}

/// The values a material's maps give at one point, each in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialTexels<T: Real> {
    /// Base colour texel, display-encoded (RGB of the base colour map).
    pub base_color: T::Vec3,
    /// Alpha of the base colour map.
    pub base_alpha: T,
    /// Metallic: B of a glTF packed map, or R of a separate one.
    pub metallic: T,
    /// Perceptual roughness: G of a glTF packed map, or R of a separate one.
    pub roughness: T,
    /// Emissive texel, display-encoded.
    pub emissive: T::Vec3,
    /// Ambient occlusion (R of its map); touches indirect light only.
    pub occlusion: T,
    /// Opacity (R of its map); multiplies the base alpha.
    pub opacity: T,
}

impl<T: Real> Default for MaterialTexels<T> {
    /// [`neutral_material_texels`].
    fn default() -> Self {
        neutral_material_texels()
    }
}

/// The texels of a material with no maps: every map's neutral value, 1. With glTF's
/// multiplicative factors that leaves metallic and roughness to the factors, occlusion and
/// opacity white, and emission to its factor (black by default).
#[inline]
pub fn neutral_material_texels<T: Real>() -> MaterialTexels<T> {
    MaterialTexels {
        base_color: T::Vec3::splat(T::ONE),
        base_alpha: T::ONE,
        metallic: T::ONE,
        roughness: T::ONE,
        emissive: T::Vec3::splat(T::ONE),
        occlusion: T::ONE,
        opacity: T::ONE,
    }
}

/// A material at one point, linear and ready to shade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialSurface<T: Real> {
    /// Linear base colour (the diffuse albedo of dielectrics, f0 of metals).
    pub albedo: T::Vec3,
    /// Output alpha: base alpha factor × base map alpha × opacity.
    pub alpha: T,
    /// Metallic in `[0, 1]`.
    pub metallic: T,
    /// Perceptual roughness in `[0, 1]` (the shading functions clamp it to ≥ 0.045).
    pub roughness: T,
    /// Emitted radiance, linear.
    pub emissive: T::Vec3,
    /// Ambient occlusion in `[0, 1]`.
    pub occlusion: T,
}

catalogue! {
    module: Material;

    /// (metallic, roughness) from a texel of a glTF packed metallic-roughness map: metallic in
    /// B, roughness in G (R is unused; glTF puts occlusion there in some assets). Clamped to
    /// `[0, 1]`.
    #[entry(formula = "(saturate(texel.b), saturate(texel.g)) = (metallic, roughness)",
            source = "glTF 2.0 metallicRoughnessTexture", tolerance = Tolerance::ulp(0.0))]
    #[inline]
    pub fn metallic_roughness_from_packed<T: Real>(#[Reflectance] texel: T::Vec3) -> T::Vec2 {
        T::Vec2::new(texel.z().saturate(), texel.y().saturate())
    }
}

/// The linear surface of `factors` and `texels`: colour-like inputs decoded by `transfer`
/// (see [`decode_color`]) and multiplied, scalars multiplied and clamped to `[0, 1]`, the
/// emission scaled by its strength (clamped to `[0, 1e18]`).
#[inline]
pub fn resolve_material<T: Real>(
    factors: &MaterialFactors<T>,
    texels: &MaterialTexels<T>,
    transfer: Transfer,
) -> MaterialSurface<T> {
    let strength = factors
        .emissive_strength
        .clamp_to(T::ZERO, T::lit(crate::ibl::RADIANCE_CAP));
    MaterialSurface {
        albedo: decode_color::<T>(factors.base_color, transfer)
            * decode_color::<T>(texels.base_color, transfer),
        alpha: (factors.base_alpha.saturate() * texels.base_alpha.saturate())
            * texels.opacity.saturate(),
        metallic: factors.metallic.saturate() * texels.metallic.saturate(),
        roughness: factors.roughness.saturate() * texels.roughness.saturate(),
        emissive: decode_color::<T>(factors.emissive, transfer)
            * decode_color::<T>(texels.emissive, transfer)
            * strength,
        occlusion: texels.occlusion.saturate(),
    }
}
