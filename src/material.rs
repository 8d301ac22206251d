//! Metallic-roughness material inputs with glTF's material extensions: authored factors,
//! sampled maps, and the linear surface the shading functions take.
//!
//! Twin: `shaders/material.wgsl`. The maps follow glTF 2.0: every map multiplies its factor,
//! so a missing map is its neutral texel ([`neutral_material_texels`]: 1, white, for every
//! map but the anisotropy direction's, whose neutral (1, 0.5, 1) points along the tangent at
//! full strength). The default factors are glTF's: a rough white metal with no emission, and
//! every extension absent (KHR_materials_ior's 1.5, KHR_materials_specular's 1, and zero
//! clear coat, sheen, anisotropy, iridescence and transmission), which shades bit for bit as
//! the core model does (tests/absent_extensions.rs).
//!
//! Colour-like inputs in `[0, 1]` (base colour, emissive and sheen colour, factor and texel,
//! and the specular colour's texel) are display-encoded and made linear by [`decode_color`]
//! with the caller's transfer. The specular colour's factor and the volume's attenuation
//! colour are linear, as the extensions define them: the first may pass 1 (so that f0 can
//! reach 1 at any index), the second is a physical transmittance. Everything else is linear.

use crate::catalogue::declare::catalogue;
use crate::color::{decode_color, Transfer};
use crate::fresnel::{f0_from_ior, IOR_MAX};
use crate::iridescence::THICKNESS_MAX;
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
    /// Index of refraction of the dielectric, in `[1, IOR_MAX]` (KHR_materials_ior).
    pub ior: T,
    /// Strength of the dielectric's specular reflection, in `[0, 1]` (KHR_materials_specular).
    pub specular: T,
    /// Colour of the dielectric's f0, linear, in `[0, 1e18]³` (KHR_materials_specular).
    pub specular_color: T::Vec3,
    /// Clear coat strength in `[0, 1]` (KHR_materials_clearcoat).
    pub clearcoat: T,
    /// The coat's perceptual roughness in `[0, 1]`.
    pub clearcoat_roughness: T,
    /// Sheen colour, display-encoded, in `[0, 1]³` (KHR_materials_sheen); black is no sheen.
    pub sheen_color: T::Vec3,
    /// The sheen's perceptual roughness in `[0, 1]`.
    pub sheen_roughness: T,
    /// Anisotropy strength in `[0, 1]` (KHR_materials_anisotropy).
    pub anisotropy_strength: T,
    /// Rotation of the anisotropy direction from the tangent towards the bitangent, radians.
    pub anisotropy_rotation: T,
    /// Iridescence strength in `[0, 1]` (KHR_materials_iridescence).
    pub iridescence: T,
    /// The film's index of refraction, in `[1, IOR_MAX]`.
    pub iridescence_ior: T,
    /// The film's thickness where its map reads 0, nanometres.
    pub iridescence_thickness_min: T,
    /// The film's thickness where its map reads 1 (or with no map), nanometres.
    pub iridescence_thickness_max: T,
    /// Share of the dielectric's diffuse light replaced by transmission, in `[0, 1]`
    /// (KHR_materials_transmission).
    pub transmission: T,
    /// Thickness of the volume beneath the surface, in scene units, ≥ 0 (KHR_materials_volume;
    /// 0 is thin-walled).
    pub thickness: T,
    /// Distance light travels in the volume before it takes `attenuation_color`, > 0; +∞
    /// attenuates nothing.
    pub attenuation_distance: T,
    /// The colour white light takes after `attenuation_distance`, linear, in `[0, 1]³`.
    pub attenuation_color: T::Vec3,
}

impl<T: Real> Default for MaterialFactors<T> {
    /// glTF's defaults: white, opaque, metallic 1, roughness 1, no emission, and every
    /// extension at the value that leaves the core model alone.
    fn default() -> Self {
        MaterialFactors {
            base_color: T::Vec3::splat(T::ONE),
            base_alpha: T::ONE,
            emissive: T::Vec3::splat(T::ZERO),
            metallic: T::ONE,
            roughness: T::ONE,
            emissive_strength: T::ONE,
            ior: T::lit(crate::fresnel::DEFAULT_IOR),
            specular: T::ONE,
            specular_color: T::Vec3::splat(T::ONE),
            clearcoat: T::ZERO,
            clearcoat_roughness: T::ZERO,
            sheen_color: T::Vec3::splat(T::ZERO),
            sheen_roughness: T::ZERO,
            anisotropy_strength: T::ZERO,
            anisotropy_rotation: T::ZERO,
            iridescence: T::ZERO,
            iridescence_ior: T::lit(IRIDESCENCE_DEFAULT_IOR),
            iridescence_thickness_min: T::lit(IRIDESCENCE_DEFAULT_THICKNESS[0]),
            iridescence_thickness_max: T::lit(IRIDESCENCE_DEFAULT_THICKNESS[1]),
            transmission: T::ZERO,
            thickness: T::ZERO,
            attenuation_distance: T::lit(f64::INFINITY),
            attenuation_color: T::Vec3::splat(T::ONE),
        }
    }
}

/// KHR_materials_iridescence's default film index.
pub const IRIDESCENCE_DEFAULT_IOR: f64 = 1.3;
/// KHR_materials_iridescence's default film thickness range, nanometres.
pub const IRIDESCENCE_DEFAULT_THICKNESS: [f64; 2] = [100.0, 400.0];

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
    /// Specular strength (A of `specularTexture`).
    pub specular: T,
    /// Specular colour, display-encoded (RGB of `specularColorTexture`).
    pub specular_color: T::Vec3,
    /// Clear coat strength (R of `clearcoatTexture`).
    pub clearcoat: T,
    /// The coat's roughness (G of `clearcoatRoughnessTexture`).
    pub clearcoat_roughness: T,
    /// Sheen colour, display-encoded (RGB of `sheenColorTexture`).
    pub sheen_color: T::Vec3,
    /// Sheen roughness (A of `sheenRoughnessTexture`).
    pub sheen_roughness: T,
    /// `anisotropyTexture`: RG the direction in the tangent frame, encoded as (d + 1) / 2; B
    /// the strength.
    pub anisotropy: T::Vec3,
    /// Iridescence strength (R of `iridescenceTexture`).
    pub iridescence: T,
    /// Where the film's thickness lies between its minimum and maximum (G of
    /// `iridescenceThicknessTexture`).
    pub iridescence_thickness: T,
    /// Transmission (R of `transmissionTexture`).
    pub transmission: T,
    /// The volume's thickness (G of `thicknessTexture`).
    pub thickness: T,
}

impl<T: Real> Default for MaterialTexels<T> {
    /// [`neutral_material_texels`].
    fn default() -> Self {
        neutral_material_texels()
    }
}

/// The texels of a material with no maps: every map's neutral value, 1, but the anisotropy
/// map's (1, 0.5, 1), the tangent's direction at full strength. With glTF's multiplicative
/// factors that leaves every input to its factor, occlusion and opacity white, emission to
/// its factor (black by default), and the film at its maximum thickness.
#[inline]
pub fn neutral_material_texels<T: Real>() -> MaterialTexels<T> {
    let one = T::Vec3::splat(T::ONE);
    MaterialTexels {
        base_color: one,
        base_alpha: T::ONE,
        metallic: T::ONE,
        roughness: T::ONE,
        emissive: one,
        occlusion: T::ONE,
        opacity: T::ONE,
        specular: T::ONE,
        specular_color: one,
        clearcoat: T::ONE,
        clearcoat_roughness: T::ONE,
        sheen_color: one,
        sheen_roughness: T::ONE,
        anisotropy: T::Vec3::new(T::ONE, T::lit(0.5), T::ONE),
        iridescence: T::ONE,
        iridescence_thickness: T::ONE,
        transmission: T::ONE,
        thickness: T::ONE,
    }
}

/// A material at one point, linear and ready to shade.
///
/// Two fields are geometry rather than material, and [`resolve_material`] leaves them zero
/// for the caller to fill from its own frame: `tangent` (needed only where `anisotropy` > 0)
/// and `clearcoat_normal` (only where `clearcoat` > 0; zero reads as the shading normal).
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
    /// Index of refraction in `[1, IOR_MAX]`.
    pub ior: T,
    /// The dielectric's f0 before its strength: min(f0_from_ior(ior) · specular colour, 1).
    /// 0.04 exactly at the defaults.
    pub f0_dielectric: T::Vec3,
    /// The dielectric's specular strength in `[0, 1]`, which scales its f0 and is its f90.
    pub specular: T,
    /// Clear coat strength in `[0, 1]`.
    pub clearcoat: T,
    /// The coat's perceptual roughness in `[0, 1]`.
    pub clearcoat_roughness: T,
    /// The coat's unit normal, world space; zero for the shading normal (glTF's coat
    /// without its own normal map takes the geometric normal: a renderer that perturbs the
    /// base normal passes that here).
    pub clearcoat_normal: T::Vec3,
    /// Linear sheen colour in `[0, 1]³`; black is no sheen.
    pub sheen_color: T::Vec3,
    /// The sheen's perceptual roughness in `[0, 1]`.
    pub sheen_roughness: T,
    /// Anisotropy strength in `[0, 1]`.
    pub anisotropy: T,
    /// The anisotropy direction in the tangent frame (x along the tangent, y along the
    /// bitangent n × t), unit.
    pub anisotropy_direction: T::Vec2,
    /// The tangent frame's t, world space (the direction of increasing u); zero where the
    /// caller has none, which shades anisotropy as isotropic.
    pub tangent: T::Vec3,
    /// Iridescence strength in `[0, 1]`.
    pub iridescence: T,
    /// The film's index in `[1, IOR_MAX]`.
    pub iridescence_ior: T,
    /// The film's thickness, nanometres, in `[0, THICKNESS_MAX]`.
    pub iridescence_thickness: T,
    /// Transmission in `[0, 1]`.
    pub transmission: T,
    /// The volume's thickness, scene units, ≥ 0.
    pub thickness: T,
    /// The volume's attenuation distance, > 0 (+∞: none).
    pub attenuation_distance: T,
    /// The volume's attenuation colour, linear, in `[0, 1]³`.
    pub attenuation_color: T::Vec3,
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

    /// KHR_materials_anisotropy's direction in the tangent frame (x along the tangent, y
    /// along the bitangent): the anisotropy map's RG decoded to d = 2 rg − 1, turned by
    /// `rotation` radians from the tangent towards the bitangent, made unit; the tangent
    /// (1, 0) itself where d is the zero vector. The map's B is the strength, which
    /// [`resolve_material`] multiplies into the factor.
    ///
    /// `texel` is clamped to `[0, 1]³` (2x − 1 is then exact in `f32`); `rotation` is reduced
    /// to one turn, [−π, π], before its cosine and sine (where WGSL specifies them), so a
    /// large angle keeps its rounding in the reduction: the absolute part of the bound.
    #[entry(formula = "normalize(R(rotation) (2 rg − 1)), R the rotation matrix; (1, 0) for a zero vector",
            source = "Khronos KHR_materials_anisotropy", tolerance = Tolerance::new(8.0, 2e-6))]
    #[inline]
    pub fn anisotropy_direction<T: Real>(#[Reflectance] texel: T::Vec3, #[Phase] rotation: T) -> T::Vec2 {
        let two = T::lit(2.0);
        let (x, y) = (
            two * texel.x().saturate() - T::ONE,
            two * texel.y().saturate() - T::ONE,
        );
        let tau = T::lit(core::f64::consts::TAU);
        let turns = rotation / tau;
        let angle = if turns.is_finite() {
            (turns - (turns + T::lit(0.5)).floor()) * tau
        } else {
            T::ZERO
        };
        let (c, s) = (angle.cos(), angle.sin());
        let (dx, dy) = (c * x - s * y, s * x + c * y);
        let len2 = dx * dx + dy * dy;
        if len2 > T::ZERO {
            let len = len2.sqrt();
            T::Vec2::new(dx / len, dy / len)
        } else {
            T::Vec2::new(T::ONE, T::ZERO)
        }
    }
}

/// The linear surface of `factors` and `texels`: colour-like inputs decoded by `transfer`
/// (see [`decode_color`]) and multiplied, scalars multiplied and clamped to their ranges
/// (`[0, 1]` for strengths and roughnesses), the emission scaled by its strength (clamped to
/// `[0, 1e18]`). The dielectric's f0 is min(f0_from_ior(ior) · specular colour, 1), 0.04
/// exactly at glTF's defaults; the film's thickness is mix(min, max, its texel).
/// `tangent` and `clearcoat_normal` are left zero for the caller (see [`MaterialSurface`]).
#[inline]
pub fn resolve_material<T: Real>(
    factors: &MaterialFactors<T>,
    texels: &MaterialTexels<T>,
    transfer: Transfer,
) -> MaterialSurface<T> {
    let cap = T::lit(crate::ibl::RADIANCE_CAP);
    let strength = factors.emissive_strength.clamp_to(T::ZERO, cap);
    let product = |f: T, t: T| f.saturate() * t.saturate();
    let ior = factors.ior.clamp_to(T::ONE, T::lit(IOR_MAX));
    let specular_color = factors.specular_color.map(|c| c.clamp_to(T::ZERO, cap))
        * decode_color::<T>(texels.specular_color, transfer);
    let (thin, thick) = (
        factors
            .iridescence_thickness_min
            .clamp_to(T::ZERO, T::lit(THICKNESS_MAX)),
        factors
            .iridescence_thickness_max
            .clamp_to(T::ZERO, T::lit(THICKNESS_MAX)),
    );
    let g = texels.iridescence_thickness.saturate();
    let zero = T::Vec3::splat(T::ZERO);
    MaterialSurface {
        albedo: decode_color::<T>(factors.base_color, transfer)
            * decode_color::<T>(texels.base_color, transfer),
        alpha: (factors.base_alpha.saturate() * texels.base_alpha.saturate())
            * texels.opacity.saturate(),
        metallic: product(factors.metallic, texels.metallic),
        roughness: product(factors.roughness, texels.roughness),
        emissive: decode_color::<T>(factors.emissive, transfer)
            * decode_color::<T>(texels.emissive, transfer)
            * strength,
        occlusion: texels.occlusion.saturate(),
        ior,
        f0_dielectric: (specular_color * f0_from_ior(ior)).map(|c| c.min(T::ONE)),
        specular: product(factors.specular, texels.specular),
        clearcoat: product(factors.clearcoat, texels.clearcoat),
        clearcoat_roughness: product(factors.clearcoat_roughness, texels.clearcoat_roughness),
        clearcoat_normal: zero,
        sheen_color: decode_color::<T>(factors.sheen_color, transfer)
            * decode_color::<T>(texels.sheen_color, transfer),
        sheen_roughness: product(factors.sheen_roughness, texels.sheen_roughness),
        anisotropy: product(factors.anisotropy_strength, texels.anisotropy.z()),
        anisotropy_direction: anisotropy_direction(texels.anisotropy, factors.anisotropy_rotation),
        tangent: zero,
        iridescence: product(factors.iridescence, texels.iridescence),
        iridescence_ior: factors.iridescence_ior.clamp_to(T::ONE, T::lit(IOR_MAX)),
        // mix(min, max, g) as two non-negative terms.
        iridescence_thickness: thin * (T::ONE - g) + thick * g,
        transmission: product(factors.transmission, texels.transmission),
        thickness: factors.thickness.clamp_to(T::ZERO, cap) * texels.thickness.saturate(),
        attenuation_distance: factors
            .attenuation_distance
            .max(T::lit(f32::MIN_POSITIVE as f64)),
        attenuation_color: factors.attenuation_color.saturate(),
    }
}
