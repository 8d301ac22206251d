//! The number models the evaluator computes in: what one `f32` operation of WGSL returns.
//!
//! A model supplies the operations WGSL's accuracy rules name one by one (the correctly
//! rounded `+ - *`, division, `sqrt`, `inverseSqrt`, the transcendentals, comparisons and
//! conversions). The builtins WGSL defines by a formula (`dot`, `length`, `normalize`,
//! `mix`, `smoothstep`, `clamp`, `reflect`, …) are not here: the evaluator writes them out
//! from these operations, as the specification inherits their accuracy from their formulas.

use core::fmt::Debug;

/// Why a model cannot give one answer (a comparison whose operands' possible values overlap,
/// in a model that carries more than one value).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Undecided(pub &'static str);

/// One `f32` of WGSL in a number model.
pub trait Float: Copy + Debug + PartialEq + 'static {
    /// The model's name in reports (`exact`).
    const NAME: &'static str;
    /// An `f32` input or literal.
    fn from_f32(x: f32) -> Self;
    /// The one `f32` this value stands for.
    fn to_f32(self) -> f32;
    /// `self + o`.
    fn add(self, o: Self) -> Self;
    /// `self - o`.
    fn sub(self, o: Self) -> Self;
    /// `self * o`.
    fn mul(self, o: Self) -> Self;
    /// `self / o`.
    fn div(self, o: Self) -> Self;
    /// `-self`.
    fn neg(self) -> Self;
    /// `fma(self, b, c)`.
    fn fma(self, b: Self, c: Self) -> Self;
    /// `self * self`, one value times itself (never negative, which an interval model can
    /// know and a product of two intervals cannot).
    fn square(self) -> Self {
        self.mul(self)
    }
    /// `mix(self, y, t)`: `self (1 - t) + y t`, WGSL's formula.
    fn mix(self, y: Self, t: Self) -> Self {
        self.mul(Self::from_f32(1.0).sub(t)).add(y.mul(t))
    }
    /// The sum of a dot product's terms (at least one), left to right.
    fn sum(terms: &[Self]) -> Self {
        terms[1..].iter().fold(terms[0], |s, x| s.add(*x))
    }
    /// The lowest and highest value this stands for (one value twice in a model of points).
    fn bounds(self) -> (f32, f32) {
        (self.to_f32(), self.to_f32())
    }
    /// A one-argument builtin that WGSL gives an accuracy of its own (`sqrt`, `exp2`, …).
    fn unary(self, f: Unary) -> Self;
    /// `pow(self, y)` or `atan2(self, y)`.
    fn binary(self, f: Binary, y: Self) -> Self;
    /// `min` / `max`.
    fn min(self, o: Self) -> Self;
    /// `max`.
    fn max(self, o: Self) -> Self;
    /// `self < o`.
    fn less(self, o: Self) -> Result<bool, Undecided>;
    /// `self == o`.
    fn equal(self, o: Self) -> Result<bool, Undecided>;
    /// Whether the value is NaN.
    fn is_nan(self) -> Result<bool, Undecided>;
    /// The value's bits (`bitcast<u32>`).
    fn bits(self) -> Result<u32, Undecided>;
    /// `f32(x)` of an integer.
    fn from_int(x: f64) -> Self;
    /// `i32(self)` / `u32(self)` before clamping: the value truncated towards zero, as f64.
    fn trunc_to_f64(self) -> Result<f64, Undecided>;
}

/// The one-argument builtins with accuracies of their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unary {
    /// `sqrt`.
    Sqrt,
    /// `inverseSqrt`.
    InverseSqrt,
    /// `exp`.
    Exp,
    /// `exp2`.
    Exp2,
    /// `log`.
    Log,
    /// `log2`.
    Log2,
    /// `sin`.
    Sin,
    /// `cos`.
    Cos,
    /// `tan`.
    Tan,
    /// `asin`.
    Asin,
    /// `acos`.
    Acos,
    /// `atan`.
    Atan,
    /// `sinh`.
    Sinh,
    /// `cosh`.
    Cosh,
    /// `tanh`.
    Tanh,
    /// `asinh`.
    Asinh,
    /// `acosh`.
    Acosh,
    /// `atanh`.
    Atanh,
    /// `floor`.
    Floor,
    /// `ceil`.
    Ceil,
    /// `round` (half to even).
    Round,
    /// `trunc`.
    Trunc,
    /// `abs`.
    Abs,
}

/// The two-argument builtins with accuracies of their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binary {
    /// `pow(x, y)`.
    Pow,
    /// `atan2(x, y)` (WGSL's argument order: `atan2(y, x)` of the plane, self first).
    Atan2,
}

/// The `exact` model: `f32` storage, `+ - * /`, `sqrt` and `fma` correctly rounded (IEEE
/// 754), every other builtin evaluated in `f64` and rounded once to `f32`: what a formula
/// gives on an ideal `f32` machine. Subnormals are kept, and nothing is fused that the
/// shader does not fuse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact(pub f32);

impl Float for Exact {
    const NAME: &'static str = "exact";
    fn from_f32(x: f32) -> Self {
        Exact(x)
    }
    fn to_f32(self) -> f32 {
        self.0
    }
    fn add(self, o: Self) -> Self {
        Exact(self.0 + o.0)
    }
    fn sub(self, o: Self) -> Self {
        Exact(self.0 - o.0)
    }
    fn mul(self, o: Self) -> Self {
        Exact(self.0 * o.0)
    }
    fn div(self, o: Self) -> Self {
        Exact(self.0 / o.0)
    }
    fn neg(self) -> Self {
        Exact(-self.0)
    }
    fn fma(self, b: Self, c: Self) -> Self {
        Exact(self.0.mul_add(b.0, c.0))
    }
    fn unary(self, f: Unary) -> Self {
        let x = f64::from(self.0);
        Exact(match f {
            // Correctly rounded in f32 itself (an f64 sqrt rounded again is too, but say so
            // by the operation WGSL names).
            Unary::Sqrt => self.0.sqrt(),
            Unary::Abs => self.0.abs(),
            Unary::Floor => self.0.floor(),
            Unary::Ceil => self.0.ceil(),
            Unary::Trunc => self.0.trunc(),
            Unary::Round => self.0.round_ties_even(),
            Unary::InverseSqrt => (1.0 / x.sqrt()) as f32,
            Unary::Exp => x.exp() as f32,
            Unary::Exp2 => x.exp2() as f32,
            Unary::Log => x.ln() as f32,
            Unary::Log2 => x.log2() as f32,
            Unary::Sin => x.sin() as f32,
            Unary::Cos => x.cos() as f32,
            Unary::Tan => x.tan() as f32,
            Unary::Asin => x.asin() as f32,
            Unary::Acos => x.acos() as f32,
            Unary::Atan => x.atan() as f32,
            Unary::Sinh => x.sinh() as f32,
            Unary::Cosh => x.cosh() as f32,
            Unary::Tanh => x.tanh() as f32,
            Unary::Asinh => x.asinh() as f32,
            Unary::Acosh => x.acosh() as f32,
            Unary::Atanh => x.atanh() as f32,
        })
    }
    fn binary(self, f: Binary, y: Self) -> Self {
        let (a, b) = (f64::from(self.0), f64::from(y.0));
        Exact(match f {
            Binary::Pow => a.powf(b) as f32,
            Binary::Atan2 => a.atan2(b) as f32,
        })
    }
    fn min(self, o: Self) -> Self {
        Exact(self.0.min(o.0))
    }
    fn max(self, o: Self) -> Self {
        Exact(self.0.max(o.0))
    }
    fn less(self, o: Self) -> Result<bool, Undecided> {
        Ok(self.0 < o.0)
    }
    fn equal(self, o: Self) -> Result<bool, Undecided> {
        Ok(self.0 == o.0)
    }
    fn is_nan(self) -> Result<bool, Undecided> {
        Ok(self.0.is_nan())
    }
    fn bits(self) -> Result<u32, Undecided> {
        Ok(self.0.to_bits())
    }
    fn from_int(x: f64) -> Self {
        Exact(x as f32)
    }
    fn trunc_to_f64(self) -> Result<f64, Undecided> {
        Ok(f64::from(self.0.trunc()))
    }
}
