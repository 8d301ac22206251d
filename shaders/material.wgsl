// refshade material.wgsl: metallic-roughness material inputs. Twin of src/material.rs.
// glTF 2.0 conventions: every map multiplies its factor, so a missing map is the texel 1
// (neutral_material_texels). Base colour and emissive (factor and texel)
// are display-encoded and decoded with the caller's transfer (decode_color, color.wgsl).

// A material's authored constants. Layout fits uniform and storage buffers as it stands.
struct MaterialFactors {
    base_color: vec3<f32>,   // display-encoded
    base_alpha: f32,         // linear coverage
    emissive: vec3<f32>,     // display-encoded
    metallic: f32,
    roughness: f32,          // perceptual
    emissive_strength: f32,  // linear multiplier, KHR_materials_emissive_strength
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
}

// A material at one point, linear and ready to shade.
struct MaterialSurface {
    albedo: vec3<f32>,
    alpha: f32,              // base alpha factor x map alpha x opacity
    metallic: f32,
    roughness: f32,          // the shading functions clamp it to >= 0.045
    emissive: vec3<f32>,     // linear radiance
    occlusion: f32,
}

// The texels of a material with no maps: each map's neutral value, 1.
fn neutral_material_texels() -> MaterialTexels {
    return MaterialTexels(vec3<f32>(1.0), 1.0, 1.0, 1.0, vec3<f32>(1.0), 1.0, 1.0);
}

// glTF packed metallic-roughness texel: (metallic, roughness) = (B, G).
// (saturate(texel.b), saturate(texel.g)) = (metallic, roughness)  [glTF 2.0 metallicRoughnessTexture]
fn metallic_roughness_from_packed(texel: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(saturate(texel.z), saturate(texel.y));
}

// The linear surface: colours decoded and multiplied, scalars multiplied and saturated.
fn resolve_material(factors: MaterialFactors, texels: MaterialTexels, transfer: u32) -> MaterialSurface {
    let strength = clamp(factors.emissive_strength, 0.0, 1e18);
    return MaterialSurface(
        decode_color(factors.base_color, transfer) * decode_color(texels.base_color, transfer),
        (saturate(factors.base_alpha) * saturate(texels.base_alpha)) * saturate(texels.opacity),
        saturate(factors.metallic) * saturate(texels.metallic),
        saturate(factors.roughness) * saturate(texels.roughness),
        decode_color(factors.emissive, transfer) * decode_color(texels.emissive, transfer) * strength,
        saturate(texels.occlusion),
    );
}
