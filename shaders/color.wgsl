// refshade color.wgsl: display transfer functions, per channel. Twin of src/color.rs.
// Inputs are display-referred and clamped to [0, 1] first, as a render target does.

// Gamma decode, c^2.2 (the seed renderer's display gamma)
fn gamma_to_linear(c: f32) -> f32 {
    return pow(saturate(c), 2.2);
}

// Gamma encode, c^(1/2.2)
fn linear_to_gamma(c: f32) -> f32 {
    return pow(saturate(c), 1.0 / 2.2);
}

// Exact sRGB decode [IEC 61966-2-1]: c / 12.92 up to 0.04045, else ((c + 0.055) / 1.055)^2.4
fn srgb_to_linear(c: f32) -> f32 {
    let x = saturate(c);
    if x <= 0.04045 {
        return x / 12.92;
    }
    return pow((x + 0.055) / 1.055, 2.4);
}

// Exact sRGB encode [IEC 61966-2-1]: 12.92 c up to 0.0031308, else 1.055 c^(1/2.4) - 0.055
fn linear_to_srgb(c: f32) -> f32 {
    let x = saturate(c);
    if x <= 0.0031308 {
        return x * 12.92;
    }
    return 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}
