//! The catalogue: one table that names every function, its arguments, its two evaluations,
//! its WGSL twin and its accuracy bound.
//!
//! `refshade eval` and `refshade list`, the accuracy, hostile-input and twin tests, and the
//! GPU harness all read [`CATALOGUE`]. Adding a function means its Rust, its WGSL and one
//! entry here. Arguments are flattened: scalars and vector components go, in order, into a
//! slice of reals; `u32` arguments into a slice of integers.

use core::fmt;

use crate::real::{Alpha, Components, Real, Roughness};
use crate::wgsl::Module;
use crate::{blend, brdf, color, ibl, light, material, normal, shade, tonemap};

/// The type of an argument or a result, as WGSL spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    /// `f32` (`f64` in the reference).
    Scalar,
    /// `u32`.
    Uint,
    /// `vec2<f32>`.
    Vec2,
    /// `vec3<f32>`.
    Vec3,
}

impl Shape {
    /// How many scalar slots the shape takes.
    pub fn len(self) -> usize {
        match self {
            Shape::Scalar | Shape::Uint => 1,
            Shape::Vec2 => 2,
            Shape::Vec3 => 3,
        }
    }

    /// Always false: every shape has at least one component.
    pub fn is_empty(self) -> bool {
        false
    }

    /// The WGSL type.
    pub fn wgsl(self) -> &'static str {
        match self {
            Shape::Scalar => "f32",
            Shape::Uint => "u32",
            Shape::Vec2 => "vec2<f32>",
            Shape::Vec3 => "vec3<f32>",
        }
    }

    /// The word used by `refshade list` and the README.
    pub fn word(self) -> &'static str {
        match self {
            Shape::Scalar => "scalar",
            Shape::Uint => "u32",
            Shape::Vec2 => "vec2",
            Shape::Vec3 => "vec3",
        }
    }
}

/// What an argument means, which fixes its domain and its edge cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Domain {
    /// A cosine n·x or v·h, `[0, 1]`.
    Cosine,
    /// Perceptual roughness r, `[0, 1]`.
    Roughness,
    /// GGX α = r², `[0, 1]`.
    Alpha,
    /// Schlick's k, `[0, 1]`.
    SchlickK,
    /// A reflectance, colour or factor in `[0, 1]` (f0, f90, albedo, metallic).
    Reflectance,
    /// A display-encoded signal in `[0, 1]`.
    Display,
    /// Linear HDR radiance, `[0, ∞)`; measured over `[0, 64]`.
    Radiance,
    /// A tonemapper's white point, `(0, ∞)`; measured over `[0.5, 16]`.
    WhitePoint,
    /// A point in the unit square, `[0, 1)` per component; measured over `[0, 0.999]`: as
    /// ξ.y → 1 the visible-normal sampler's half vector is the direction of a vector that
    /// vanishes, ill-conditioned in any precision.
    UnitInterval,
    /// A tangent-space direction of any length with z ≥ 0; measured over `[0, 1]` per
    /// component (GGX is isotropic, so one octant stands for all).
    Direction,
    /// A spherical-harmonic coefficient of radiance above band 0, `[-1, 1]` measured.
    ShCoefficient,
    /// A count of mip levels, `[1, 16]`.
    MipLevels,
    /// A screen-space derivative, tangent component or handedness, `[-1, 1]` measured.
    Derivative,
    /// A cosine that may be negative, `[-1, 1]`.
    SignedCosine,
    /// A distance, `[0, ∞)`; measured over `[0, 100]`.
    Distance,
    /// A sample index, any `u32`.
    SampleIndex,
    /// A sample count, `[1, 2²⁴]`.
    SampleCount,
    /// One of the names, passed as its index.
    Choice(&'static [&'static str]),
}

impl Domain {
    /// The interval over which accuracy is measured (for `u32` domains, in counts).
    pub fn range(self) -> (f64, f64) {
        match self {
            Domain::Cosine
            | Domain::Roughness
            | Domain::Alpha
            | Domain::SchlickK
            | Domain::Reflectance
            | Domain::Display => (0.0, 1.0),
            Domain::UnitInterval => (0.0, 0.999),
            Domain::Direction => (0.0, 1.0),
            Domain::ShCoefficient => (-1.0, 1.0),
            Domain::MipLevels => (1.0, 16.0),
            Domain::Derivative | Domain::SignedCosine => (-1.0, 1.0),
            Domain::Distance => (0.0, 100.0),
            Domain::Radiance => (0.0, 64.0),
            Domain::WhitePoint => (0.5, 16.0),
            Domain::SampleIndex => (0.0, 4096.0),
            Domain::SampleCount => (1.0, 4096.0),
            Domain::Choice(names) => (0.0, (names.len() - 1) as f64),
        }
    }

    /// The interval of values the command line accepts for an integer argument.
    pub fn accepted(self) -> (u32, u32) {
        match self {
            Domain::SampleCount => (1, ibl::MAX_SAMPLES),
            Domain::MipLevels => (1, 16),
            Domain::Choice(names) => (0, names.len() as u32 - 1),
            _ => (0, u32::MAX),
        }
    }

    /// The edge cases of this domain that lie inside it (SPEC.md's hostile table, in part).
    pub fn edges(self) -> &'static [f64] {
        match self {
            Domain::Cosine => &[0.0, 1e-6, 0.5, 1.0],
            Domain::Roughness => &[0.0, 1e-4, 0.045, 1.0],
            Domain::Alpha => &[0.0, 1e-8, 0.045 * 0.045, 1.0],
            Domain::SchlickK => &[0.0, 0.125, 0.5, 1.0],
            Domain::Reflectance => &[0.0, 0.04, 1.0],
            Domain::Display => &[0.0, 0.0031308, 0.04045, 1.0],
            Domain::Radiance => &[0.0, 1e-6, 5.6, 11.2, 64.0],
            Domain::WhitePoint => &[0.5, 1.0, 11.2, 16.0],
            Domain::UnitInterval => &[0.0, 0.5, 0.999],
            Domain::Direction => &[0.0, 0.6, 0.8, 1.0],
            Domain::ShCoefficient => &[-1.0, 0.0, 0.5, 1.0],
            Domain::MipLevels => &[1.0, 6.0, 16.0],
            Domain::Derivative => &[-1.0, 0.0, 0.25, 1.0],
            Domain::SignedCosine => &[-1.0, 0.0, 0.5, 0.9, 1.0],
            Domain::Distance => &[0.0, 1e-3, 1.0, 10.0, 100.0],
            Domain::SampleIndex => &[0.0, 1.0, 4095.0],
            Domain::SampleCount => &[1.0, 2.0, 4096.0],
            Domain::Choice(_) => &[0.0, 1.0],
        }
    }

    /// Values outside the domain, or at its numerical limits, that every function must
    /// survive: out-of-range and just-past-one cosines, NaN, ±∞ and 1e30.
    pub fn hostile(self) -> &'static [f64] {
        match self {
            Domain::SampleIndex | Domain::SampleCount | Domain::Choice(_) => {
                &[0.0, 1.0, 4_294_967_295.0]
            }
            _ => &[
                -1e-3,
                0.0,
                1e-6,
                1.0,
                1.0 + f32::EPSILON as f64,
                -1.0,
                1e30,
                -1e30,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
            ],
        }
    }

    /// The word used by `refshade list` and the README.
    pub fn word(self) -> &'static str {
        match self {
            Domain::Cosine => "cosine",
            Domain::Roughness => "roughness",
            Domain::Alpha => "alpha",
            Domain::SchlickK => "k",
            Domain::Reflectance => "[0,1]",
            Domain::Display => "display [0,1]",
            Domain::Radiance => "radiance >= 0",
            Domain::WhitePoint => "white > 0",
            Domain::UnitInterval => "[0,1)",
            Domain::Direction => "direction",
            Domain::ShCoefficient => "SH coefficient",
            Domain::MipLevels => "levels",
            Domain::Derivative => "[-1,1]",
            Domain::SignedCosine => "cosine [-1,1]",
            Domain::Distance => "distance",
            Domain::SampleIndex => "index",
            Domain::SampleCount => "count",
            Domain::Choice(_) => "choice",
        }
    }
}

/// One argument of a catalogue function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arg {
    /// The argument's name, the same in Rust, WGSL and SPEC.md.
    pub name: &'static str,
    /// Its type.
    pub shape: Shape,
    /// Its meaning and domain.
    pub domain: Domain,
    /// For an argument given on the command line as `--name VALUE`, its default; `None`
    /// for a positional argument.
    pub default: Option<u32>,
}

impl Arg {
    /// A positional argument.
    pub const fn positional(name: &'static str, shape: Shape, domain: Domain) -> Arg {
        Arg {
            name,
            shape,
            domain,
            default: None,
        }
    }

    /// A `u32` argument given as the option `--name`, with a default.
    pub const fn option(name: &'static str, domain: Domain, default: u32) -> Arg {
        Arg {
            name,
            shape: Shape::Uint,
            domain,
            default: Some(default),
        }
    }

    /// True for an argument given as `--name VALUE`.
    pub fn is_option(&self) -> bool {
        self.default.is_some()
    }
}

/// An accuracy bound of an `f32` evaluation against the `f64` reference. A result passes
/// when its error is within `ulp` units in the last place of `f32` **or** within `abs`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tolerance {
    /// Largest error in ULPs of `f32` at the reference value.
    pub ulp: f64,
    /// Largest absolute error, for results near zero where ULPs mean little.
    pub abs: f64,
}

impl Tolerance {
    /// A bound of `ulp` ULPs, or `abs` absolute.
    pub const fn new(ulp: f64, abs: f64) -> Tolerance {
        Tolerance { ulp, abs }
    }

    /// Whether an error of `ulp` ULPs and `abs` absolute is within the bound.
    pub fn admits(&self, ulp: f64, abs: f64) -> bool {
        ulp <= self.ulp || abs <= self.abs
    }
}

type EvalFn<T> = fn(&[T], &[u32]) -> [T; 3];

/// The two evaluations of one function, made from one generic body by `eval!`.
#[derive(Clone, Copy)]
pub struct Eval {
    f32: EvalFn<f32>,
    f64: EvalFn<f64>,
}

/// One function of the catalogue.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The name in Rust, WGSL, SPEC.md and `refshade eval`.
    pub name: &'static str,
    /// The module that holds it (`src/<module>.rs`, `shaders/<module>.wgsl`).
    pub module: Module,
    /// Its arguments, in order.
    pub args: &'static [Arg],
    /// Its result's type.
    pub output: Shape,
    /// The formula, as SPEC.md writes it.
    pub formula: &'static str,
    /// Where the formula comes from.
    pub source: &'static str,
    /// The bound on `f32` against `f64` that the accuracy test asserts.
    pub tolerance: Tolerance,
    /// A wider bound for the WGSL twin on a GPU, where WGSL lets `pow` (and `exp2`, `log2`)
    /// be less accurate than the CPU's libm; `None`: the same as `tolerance`.
    pub gpu_tolerance: Option<Tolerance>,
    eval: Eval,
}

impl fmt::Debug for Entry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Entry")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// A precision that the catalogue evaluates in: `f32` or `f64`.
pub trait Precision: Real {
    /// This precision's evaluation of `entry`.
    fn eval_fn(entry: &Entry) -> EvalFn<Self>;
}

impl Precision for f32 {
    fn eval_fn(entry: &Entry) -> EvalFn<f32> {
        entry.eval.f32
    }
}

impl Precision for f64 {
    fn eval_fn(entry: &Entry) -> EvalFn<f64> {
        entry.eval.f64
    }
}

/// The flattened arguments of one call.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inputs<T> {
    /// Scalars and vector components, in argument order.
    pub reals: Vec<T>,
    /// `u32` arguments, in argument order.
    pub uints: Vec<u32>,
}

/// How many reals (scalars and vector components) one call of a function of these
/// arguments takes.
pub fn real_slots(args: &[Arg]) -> usize {
    args.iter()
        .filter(|a| a.shape != Shape::Uint)
        .map(|a| a.shape.len())
        .sum()
}

/// How many `u32`s one call of a function of these arguments takes.
pub fn uint_slots(args: &[Arg]) -> usize {
    args.iter().filter(|a| a.shape == Shape::Uint).count()
}

impl Entry {
    /// How many reals one call takes.
    pub fn real_slots(&self) -> usize {
        real_slots(self.args)
    }

    /// How many `u32`s one call takes.
    pub fn uint_slots(&self) -> usize {
        uint_slots(self.args)
    }

    /// The arguments given positionally on the command line.
    pub fn positional(&self) -> impl Iterator<Item = &'static Arg> {
        self.args.iter().filter(|a| !a.is_option())
    }

    /// The arguments given as `--name VALUE` on the command line.
    pub fn options(&self) -> impl Iterator<Item = &'static Arg> {
        self.args.iter().filter(|a| a.is_option())
    }

    /// `name(arg, arg, ...)` with the positional arguments, and `[--option V]` for the others.
    pub fn usage(&self) -> String {
        let positional: Vec<&str> = self.positional().map(|a| a.name).collect();
        let mut s = format!("{}({})", self.name, positional.join(", "));
        for a in self.options() {
            s.push_str(&format!(" [--{} {}]", a.name, option_values(a)));
        }
        s
    }

    /// The bound the GPU parity harness holds the WGSL twin to.
    pub fn gpu_bound(&self) -> Tolerance {
        self.gpu_tolerance.unwrap_or(self.tolerance)
    }

    /// The WGSL signature, `fn name(a: f32, ...) -> f32`.
    pub fn wgsl_signature(&self) -> String {
        let args: Vec<String> = self
            .args
            .iter()
            .map(|a| format!("{}: {}", a.name, a.shape.wgsl()))
            .collect();
        format!(
            "fn {}({}) -> {}",
            self.name,
            args.join(", "),
            self.output.wgsl()
        )
    }

    /// Evaluates the function at `inputs` in precision `T` (`f32`, or the `f64` reference),
    /// returning the result's components.
    pub fn eval<T: Precision>(&self, inputs: &Inputs<T>) -> Result<Vec<T>, InputError> {
        self.eval_slices(&inputs.reals, &inputs.uints)
            .map(|out| out[..self.output.len()].to_vec())
    }

    /// Evaluates the function on flattened arguments, returning all three result slots
    /// (zeros past the result's length).
    pub fn eval_slices<T: Precision>(
        &self,
        reals: &[T],
        uints: &[u32],
    ) -> Result<[T; 3], InputError> {
        if reals.len() != self.real_slots() || uints.len() != self.uint_slots() {
            return Err(InputError::Slots {
                function: self.name,
                reals: (self.real_slots(), reals.len()),
                uints: (self.uint_slots(), uints.len()),
            });
        }
        Ok(T::eval_fn(self)(reals, uints))
    }

    /// Parses command-line words: `positional` in order, and `options` as (name, value)
    /// pairs for the arguments that are options (the others keep their defaults).
    pub fn parse<T: Real>(
        &self,
        positional: &[&str],
        options: &[(&str, &str)],
    ) -> Result<Inputs<T>, InputError> {
        let expected = self.positional().count();
        if positional.len() != expected {
            return Err(InputError::Arity {
                function: self.name,
                usage: self.usage(),
                expected,
                got: positional.len(),
            });
        }
        for (name, _) in options {
            if !self.options().any(|a| a.name == *name) {
                let valid: Vec<String> = self.options().map(|a| format!("--{}", a.name)).collect();
                return Err(InputError::UnknownOption {
                    function: self.name,
                    option: name.to_string(),
                    valid: if valid.is_empty() {
                        "none".into()
                    } else {
                        valid.join(", ")
                    },
                });
            }
        }
        let mut inputs = Inputs {
            reals: Vec::new(),
            uints: Vec::new(),
        };
        let mut words = positional.iter();
        for arg in self.args {
            let word = match arg.default {
                None => words.next().copied(),
                Some(_) => options
                    .iter()
                    .rev()
                    .find(|(n, _)| *n == arg.name)
                    .map(|(_, v)| *v),
            };
            match (arg.shape, word) {
                (Shape::Uint, None) => inputs.uints.push(arg.default.unwrap_or(0)),
                (Shape::Uint, Some(w)) => inputs.uints.push(parse_uint(self.name, arg, w)?),
                (shape, Some(w)) => {
                    inputs
                        .reals
                        .extend(parse_reals::<T>(self.name, arg, shape.len(), w)?)
                }
                // Real arguments are positional, and their count was checked above.
                (_, None) => {
                    return Err(InputError::Arity {
                        function: self.name,
                        usage: self.usage(),
                        expected,
                        got: positional.len(),
                    })
                }
            }
        }
        Ok(inputs)
    }
}

fn option_values(arg: &Arg) -> String {
    match arg.domain {
        Domain::Choice(names) => names.join("|"),
        _ => "N".to_string(),
    }
}

fn parse_uint(function: &'static str, arg: &Arg, word: &str) -> Result<u32, InputError> {
    let (lo, hi) = arg.domain.accepted();
    let value = match arg.domain {
        Domain::Choice(names) => names.iter().position(|n| *n == word).map(|i| i as u32),
        _ => word.parse::<u32>().ok(),
    };
    match value {
        Some(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(InputError::BadValue {
            function,
            arg: arg.name,
            got: word.to_string(),
            expected: match arg.domain {
                Domain::Choice(names) => format!("one of {}", names.join(", ")),
                _ => format!("an integer in [{lo}, {hi}]"),
            },
        }),
    }
}

fn parse_reals<T: Real>(
    function: &'static str,
    arg: &Arg,
    dims: usize,
    word: &str,
) -> Result<Vec<T>, InputError> {
    let parts: Vec<&str> = word.split(',').collect();
    let values: Option<Vec<T>> = if parts.len() == dims {
        parts.iter().map(|p| p.trim().parse::<T>().ok()).collect()
    } else {
        None
    };
    values.ok_or_else(|| InputError::BadValue {
        function,
        arg: arg.name,
        got: word.to_string(),
        expected: match dims {
            1 => "a number".to_string(),
            2 => "2 numbers as x,y".to_string(),
            _ => "3 numbers as x,y,z".to_string(),
        },
    })
}

/// Why a call could not be made. Each message is one line that says what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InputError {
    /// No catalogue function has this name.
    UnknownFunction {
        /// The name given.
        name: String,
    },
    /// The wrong number of positional arguments.
    Arity {
        /// The function.
        function: &'static str,
        /// Its usage line.
        usage: String,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// An option that this function does not take.
    UnknownOption {
        /// The function.
        function: &'static str,
        /// The option given.
        option: String,
        /// The options it takes.
        valid: String,
    },
    /// A word that is not a value of its argument.
    BadValue {
        /// The function.
        function: &'static str,
        /// The argument.
        arg: &'static str,
        /// The word given.
        got: String,
        /// What the argument takes.
        expected: String,
    },
    /// Flattened slices of the wrong length (a library caller's error).
    Slots {
        /// The function.
        function: &'static str,
        /// (expected, given) reals.
        reals: (usize, usize),
        /// (expected, given) integers.
        uints: (usize, usize),
    },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::UnknownFunction { name } => {
                write!(
                    f,
                    "unknown function '{name}'; expected one of: {} (see `refshade list`)",
                    names().join(", ")
                )
            }
            InputError::Arity {
                function,
                usage,
                expected,
                got,
            } => {
                let plural = if *expected == 1 { "" } else { "s" };
                write!(
                    f,
                    "{function} takes {expected} argument{plural}, got {got}: expected {usage}"
                )
            }
            InputError::UnknownOption {
                function,
                option,
                valid,
            } => {
                write!(
                    f,
                    "{function} has no option --{option}; its options: {valid}"
                )
            }
            InputError::BadValue {
                function,
                arg,
                got,
                expected,
            } => {
                write!(
                    f,
                    "argument {arg} of {function}: expected {expected}, got '{got}'"
                )
            }
            InputError::Slots {
                function,
                reals,
                uints,
            } => write!(
                f,
                "{function} takes {} reals and {} integers, got {} and {}",
                reals.0, uints.0, reals.1, uints.1
            ),
        }
    }
}

impl std::error::Error for InputError {}

/// Sequential reader of flattened arguments, used by the generated evaluations.
struct Reader<'a, T> {
    reals: &'a [T],
    uints: &'a [u32],
    next_real: usize,
    next_uint: usize,
}

impl<'a, T: Real> Reader<'a, T> {
    fn new(reals: &'a [T], uints: &'a [u32]) -> Self {
        Reader {
            reals,
            uints,
            next_real: 0,
            next_uint: 0,
        }
    }
    fn real(&mut self) -> T {
        self.next_real += 1;
        self.reals[self.next_real - 1]
    }
    fn roughness(&mut self) -> Roughness<T> {
        Roughness(self.real())
    }
    fn alpha(&mut self) -> Alpha<T> {
        Alpha(self.real())
    }
    fn vec2(&mut self) -> T::Vec2 {
        let x = self.real();
        <T::Vec2 as crate::real::Vector2<T>>::new(x, self.real())
    }
    fn vec3(&mut self) -> T::Vec3 {
        let (x, y) = (self.real(), self.real());
        <T::Vec3 as crate::real::Vector3<T>>::new(x, y, self.real())
    }
    fn uint(&mut self) -> u32 {
        self.next_uint += 1;
        self.uints[self.next_uint - 1]
    }
    fn dfg_model(&mut self) -> ibl::DfgModel {
        ibl::DfgModel::from_code(self.uint())
    }
    fn is_exhausted(&self) -> bool {
        self.next_real == self.reals.len() && self.next_uint == self.uints.len()
    }
}

/// Both evaluations of an entry from one generic body: `eval!(a => f(a.real(), a.vec3()))`
/// reads the flattened arguments in order.
macro_rules! eval {
    ($a:ident => $body:expr) => {{
        fn generic<T: Real>(reals: &[T], uints: &[u32]) -> [T; 3] {
            let mut $a = Reader::new(reals, uints);
            let out = $body;
            debug_assert!(
                $a.is_exhausted(),
                "the evaluation must read every declared argument"
            );
            Components::components(out)
        }
        Eval {
            f32: generic::<f32>,
            f64: generic::<f64>,
        }
    }};
}

use Domain::*;
use Shape::{Scalar, Uint, Vec2, Vec3};

const fn arg(name: &'static str, shape: Shape, domain: Domain) -> Arg {
    Arg::positional(name, shape, domain)
}

const COS_V: Arg = arg("n_dot_v", Scalar, Cosine);
const COS_L: Arg = arg("n_dot_l", Scalar, Cosine);
const COS_H: Arg = arg("n_dot_h", Scalar, Cosine);
const COS_VH: Arg = arg("v_dot_h", Scalar, Cosine);
const ROUGHNESS: Arg = arg("roughness", Scalar, Domain::Roughness);
const ALPHA: Arg = arg("alpha", Scalar, Domain::Alpha);
const F0: Arg = arg("f0", Vec3, Reflectance);
const X_HDR: Arg = arg("x", Scalar, Radiance);
const RGB_HDR: Arg = arg("rgb", Vec3, Radiance);
const C_DISPLAY: Arg = arg("c", Scalar, Display);

/// The names of the DFG models, in the order of their `u32` codes.
pub const DFG_MODEL_NAMES: &[&str] = &["schlick-ggx", "height-correlated"];

const SH: [Arg; 9] = [
    arg("c0", Vec3, Radiance),
    arg("c1", Vec3, ShCoefficient),
    arg("c2", Vec3, ShCoefficient),
    arg("c3", Vec3, ShCoefficient),
    arg("c4", Vec3, ShCoefficient),
    arg("c5", Vec3, ShCoefficient),
    arg("c6", Vec3, ShCoefficient),
    arg("c7", Vec3, ShCoefficient),
    arg("c8", Vec3, ShCoefficient),
];

/// Every function of refshade, in SPEC.md's order.
pub static CATALOGUE: &[Entry] = &[
    // ---- brdf ----
    Entry {
        name: "d_ggx",
        module: Module::Brdf,
        args: &[COS_H, ALPHA],
        output: Scalar,
        formula: "α² / (π ((n·h)² (α² − 1) + 1)²)",
        source: "Trowbridge-Reitz 1975; Walter et al. 2007",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::d_ggx(a.real(), a.alpha())),
    },
    Entry {
        name: "g1_schlick_ggx",
        module: Module::Brdf,
        args: &[arg("n_dot_x", Scalar, Cosine), arg("k", Scalar, SchlickK)],
        output: Scalar,
        formula: "x / (x (1 − k) + k)",
        source: "Schlick 1994; Karis 2013",
        tolerance: Tolerance::new(3.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::g1_schlick_ggx(a.real(), a.real())),
    },
    Entry {
        name: "g_smith_schlick_ggx",
        module: Module::Brdf,
        args: &[COS_V, COS_L, arg("k", Scalar, SchlickK)],
        output: Scalar,
        formula: "g1(n·v) · g1(n·l)",
        source: "Schlick 1994; Karis 2013",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::g_smith_schlick_ggx(a.real(), a.real(), a.real())),
    },
    Entry {
        name: "k_direct",
        module: Module::Brdf,
        args: &[ROUGHNESS],
        output: Scalar,
        formula: "(r + 1)² / 8",
        source: "Karis 2013",
        tolerance: Tolerance::new(3.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::k_direct(a.roughness())),
    },
    Entry {
        name: "k_ibl",
        module: Module::Brdf,
        args: &[ROUGHNESS],
        output: Scalar,
        formula: "r² / 2",
        source: "Karis 2013",
        tolerance: Tolerance::new(1.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::k_ibl(a.roughness())),
    },
    Entry {
        name: "lambda_ggx",
        module: Module::Brdf,
        args: &[arg("n_dot_x", Scalar, Cosine), ALPHA],
        output: Scalar,
        formula: "(−1 + √(1 + α² (1 − x²) / x²)) / 2",
        source: "Heitz 2014",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::lambda_ggx(a.real(), a.alpha())),
    },
    Entry {
        name: "g_smith_ggx_correlated",
        module: Module::Brdf,
        args: &[COS_V, COS_L, ALPHA],
        output: Scalar,
        formula: "1 / (1 + Λ(n·v) + Λ(n·l))",
        source: "Heitz 2014",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::g_smith_ggx_correlated(a.real(), a.real(), a.alpha())),
    },
    Entry {
        name: "v_smith_ggx_correlated",
        module: Module::Brdf,
        args: &[COS_V, COS_L, ALPHA],
        output: Scalar,
        formula: "0.5 / (n·l √((n·v)² (1 − α²) + α²) + n·v √((n·l)² (1 − α²) + α²))",
        source: "Heitz 2014; Filament",
        tolerance: Tolerance::new(6.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::v_smith_ggx_correlated(a.real(), a.real(), a.alpha())),
    },
    Entry {
        name: "fresnel_schlick",
        module: Module::Brdf,
        args: &[F0, COS_VH],
        output: Vec3,
        formula: "f0 + (1 − f0) (1 − v·h)⁵",
        source: "Schlick 1994",
        tolerance: Tolerance::new(10.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::fresnel_schlick::<T>(a.vec3(), a.real())),
    },
    Entry {
        name: "fresnel_schlick_f90",
        module: Module::Brdf,
        args: &[F0, arg("f90", Scalar, Reflectance), COS_VH],
        output: Vec3,
        formula: "f0 + (f90 − f0) (1 − v·h)⁵",
        source: "Schlick 1994",
        tolerance: Tolerance::new(10.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::fresnel_schlick_f90::<T>(a.vec3(), a.real(), a.real())),
    },
    Entry {
        name: "fresnel_schlick_roughness",
        module: Module::Brdf,
        args: &[F0, COS_V, ROUGHNESS],
        output: Vec3,
        formula: "f0 + (max(1 − r, f0) − f0) (1 − n·v)⁵",
        source: "Lagarde 2011, after Karis 2013; not reciprocal, by design",
        tolerance: Tolerance::new(10.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::fresnel_schlick_roughness::<T>(a.vec3(), a.real(), a.roughness())),
    },
    Entry {
        name: "diffuse_lambert",
        module: Module::Brdf,
        args: &[arg("albedo", Vec3, Reflectance)],
        output: Vec3,
        formula: "albedo / π",
        source: "Lambert 1760",
        tolerance: Tolerance::new(2.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::diffuse_lambert::<T>(a.vec3())),
    },
    Entry {
        name: "diffuse_burley",
        module: Module::Brdf,
        args: &[arg("albedo", Vec3, Reflectance), COS_V, COS_L, arg("l_dot_h", Scalar, Cosine), ROUGHNESS],
        output: Vec3,
        formula: "albedo/π · S(n·l) S(n·v), S(x) = 1 + (f90 − 1)(1 − x)⁵, f90 = 0.5 + 2 r (l·h)²",
        source: "Burley 2012",
        tolerance: Tolerance::new(12.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::diffuse_burley::<T>(a.vec3(), a.real(), a.real(), a.real(), a.roughness())),
    },
    Entry {
        name: "specular_cook_torrance",
        module: Module::Brdf,
        args: &[F0, COS_V, COS_L, COS_H, COS_VH, ROUGHNESS],
        output: Vec3,
        formula: "D(α) · G_schlick_ggx(k_direct) · F / (4 n·v n·l)",
        source: "Cook and Torrance 1982; Karis 2013 (the seed renderer's model)",
        tolerance: Tolerance::new(20.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::specular_cook_torrance::<T>(a.vec3(), a.real(), a.real(), a.real(), a.real(), a.roughness())),
    },
    Entry {
        name: "brdf_metallic_roughness",
        module: Module::Brdf,
        args: &[arg("albedo", Vec3, Reflectance), arg("metallic", Scalar, Reflectance), ROUGHNESS, COS_V, COS_L, COS_H, COS_VH],
        output: Vec3,
        formula: "f0 = mix(0.04, albedo, metallic); kd = (1 − F)(1 − metallic); kd · albedo/π + specular",
        source: "Karis 2013 (the seed renderer's model)",
        tolerance: Tolerance::new(16.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => brdf::brdf_metallic_roughness::<T>(a.vec3(), a.real(), a.roughness(), a.real(), a.real(), a.real(), a.real())),
    },
    // ---- color ----
    Entry {
        name: "gamma_to_linear",
        module: Module::Color,
        args: &[C_DISPLAY],
        output: Scalar,
        formula: "c^2.2",
        source: "the seed renderer's display gamma",
        tolerance: Tolerance::new(16.0, 0.0),
        gpu_tolerance: Some(Tolerance::new(48.0, 0.0)),
        eval: eval!(a => color::gamma_to_linear(a.real())),
    },
    Entry {
        name: "linear_to_gamma",
        module: Module::Color,
        args: &[C_DISPLAY],
        output: Scalar,
        formula: "c^(1/2.2)",
        source: "the seed renderer's display gamma",
        tolerance: Tolerance::new(4.0, 0.0),
        gpu_tolerance: Some(Tolerance::new(16.0, 0.0)),
        eval: eval!(a => color::linear_to_gamma(a.real())),
    },
    Entry {
        name: "srgb_to_linear",
        module: Module::Color,
        args: &[C_DISPLAY],
        output: Scalar,
        formula: "c ≤ 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4",
        source: "IEC 61966-2-1",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: Some(Tolerance::new(20.0, 0.0)),
        eval: eval!(a => color::srgb_to_linear(a.real())),
    },
    Entry {
        name: "linear_to_srgb",
        module: Module::Color,
        args: &[C_DISPLAY],
        output: Scalar,
        formula: "c ≤ 0.0031308 ? 12.92 c : 1.055 c^(1/2.4) − 0.055",
        source: "IEC 61966-2-1",
        tolerance: Tolerance::new(12.0, 0.0),
        gpu_tolerance: Some(Tolerance::new(16.0, 0.0)),
        eval: eval!(a => color::linear_to_srgb(a.real())),
    },
    Entry {
        name: "decode_color",
        module: Module::Color,
        args: &[arg("c", Vec3, Display), Arg::option("transfer", Choice(color::TRANSFERS), 0)],
        output: Vec3,
        formula: "per channel: gamma_to_linear | srgb_to_linear | saturate, by transfer",
        source: "the seed renderer (gamma); IEC 61966-2-1 (sRGB)",
        tolerance: Tolerance::new(12.0, 0.0),
        gpu_tolerance: Some(Tolerance::new(48.0, 0.0)),
        eval: eval!(a => color::decode_color::<T>(a.vec3(), a.uint())),
    },
    Entry {
        name: "encode_color",
        module: Module::Color,
        args: &[arg("c", Vec3, Display), Arg::option("transfer", Choice(color::TRANSFERS), 0)],
        output: Vec3,
        formula: "per channel: linear_to_gamma | linear_to_srgb | clamp(c, 0, 1e18), by transfer",
        source: "the seed renderer (gamma); IEC 61966-2-1 (sRGB)",
        tolerance: Tolerance::new(12.0, 0.0),
        gpu_tolerance: Some(Tolerance::new(16.0, 0.0)),
        eval: eval!(a => color::encode_color::<T>(a.vec3(), a.uint())),
    },
    // ---- tonemap ----
    Entry {
        name: "hable",
        module: Module::Tonemap,
        args: &[X_HDR],
        output: Scalar,
        formula: "(x (A x + C B) + D E) / (x (A x + B) + D F) − E/F; A=0.15 B=0.50 C=0.10 D=0.20 E=0.02 F=0.30",
        source: "Hable 2010",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::hable(a.real())),
    },
    Entry {
        name: "uncharted2",
        module: Module::Tonemap,
        args: &[X_HDR],
        output: Scalar,
        formula: "min(hable(2 x) / hable(11.2), 1)",
        source: "Hable 2010 (exposure bias 2, white point 11.2)",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::uncharted2(a.real())),
    },
    Entry {
        name: "aces_narkowicz",
        module: Module::Tonemap,
        args: &[X_HDR],
        output: Scalar,
        formula: "clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)",
        source: "Narkowicz 2015",
        tolerance: Tolerance::new(6.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::aces_narkowicz(a.real())),
    },
    Entry {
        name: "aces_hill",
        module: Module::Tonemap,
        args: &[RGB_HDR],
        output: Vec3,
        formula: "saturate(M_out · RRTAndODTFit(M_in · rgb)), RRTAndODTFit(v) = (v (v + 0.0245786) − 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081)",
        source: "Hill 2016 (BakingLab ACES fit), no exposure boost",
        tolerance: Tolerance::new(16.0, 6e-7),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::aces_hill::<T>(a.vec3())),
    },
    Entry {
        name: "reinhard",
        module: Module::Tonemap,
        args: &[X_HDR],
        output: Scalar,
        formula: "x / (1 + x)",
        source: "Reinhard et al. 2002",
        tolerance: Tolerance::new(2.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::reinhard(a.real())),
    },
    Entry {
        name: "reinhard_extended",
        module: Module::Tonemap,
        args: &[X_HDR, arg("white", Scalar, WhitePoint)],
        output: Scalar,
        formula: "min(x (1 + x / w²) / (1 + x), 1)",
        source: "Reinhard et al. 2002, eq. 4",
        tolerance: Tolerance::new(5.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::reinhard_extended(a.real(), a.real())),
    },
    Entry {
        name: "khr_pbr_neutral",
        module: Module::Tonemap,
        args: &[RGB_HDR],
        output: Vec3,
        formula: "Khronos PBR Neutral: offset f from min(rgb), compression above peak 0.76, desaturation 0.15",
        source: "Khronos PBR Neutral specification 2024",
        tolerance: Tolerance::new(6.0, 2e-7),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::khr_pbr_neutral::<T>(a.vec3())),
    },
    Entry {
        name: "tonemap",
        module: Module::Tonemap,
        args: &[RGB_HDR, Arg::option("tonemapper", Choice(tonemap::TONEMAPPERS), 0)],
        output: Vec3,
        formula: "uncharted2 | aces_narkowicz (per channel) | aces_hill | reinhard (per channel) | khr_pbr_neutral | clamp(rgb, 0, 1e18), by tonemapper",
        source: "Hable 2010; Narkowicz 2015; Hill 2016; Reinhard et al. 2002; Khronos 2024",
        tolerance: Tolerance::new(16.0, 6e-7),
        gpu_tolerance: None,
        eval: eval!(a => tonemap::tonemap::<T>(a.vec3(), a.uint())),
    },
    // ---- ibl ----
    Entry {
        name: "hammersley",
        module: Module::Ibl,
        args: &[arg("i", Uint, SampleIndex), arg("n", Uint, SampleCount)],
        output: Vec2,
        formula: "(i / n, radical_inverse_base2(i))",
        source: "Hammersley 1964; Dammertz 2012",
        tolerance: Tolerance::new(1.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::hammersley::<T>(a.uint(), a.uint())),
    },
    Entry {
        name: "importance_sample_ggx",
        module: Module::Ibl,
        args: &[arg("xi", Vec2, UnitInterval), ALPHA],
        output: Vec3,
        formula: "φ = 2π ξ.x, cos²θ = (1 − ξ.y) / (1 + (α² − 1) ξ.y); (sinθ cosφ, sinθ sinφ, cosθ)",
        source: "Walter et al. 2007; Karis 2013",
        tolerance: Tolerance::new(8.0, 6e-7),
        gpu_tolerance: None,
        eval: eval!(a => ibl::importance_sample_ggx::<T>(a.vec2(), a.alpha())),
    },
    Entry {
        name: "importance_sample_ggx_visible",
        module: Module::Ibl,
        args: &[arg("xi", Vec2, UnitInterval), arg("v", Vec3, Direction), ALPHA],
        output: Vec3,
        formula: "h = unstretch(wi + uniform point on the cap z ≥ −wi.z), wi = normalize(α v.x, α v.y, v.z); density G1(v) max(0, v·h) D(h) / (n·v)",
        source: "Heitz 2018; Dupuy and Benyoub 2023",
        tolerance: Tolerance::new(8.0, 6e-5),
        gpu_tolerance: None,
        eval: eval!(a => ibl::importance_sample_ggx_visible::<T>(a.vec2(), a.vec3(), a.alpha())),
    },
    Entry {
        name: "dfg",
        module: Module::Ibl,
        args: &[
            COS_V,
            ROUGHNESS,
            Arg::option("model", Choice(DFG_MODEL_NAMES), 0),
            Arg::option("samples", SampleCount, ibl::DFG_DEFAULT_SAMPLES),
        ],
        output: Vec2,
        formula: "(scale, bias) = ∫ ((1 − F_c), F_c) f/F cos θ_l dω, F_c = (1 − v·h)⁵, by GGX visible-normal importance sampling",
        source: "Karis 2013",
        tolerance: Tolerance::new(64.0, 2e-5),
        gpu_tolerance: None,
        eval: eval!(a => ibl::dfg::<T>(a.real(), a.roughness(), a.dfg_model(), a.uint())),
    },
    Entry {
        name: "roughness_to_lod",
        module: Module::Ibl,
        args: &[ROUGHNESS, arg("levels", Uint, MipLevels)],
        output: Scalar,
        formula: "r · (levels − 1)",
        source: "the baker's and the reader's one mapping; Karis 2013",
        tolerance: Tolerance::new(1.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::roughness_to_lod(a.roughness(), a.uint())),
    },
    Entry {
        name: "specular_ibl",
        module: Module::Ibl,
        args: &[arg("prefiltered", Vec3, Radiance), F0, COS_V, ROUGHNESS, arg("dfg", Vec2, Reflectance)],
        output: Vec3,
        formula: "prefiltered · (F_r · scale + bias), F_r = fresnel_schlick_roughness(f0, n·v, r)",
        source: "Karis 2013",
        tolerance: Tolerance::new(16.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::specular_ibl::<T>(a.vec3(), a.vec3(), a.real(), a.roughness(), a.vec2())),
    },
    Entry {
        name: "multiscatter_ibl",
        module: Module::Ibl,
        args: &[F0, arg("dfg", Vec2, Reflectance)],
        output: Vec3,
        formula: "FssEss + Ems · FssEss · Favg / (1 − Favg · Ems); FssEss = f0 · scale + bias, Ems = 1 − (scale + bias), Favg = f0 + (1 − f0)/21",
        source: "Fdez-Agüera 2019",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::multiscatter_ibl::<T>(a.vec3(), a.vec2())),
    },
    Entry {
        name: "energy_compensation",
        module: Module::Ibl,
        args: &[F0, arg("e", Scalar, Reflectance)],
        output: Vec3,
        formula: "1 + f0 (1/E − 1), E = scale + bias",
        source: "Kulla and Conty 2017; Filament",
        tolerance: Tolerance::new(8.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::energy_compensation::<T>(a.vec3(), a.real())),
    },
    Entry {
        name: "dfg_lut_uv",
        module: Module::Ibl,
        args: &[COS_V, ROUGHNESS],
        output: Vec2,
        formula: "(n·v, r): texel centres at (i + 0.5)/N, linear filtering, clamp to edge",
        source: "SPEC.md LUT layout",
        tolerance: Tolerance::new(0.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::dfg_lut_uv::<T>(a.real(), a.roughness())),
    },
    Entry {
        name: "sh9_irradiance",
        module: Module::Ibl,
        args: &[arg("n", Vec3, Direction), SH[0], SH[1], SH[2], SH[3], SH[4], SH[5], SH[6], SH[7], SH[8]],
        output: Vec3,
        formula: "Σ Â_l L_lm Y_lm(n), Â = (π, 2π/3, π/4), real SH to l = 2",
        source: "Ramamoorthi and Hanrahan 2001",
        tolerance: Tolerance::new(12.0, 2e-6),
        gpu_tolerance: None,
        eval: eval!(a => ibl::sh9_irradiance::<T>(a.vec3(), a.vec3(), a.vec3(), a.vec3(), a.vec3(), a.vec3(), a.vec3(), a.vec3(), a.vec3(), a.vec3())),
    },
    Entry {
        name: "diffuse_ibl",
        module: Module::Ibl,
        args: &[arg("albedo", Vec3, Reflectance), arg("irradiance", Vec3, Radiance)],
        output: Vec3,
        formula: "albedo · E / π",
        source: "Lambert; Ramamoorthi and Hanrahan 2001",
        tolerance: Tolerance::new(3.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => ibl::diffuse_ibl::<T>(a.vec3(), a.vec3())),
    },
    // ---- normal ----
    Entry {
        name: "perturb_normal",
        module: Module::Normal,
        args: &[
            arg("n", Vec3, Direction),
            arg("dp_dx", Vec3, Derivative),
            arg("dp_dy", Vec3, Derivative),
            arg("duv_dx", Vec2, Derivative),
            arg("duv_dy", Vec2, Derivative),
            arg("texel", Vec3, Reflectance),
            Arg::option("green", Choice(normal::GREEN_CONVENTIONS), 0),
        ],
        output: Vec3,
        formula: "normalize(T m.x + B m.y + n m.z), m = 2 texel − 1; T, B the cotangent frame of (dp, duv) scaled by 1/√max(|T|², |B|²)",
        source: "Schüler 2013",
        tolerance: Tolerance::new(16.0, 1e-5),
        gpu_tolerance: None,
        eval: eval!(a => normal::perturb_normal::<T>(a.vec3(), a.vec3(), a.vec3(), a.vec2(), a.vec2(), a.vec3(), a.uint())),
    },
    Entry {
        name: "perturb_normal_tangent",
        module: Module::Normal,
        args: &[
            arg("n", Vec3, Direction),
            arg("tangent", Vec3, Derivative),
            arg("w", Scalar, Derivative),
            arg("texel", Vec3, Reflectance),
            Arg::option("green", Choice(normal::GREEN_CONVENTIONS), 0),
        ],
        output: Vec3,
        formula: "normalize(t m.x + w (n × t) m.y + n m.z), t = normalize(tangent − n (n·tangent)), m = 2 texel − 1",
        source: "glTF 2.0 tangent space; Mikkelsen 2008",
        tolerance: Tolerance::new(16.0, 2e-4),
        gpu_tolerance: None,
        eval: eval!(a => normal::perturb_normal_tangent::<T>(a.vec3(), a.vec3(), a.real(), a.vec3(), a.uint())),
    },
    // ---- light ----
    Entry {
        name: "distance_falloff",
        module: Module::Light,
        args: &[arg("distance", Scalar, Distance), arg("radius", Scalar, Distance)],
        output: Scalar,
        formula: "saturate(1 − (d/r)⁴)² / (d² + 1)",
        source: "Karis 2013",
        tolerance: Tolerance::new(12.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => light::distance_falloff(a.real(), a.real())),
    },
    Entry {
        name: "spot_falloff",
        module: Module::Light,
        args: &[arg("cos_theta", Scalar, SignedCosine), arg("cos_outer", Scalar, SignedCosine), arg("cos_inner", Scalar, SignedCosine)],
        output: Scalar,
        formula: "t², t = saturate((cos θ − cos_outer) / (cos_inner − cos_outer))",
        source: "Lagarde and de Rousiers 2014",
        tolerance: Tolerance::new(8.0, 1e-6),
        gpu_tolerance: None,
        eval: eval!(a => light::spot_falloff(a.real(), a.real(), a.real())),
    },
    // ---- material ----
    Entry {
        name: "metallic_roughness_from_packed",
        module: Module::Material,
        args: &[arg("texel", Vec3, Reflectance)],
        output: Vec2,
        formula: "(saturate(texel.b), saturate(texel.g)) = (metallic, roughness)",
        source: "glTF 2.0 metallicRoughnessTexture",
        tolerance: Tolerance::new(0.0, 0.0),
        gpu_tolerance: None,
        eval: eval!(a => material::metallic_roughness_from_packed::<T>(a.vec3())),
    },
    // ---- shade ----
    Entry {
        name: "display_color",
        module: Module::Shade,
        args: &[RGB_HDR, Arg::option("tonemapper", Choice(tonemap::TONEMAPPERS), 0), Arg::option("transfer", Choice(color::TRANSFERS), 0)],
        output: Vec3,
        formula: "encode_color(tonemap(rgb, tonemapper), transfer)",
        source: "the seed renderer (Uncharted 2, gamma 2.2)",
        // The absolute bound: aces_hill and khr_pbr_neutral err by up to 6e-7 near 0, which
        // the display curve's slope there (c^(1/2.2) is steep near 0) multiplies; 1M random
        // inputs reached 6.5e-7 (aces-hill, gamma), far below an 8-bit step (2e-3).
        tolerance: Tolerance::new(24.0, 1e-5),
        gpu_tolerance: Some(Tolerance::new(48.0, 1e-5)),
        eval: eval!(a => shade::display_color::<T>(a.vec3(), a.uint(), a.uint())),
    },
    // ---- blend ----
    Entry {
        name: "blend_over",
        module: Module::Blend,
        args: &[arg("src", Vec3, Reflectance), arg("src_alpha", Scalar, Reflectance), arg("dst", Vec3, Reflectance)],
        output: Vec3,
        formula: "src a + dst (1 − a)  (SrcAlpha, OneMinusSrcAlpha)",
        source: "Porter and Duff 1984",
        tolerance: Tolerance::new(4.0, 1e-7),
        gpu_tolerance: None,
        eval: eval!(a => blend::blend_over::<T>(a.vec3(), a.real(), a.vec3())),
    },
    Entry {
        name: "blend_premultiplied",
        module: Module::Blend,
        args: &[arg("src", Vec3, Reflectance), arg("src_alpha", Scalar, Reflectance), arg("dst", Vec3, Reflectance)],
        output: Vec3,
        formula: "src + dst (1 − a)  (One, OneMinusSrcAlpha)",
        source: "Porter and Duff 1984",
        tolerance: Tolerance::new(4.0, 1e-7),
        gpu_tolerance: None,
        eval: eval!(a => blend::blend_premultiplied::<T>(a.vec3(), a.real(), a.vec3())),
    },
    Entry {
        name: "blend_over_alpha",
        module: Module::Blend,
        args: &[arg("src_alpha", Scalar, Reflectance), arg("dst_alpha", Scalar, Reflectance)],
        output: Scalar,
        formula: "a + d (1 − a)  (alpha: One, OneMinusSrcAlpha)",
        source: "Porter and Duff 1984",
        tolerance: Tolerance::new(4.0, 1e-7),
        gpu_tolerance: None,
        eval: eval!(a => blend::blend_over_alpha(a.real(), a.real())),
    },
];

/// The entry of this name.
pub fn find(name: &str) -> Result<&'static Entry, InputError> {
    CATALOGUE
        .iter()
        .find(|e| e.name == name)
        .ok_or_else(|| InputError::UnknownFunction {
            name: name.to_string(),
        })
}

/// Every entry's name, in catalogue order.
pub fn names() -> Vec<&'static str> {
    CATALOGUE.iter().map(|e| e.name).collect()
}

fn describe_arg(a: &Arg) -> String {
    match (a.default, a.domain) {
        (Some(d), Domain::Choice(names)) => format!(
            "--{} {} (default {})",
            a.name,
            names.join("|"),
            names[d as usize]
        ),
        (Some(d), _) => format!("--{} N (default {d})", a.name),
        (None, _) if a.shape == Shape::Scalar => format!("{}: {}", a.name, a.domain.word()),
        (None, _) => format!("{}: {} {}", a.name, a.shape.word(), a.domain.word()),
    }
}

/// The text of `refshade list`: each function with its arguments, result, formula and source.
pub fn listing() -> String {
    let mut out = String::new();
    for e in CATALOGUE {
        let args: Vec<String> = e.args.iter().map(describe_arg).collect();
        out.push_str(&format!(
            "{}({}) -> {}   [{}]\n",
            e.name,
            args.join(", "),
            e.output.word(),
            e.module.name()
        ));
        out.push_str(&format!("    = {}\n    source: {}\n", e.formula, e.source));
    }
    out
}

/// The catalogue as the Markdown table that README.md carries (a test keeps them equal).
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| function | module | arguments | result | formula | source | f32 bound | GPU bound |\n|---|---|---|---|---|---|---|---|\n",
    );
    for e in CATALOGUE {
        let args: Vec<String> = e.args.iter().map(describe_arg).collect();
        let describe = |t: Tolerance| {
            if t.abs > 0.0 {
                format!("{} ulp or {:e} abs", t.ulp, t.abs)
            } else {
                format!("{} ulp", t.ulp)
            }
        };
        let bound = describe(e.tolerance);
        let gpu_bound = e.gpu_tolerance.map_or_else(|| "same".to_string(), describe);
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
            e.name,
            e.module.name(),
            // Escaped so that rustdoc (README.md is the crate's page) does not read [0,1] as a
            // link.
            args.join(", ")
                .replace('|', "\\|")
                .replace('[', "\\[")
                .replace(']', "\\]"),
            e.output.word(),
            e.formula.replace('|', "\\|"),
            e.source,
            bound,
            gpu_bound
        ));
    }
    out
}
