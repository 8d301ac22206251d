//! The vocabulary of a DFG LUT's layout, which the audit searches and the file readers fill:
//! a decoded [`Table`], its [`Layout`] and the choices that make one up.
//!
//! A LUT is a table of two to four channels. Its layout is a choice of
//! - which image axis holds n·v (columns or rows) and which way each axis runs,
//! - where the coordinates sit: texel centres (i + ½)/N or edges i/(N − 1),
//! - whether the roughness axis holds perceptual roughness r or α = r²,
//! - which channels hold what: (scale, bias), or Filament's (bias, scale + bias),
//! - a fractional offset along each axis, in texels (a LUT baked half a texel or a texel
//!   off its sampling).

use crate::choice::choice;
use crate::limits::{AUDIT_MAX_SIDE, AUDIT_MIN_SIDE};

/// A decoded table: `width` × `height` texels of `channels` values, row by row from the top
/// row of the image, channels interleaved.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Texels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Values per texel, 2 to 4.
    pub channels: usize,
    /// `width · height · channels` finite values.
    pub values: Vec<f64>,
    /// The spacing of the stored values where they are quantised (1/255 for 8-bit,
    /// 1/65535 for 16-bit integers), `None` for floating point.
    pub step: Option<f64>,
}

/// Why a table cannot be audited.
#[derive(Clone, Debug, PartialEq)]
pub enum AuditError {
    /// A side outside [[`AUDIT_MIN_SIDE`], [`AUDIT_MAX_SIDE`]].
    Size {
        /// Texels per row.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// Fewer than two or more than four channels.
    Channels(usize),
    /// The values are not `width · height · channels` long.
    Length {
        /// The values given.
        got: usize,
        /// The values the dimensions need.
        want: usize,
    },
    /// A value is NaN or infinite, at this texel.
    NonFinite {
        /// Its column.
        x: usize,
        /// Its row.
        y: usize,
    },
}

impl core::fmt::Display for AuditError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            AuditError::Size { width, height } => write!(
                f,
                "a LUT to audit needs sides in [{AUDIT_MIN_SIDE}, {AUDIT_MAX_SIDE}], got {width}x{height}"
            ),
            AuditError::Channels(n) => {
                write!(f, "a LUT to audit needs 2 to 4 channels, got {n}")
            }
            AuditError::Length { got, want } => {
                write!(f, "the LUT holds {got} values where its dimensions need {want}")
            }
            AuditError::NonFinite { x, y } => {
                write!(f, "the LUT's texel ({x}, {y}) is not finite")
            }
        }
    }
}

impl std::error::Error for AuditError {}

impl Table {
    /// A table of `values`, checked: sides in [[`AUDIT_MIN_SIDE`], [`AUDIT_MAX_SIDE`]], 2 to
    /// 4 channels, the right length, every value finite.
    pub fn new(
        width: usize,
        height: usize,
        channels: usize,
        values: Vec<f64>,
        step: Option<f64>,
    ) -> Result<Table, AuditError> {
        let side = AUDIT_MIN_SIDE..=AUDIT_MAX_SIDE;
        if !side.contains(&width) || !side.contains(&height) {
            return Err(AuditError::Size { width, height });
        }
        if !(2..=4).contains(&channels) {
            return Err(AuditError::Channels(channels));
        }
        let want = width * height * channels;
        if values.len() != want {
            return Err(AuditError::Length {
                got: values.len(),
                want,
            });
        }
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let texel = k / channels;
            return Err(AuditError::NonFinite {
                x: texel % width,
                y: texel / width,
            });
        }
        Ok(Table {
            width,
            height,
            channels,
            values,
            step,
        })
    }

    /// Channel `c` of texel (x, y).
    pub fn get(&self, x: usize, y: usize, c: usize) -> f64 {
        self.values[(y * self.width + x) * self.channels + c]
    }
}

choice! {
    /// Which image axis holds n·v.
    pub enum NdotVAxis {
        /// n·v across the columns, roughness down the rows (docs/SPEC.md's layout).
        Columns = "columns",
        /// n·v down the rows, roughness across the columns (transposed).
        Rows = "rows",
    }
}

choice! {
    /// Which way a coordinate runs along its axis from texel 0.
    pub enum Direction {
        /// From 0 at texel 0 (left or top) to 1.
        Increasing = "increasing",
        /// From 1 at texel 0 to 0 (flipped).
        Decreasing = "decreasing",
    }
}

choice! {
    /// Where the coordinates of texels sit along an axis of N texels.
    pub enum Sampling {
        /// At the centres, (i + ½)/N (docs/SPEC.md's, and what bilinear filtering reads).
        Centres = "centres",
        /// At the edges, i/(N − 1): texel 0 at 0 and the last at 1.
        Edges = "edges",
    }
}

choice! {
    /// What the roughness axis holds.
    pub enum RoughnessParameter {
        /// Perceptual roughness r (docs/SPEC.md's).
        Perceptual = "perceptual",
        /// α = r².
        Alpha = "alpha",
    }
}

choice! {
    /// What the two channels hold.
    pub enum Encoding {
        /// (scale, bias): E = f0 · scale + bias [Karis 2013].
        ScaleBias = "scale-bias",
        /// (bias, scale + bias): E = mix(bias, scale + bias, f0), as Filament's LUT stores it.
        BiasAndSum = "bias-and-sum",
    }
}

/// A table's layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// The axis of n·v.
    pub n_dot_v_axis: NdotVAxis,
    /// The direction of n·v along its axis.
    pub n_dot_v: Direction,
    /// The direction of roughness along its axis.
    pub roughness: Direction,
    /// Where the coordinates sit.
    pub sampling: Sampling,
    /// What the roughness axis holds.
    pub parameter: RoughnessParameter,
    /// What the channels hold.
    pub encoding: Encoding,
    /// The channels of the encoding's first and second value.
    pub channels: [usize; 2],
    /// The offsets along the n·v and roughness axes, in texels: texel i holds the value at
    /// the coordinate of i + offset (counted in the increasing direction).
    pub offset: [f64; 2],
}

impl Layout {
    /// docs/SPEC.md's layout, refshade's own.
    pub const SPEC: Layout = Layout {
        n_dot_v_axis: NdotVAxis::Columns,
        n_dot_v: Direction::Increasing,
        roughness: Direction::Increasing,
        sampling: Sampling::Centres,
        parameter: RoughnessParameter::Perceptual,
        encoding: Encoding::ScaleBias,
        channels: [0, 1],
        offset: [0.0, 0.0],
    };

    /// (n·v, perceptual roughness) of texel (x, y) of a `width` × `height` table (n·v
    /// clamped to [0, 1] and roughness too; the integral clamps n·v to ≥ 1e-4).
    pub fn coordinates(&self, x: usize, y: usize, width: usize, height: usize) -> (f64, f64) {
        let ((i, n), (j, m)) = match self.n_dot_v_axis {
            NdotVAxis::Columns => ((x, width), (y, height)),
            NdotVAxis::Rows => ((y, height), (x, width)),
        };
        let along = |k: usize, n: usize, direction: Direction, offset: f64| {
            let k = match direction {
                Direction::Increasing => k,
                Direction::Decreasing => n - 1 - k,
            } as f64
                + offset;
            let u = match self.sampling {
                Sampling::Centres => (k + 0.5) / n as f64,
                Sampling::Edges => k / (n - 1) as f64,
            };
            u.clamp(0.0, 1.0)
        };
        let n_dot_v = along(i, n, self.n_dot_v, self.offset[0]);
        let u = along(j, m, self.roughness, self.offset[1]);
        let roughness = match self.parameter {
            RoughnessParameter::Perceptual => u,
            RoughnessParameter::Alpha => u.sqrt(),
        };
        (n_dot_v, roughness)
    }

    /// (scale, bias) of texel (x, y) of `table` read by this layout.
    pub fn read(&self, table: &Table, x: usize, y: usize) -> [f64; 2] {
        let (a, b) = (
            table.get(x, y, self.channels[0]),
            table.get(x, y, self.channels[1]),
        );
        match self.encoding {
            Encoding::ScaleBias => [a, b],
            Encoding::BiasAndSum => [b - a, a],
        }
    }
}
