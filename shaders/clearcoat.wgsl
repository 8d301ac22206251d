// refshade clearcoat.wgsl: the clear coat of KHR_materials_clearcoat, its visibility and the
// layering of the base beneath it. Twin of src/clearcoat.rs; needs brdf.wgsl. Cosines are
// those of the coat's normal.

// The codes of the `visibility` argument of specular_clearcoat.
const COAT_VISIBILITY_KELEMEN: u32 = 0u;
const COAT_VISIBILITY_HEIGHT_CORRELATED: u32 = 1u;
// The coat's f0, that of IOR 1.5.
const REFSHADE_CLEARCOAT_F0: f32 = 0.04;

// Kelemen's visibility for smooth lobes, l.h clamped to [1e-18, 1].
// 1 / (4 (l·h)²)  [Kelemen and Szirmay-Kalos 2001; Filament]
fn v_kelemen(l_dot_h: f32) -> f32 {
    let x = clamp(l_dot_h, REFSHADE_COSINE_FLOOR, 1.0);
    return 0.25 / (x * x);
}

// The coat's lobe, colourless; shade-level clamps on roughness and n.v.
// D(n·h, r_c²) · V · (0.04 + 0.96 (1 − v·h)⁵), V = 1/(4 (v·h)²) | V_smith_correlated(n·v, n·l, r_c²)  [Khronos KHR_materials_clearcoat; Filament; Kelemen and Szirmay-Kalos 2001]
// visibility: COAT_VISIBILITY_KELEMEN, or height-correlated for any other code.
fn specular_clearcoat(
    n_dot_v: f32,
    n_dot_l: f32,
    n_dot_h: f32,
    v_dot_h: f32,
    clearcoat_roughness: f32,
    visibility: u32,
) -> f32 {
    let r = clamp(clearcoat_roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    let alpha = r * r;
    let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    var v: f32;
    if visibility == COAT_VISIBILITY_KELEMEN {
        // v.h floored like n.v: Kelemen's pole times D would leave f32.
        v = v_kelemen(max(v_dot_h, REFSHADE_MIN_SHADE_N_DOT_V));
    } else {
        v = v_smith_ggx_correlated(nv, n_dot_l, alpha);
    }
    let f = fresnel_schlick(vec3<f32>(REFSHADE_CLEARCOAT_F0), v_dot_h).x;
    return d_ggx(n_dot_h, alpha) * v * f;
}

// The base beneath a coat of strength `clearcoat`; coat_albedo is the share the coat takes:
// fresnel_schlick(0.04, n_c.v) as glTF's sample implementation (exceeds the furnace by up to
// 3e-4), or the coat lobe's albedo 0.04 scale + bias from the DFG table (conserves energy).
// base (1 − clearcoat · E) + clearcoat · coat, E = F_c(n_c·v) or the coat's albedo E_c(v)  [Khronos KHR_materials_clearcoat (fresnel_coat); Kulla and Conty 2017 (albedo scaling)]
fn clearcoat_layer(base: vec3<f32>, coat: f32, clearcoat: f32, coat_albedo: f32) -> vec3<f32> {
    let b = clamp(base, vec3<f32>(0.0), vec3<f32>(1e18));
    let layer = clamp(coat, 0.0, 1e18);
    let c = saturate(clearcoat);
    if c == 0.0 {
        return b;
    }
    // 1 - c E as (1 - c) + c (1 - E): non-negative terms.
    let kept = (1.0 - c) + c * (1.0 - saturate(coat_albedo));
    return b * kept + vec3<f32>(c * layer);
}
