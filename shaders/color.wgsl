// refshade color.wgsl: display transfer functions, per channel. Twin of src/color.rs.
// Inputs are display-referred and clamped to [0, 1] first, as a render target does.

// Gamma decode, c^2.2 (display gamma 2.2)
// c^2.2  [display gamma 2.2]
fn gamma_to_linear(c: f32) -> f32 {
    return pow(saturate(c), 2.2);
}

// Gamma encode, c^(1/2.2)
// c^(1/2.2)  [display gamma 2.2]
fn linear_to_gamma(c: f32) -> f32 {
    return pow(saturate(c), 1.0 / 2.2);
}

// Exact sRGB decode: c / 12.92 up to 0.04045, else ((c + 0.055) / 1.055)^2.4
// c ≤ 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4  [IEC 61966-2-1]
fn srgb_to_linear(c: f32) -> f32 {
    let x = saturate(c);
    if x <= 0.04045 {
        return x / 12.92;
    }
    return pow((x + 0.055) / 1.055, 2.4);
}

// Exact sRGB encode: 12.92 c up to 0.0031308, else 1.055 c^(1/2.4) - 0.055
// c ≤ 0.0031308 ? 12.92 c : 1.055 c^(1/2.4) − 0.055  [IEC 61966-2-1]
fn linear_to_srgb(c: f32) -> f32 {
    let x = saturate(c);
    if x <= 0.0031308 {
        return x * 12.92;
    }
    return 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

// Authored colour to linear: transfer 0 = gamma 2.2, 1 = exact sRGB, otherwise linear
// per channel: gamma_to_linear | srgb_to_linear | saturate, by transfer  [display gamma 2.2; IEC 61966-2-1 (sRGB)]
// (clamped to like the others).
fn decode_color(c: vec3<f32>, transfer: u32) -> vec3<f32> {
    switch transfer {
        case 0u: {
            return vec3<f32>(gamma_to_linear(c.x), gamma_to_linear(c.y), gamma_to_linear(c.z));
        }
        case 1u: {
            return vec3<f32>(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z));
        }
        default: {
            return saturate(c);
        }
    }
}

// Linear colour to display: transfer 0 = gamma 2.2, 1 = exact sRGB, otherwise linear, which
// per channel: linear_to_gamma | linear_to_srgb | clamp(c, 0, 1e18), by transfer  [display gamma 2.2; IEC 61966-2-1 (sRGB)]
// keeps HDR values (clamped to, NaN to 0).
fn encode_color(c: vec3<f32>, transfer: u32) -> vec3<f32> {
    switch transfer {
        case 0u: {
            return vec3<f32>(linear_to_gamma(c.x), linear_to_gamma(c.y), linear_to_gamma(c.z));
        }
        case 1u: {
            return vec3<f32>(linear_to_srgb(c.x), linear_to_srgb(c.y), linear_to_srgb(c.z));
        }
        default: {
            return clamp(c, vec3<f32>(0.0), vec3<f32>(1e18));
        }
    }
}
