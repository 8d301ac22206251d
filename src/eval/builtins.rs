//! WGSL's builtin functions and operators over [`Value`]s: component by component, with a
//! scalar broadcast over a vector where WGSL allows one. The builtins that WGSL defines by a
//! formula are written out as that formula in the model's operations, so that their rounding
//! (and, in an interval model, their accuracy) is the formula's.

use naga::{BinaryOperator, MathFunction, UnaryOperator};

use super::number::{Binary, Float, Unary, Undecided};
use super::Value;

/// Why a builtin gave no value.
pub(crate) enum Refused {
    /// The evaluator does not run it.
    Unsupported(&'static str),
    /// The model could not decide a comparison inside it.
    Undecided(&'static str),
    /// The operands are not of the types a validated module gives it.
    Invalid(&'static str),
}

impl From<Undecided> for Refused {
    fn from(u: Undecided) -> Refused {
        Refused::Undecided(u.0)
    }
}

type Out<F> = Result<Value<F>, Refused>;

/// `f(a)` on every component.
fn map<F: Float>(a: &Value<F>, f: &mut impl FnMut(&Value<F>) -> Out<F>) -> Out<F> {
    match a {
        Value::Composite(xs) => Ok(Value::Composite(
            xs.iter().map(|x| map(x, f)).collect::<Result<_, _>>()?,
        )),
        x => f(x),
    }
}

/// `f(a, b)` component by component, a scalar broadcast over the other operand's components.
fn zip<F: Float>(
    a: &Value<F>,
    b: &Value<F>,
    f: &mut impl FnMut(&Value<F>, &Value<F>) -> Out<F>,
) -> Out<F> {
    match (a, b) {
        (Value::Composite(xs), Value::Composite(ys)) => {
            if xs.len() != ys.len() {
                return Err(Refused::Invalid("operands of different sizes"));
            }
            Ok(Value::Composite(
                xs.iter()
                    .zip(ys)
                    .map(|(x, y)| zip(x, y, f))
                    .collect::<Result<_, _>>()?,
            ))
        }
        (Value::Composite(xs), y) => Ok(Value::Composite(
            xs.iter().map(|x| zip(x, y, f)).collect::<Result<_, _>>()?,
        )),
        (x, Value::Composite(ys)) => Ok(Value::Composite(
            ys.iter().map(|y| zip(x, y, f)).collect::<Result<_, _>>()?,
        )),
        (x, y) => f(x, y),
    }
}

/// `f(a, b, c)` component by component, scalars broadcast.
fn zip3<F: Float>(
    a: &Value<F>,
    b: &Value<F>,
    c: &Value<F>,
    f: &mut impl FnMut(&Value<F>, &Value<F>, &Value<F>) -> Out<F>,
) -> Out<F> {
    let len = [a, b, c].iter().find_map(|v| match v {
        Value::Composite(xs) => Some(xs.len()),
        _ => None,
    });
    match len {
        None => f(a, b, c),
        Some(n) => {
            let part = |v: &Value<F>, i: usize| match v {
                Value::Composite(xs) => xs.get(i).cloned().ok_or(Refused::Invalid("sizes")),
                x => Ok(x.clone()),
            };
            let mut out = Vec::with_capacity(n);
            for i in 0..n {
                out.push(zip3(&part(a, i)?, &part(b, i)?, &part(c, i)?, f)?);
            }
            Ok(Value::Composite(out))
        }
    }
}

fn float<F: Float>(v: &Value<F>) -> Result<F, Refused> {
    match v {
        Value::F32(x) => Ok(*x),
        _ => Err(Refused::Invalid("an f32 operand")),
    }
}

/// The components of a float vector (or the one scalar).
fn floats<F: Float>(v: &Value<F>) -> Result<Vec<F>, Refused> {
    match v {
        Value::Composite(xs) => xs.iter().map(float).collect(),
        x => Ok(vec![float(x)?]),
    }
}

fn lit<F: Float>(x: f32) -> F {
    F::from_f32(x)
}

/// `dot(a, b)` = a₀b₀ + a₁b₁ + …, summed as the model sums (left to right in `exact`, as
/// glam does).
fn dot<F: Float>(a: &[F], b: &[F]) -> F {
    let mut terms = [F::from_f32(0.0); 4];
    let n = a.len().min(b.len()).min(4);
    for (t, (x, y)) in terms.iter_mut().zip(a.iter().zip(b)) {
        *t = x.mul(*y);
    }
    F::sum(&terms[..n])
}

fn composite<F: Float>(xs: Vec<F>) -> Value<F> {
    Value::Composite(xs.into_iter().map(Value::F32).collect())
}

/// `dot(v, v)`: the sum of the components' squares.
fn dot_self<F: Float>(v: &[F]) -> F {
    let mut terms = [F::from_f32(0.0); 4];
    for (t, x) in terms.iter_mut().zip(v) {
        *t = x.square();
    }
    F::sum(&terms[..v.len().min(4)])
}

/// `length(v)`: `sqrt(dot(v, v))`, and `abs(x)` for a scalar.
fn length<F: Float>(v: &[F]) -> F {
    if v.len() == 1 {
        v[0].unary(Unary::Abs)
    } else {
        dot_self(v).unary(Unary::Sqrt)
    }
}

/// `dot(v, v)` of one value `v` (a vector).
pub(crate) fn dot_with_itself<F: Float>(v: &Value<F>) -> Out<F> {
    Ok(Value::F32(dot_self(&floats(v)?)))
}

/// `v * v` of one value `v`: its square, component by component (a matrix's product with
/// itself as any product).
pub(crate) fn square_op<F: Float>(v: &Value<F>) -> Out<F> {
    if is_matrix(v) {
        return binary_op(BinaryOperator::Multiply, v, v);
    }
    map(v, &mut |x| match x {
        Value::F32(x) => Ok(Value::F32(x.square())),
        other => scalar_op(BinaryOperator::Multiply, other, other),
    })
}

fn clamp<F: Float>(x: F, lo: F, hi: F) -> F {
    x.max(lo).min(hi)
}

/// A builtin of `args` (one to four of them).
pub(crate) fn math<F: Float>(fun: MathFunction, args: &[Value<F>]) -> Out<F> {
    use MathFunction as M;
    let a = &args[0];
    let arg = |i: usize| args.get(i).ok_or(Refused::Invalid("too few arguments"));
    let unary = |f: Unary| map(a, &mut |x| Ok(Value::F32(float(x)?.unary(f))));
    match fun {
        M::Abs => map(a, &mut |x| match x {
            Value::F32(x) => Ok(Value::F32(x.unary(Unary::Abs))),
            Value::I32(x) => Ok(Value::I32(x.wrapping_abs())),
            Value::U32(x) => Ok(Value::U32(*x)),
            _ => Err(Refused::Invalid("abs of a bool")),
        }),
        M::Min | M::Max => zip(a, arg(1)?, &mut |x, y| {
            Ok(match (x, y, fun == M::Min) {
                (Value::F32(x), Value::F32(y), true) => Value::F32(x.min(*y)),
                (Value::F32(x), Value::F32(y), false) => Value::F32(x.max(*y)),
                (Value::I32(x), Value::I32(y), m) => {
                    Value::I32(if m { *x.min(y) } else { *x.max(y) })
                }
                (Value::U32(x), Value::U32(y), m) => {
                    Value::U32(if m { *x.min(y) } else { *x.max(y) })
                }
                _ => return Err(Refused::Invalid("min/max operands")),
            })
        }),
        // clamp(e, lo, hi) = min(max(e, lo), hi).
        M::Clamp => zip3(a, arg(1)?, arg(2)?, &mut |x, lo, hi| {
            Ok(match (x, lo, hi) {
                (Value::F32(x), Value::F32(lo), Value::F32(hi)) => Value::F32(clamp(*x, *lo, *hi)),
                (Value::I32(x), Value::I32(lo), Value::I32(hi)) => {
                    Value::I32((*x).max(*lo).min(*hi))
                }
                (Value::U32(x), Value::U32(lo), Value::U32(hi)) => {
                    Value::U32((*x).max(*lo).min(*hi))
                }
                _ => return Err(Refused::Invalid("clamp operands")),
            })
        }),
        M::Saturate => map(a, &mut |x| {
            Ok(Value::F32(clamp(float(x)?, lit(0.0), lit(1.0))))
        }),
        M::Cos => unary(Unary::Cos),
        M::Cosh => unary(Unary::Cosh),
        M::Sin => unary(Unary::Sin),
        M::Sinh => unary(Unary::Sinh),
        M::Tan => unary(Unary::Tan),
        M::Tanh => unary(Unary::Tanh),
        M::Acos => unary(Unary::Acos),
        M::Asin => unary(Unary::Asin),
        M::Atan => unary(Unary::Atan),
        M::Asinh => unary(Unary::Asinh),
        M::Acosh => unary(Unary::Acosh),
        M::Atanh => unary(Unary::Atanh),
        M::Atan2 => zip(a, arg(1)?, &mut |y, x| {
            Ok(Value::F32(float(y)?.binary(Binary::Atan2, float(x)?)))
        }),
        // radians(x) = x · π/180, degrees(x) = x · 180/π, with the constant rounded to f32.
        M::Radians => map(a, &mut |x| {
            Ok(Value::F32(
                float(x)?.mul(lit(core::f32::consts::PI / 180.0)),
            ))
        }),
        M::Degrees => map(a, &mut |x| {
            Ok(Value::F32(
                float(x)?.mul(lit(180.0 / core::f32::consts::PI)),
            ))
        }),
        M::Ceil => unary(Unary::Ceil),
        M::Floor => unary(Unary::Floor),
        M::Round => unary(Unary::Round),
        M::Trunc => unary(Unary::Trunc),
        // fract(x) = x − floor(x).
        M::Fract => map(a, &mut |x| {
            let x = float(x)?;
            Ok(Value::F32(x.sub(x.unary(Unary::Floor))))
        }),
        M::Exp => unary(Unary::Exp),
        M::Exp2 => unary(Unary::Exp2),
        M::Log => unary(Unary::Log),
        M::Log2 => unary(Unary::Log2),
        M::Pow => zip(a, arg(1)?, &mut |x, y| {
            Ok(Value::F32(float(x)?.binary(Binary::Pow, float(y)?)))
        }),
        M::Sqrt => unary(Unary::Sqrt),
        M::InverseSqrt => unary(Unary::InverseSqrt),
        M::Dot => {
            let (x, y) = (floats(a)?, floats(arg(1)?)?);
            Ok(Value::F32(dot(&x, &y)))
        }
        M::Cross => {
            let (x, y) = (floats(a)?, floats(arg(1)?)?);
            if x.len() != 3 || y.len() != 3 {
                return Err(Refused::Invalid("cross of vec3s"));
            }
            let c = |i: usize, j: usize| x[i].mul(y[j]).sub(x[j].mul(y[i]));
            Ok(composite(vec![c(1, 2), c(2, 0), c(0, 1)]))
        }
        M::Length => Ok(Value::F32(length(&floats(a)?))),
        // distance(a, b) = length(a − b).
        M::Distance => {
            let (x, y) = (floats(a)?, floats(arg(1)?)?);
            let d: Vec<F> = x.iter().zip(&y).map(|(p, q)| p.sub(*q)).collect();
            Ok(Value::F32(length(&d)))
        }
        // normalize(v) = v / length(v).
        M::Normalize => {
            let v = floats(a)?;
            let l = length(&v);
            Ok(composite(v.iter().map(|x| x.div(l)).collect()))
        }
        // faceForward(e1, e2, e3) = e1 if dot(e2, e3) < 0, else −e1.
        M::FaceForward => {
            let (n, i, r) = (floats(a)?, floats(arg(1)?)?, floats(arg(2)?)?);
            let flip = !dot(&i, &r).less(lit(0.0))?;
            Ok(composite(
                n.into_iter()
                    .map(|x| if flip { x.neg() } else { x })
                    .collect(),
            ))
        }
        // reflect(e1, e2) = e1 − 2 dot(e2, e1) e2.
        M::Reflect => {
            let (i, n) = (floats(a)?, floats(arg(1)?)?);
            let k = lit::<F>(2.0).mul(dot(&n, &i));
            Ok(composite(
                i.iter().zip(&n).map(|(x, y)| x.sub(k.mul(*y))).collect(),
            ))
        }
        // refract(e1, e2, e3): k = 1 − e3² (1 − dot(e2, e1)²); 0 if k < 0, else
        // e3 e1 − (e3 dot(e2, e1) + sqrt(k)) e2.
        M::Refract => {
            let (i, n, eta) = (floats(a)?, floats(arg(1)?)?, float(arg(2)?)?);
            let d = dot(&n, &i);
            let one = lit::<F>(1.0);
            let k = one.sub(eta.mul(eta).mul(one.sub(d.mul(d))));
            if k.less(lit(0.0))? {
                return Ok(composite(vec![lit(0.0); i.len()]));
            }
            let m = eta.mul(d).add(k.unary(Unary::Sqrt));
            Ok(composite(
                i.iter()
                    .zip(&n)
                    .map(|(x, y)| eta.mul(*x).sub(m.mul(*y)))
                    .collect(),
            ))
        }
        M::Sign => map(a, &mut |x| match x {
            Value::F32(x) => {
                let s = if lit::<F>(0.0).less(*x)? {
                    1.0
                } else if x.less(lit(0.0))? {
                    -1.0
                } else {
                    0.0
                };
                Ok(Value::F32(lit(s)))
            }
            Value::I32(x) => Ok(Value::I32(x.signum())),
            _ => Err(Refused::Invalid("sign operand")),
        }),
        M::Fma => zip3(a, arg(1)?, arg(2)?, &mut |x, y, z| {
            Ok(Value::F32(float(x)?.fma(float(y)?, float(z)?)))
        }),
        // mix(e1, e2, e3) = e1 (1 − e3) + e2 e3.
        M::Mix => zip3(a, arg(1)?, arg(2)?, &mut |x, y, t| {
            let (x, y, t) = (float(x)?, float(y)?, float(t)?);
            Ok(Value::F32(x.mix(y, t)))
        }),
        // step(edge, x) = 1 if edge ≤ x, else 0.
        M::Step => zip(a, arg(1)?, &mut |edge, x| {
            let below = float(x)?.less(float(edge)?)?;
            Ok(Value::F32(lit(if below { 0.0 } else { 1.0 })))
        }),
        // smoothstep(lo, hi, x): t = clamp((x − lo) / (hi − lo), 0, 1), t² (3 − 2t).
        M::SmoothStep => zip3(a, arg(1)?, arg(2)?, &mut |lo, hi, x| {
            let (lo, hi, x) = (float(lo)?, float(hi)?, float(x)?);
            let t = clamp(x.sub(lo).div(hi.sub(lo)), lit(0.0), lit(1.0));
            Ok(Value::F32(
                t.mul(t).mul(lit::<F>(3.0).sub(lit::<F>(2.0).mul(t))),
            ))
        }),
        M::Transpose => {
            let Value::Composite(columns) = a else {
                return Err(Refused::Invalid("transpose of a matrix"));
            };
            let cols: Vec<Vec<Value<F>>> = columns
                .iter()
                .map(|c| match c {
                    Value::Composite(xs) => Ok(xs.clone()),
                    _ => Err(Refused::Invalid("a matrix column")),
                })
                .collect::<Result<_, _>>()?;
            let rows = cols.first().map_or(0, Vec::len);
            Ok(Value::Composite(
                (0..rows)
                    .map(|r| Value::Composite(cols.iter().map(|c| c[r].clone()).collect()))
                    .collect(),
            ))
        }
        M::CountOneBits => bits(a, |x| x.count_ones()),
        M::ReverseBits => bits(a, u32::reverse_bits),
        M::CountLeadingZeros => bits(a, u32::leading_zeros),
        M::CountTrailingZeros => bits(a, u32::trailing_zeros),
        M::FirstTrailingBit => bits(a, |x| if x == 0 { u32::MAX } else { x.trailing_zeros() }),
        M::FirstLeadingBit => map(a, &mut |x| match x {
            Value::U32(x) => Ok(Value::U32(if *x == 0 {
                u32::MAX
            } else {
                31 - x.leading_zeros()
            })),
            Value::I32(x) => {
                // The most significant bit that differs from the sign bit.
                let y = if *x < 0 { !*x } else { *x } as u32;
                Ok(Value::I32(if y == 0 {
                    -1
                } else {
                    31 - y.leading_zeros() as i32
                }))
            }
            _ => Err(Refused::Invalid("firstLeadingBit operand")),
        }),
        _ => Err(Refused::Unsupported(math_name(fun))),
    }
}

/// An integer bit builtin on every component (`i32` components through their bits).
fn bits<F: Float>(a: &Value<F>, f: impl Fn(u32) -> u32) -> Out<F> {
    map(a, &mut |x| match x {
        Value::U32(x) => Ok(Value::U32(f(*x))),
        Value::I32(x) => Ok(Value::I32(f(*x as u32) as i32)),
        _ => Err(Refused::Invalid("an integer operand")),
    })
}

/// The WGSL name of a builtin the evaluator refuses.
fn math_name(fun: MathFunction) -> &'static str {
    use MathFunction as M;
    match fun {
        M::Modf => "modf",
        M::Frexp => "frexp",
        M::Ldexp => "ldexp",
        M::Outer => "outerProduct",
        M::Inverse => "inverse",
        M::Determinant => "determinant",
        M::QuantizeToF16 => "quantizeToF16",
        M::ExtractBits => "extractBits",
        M::InsertBits => "insertBits",
        M::Dot4I8Packed | M::Dot4U8Packed => "a packed dot product",
        _ => "a packing builtin",
    }
}

/// A unary operator.
pub(crate) fn unary_op<F: Float>(op: UnaryOperator, a: &Value<F>) -> Out<F> {
    map(a, &mut |x| {
        Ok(match (op, x) {
            (UnaryOperator::Negate, Value::F32(x)) => Value::F32(x.neg()),
            (UnaryOperator::Negate, Value::I32(x)) => Value::I32(x.wrapping_neg()),
            (UnaryOperator::LogicalNot, Value::Bool(b)) => Value::Bool(!b),
            (UnaryOperator::BitwiseNot, Value::I32(x)) => Value::I32(!x),
            (UnaryOperator::BitwiseNot, Value::U32(x)) => Value::U32(!x),
            _ => return Err(Refused::Invalid("unary operand")),
        })
    })
}

/// Whether a value is a matrix (a composite of composites): the only such operand of an
/// arithmetic operator in WGSL.
fn is_matrix<F>(v: &Value<F>) -> bool {
    matches!(v, Value::Composite(xs) if matches!(xs.first(), Some(Value::Composite(_))))
}

/// The columns of a matrix.
fn columns<F: Float>(m: &Value<F>) -> Result<Vec<Vec<F>>, Refused> {
    match m {
        Value::Composite(cs) => cs.iter().map(floats).collect(),
        _ => Err(Refused::Invalid("a matrix")),
    }
}

/// `m · v` for column-major `m`: Σⱼ column j · vⱼ, each row's sum as a dot product's
/// (left to right in `exact`, as glam does).
fn mat_vec<F: Float>(m: &[Vec<F>], v: &[F]) -> Vec<F> {
    (0..m[0].len())
        .map(|i| {
            let row: Vec<F> = m.iter().map(|column| column[i]).collect();
            dot(&row, v)
        })
        .collect()
}

/// A binary operator.
pub(crate) fn binary_op<F: Float>(op: BinaryOperator, a: &Value<F>, b: &Value<F>) -> Out<F> {
    use BinaryOperator as B;
    if op == B::Multiply && (is_matrix(a) || is_matrix(b)) {
        return matrix_multiply(a, b);
    }
    zip(a, b, &mut |x, y| scalar_op(op, x, y))
}

fn matrix_multiply<F: Float>(a: &Value<F>, b: &Value<F>) -> Out<F> {
    let mat = |cs: Vec<Vec<F>>| Value::Composite(cs.into_iter().map(composite).collect());
    match (is_matrix(a), is_matrix(b), a, b) {
        (true, true, _, _) => {
            let (m, n) = (columns(a)?, columns(b)?);
            Ok(mat(n.iter().map(|c| mat_vec(&m, c)).collect()))
        }
        (true, false, _, Value::Composite(_)) => Ok(composite(mat_vec(&columns(a)?, &floats(b)?))),
        (false, true, Value::Composite(_), _) => {
            let v = floats(a)?;
            Ok(composite(columns(b)?.iter().map(|c| dot(&v, c)).collect()))
        }
        (true, false, _, s) | (false, true, s, _) => {
            let k = float(s)?;
            let m = if is_matrix(a) {
                columns(a)?
            } else {
                columns(b)?
            };
            Ok(mat(m
                .into_iter()
                .map(|c| c.into_iter().map(|x| x.mul(k)).collect())
                .collect()))
        }
        _ => Err(Refused::Invalid("matrix operands")),
    }
}

fn scalar_op<F: Float>(op: BinaryOperator, x: &Value<F>, y: &Value<F>) -> Out<F> {
    use BinaryOperator as B;
    Ok(match (x, y) {
        (Value::F32(x), Value::F32(y)) => match op {
            B::Add => Value::F32(x.add(*y)),
            B::Subtract => Value::F32(x.sub(*y)),
            B::Multiply => Value::F32(x.mul(*y)),
            B::Divide => Value::F32(x.div(*y)),
            // x % y = x − y · trunc(x / y).
            B::Modulo => Value::F32(x.sub(y.mul(x.div(*y).unary(Unary::Trunc)))),
            B::Equal => Value::Bool(x.equal(*y)?),
            B::NotEqual => Value::Bool(!x.equal(*y)?),
            B::Less => Value::Bool(x.less(*y)?),
            B::LessEqual => Value::Bool(x.less(*y)? || x.equal(*y)?),
            B::Greater => Value::Bool(y.less(*x)?),
            B::GreaterEqual => Value::Bool(y.less(*x)? || x.equal(*y)?),
            _ => return Err(Refused::Invalid("an f32 operator")),
        },
        (Value::I32(x), Value::I32(y)) => int_op(op, *x, *y)?,
        (Value::U32(x), Value::U32(y)) => uint_op(op, *x, *y)?,
        (Value::I32(x), Value::U32(y)) => match op {
            B::ShiftLeft => Value::I32(x.wrapping_shl(*y)),
            B::ShiftRight => Value::I32(x.wrapping_shr(*y)),
            _ => return Err(Refused::Invalid("i32 and u32 operands")),
        },
        (Value::Bool(x), Value::Bool(y)) => Value::Bool(match op {
            B::Equal => x == y,
            B::NotEqual => x != y,
            B::LogicalAnd | B::And => *x && *y,
            B::LogicalOr | B::InclusiveOr => *x || *y,
            _ => return Err(Refused::Invalid("a bool operator")),
        }),
        _ => return Err(Refused::Invalid("operands of different types")),
    })
}

fn compare<F, T: PartialOrd>(op: BinaryOperator, x: T, y: T) -> Option<Value<F>> {
    use BinaryOperator as B;
    Some(Value::Bool(match op {
        B::Equal => x == y,
        B::NotEqual => x != y,
        B::Less => x < y,
        B::LessEqual => x <= y,
        B::Greater => x > y,
        B::GreaterEqual => x >= y,
        _ => return None,
    }))
}

/// WGSL's `i32` arithmetic: wrapping; `x / 0` and `MIN / −1` are `x`, `x % 0` and
/// `MIN % −1` are 0; shift amounts are taken modulo 32.
fn int_op<F>(op: BinaryOperator, x: i32, y: i32) -> Result<Value<F>, Refused> {
    use BinaryOperator as B;
    if let Some(v) = compare(op, x, y) {
        return Ok(v);
    }
    Ok(Value::I32(match op {
        B::Add => x.wrapping_add(y),
        B::Subtract => x.wrapping_sub(y),
        B::Multiply => x.wrapping_mul(y),
        B::Divide => x.checked_div(y).unwrap_or(x),
        B::Modulo => x.checked_rem(y).unwrap_or(0),
        B::And => x & y,
        B::InclusiveOr => x | y,
        B::ExclusiveOr => x ^ y,
        _ => return Err(Refused::Invalid("an i32 operator")),
    }))
}

/// WGSL's `u32` arithmetic: wrapping; `x / 0` is `x`, `x % 0` is 0.
fn uint_op<F>(op: BinaryOperator, x: u32, y: u32) -> Result<Value<F>, Refused> {
    use BinaryOperator as B;
    if let Some(v) = compare(op, x, y) {
        return Ok(v);
    }
    Ok(Value::U32(match op {
        B::Add => x.wrapping_add(y),
        B::Subtract => x.wrapping_sub(y),
        B::Multiply => x.wrapping_mul(y),
        B::Divide => x.checked_div(y).unwrap_or(x),
        B::Modulo => x.checked_rem(y).unwrap_or(0),
        B::And => x & y,
        B::InclusiveOr => x | y,
        B::ExclusiveOr => x ^ y,
        B::ShiftLeft => x.wrapping_shl(y),
        B::ShiftRight => x.wrapping_shr(y),
        _ => return Err(Refused::Invalid("a u32 operator")),
    }))
}
