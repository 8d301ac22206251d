// refshade shade.wgsl: the per-fragment model of a metallic-roughness renderer with glTF's
// material extensions. Twin of src/shade.rs. Needs color, tonemap, brdf, fresnel, anisotropy,
// clearcoat, ibl, sheen, normal, transmission, iridescence, light and material. The texture
// reads stay with the caller: IndirectLight carries what it read, shade_light takes the
// sheen table's reads. The layers stack as glTF orders them (base, sheen, coat); a layer of
// strength 0 is not evaluated, so a material without extensions shades as the core model.

// What a fragment read from the image-based light: prefiltered radiance towards
// reflect(-v, n) at lod roughness_to_lod(r, levels), irradiance E(n), and the DFG LUT's
// (scale, bias) at dfg_lut_uv(n.v, r); for a coat the same towards reflect(-v, n_c) at
// (n_c.v, r_c); for sheen the prefiltered radiance at the sheen roughness's lod [Filament]
// and the sheen table's E(n.v, r_s); for transmission the radiance arriving through the
// surface. indirect_light leaves the extensions' reads zero.
struct IndirectLight {
    prefiltered: vec3<f32>,
    irradiance: vec3<f32>,
    dfg: vec2<f32>,
    clearcoat_prefiltered: vec3<f32>,
    clearcoat_dfg: vec2<f32>,
    sheen_prefiltered: vec3<f32>,
    sheen_albedo: f32,
    transmitted: vec3<f32>,
}

// The core model's reads, the extensions' zero.
fn indirect_light(prefiltered: vec3<f32>, irradiance: vec3<f32>, lut: vec2<f32>) -> IndirectLight {
    let zero = vec3<f32>(0.0);
    return IndirectLight(prefiltered, irradiance, lut, zero, vec2<f32>(0.0), zero, 0.0, zero);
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

// The dielectric's f0 (f0_dielectric x specular) and f90 (specular); 0.04 and 1 by default.
fn refshade_dielectric_f0(surface: MaterialSurface) -> vec3<f32> {
    return saturate(surface.f0_dielectric) * saturate(surface.specular);
}

// f0 = mix(f0_d, albedo, metallic), as two non-negative terms.
fn refshade_base_reflectance(surface: MaterialSurface) -> vec3<f32> {
    let m = saturate(surface.metallic);
    return refshade_dielectric_f0(surface) * (1.0 - m) + saturate(surface.albedo) * m;
}

fn refshade_largest(c: vec3<f32>) -> f32 {
    return max(max(c.x, c.y), c.z);
}

// The iridescent Fresnel of the metallic mix at cosine c: the film over the dielectric
// (weighted by the specular strength) and over the metal, each only where it is weighted.
fn refshade_iridescent_fresnel(surface: MaterialSurface, c: f32) -> vec3<f32> {
    let m = saturate(surface.metallic);
    var f = vec3<f32>(0.0);
    if m < 1.0 {
        f = fresnel_iridescence(c, 1.0, surface.iridescence_ior, surface.iridescence_thickness, saturate(surface.f0_dielectric)) * (saturate(surface.specular) * (1.0 - m));
    }
    if m > 0.0 {
        f = f + fresnel_iridescence(c, 1.0, surface.iridescence_ior, surface.iridescence_thickness, saturate(surface.albedo)) * m;
    }
    return f;
}

// The anisotropy's world tangent (the surface's, Gram-Schmidt against n, turned to the
// anisotropy direction); zero where the surface has no tangent off n.
fn refshade_anisotropy_tangent(surface: MaterialSurface, n: vec3<f32>) -> vec3<f32> {
    let t = surface.tangent - n * dot(n, surface.tangent);
    let len2 = dot(t, t);
    if !(len2 > 1e-12 && len2 <= 3.4028235e38) {
        return vec3<f32>(0.0);
    }
    let u = t / sqrt(len2);
    let b = cross(n, u);
    let d = surface.anisotropy_direction;
    return u * d.x + b * d.y;
}

// D V of the base lobe: Cook-Torrance, or anisotropic GGX with its height-correlated V.
fn refshade_base_dv(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, h: vec3<f32>) -> f32 {
    let n_dot_v = dot(n, v);
    let n_dot_l = dot(n, l);
    let n_dot_h = saturate(dot(n, h));
    if surface.anisotropy > 0.0 {
        let t = refshade_anisotropy_tangent(surface, n);
        if dot(t, t) > 0.0 {
            let b = cross(n, t);
            let r = clamp(surface.roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
            let a = anisotropic_alphas(r, surface.anisotropy);
            let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
            return d_ggx_anisotropic(n_dot_h, dot(t, h), dot(b, h), a.x, a.y)
                * v_smith_ggx_correlated_anisotropic(nv, n_dot_l, dot(t, v), dot(b, v), dot(t, l), dot(b, l), a.x, a.y);
        }
    }
    return refshade_cook_torrance_dv(n_dot_v, n_dot_l, n_dot_h, surface.roughness);
}

// The base's BRDF for light from l: kd albedo/pi + F D V, F mixed towards the film's by the
// iridescence (kd = (1 - F)(1 - m) then), kd scaled by 1 - transmission.
fn refshade_base_brdf(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, h: vec3<f32>) -> vec3<f32> {
    let albedo = saturate(surface.albedo);
    let v_dot_h = saturate(dot(v, h));
    let w = refshade_metallic_fresnel(albedo, surface.metallic, refshade_dielectric_f0(surface), saturate(surface.specular), v_dot_h);
    var f = w.f;
    var kd = w.kd;
    if surface.iridescence > 0.0 {
        let i = saturate(surface.iridescence);
        f = f * (1.0 - i) + refshade_iridescent_fresnel(surface, v_dot_h) * i;
        kd = max(vec3<f32>(1.0) - f, vec3<f32>(0.0)) * (1.0 - saturate(surface.metallic));
    }
    if surface.transmission > 0.0 {
        kd = kd * (1.0 - saturate(surface.transmission));
    }
    return kd * diffuse_lambert(albedo) + f * refshade_base_dv(surface, n, v, l, h);
}

// The sheen over `below`: its lobe plus below x sheen_albedo_scaling(E(n.v), E(n.l)).
fn refshade_over_sheen(surface: MaterialSurface, below: vec3<f32>, lobe: vec3<f32>, albedo_v: f32, albedo_l: f32) -> vec3<f32> {
    if !(refshade_largest(surface.sheen_color) > 0.0) {
        return below;
    }
    return lobe + below * sheen_albedo_scaling(surface.sheen_color, albedo_v, albedo_l);
}

fn refshade_coat_normal(surface: MaterialSurface, n: vec3<f32>) -> vec3<f32> {
    return refshade_normalize_or(surface.clearcoat_normal, n);
}

// F_c(n_c.v): the share the coat takes from beneath in direct light.
fn refshade_coat_fresnel(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>) -> f32 {
    let n_c = refshade_coat_normal(surface, n);
    return fresnel_schlick(vec3<f32>(REFSHADE_CLEARCOAT_F0), dot(n_c, v)).x;
}

// The coat over `below`: below (1 - c share) + c coat (clearcoat_layer).
fn refshade_under_coat(surface: MaterialSurface, below: vec3<f32>, coat: vec3<f32>, share: f32) -> vec3<f32> {
    if !(surface.clearcoat > 0.0) {
        return below;
    }
    return clearcoat_layer(below, 0.0, surface.clearcoat, share) + coat * saturate(surface.clearcoat);
}

// Light from below (n.l < 0) through a thin wall: specular_transmission_thin with l mirrored
// to the viewer's side, times transmission (1 - m), E |n.l| and the volume's attenuation;
// then the sheen's scaling (E(n.v) for both cosines) and the coat's.
fn refshade_transmitted_light(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, incidence: Incidence, sheen_e: vec2<f32>) -> vec3<f32> {
    let l = incidence.l;
    let n_dot_l = -dot(n, l);
    let mirrored = l + n * (2.0 * n_dot_l);
    let h = refshade_normalize_or(v + mirrored, n);
    let lobe = specular_transmission_thin(surface.albedo, refshade_dielectric_f0(surface), dot(n, v), n_dot_l, saturate(dot(n, h)), saturate(dot(v, h)), surface.roughness, surface.ior);
    let share = saturate(surface.transmission) * (1.0 - saturate(surface.metallic));
    let through = volume_attenuation(surface.attenuation_color, surface.attenuation_distance, surface.thickness);
    let light = lobe * through * incidence.radiance * (share * min(n_dot_l, 1.0));
    let zero = vec3<f32>(0.0);
    let sheened = refshade_over_sheen(surface, light, zero, sheen_e.x, sheen_e.x);
    return refshade_under_coat(surface, sheened, zero, refshade_coat_fresnel(surface, n, v));
}

// One light, the layers stacked as glTF orders them: the base's BRDF E n.l [Karis 2013 and
// the extensions' terms], the sheen's Charlie lobe over it, the coat's lobe (height-
// correlated) over that. sheen_e: the sheen table's (E(n.v), E(n.l)), read only where
// the sheen colour is not black. 0 from below the surface, but what transmission lets through.
fn shade_light(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, incidence: Incidence, sheen_e: vec2<f32>) -> vec3<f32> {
    let l = incidence.l;
    let n_dot_l = dot(n, l);
    if !(n_dot_l > 0.0) {
        if surface.transmission > 0.0 && n_dot_l < 0.0 {
            return refshade_transmitted_light(surface, n, v, incidence, sheen_e);
        }
        return vec3<f32>(0.0);
    }
    let h = refshade_normalize_or(v + l, n);
    let cosine = min(n_dot_l, 1.0);
    let base = refshade_base_brdf(surface, n, v, l, h) * incidence.radiance * cosine;
    var sheen = vec3<f32>(0.0);
    if refshade_largest(surface.sheen_color) > 0.0 {
        let r = saturate(surface.sheen_roughness);
        let alpha = r * r;
        let lobe = d_charlie(saturate(dot(n, h)), alpha) * v_sheen_charlie(dot(n, v), n_dot_l, alpha);
        // Scaled by 1 / E(n.v) where E > 1 (the Lambda fit's excess), so that the stack
        // keeps to the furnace, as the indirect light's min(E, 1).
        let keep = 1.0 / max(sheen_e.x, 1.0);
        sheen = saturate(surface.sheen_color) * incidence.radiance * (lobe * cosine * keep);
    }
    let layered = refshade_over_sheen(surface, base, sheen, sheen_e.x, sheen_e.y);
    var coat = vec3<f32>(0.0);
    if surface.clearcoat > 0.0 {
        let n_c = refshade_coat_normal(surface, n);
        let n_c_dot_l = dot(n_c, l);
        if n_c_dot_l > 0.0 {
            let lobe = specular_clearcoat(dot(n_c, v), n_c_dot_l, saturate(dot(n_c, h)), saturate(dot(v, h)), surface.clearcoat_roughness, COAT_VISIBILITY_HEIGHT_CORRELATED);
            coat = incidence.radiance * (lobe * min(n_c_dot_l, 1.0));
        }
    }
    return refshade_under_coat(surface, layered, coat, refshade_coat_fresnel(surface, n, v));
}

// Direct light is a loop in the caller, over its own LightList binding (WGSL cannot pass a
// pointer to a uniform or storage array into a function, and a by-value copy of the list is
// a local array that drivers lower badly), reading the sheen table at n.l where there is sheen:
//     var direct = vec3<f32>(0.0);
//     for (var i = 0u; i < min(lights.count, REFSHADE_MAX_LIGHTS); i++) {
//         let incidence = light_incidence(lights.lights[i], position, transfer);
//         direct += shade_light(surface, n, v, incidence, vec2<f32>(sheen_v, sheen(dot(n, incidence.l))));
//     }

// The split sum's E (what multiplies the prefiltered radiance) and the F the diffuse gives
// up: multiscatter_ibl (F = E), or single scattering's F_r scale + bias (F = F_r).
struct RefshadeSplitSum {
    e: vec3<f32>,
    f: vec3<f32>,
}

fn refshade_split_sum(f0: vec3<f32>, n_dot_v: f32, r: f32, lut: vec2<f32>, multiscatter: u32) -> RefshadeSplitSum {
    if multiscatter == 1u {
        let e = multiscatter_ibl(f0, lut);
        return RefshadeSplitSum(e, e);
    }
    let f = fresnel_schlick_roughness(f0, n_dot_v, r);
    return RefshadeSplitSum(f * saturate(lut.x) + vec3<f32>(saturate(lut.y)), f);
}

// The dielectric and the metal apart (specular strength below 1, or iridescence):
// E = w E_d (1 - m) + E_m m, the diffuse weighted by (1 - w F_d)(1 - m), each E mixed towards
// the film's F_irid(n.v) (scale + bias) by the iridescence.
fn refshade_split_lobes(surface: MaterialSurface, n_dot_v: f32, r: f32, indirect: IndirectLight, diffuse: vec3<f32>, multiscatter: u32) -> vec3<f32> {
    let m = saturate(surface.metallic);
    let w = saturate(surface.specular);
    let d = refshade_split_sum(saturate(surface.f0_dielectric), n_dot_v, r, indirect.dfg, multiscatter);
    var e_d = d.e;
    var f_d = d.f;
    var e_m = refshade_split_sum(saturate(surface.albedo), n_dot_v, r, indirect.dfg, multiscatter).e;
    if surface.iridescence > 0.0 {
        let i = saturate(surface.iridescence);
        let albedo = saturate(saturate(indirect.dfg.x) + saturate(indirect.dfg.y));
        let film_d = fresnel_iridescence(n_dot_v, 1.0, surface.iridescence_ior, surface.iridescence_thickness, saturate(surface.f0_dielectric)) * albedo;
        let film_m = fresnel_iridescence(n_dot_v, 1.0, surface.iridescence_ior, surface.iridescence_thickness, saturate(surface.albedo)) * albedo;
        e_d = e_d * (1.0 - i) + film_d * i;
        f_d = f_d * (1.0 - i) + film_d * i;
        e_m = e_m * (1.0 - i) + film_m * i;
    }
    let e = e_d * (w * (1.0 - m)) + e_m * m;
    let prefiltered = clamp(indirect.prefiltered, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP));
    return prefiltered * e + diffuse * max(vec3<f32>(1.0) - f_d * w, vec3<f32>(0.0)) * (1.0 - m);
}

// Indirect light by the split sum [Karis 2013], times occlusion; n.v >= 1e-4 and roughness
// in [0.045, 1], as the caller's reads. Single scattering:
// specular_ibl + (1 - F_r)(1 - metallic) diffuse_ibl. Multiple scattering
// [Fdez-Aguera 2019]: E = multiscatter_ibl weights the prefiltered radiance, (1 - E)(1 - m)
// the diffuse. The extensions, each where its strength is not 0: transmission replaces that
// share of the diffuse by the transmitted radiance x albedo x attenuation; specular < 1 or
// iridescence take the lobes apart; the sheen adds its light and scales what is beneath; the
// coat adds its split sum (f0 0.04) over it all.
fn shade_indirect(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>, indirect: IndirectLight, multiscatter: u32) -> vec3<f32> {
    let n_dot_v = clamp(dot(n, v), REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let r = clamp(surface.roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    var diffuse = diffuse_ibl(surface.albedo, indirect.irradiance);
    if surface.transmission > 0.0 {
        let t = saturate(surface.transmission);
        let through = volume_attenuation(surface.attenuation_color, surface.attenuation_distance, surface.thickness);
        let transmitted = clamp(indirect.transmitted, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP));
        diffuse = diffuse * (1.0 - t) + transmitted * saturate(surface.albedo) * through * t;
    }
    var light: vec3<f32>;
    if surface.specular < 1.0 || surface.iridescence > 0.0 {
        light = refshade_split_lobes(surface, n_dot_v, r, indirect, diffuse, multiscatter);
    } else {
        // One lobe of the mixed f0: prefiltered E + diffuse max(1 - F, 0) (1 - m).
        let s = refshade_split_sum(refshade_base_reflectance(surface), n_dot_v, r, indirect.dfg, multiscatter);
        let prefiltered = clamp(indirect.prefiltered, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP));
        light = prefiltered * s.e + diffuse * max(vec3<f32>(1.0) - s.f, vec3<f32>(0.0)) * (1.0 - saturate(surface.metallic));
    }
    if refshade_largest(surface.sheen_color) > 0.0 {
        let e = indirect.sheen_albedo;
        let sheen = clamp(indirect.sheen_prefiltered, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP)) * saturate(surface.sheen_color) * clamp(e, 0.0, 1.0);
        light = refshade_over_sheen(surface, light, sheen, e, e);
    }
    if surface.clearcoat > 0.0 {
        // The coat's albedo E_c = 0.04 scale + bias is what it reflects and what it takes
        // from beneath: the stack conserves energy (Kulla and Conty's albedo scaling).
        let albedo = saturate(REFSHADE_CLEARCOAT_F0 * saturate(indirect.clearcoat_dfg.x) + saturate(indirect.clearcoat_dfg.y));
        let coat = clamp(indirect.clearcoat_prefiltered, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP)) * albedo;
        light = refshade_under_coat(surface, light, coat, albedo);
    }
    return light * saturate(surface.occlusion);
}

// The normal to read the prefiltered environment with under the anisotropic lobe: n bent
// towards the normal of the plane through the anisotropy's bitangent and v, by
// 1 - (1 - s (1 - r))^4 [Khronos sample implementation; after Filament]; n without anisotropy.
fn anisotropic_bent_normal(surface: MaterialSurface, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    if !(surface.anisotropy > 0.0) {
        return n;
    }
    let t = refshade_anisotropy_tangent(surface, n);
    if !(dot(t, t) > 0.0) {
        return n;
    }
    let b = cross(n, t);
    let bent = refshade_normalize_or(cross(cross(b, v), b), n);
    let s = saturate(surface.anisotropy);
    let r = clamp(surface.roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    let k = 1.0 - s * (1.0 - r);
    let a = (k * k) * (k * k);
    return refshade_normalize_or(bent * (1.0 - a) + n * a, n);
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
