//! Values made from the IR without running anything: literals, zero values, composites,
//! constants, `select`, the relational builtins and conversions.

use naga::{Arena, Expression, Handle, Literal, Module, ScalarKind, TypeInner};

use super::builtins::Refused;
use super::number::Float;
use super::Value;

pub(crate) fn literal<F: Float>(l: &Literal) -> Value<F> {
    match *l {
        Literal::F32(x) => Value::F32(F::from_f32(x)),
        Literal::AbstractFloat(x) | Literal::F64(x) => Value::F32(F::from_f32(x as f32)),
        Literal::F16(x) => Value::F32(F::from_f32(f32::from(x))),
        Literal::I32(x) => Value::I32(x),
        Literal::AbstractInt(x) | Literal::I64(x) => Value::I32(x as i32),
        Literal::U32(x) => Value::U32(x),
        Literal::U64(x) => Value::U32(x as u32),
        Literal::I16(x) => Value::I32(i32::from(x)),
        Literal::U16(x) => Value::U32(u32::from(x)),
        Literal::Bool(b) => Value::Bool(b),
    }
}

/// The zero value of a type.
pub(crate) fn zero<F: Float>(module: &Module, ty: Handle<naga::Type>) -> Result<Value<F>, Refused> {
    let scalar = |s: naga::Scalar| -> Result<Value<F>, Refused> {
        match (s.kind, s.width) {
            (ScalarKind::Float, 4) => Ok(Value::F32(F::from_f32(0.0))),
            (ScalarKind::Sint, 4) => Ok(Value::I32(0)),
            (ScalarKind::Uint, 4) => Ok(Value::U32(0)),
            (ScalarKind::Bool, _) => Ok(Value::Bool(false)),
            (ScalarKind::Float, 2) => Err(Refused::Unsupported("f16")),
            _ => Err(Refused::Unsupported("a 64-bit or abstract scalar")),
        }
    };
    Ok(match &module.types[ty].inner {
        TypeInner::Scalar(s) => scalar(*s)?,
        TypeInner::Vector { size, scalar: s } => {
            Value::Composite(vec![scalar(*s)?; *size as usize])
        }
        TypeInner::Matrix {
            columns,
            rows,
            scalar: s,
        } => Value::Composite(vec![
            Value::Composite(vec![scalar(*s)?; *rows as usize]);
            *columns as usize
        ]),
        TypeInner::Array {
            base,
            size: naga::ArraySize::Constant(n),
            ..
        } => Value::Composite(vec![zero(module, *base)?; n.get() as usize]),
        TypeInner::Struct { members, .. } => Value::Composite(
            members
                .iter()
                .map(|m| zero(module, m.ty))
                .collect::<Result<_, _>>()?,
        ),
        _ => {
            return Err(Refused::Unsupported(
                "a value of this type (a pointer, texture or runtime-sized array)",
            ))
        }
    })
}

/// A composite of `parts`; a vector's vector parts are spread into their components.
pub(crate) fn compose<F: Float>(
    module: &Module,
    ty: Handle<naga::Type>,
    parts: Vec<Value<F>>,
) -> Value<F> {
    if let TypeInner::Vector { .. } = module.types[ty].inner {
        let mut flat = Vec::new();
        for p in parts {
            match p {
                Value::Composite(xs) => flat.extend(xs),
                x => flat.push(x),
            }
        }
        return Value::Composite(flat);
    }
    Value::Composite(parts)
}

/// A constant's value, from the module's global expressions.
pub(crate) fn global<F: Float>(
    module: &Module,
    arena: &Arena<Expression>,
    h: Handle<Expression>,
) -> Result<Value<F>, Refused> {
    Ok(match &arena[h] {
        Expression::Literal(l) => literal(l),
        Expression::Constant(c) => global(module, arena, module.constants[*c].init)?,
        Expression::ZeroValue(ty) => zero(module, *ty)?,
        Expression::Compose { ty, components } => {
            let parts = components
                .iter()
                .map(|c| global(module, arena, *c))
                .collect::<Result<Vec<_>, _>>()?;
            compose(module, *ty, parts)
        }
        Expression::Splat { size, value } => {
            Value::Composite(vec![global(module, arena, *value)?; *size as usize])
        }
        _ => {
            return Err(Refused::Unsupported(
                "a constant expression naga left unevaluated",
            ))
        }
    })
}

pub(crate) fn select<F: Float>(c: Value<F>, a: Value<F>, r: Value<F>) -> Result<Value<F>, Refused> {
    match (c, a, r) {
        (Value::Bool(c), a, r) => Ok(if c { a } else { r }),
        (Value::Composite(cs), Value::Composite(a), Value::Composite(r)) => Ok(Value::Composite(
            cs.into_iter()
                .zip(a.into_iter().zip(r))
                .map(|(c, (a, r))| select(c, a, r))
                .collect::<Result<_, _>>()?,
        )),
        _ => Err(Refused::Invalid("select operands")),
    }
}

pub(crate) fn relational<F: Float>(
    fun: naga::RelationalFunction,
    v: &Value<F>,
) -> Result<Value<F>, Refused> {
    use naga::RelationalFunction as R;
    let bools = |v: &Value<F>| -> Result<Vec<bool>, Refused> {
        match v {
            Value::Bool(b) => Ok(vec![*b]),
            Value::Composite(xs) => xs
                .iter()
                .map(|x| match x {
                    Value::Bool(b) => Ok(*b),
                    _ => Err(Refused::Invalid("all/any of non-bools")),
                })
                .collect(),
            _ => Err(Refused::Invalid("all/any of non-bools")),
        }
    };
    match fun {
        R::All => Ok(Value::Bool(bools(v)?.into_iter().all(|b| b))),
        R::Any => Ok(Value::Bool(bools(v)?.into_iter().any(|b| b))),
        R::IsNan => map_bool(v, |x| Ok(x.is_nan()?)),
        R::IsInf => map_bool(v, |x| {
            let big = F::from_f32(f32::MAX);
            Ok(big.less(x)? || x.less(big.neg())?)
        }),
    }
}

fn map_bool<F: Float>(
    v: &Value<F>,
    f: impl Fn(F) -> Result<bool, Refused> + Copy,
) -> Result<Value<F>, Refused> {
    match v {
        Value::F32(x) => Ok(Value::Bool(f(*x)?)),
        Value::Composite(xs) => Ok(Value::Composite(
            xs.iter()
                .map(|x| map_bool(x, f))
                .collect::<Result<_, _>>()?,
        )),
        _ => Err(Refused::Invalid("a relational of non-floats")),
    }
}

/// `T(e)` (a conversion, `convert` the target's width) or `bitcast<T>(e)` (`convert` none),
/// component by component. Float to integer conversions clamp to the target's range (NaN to
/// 0), as WGSL's do.
pub(crate) fn convert_value<F: Float>(
    v: &Value<F>,
    kind: ScalarKind,
    convert: Option<u8>,
) -> Result<Value<F>, Refused> {
    if let Value::Composite(xs) = v {
        return Ok(Value::Composite(
            xs.iter()
                .map(|x| convert_value(x, kind, convert))
                .collect::<Result<_, _>>()?,
        ));
    }
    if let Some(width) = convert {
        if width != 4 && kind != ScalarKind::Bool {
            return Err(Refused::Unsupported("a conversion to a 16- or 64-bit type"));
        }
        let int = |v: &Value<F>| -> Result<f64, Refused> {
            Ok(match v {
                Value::F32(x) => {
                    if x.is_nan()? {
                        0.0
                    } else {
                        x.trunc_to_f64()?
                    }
                }
                Value::I32(x) => f64::from(*x),
                Value::U32(x) => f64::from(*x),
                Value::Bool(b) => f64::from(u8::from(*b)),
                _ => return Err(Refused::Invalid("a conversion of a pointer")),
            })
        };
        return Ok(match (kind, v) {
            (ScalarKind::Float, Value::F32(x)) => Value::F32(*x),
            (ScalarKind::Float, other) => Value::F32(F::from_int(int(other)?)),
            (ScalarKind::Sint, other) => {
                Value::I32(int(other)?.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32)
            }
            (ScalarKind::Uint, other) => {
                Value::U32(int(other)?.clamp(0.0, f64::from(u32::MAX)) as u32)
            }
            (ScalarKind::Bool, Value::F32(x)) => Value::Bool(!x.equal(F::from_f32(0.0))?),
            (ScalarKind::Bool, other) => Value::Bool(int(other)? != 0.0),
            _ => return Err(Refused::Unsupported("a conversion to this type")),
        });
    }
    let bits = match v {
        Value::F32(x) => x.bits()?,
        Value::I32(x) => *x as u32,
        Value::U32(x) => *x,
        _ => return Err(Refused::Invalid("a bitcast of a bool")),
    };
    Ok(match kind {
        ScalarKind::Float => Value::F32(F::from_f32(f32::from_bits(bits))),
        ScalarKind::Sint => Value::I32(bits as i32),
        ScalarKind::Uint => Value::U32(bits),
        _ => return Err(Refused::Invalid("a bitcast to a bool")),
    })
}
