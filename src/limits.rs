//! Every bound refshade puts on the size of what it is asked to do (samples, sides, counts,
//! file bytes, pixels), each with its reason, declared once here: the library and the command
//! line check their arguments against these before any work, and [`LIMITS`] lists them for
//! docs/limits.md.
//!
//! Clamps on values inside a formula (the radiance cap, the α floor) are part of the formula
//! and stay with it ([`crate::ibl::RADIANCE_CAP`], [`crate::tonemap::HDR_CAP`],
//! [`crate::brdf::ALPHA_FLOOR`]).

/// One bound: its name here, its value, what it bounds, and why it is where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// The constant's name in this module.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What it bounds, in the command line's terms.
    pub bounds: &'static str,
    /// Why it is where it is (the constant's documentation).
    pub reason: &'static str,
}

impl Limit {
    /// The value as the docs write it: a power of two as one (2^24), else in full.
    pub fn value_text(&self) -> String {
        let v = self.value;
        if v >= 1024.0 && v.fract() == 0.0 && (v as u64).is_power_of_two() {
            format!("2^{}", (v as u64).trailing_zeros())
        } else {
            format!("{v}")
        }
    }
}

/// [`LIMITS`] as the Markdown table of docs/limits.md: name, value, what it bounds, why.
pub fn markdown_table() -> String {
    let mut t = String::from("| limit | value | bounds | why |\n|---|---|---|---|\n");
    for l in LIMITS {
        let reason = l.reason.split_whitespace().collect::<Vec<_>>().join(" ");
        t.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            l.name,
            l.value_text(),
            l.bounds,
            reason
        ));
    }
    t
}

/// Declares each bound as a documented constant and as a row of [`LIMITS`] whose reason is
/// the constant's documentation, so that the two cannot differ.
macro_rules! limits {
    ($($(#[doc = $doc:literal])* pub const $name:ident: $ty:ty = $value:expr; bounds $bounds:literal;)*) => {
        $($(#[doc = $doc])* pub const $name: $ty = $value;)*

        /// Every bound of this module, in declaration order.
        pub const LIMITS: &[Limit] = &[$(Limit {
            name: stringify!($name),
            value: $name as f64,
            bounds: $bounds,
            reason: concat!($($doc, "\n"),*),
        }),*];
    };
}

limits! {
    /// Past 2²⁴ samples, `i / n` and the radical inverse of Hammersley's points are no longer
    /// distinct in `f32`, so more samples add no new directions.
    pub const MAX_SAMPLES: u32 = 1 << 24;
    bounds "samples: `dfg`, `hammersley` (its count), `lut --method monte-carlo --samples`, `prefilter --samples`";

    /// A 4096² RG32F table is 128 MiB, far past what a renderer ships (128² or 256² is
    /// usual); the audit reads up to the same side.
    pub const LUT_MAX_SIZE: usize = 4096;
    bounds "`lut --size`, `DfgLut::bake_with`";

    /// A 4096-texel face is 6 × 4096² RGB `f32` texels (1.2 GB) at level 0; the prefiltered
    /// chain holds a third more and the source's mips beside it.
    pub const PREFILTER_MAX_SIZE: usize = 4096;
    bounds "`prefilter --size`";

    /// Sixteen levels halve a 4096-texel face down past one texel; more would be empty.
    pub const PREFILTER_MAX_LEVELS: usize = 16;
    bounds "`prefilter --levels`, `env::prefilter`";

    /// 2²⁶ pixels (8192 × 8192) are about 1 GB of decoded `f32` RGB and the decoder's own
    /// buffers; a larger environment is refused as over the budget, which `--max-pixels`
    /// raises. The file itself is read only up to 16 bytes a pixel of the budget and a MiB
    /// of headers.
    pub const DEFAULT_MAX_PIXELS: u64 = 1 << 26;
    bounds "`--env` files of `prefilter` and `render` (`--max-pixels`), `env::load`";

    /// The largest side an audited LUT may have: the largest the baker makes.
    pub const AUDIT_MAX_SIDE: usize = 4096;
    bounds "`lut --audit` (the table's side)";

    /// The smallest side an audited LUT may have: the layout search reads interior texels.
    pub const AUDIT_MIN_SIDE: usize = 8;
    bounds "`lut --audit` (the table's side)";

    /// A 4096² table of four `f32` channels and a MiB of headers: no LUT file the audit can
    /// read is larger, so no more is read.
    pub const MAX_LUT_FILE_BYTES: u64 = (AUDIT_MAX_SIDE * AUDIT_MAX_SIDE * 16) as u64 + (1 << 20);
    bounds "`lut --audit` (the file's bytes)";

    /// 2048² RGBA `f32` pixels are 64 MiB, half the storage-buffer binding that every wgpu
    /// adapter offers.
    pub const RENDER_MAX_SIZE: usize = 2048;
    bounds "`render --size`";

    /// The GPU kernel collects a pixel's transparent hits into a list this long before it
    /// shades them.
    pub const MAX_TRANSPARENT: usize = 8;
    bounds "transparent objects in a scene";

    /// Level 0 of a 512-texel cube becomes a 2048 × 1024 equirectangular image, 32 MiB of
    /// RGBA `f32`, for the renderer's environment texture.
    pub const RENDER_MAX_ENV_SIZE: usize = 512;
    bounds "`render --env-size`, `render::prepare_environment`";

    /// The length of the WGSL `LightList` array that one shading pass takes.
    pub const MAX_LIGHTS: usize = 100;
    bounds "lights in one pass (`shade`, scenes)";

    /// The widest catalogue function takes 30 reals; a call is built in a fixed array.
    pub const MAX_REALS: usize = 32;
    bounds "reals of one `testing` call";

    /// It keeps a mistyped count (10¹², 2⁶⁴ − 1) from running for days: 2³² rows of d_ggx,
    /// among the cheapest functions, take about 7 minutes on a 2-core machine with lavapipe
    /// (10⁸ take 10 s). Memory does not depend on the count: rows stream through in chunks
    /// of `CHECK_CHUNK_VALUES`.
    pub const MAX_CHECK_COUNT: usize = 1 << 32;
    bounds "`check --count`";

    /// The values one chunk of a streamed check holds (inputs, reference and results), about
    /// 8 MB: with three chunks in flight (one made, one queued, one on the GPU) the whole
    /// catalogue at 10⁶ rows a function peaks near 200 MB with lavapipe, most of it the driver.
    pub const CHECK_CHUNK_VALUES: usize = 1 << 20;
    bounds "memory of `check` (not a user's choice)";

    /// A conformance-vector file of 10⁷ rows a function is gigabytes of text, and `vectors`
    /// holds a function's rows in memory while it writes them (it does not stream).
    pub const MAX_VECTOR_COUNT: usize = 10_000_000;
    bounds "`vectors --count`";

    /// 16 MiB is far past any shader a person writes; the file is not read past it.
    pub const MAX_SHADER_BYTES: u64 = 16 << 20;
    bounds "`check --shader` files";

    /// One call under the naga IR evaluator runs at most this many loop iterations, all its
    /// loops and its callees' together: a runaway loop is an error, never a hang. 2^26 covers
    /// a `dfg` or `sheen_albedo` call at the 2^24 samples they clamp to (one iteration a
    /// sample, one a block of 256) four times over.
    pub const EVAL_LOOP_BUDGET: u64 = 1 << 26;
    bounds "loop iterations of one evaluated call";

    /// In the `conformant` model a comparison of overlapping intervals goes both ways, and
    /// the call is run once for each way its comparisons can go: 256 paths is eight
    /// undecided comparisons on one row, past which the row is reported as possibly
    /// anything rather than run for ever.
    pub const CONFORMANT_PATHS: usize = 256;
    bounds "paths of one row in the conformant model";

    /// A row in the `conformant` model runs its paths' loops under this many iterations
    /// together: an interval operation costs several exact ones and each path reruns the
    /// call, so the samplers' largest edges (10^5 samples) would take minutes a row; 2^16
    /// runs their domain rows (16 samples) and edges to 4,096 samples, and the rows past it
    /// are counted and left out of the classes.
    pub const CONFORMANT_LOOP_BUDGET: u64 = 1 << 16;
    bounds "loop iterations of one row in the conformant model";

    /// Before a user's shader runs on a GPU or in a model, `check --shader` runs it on this
    /// many domain rows and its edges in the exact model: a loop that does not end, or a
    /// binding the function reads, is refused in one line there, where on the device it
    /// would hang the command or crash it in the driver.
    pub const PREFLIGHT_ROWS: usize = 64;
    bounds "rows of `check --shader`'s preflight";

    /// The loop iterations a user's function may run on one preflight row: lavapipe stops a
    /// loop at 65,535 iterations, and a shading function runs far fewer; 2^20 ends a loop that
    /// does not end in about a second.
    pub const PREFLIGHT_LOOP_BUDGET: u64 = 1 << 20;
    bounds "loop iterations of one call in `check --shader`'s preflight";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_limit_has_a_reason_and_a_distinct_name() {
        for (k, l) in LIMITS.iter().enumerate() {
            assert!(l.reason.trim().len() > 20, "{}", l.name);
            assert!(!l.bounds.is_empty(), "{}", l.name);
            assert!(LIMITS[..k].iter().all(|m| m.name != l.name), "{}", l.name);
        }
        assert_eq!(LIMITS[0].value_text(), "2^24");
        assert_eq!(
            LIMITS
                .iter()
                .find(|l| l.name == "AUDIT_MIN_SIDE")
                .unwrap()
                .value_text(),
            "8"
        );
    }
}
