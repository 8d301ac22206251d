//! Transfer functions between display-encoded and linear colour, per channel.
//!
//! Twin: `shaders/color.wgsl`. Every function here works on display-referred signals and
//! clamps its input to `[0, 1]` first, as a render target does; NaN becomes 0. Without the
//! clamp, `c^2.2` of a large finite input would overflow `f32`.

use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::real::{Real, Vector3};

/// The exponent of display gamma, the common approximation of the sRGB curve.
pub const DISPLAY_GAMMA: f64 = 2.2;

choice! {
    /// The transfer function between a display-encoded signal and linear light.
    pub enum Transfer (past the last: Linear) {
        /// Display gamma 2.2, c^2.2 and c^(1/2.2).
        Gamma = "gamma",
        /// The exact sRGB curve of IEC 61966-2-1.
        Srgb = "srgb",
        /// None: the signal is linear already.
        Linear = "linear",
    }
}

catalogue! {
    module: Color;

    /// Gamma decode, c^2.2, the common approximation of the sRGB decode.
    #[entry(formula = "c^2.2",
            source = "display gamma 2.2", tolerance = Tolerance::ulp(16.0), gpu_tolerance = Tolerance::ulp(48.0))]
    #[inline]
    pub fn gamma_to_linear<T: Real>(#[Display] c: T) -> T {
        c.saturate().powf_lit(DISPLAY_GAMMA)
    }

    /// Gamma encode, c^(1/2.2), the inverse of [`gamma_to_linear`].
    #[entry(formula = "c^(1/2.2)",
            source = "display gamma 2.2", tolerance = Tolerance::ulp(4.0), gpu_tolerance = Tolerance::ulp(16.0))]
    #[inline]
    pub fn linear_to_gamma<T: Real>(#[Display] c: T) -> T {
        c.saturate().powf_lit(1.0 / DISPLAY_GAMMA)
    }

    /// The exact sRGB decode of IEC 61966-2-1: c / 12.92 up to 0.04045, else ((c + 0.055) / 1.055)^2.4.
    #[entry(formula = "c ≤ 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4",
            source = "IEC 61966-2-1", tolerance = Tolerance::ulp(8.0), gpu_tolerance = Tolerance::ulp(20.0))]
    #[inline]
    pub fn srgb_to_linear<T: Real>(#[Display] c: T) -> T {
        let c = c.saturate();
        if c <= T::lit(0.04045) {
            c / T::lit(12.92)
        } else {
            ((c + T::lit(0.055)) / T::lit(1.055)).powf(T::lit(2.4))
        }
    }

    /// The exact sRGB encode of IEC 61966-2-1: 12.92 c up to 0.0031308, else 1.055 c^(1/2.4) − 0.055.
    #[entry(formula = "c ≤ 0.0031308 ? 12.92 c : 1.055 c^(1/2.4) − 0.055",
            source = "IEC 61966-2-1", tolerance = Tolerance::ulp(12.0), gpu_tolerance = Tolerance::ulp(16.0))]
    #[inline]
    pub fn linear_to_srgb<T: Real>(#[Display] c: T) -> T {
        let c = c.saturate();
        if c <= T::lit(0.0031308) {
            c * T::lit(12.92)
        } else {
            T::lit(1.055) * c.powf(T::lit(1.0 / 2.4)) - T::lit(0.055)
        }
    }

    /// An authored (display-encoded) colour made linear with the transfer function `transfer`
    /// [`Transfer`]: [`gamma_to_linear`], [`srgb_to_linear`] or none. Each channel is
    /// clamped to `[0, 1]` first, linear included.
    #[entry(formula = "per channel: gamma_to_linear | srgb_to_linear | saturate, by transfer",
            source = "display gamma 2.2; IEC 61966-2-1 (sRGB)", tolerance = Tolerance::ulp(12.0), gpu_tolerance = Tolerance::ulp(48.0))]
    #[inline]
    pub fn decode_color<T: Real>(#[Display] c: T::Vec3, #[choice] transfer: Transfer) -> T::Vec3 {
        match transfer {
            Transfer::Gamma => c.map(gamma_to_linear),
            Transfer::Srgb => c.map(srgb_to_linear),
            Transfer::Linear => c.saturate(),
        }
    }

    /// A linear colour encoded for display with [`Transfer`]: [`linear_to_gamma`],
    /// [`linear_to_srgb`] (both clamp to `[0, 1]`), or linear, which only clamps to
    /// `[0, RADIANCE_CAP]` (NaN to 0) so that HDR output stays HDR.
    #[entry(formula = "per channel: linear_to_gamma | linear_to_srgb | clamp(c, 0, 1e18), by transfer",
            source = "display gamma 2.2; IEC 61966-2-1 (sRGB)", tolerance = Tolerance::ulp(12.0), gpu_tolerance = Tolerance::ulp(16.0))]
    #[inline]
    pub fn encode_color<T: Real>(#[Display] c: T::Vec3, #[choice] transfer: Transfer) -> T::Vec3 {
        match transfer {
            Transfer::Gamma => c.map(linear_to_gamma),
            Transfer::Srgb => c.map(linear_to_srgb),
            Transfer::Linear => c.map(|x| x.clamp_to(T::ZERO, T::lit(crate::ibl::RADIANCE_CAP))),
        }
    }
}
