// refshade anisotropy.wgsl: anisotropic GGX for KHR_materials_anisotropy, in a tangent frame
// (t, b, n) whose t is the anisotropy direction. Twin of src/anisotropy.rs; needs brdf.wgsl
// (its floors). Cosines first, then alpha along t and along b.

// KHR_materials_anisotropy's alphas: (mix(r^2, 1, s^2), r^2), r and s clamped to [0, 1].
// (mix(r², 1, s²), r²)  [Khronos KHR_materials_anisotropy; Kulla and Conty 2017]
fn anisotropic_alphas(roughness: f32, anisotropy: f32) -> vec2<f32> {
    let r = saturate(roughness);
    let a = r * r;
    let s = saturate(anisotropy);
    // mix(a, 1, s^2) as a (1 - s)(1 + s) + s^2: two non-negative terms.
    return vec2<f32>(a * ((1.0 - s) * (1.0 + s)) + s * s, a);
}

// Anisotropic GGX distribution, each cosine divided by its alpha (alpha^3 would underflow).
// 1 / (π α_t α_b ((t·h/α_t)² + (b·h/α_b)² + (n·h)²)²)  [Burley 2012, appendix B.2; Heitz 2014, eq. 83]
// x^2 is floored at 1, its least value for a unit h: D stays finite where all cosines vanish.
fn d_ggx_anisotropic(n_dot_h: f32, t_dot_h: f32, b_dot_h: f32, alpha_t: f32, alpha_b: f32) -> f32 {
    let at = clamp(alpha_t, REFSHADE_ALPHA_FLOOR, 1.0);
    let ab = clamp(alpha_b, REFSHADE_ALPHA_FLOOR, 1.0);
    let nh = saturate(n_dot_h);
    let th = clamp(t_dot_h, -1.0, 1.0) / at;
    let bh = clamp(b_dot_h, -1.0, 1.0) / ab;
    let x2 = max(th * th + bh * bh + nh * nh, 1.0);
    return 1.0 / (REFSHADE_PI * at * ab * x2 * x2);
}

// |(alpha_t t, alpha_b b, n)| for one direction, tangent cosines clamped to [-1, 1].
fn refshade_anisotropic_length(t: f32, b: f32, n: f32, at: f32, ab: f32) -> f32 {
    let x = at * clamp(t, -1.0, 1.0);
    let y = ab * clamp(b, -1.0, 1.0);
    return sqrt(x * x + y * y + n * n);
}

// Height-correlated Smith visibility for anisotropic GGX.
// 0.5 / (n·l |(α_t t·v, α_b b·v, n·v)| + n·v |(α_t t·l, α_b b·l, n·l)|)  [Heitz 2014, eq. 99; Filament]
fn v_smith_ggx_correlated_anisotropic(
    n_dot_v: f32,
    n_dot_l: f32,
    t_dot_v: f32,
    b_dot_v: f32,
    t_dot_l: f32,
    b_dot_l: f32,
    alpha_t: f32,
    alpha_b: f32,
) -> f32 {
    let nv = clamp(n_dot_v, REFSHADE_COSINE_FLOOR, 1.0);
    let nl = clamp(n_dot_l, REFSHADE_COSINE_FLOOR, 1.0);
    let at = saturate(alpha_t);
    let ab = saturate(alpha_b);
    let lv = refshade_anisotropic_length(t_dot_v, b_dot_v, nv, at, ab);
    let ll = refshade_anisotropic_length(t_dot_l, b_dot_l, nl, at, ab);
    return 0.5 / (nl * lv + nv * ll);
}

// Anisotropic GGX visible-normal sampling in the tangent frame (x along t, y along b): v
// stretched by (alpha_t, alpha_b, 1), a uniform point on the spherical cap, unstretched.
// h = unstretch(wi + uniform point on the cap z ≥ −wi.z), wi = normalize(α_t v.x, α_b v.y, v.z); density G1(v) max(0, v·h) D(h) / (n·v)  [Heitz 2018; Dupuy and Benyoub 2023]
// v.z is clamped to >= 0; a zero v is taken as the normal.
fn importance_sample_ggx_visible_anisotropic(xi: vec2<f32>, v: vec3<f32>, alpha_t: f32, alpha_b: f32) -> vec3<f32> {
    let at = clamp(alpha_t, REFSHADE_ALPHA_FLOOR, 1.0);
    let ab = clamp(alpha_b, REFSHADE_ALPHA_FLOOR, 1.0);
    // v in the configuration where the microsurface is the unit hemisphere.
    let stretched = vec3<f32>(at * v.x, ab * v.y, max(v.z, 0.0));
    let len2 = dot(stretched, stretched);
    let wi = select(vec3<f32>(0.0, 0.0, 1.0), stretched / sqrt(len2), len2 > 0.0);
    // A uniform direction on the spherical cap z >= -wi.z, offset by wi: a visible normal.
    let phi = (2.0 * REFSHADE_PI) * saturate(xi.x);
    // The cap's z = 1 - s, s = xi.y (1 + wi.z); near xi.y = 1, h.z = (1 + wi.z)(1 - xi.y) and
    // 2 - s = h.z + (1 - wi.z), 1 - wi.z = |wi.xy|^2 / (1 + wi.z): sums that do not cancel.
    let s = saturate(xi.y) * (1.0 + wi.z);
    let hz = (1.0 + wi.z) * (1.0 - saturate(xi.y));
    let sin_theta = sqrt(max(s * (hz + (wi.x * wi.x + wi.y * wi.y) / (1.0 + wi.z)), 0.0));
    let h = vec3<f32>(sin_theta * cos(phi) + wi.x, sin_theta * sin(phi) + wi.y, hz);
    // Back to the microsurface of widths alpha_t, alpha_b.
    let unstretched = vec3<f32>(at * h.x, ab * h.y, max(h.z, 0.0));
    let len2_h = dot(unstretched, unstretched);
    return select(vec3<f32>(0.0, 0.0, 1.0), unstretched / sqrt(len2_h), len2_h > 0.0);
}
