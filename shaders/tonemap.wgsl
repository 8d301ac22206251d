// refshade tonemap.wgsl: tone mapping operators. Twin of src/tonemap.rs.
// Input is linear radiance, clamped to [0, REFSHADE_HDR_CAP] (negative and NaN to 0);
// every operator returns values in [0, 1].

// The largest input the operators distinguish: its square is still a finite f32.
const REFSHADE_HDR_CAP: f32 = 1e18;

fn refshade_hdr_input(x: f32) -> f32 {
    return clamp(x, 0.0, REFSHADE_HDR_CAP);
}

// Hable's filmic curve, A=0.15 B=0.50 C=0.10 D=0.20 E=0.02 F=0.30
// (x (A x + C B) + D E) / (x (A x + B) + D F) − E/F; A=0.15 B=0.50 C=0.10 D=0.20 E=0.02 F=0.30  [Hable 2010]
// (x (A x + C B) + D E) / (x (A x + B) + D F) - E/F, over one common denominator,
// x (A (F - E) x + B (C F - E)) / (F (x (A x + B) + D F)), with no cancellation near 0.
fn hable(x: f32) -> f32 {
    let y = refshade_hdr_input(x);
    let num = y * ((0.15 * (0.30 - 0.02)) * y + 0.50 * (0.10 * 0.30 - 0.02));
    let den = 0.30 * (y * (0.15 * y + 0.50) + 0.20 * 0.30);
    return num / den;
}

// Uncharted 2: hable(2 x) / hable(11.2), at most 1 (exposure bias 2, white point 11.2)
// min(hable(2 x) / hable(11.2), 1)  [Hable 2010 (exposure bias 2, white point 11.2)]
fn uncharted2(x: f32) -> f32 {
    let mapped = hable(2.0 * refshade_hdr_input(x));
    return min(mapped / hable(11.2), 1.0);
}

// ACES filmic fit: clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)
// clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)  [Narkowicz 2015]
fn aces_narkowicz(x: f32) -> f32 {
    let y = refshade_hdr_input(x);
    let num = y * (2.51 * y + 0.03);
    let den = y * (2.43 * y + 0.59) + 0.14;
    return saturate(num / den);
}

// Hill's rational fit of the ACES RRT and sRGB ODT, per channel:
// (v (v + 0.0245786) - 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081), with the
// numerator factored as (v - r1)(v - r2) to avoid its cancellation near the root r1.
fn refshade_rrt_and_odt_fit(v: vec3<f32>) -> vec3<f32> {
    let a = (v - 0.00325302590348047) * (v + 0.02783162590348047);
    let b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return a / b;
}

// Fitted ACES RRT + ODT: saturate(M_out fit(M_in rgb)), no exposure boost.
// saturate(M_out · RRTAndODTFit(M_in · rgb)), RRTAndODTFit(v) = (v (v + 0.0245786) − 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081)  [Hill 2016 (BakingLab ACES fit), no exposure boost]
fn aces_hill(rgb: vec3<f32>) -> vec3<f32> {
    let c = clamp(rgb, vec3<f32>(0.0), vec3<f32>(REFSHADE_HDR_CAP));
    // sRGB -> XYZ -> D65-to-D60 -> AP1 -> RRT saturation, applied by rows.
    let v = vec3<f32>(
        dot(vec3<f32>(0.59719, 0.35458, 0.04823), c),
        dot(vec3<f32>(0.07600, 0.90834, 0.01566), c),
        dot(vec3<f32>(0.02840, 0.13383, 0.83777), c),
    );
    let w = refshade_rrt_and_odt_fit(v);
    // ODT saturation -> XYZ -> D60-to-D65 -> sRGB, applied by rows.
    let out = vec3<f32>(
        dot(vec3<f32>(1.60475, -0.53108, -0.07367), w),
        dot(vec3<f32>(-0.10208, 1.10813, -0.00605), w),
        dot(vec3<f32>(-0.00327, -0.07276, 1.07602), w),
    );
    return saturate(out);
}

// Reinhard: x / (1 + x)
// x / (1 + x)  [Reinhard et al. 2002]
fn reinhard(x: f32) -> f32 {
    let y = refshade_hdr_input(x);
    return y / (1.0 + y);
}

// Extended Reinhard: min(x (1 + x / w^2) / (1 + x), 1)
// min(x (1 + x / w²) / (1 + x), 1)  [Reinhard et al. 2002, eq. 4]
fn reinhard_extended(x: f32, white: f32) -> f32 {
    let w = clamp(white, 1.0 / REFSHADE_HDR_CAP, REFSHADE_HDR_CAP);
    let y = clamp(x, 0.0, w);
    return min(y * (1.0 + y / (w * w)) / (1.0 + y), 1.0);
}

// Khronos PBR Neutral parameters: F90 = 0.04, Ks = 0.8 - F90, Kd = 0.15.
const REFSHADE_PBR_NEUTRAL_F90: f32 = 0.04;
const REFSHADE_PBR_NEUTRAL_START: f32 = 0.8 - 0.04;
const REFSHADE_PBR_NEUTRAL_DESATURATION: f32 = 0.15;

// Khronos PBR Neutral, as its specification writes it.
// Khronos PBR Neutral: offset f from min(rgb), compression above peak 0.76, desaturation 0.15  [Khronos PBR Neutral specification 2024]
fn khr_pbr_neutral(rgb: vec3<f32>) -> vec3<f32> {
    let c = clamp(rgb, vec3<f32>(0.0), vec3<f32>(REFSHADE_HDR_CAP));
    let x = min(c.x, min(c.y, c.z));
    let f90 = REFSHADE_PBR_NEUTRAL_F90;
    // c - f, with the offset f = x - x^2 / (4 F90) in the toe written as
    // (c - x) + x^2 / (4 F90) so that the smallest channel keeps its precision; F90 above it.
    let toe = (c - vec3<f32>(x)) + vec3<f32>(x * x / (4.0 * REFSHADE_PBR_NEUTRAL_F90));
    let shifted = select(c - vec3<f32>(f90), toe, x <= 2.0 * f90);
    let peak = max(shifted.x, max(shifted.y, shifted.z));
    let ks = REFSHADE_PBR_NEUTRAL_START;
    if peak <= ks {
        return shifted;
    }
    // Compressed peak p_n = 1 - d^2 / (q + d) with q = p - Ks, d = 1 - Ks, and p - p_n from its
    // own form q^2 / (q + d), so that neither cancels. Blend towards white: g = 1 / (t + 1),
    // 1 - g = t / (t + 1), t = Kd (p - p_n).
    let q = peak - ks;
    let d = 1.0 - REFSHADE_PBR_NEUTRAL_START;
    let new_peak = 1.0 - d * d / (q + d);
    let peak_drop = q * q / (q + d);
    let t = REFSHADE_PBR_NEUTRAL_DESATURATION * peak_drop;
    let g = 1.0 / (t + 1.0);
    return shifted * (new_peak / peak * g) + vec3<f32>(new_peak * (t / (t + 1.0)));
}

// AgX up to its sigmoid: the inset (rows), a log2 encoding of [-12.47393, 4.026069] EV
// clamped to [0, 1], and Wrensch's sixth-degree contrast curve, re-expanded exactly in
// powers of u = t - 1/2 (its monomials in t cancel 95-fold near t = 1), by Horner's rule.
// The log's argument is floored at 1e-10, far below the encoding's floor.
fn refshade_agx_sigmoid(rgb: vec3<f32>) -> vec3<f32> {
    let c = clamp(rgb, vec3<f32>(0.0), vec3<f32>(REFSHADE_HDR_CAP));
    let v = vec3<f32>(
        dot(vec3<f32>(0.842479062253094, 0.0784335999999992, 0.0792237451477643), c),
        dot(vec3<f32>(0.0423282422610123, 0.878468636469772, 0.0791661274605434), c),
        dot(vec3<f32>(0.0423756549057051, 0.0784336, 0.879142973793104), c),
    );
    let ev = log2(max(v, vec3<f32>(1e-10)));
    let u = saturate((ev - (-12.47393)) / (4.026069 - (-12.47393))) - 0.5;
    var s = vec3<f32>(15.5);
    s = s * u + 6.36;
    s = s * u - 10.265;
    s = s * u - 4.548;
    s = s * u + 2.42405;
    s = s * u + 1.7404;
    return s * u + 0.2914925;
}

// AgX's way out: the outset (rows), then the display exponent 2.2 back to linear, saturated.
fn refshade_agx_eotf(v: vec3<f32>) -> vec3<f32> {
    let out = vec3<f32>(
        dot(vec3<f32>(1.19687900512017, -0.0980208811401368, -0.0990297440797205), v),
        dot(vec3<f32>(-0.0528968517574562, 1.15190312990417, -0.0989611768448433), v),
        dot(vec3<f32>(-0.0529716355144438, -0.0980434501171241, 1.15107367264116), v),
    );
    return saturate(pow(max(out, vec3<f32>(0.0)), vec3<f32>(2.2)));
}

// AgX picture formation (Sobotka), Wrensch's real-time fit, back to linear light.
// saturate(max(M_out · s((log2(M_in · rgb) − ev_min) / (ev_max − ev_min)), 0)^2.2), s = Wrensch's sixth-degree sigmoid, ev ∈ [−12.47393, 4.026069]  [Sobotka 2023 (AgX); Wrensch 2023, Minimal AgX implementation]
fn agx(rgb: vec3<f32>) -> vec3<f32> {
    return refshade_agx_eotf(refshade_agx_sigmoid(rgb));
}

// AgX with the punchy look: power 1.35, then saturation 1.4 about the luma before the power.
// agx with v → l + 1.4 (max(v, 0)^1.35 − l), l = (0.2126, 0.7152, 0.0722) · v, between sigmoid and outset  [Sobotka 2023 (AgX); Wrensch 2023, Minimal AgX implementation (punchy look)]
fn agx_punchy(rgb: vec3<f32>) -> vec3<f32> {
    let v = refshade_agx_sigmoid(rgb);
    let luma = dot(v, vec3<f32>(0.2126, 0.7152, 0.0722));
    let graded = pow(max(v, vec3<f32>(0.0)), vec3<f32>(1.35));
    return refshade_agx_eotf(vec3<f32>(luma) + (graded - vec3<f32>(luma)) * 1.4);
}

// One entry for every operator, by code: 0 uncharted2, 1 aces-narkowicz, 2 aces-hill,
// uncharted2 | aces_narkowicz (per channel) | aces_hill | reinhard (per channel) | khr_pbr_neutral | agx | agx_punchy | clamp(rgb, 0, 1e18), by tonemapper  [Hable 2010; Narkowicz 2015; Hill 2016; Reinhard et al. 2002; Khronos 2024; Sobotka 2023]
// 3 reinhard, 4 khr-pbr-neutral, 5 agx, 6 agx-punchy, otherwise none (clamp to, NaN to 0:
// HDR output).
fn tonemap(rgb: vec3<f32>, tonemapper: u32) -> vec3<f32> {
    switch tonemapper {
        case 0u: {
            return vec3<f32>(uncharted2(rgb.x), uncharted2(rgb.y), uncharted2(rgb.z));
        }
        case 1u: {
            return vec3<f32>(aces_narkowicz(rgb.x), aces_narkowicz(rgb.y), aces_narkowicz(rgb.z));
        }
        case 2u: {
            return aces_hill(rgb);
        }
        case 3u: {
            return vec3<f32>(reinhard(rgb.x), reinhard(rgb.y), reinhard(rgb.z));
        }
        case 4u: {
            return khr_pbr_neutral(rgb);
        }
        case 5u: {
            return agx(rgb);
        }
        case 6u: {
            return agx_punchy(rgb);
        }
        default: {
            return clamp(rgb, vec3<f32>(0.0), vec3<f32>(REFSHADE_HDR_CAP));
        }
    }
}
