//! How a function enters the catalogue: `catalogue!` wraps its declaration in
//! `src/<module>.rs`, and derives its [`Entry`](super::Entry) (names, shapes, the `eval`
//! adapter) from the signature, so that the two cannot disagree.
//!
//! ```text
//! catalogue! {
//!     module: Brdf;
//!
//!     /// What the function is, its clamps and why its form was chosen.
//!     #[entry(formula = "α² / (π ((n·h)² (α² − 1) + 1)²)",
//!             source = "Trowbridge-Reitz 1975; Walter et al. 2007", tolerance = Tolerance::ulp(8.0))]
//!     #[inline]
//!     pub fn d_ggx<T: Real>(#[Cosine] n_dot_h: T, #[Alpha] alpha: Alpha<T>) -> T { ... }
//! }
//! ```
//!
//! Each argument carries its [`Domain`](super::Domain) as an attribute: `#[Cosine]` for a
//! positional argument, `#[option(SampleCount, 1024)]` for a `u32` given as `--name N` with
//! a default, `#[choice]` for a [`Choice`](crate::choice::Choice) enum given as `--name
//! NAME`. The argument's shape comes from its Rust type through [`Slot`]. An optional
//! `gpu_tolerance = ...` follows `tolerance` where WGSL's `pow` needs a wider bound.

use super::Shape;
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};

/// A Rust type that a catalogue argument or result can have, and how it is read from the
/// flattened argument slices.
pub trait Slot<T: Real>: Sized {
    /// Its WGSL shape.
    const SHAPE: Shape;
    /// The next value of this type.
    fn read(reader: &mut Reader<'_, T>) -> Self;
}

/// Sequential reader of flattened arguments: reals (scalars and vector components) and
/// `u32`s, each in argument order.
#[derive(Debug)]
pub struct Reader<'a, T> {
    reals: &'a [T],
    uints: &'a [u32],
    next_real: usize,
    next_uint: usize,
}

impl<'a, T: Real> Reader<'a, T> {
    /// A reader at the start of both slices.
    pub fn new(reals: &'a [T], uints: &'a [u32]) -> Self {
        Reader {
            reals,
            uints,
            next_real: 0,
            next_uint: 0,
        }
    }

    /// The next real. Panics past the end (the slot counts are checked before a call).
    pub fn real(&mut self) -> T {
        self.next_real += 1;
        self.reals[self.next_real - 1]
    }

    /// The next `u32`. Panics past the end.
    pub fn uint(&mut self) -> u32 {
        self.next_uint += 1;
        self.uints[self.next_uint - 1]
    }

    /// True once every value has been read.
    pub fn is_exhausted(&self) -> bool {
        self.next_real == self.reals.len() && self.next_uint == self.uints.len()
    }
}

impl<T: Real> Slot<T> for T {
    const SHAPE: Shape = Shape::Scalar;
    fn read(reader: &mut Reader<'_, T>) -> T {
        reader.real()
    }
}

impl<T: Real> Slot<T> for Alpha<T> {
    const SHAPE: Shape = Shape::Scalar;
    fn read(reader: &mut Reader<'_, T>) -> Self {
        Alpha(reader.real())
    }
}

impl<T: Real> Slot<T> for Roughness<T> {
    const SHAPE: Shape = Shape::Scalar;
    fn read(reader: &mut Reader<'_, T>) -> Self {
        Roughness(reader.real())
    }
}

impl<T: Real> Slot<T> for u32 {
    const SHAPE: Shape = Shape::Uint;
    fn read(reader: &mut Reader<'_, T>) -> u32 {
        reader.uint()
    }
}

macro_rules! vector_slots {
    ($t:ty, $vec2:ty, $vec3:ty) => {
        impl Slot<$t> for $vec2 {
            const SHAPE: Shape = Shape::Vec2;
            fn read(reader: &mut Reader<'_, $t>) -> Self {
                let x = reader.real();
                <$vec2 as Vector2<$t>>::new(x, reader.real())
            }
        }

        impl Slot<$t> for $vec3 {
            const SHAPE: Shape = Shape::Vec3;
            fn read(reader: &mut Reader<'_, $t>) -> Self {
                let (x, y) = (reader.real(), reader.real());
                <$vec3 as Vector3<$t>>::new(x, y, reader.real())
            }
        }
    };
}

vector_slots!(f32, glam::Vec2, glam::Vec3);
vector_slots!(f64, glam::DVec2, glam::DVec3);

/// The [`Arg`](super::Arg) of one declared argument.
macro_rules! catalogue_arg {
    ($name:ident, $ty:ty, option($domain:expr, $default:expr)) => {
        $crate::catalogue::declare::catalogue_arg!(@make $name, $ty, $domain, Some($default))
    };
    ($name:ident, $ty:ty, choice) => {
        $crate::catalogue::declare::catalogue_arg!(@make $name, $ty, Choice(<$ty>::NAMES), Some(0))
    };
    ($name:ident, $ty:ty, $domain:expr) => {
        $crate::catalogue::declare::catalogue_arg!(@make $name, $ty, $domain, None)
    };
    (@make $name:ident, $ty:ty, $domain:expr, $default:expr) => {
        $crate::catalogue::Arg {
            name: stringify!($name),
            shape: <$ty as $crate::catalogue::Slot<T>>::SHAPE,
            domain: {
                #[allow(unused_imports)]
                use $crate::catalogue::Domain::*;
                $domain
            },
            default: $default,
            narrowed: None,
        }
    };
}

macro_rules! catalogue_option {
    () => {
        None
    };
    ($e:expr) => {
        Some($e)
    };
}

/// Declares a module's catalogue functions and derives their entries (`Declared::ENTRIES`,
/// in declaration order). Other items may stand between them and pass through unchanged.
macro_rules! catalogue {
    (module: $module:ident; $($items:tt)*) => {
        $crate::catalogue::declare::catalogue!(@munch $module [] $($items)*);
    };
    (
        @munch $module:ident [$($done:tt)*]
        $(#[doc = $doc:expr])*
        #[entry(
            formula = $formula:literal,
            source = $source:literal,
            tolerance = $tolerance:expr
            $(, gpu_tolerance = $gpu_tolerance:expr)?
            $(,)?
        )]
        $(#[$attr:meta])*
        pub fn $name:ident<T: Real>(
            $( #[$($domain:tt)+] $arg:ident : $ty:ty ),* $(,)?
        ) -> $ret:ty $body:block
        $($rest:tt)*
    ) => {
        $(#[doc = $doc])*
        #[doc = ""]
        #[doc = concat!("Formula: `", $formula, "`.")]
        #[doc = ""]
        #[doc = concat!("Source: ", $source, ".")]
        $(#[$attr])*
        pub fn $name<T: Real>($($arg: $ty),*) -> $ret $body

        $crate::catalogue::declare::catalogue!(
            @munch $module
            [$($done)* {
                $name [$( [$($domain)+] $arg : $ty ),*] $ret;
                $formula; $source; $tolerance; [$($gpu_tolerance)?]
            }]
            $($rest)*
        );
    };
    (
        @munch $module:ident [$({
            $name:ident [$( [$($domain:tt)+] $arg:ident : $ty:ty ),*] $ret:ty;
            $formula:literal; $source:literal; $tolerance:expr; [$($gpu_tolerance:expr)?]
        })*]
    ) => {
        /// This module's catalogue entries, derived from the declarations above.
        #[doc(hidden)]
        pub(crate) struct Declared<T>(core::marker::PhantomData<T>);

        impl<T: Real> Declared<T>
        where
            T::Vec2: $crate::catalogue::Slot<T>,
            T::Vec3: $crate::catalogue::Slot<T>,
        {
            pub(crate) const ENTRIES: &'static [$crate::catalogue::Entry] = &[$(
                $crate::catalogue::Entry {
                    name: stringify!($name),
                    module: $crate::wgsl::Module::$module,
                    args: &[$( $crate::catalogue::declare::catalogue_arg!($arg, $ty, $($domain)+) ),*],
                    output: <$ret as $crate::catalogue::Slot<T>>::SHAPE,
                    formula: $formula,
                    source: $source,
                    tolerance: {
                        #[allow(unused_imports)]
                        use $crate::catalogue::Tolerance;
                        $tolerance
                    },
                    gpu_tolerance: {
                        #[allow(unused_imports)]
                        use $crate::catalogue::Tolerance;
                        $crate::catalogue::declare::catalogue_option!($($gpu_tolerance)?)
                    },
                    eval: {
                        fn generic<T: Real>(reals: &[T], uints: &[u32]) -> [T; 3]
                        where
                            T::Vec2: $crate::catalogue::Slot<T>,
                            T::Vec3: $crate::catalogue::Slot<T>,
                        {
                            let mut reader = $crate::catalogue::Reader::new(reals, uints);
                            $( let $arg = <$ty as $crate::catalogue::Slot<T>>::read(&mut reader); )*
                            debug_assert!(
                                reader.is_exhausted(),
                                "the evaluation must read every declared argument"
                            );
                            $crate::real::Components::components($name::<T>($($arg),*))
                        }
                        $crate::catalogue::Eval::new(generic::<f32>, generic::<f64>)
                    },
                }
            ),*];
        }
    };
    (@munch $module:ident [$($done:tt)*] $item:item $($rest:tt)*) => {
        $item
        $crate::catalogue::declare::catalogue!(@munch $module [$($done)*] $($rest)*);
    };
}

pub(crate) use {catalogue, catalogue_arg, catalogue_option};
