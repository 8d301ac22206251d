// refshade sheen.wgsl: the visibility of the KHR_materials_sheen lobe (its distribution is
// brdf.wgsl's d_charlie). Twin of src/sheen.rs; needs brdf.wgsl and ibl.wgsl. alpha is (sheen roughness)^2.

// Ashikhmin and Premoze's cloth visibility as Neubelt and Pettineo use it.
// 1 / (4 (n·l + n·v − n·l n·v))  [Ashikhmin and Premože 2007; Neubelt and Pettineo 2013]
// The denominator as n.l + n.v (1 - n.l): non-negative terms.
fn v_neubelt(n_dot_v: f32, n_dot_l: f32) -> f32 {
    let nv = clamp(n_dot_v, REFSHADE_COSINE_FLOOR, 1.0);
    let nl = clamp(n_dot_l, REFSHADE_COSINE_FLOOR, 1.0);
    return 1.0 / (4.0 * (nl + nv * (1.0 - nl)));
}

// Estevez and Kulla's L(x) = a / (1 + b x^c) + d x + e, coefficients interpolated between
// their alpha = 1 and alpha = 0 fits by w = (1 - alpha)^2.
fn refshade_charlie_l(x: f32, w: f32) -> f32 {
    let a = 21.5473 + (25.3245 - 21.5473) * w;
    let b = 3.82987 + (3.32435 - 3.82987) * w;
    let c = 0.19823 + (0.16801 - 0.19823) * w;
    let d = -1.97760 + (-1.27393 - -1.97760) * w;
    let e = -4.32054 + (-4.85967 - -4.32054) * w;
    return a / (1.0 + b * pow(x, c)) + d * x + e;
}

// The Charlie distribution's Smith Lambda, by Estevez and Kulla's fit.
// exp(L(x)) if x < 1/2 else exp(2 L(1/2) − L(1 − x)), L(x) = a / (1 + b x^c) + d x + e  [Estevez and Kulla 2017, Production Friendly Microfacet Sheen BRDF]
fn lambda_sheen(n_dot_x: f32, alpha: f32) -> f32 {
    let x = saturate(n_dot_x);
    let a = clamp(alpha, REFSHADE_MIN_SHADE_ROUGHNESS * REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
    let w = (1.0 - a) * (1.0 - a);
    if x < 0.5 {
        return exp(refshade_charlie_l(x, w));
    }
    return exp(2.0 * refshade_charlie_l(0.5, w) - refshade_charlie_l(1.0 - x, w));
}

// The Charlie sheen visibility, Smith's height-correlated form with lambda_sheen.
// 1 / ((1 + Λ(n·v) + Λ(n·l)) 4 n·v n·l)  [Estevez and Kulla 2017]
fn v_sheen_charlie(n_dot_v: f32, n_dot_l: f32, alpha: f32) -> f32 {
    let nv = clamp(n_dot_v, REFSHADE_COSINE_FLOOR, 1.0);
    let nl = clamp(n_dot_l, REFSHADE_COSINE_FLOOR, 1.0);
    let g_inverse = 1.0 + lambda_sheen(nv, alpha) + lambda_sheen(nl, alpha);
    return 1.0 / (g_inverse * (4.0 * nv * nl));
}

// KHR_materials_sheen's scaling of the layer beneath: E from the sheen albedo table at
// dfg_lut_uv(n.x, sheen roughness); for image-based light pass E(n.v) twice.
// clamp(min(1 − max(c) E(n·v), 1 − max(c) E(n·l)), 0, 1)  [Khronos KHR_materials_sheen (albedo scaling)]
// min(1 - m a, 1 - m b) is 1 - m max(a, b), m >= 0.
fn sheen_albedo_scaling(sheen_color: vec3<f32>, albedo_v: f32, albedo_l: f32) -> f32 {
    let c = saturate(sheen_color);
    let m = max(c.x, max(c.y, c.z));
    let e = max(max(albedo_v, 0.0), max(albedo_l, 0.0));
    return saturate(1.0 - m * e);
}

// The sheen lobe's directional albedo by Monte Carlo, the sheen table's GPU baker: light
// directions uniform over the hemisphere at the half-cell-shifted Hammersley set, blocked
// sums as dfg's. Needs ibl.wgsl (hammersley, DFG_SUM_BLOCK).
// E = ∫ D_Charlie(n·h) V_Charlie(n·v, n·l) n·l dω_l ≈ (2π / N) Σ D V n·l, l uniform over the hemisphere  [Khronos KHR_materials_sheen; Estevez and Kulla 2017]
fn sheen_albedo(n_dot_v: f32, sheen_roughness: f32, samples: u32) -> f32 {
    let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let r = saturate(sheen_roughness);
    let alpha = r * r;
    let sin_v = sqrt((1.0 - nv) * (1.0 + nv));
    let lambda_v = lambda_sheen(nv, alpha);
    // samples clamped to [1, 2^24] (MAX_SAMPLES), as on the CPU.
    let n = clamp(samples, 1u, 16777216u);
    let half_cell = 0.5 / f32(n);
    var sum = 0.0;
    for (var first = 0u; first < n; first += DFG_SUM_BLOCK) {
        var block = 0.0;
        let last = min(n, first + DFG_SUM_BLOCK);
        for (var i = first; i < last; i++) {
            let point = hammersley(i, n);
            let mu_l = point.x + half_cell;
            // The azimuth from the view's, in [-pi, pi] where WGSL's cos is accurate.
            let phi = REFSHADE_PI * (2.0 * (point.y + half_cell) - 1.0);
            let sin_l = sqrt((1.0 - mu_l) * (1.0 + mu_l));
            let v_dot_l = nv * mu_l + sin_v * sin_l * cos(phi);
            let n_dot_h = min((nv + mu_l) / sqrt(2.0 * (1.0 + v_dot_l)), 1.0);
            // D V n.l = D / (4 n.v (1 + Lambda(n.v) + Lambda(n.l))).
            block += d_charlie(n_dot_h, alpha) / (4.0 * nv * (1.0 + lambda_v + lambda_sheen(mu_l, alpha)));
        }
        sum += block;
    }
    return 2.0 * REFSHADE_PI * sum / f32(n);
}
