//! Tone mapping operators: linear HDR radiance to display-referred `[0, 1]`.
//!
//! Twin: `shaders/tonemap.wgsl`. Every operator takes non-negative linear input; negative
//! input is clamped to 0 (NaN too), and input above [`HDR_CAP`] is clamped to it, which keeps
//! every square finite in `f32` and changes no result by more than `f64` rounding (each
//! operator is at its limit long before). Every operator returns values in `[0, 1]`.

use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::real::{Real, Vector3};

/// The largest input the operators distinguish: 1e18² is still a finite `f32`.
pub const HDR_CAP: f64 = 1e18;

/// Hable's filmic curve constants: shoulder strength, linear strength, linear angle,
/// toe strength, toe numerator, toe denominator.
const HABLE_A: f64 = 0.15;
const HABLE_B: f64 = 0.50;
const HABLE_C: f64 = 0.10;
const HABLE_D: f64 = 0.20;
const HABLE_E: f64 = 0.02;
const HABLE_F: f64 = 0.30;

/// Uncharted 2's exposure bias and linear white point.
pub const UNCHARTED2_EXPOSURE_BIAS: f64 = 2.0;
/// Uncharted 2's linear white point W: `uncharted2(W / 2) = 1`.
pub const UNCHARTED2_WHITE: f64 = 11.2;

#[inline]
fn hdr_input<T: Real>(x: T) -> T {
    x.clamp_to(T::ZERO, T::lit(HDR_CAP))
}

/// Khronos PBR Neutral's F90, the reflectance of IoR 1.5 [Khronos PBR Neutral specification].
pub const PBR_NEUTRAL_F90: f64 = 0.04;
/// Khronos PBR Neutral's start of compression, Ks = 0.8 − F90.
pub const PBR_NEUTRAL_START: f64 = 0.8 - PBR_NEUTRAL_F90;
/// Khronos PBR Neutral's desaturation speed Kd.
pub const PBR_NEUTRAL_DESATURATION: f64 = 0.15;

choice! {
    /// A tone mapper of [`tonemap`], in the order of the WGSL `tonemapper` codes.
    pub enum Tonemapper (past the last: Identity) {
        /// [`uncharted2`], Hable 2010.
        Uncharted2 = "uncharted2",
        /// [`aces_narkowicz`], Narkowicz 2015.
        AcesNarkowicz = "aces-narkowicz",
        /// [`aces_hill`], Hill 2016.
        AcesHill = "aces-hill",
        /// [`reinhard`], Reinhard et al. 2002.
        Reinhard = "reinhard",
        /// [`khr_pbr_neutral`], Khronos PBR Neutral 2024.
        KhrPbrNeutral = "khr-pbr-neutral",
        /// [`agx`], Sobotka's AgX in Wrensch's fit.
        Agx = "agx",
        /// [`agx_punchy`], AgX with its "punchy" look.
        AgxPunchy = "agx-punchy",
        /// None: linear radiance, clamped to `[0, HDR_CAP]`.
        Identity = "none",
    }
}

catalogue! {
    module: Tonemap;

    /// Hable's filmic curve (x (A x + C B) + D E) / (x (A x + B) + D F) − E/F.
    ///
    /// Evaluated over one common denominator, x (A (F − E) x + B (C F − E)) / (F (x (A x + B) + D F)),
    /// which is the same rational function without the cancellation of the − E/F near x = 0.
    /// Values lie in `[0, 0.934)`.
    #[entry(formula = "(x (A x + C B) + D E) / (x (A x + B) + D F) − E/F; A=0.15 B=0.50 C=0.10 D=0.20 E=0.02 F=0.30",
            source = "Hable 2010", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn hable<T: Real>(#[Radiance] x: T) -> T {
        let x = hdr_input(x);
        let (a, b, c, d, e, f) = (HABLE_A, HABLE_B, HABLE_C, HABLE_D, HABLE_E, HABLE_F);
        let num = x * (T::lit(a * (f - e)) * x + T::lit(b * (c * f - e)));
        let den = T::lit(f) * (x * (T::lit(a) * x + T::lit(b)) + T::lit(d * f));
        num / den
    }

    /// Uncharted 2 tone mapping, hable(2 x) / hable(11.2).
    ///
    /// Clamped above at 1: past the white point x = 5.6 the curve would exceed it.
    #[entry(formula = "min(hable(2 x) / hable(11.2), 1)",
            source = "Hable 2010 (exposure bias 2, white point 11.2)", tolerance = Tolerance::ulp(8.0))]
    #[inline]
    pub fn uncharted2<T: Real>(#[Radiance] x: T) -> T {
        let mapped = hable(T::lit(UNCHARTED2_EXPOSURE_BIAS) * hdr_input(x));
        (mapped / hable(T::lit(UNCHARTED2_WHITE))).min(T::ONE)
    }

    /// Narkowicz's fit of the ACES filmic curve, clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)
    ///. Uses no exposure pre-scale.
    #[entry(formula = "clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)",
            source = "Narkowicz 2015", tolerance = Tolerance::ulp(6.0))]
    #[inline]
    pub fn aces_narkowicz<T: Real>(#[Radiance] x: T) -> T {
        let x = hdr_input(x);
        let num = x * (T::lit(2.51) * x + T::lit(0.03));
        let den = x * (T::lit(2.43) * x + T::lit(0.59)) + T::lit(0.14);
        (num / den).saturate()
    }

    /// The roots of Hill's numerator v² + 0.0245786 v − 0.000090537, to 17 digits.
    pub(crate) const RRT_NUMERATOR_ROOTS: [f64; 2] =
        [0.003_253_025_903_480_47, -0.027_831_625_903_480_47];

    /// Hill's rational fit of the ACES RRT and sRGB ODT,
    /// (v (v + 0.0245786) − 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081).
    ///
    /// The numerator is evaluated in its factored form (v − r₁)(v − r₂), which has no
    /// cancellation near its positive root v ≈ 0.00325.
    #[inline]
    fn rrt_and_odt_fit<T: Real>(v: T) -> T {
        let [r1, r2] = RRT_NUMERATOR_ROOTS;
        let a = (v - T::lit(r1)) * (v - T::lit(r2));
        let b = v * (T::lit(0.983729) * v + T::lit(0.4329510)) + T::lit(0.238081);
        a / b
    }

    /// Rows of a 3×3 matrix applied as `(row0 · c, row1 · c, row2 · c)`.
    #[inline]
    fn mat3_rows<T: Real>(rows: [[f64; 3]; 3], c: T::Vec3) -> T::Vec3 {
        let row = |r: [f64; 3]| T::Vec3::new(T::lit(r[0]), T::lit(r[1]), T::lit(r[2])).dot(c);
        T::Vec3::new(row(rows[0]), row(rows[1]), row(rows[2]))
    }

    /// sRGB → XYZ → D65-to-D60 → AP1 → RRT saturation [Hill, BakingLab ACES.hlsl].
    const ACES_INPUT_ROWS: [[f64; 3]; 3] = [
        [0.59719, 0.35458, 0.04823],
        [0.07600, 0.90834, 0.01566],
        [0.02840, 0.13383, 0.83777],
    ];

    /// ODT saturation → XYZ → D60-to-D65 → sRGB [Hill, BakingLab ACES.hlsl].
    const ACES_OUTPUT_ROWS: [[f64; 3]; 3] = [
        [1.60475, -0.53108, -0.07367],
        [-0.10208, 1.10813, -0.00605],
        [-0.00327, -0.07276, 1.07602],
    ];

    /// Stephen Hill's fitted ACES RRT + ODT with its input and output matrices, no exposure
    /// boost, saturated to `[0, 1]` [Hill 2016, BakingLab].
    #[entry(formula = "saturate(M_out · RRTAndODTFit(M_in · rgb)), RRTAndODTFit(v) = (v (v + 0.0245786) − 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081)",
            source = "Hill 2016 (BakingLab ACES fit), no exposure boost", tolerance = Tolerance::new(16.0, 6e-7))]
    #[inline]
    pub fn aces_hill<T: Real>(#[Radiance] rgb: T::Vec3) -> T::Vec3 {
        let v = mat3_rows::<T>(ACES_INPUT_ROWS, rgb.map(hdr_input));
        mat3_rows::<T>(ACES_OUTPUT_ROWS, v.map(rrt_and_odt_fit)).saturate()
    }

    /// Reinhard's global operator x / (1 + x).
    #[entry(formula = "x / (1 + x)",
            source = "Reinhard et al. 2002", tolerance = Tolerance::ulp(2.0))]
    #[inline]
    pub fn reinhard<T: Real>(#[Radiance] x: T) -> T {
        let x = hdr_input(x);
        x / (T::ONE + x)
    }

    /// Extended Reinhard x (1 + x / w²) / (1 + x), which maps the white point w to 1.
    ///
    /// w is clamped to `[1/HDR_CAP, HDR_CAP]`, and x to `[0, w]`: beyond w the curve exceeds 1,
    /// where the operator returns 1.
    #[entry(formula = "min(x (1 + x / w²) / (1 + x), 1)",
            source = "Reinhard et al. 2002, eq. 4", tolerance = Tolerance::ulp(5.0))]
    #[inline]
    pub fn reinhard_extended<T: Real>(#[Radiance] x: T, #[WhitePoint] white: T) -> T {
        let w = white.clamp_to(T::lit(1.0 / HDR_CAP), T::lit(HDR_CAP));
        let x = x.clamp_to(T::ZERO, w);
        (x * (T::ONE + x / (w * w)) / (T::ONE + x)).min(T::ONE)
    }

    /// The Khronos PBR Neutral tone mapper, as its specification writes it: an offset f from
    /// the smallest channel, then above peak Ks the compressed peak p_n and a blend towards
    /// white by g = 1 / (Kd (p − p_n) + 1) [Khronos 2024].
    #[entry(formula = "Khronos PBR Neutral: offset f from min(rgb), compression above peak 0.76, desaturation 0.15",
            source = "Khronos PBR Neutral specification 2024", tolerance = Tolerance::new(6.0, 2e-7))]
    #[inline]
    pub fn khr_pbr_neutral<T: Real>(#[Radiance] rgb: T::Vec3) -> T::Vec3 {
        let c = rgb.map(hdr_input);
        let x = c.x().min(c.y()).min(c.z());
        let f90 = T::lit(PBR_NEUTRAL_F90);
        // c − f, with f = x − x² / (4 F90) in the toe written as (c − x) + x² / (4 F90): the
        // smallest channel then keeps its precision instead of cancelling against f.
        let c = if x <= T::lit(2.0) * f90 {
            (c - T::Vec3::splat(x)) + T::Vec3::splat(x * x / T::lit(4.0 * PBR_NEUTRAL_F90))
        } else {
            c - T::Vec3::splat(f90)
        };
        let peak = c.x().max(c.y()).max(c.z());
        let ks = T::lit(PBR_NEUTRAL_START);
        if peak <= ks {
            return c;
        }
        // With q = p − Ks and d = 1 − Ks: p_n = 1 − d² / (q + d), and p − p_n = q² / (q + d),
        // each computed from its own form so that neither cancels (p_n ≈ p near Ks, p_n ≈ 1 for
        // large p); 1 − g = t / (t + 1) with t = Kd (p − p_n).
        let q = peak - ks;
        let d = T::lit(1.0 - PBR_NEUTRAL_START);
        let new_peak = T::ONE - d * d / (q + d);
        let peak_drop = q * q / (q + d);
        let t = T::lit(PBR_NEUTRAL_DESATURATION) * peak_drop;
        let g = T::ONE / (t + T::ONE);
        c * (new_peak / peak * g) + T::Vec3::splat(new_peak * (t / (t + T::ONE)))
    }

    /// AgX's inset: linear sRGB drawn in towards white, so that a bright saturated colour
    /// passes through white as on film rather than clipping to a primary [Sobotka 2023, as
    /// fitted by Wrensch 2023].
    const AGX_INSET_ROWS: [[f64; 3]; 3] = [
        [0.842479062253094, 0.0784335999999992, 0.0792237451477643],
        [0.0423282422610123, 0.878468636469772, 0.0791661274605434],
        [0.0423756549057051, 0.0784336, 0.879142973793104],
    ];

    /// AgX's outset, the inverse of the inset [Wrensch 2023].
    const AGX_OUTSET_ROWS: [[f64; 3]; 3] = [
        [1.19687900512017, -0.0980208811401368, -0.0990297440797205],
        [-0.0528968517574562, 1.15190312990417, -0.0989611768448433],
        [-0.0529716355144438, -0.0980434501171241, 1.15107367264116],
    ];

    /// The exposures AgX's log encoding spans, log2 of 0.18 less 10 stops and plus 6.5 stops.
    pub const AGX_MIN_EV: f64 = -12.47393;
    /// The top of AgX's log encoding.
    pub const AGX_MAX_EV: f64 = 4.026069;

    /// Wrensch's sixth-degree fit of AgX's default contrast sigmoid,
    /// 15.5 t⁶ − 40.14 t⁵ + 31.96 t⁴ − 6.868 t³ + 0.4298 t² + 0.1191 t − 0.00232, re-expanded
    /// exactly in powers of u = t − 1/2, from u⁶ down to 1. In monomials of t the terms reach
    /// 95 times the result near t = 1 and their `f32` roundings with them (6e-6 after the
    /// outset); about t = 1/2 they sum to at most 3.4.
    const AGX_SIGMOID_ABOUT_HALF: [f64; 7] =
        [15.5, 6.36, -10.265, -4.548, 2.42405, 1.7404, 0.2914925];

    /// The display exponent that brings AgX's display-referred output back to linear light,
    /// so that the render target's transfer encodes it as every other tone mapper's.
    const AGX_DISPLAY_GAMMA: f64 = 2.2;

    /// AgX up to its sigmoid: inset, log2 encoding over `[AGX_MIN_EV, AGX_MAX_EV]` clamped to
    /// `[0, 1]`, and the contrast curve. The log's argument is floored at 1e-10 (−33 EV, far
    /// below the encoding's floor), where log2 of 0 would be −∞.
    #[inline]
    fn agx_sigmoid<T: Real>(rgb: T::Vec3) -> T::Vec3 {
        let v = mat3_rows::<T>(AGX_INSET_ROWS, rgb.map(hdr_input));
        let span = T::lit(AGX_MAX_EV - AGX_MIN_EV);
        v.map(|x| {
            let ev = x.max(T::lit(1e-10)).log2();
            let u = ((ev - T::lit(AGX_MIN_EV)) / span).saturate() - T::lit(0.5);
            let [first, rest @ ..] = AGX_SIGMOID_ABOUT_HALF;
            rest.iter().fold(T::lit(first), |acc, c| acc * u + T::lit(*c))
        })
    }

    /// AgX's way out: outset, then the display exponent 2.2 (of the non-negative part),
    /// saturated to `[0, 1]`.
    #[inline]
    fn agx_eotf<T: Real>(v: T::Vec3) -> T::Vec3 {
        mat3_rows::<T>(AGX_OUTSET_ROWS, v)
            .map(|x| x.max(T::ZERO).powf(T::lit(AGX_DISPLAY_GAMMA)).saturate())
    }

    /// Troy Sobotka's AgX picture formation in Benjamin Wrensch's real-time fit, as three.js
    /// and Bevy ship it: the inset, a log2 encoding of 16.5 stops around mid grey, a sigmoid,
    /// the outset, and the display exponent 2.2 back to linear. Its output lies in `[0, 1]`
    /// (white reaches 0.997), and rises along every grey ramp. Under exposure a channel can
    /// fall by up to 0.003 at the top: the outset lifts a bright colour's channel past 1,
    /// where it is clipped, and it settles to white's 0.997 as the others catch up (pure
    /// blue at 105 gives (0.935, 0.935, 1), at 254 (0.997, 0.997, 0.997)).
    ///
    /// The bound is absolute where the display exponent lifts the roundings of the log, the
    /// sigmoid and the outset, all of order 1e-7 on values of order 1: 7.6e-7 measured on
    /// the CPU and 9.3e-7 on lavapipe, over 10⁶ rows to 64.
    #[entry(formula = "saturate(max(M_out · s((log2(M_in · rgb) − ev_min) / (ev_max − ev_min)), 0)^2.2), s = Wrensch's sixth-degree sigmoid, ev ∈ [−12.47393, 4.026069]",
            source = "Sobotka 2023 (AgX); Wrensch 2023, Minimal AgX implementation", tolerance = Tolerance::new(16.0, 1.5e-6))]
    #[inline]
    pub fn agx<T: Real>(#[Radiance] rgb: T::Vec3) -> T::Vec3 {
        agx_eotf::<T>(agx_sigmoid::<T>(rgb))
    }

    /// Rec. 709 luma weights, which AgX's looks saturate around.
    const REC709_LUMA: [f64; 3] = [0.2126, 0.7152, 0.0722];

    /// AgX's "punchy" look between its sigmoid and outset: an ASC CDL power of 1.35 (slope 1,
    /// offset 0) on the non-negative part, then saturation 1.4 about the luma it had before
    /// the power [Wrensch 2023, after Blender's AgX looks]. The saturation's l + 1.4 (g − l)
    /// and the power near 0 add to [`agx`]'s error: 1.3e-6 absolute measured on the CPU,
    /// 1.7e-6 (34 ULP past it) on lavapipe.
    #[entry(formula = "agx with v → l + 1.4 (max(v, 0)^1.35 − l), l = (0.2126, 0.7152, 0.0722) · v, between sigmoid and outset",
            source = "Sobotka 2023 (AgX); Wrensch 2023, Minimal AgX implementation (punchy look)", tolerance = Tolerance::new(48.0, 2.5e-6))]
    #[inline]
    pub fn agx_punchy<T: Real>(#[Radiance] rgb: T::Vec3) -> T::Vec3 {
        let v = agx_sigmoid::<T>(rgb);
        let [r, g, b] = REC709_LUMA;
        let luma = v.dot(T::Vec3::new(T::lit(r), T::lit(g), T::lit(b)));
        let graded = v.map(|x| x.max(T::ZERO).powf(T::lit(1.35)));
        agx_eotf::<T>(T::Vec3::splat(luma) + (graded - T::Vec3::splat(luma)) * T::lit(1.4))
    }

    /// The [`Tonemapper`] applied to a linear colour, per channel for the scalar curves.
    /// [`Tonemapper::Identity`] only clamps to `[0, HDR_CAP]`, NaN to 0: the one operator
    /// here whose result may exceed 1, for HDR output and furnace tests. Its bound is the
    /// widest of its operators' ([`agx_punchy`]'s).
    #[entry(formula = "uncharted2 | aces_narkowicz (per channel) | aces_hill | reinhard (per channel) | khr_pbr_neutral | agx | agx_punchy | clamp(rgb, 0, 1e18), by tonemapper",
            source = "Hable 2010; Narkowicz 2015; Hill 2016; Reinhard et al. 2002; Khronos 2024; Sobotka 2023", tolerance = Tolerance::new(48.0, 2.5e-6))]
    #[inline]
    pub fn tonemap<T: Real>(#[Radiance] rgb: T::Vec3, #[choice] tonemapper: Tonemapper) -> T::Vec3 {
        match tonemapper {
            Tonemapper::Uncharted2 => rgb.map(uncharted2),
            Tonemapper::AcesNarkowicz => rgb.map(aces_narkowicz),
            Tonemapper::AcesHill => aces_hill::<T>(rgb),
            Tonemapper::Reinhard => rgb.map(reinhard),
            Tonemapper::KhrPbrNeutral => khr_pbr_neutral::<T>(rgb),
            Tonemapper::Agx => agx::<T>(rgb),
            Tonemapper::AgxPunchy => agx_punchy::<T>(rgb),
            Tonemapper::Identity => rgb.map(hdr_input),
        }
    }
}
