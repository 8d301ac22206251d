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

    /// The [`Tonemapper`] applied to a linear colour, per channel for the scalar curves.
    /// [`Tonemapper::Identity`] only clamps to `[0, HDR_CAP]`, NaN to 0: the one operator
    /// here whose result may exceed 1, for HDR output and furnace tests.
    #[entry(formula = "uncharted2 | aces_narkowicz (per channel) | aces_hill | reinhard (per channel) | khr_pbr_neutral | clamp(rgb, 0, 1e18), by tonemapper",
            source = "Hable 2010; Narkowicz 2015; Hill 2016; Reinhard et al. 2002; Khronos 2024", tolerance = Tolerance::new(16.0, 6e-7))]
    #[inline]
    pub fn tonemap<T: Real>(#[Radiance] rgb: T::Vec3, #[choice] tonemapper: Tonemapper) -> T::Vec3 {
        match tonemapper {
            Tonemapper::Uncharted2 => rgb.map(uncharted2),
            Tonemapper::AcesNarkowicz => rgb.map(aces_narkowicz),
            Tonemapper::AcesHill => aces_hill::<T>(rgb),
            Tonemapper::Reinhard => rgb.map(reinhard),
            Tonemapper::KhrPbrNeutral => khr_pbr_neutral::<T>(rgb),
            Tonemapper::Identity => rgb.map(hdr_input),
        }
    }
}
