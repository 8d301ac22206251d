// refshade shade.wgsl: the per-fragment model of a metallic-roughness renderer. Twin of
// src/shade.rs. Needs color, tonemap, brdf, ibl, light and material. The texture reads stay
// with the caller: IndirectLight carries what it read.

// What a fragment read from the image-based light: prefiltered radiance towards
// reflect(-v, n) at lod roughness_to_lod(r, levels), irradiance E(n), and the DFG LUT's
// (scale, bias) at dfg_lut_uv(n.v, r).
struct IndirectLight {
    prefiltered: vec3<f32>,
    irradiance: vec3<f32>,
    dfg: vec2<f32>,
}

// transfer: of the authored colours (0 gamma, 1 sRGB, 2 linear); multiscatter: 1 = the
// multiple-scattering split sum [Fdez-Aguera 2019]; tonemap: a code of `tonemap`; output: the
// transfer of the written colour.
struct ShadeOptions {
    transfer: u32,
    multiscatter: u32,
    tonemap: u32,
    output: u32,
}

// f0 = mix(0.04, albedo, metallic), as two non-negative terms.
fn refshade_base_reflectance(surface: MaterialSurface) -> vec3<f32> {
    let m = saturate(surface.metallic);
    return vec3<f32>(0.04 * (1.0 - m)) + saturate(surface.albedo) * m;
}

// One light [Karis 2013]: brdf_metallic_roughness E n.l; 0 from below the surface.
fn shade_light(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, incidence: Incidence) -> vec3<f32> {
    let l = incidence.l;
    let n_dot_l = dot(n, l);
    if !(n_dot_l > 0.0) {
        return vec3<f32>(0.0);
    }
    let h = refshade_normalize_or(v + l, n);
    let f = brdf_metallic_roughness(surface.albedo, surface.metallic, surface.roughness, dot(n, v), n_dot_l, saturate(dot(n, h)), saturate(dot(v, h)));
    return f * incidence.radiance * min(n_dot_l, 1.0);
}

// Direct light is a loop in the caller, over its own LightList binding (WGSL cannot pass a
// pointer to a uniform or storage array into a function, and a by-value copy of the list is
// a local array that drivers lower badly):
//     var direct = vec3<f32>(0.0);
//     for (var i = 0u; i < min(lights.count, REFSHADE_MAX_LIGHTS); i++) {
//         direct += shade_light(surface, n, v, light_incidence(lights.lights[i], position, transfer));
//     }

// Indirect light by the split sum [Karis 2013], times occlusion; n.v >= 1e-4 and roughness
// in [0.045, 1], as the caller's reads. Single scattering:
// specular_ibl + (1 - F_r)(1 - metallic) diffuse_ibl. Multiple scattering
// [Fdez-Aguera 2019]: E = multiscatter_ibl weights the prefiltered radiance, (1 - E)(1 - m)
// the diffuse.
fn shade_indirect(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, indirect: IndirectLight, multiscatter: u32) -> vec3<f32> {
    let n_dot_v = clamp(dot(n, v), REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let r = clamp(surface.roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    let f0 = refshade_base_reflectance(surface);
    let diffuse_weight = 1.0 - saturate(surface.metallic);
    let diffuse = diffuse_ibl(surface.albedo, indirect.irradiance);
    var light: vec3<f32>;
    if multiscatter == 1u {
        let e = multiscatter_ibl(f0, indirect.dfg);
        let prefiltered = clamp(indirect.prefiltered, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP));
        light = prefiltered * e + diffuse * max(vec3<f32>(1.0) - e, vec3<f32>(0.0)) * diffuse_weight;
    } else {
        let f = fresnel_schlick_roughness(f0, n_dot_v, r);
        light = specular_ibl(indirect.prefiltered, f0, n_dot_v, r, indirect.dfg) + diffuse * (vec3<f32>(1.0) - f) * diffuse_weight;
    }
    return light * saturate(surface.occlusion);
}

// Linear colour for display: tonemap, then encode_color.
// encode_color(tonemap(rgb, tonemapper), transfer)  [Hable 2010 (Uncharted 2); display gamma 2.2]
fn display_color(rgb: vec3<f32>, tonemapper: u32, transfer: u32) -> vec3<f32> {
    return encode_color(tonemap(rgb, tonemapper), transfer);
}

// Linear radiance towards v: indirect + direct (the lights' sum) + emission.
fn shade_radiance(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, indirect: IndirectLight, direct: vec3<f32>, multiscatter: u32) -> vec3<f32> {
    return shade_indirect(surface, n, v, indirect, multiscatter) + direct + surface.emissive;
}

// The fragment's display colour and alpha (opacity x base alpha).
fn shade_fragment(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, indirect: IndirectLight, direct: vec3<f32>, options: ShadeOptions) -> vec4<f32> {
    let radiance = shade_radiance(surface, n, v, indirect, direct, options.multiscatter);
    return vec4<f32>(display_color(radiance, options.tonemap, options.output), saturate(surface.alpha));
}
