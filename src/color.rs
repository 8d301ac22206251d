//! Transfer functions between display-encoded and linear colour, per channel.
//!
//! Twin: `shaders/color.wgsl`. Every function here works on display-referred signals and
//! clamps its input to `[0, 1]` first, as a render target does; NaN becomes 0. Without the
//! clamp, `c^2.2` of a large finite input would overflow `f32`.

use crate::real::{Real, Vector3};

/// The seed renderer's display gamma.
pub const DISPLAY_GAMMA: f64 = 2.2;

/// Gamma decode, c^2.2 (the seed renderer's approximation of sRGB).
#[inline]
pub fn gamma_to_linear<T: Real>(c: T) -> T {
    c.saturate().powf(T::lit(DISPLAY_GAMMA))
}

/// Gamma encode, c^(1/2.2), the inverse of [`gamma_to_linear`].
#[inline]
pub fn linear_to_gamma<T: Real>(c: T) -> T {
    c.saturate().powf(T::lit(1.0 / DISPLAY_GAMMA))
}

/// The exact sRGB decode of IEC 61966-2-1: c / 12.92 up to 0.04045, else ((c + 0.055) / 1.055)^2.4.
#[inline]
pub fn srgb_to_linear<T: Real>(c: T) -> T {
    let c = c.saturate();
    if c <= T::lit(0.04045) {
        c / T::lit(12.92)
    } else {
        ((c + T::lit(0.055)) / T::lit(1.055)).powf(T::lit(2.4))
    }
}

/// The exact sRGB encode of IEC 61966-2-1: 12.92 c up to 0.0031308, else 1.055 c^(1/2.4) − 0.055.
#[inline]
pub fn linear_to_srgb<T: Real>(c: T) -> T {
    let c = c.saturate();
    if c <= T::lit(0.0031308) {
        c * T::lit(12.92)
    } else {
        T::lit(1.055) * c.powf(T::lit(1.0 / 2.4)) - T::lit(0.055)
    }
}

/// The transfer functions of the `transfer` arguments, by code: 0 = the seed's gamma 2.2,
/// 1 = exact sRGB, 2 = linear (no transfer).
pub const TRANSFERS: &[&str] = &["gamma", "srgb", "linear"];

/// An authored (display-encoded) colour made linear with the transfer function `transfer`
/// of [`TRANSFERS`]: [`gamma_to_linear`], [`srgb_to_linear`] or none. Each channel is
/// clamped to `[0, 1]` first, linear included; codes past 2 are taken as linear.
#[inline]
pub fn decode_color<T: Real>(c: T::Vec3, transfer: u32) -> T::Vec3 {
    match transfer {
        0 => c.map(gamma_to_linear),
        1 => c.map(srgb_to_linear),
        _ => c.saturate(),
    }
}

/// A linear colour encoded for display with `transfer` of [`TRANSFERS`]: [`linear_to_gamma`],
/// [`linear_to_srgb`] (both clamp to `[0, 1]`), or linear, which only clamps to
/// `[0, RADIANCE_CAP]` (NaN to 0) so that HDR output stays HDR. Codes past 2 are taken as
/// linear.
#[inline]
pub fn encode_color<T: Real>(c: T::Vec3, transfer: u32) -> T::Vec3 {
    match transfer {
        0 => c.map(linear_to_gamma),
        1 => c.map(linear_to_srgb),
        _ => c.map(|x| x.clamp_to(T::ZERO, T::lit(crate::ibl::RADIANCE_CAP))),
    }
}
