// refshade brdf.wgsl: microfacet and diffuse BRDF terms. Twin of src/brdf.rs; the names,
// argument orders and clamps are those of docs/SPEC.md and the Rust documentation.
// Cosines are clamped to [0, 1], `alpha` is r², `roughness` is perceptual r.

const REFSHADE_PI: f32 = 3.14159265358979323846;
const REFSHADE_FRAC_1_PI: f32 = 0.318309886183790671538;
// The smallest alpha the GGX terms use (that of roughness 1e-4): keeps D(1) = 1/(pi alpha^2) finite.
const REFSHADE_ALPHA_FLOOR: f32 = 1e-8;
// The smallest cosine a term divides by; its square is still a normal f32.
const REFSHADE_COSINE_FLOOR: f32 = 1e-18;
// Shade-level clamps (docs/SPEC.md).
const REFSHADE_MIN_SHADE_ROUGHNESS: f32 = 0.045;
const REFSHADE_MIN_SHADE_N_DOT_V: f32 = 1e-4;

// x^5 by two squarings.
fn refshade_pow5(x: f32) -> f32 {
    let x2 = x * x;
    return x2 * x2 * x;
}

// 1 - (1 - c)^5 without cancellation near c = 0: c (1 + y + y^2 + y^3 + y^4), y = 1 - c.
fn refshade_one_minus_pow5_complement(c: f32) -> f32 {
    let y = 1.0 - c;
    return c * (1.0 + y * (1.0 + y * (1.0 + y * (1.0 + y))));
}

// GGX / Trowbridge-Reitz distribution
// α² / (π ((n·h)² (α² − 1) + 1)²)  [Trowbridge-Reitz 1975; Walter et al. 2007]
// D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)
fn d_ggx(n_dot_h: f32, alpha: f32) -> f32 {
    let x = saturate(n_dot_h);
    let a = clamp(alpha, REFSHADE_ALPHA_FLOOR, 1.0);
    let a2 = a * a;
    // (n.h)^2 (a2 - 1) + 1 = (1 - n.h)(1 + n.h) + (n.h)^2 a2: exact near the peak.
    let denom = (1.0 - x) * (1.0 + x) + x * x * a2;
    return a2 / (REFSHADE_PI * denom * denom);
}

// Charlie sheen distribution, sin^(1/alpha) of the half vector's angle: cloth's rim.
// (2 + 1/α) sin^(1/α)(θ_h) / (2π), sin²θ_h = 1 − (n·h)²  [Estevez and Kulla 2017]
// alpha is clamped to [0.045^2, 1]: the exponent 1/(2 alpha) amplifies the rounding of sin^2.
fn d_charlie(n_dot_h: f32, alpha: f32) -> f32 {
    let x = saturate(n_dot_h);
    let floor = REFSHADE_MIN_SHADE_ROUGHNESS * REFSHADE_MIN_SHADE_ROUGHNESS;
    let inv_alpha = 1.0 / clamp(alpha, floor, 1.0);
    // sin^2 = (1 - n.h)(1 + n.h): exact near the peak of the GGX lobe, as in d_ggx.
    let sin2 = (1.0 - x) * (1.0 + x);
    return (2.0 + inv_alpha) * pow(sin2, 0.5 * inv_alpha) / (2.0 * REFSHADE_PI);
}

// Schlick-GGX masking: G1 = x / (x (1 - k) + k); 0 where x = k = 0.
// x / (x (1 − k) + k)  [Schlick 1994; Karis 2013]
fn g1_schlick_ggx(n_dot_x: f32, k: f32) -> f32 {
    let x = saturate(n_dot_x);
    let kk = saturate(k);
    let denom = x * (1.0 - kk) + kk;
    return select(0.0, x / denom, denom > 0.0);
}

// Separable Smith-Schlick-GGX: G = G1(n.v) G1(n.l)
// g1(n·v) · g1(n·l)  [Schlick 1994; Karis 2013]
fn g_smith_schlick_ggx(n_dot_v: f32, n_dot_l: f32, k: f32) -> f32 {
    return g1_schlick_ggx(n_dot_v, k) * g1_schlick_ggx(n_dot_l, k);
}

// Schlick k for analytic lights: k = (r + 1)^2 / 8
// (r + 1)² / 8  [Karis 2013]
fn k_direct(roughness: f32) -> f32 {
    let r1 = saturate(roughness) + 1.0;
    return r1 * r1 / 8.0;
}

// Schlick k for image-based light: k = r^2 / 2
// r² / 2  [Karis 2013]
fn k_ibl(roughness: f32) -> f32 {
    let r = saturate(roughness);
    return r * r / 2.0;
}

// Smith Lambda for GGX: (-1 + sqrt(1 + alpha^2 (1 - x^2) / x^2)) / 2,
// (−1 + √(1 + α² (1 − x²) / x²)) / 2  [Heitz 2014]
// as t / (2 (1 + sqrt(1 + t))) to avoid the cancellation at small t.
fn lambda_ggx(n_dot_x: f32, alpha: f32) -> f32 {
    let x = clamp(n_dot_x, REFSHADE_COSINE_FLOOR, 1.0);
    let a = saturate(alpha);
    // (alpha / x)^2 rather than alpha^2 / x^2: alpha^2 underflows below 1e-19, alpha / x does not.
    let r = a / x;
    let t = r * r * ((1.0 - x) * (1.0 + x));
    return t / (2.0 * (1.0 + sqrt(1.0 + t)));
}

// Height-correlated Smith G2: 1 / (1 + Lambda(n.v) + Lambda(n.l))
// 1 / (1 + Λ(n·v) + Λ(n·l))  [Heitz 2014]
fn g_smith_ggx_correlated(n_dot_v: f32, n_dot_l: f32, alpha: f32) -> f32 {
    return 1.0 / (1.0 + lambda_ggx(n_dot_v, alpha) + lambda_ggx(n_dot_l, alpha));
}

// Height-correlated Smith visibility V = G2 / (4 n.v n.l)
// 0.5 / (n·l √((n·v)² (1 − α²) + α²) + n·v √((n·l)² (1 − α²) + α²))  [Heitz 2014; Filament]
fn v_smith_ggx_correlated(n_dot_v: f32, n_dot_l: f32, alpha: f32) -> f32 {
    let nv = clamp(n_dot_v, REFSHADE_COSINE_FLOOR, 1.0);
    let nl = clamp(n_dot_l, REFSHADE_COSINE_FLOOR, 1.0);
    let a = saturate(alpha);
    let a2 = a * a;
    let one_minus_a2 = 1.0 - a2;
    let ggx_v = nl * sqrt(nv * nv * one_minus_a2 + a2);
    let ggx_l = nv * sqrt(nl * nl * one_minus_a2 + a2);
    return 0.5 / (ggx_v + ggx_l);
}

// f0 (1 - Fc) + f90 Fc, Fc = (1 - c)^5: Schlick's interpolation as two non-negative terms,
// equal to f0 + (f90 - f0) Fc without its cancellation when f90 < f0 or c is grazing.
fn refshade_schlick_mix(f0: vec3<f32>, f90: vec3<f32>, c: f32) -> vec3<f32> {
    let cc = saturate(c);
    return f0 * refshade_one_minus_pow5_complement(cc) + f90 * refshade_pow5(1.0 - cc);
}

// Schlick Fresnel: F = f0 + (1 - f0)(1 - v.h)^5
// f0 + (1 − f0) (1 − v·h)⁵  [Schlick 1994]
fn fresnel_schlick(f0: vec3<f32>, v_dot_h: f32) -> vec3<f32> {
    return fresnel_schlick_f90(f0, 1.0, v_dot_h);
}

// Schlick Fresnel with grazing reflectance: F = f0 + (f90 - f0)(1 - v.h)^5
// f0 + (f90 − f0) (1 − v·h)⁵  [Schlick 1994]
fn fresnel_schlick_f90(f0: vec3<f32>, f90: f32, v_dot_h: f32) -> vec3<f32> {
    return refshade_schlick_mix(saturate(f0), vec3<f32>(saturate(f90)), v_dot_h);
}

// Roughness-aware ambient Fresnel, not reciprocal by design
// f0 + (max(1 − r, f0) − f0) (1 − n·v)⁵  [Lagarde 2011, after Karis 2013; not reciprocal, by design]
// F = f0 + (max(1 - r, f0) - f0)(1 - n.v)^5
fn fresnel_schlick_roughness(f0: vec3<f32>, n_dot_v: f32, roughness: f32) -> vec3<f32> {
    let f0s = saturate(f0);
    let grazing = 1.0 - saturate(roughness);
    return refshade_schlick_mix(f0s, max(f0s, vec3<f32>(grazing)), n_dot_v);
}

// Lambert: albedo / pi
// albedo / π  [Lambert 1760]
fn diffuse_lambert(albedo: vec3<f32>) -> vec3<f32> {
    return albedo * REFSHADE_FRAC_1_PI;
}

fn refshade_burley_scatter(f90: f32, x: f32) -> f32 {
    return 1.0 + (f90 - 1.0) * refshade_pow5(1.0 - saturate(x));
}

// Disney diffuse: albedo/pi S(n.l) S(n.v), S(x) = 1 + (f90 - 1)(1 - x)^5,
// albedo/π · S(n·l) S(n·v), S(x) = 1 + (f90 − 1)(1 − x)⁵, f90 = 0.5 + 2 r (l·h)²  [Burley 2012]
// f90 = 0.5 + 2 r (l.h)^2; albedo, the cosines and r clamped to [0, 1].
fn diffuse_burley(albedo: vec3<f32>, n_dot_v: f32, n_dot_l: f32, l_dot_h: f32, roughness: f32) -> vec3<f32> {
    let lh = saturate(l_dot_h);
    let f90 = 0.5 + 2.0 * saturate(roughness) * lh * lh;
    return saturate(albedo) * (refshade_burley_scatter(f90, n_dot_l) * refshade_burley_scatter(f90, n_dot_v) * REFSHADE_FRAC_1_PI);
}

// D G / (4 n.v n.l) with the shade-level clamps; G / (4 n.v n.l) as
// 1 / (4 (n.v (1 - k) + k)(n.l (1 - k) + k)), finite at n.l = 0.
fn refshade_cook_torrance_dv(n_dot_v: f32, n_dot_l: f32, n_dot_h: f32, roughness: f32) -> f32 {
    let r = clamp(roughness, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let nl = saturate(n_dot_l);
    let k = k_direct(r);
    let one_minus_k = 1.0 - k;
    let vis = 1.0 / (4.0 * (nv * one_minus_k + k) * (nl * one_minus_k + k));
    return d_ggx(n_dot_h, r * r) * vis;
}

// Cook-Torrance specular
// D(α) · G_schlick_ggx(k_direct) · F / (4 n·v n·l)  [Cook and Torrance 1982; Karis 2013]
// D(alpha) G_schlick_ggx(k_direct) F / (4 n.v n.l)
fn specular_cook_torrance(f0: vec3<f32>, n_dot_v: f32, n_dot_l: f32, n_dot_h: f32, v_dot_h: f32, roughness: f32) -> vec3<f32> {
    return fresnel_schlick(f0, v_dot_h) * refshade_cook_torrance_dv(n_dot_v, n_dot_l, n_dot_h, roughness);
}

// F and kd = (1 - F)(1 - m) of the metallic-roughness mix, for a dielectric of f0 `df0` and
// f90 `df90` (0.04 and 1 in the core model) and a metal of f0 albedo: one Schlick term of
// f0 = mix(df0, albedo, m), f90 = df90 (1 - m) + m (exactly 1 at df90 = 1), all as
// non-negative terms (no cancellation for dark metals, weak speculars or at grazing v.h);
// the core model's bits at (0.04, 1).
struct RefshadeFresnelWeights {
    f: vec3<f32>,
    kd: vec3<f32>,
}

fn refshade_metallic_fresnel(albedo: vec3<f32>, metallic: f32, df0: vec3<f32>, df90: f32, v_dot_h: f32) -> RefshadeFresnelWeights {
    let m = saturate(metallic);
    let d = saturate(df0);
    let f0 = d * (1.0 - m) + albedo * m;
    let f90_d = saturate(df90);
    let missing = (1.0 - f90_d) * (1.0 - m);
    let c = saturate(v_dot_h);
    let f = fresnel_schlick_f90(f0, f90_d * (1.0 - m) + m, c);
    // 1 - F = (1 - f0)(1 - (1 - c)^5) + (1 - f90)(1 - c)^5, 1 - f0 = mix(1 - df0, 1 - albedo, m).
    let one_minus_f0 = (vec3<f32>(1.0) - d) * (1.0 - m) + (vec3<f32>(1.0) - albedo) * m;
    let kd = one_minus_f0 * (refshade_one_minus_pow5_complement(c) * (1.0 - m)) + vec3<f32>(missing * refshade_pow5(1.0 - c) * (1.0 - m));
    return RefshadeFresnelWeights(f, kd);
}

// Metallic-roughness BRDF: f0 = mix(0.04, albedo, metallic),
// f0 = mix(0.04, albedo, metallic); kd = (1 − F)(1 − metallic); kd · albedo/π + specular  [Karis 2013]
// kd = (1 - F)(1 - metallic), f = kd albedo/pi + specular
fn brdf_metallic_roughness(albedo: vec3<f32>, metallic: f32, roughness: f32, n_dot_v: f32, n_dot_l: f32, n_dot_h: f32, v_dot_h: f32) -> vec3<f32> {
    return brdf_metallic_roughness_specular(albedo, metallic, roughness, vec3<f32>(0.04), 1.0, n_dot_v, n_dot_l, n_dot_h, v_dot_h);
}

// The metallic-roughness BRDF with KHR_materials_specular's dielectric: f0 = s f0_dielectric,
// f90 = s; the core model's bits at (0.04, 1).
// f0 = mix(s f0_d, albedo, m), f90 = mix(s, 1, m); kd = (1 − F)(1 − m); kd · albedo/π + F D G / (4 n·v n·l)  [Karis 2013; Khronos KHR_materials_specular]
fn brdf_metallic_roughness_specular(albedo: vec3<f32>, metallic: f32, roughness: f32, f0_dielectric: vec3<f32>, specular: f32, n_dot_v: f32, n_dot_l: f32, n_dot_h: f32, v_dot_h: f32) -> vec3<f32> {
    let base = saturate(albedo);
    let s = saturate(specular);
    let w = refshade_metallic_fresnel(base, metallic, saturate(f0_dielectric) * s, s, v_dot_h);
    return w.kd * diffuse_lambert(base) + w.f * refshade_cook_torrance_dv(n_dot_v, n_dot_l, n_dot_h, roughness);
}
