//! Transfer functions between display-encoded and linear colour, per channel.
//!
//! Twin: `shaders/color.wgsl`. Every function here works on display-referred signals and
//! clamps its input to `[0, 1]` first, as a render target does; NaN becomes 0. Without the
//! clamp, `c^2.2` of a large finite input would overflow `f32`.

use crate::real::Real;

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
