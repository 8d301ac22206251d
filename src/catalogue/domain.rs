//! The schema of a catalogue argument: its WGSL shape, its domain (the interval over which
//! accuracy is measured, its edge cases and the hostile values it must survive), and the
//! argument itself.

use crate::brdf::{ALPHA_FLOOR, MIN_SHADE_ROUGHNESS};
use crate::ibl;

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

    /// The word used by `refshade list`.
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
    /// An index of refraction against air, `[1, ∞)`; measured over `[1, 3]` (water 1.33,
    /// glass 1.5, diamond 2.42).
    Ior,
    /// A ratio of indices of refraction, far medium over incident, or the real part of a
    /// metal's complex index, `(0, ∞)`; measured over `[0.05, 5]` (silver's n is 0.05 to 0.2
    /// in the visible, glass seen from inside 1/1.5).
    RelativeIor,
    /// A conductor's extinction coefficient k, `[0, ∞)`; measured over `[0, 10]` (metals in
    /// the visible, aluminium's k reaching 8).
    Extinction,
    /// A non-negative factor or colour that may pass 1 (KHR_materials_specular's colour),
    /// `[0, ∞)`; measured over `[0, 8]`.
    Factor,
    /// A length in nanometres, a thin film's thickness or an optical path difference,
    /// `[0, ∞)`; measured over `[0, 2400]` (KHR_materials_iridescence's default range is
    /// 100 to 400 nm; past a few micrometres the film's colours have averaged away).
    Nanometres,
    /// A phase shift in radians, `[0, ∞)`; measured over `[0, 4π]` (two reflections' shifts
    /// of 0 or π each, doubled for the second order).
    Phase,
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
            Domain::Ior => (1.0, 3.0),
            Domain::RelativeIor => (0.05, 5.0),
            Domain::Extinction => (0.0, 10.0),
            Domain::Factor => (0.0, 8.0),
            Domain::Nanometres => (0.0, 2400.0),
            Domain::Phase => (0.0, 4.0 * core::f64::consts::PI),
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

    /// The edge cases of this domain that lie inside it (docs/SPEC.md's hostile table, in part).
    pub fn edges(self) -> &'static [f64] {
        match self {
            Domain::Cosine => &[0.0, 1e-6, 0.5, 1.0],
            Domain::Roughness => &[0.0, 1e-4, MIN_SHADE_ROUGHNESS, 1.0],
            Domain::Alpha => &[
                0.0,
                ALPHA_FLOOR,
                MIN_SHADE_ROUGHNESS * MIN_SHADE_ROUGHNESS,
                1.0,
            ],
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
            Domain::Ior => &[1.0, 1.0 + 1e-6, 1.33, 1.5, 2.42, 3.0],
            // Through 1 (no interface) and the glass interface seen from both sides.
            Domain::RelativeIor => &[0.05, 1.0 / 1.5, 1.0 - 1e-6, 1.0, 1.0 + 1e-6, 1.5, 5.0],
            Domain::Extinction => &[0.0, 1e-3, 1.0, 3.5, 10.0],
            // 25 times glass's f0 of 0.04 is 1, where the specular colour's min(·, 1) binds.
            Domain::Factor => &[0.0, 1.0, 8.0],
            // 100 and 400 bound the extension's default thickness range.
            Domain::Nanometres => &[0.0, 1e-3, 100.0, 400.0, 1200.0, 2400.0],
            Domain::Phase => &[
                0.0,
                core::f64::consts::PI,
                2.0 * core::f64::consts::PI,
                4.0 * core::f64::consts::PI,
            ],
            Domain::SampleIndex => &[0.0, 1.0, 4095.0],
            // The default 1,024, non-powers of two, and past lavapipe's 65,535 loop iterations.
            Domain::SampleCount => &[1.0, 2.0, 3.0, 100.0, 1000.0, 1024.0, 4096.0, 100_000.0],
            Domain::Choice(_) => &[0.0, 1.0],
        }
    }

    /// Values outside the domain, or at its numerical limits, that every function must
    /// survive: out-of-range (±2) and just-past-one cosines, NaN, ±∞ and 1e30, and for
    /// magnitudes 1e19, past the radiance cap.
    pub fn hostile(self) -> &'static [f64] {
        match self {
            Domain::SampleIndex | Domain::SampleCount | Domain::Choice(_) => {
                &[0.0, 1.0, 4_294_967_295.0]
            }
            // A direction or derivative past 1e18 is ill-conditioned in f32 (products of two
            // such vectors overflow), so only 1e30, which the check exempts, stands for them.
            Domain::Direction | Domain::Derivative => &[
                -1e-3,
                0.0,
                1e-6,
                1.0,
                1.0 + f32::EPSILON as f64,
                -1.0,
                2.0,
                -2.0,
                1e30,
                -1e30,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
            ],
            // 1e19 is past the 1e18 cap of radiance and SH coefficients with a square that is
            // still a finite f32: the cap itself is checked, not only its finiteness.
            _ => &[
                -1e-3,
                0.0,
                1e-6,
                1.0,
                1.0 + f32::EPSILON as f64,
                -1.0,
                2.0,
                -2.0,
                1e19,
                1e30,
                -1e30,
                // Near the largest f32 and f64 magnitudes: a product with any factor above 1
                // overflows.
                3e38,
                -3e38,
                1e308,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
            ],
        }
    }

    /// The word used by `refshade list`.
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
            Domain::Ior => "ior >= 1",
            Domain::RelativeIor => "ior ratio > 0",
            Domain::Extinction => "k >= 0",
            Domain::Factor => "factor >= 0",
            Domain::Nanometres => "nm >= 0",
            Domain::Phase => "radians",
            Domain::SampleIndex => "index",
            Domain::SampleCount => "count",
            Domain::Choice(_) => "choice",
        }
    }
}

/// One argument of a catalogue function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arg {
    /// The argument's name, the same in Rust, WGSL and docs/SPEC.md.
    pub name: &'static str,
    /// Its type.
    pub shape: Shape,
    /// Its meaning and domain.
    pub domain: Domain,
    /// For an argument given on the command line as `--name VALUE`, its default; `None`
    /// for a positional argument.
    pub default: Option<u32>,
    /// A sub-interval of the domain's measured range that inputs are drawn from instead
    /// (what a caller's renderer guarantees, say roughness ≥ 0.045); see [`Arg::narrow`].
    pub narrowed: Option<(f64, f64)>,
}

impl Arg {
    /// A positional argument.
    pub const fn positional(name: &'static str, shape: Shape, domain: Domain) -> Arg {
        Arg {
            name,
            shape,
            domain,
            default: None,
            narrowed: None,
        }
    }

    /// A `u32` argument given as the option `--name`, with a default.
    pub const fn option(name: &'static str, domain: Domain, default: u32) -> Arg {
        Arg {
            name,
            shape: Shape::Uint,
            domain,
            default: Some(default),
            narrowed: None,
        }
    }

    /// True for an argument given as `--name VALUE`.
    pub fn is_option(&self) -> bool {
        self.default.is_some()
    }

    /// The interval inputs are drawn from: the narrowed one, or the domain's measured range.
    pub fn range(&self) -> (f64, f64) {
        self.narrowed.unwrap_or(self.domain.range())
    }

    /// The in-domain edge cases inside [`Arg::range`], with its bounds when narrowed.
    pub fn edges(&self) -> Vec<f64> {
        match self.narrowed {
            None => self.domain.edges().to_vec(),
            Some((lo, hi)) => {
                let mut e = vec![lo];
                e.extend(self.domain.edges().iter().filter(|x| lo < **x && **x < hi));
                e.push(hi);
                e
            }
        }
    }

    /// This argument with inputs drawn from `[lo, hi]` only, which must lie inside the domain's
    /// measured range (and be whole numbers for a `u32` argument).
    pub fn narrow(self, lo: f64, hi: f64) -> Result<Arg, NarrowError> {
        let (min, max) = self.domain.range();
        let whole = self.shape != Shape::Uint || (lo.fract() == 0.0 && hi.fract() == 0.0);
        if !(lo.is_finite() && hi.is_finite() && min <= lo && lo < hi && hi <= max && whole) {
            return Err(NarrowError {
                arg: self.name,
                range: (min, max),
                asked: (lo, hi),
            });
        }
        Ok(Arg {
            narrowed: Some((lo, hi)),
            ..self
        })
    }
}

/// A narrowing outside an argument's domain, empty, or (for a `u32`) not whole numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct NarrowError {
    /// The argument.
    pub arg: &'static str,
    /// Its domain's measured range.
    pub range: (f64, f64),
    /// The interval asked for.
    pub asked: (f64, f64),
}

impl core::fmt::Display for NarrowError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{}={}..{} does not narrow its domain: give lo < hi inside {}..{}",
            self.arg, self.asked.0, self.asked.1, self.range.0, self.range.1
        )
    }
}

impl std::error::Error for NarrowError {}
