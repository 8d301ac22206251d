// refshade transmission.wgsl: the refracted direction, the thin-walled transmission lobe and
// Beer-Lambert attenuation, for KHR_materials_transmission and KHR_materials_volume. Twin of
// src/transmission.rs; needs brdf.wgsl, fresnel.wgsl and normal.wgsl. eta is far over incident.

// Snell's law: the direction into a medium of relative index eta, seen from v; zero under
// total internal reflection. c - g as (1 - eta^2) / (c + g), which does not cancel near 1.
// normalize(−v + (c − g) n), c = n·v, g = √(η² − 1 + c²); 0 if η² − 1 + c² < 0  [Snell 1621; Khronos KHR_materials_transmission]
fn refraction_direction(v: vec3<f32>, n: vec3<f32>, eta: f32) -> vec3<f32> {
    let nn = refshade_normalize_or(n, vec3<f32>(0.0, 0.0, 1.0));
    let vv = refshade_normalize_or(v, nn);
    let nv = dot(nn, vv);
    let c = saturate(nv);
    let e = clamp(eta, REFSHADE_ETA_MIN, REFSHADE_IOR_MAX);
    // sin^2 theta_i as |n x v|^2, precise for v near n; 1 for a view below the surface.
    let x = cross(nn, vv);
    let s2 = select(1.0, min(dot(x, x), 1.0), nv > 0.0);
    let g2 = refshade_eta_squared_less_sine_squared(e, c, s2);
    if g2 < 0.0 {
        return vec3<f32>(0.0);
    }
    let g = sqrt(g2);
    let sum = c + g;
    // eta = 1 at grazing: the ray goes on, -v.
    let along = select(0.0, (1.0 - e) * (1.0 + e) / sum, sum > 0.0);
    return refshade_normalize_or(nn * along - vv, -vv);
}

// The thin-walled transmission lobe: the specular lobe mirrored through the surface, with
// the roughness the Khronos sample viewer narrows as ior nears 1. Shade-level clamps.
// (1 − F(v·h)) · base · D(n·h, α_t) · V(n·v, n·l, α_t), α_t = r² clamp(2 ior − 2, 0, 1), l mirrored  [Khronos KHR_materials_transmission; glTF-Sample-Viewer (applyIorToRoughness)]
fn specular_transmission_thin(
    base_color: vec3<f32>,
    f0: vec3<f32>,
    n_dot_v: f32,
    n_dot_l: f32,
    n_dot_h: f32,
    v_dot_h: f32,
    roughness: f32,
    ior: f32,
) -> vec3<f32> {
    let r = clamp(roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let n = clamp(ior, 1.0, REFSHADE_IOR_MAX);
    let alpha = r * r * saturate(2.0 * (n - 1.0));
    // 1 - F as (1 - f0)(1 - (1 - v.h)^5): no cancellation at grazing v.h.
    let kept = (vec3<f32>(1.0) - saturate(f0)) * refshade_one_minus_pow5_complement(saturate(v_dot_h));
    let lobe = d_ggx(n_dot_h, alpha) * v_smith_ggx_correlated(nv, n_dot_l, alpha);
    return kept * saturate(base_color) * lobe;
}

// Beer-Lambert attenuation through the volume: c^(d / d_att), as 2^(ratio log2 c) with c = 0
// apart (0^0 = 1, 0^x = 0), since WGSL's pow is undefined at 0. The ratio is splatted to a
// vec3 before the product: Mesa's GLSL compiler folds exp2(y * log2(x)) with a scalar y into
// pow(x, y) and, on constant arguments, takes y's missing components as 0
// (`mesa-glsl-pow-scalar-exponent` in the catalogue's known defects).
// c^(d / d_att)  [Beer 1852; Lambert 1760; Khronos KHR_materials_volume]
fn volume_attenuation(attenuation_color: vec3<f32>, attenuation_distance: f32, distance: f32) -> vec3<f32> {
    let d = max(distance, 0.0);
    let d_att = max(attenuation_distance, 1.17549435e-38);
    let ratio = clamp(d / d_att, 0.0, 1e18);
    let c = saturate(attenuation_color);
    let powered = exp2(vec3<f32>(ratio) * log2(max(c, vec3<f32>(1.17549435e-38))));
    let at_zero = select(vec3<f32>(1.0), vec3<f32>(0.0), ratio > 0.0);
    return select(at_zero, powered, c > vec3<f32>(0.0));
}
