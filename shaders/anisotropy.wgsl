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
