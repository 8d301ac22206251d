//! Running a function of a naga module: frames, statements, expressions.

use naga::{Block, Expression, Function, Handle, Module, Statement, SwitchValue};

use super::builtins::{binary_op, dot_with_itself, math, square_op, unary_op, Refused};
use super::number::Float;
use super::values::{compose, convert_value, global, literal, relational, select, zero};
use super::{EvalError, Place, Value};

/// Calls nested deeper than this are an error (WGSL has no recursion; this bounds a module
/// that is not WGSL's).
pub const MAX_CALL_DEPTH: usize = 64;

/// Runs functions of one module.
#[derive(Clone, Copy, Debug)]
pub struct Evaluator<'m> {
    module: &'m Module,
    budget: u64,
}

impl<'m> Evaluator<'m> {
    /// An evaluator of `module` (validated by naga) with the loop budget of
    /// [`crate::limits::EVAL_LOOP_BUDGET`].
    pub fn new(module: &'m Module) -> Evaluator<'m> {
        Evaluator {
            module,
            budget: crate::limits::EVAL_LOOP_BUDGET,
        }
    }

    /// The same evaluator with another budget of loop iterations per call (all loops of the
    /// call and of the functions it calls together).
    pub fn with_budget(self, budget: u64) -> Evaluator<'m> {
        Evaluator { budget, ..self }
    }

    /// The function named `name`.
    pub fn function(&self, name: &str) -> Result<Handle<Function>, EvalError> {
        self.module
            .functions
            .iter()
            .find(|(_, f)| f.name.as_deref() == Some(name))
            .map(|(h, _)| h)
            .ok_or_else(|| EvalError::NoFunction {
                name: name.into(),
                available: self
                    .module
                    .functions
                    .iter()
                    .filter_map(|(_, f)| f.name.clone())
                    .collect(),
            })
    }

    /// Calls `function` on `args` in the model `F`; its result (`None` for a function without
    /// one).
    pub fn call<F: Float>(
        &self,
        function: Handle<Function>,
        args: Vec<Value<F>>,
    ) -> Result<Option<Value<F>>, EvalError> {
        self.call_counting(function, args).map(|(v, _)| v)
    }

    /// [`Evaluator::call`], and the loop iterations it ran.
    pub fn call_counting<F: Float>(
        &self,
        function: Handle<Function>,
        args: Vec<Value<F>>,
    ) -> Result<(Option<Value<F>>, u64), EvalError> {
        let f = &self.module.functions[function];
        if args.len() != f.arguments.len() {
            return Err(EvalError::Arguments {
                function: name_of(f),
                message: format!(
                    "takes {} argument(s), got {}",
                    f.arguments.len(),
                    args.len()
                ),
            });
        }
        let mut run = Run {
            module: self.module,
            frames: Vec::new(),
            iterations: 0,
            budget: self.budget,
        };
        let v = run.call(function, args)?;
        Ok((v, run.iterations))
    }
}

fn name_of(f: &Function) -> String {
    f.name
        .clone()
        .unwrap_or_else(|| "an unnamed function".into())
}

/// One call's locals, arguments and evaluated expressions.
struct Frame<F> {
    function: Handle<Function>,
    args: Vec<Value<F>>,
    locals: Vec<Value<F>>,
    values: Vec<Option<Value<F>>>,
}

/// What a statement did to the control flow.
enum Flow<F> {
    Next,
    Break,
    Continue,
    Return(Option<Value<F>>),
}

struct Run<'m, F> {
    module: &'m Module,
    frames: Vec<Frame<F>>,
    iterations: u64,
    budget: u64,
}

impl<'m, F: Float> Run<'m, F> {
    fn function(&self) -> &'m Function {
        let module = self.module;
        &module.functions[self.frames.last().expect("a frame").function]
    }

    fn error(&self, r: Refused) -> EvalError {
        let function = name_of(self.function());
        match r {
            Refused::Unsupported(construct) => EvalError::Unsupported {
                construct: construct.into(),
                function,
            },
            Refused::Undecided(what) => EvalError::Undecided { function, what },
            Refused::Invalid(m) => EvalError::Invalid {
                function,
                message: m.into(),
            },
        }
    }

    fn unsupported(&self, construct: &str) -> EvalError {
        EvalError::Unsupported {
            construct: construct.into(),
            function: name_of(self.function()),
        }
    }

    fn invalid(&self, message: &str) -> EvalError {
        EvalError::Invalid {
            function: name_of(self.function()),
            message: message.into(),
        }
    }

    fn call(
        &mut self,
        function: Handle<Function>,
        args: Vec<Value<F>>,
    ) -> Result<Option<Value<F>>, EvalError> {
        let module = self.module;
        let f = &module.functions[function];
        if self.frames.len() >= MAX_CALL_DEPTH {
            return Err(EvalError::CallDepth {
                function: name_of(f),
            });
        }
        self.frames.push(Frame {
            function,
            args,
            locals: Vec::with_capacity(f.local_variables.len()),
            values: vec![None; f.expressions.len()],
        });
        let result = (|| {
            for (_, local) in f.local_variables.iter() {
                let v = match local.init {
                    Some(init) => self.value(init)?,
                    None => self.zero(local.ty)?,
                };
                self.frames.last_mut().expect("a frame").locals.push(v);
            }
            match self.block(&f.body)? {
                Flow::Return(v) => Ok(v),
                _ => Ok(None),
            }
        })();
        self.frames.pop();
        result
    }

    fn block(&mut self, block: &'m Block) -> Result<Flow<F>, EvalError> {
        for statement in block.iter() {
            match self.statement(statement)? {
                Flow::Next => {}
                other => return Ok(other),
            }
        }
        Ok(Flow::Next)
    }

    fn boolean(&mut self, h: Handle<Expression>) -> Result<bool, EvalError> {
        match self.value(h)? {
            Value::Bool(b) => Ok(b),
            _ => Err(self.invalid("a condition that is not a bool")),
        }
    }

    fn statement(&mut self, s: &'m Statement) -> Result<Flow<F>, EvalError> {
        match s {
            Statement::Emit(range) => {
                for h in range.clone() {
                    let v = self.compute(h)?;
                    self.frames.last_mut().expect("a frame").values[h.index()] = Some(v);
                }
            }
            Statement::Block(b) => return self.block(b),
            Statement::If {
                condition,
                accept,
                reject,
            } => {
                return if self.boolean(*condition)? {
                    self.block(accept)
                } else {
                    self.block(reject)
                };
            }
            Statement::Switch { selector, cases } => {
                let v = self.value(*selector)?;
                let matches = |c: &SwitchValue| match (c, &v) {
                    (SwitchValue::I32(a), Value::I32(b)) => a == b,
                    (SwitchValue::U32(a), Value::U32(b)) => a == b,
                    _ => false,
                };
                let start = cases
                    .iter()
                    .position(|c| matches(&c.value))
                    .or_else(|| cases.iter().position(|c| c.value == SwitchValue::Default));
                if let Some(start) = start {
                    for case in &cases[start..] {
                        match self.block(&case.body)? {
                            Flow::Break => break,
                            Flow::Next if case.fall_through => continue,
                            Flow::Next => break,
                            other => return Ok(other),
                        }
                    }
                }
            }
            Statement::Loop {
                body,
                continuing,
                break_if,
            } => loop {
                self.iterations += 1;
                if self.iterations > self.budget {
                    return Err(EvalError::LoopBudget {
                        function: name_of(self.function()),
                        budget: self.budget,
                    });
                }
                match self.block(body)? {
                    Flow::Break => break,
                    Flow::Return(v) => return Ok(Flow::Return(v)),
                    Flow::Next | Flow::Continue => {}
                }
                if let Flow::Return(v) = self.block(continuing)? {
                    return Ok(Flow::Return(v));
                }
                if let Some(b) = break_if {
                    if self.boolean(*b)? {
                        break;
                    }
                }
            },
            Statement::Break => return Ok(Flow::Break),
            Statement::Continue => return Ok(Flow::Continue),
            Statement::Return { value } => {
                let v = value.map(|h| self.value(h)).transpose()?;
                return Ok(Flow::Return(v));
            }
            Statement::Store { pointer, value } => {
                let Value::Pointer(place) = self.value(*pointer)? else {
                    return Err(self.invalid("a store through a value that is not a pointer"));
                };
                let v = self.value(*value)?;
                *self.place_mut(&place)? = v;
            }
            Statement::Call {
                function,
                arguments,
                result,
            } => {
                let args = arguments
                    .iter()
                    .map(|a| self.value(*a))
                    .collect::<Result<Vec<_>, _>>()?;
                let v = self.call(*function, args)?;
                if let (Some(r), Some(v)) = (result, v) {
                    self.frames.last_mut().expect("a frame").values[r.index()] = Some(v);
                }
            }
            Statement::Kill => return Err(self.unsupported("discard")),
            Statement::ControlBarrier(_) | Statement::MemoryBarrier(_) => {
                return Err(self.unsupported("a barrier"))
            }
            Statement::Atomic { .. } | Statement::ImageAtomic { .. } => {
                return Err(self.unsupported("an atomic"))
            }
            Statement::ImageStore { .. } => return Err(self.unsupported("a texture store")),
            Statement::WorkGroupUniformLoad { .. } => {
                return Err(self.unsupported("workgroupUniformLoad"))
            }
            _ => return Err(self.unsupported("a subgroup, ray-query or cooperative operation")),
        }
        Ok(Flow::Next)
    }

    fn place_mut(&mut self, place: &Place) -> Result<&mut Value<F>, EvalError> {
        let function = name_of(self.function());
        let invalid = |message: &str| EvalError::Invalid {
            function: function.clone(),
            message: message.into(),
        };
        let frame = self
            .frames
            .get_mut(place.frame)
            .ok_or_else(|| invalid("a pointer to a finished call"))?;
        let mut v = frame.locals.get_mut(place.local);
        for &i in &place.path {
            v = match v {
                Some(Value::Composite(xs)) => {
                    let last = xs.len().saturating_sub(1);
                    xs.get_mut(i.min(last))
                }
                _ => None,
            };
        }
        v.ok_or_else(|| invalid("a pointer outside its variable"))
    }

    /// The value of `h`, computed now unless the current frame has it.
    fn value(&mut self, h: Handle<Expression>) -> Result<Value<F>, EvalError> {
        if let Some(v) = &self.frames.last().expect("a frame").values[h.index()] {
            return Ok(v.clone());
        }
        let v = self.compute(h)?;
        // Expressions outside every Emit (literals, constants, arguments, locals) do not
        // change during a call: keep them.
        self.frames.last_mut().expect("a frame").values[h.index()] = Some(v.clone());
        Ok(v)
    }

    fn zero(&self, ty: Handle<naga::Type>) -> Result<Value<F>, EvalError> {
        zero(self.module, ty).map_err(|r| self.error(r))
    }

    fn compute(&mut self, h: Handle<Expression>) -> Result<Value<F>, EvalError> {
        let f = self.function();
        let frame_index = self.frames.len() - 1;
        Ok(match &f.expressions[h] {
            Expression::Literal(l) => literal(l),
            Expression::Constant(c) => {
                let init = self.module.constants[*c].init;
                global(self.module, &self.module.global_expressions, init)
                    .map_err(|r| self.error(r))?
            }
            Expression::ZeroValue(ty) => self.zero(*ty)?,
            Expression::Compose { ty, components } => {
                let parts = components
                    .iter()
                    .map(|c| self.value(*c))
                    .collect::<Result<Vec<_>, _>>()?;
                compose(self.module, *ty, parts)
            }
            Expression::Access { base, index } => {
                let i = match self.value(*index)? {
                    Value::U32(i) => i as usize,
                    Value::I32(i) => i.max(0) as usize,
                    _ => return Err(self.invalid("an index that is not an integer")),
                };
                let b = self.value(*base)?;
                self.access(b, i)?
            }
            Expression::AccessIndex { base, index } => {
                let b = self.value(*base)?;
                self.access(b, *index as usize)?
            }
            Expression::Splat { size, value } => {
                Value::Composite(vec![self.value(*value)?; *size as usize])
            }
            Expression::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let Value::Composite(xs) = self.value(*vector)? else {
                    return Err(self.invalid("a swizzle of a scalar"));
                };
                let picked = pattern[..*size as usize]
                    .iter()
                    .map(|c| xs.get(*c as usize).cloned())
                    .collect::<Option<Vec<_>>>();
                Value::Composite(picked.ok_or_else(|| self.invalid("a swizzle past the vector"))?)
            }
            Expression::FunctionArgument(i) => {
                let args = &self.frames[frame_index].args;
                args.get(*i as usize)
                    .cloned()
                    .ok_or_else(|| self.invalid("an argument index"))?
            }
            Expression::LocalVariable(l) => Value::Pointer(Place {
                frame: frame_index,
                local: l.index(),
                path: Vec::new(),
            }),
            Expression::Load { pointer } => {
                let Value::Pointer(place) = self.value(*pointer)? else {
                    return Err(self.invalid("a load through a value that is not a pointer"));
                };
                self.place_mut(&place)?.clone()
            }
            Expression::Unary { op, expr } => {
                let v = self.value(*expr)?;
                unary_op(*op, &v).map_err(|r| self.error(r))?
            }
            // One value times itself is a square, which a model of intervals keeps above 0.
            Expression::Binary {
                op: naga::BinaryOperator::Multiply,
                left,
                right,
            } if left == right => {
                let a = self.value(*left)?;
                square_op(&a).map_err(|r| self.error(r))?
            }
            Expression::Binary { op, left, right } => {
                let (a, b) = (self.value(*left)?, self.value(*right)?);
                binary_op(*op, &a, &b).map_err(|r| self.error(r))?
            }
            Expression::Select {
                condition,
                accept,
                reject,
            } => {
                let (c, a, r) = (
                    self.value(*condition)?,
                    self.value(*accept)?,
                    self.value(*reject)?,
                );
                select(c, a, r).map_err(|r| self.error(r))?
            }
            Expression::Relational { fun, argument } => {
                let v = self.value(*argument)?;
                relational(*fun, &v).map_err(|r| self.error(r))?
            }
            Expression::Math {
                fun,
                arg,
                arg1,
                arg2,
                arg3,
            } if *fun == naga::MathFunction::Dot && *arg1 == Some(*arg) => {
                let v = self.value(*arg)?;
                dot_with_itself(&v).map_err(|r| self.error(r))?
            }
            Expression::Math {
                fun,
                arg,
                arg1,
                arg2,
                arg3,
            } => {
                let mut args = vec![self.value(*arg)?];
                for a in [arg1, arg2, arg3].into_iter().flatten() {
                    args.push(self.value(*a)?);
                }
                math(*fun, &args).map_err(|r| self.error(r))?
            }
            Expression::As {
                expr,
                kind,
                convert,
            } => {
                let v = self.value(*expr)?;
                convert_value(&v, *kind, *convert).map_err(|r| self.error(r))?
            }
            Expression::CallResult(_) => {
                return Err(self.invalid("a call's result read before the call"))
            }
            Expression::GlobalVariable(g) => {
                let name = self.module.global_variables[*g].name.clone();
                return Err(self.unsupported(&format!(
                    "the global variable '{}' (a binding or var<private>)",
                    name.unwrap_or_default()
                )));
            }
            Expression::Derivative { .. } => {
                return Err(self.unsupported("a derivative (dpdx, dpdy, fwidth)"))
            }
            Expression::ImageSample { .. }
            | Expression::ImageLoad { .. }
            | Expression::ImageQuery { .. } => return Err(self.unsupported("a texture")),
            Expression::AtomicResult { .. } => return Err(self.unsupported("an atomic")),
            Expression::ArrayLength(_) => return Err(self.unsupported("arrayLength")),
            Expression::Override(_) => return Err(self.unsupported("an override")),
            _ => return Err(self.unsupported("a subgroup, ray-query or cooperative operation")),
        })
    }

    /// Member or element `i` of a value, or a pointer to it; a dynamic index past the end
    /// reads the last element (WGSL leaves such reads to the implementation; naga's
    /// `Restrict` policy clamps them so).
    fn access(&self, base: Value<F>, i: usize) -> Result<Value<F>, EvalError> {
        match base {
            Value::Pointer(mut place) => {
                place.path.push(i);
                Ok(Value::Pointer(place))
            }
            Value::Composite(xs) => {
                let last = xs.len().saturating_sub(1);
                xs.into_iter()
                    .nth(i.min(last))
                    .ok_or_else(|| self.invalid("an access into an empty value"))
            }
            _ => Err(self.invalid("an access into a scalar")),
        }
    }
}
