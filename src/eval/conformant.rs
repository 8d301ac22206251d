//! The `conformant` model: each `f32` is the interval of every value a conformant WGSL
//! implementation may hold there, each operation widened by its accuracy rule of the WGSL
//! specification (§ "Floating Point Accuracy"), the rules the WebGPU conformance suite
//! builds its acceptance intervals from (`floating_point.ts`):
//!
//! - `+ - *`, `min`, `max`, `abs`, `floor` and the other roundings: correctly rounded,
//!   either `f32` neighbour of the exact result;
//! - `x / y`: 2.5 ULP where |y| is in [2^-126, 2^126], anything elsewhere;
//! - `inverseSqrt`: 2 ULP for x > 0; `sqrt` inherited from `1.0 / inverseSqrt(x)` (so a
//!   `sqrt` of 0 is, by the rule, anything);
//! - `exp`, `exp2`: 3 + 2|x| ULP; `log`, `log2`: 3 ULP outside [0.5, 2], 2^-21 absolute
//!   inside, x > 0; `pow` inherited from `exp2(y * log2(x))`;
//! - `sin`, `cos`: 2^-11 absolute on [-π, π], anything outside; `tan`, the hyperbolic
//!   functions and their inverses inherited from their formulas; `atan`, `atan2`: 4096 ULP;
//!   `asin`, `acos`: the wider of 6.77e-5 absolute and their `atan2` formulas;
//! - `fma` inherited from `x * y + z`, and `mix` from either of its two formulas;
//! - a subnormal operand or result may be flushed to zero (both are kept), a product and a
//!   sum may be fused (the unfused interval contains the fused result), and a result that
//!   overflows, or an operation outside its domain, may be anything.
//!
//! An interval that is "anything" carries the operation that made it so; every other
//! interval carries the operation whose allowance was the widest on the way to it (in ULPs
//! of its own result), so that a verdict can say which rule decides it.

use super::number::{Binary, Float, Unary, Undecided};
use super::paths::decide;
use crate::measure::ulp_f32;

/// An interval of `f32` values in the `conformant` model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conformant {
    lo: f32,
    hi: f32,
    blame: Option<Blame>,
}

/// The operation whose allowance widened an interval most, and by how many ULPs of its own
/// result (infinite where it made the interval anything).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blame {
    /// The operation and, for anything, why (`"x / y with |y| outside [2^-126, 2^126]"`).
    pub op: &'static str,
    /// Its allowance in ULPs of its result.
    pub ulps: f32,
}

const MIN_NORMAL: f64 = f32::MIN_POSITIVE as f64;

/// The largest `f32` at or below `x`.
fn down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest `f32` at or above `x`.
fn up(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        f.next_up()
    } else {
        f
    }
}

/// `a + b` exactly, as the `f64` sum and its rounding error (Knuth's two-sum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// The largest `f32` at or below the real `s + e`.
fn down_exact(s: f64, e: f64) -> f32 {
    let f = down(s);
    if f64::from(f) == s && e < 0.0 {
        f.next_down()
    } else {
        f
    }
}

/// The smallest `f32` at or above the real `s + e`.
fn up_exact(s: f64, e: f64) -> f32 {
    let f = up(s);
    if f64::from(f) == s && e > 0.0 {
        f.next_up()
    } else {
        f
    }
}

/// The worse of two blames.
fn worse(a: Option<Blame>, b: Option<Blame>) -> Option<Blame> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.ulps > x.ulps { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

/// How far `t - allowance` can reach below a real result in `[lo, hi]`: the allowance in
/// ULPs grows at each power of two, so a result just above one can reach below one just
/// below it; both are tried.
fn reach_down(lo: f64, hi: f64, ulps: f64) -> f64 {
    let below = |t: f64| t - ulps * ulp_f32(t);
    let mut r = below(lo);
    if lo > 0.0 {
        let p = 2f64.powi(lo.log2().ceil() as i32);
        if p <= hi {
            r = r.min(below(p));
        }
    }
    r
}

fn reach_up(lo: f64, hi: f64, ulps: f64) -> f64 {
    -reach_down(-hi, -lo, ulps)
}

impl Conformant {
    /// The interval `[lo, hi]` (what an argument of `f32`s may be given as).
    pub fn new(lo: f32, hi: f32) -> Conformant {
        Conformant {
            lo: lo.min(hi),
            hi: hi.max(lo),
            blame: None,
        }
    }

    /// Anything, because of `why`.
    fn any(why: &'static str) -> Conformant {
        Conformant {
            lo: f32::NEG_INFINITY,
            hi: f32::INFINITY,
            blame: Some(Blame {
                op: why,
                ulps: f32::INFINITY,
            }),
        }
    }

    /// Whether any value may be held here (an overflow, or an operation out of its domain).
    pub fn is_any(&self) -> bool {
        !(self.lo.is_finite() && self.hi.is_finite())
    }

    /// What widened the interval most.
    pub fn blame(&self) -> Option<Blame> {
        self.blame
    }

    /// The smallest interval holding both.
    pub fn hull(self, o: Conformant) -> Conformant {
        Conformant {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
            blame: worse(self.blame, o.blame),
        }
    }

    /// The interval with 0 added where it holds a subnormal, which may be flushed.
    fn flushed(self) -> Conformant {
        let m = f32::MIN_POSITIVE;
        let subnormal = self.lo < m && self.hi > -m && !(self.lo == 0.0 && self.hi == 0.0);
        if subnormal && !self.is_any() {
            Conformant {
                lo: self.lo.min(0.0),
                hi: self.hi.max(0.0),
                ..self
            }
        } else {
            self
        }
    }

    /// `[lo, hi]` as the result of an operation, anything where it overflowed, flushed.
    fn result(lo: f32, hi: f32, blame: Option<Blame>) -> Conformant {
        if !(lo.is_finite() && hi.is_finite()) {
            return Conformant::any("a result past the largest f32");
        }
        Conformant { lo, hi, blame }.flushed()
    }

    /// The result of an operation whose real result over the operands lies in `[lo, hi]`
    /// (an `f64` evaluation, good to a few of its ULPs), within `ulps` ULPs or `abs`
    /// absolute of it, as the operation `op`.
    fn accept(
        lo: f64,
        hi: f64,
        ulps: f64,
        abs: f64,
        op: &'static str,
        from: Option<Blame>,
    ) -> Conformant {
        if !(lo.is_finite() && hi.is_finite()) {
            return Conformant::any("a result past the largest f32");
        }
        let slack = |x: f64| x.abs() * 4.0 * f64::EPSILON + f64::MIN_POSITIVE;
        let (lo, hi) = (lo - slack(lo), hi + slack(hi));
        let (l, h) = if ulps > 0.0 {
            (reach_down(lo, hi, ulps), reach_up(lo, hi, ulps))
        } else {
            (lo - abs, hi + abs)
        };
        let mid = 0.5 * (lo + hi);
        let own = if ulps > 0.0 { ulps } else { abs / ulp_f32(mid) };
        let blame = worse(
            from,
            Some(Blame {
                op,
                ulps: own as f32,
            }),
        );
        Conformant::result(down(l), up(h), blame)
    }

    fn from_point(x: f32) -> Conformant {
        if x.is_finite() {
            Conformant::new(x, x).flushed()
        } else {
            Conformant::any("a non-finite input")
        }
    }

    fn lit(x: f32) -> Conformant {
        Conformant::new(x, x)
    }

    fn lo64(&self) -> f64 {
        f64::from(self.lo)
    }

    fn hi64(&self) -> f64 {
        f64::from(self.hi)
    }

    /// A monotone non-decreasing `f` of an interval, within `ulps` or `abs`.
    fn increasing(
        self,
        f: impl Fn(f64) -> f64,
        ulps: f64,
        abs: f64,
        op: &'static str,
    ) -> Conformant {
        Conformant::accept(f(self.lo64()), f(self.hi64()), ulps, abs, op, self.blame)
    }

    /// `f` applied to both bounds exactly (a rounding to an integer, which is exact in `f32`).
    fn exact_map(self, f: impl Fn(f32) -> f32) -> Conformant {
        Conformant::result(f(self.lo), f(self.hi), self.blame)
    }

    fn log_like(self, f: impl Fn(f64) -> f64, op: &'static str) -> Conformant {
        if self.lo <= 0.0 {
            return Conformant::any(match op {
                "log" => "log of x <= 0 (its domain is x > 0)",
                _ => "log2 of x <= 0 (its domain is x > 0)",
            });
        }
        // 2^-21 absolute where x is in [0.5, 2], 3 ULP elsewhere: the bound is the wider of
        // the two rules over the parts of the interval they cover.
        let (lo, hi) = (self.lo64(), self.hi64());
        let mut out: Option<Conformant> = None;
        let mut part = |a: f64, b: f64, inside: bool| {
            if a <= b {
                let (ulps, abs) = if inside {
                    (0.0, 2f64.powi(-21))
                } else {
                    (3.0, 0.0)
                };
                let c = Conformant::accept(f(a), f(b), ulps, abs, op, self.blame);
                out = Some(out.map_or(c, |o| o.hull(c)));
            }
        };
        part(lo, hi.min(0.5f64.next_down()), false);
        part(lo.max(0.5), hi.min(2.0), true);
        part(lo.max(2f64.next_up()), hi, false);
        out.expect("a part of a non-empty interval")
    }

    /// `sin` or `cos` over the interval: its extremes are at the ends or at the turning
    /// points inside.
    fn trig(self, f: impl Fn(f64) -> f64, turns: &[f64], op: &'static str) -> Conformant {
        let pi = f64::from(core::f32::consts::PI);
        if self.lo64() < -pi || self.hi64() > pi {
            return Conformant::any(match op {
                "sin" => "sin outside [-π, π] (its accuracy is stated there only)",
                _ => "cos outside [-π, π] (its accuracy is stated there only)",
            });
        }
        let (lo, hi) = (self.lo64(), self.hi64());
        let mut values = vec![f(lo), f(hi)];
        values.extend(
            turns
                .iter()
                .filter(|t| lo <= **t && **t <= hi)
                .map(|t| f(*t)),
        );
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Conformant::accept(min, max, 0.0, 2f64.powi(-11), op, self.blame)
    }

    fn exp_like(self, f: impl Fn(f64) -> f64, op: &'static str) -> Conformant {
        let ulps = 3.0 + 2.0 * self.lo64().abs().max(self.hi64().abs());
        self.increasing(f, ulps, 0.0, op)
    }

    /// `asin` or `acos`: the wider of 6.77e-5 absolute and the `atan2` formula.
    fn arc(
        self,
        f: impl Fn(f64) -> f64,
        formula: Conformant,
        decreasing: bool,
        op: &'static str,
    ) -> Conformant {
        if self.lo < -1.0 || self.hi > 1.0 {
            return Conformant::any("asin or acos outside [-1, 1]");
        }
        let (a, b) = (f(self.lo64()), f(self.hi64()));
        let (a, b) = if decreasing { (b, a) } else { (a, b) };
        Conformant::accept(a, b, 0.0, 6.77e-5, op, self.blame).hull(formula)
    }

    fn one() -> Conformant {
        Conformant::lit(1.0)
    }

    fn half() -> Conformant {
        Conformant::lit(0.5)
    }
}

impl Float for Conformant {
    const NAME: &'static str = "conformant";

    fn from_f32(x: f32) -> Self {
        Conformant::from_point(x)
    }

    /// The interval's middle (its one value where it is a point).
    fn to_f32(self) -> f32 {
        if self.lo == self.hi {
            self.lo
        } else {
            (0.5 * (self.lo64() + self.hi64())) as f32
        }
    }

    fn bounds(self) -> (f32, f32) {
        (self.lo, self.hi)
    }

    fn add(self, o: Self) -> Self {
        if self.is_any() || o.is_any() {
            return worse_any(self, o);
        }
        let (a, b) = (self.flushed(), o.flushed());
        let (s, e) = two_sum(a.lo64(), b.lo64());
        let (t, g) = two_sum(a.hi64(), b.hi64());
        Conformant::result(down_exact(s, e), up_exact(t, g), worse(a.blame, b.blame))
    }

    fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }

    fn mul(self, o: Self) -> Self {
        if self.is_any() || o.is_any() {
            return worse_any(self, o);
        }
        let (a, b) = (self.flushed(), o.flushed());
        // Products of two f32s are exact in f64.
        let corners = [
            a.lo64() * b.lo64(),
            a.lo64() * b.hi64(),
            a.hi64() * b.lo64(),
            a.hi64() * b.hi64(),
        ];
        let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Conformant::result(down(lo), up(hi), worse(a.blame, b.blame))
    }

    fn square(self) -> Self {
        let x = self.flushed();
        if x.is_any() || x.lo >= 0.0 || x.hi <= 0.0 {
            return x.mul(x);
        }
        let m = f64::from(x.lo.abs().max(x.hi.abs()));
        Conformant::result(0.0, up(m * m), x.blame)
    }

    fn div(self, o: Self) -> Self {
        if self.is_any() || o.is_any() {
            return worse_any(self, o);
        }
        let (a, b) = (self.flushed(), o.flushed());
        let (big, small) = (2f64.powi(126), MIN_NORMAL);
        let in_range = |y: f64| small <= y.abs() && y.abs() <= big;
        if !(in_range(b.lo64()) && in_range(b.hi64()) && (b.lo > 0.0) == (b.hi > 0.0)) {
            return Conformant::any("x / y with |y| outside [2^-126, 2^126]");
        }
        let corners = [
            a.lo64() / b.lo64(),
            a.lo64() / b.hi64(),
            a.hi64() / b.lo64(),
            a.hi64() / b.hi64(),
        ];
        let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Conformant::accept(lo, hi, 2.5, 0.0, "x / y", worse(a.blame, b.blame))
    }

    fn neg(self) -> Self {
        Conformant {
            lo: -self.hi,
            hi: -self.lo,
            blame: self.blame,
        }
    }

    fn fma(self, b: Self, c: Self) -> Self {
        // Inherited from x * y + z.
        self.mul(b).add(c)
    }

    fn sum(terms: &[Self]) -> Self {
        // WGSL gives the sum of a dot product no order: every grouping a compiler may pick
        // for three terms, and three of four terms' (left to right, in pairs, right to left).
        let left = |t: &[Self]| t[1..].iter().fold(t[0], |s, x| s.add(*x));
        match terms {
            [a, b, c] => left(terms).hull(a.add(c.add(*b))).hull(b.add(c.add(*a))),
            [a, b, c, d] => {
                let rev: Vec<Self> = terms.iter().rev().copied().collect();
                left(terms).hull(a.add(*b).add(c.add(*d))).hull(left(&rev))
            }
            _ => left(terms),
        }
    }

    fn mix(self, y: Self, t: Self) -> Self {
        // Either of WGSL's two formulas: x (1 - t) + y t, or x + (y - x) t.
        let precise = self.mul(Conformant::one().sub(t)).add(y.mul(t));
        let direct = self.add(y.sub(self).mul(t));
        precise.hull(direct)
    }

    fn unary(self, f: Unary) -> Self {
        if self.is_any() {
            return self;
        }
        let x = self.flushed();
        match f {
            Unary::Abs => {
                if x.lo >= 0.0 {
                    x
                } else if x.hi <= 0.0 {
                    x.neg()
                } else {
                    Conformant::result(0.0, (-x.lo).max(x.hi), x.blame)
                }
            }
            Unary::Floor => x.exact_map(f32::floor),
            Unary::Ceil => x.exact_map(f32::ceil),
            Unary::Trunc => {
                let (a, b) = (x.lo.trunc(), x.hi.trunc());
                if x.lo < 0.0 && x.hi > 0.0 {
                    Conformant::result(a, b, x.blame)
                } else {
                    Conformant::result(a.min(b), a.max(b), x.blame)
                }
            }
            Unary::Round => x.exact_map(f32::round_ties_even),
            Unary::InverseSqrt => {
                if x.lo <= 0.0 {
                    return Conformant::any("inverseSqrt of x <= 0 (its domain is x > 0)");
                }
                Conformant::accept(
                    1.0 / x.hi64().sqrt(),
                    1.0 / x.lo64().sqrt(),
                    2.0,
                    0.0,
                    "inverseSqrt",
                    x.blame,
                )
            }
            Unary::Sqrt => {
                if x.lo <= 0.0 {
                    return Conformant::any(
                        "sqrt of x <= 0 (inherited from 1 / inverseSqrt(x), whose domain is x > 0)",
                    );
                }
                let bare = Conformant { blame: None, ..x };
                let r = Conformant::one().div(bare.unary(Unary::InverseSqrt));
                let own = r.blame.map(|b| Blame {
                    op: "sqrt (1 / inverseSqrt(x))",
                    ..b
                });
                Conformant {
                    blame: worse(x.blame, own),
                    ..r
                }
            }
            Unary::Exp => x.exp_like(f64::exp, "exp"),
            Unary::Exp2 => x.exp_like(f64::exp2, "exp2"),
            Unary::Log => x.log_like(f64::ln, "log"),
            Unary::Log2 => x.log_like(f64::log2, "log2"),
            Unary::Sin => {
                let h = core::f64::consts::FRAC_PI_2;
                x.trig(f64::sin, &[-h, h], "sin")
            }
            Unary::Cos => x.trig(f64::cos, &[0.0], "cos"),
            Unary::Tan => x.unary(Unary::Sin).div(x.unary(Unary::Cos)),
            Unary::Atan => x.increasing(f64::atan, 4096.0, 0.0, "atan"),
            Unary::Asin => {
                let formula = x.binary(
                    Binary::Atan2,
                    Conformant::one().sub(x.mul(x)).unary(Unary::Sqrt),
                );
                x.arc(f64::asin, formula, false, "asin")
            }
            Unary::Acos => {
                let formula = Conformant::one()
                    .sub(x.mul(x))
                    .unary(Unary::Sqrt)
                    .binary(Binary::Atan2, x);
                x.arc(f64::acos, formula, true, "acos")
            }
            Unary::Sinh => x
                .unary(Unary::Exp)
                .sub(x.neg().unary(Unary::Exp))
                .mul(Conformant::half()),
            Unary::Cosh => x
                .unary(Unary::Exp)
                .add(x.neg().unary(Unary::Exp))
                .mul(Conformant::half()),
            Unary::Tanh => x.unary(Unary::Sinh).div(x.unary(Unary::Cosh)),
            Unary::Asinh => x
                .add(x.mul(x).add(Conformant::one()).unary(Unary::Sqrt))
                .unary(Unary::Log),
            Unary::Acosh => x
                .add(x.mul(x).sub(Conformant::one()).unary(Unary::Sqrt))
                .unary(Unary::Log),
            Unary::Atanh => Conformant::one()
                .add(x)
                .div(Conformant::one().sub(x))
                .unary(Unary::Log)
                .mul(Conformant::half()),
        }
    }

    fn binary(self, f: Binary, y: Self) -> Self {
        if self.is_any() || y.is_any() {
            return worse_any(self, y);
        }
        match f {
            Binary::Pow => {
                let (x, y0) = (
                    Conformant {
                        blame: None,
                        ..self
                    },
                    Conformant { blame: None, ..y },
                );
                let r = y0.mul(x.unary(Unary::Log2)).unary(Unary::Exp2);
                let own = r.blame.map(|b| Blame {
                    op: match b.op {
                        "log2" => "pow (its log2(x))",
                        "exp2" => "pow (its exp2(y * log2(x)))",
                        "log2 of x <= 0 (its domain is x > 0)" => {
                            "pow of x <= 0 (inherited from exp2(y * log2(x)); log2's domain is x > 0)"
                        }
                        other => other,
                    },
                    ..b
                });
                let blame = worse(worse(self.blame, y.blame), own);
                Conformant { blame, ..r }
            }
            Binary::Atan2 => {
                // atan2(self, y): the angle of (y, self) — WGSL's atan2(y, x) with self as y.
                let (a, b) = (self.flushed(), y.flushed());
                let half_plane = b.lo > 0.0 || (b.hi < 0.0 && (a.lo > 0.0 || a.hi < 0.0));
                if !half_plane {
                    return Conformant::any("atan2 near its branch cut or origin");
                }
                let corners = [
                    a.lo64().atan2(b.lo64()),
                    a.lo64().atan2(b.hi64()),
                    a.hi64().atan2(b.lo64()),
                    a.hi64().atan2(b.hi64()),
                ];
                let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                Conformant::accept(lo, hi, 4096.0, 0.0, "atan2", worse(a.blame, b.blame))
            }
        }
    }

    fn min(self, o: Self) -> Self {
        if self.is_any() || o.is_any() {
            return worse_any(self, o);
        }
        let (a, b) = (self.flushed(), o.flushed());
        Conformant::result(a.lo.min(b.lo), a.hi.min(b.hi), worse(a.blame, b.blame))
    }

    fn max(self, o: Self) -> Self {
        if self.is_any() || o.is_any() {
            return worse_any(self, o);
        }
        let (a, b) = (self.flushed(), o.flushed());
        Conformant::result(a.lo.max(b.lo), a.hi.max(b.hi), worse(a.blame, b.blame))
    }

    fn less(self, o: Self) -> Result<bool, Undecided> {
        if !self.is_any() && !o.is_any() {
            if self.hi < o.lo {
                return Ok(true);
            }
            if self.lo >= o.hi {
                return Ok(false);
            }
        }
        decide("a comparison of overlapping intervals")
    }

    fn equal(self, o: Self) -> Result<bool, Undecided> {
        if !self.is_any() && !o.is_any() {
            if self.lo == self.hi && o.lo == o.hi && self.lo == o.lo {
                return Ok(true);
            }
            if self.hi < o.lo || o.hi < self.lo {
                return Ok(false);
            }
        }
        decide("an equality of overlapping intervals")
    }

    fn is_nan(self) -> Result<bool, Undecided> {
        if self.is_any() {
            decide("whether a value that may be anything is NaN")
        } else {
            Ok(false)
        }
    }

    fn bits(self) -> Result<u32, Undecided> {
        if self.lo == self.hi && !self.is_any() {
            Ok(self.lo.to_bits())
        } else {
            Err(Undecided("the bits of a value known only as an interval"))
        }
    }

    fn from_int(x: f64) -> Self {
        Conformant::result(down(x), up(x), None)
    }

    fn trunc_to_f64(self) -> Result<f64, Undecided> {
        let (a, b) = (self.lo.trunc(), self.hi.trunc());
        if a == b && !self.is_any() {
            Ok(f64::from(a))
        } else {
            Err(Undecided("an integer conversion of an interval"))
        }
    }
}

/// The worse of `start` and the blame of every `f32` of `v`.
pub(crate) fn worst_blame(v: &super::Value<Conformant>, start: Option<Blame>) -> Option<Blame> {
    match v {
        super::Value::F32(x) => worse(start, x.blame),
        super::Value::Composite(parts) => parts.iter().fold(start, |b, p| worst_blame(p, b)),
        _ => start,
    }
}

/// Anything, blamed on whichever operand was anything.
fn worse_any(a: Conformant, b: Conformant) -> Conformant {
    if a.is_any() {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f32) -> Conformant {
        Conformant::from_f32(x)
    }

    fn ulps_wide(x: Conformant, at: f32) -> f64 {
        let (lo, hi) = x.bounds();
        (f64::from(hi) - f64::from(lo)) / ulp_f32(f64::from(at))
    }

    #[test]
    fn correctly_rounded_operations_keep_the_two_neighbours() {
        // 1 + 2^-30 is not an f32: either neighbour.
        let x = c(1.0).add(c(2f32.powi(-30)));
        assert_eq!(x.bounds(), (1.0, 1.0f32.next_up()));
        // An exact sum stays a point.
        assert_eq!(c(1.5).add(c(0.25)).bounds(), (1.75, 1.75));
        assert_eq!(c(3.0).mul(c(0.5)).bounds(), (1.5, 1.5));
        assert_eq!(c(1.0).mul(c(3.0)).blame(), None);
    }

    #[test]
    fn the_rules_widen_by_their_ulps() {
        // Division: 2.5 ULP each side (5 wide, plus the outward rounding).
        let q = c(1.0).div(c(3.0));
        let w = ulps_wide(q, 1.0 / 3.0);
        assert!((5.0..=7.0).contains(&w), "{w}");
        assert_eq!(q.blame().unwrap().op, "x / y");
        // exp2(10): 3 + 20 ULP each side.
        let e = c(10.0).unary(Unary::Exp2);
        let w = ulps_wide(e, 1024.0);
        assert!((46.0..=48.0).contains(&w), "{w}");
        // log2 inside [0.5, 2]: 2^-21 absolute each side.
        let l = c(1.5).unary(Unary::Log2);
        let (lo, hi) = l.bounds();
        let width = f64::from(hi) - f64::from(lo);
        // (and the outward rounding to f32, at most one ULP of the result each side)
        let room = 2f64.powi(-20) + 2.0 * ulp_f32(1.5f64.log2());
        assert!((2f64.powi(-20)..=room).contains(&width), "{width}");
        // cos: 2^-11 absolute.
        let (lo, hi) = c(0.5).unary(Unary::Cos).bounds();
        assert!(f64::from(hi) - f64::from(lo) >= 2f64.powi(-10));
    }

    #[test]
    fn domains_and_overflow_give_anything() {
        assert!(c(0.0).unary(Unary::Sqrt).is_any());
        assert!(c(-1.0).unary(Unary::Log2).is_any());
        assert!(c(1.0).div(c(0.0)).is_any());
        assert!(c(1.0).div(c(2f32.powi(127))).is_any());
        assert!(c(4.0).unary(Unary::Sin).is_any());
        assert!(c(f32::MAX).mul(c(2.0)).is_any());
        assert!(c(f32::INFINITY).is_any());
        let why = c(0.0).unary(Unary::Sqrt).blame().unwrap().op;
        assert!(why.contains("inverseSqrt"), "{why}");
    }

    #[test]
    fn pow_inherits_exp2_of_y_log2_x() {
        // pow(0.5, 5) = exp2(5 · log2 0.5): log2 at 0.5 is inside its absolute window, so
        // the product carries 5 · 2^-21 and exp2 3 + 2·5 ULP on top.
        let p = c(0.5).binary(Binary::Pow, c(5.0));
        let (lo, hi) = p.bounds();
        assert!(f64::from(lo) < 0.03125 && 0.03125 < f64::from(hi));
        assert!(ulps_wide(p, 0.03125) > 26.0);
        let zero = c(0.0).binary(Binary::Pow, c(5.0));
        assert!(zero.is_any());
        assert!(zero.blame().unwrap().op.starts_with("pow of x <= 0"));
        assert_eq!(
            c(0.5).binary(Binary::Pow, c(20.0)).blame().unwrap().op,
            "pow (its exp2(y * log2(x)))"
        );
    }

    #[test]
    fn subnormals_may_be_flushed() {
        let tiny = f32::from_bits(1);
        let x = c(tiny);
        assert_eq!(x.bounds(), (0.0, tiny));
        let p = c(1e-20).mul(c(1e-20));
        assert_eq!(p.bounds().0, 0.0);
    }

    #[test]
    fn a_square_is_never_negative_where_a_product_may_be() {
        let x = Conformant::new(-0.5, 0.25);
        assert_eq!(x.square().bounds(), (0.0, 0.25));
        assert_eq!(x.mul(x).bounds(), (-0.125, 0.25));
        assert_eq!(Conformant::new(2.0, 3.0).square().bounds(), (4.0, 9.0));
    }

    #[test]
    fn comparisons_of_disjoint_intervals_are_decided() {
        assert_eq!(c(1.0).less(c(2.0)), Ok(true));
        assert_eq!(c(2.0).less(c(1.0)), Ok(false));
        let wide = c(1.0).div(c(3.0));
        assert!(wide.less(c(1.0 / 3.0)).is_err());
    }

    #[test]
    fn every_point_of_the_exact_model_is_inside() {
        use super::super::number::Exact;
        let xs = [0.1f32, 0.7, 1.3, 2.9, 17.0, 1e-3];
        for x in xs {
            for u in [
                Unary::Sqrt,
                Unary::InverseSqrt,
                Unary::Exp,
                Unary::Exp2,
                Unary::Log,
                Unary::Log2,
                Unary::Atan,
                Unary::Tanh,
                Unary::Sinh,
            ] {
                let e = Exact(x).unary(u).0;
                let (lo, hi) = c(x).unary(u).bounds();
                assert!(lo <= e && e <= hi, "{u:?}({x}) = {e} outside [{lo}, {hi}]");
            }
            for y in xs {
                let e = Exact(x).binary(Binary::Pow, Exact(y)).0;
                let (lo, hi) = c(x).binary(Binary::Pow, c(y)).bounds();
                assert!(
                    lo <= e && e <= hi,
                    "pow({x}, {y}) = {e} outside [{lo}, {hi}]"
                );
                let e = Exact(x).div(Exact(y)).0;
                let (lo, hi) = c(x).div(c(y)).bounds();
                assert!(lo <= e && e <= hi, "{x} / {y}");
            }
        }
    }
}
