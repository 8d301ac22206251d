// refshade ibl.wgsl: split-sum image-based lighting. Twin of src/ibl.rs. Needs brdf.wgsl and
// anisotropy.wgsl (the visible-normal sampler).

// The codes of the `model` argument of dfg.
const DFG_MODEL_SCHLICK_GGX: u32 = 0u;
const DFG_MODEL_HEIGHT_CORRELATED: u32 = 1u;
// Terms per partial sum in dfg.
const DFG_SUM_BLOCK: u32 = 256u;

// Hammersley point: (i / n, radical inverse of i); n = 0 as 1.
// (i / n, radical_inverse_base2(i))  [Hammersley 1964; Dammertz 2012]
fn hammersley(i: u32, n: u32) -> vec2<f32> {
    let radical_inverse = f32(reverseBits(i)) * 2.3283064365386963e-10;
    return vec2<f32>(f32(i) / f32(max(n, 1u)), radical_inverse);
}

// GGX half vector in tangent space
// φ = 2π ξ.x, cos²θ = (1 − ξ.y) / (1 + (α² − 1) ξ.y); (sinθ cosφ, sinθ sinφ, cosθ)  [Walter et al. 2007; Karis 2013]
// phi = 2 pi xi.x, cos^2 theta = (1 - xi.y) / (1 + (alpha^2 - 1) xi.y), density D(h) (n.h).
fn importance_sample_ggx(xi: vec2<f32>, alpha: f32) -> vec3<f32> {
    let a = clamp(alpha, REFSHADE_ALPHA_FLOOR, 1.0);
    let a2 = a * a;
    let u = saturate(xi.x);
    let w = saturate(xi.y);
    let phi = (2.0 * REFSHADE_PI) * u;
    let denom = (1.0 - w) + a2 * w;
    let cos_theta = sqrt((1.0 - w) / denom);
    // sin theta from its own closed form keeps the tiny angles of small alpha.
    let sin_theta = sqrt(a2 * w / denom);
    return vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// GGX visible-normal sampling: a tangent-space half
// h = unstretch(wi + uniform point on the cap z ≥ −wi.z), wi = normalize(α v.x, α v.y, v.z); density G1(v) max(0, v·h) D(h) / (n·v)  [Heitz 2018; Dupuy and Benyoub 2023]
// vector with density G1(v) max(0, v.h) D(h) / (n.v), by the spherical-cap construction.
// The anisotropic sampler (anisotropy.wgsl) at alpha_t = alpha_b.
fn importance_sample_ggx_visible(xi: vec2<f32>, v: vec3<f32>, alpha: f32) -> vec3<f32> {
    return importance_sample_ggx_visible_anisotropic(xi, v, alpha, alpha);
}

// Split-sum DFG term (scale, bias), E_spec = f0 scale + bias
// (scale, bias) = ∫ ((1 − F_c), F_c) f/F cos θ_l dω, F_c = (1 − v·h)⁵, by GGX visible-normal importance sampling  [Karis 2013]
// the integral of ((1 - Fc), Fc) f/F cos(theta_l), Fc = (1 - v.h)^5, from visible-normal
// samples at the Hammersley set shifted by half a cell; each weight is G2 / G1(v).
// model: DFG_MODEL_SCHLICK_GGX or DFG_MODEL_HEIGHT_CORRELATED.
fn dfg(n_dot_v: f32, roughness: f32, model: u32, samples: u32) -> vec2<f32> {
    let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let r = saturate(roughness);
    let alpha = r * r;
    let k = k_ibl(r);
    let v = vec3<f32>(sqrt((1.0 - nv) * (1.0 + nv)), 0.0, nv);
    // 1 / G1(v) of the sampling density.
    let inv_g1_v = 1.0 + lambda_ggx(nv, alpha);
    // samples clamped to [1, 2^24] (MAX_SAMPLES), as on the CPU.
    let n = clamp(samples, 1u, 16777216u);
    // A midpoint rule rather than a left-endpoint one: no bias of 0.5 / n.
    let half_cell = 0.5 / f32(n);
    var scale = 0.0;
    var bias = 0.0;
    // Blocked summation (partial sums of DFG_SUM_BLOCK terms) keeps the f32 rounding error
    // near (block + n / block) eps rather than n eps.
    for (var first = 0u; first < n; first += DFG_SUM_BLOCK) {
        var block_scale = 0.0;
        var block_bias = 0.0;
        let last = min(n, first + DFG_SUM_BLOCK);
        for (var i = first; i < last; i++) {
            let point = hammersley(i, n);
            let xi = vec2<f32>(point.x + half_cell, point.y + half_cell);
            let h = importance_sample_ggx_visible(xi, v, alpha);
            let v_dot_h = saturate(dot(v, h));
            let n_dot_l = min(2.0 * v_dot_h * h.z - nv, 1.0);
            if n_dot_l > 0.0 {
                // f/F cos(theta_l) / pdf(l) = G2 / G1(v), pdf(l) = G1(v) D / (4 n.v).
                var g2: f32;
                if model == DFG_MODEL_SCHLICK_GGX {
                    g2 = g_smith_schlick_ggx(nv, n_dot_l, k);
                } else {
                    g2 = g_smith_ggx_correlated(nv, n_dot_l, alpha);
                }
                let weight = g2 * inv_g1_v;
                let fc = refshade_pow5(1.0 - v_dot_h);
                block_scale += (1.0 - fc) * weight;
                block_bias += fc * weight;
            }
        }
        scale += block_scale;
        bias += block_bias;
    }
    return vec2<f32>(scale, bias) / f32(n);
}

// The largest radiance (and SH coefficient magnitude) the readers take: +-inf become it.
const REFSHADE_RADIANCE_CAP: f32 = 1e18;

// Prefiltered-environment mip level
// r · (levels − 1)  [the baker's and the reader's one mapping; Karis 2013]
// lod = r (levels - 1); level 0 is the mirror, the last level r = 1.
fn roughness_to_lod(roughness: f32, levels: u32) -> f32 {
    return saturate(roughness) * f32(max(levels, 1u) - 1u);
}

// Split-sum specular: prefiltered (F_r scale + bias), F_r the roughness-aware
// prefiltered · (F_r · scale + bias), F_r = fresnel_schlick_roughness(f0, n·v, r)  [Karis 2013]
// Fresnel at n.v, dfg = the LUT's (scale, bias).
fn specular_ibl(prefiltered: vec3<f32>, f0: vec3<f32>, n_dot_v: f32, roughness: f32, dfg: vec2<f32>) -> vec3<f32> {
    let f = fresnel_schlick_roughness(f0, n_dot_v, roughness);
    let l = clamp(prefiltered, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP));
    return l * (f * saturate(dfg.x) + vec3<f32>(saturate(dfg.y)));
}

// Single plus multiple scattering for image-based light
// FssEss + Ems · FssEss · Favg / (1 − Favg · Ems); FssEss = f0 · scale + bias, Ems = 1 − (scale + bias), Favg = f0 + (1 − f0)/21  [Fdez-Agüera 2019]
// FssEss = f0 scale + bias, Ems = 1 - (scale + bias), Favg = f0 + (1 - f0) / 21,
// FmsEms = Ems FssEss Favg / (1 - Favg Ems); returns FssEss + FmsEms.
fn multiscatter_ibl(f0: vec3<f32>, dfg: vec2<f32>) -> vec3<f32> {
    let f0s = saturate(f0);
    let scale = saturate(dfg.x);
    let bias = saturate(dfg.y);
    let ess = saturate(scale + bias);
    let ems = 1.0 - ess;
    let fss_ess = f0s * scale + vec3<f32>(bias);
    let one_minus_f0 = vec3<f32>(1.0) - f0s;
    let f_avg = f0s + one_minus_f0 * (1.0 / 21.0);
    // 1 - Favg Ems = (1 - f0) 20/21 + Favg Ess: non-negative terms, no cancellation for
    // bright metals; the floor only guards f0 = 1 with scale + bias = 0.
    let denom = max(one_minus_f0 * (20.0 / 21.0) + f_avg * ess, vec3<f32>(1e-6));
    return fss_ess + fss_ess * f_avg * ems / denom;
}

// Energy compensation for direct light: 1 + f0 (1/E - 1),
// 1 + f0 (1/E − 1), E = scale + bias  [Kulla and Conty 2017; Filament]
// E = scale + bias, the lobe's directional albedo at f0 = 1.
fn energy_compensation(f0: vec3<f32>, e: f32) -> vec3<f32> {
    let ee = clamp(e, 1e-4, 1.0);
    return vec3<f32>(1.0) + saturate(f0) * (1.0 / ee - 1.0);
}

// DFG LUT coordinate: texel centres at (i + 0.5) / N, so with linear filtering and
// (n·v, r): texel centres at (i + 0.5)/N, linear filtering, clamp to edge  [docs/SPEC.md LUT layout]
// clamp-to-edge the coordinate is (n.v, r).
fn dfg_lut_uv(n_dot_v: f32, roughness: f32) -> vec2<f32> {
    return vec2<f32>(saturate(n_dot_v), saturate(roughness));
}

// Irradiance from nine SH coefficients of radiance [Ramamoorthi and Hanrahan 2001]:
// E(n) = sum A_l L_lm Y_lm(n), A = (pi, 2 pi / 3, pi / 4); order L00, L1-1, L10, L11,
// L2-2, L2-1, L20, L21, L22.
fn refshade_sh_coefficient(c: vec3<f32>, scale: vec3<f32>) -> vec3<f32> {
    return clamp(c, vec3<f32>(-3.4028234e38), vec3<f32>(3.4028234e38)) * scale;
}

// Per channel, the scale that brings the largest coefficient (infinities as the largest
// f32) to the cap: the nine are scaled together, so the constant band keeps its weight.
fn refshade_sh_scale(c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, c4: vec3<f32>, c5: vec3<f32>, c6: vec3<f32>, c7: vec3<f32>, c8: vec3<f32>) -> vec3<f32> {
    var m = vec3<f32>(0.0);
    m = max(m, abs(refshade_sh_coefficient(c0, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c1, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c2, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c3, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c4, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c5, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c6, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c7, vec3<f32>(1.0))));
    m = max(m, abs(refshade_sh_coefficient(c8, vec3<f32>(1.0))));
    let cap = vec3<f32>(REFSHADE_RADIANCE_CAP);
    return select(vec3<f32>(1.0), cap / m, m > cap);
}

// Σ Â_l L_lm Y_lm(n), Â = (π, 2π/3, π/4), real SH to l = 2  [Ramamoorthi and Hanrahan 2001]
fn sh9_irradiance(n: vec3<f32>, c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, c4: vec3<f32>, c5: vec3<f32>, c6: vec3<f32>, c7: vec3<f32>, c8: vec3<f32>) -> vec3<f32> {
    let d = clamp(n, vec3<f32>(-1.0), vec3<f32>(1.0));
    let y0 = 0.28209479177387814;   // 1 / (2 sqrt(pi))
    let y1 = 0.4886025119029199;    // sqrt(3 / (4 pi))
    let y2 = 1.0925484305920792;    // sqrt(15 / (4 pi))
    let y20 = 0.31539156525252005;  // sqrt(5 / (16 pi))
    let y22 = 0.5462742152960396;   // sqrt(15 / (16 pi))
    let a1 = 2.0 * REFSHADE_PI / 3.0;
    let a2 = REFSHADE_PI / 4.0;
    let s = refshade_sh_scale(c0, c1, c2, c3, c4, c5, c6, c7, c8);
    var e = refshade_sh_coefficient(c0, s) * (REFSHADE_PI * y0);
    e += refshade_sh_coefficient(c1, s) * (a1 * (y1 * d.y));
    e += refshade_sh_coefficient(c2, s) * (a1 * (y1 * d.z));
    e += refshade_sh_coefficient(c3, s) * (a1 * (y1 * d.x));
    e += refshade_sh_coefficient(c4, s) * (a2 * (y2 * d.x * d.y));
    e += refshade_sh_coefficient(c5, s) * (a2 * (y2 * d.y * d.z));
    e += refshade_sh_coefficient(c6, s) * (a2 * (y20 * (3.0 * d.z * d.z - 1.0)));
    e += refshade_sh_coefficient(c7, s) * (a2 * (y2 * d.x * d.z));
    e += refshade_sh_coefficient(c8, s) * (a2 * (y22 * (d.x * d.x - d.y * d.y)));
    return e;
}

// Lambertian diffuse from irradiance: albedo E / pi.
// albedo · E / π  [Lambert; Ramamoorthi and Hanrahan 2001]
fn diffuse_ibl(albedo: vec3<f32>, irradiance: vec3<f32>) -> vec3<f32> {
    let e = clamp(irradiance, vec3<f32>(0.0), vec3<f32>(REFSHADE_RADIANCE_CAP));
    return saturate(albedo) * e * REFSHADE_FRAC_1_PI;
}

// Kulla and Conty's multiple-scattering lobe for direct light: what a single-scattering
// lobe loses, given back diffusely, tinted by every further bounce's average Fresnel.
// (1 − E(μ_o))(1 − E(μ_i)) / (π (1 − E_avg)) · F_avg² E_avg / (1 − F_avg (1 − E_avg))  [Kulla and Conty 2017, Revisiting Physically Based Shading at Imageworks]
// E from the DFG term at f0 = 1 (scale + bias), E_avg its average; 1 - F_avg (1 - E_avg)
// as (1 - F_avg) + F_avg E_avg, non-negative terms.
fn kulla_conty_multiscatter(e_o: f32, e_i: f32, e_avg: f32, f_avg: vec3<f32>) -> vec3<f32> {
    let eo = saturate(e_o);
    let ei = saturate(e_i);
    let ea = saturate(e_avg);
    let lost_avg = max(1.0 - ea, 1e-6);
    let white = (1.0 - eo) * (1.0 - ei) / (REFSHADE_PI * lost_avg);
    let f = saturate(f_avg);
    let tint = (f * f * ea) / max(vec3<f32>(1.0) - f + f * ea, vec3<f32>(1e-6));
    return tint * white;
}
