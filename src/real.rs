//! The number types every refshade function is generic over.
//!
//! Each shading function is written once, generic over [`Real`], and so has an `f32`
//! evaluation (what a GPU computes) and an `f64` evaluation (the reference that both are
//! measured against). The vector types are glam's: [`glam::Vec3`] for `f32`,
//! [`glam::DVec3`] for `f64`.

use core::fmt::{Debug, Display};
use core::ops::{Add, Div, Mul, Neg, Sub};
use core::str::FromStr;

/// A floating-point scalar: `f32` or `f64`.
///
/// Only the operations that a WGSL twin can also perform are offered, so that the generic
/// Rust code and the shader compute the same expression.
pub trait Real:
    Copy
    + Debug
    + Display
    + Default
    + PartialOrd
    + FromStr
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Components<Self>
    + Send
    + Sync
    + 'static
{
    /// The two-component vector of this precision (glam's `Vec2` or `DVec2`).
    type Vec2: Vector2<Self>;
    /// The three-component vector of this precision (glam's `Vec3` or `DVec3`).
    type Vec3: Vector3<Self>;

    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// π, correctly rounded.
    const PI: Self;
    /// 1/π, correctly rounded.
    const FRAC_1_PI: Self;

    /// A literal constant, rounded once to this precision.
    fn lit(x: f64) -> Self;
    /// `x` rounded to this precision (as WGSL's `f32(u32)` conversion does).
    fn from_u32(x: u32) -> Self;
    /// The value widened (or kept) as `f64`; exact.
    fn to_f64(self) -> f64;

    /// The correctly rounded square root; NaN for negative input.
    fn sqrt(self) -> Self;
    /// `self` raised to `e`; NaN for a negative base with a non-integer exponent.
    fn powf(self, e: Self) -> Self;

    /// `self` raised to the literal exponent `e`, as if `e` were exact: x^e = x^hi · x^lo,
    /// hi being `e` rounded to this precision and lo what the rounding lost. Rounding 1/2.2 to
    /// `f32` alone moves x^(1/2.2) by 19 ULP at x = 1e-37 (the error grows with |ln x|); the
    /// second power, within an ULP of 1, makes that up. In `f64`, lo is 0 and x^0 = 1: the
    /// result is x^hi, bit for bit.
    /// At 0 the second power is taken of the smallest normal `f32` instead (lo may be
    /// negative, and 0^lo infinite), which keeps 0^e = 0. The product costs up to about an
    /// ULP where x is near 1, so it pays only where ln x can be large.
    #[inline]
    fn powf_lit(self, e: f64) -> Self {
        let hi = Self::lit(e);
        let lo = Self::lit(e - hi.to_f64());
        let tail = self.max(Self::lit(f32::MIN_POSITIVE as f64)).powf(lo);
        self.powf(hi) * tail
    }
    /// The base-2 logarithm; −∞ at 0, NaN for negative input.
    fn log2(self) -> Self;
    /// e raised to `self`.
    fn exp(self) -> Self;
    /// Sine of an angle in radians.
    fn sin(self) -> Self;
    /// Cosine of an angle in radians.
    fn cos(self) -> Self;
    /// The largest integer not above `self`.
    fn floor(self) -> Self;
    /// The smaller of two values; a NaN operand yields the other one (IEEE minNum).
    fn min(self, other: Self) -> Self;
    /// The larger of two values; a NaN operand yields the other one (IEEE maxNum).
    fn max(self, other: Self) -> Self;
    /// True for NaN.
    fn is_nan(self) -> bool;
    /// True for neither NaN nor ±∞.
    fn is_finite(self) -> bool;

    /// `self` limited to `[lo, hi]`; NaN becomes `lo`. Requires `lo <= hi`.
    #[inline]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }

    /// `self` limited to `[0, 1]` (WGSL's `saturate`); NaN becomes 0.
    #[inline]
    fn saturate(self) -> Self {
        self.clamp_to(Self::ZERO, Self::ONE)
    }
}

/// A two-component vector of a [`Real`].
pub trait Vector2<T: Real>:
    Copy + Debug + PartialEq + Components<T> + Send + Sync + 'static
{
    /// The vector `(x, y)`.
    fn new(x: T, y: T) -> Self;
    /// The first component.
    fn x(self) -> T;
    /// The second component.
    fn y(self) -> T;
}

/// A three-component vector of a [`Real`], with the arithmetic that WGSL's `vec3<f32>` has.
pub trait Vector3<T: Real>:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<T, Output = Self>
    + Div<Output = Self>
    + Div<T, Output = Self>
    + Components<T>
    + Send
    + Sync
    + 'static
{
    /// The vector `(x, y, z)`.
    fn new(x: T, y: T, z: T) -> Self;
    /// The first component.
    fn x(self) -> T;
    /// The second component.
    fn y(self) -> T;
    /// The third component.
    fn z(self) -> T;

    /// `(v, v, v)`.
    #[inline]
    fn splat(v: T) -> Self {
        Self::new(v, v, v)
    }
    /// `f` applied to each component.
    #[inline]
    fn map(self, f: impl Fn(T) -> T) -> Self {
        Self::new(f(self.x()), f(self.y()), f(self.z()))
    }
    /// The dot product, summed in the order x, y, z.
    #[inline]
    fn dot(self, other: Self) -> T {
        self.x() * other.x() + self.y() * other.y() + self.z() * other.z()
    }
    /// Each component limited to `[0, 1]`; NaN becomes 0.
    #[inline]
    fn saturate(self) -> Self {
        self.map(T::saturate)
    }
    /// The cross product, as WGSL's `cross`.
    #[inline]
    fn cross(self, other: Self) -> Self {
        Self::new(
            self.y() * other.z() - self.z() * other.y(),
            self.z() * other.x() - self.x() * other.z(),
            self.x() * other.y() - self.y() * other.x(),
        )
    }
    /// `self` scaled to unit length, or `fallback` where its squared length is zero or not
    /// finite.
    #[inline]
    fn normalize_or(self, fallback: Self) -> Self {
        let len2 = self.dot(self);
        if len2 > T::ZERO && len2.is_finite() {
            self / len2.sqrt()
        } else {
            fallback
        }
    }
}

/// A value that flattens to at most three scalar components (a scalar, a `Vec2` or a `Vec3`).
///
/// The catalogue uses it to report any function's result as `[T; 3]`; unused trailing
/// components are zero.
pub trait Components<T> {
    /// How many of the three components are meaningful.
    const COUNT: usize;
    /// The components, padded with zeros.
    fn components(self) -> [T; 3];
}

macro_rules! impl_real {
    ($t:ident, $vec2:ident, $vec3:ident) => {
        impl Real for $t {
            type Vec2 = glam::$vec2;
            type Vec3 = glam::$vec3;
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const PI: Self = core::$t::consts::PI;
            const FRAC_1_PI: Self = core::$t::consts::FRAC_1_PI;
            #[inline]
            fn lit(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn from_u32(x: u32) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sqrt(self) -> Self {
                $t::sqrt(self)
            }
            #[inline]
            fn powf(self, e: Self) -> Self {
                $t::powf(self, e)
            }
            #[inline]
            fn log2(self) -> Self {
                $t::log2(self)
            }
            #[inline]
            fn exp(self) -> Self {
                $t::exp(self)
            }
            #[inline]
            fn sin(self) -> Self {
                $t::sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                $t::cos(self)
            }
            #[inline]
            fn floor(self) -> Self {
                $t::floor(self)
            }
            #[inline]
            fn min(self, other: Self) -> Self {
                $t::min(self, other)
            }
            #[inline]
            fn max(self, other: Self) -> Self {
                $t::max(self, other)
            }
            #[inline]
            fn is_nan(self) -> bool {
                $t::is_nan(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
        }

        impl Components<$t> for $t {
            const COUNT: usize = 1;
            #[inline]
            fn components(self) -> [$t; 3] {
                [self, 0.0, 0.0]
            }
        }

        impl Vector2<$t> for glam::$vec2 {
            #[inline]
            fn new(x: $t, y: $t) -> Self {
                glam::$vec2::new(x, y)
            }
            #[inline]
            fn x(self) -> $t {
                self.x
            }
            #[inline]
            fn y(self) -> $t {
                self.y
            }
        }

        impl Components<$t> for glam::$vec2 {
            const COUNT: usize = 2;
            #[inline]
            fn components(self) -> [$t; 3] {
                [self.x, self.y, 0.0]
            }
        }

        impl Vector3<$t> for glam::$vec3 {
            #[inline]
            fn new(x: $t, y: $t, z: $t) -> Self {
                glam::$vec3::new(x, y, z)
            }
            #[inline]
            fn x(self) -> $t {
                self.x
            }
            #[inline]
            fn y(self) -> $t {
                self.y
            }
            #[inline]
            fn z(self) -> $t {
                self.z
            }
        }

        impl Components<$t> for glam::$vec3 {
            const COUNT: usize = 3;
            #[inline]
            fn components(self) -> [$t; 3] {
                self.to_array()
            }
        }
    };
}

impl_real!(f32, Vec2, Vec3);
impl_real!(f64, DVec2, DVec3);

/// Perceptual roughness r in `[0, 1]`, as artists author it (SPEC: `roughness`).
///
/// Kept apart from [`Alpha`] by type, because passing one where the other belongs is the
/// most common bug in the field. Convert with [`Roughness::alpha`].
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
#[repr(transparent)]
pub struct Roughness<T>(pub T);

/// The GGX width α = r² (SPEC: `alpha`), in `[0, 1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
#[repr(transparent)]
pub struct Alpha<T>(pub T);

impl<T: Real> Roughness<T> {
    /// α = r², the parameterisation of Burley 2012 and Karis 2013.
    #[inline]
    pub fn alpha(self) -> Alpha<T> {
        Alpha(self.0 * self.0)
    }
}
