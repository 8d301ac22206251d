//! Choices: the enums that a WGSL twin receives as a `u32` code (tone mapper, transfer,
//! normal-map convention, light kind, DFG model), and the other named choices whose words
//! the command line prints and reads (the LUT audit's layouts).
//!
//! Each is declared once with `choice!`: its variants in code order, each
//! with the name the command line and the catalogue use. The code is the variant's
//! discriminant (`#[repr(u32)]`), so Rust and WGSL agree on it by construction; what a WGSL
//! `switch` does with a code past the last variant is the declared fallback.

/// An enum passed to WGSL as a `u32` code.
pub trait Choice: Copy + Eq + core::fmt::Debug + Send + Sync + 'static {
    /// Every variant, in code order.
    const ALL: &'static [Self];
    /// Every variant's name, in code order.
    const NAMES: &'static [&'static str];

    /// The variant's name, as the command line and the catalogue spell it.
    fn name(self) -> &'static str;

    /// The `u32` code a WGSL twin receives.
    fn code(self) -> u32;

    /// The variant of a code, if it names one.
    fn from_code(code: u32) -> Option<Self>;

    /// The variant of this name, if any.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == name)
    }
}

/// Declares a [`Choice`] enum: `choice! { /// doc  pub enum Name (past the last: Variant) {
/// /// doc  Variant = "name", ... } }`. The first variant is the default. With `(past the
/// last: Variant)`, the enum can be a catalogue argument: a code past the last variant reads
/// as `Variant`, the case the WGSL twin's `switch` takes for it.
macro_rules! choice {
    (
        $(#[$meta:meta])*
        pub enum $name:ident $((past the last: $fallback:ident))? {
            $( $(#[$vmeta:meta])* $variant:ident = $word:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u32)]
        pub enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every variant, in code order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];
            /// Every variant's name, in code order.
            pub const NAMES: &'static [&'static str] = &[$($word),+];

            /// The variant's name, as the command line and the catalogue spell it.
            pub const fn name(self) -> &'static str {
                Self::NAMES[self as usize]
            }

            /// The `u32` code a WGSL twin receives.
            pub const fn code(self) -> u32 {
                self as u32
            }

            /// The variant of a code, if it names one.
            pub const fn from_code(code: u32) -> Option<$name> {
                if (code as usize) < Self::ALL.len() {
                    Some(Self::ALL[code as usize])
                } else {
                    None
                }
            }

        }

        impl Default for $name {
            fn default() -> $name {
                Self::ALL[0]
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl $crate::choice::Choice for $name {
            const ALL: &'static [$name] = $name::ALL;
            const NAMES: &'static [&'static str] = $name::NAMES;
            fn name(self) -> &'static str {
                $name::name(self)
            }
            fn code(self) -> u32 {
                $name::code(self)
            }
            fn from_code(code: u32) -> Option<$name> {
                $name::from_code(code)
            }
        }

        $(
            impl<T: $crate::Real> $crate::catalogue::Slot<T> for $name {
                const SHAPE: $crate::catalogue::Shape = $crate::catalogue::Shape::Uint;
                fn read(reader: &mut $crate::catalogue::Reader<'_, T>) -> $name {
                    $name::from_code(reader.uint()).unwrap_or($name::$fallback)
                }
            }
        )?
    };
}

pub(crate) use choice;
