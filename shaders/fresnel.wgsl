// refshade fresnel.wgsl: f0 from an index of refraction, the exact Fresnel equations of a
// dielectric and of a conductor, and the F82-tint model. Twin of src/fresnel.rs; needs
// brdf.wgsl (fresnel_schlick). The cosine comes first; every index is the far medium's over
// the incident one's.

// The largest index the terms distinguish; its fourth power is still a finite f32.
const REFSHADE_IOR_MAX: f32 = 1e4;
// The smallest relative index the exact terms use, 1 / REFSHADE_IOR_MAX.
const REFSHADE_ETA_MIN: f32 = 1e-4;
// The largest extinction coefficient k: 4 n^2 k^2 stays finite at REFSHADE_IOR_MAX.
const REFSHADE_EXTINCTION_MAX: f32 = 1e4;

// Normal-incidence reflectance from an index of refraction, ior clamped to [1, 1e4]; 0.04
// exactly at the default 1.5, the core model's f0 (the quotient squared is not).
// ((ior − 1) / (ior + 1))²  [Khronos KHR_materials_ior; Fresnel 1823 at normal incidence]
fn f0_from_ior(ior: f32) -> f32 {
    if ior == 1.5 {
        return 0.04;
    }
    return refshade_f0_quotient(ior);
}

// ((n - 1) / (n + 1))^2, n clamped to [1, 1e4]: f0_from_ior without the default's exact 0.04
// (the film of iridescence.wgsl compares its base against this).
fn refshade_f0_quotient(ior: f32) -> f32 {
    let n = clamp(ior, 1.0, REFSHADE_IOR_MAX);
    let r = (n - 1.0) / (n + 1.0);
    return r * r;
}

// KHR_materials_specular's dielectric f0 (its f90 is `specular`).
// min(((ior − 1) / (ior + 1))² · specular_color, 1) · specular  [Khronos KHR_materials_specular]
fn dielectric_f0(ior: f32, specular_color: vec3<f32>, specular: f32) -> vec3<f32> {
    let colour = clamp(specular_color, vec3<f32>(0.0), vec3<f32>(1e18));
    return min(colour * f0_from_ior(ior), vec3<f32>(1.0)) * saturate(specular);
}

// eta^2 - sin^2(theta_i), from whichever of eta^2 - s2 and (eta - 1)(eta + 1) + c^2 rounds
// less: the first where eta^2 < c^2 (small eta near normal incidence), the second elsewhere
// (eta near 1 at grazing c).
fn refshade_eta_squared_less_sine_squared(e: f32, c: f32, s2: f32) -> f32 {
    if e * e < c * c {
        return e * e - s2;
    }
    return (e - 1.0) * (e + 1.0) + c * c;
}

// Exact unpolarised dielectric Fresnel; 1 under total internal reflection.
// (R_s² + R_p²) / 2, R_s = (c − g) / (c + g), R_p = (η² c − g) / (η² c + g), g = √(η² − 1 + c²); 1 if η² − 1 + c² < 0  [Fresnel 1823; Born and Wolf, Principles of Optics §1.5; Walter et al. 2007, eq. 22]
// The amplitudes as R_s = (1 - eta^2) / (c + g)^2 and
// R_p = (eta^2 - 1)(c^2 eta^2 - sin^2) / (eta^2 c + g)^2: no cancellation as eta -> 1.
fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> f32 {
    let c = saturate(cos_theta_i);
    let e = clamp(eta, REFSHADE_ETA_MIN, REFSHADE_IOR_MAX);
    let e2 = e * e;
    // eta^2 cos^2(theta_t) = eta^2 - sin^2(theta_i).
    let s2 = (1.0 - c) * (1.0 + c);
    let g2 = refshade_eta_squared_less_sine_squared(e, c, s2);
    if g2 < 0.0 {
        return 1.0;
    }
    let g = sqrt(g2);
    let ds = c + g;
    let dp = e2 * c + g;
    // eta = 1 at grazing: no interface.
    if !(ds > 0.0 && dp > 0.0) {
        return 0.0;
    }
    let one_minus_e2 = (1.0 - e) * (1.0 + e);
    let rs = one_minus_e2 / (ds * ds);
    // c^2 (eta^2 + 1) - 1 as c^2 eta^2 - sin^2: cancels only at Brewster's angle.
    let rp = -one_minus_e2 * (c * c * e2 - s2) / (dp * dp);
    // Rounding can lift the sum past 1 at grazing c: F is a share.
    return min(0.5 * (rs * rs + rp * rp), 1.0);
}

// One channel of fresnel_conductor, n and k clamped. a + i b = sqrt(n^2 - sin^2), where a^2
// and b^2 are (t +- x) / 2, each from the form that does not cancel.
fn refshade_conductor_channel(c: f32, n: f32, k: f32) -> f32 {
    let s2 = (1.0 - c) * (1.0 + c);
    let x = refshade_eta_squared_less_sine_squared(n, c, s2) - k * k;
    let nk2 = 4.0 * n * n * k * k;
    let t = sqrt(x * x + nk2);
    var a2: f32;
    var b2: f32;
    if x >= 0.0 {
        a2 = 0.5 * (t + x);
        b2 = select(0.0, 0.5 * nk2 / (t + x), a2 > 0.0);
    } else {
        a2 = 0.5 * nk2 / (t - x);
        b2 = 0.5 * (t - x);
    }
    let a = sqrt(a2);
    let rs_num = (a - c) * (a - c) + b2;
    let rs_den = (a + c) * (a + c) + b2;
    let ac = a * c;
    let bc2 = b2 * c * c;
    let rp_num = (ac - s2) * (ac - s2) + bc2;
    let rp_den = (ac + s2) * (ac + s2) + bc2;
    // n = 1, k = 0 at grazing: no interface.
    if !(rs_den > 0.0) {
        return 0.0;
    }
    let rs = rs_num / rs_den;
    let rp = select(rs, rs * (rp_num / rp_den), rp_den > 0.0);
    return min(0.5 * (rs + rp), 1.0);
}

// Exact unpolarised conductor Fresnel for n = eta + i k per channel.
// (R_s + R_p) / 2, R_s = |c − w|² / |c + w|², R_p = |n² c − w|² / |n² c + w|², w = √(n² − 1 + c²), n = η + i k  [Born and Wolf, Principles of Optics §14.2; Lagarde 2013, Memo on Fresnel equations]
fn fresnel_conductor(cos_theta_i: f32, eta: vec3<f32>, k: vec3<f32>) -> vec3<f32> {
    let c = saturate(cos_theta_i);
    let n = clamp(eta, vec3<f32>(REFSHADE_ETA_MIN), vec3<f32>(REFSHADE_IOR_MAX));
    let kk = clamp(k, vec3<f32>(0.0), vec3<f32>(REFSHADE_EXTINCTION_MAX));
    return vec3<f32>(
        refshade_conductor_channel(c, n.x, kk.x),
        refshade_conductor_channel(c, n.y, kk.y),
        refshade_conductor_channel(c, n.z, kk.z),
    );
}

// F82-tint metal Fresnel: Schlick's curve less b mu (1 - mu)^6, with F(1/7) = tint F_s(1/7).
// max(F_s(μ) − b μ (1 − μ)⁶, 0), F_s = f0 + (1 − f0)(1 − μ)⁵, b = F_s(1/7) (1 − f82_tint) / ((1/7)(6/7)⁶)  [Hoffman 2019, Fresnel Equations Considered Harmful; Kutz et al. 2021 (Adobe Standard Material); OpenPBR 2024]
fn fresnel_f82_tint(cos_theta_i: f32, f0: vec3<f32>, f82_tint: vec3<f32>) -> vec3<f32> {
    let mu = saturate(cos_theta_i);
    // 1 / ((1/7)(6/7)^6), to f32.
    let scale = 17.6513846;
    let b = fresnel_schlick(f0, 1.0 / 7.0) * (vec3<f32>(1.0) - saturate(f82_tint)) * scale;
    let y = 1.0 - mu;
    let y3 = y * y * y;
    return max(fresnel_schlick(f0, mu) - b * (mu * y3 * y3), vec3<f32>(0.0));
}
