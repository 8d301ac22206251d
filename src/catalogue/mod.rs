//! The catalogue: one table that names every function, its arguments, its two evaluations,
//! its WGSL twin and its accuracy bound.
//!
//! `refshade eval` and `refshade list`, the accuracy, hostile-input and twin tests, and the
//! GPU harness all read [`CATALOGUE`]. Its entries are not written here: each is derived from
//! the function's declaration in `src/<module>.rs` (see the `declare` module), so that a
//! signature and its entry cannot disagree. Arguments are flattened: scalars and vector
//! components go, in order, into a slice of reals; `u32` arguments into a slice of integers.

use core::fmt;

use crate::real::Real;
use crate::wgsl::Module;

pub(crate) mod declare;
mod defects;
mod domain;
mod present;

pub use declare::{Reader, Slot};
pub use defects::{
    defects_for, AdapterId, Drivers, KnownDefect, KNOWN_DEFECTS, LLVMPIPE_LOOP_LIMIT,
};
pub use domain::{Arg, Domain, NarrowError, Shape};
pub use present::{listing, markdown_table};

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

    /// A bound of `ulp` ULPs alone.
    pub const fn ulp(ulp: f64) -> Tolerance {
        Tolerance { ulp, abs: 0.0 }
    }

    /// The bound on the mean signed error over a domain, as a share of this tolerance (the
    /// bias verdict, [`crate::measure::Stats::bias`]): a quarter, and never under 2 ULPs'
    /// worth, since rounding one constant to `f32` can shift every result by half an ULP.
    /// A constant that is off by a part in a million shifts results by 8 to 17 ULPs, inside
    /// many ULP bounds but not this one.
    pub fn bias(&self) -> f64 {
        if self.ulp > 0.0 {
            (2.0 / self.ulp).clamp(0.25, 1.0)
        } else {
            1.0
        }
    }

    /// Whether an error of `ulp` ULPs and `abs` absolute is within the bound.
    pub fn admits(&self, ulp: f64, abs: f64) -> bool {
        ulp <= self.ulp || abs <= self.abs
    }
}

type EvalFn<T> = fn(&[T], &[u32]) -> [T; 3];

/// The two evaluations of one function, made from one generic body by its declaration.
#[derive(Clone, Copy)]
pub struct Eval {
    f32: EvalFn<f32>,
    f64: EvalFn<f64>,
}

impl Eval {
    /// The pair; only declarations make them.
    pub(crate) const fn new(f32: EvalFn<f32>, f64: EvalFn<f64>) -> Eval {
        Eval { f32, f64 }
    }
}

/// One function of the catalogue.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The name in Rust, WGSL, docs/SPEC.md and `refshade eval`.
    pub name: &'static str,
    /// The module that holds it (`src/<module>.rs`, `shaders/<module>.wgsl`).
    pub module: Module,
    /// Its arguments, in order.
    pub args: &'static [Arg],
    /// Its result's type.
    pub output: Shape,
    /// The formula, as docs/SPEC.md writes it.
    pub formula: &'static str,
    /// Where the formula comes from.
    pub source: &'static str,
    /// The bound on `f32` against `f64` that the accuracy test asserts.
    pub tolerance: Tolerance,
    /// A wider bound for the WGSL twin on a GPU, where WGSL lets `pow` (and `exp2`, `log2`)
    /// be less accurate than the CPU's libm; `None`: the same as `tolerance`.
    pub gpu_tolerance: Option<Tolerance>,
    pub(crate) eval: Eval,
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

    /// The bound the GPU parity harness holds the WGSL twin to.
    pub fn gpu_bound(&self) -> Tolerance {
        self.gpu_tolerance.unwrap_or(self.tolerance)
    }

    /// The WGSL parameter list, `a: f32, b: vec3<f32>`.
    pub fn wgsl_params(&self) -> String {
        let args: Vec<String> = self
            .args
            .iter()
            .map(|a| format!("{}: {}", a.name, a.shape.wgsl()))
            .collect();
        args.join(", ")
    }

    /// The WGSL signature, `fn name(a: f32, ...) -> f32`.
    pub fn wgsl_signature(&self) -> String {
        format!(
            "fn {}({}) -> {}",
            self.name,
            self.wgsl_params(),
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
}

/// Every module's declared entries, in catalogue order.
const PARTS: &[&[Entry]] = &[
    crate::brdf::Declared::<f64>::ENTRIES,
    crate::fresnel::Declared::<f64>::ENTRIES,
    crate::anisotropy::Declared::<f64>::ENTRIES,
    crate::clearcoat::Declared::<f64>::ENTRIES,
    crate::sheen::Declared::<f64>::ENTRIES,
    crate::transmission::Declared::<f64>::ENTRIES,
    crate::iridescence::Declared::<f64>::ENTRIES,
    crate::color::Declared::<f64>::ENTRIES,
    crate::tonemap::Declared::<f64>::ENTRIES,
    crate::ibl::Declared::<f64>::ENTRIES,
    crate::normal::Declared::<f64>::ENTRIES,
    crate::light::Declared::<f64>::ENTRIES,
    crate::material::Declared::<f64>::ENTRIES,
    crate::shade::Declared::<f64>::ENTRIES,
    crate::blend::Declared::<f64>::ENTRIES,
];

const LEN: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < PARTS.len() {
        n += PARTS[i].len();
        i += 1;
    }
    n
};

static TABLE: [Entry; LEN] = {
    let mut out = [PARTS[0][0]; LEN];
    let (mut k, mut i) = (0, 0);
    while i < PARTS.len() {
        let mut j = 0;
        while j < PARTS[i].len() {
            out[k] = PARTS[i][j];
            k += 1;
            j += 1;
        }
        i += 1;
    }
    out
};

/// Every function of refshade, module by module in [`Module::ALL`]'s order of the
/// declarations, each module's in declaration order.
pub static CATALOGUE: &[Entry] = &TABLE;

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

/// Why a catalogue call could not be made. Each message is one line that says what was
/// expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InputError {
    /// No catalogue function has this name.
    UnknownFunction {
        /// The name given.
        name: String,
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
