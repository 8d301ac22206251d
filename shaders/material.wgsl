// refshade material.wgsl: metallic-roughness material inputs with glTF's material
// extensions. Twin of src/material.rs. Needs color and fresnel. glTF 2.0 conventions: every
// map multiplies its factor, so a missing map is its neutral texel (neutral_material_texels:
// 1, but the anisotropy map's (1, 0.5, 1)). Base, emissive and sheen colours (factor and
// texel) and the specular colour's texel are display-encoded and decoded with the caller's
// transfer (decode_color, color.wgsl); the specular colour's factor and the attenuation
// colour are linear. The defaults (Rust's MaterialFactors::default) leave every extension
// absent, which shades bit for bit as the core model does.

// A material's authored constants. Layout fits uniform and storage buffers as it stands.
struct MaterialFactors {
    base_color: vec3<f32>,   // display-encoded
    base_alpha: f32,         // linear coverage
    emissive: vec3<f32>,     // display-encoded
    metallic: f32,
    roughness: f32,          // perceptual
    emissive_strength: f32,  // linear multiplier, KHR_materials_emissive_strength
    ior: f32,                // KHR_materials_ior, default 1.5
    specular: f32,           // KHR_materials_specular strength, default 1
    specular_color: vec3<f32>, // linear, default 1
    clearcoat: f32,          // KHR_materials_clearcoat, default 0
    sheen_color: vec3<f32>,  // display-encoded, KHR_materials_sheen, default black
    sheen_roughness: f32,
    attenuation_color: vec3<f32>, // linear, KHR_materials_volume, default 1
    attenuation_distance: f32,    // default +inf
    clearcoat_roughness: f32,
    anisotropy_strength: f32,     // KHR_materials_anisotropy, default 0
    anisotropy_rotation: f32,     // radians
    iridescence: f32,             // KHR_materials_iridescence, default 0
    iridescence_ior: f32,         // default 1.3
    iridescence_thickness_min: f32, // nm, default 100
    iridescence_thickness_max: f32, // nm, default 400
    transmission: f32,            // KHR_materials_transmission, default 0
    thickness: f32,               // KHR_materials_volume, scene units, default 0
}

// The values a material's maps give at one point, each in [0, 1].
struct MaterialTexels {
    base_color: vec3<f32>,   // display-encoded RGB of the base colour map
    base_alpha: f32,         // its alpha
    metallic: f32,           // B of a glTF packed map, or R of a separate one
    roughness: f32,          // G of a glTF packed map, or R of a separate one
    emissive: vec3<f32>,     // display-encoded
    occlusion: f32,          // R; indirect light only
    opacity: f32,            // R; multiplies the base alpha
    specular: f32,           // A of specularTexture
    specular_color: vec3<f32>, // display-encoded RGB of specularColorTexture
    clearcoat: f32,          // R of clearcoatTexture
    clearcoat_roughness: f32, // G of clearcoatRoughnessTexture
    sheen_color: vec3<f32>,  // display-encoded RGB of sheenColorTexture
    sheen_roughness: f32,    // A of sheenRoughnessTexture
    anisotropy: vec3<f32>,   // anisotropyTexture: RG direction as (d + 1) / 2, B strength
    iridescence: f32,        // R of iridescenceTexture
    iridescence_thickness: f32, // G of iridescenceThicknessTexture
    transmission: f32,       // R of transmissionTexture
    thickness: f32,          // G of thicknessTexture
}

// A material at one point, linear and ready to shade. tangent and clearcoat_normal are
// geometry the caller fills after resolve_material (zero: isotropic, and the coat on n).
struct MaterialSurface {
    albedo: vec3<f32>,
    alpha: f32,              // base alpha factor x map alpha x opacity
    metallic: f32,
    roughness: f32,          // the shading functions clamp it to >= 0.045
    emissive: vec3<f32>,     // linear radiance
    occlusion: f32,
    ior: f32,
    f0_dielectric: vec3<f32>,  // min(f0_from_ior(ior) specular colour, 1); 0.04 by default
    specular: f32,           // scales the dielectric's f0, and is its f90
    clearcoat: f32,
    clearcoat_roughness: f32,
    clearcoat_normal: vec3<f32>, // world space; zero for n
    sheen_color: vec3<f32>,  // linear
    sheen_roughness: f32,
    anisotropy: f32,
    anisotropy_direction: vec2<f32>, // unit, in the tangent frame
    tangent: vec3<f32>,      // world space, increasing u; zero for none
    iridescence: f32,
    iridescence_ior: f32,
    iridescence_thickness: f32, // nm
    transmission: f32,
    thickness: f32,
    attenuation_distance: f32,
    attenuation_color: vec3<f32>,
}

// The texels of a material with no maps: each map's neutral value.
fn neutral_material_texels() -> MaterialTexels {
    let one = vec3<f32>(1.0);
    return MaterialTexels(one, 1.0, 1.0, 1.0, one, 1.0, 1.0, 1.0, one, 1.0, 1.0, one, 1.0, vec3<f32>(1.0, 0.5, 1.0), 1.0, 1.0, 1.0, 1.0);
}

// glTF packed metallic-roughness texel: (metallic, roughness) = (B, G).
// (saturate(texel.b), saturate(texel.g)) = (metallic, roughness)  [glTF 2.0 metallicRoughnessTexture]
fn metallic_roughness_from_packed(texel: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(saturate(texel.z), saturate(texel.y));
}

// KHR_materials_anisotropy's direction in the tangent frame: the map's 2 rg - 1 turned by
// `rotation` (reduced to [-pi, pi]) from the tangent towards the bitangent, unit.
// normalize(R(rotation) (2 rg − 1)), R the rotation matrix; (1, 0) for a zero vector  [Khronos KHR_materials_anisotropy]
fn anisotropy_direction(texel: vec3<f32>, rotation: f32) -> vec2<f32> {
    let x = 2.0 * saturate(texel.x) - 1.0;
    let y = 2.0 * saturate(texel.y) - 1.0;
    let turns = rotation / 6.283185307179586;
    var angle = 0.0;
    if abs(turns) <= 3.4028235e38 {
        angle = (turns - floor(turns + 0.5)) * 6.283185307179586;
    }
    let c = cos(angle);
    let s = sin(angle);
    let dx = c * x - s * y;
    let dy = s * x + c * y;
    let len2 = dx * dx + dy * dy;
    if len2 > 0.0 {
        let len = sqrt(len2);
        return vec2<f32>(dx / len, dy / len);
    }
    return vec2<f32>(1.0, 0.0);
}

// The linear surface: colours decoded and multiplied, scalars multiplied and clamped.
fn resolve_material(factors: MaterialFactors, texels: MaterialTexels, transfer: u32) -> MaterialSurface {
    let cap = 1e18;
    let strength = clamp(factors.emissive_strength, 0.0, cap);
    let ior = clamp(factors.ior, 1.0, REFSHADE_IOR_MAX);
    let specular_color = clamp(factors.specular_color, vec3<f32>(0.0), vec3<f32>(cap)) * decode_color(texels.specular_color, transfer);
    let thin = clamp(factors.iridescence_thickness_min, 0.0, REFSHADE_THICKNESS_MAX);
    let thick = clamp(factors.iridescence_thickness_max, 0.0, REFSHADE_THICKNESS_MAX);
    let g = saturate(texels.iridescence_thickness);
    let zero = vec3<f32>(0.0);
    return MaterialSurface(
        decode_color(factors.base_color, transfer) * decode_color(texels.base_color, transfer),
        (saturate(factors.base_alpha) * saturate(texels.base_alpha)) * saturate(texels.opacity),
        saturate(factors.metallic) * saturate(texels.metallic),
        saturate(factors.roughness) * saturate(texels.roughness),
        decode_color(factors.emissive, transfer) * decode_color(texels.emissive, transfer) * strength,
        saturate(texels.occlusion),
        ior,
        min(specular_color * f0_from_ior(ior), vec3<f32>(1.0)),
        saturate(factors.specular) * saturate(texels.specular),
        saturate(factors.clearcoat) * saturate(texels.clearcoat),
        saturate(factors.clearcoat_roughness) * saturate(texels.clearcoat_roughness),
        zero,
        decode_color(factors.sheen_color, transfer) * decode_color(texels.sheen_color, transfer),
        saturate(factors.sheen_roughness) * saturate(texels.sheen_roughness),
        saturate(factors.anisotropy_strength) * saturate(texels.anisotropy.z),
        anisotropy_direction(texels.anisotropy, factors.anisotropy_rotation),
        zero,
        saturate(factors.iridescence) * saturate(texels.iridescence),
        clamp(factors.iridescence_ior, 1.0, REFSHADE_IOR_MAX),
        thin * (1.0 - g) + thick * g,
        saturate(factors.transmission) * saturate(texels.transmission),
        clamp(factors.thickness, 0.0, cap) * saturate(texels.thickness),
        max(factors.attenuation_distance, 1.17549435e-38),
        saturate(factors.attenuation_color),
    );
}
