//! Loading equirectangular environments from files (feature `io`): Radiance `.hdr` and
//! OpenEXR, opened only if the path names a regular file of a known extension, read with a
//! size cap, and decoded under a pixel budget that the caller can raise.

use std::io::{Cursor, Read};
use std::path::Path;

use super::{EnvError, Equirect};

pub use crate::limits::DEFAULT_MAX_PIXELS;

/// The largest file a budget of `max_pixels` reads: an uncompressed four-channel f32 image
/// of that many pixels, and a MiB of headers.
fn max_file_bytes(max_pixels: u64) -> u64 {
    max_pixels.saturating_mul(16).saturating_add(1 << 20)
}

/// The file formats an environment loads from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnvFormat {
    /// Radiance RGBE (`.hdr`).
    Hdr,
    /// OpenEXR (`.exr`).
    Exr,
}

impl EnvFormat {
    /// The format of `path` by its extension, if it is `.hdr` or `.exr`.
    pub fn of(path: &Path) -> Option<EnvFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "hdr" => Some(EnvFormat::Hdr),
            "exr" => Some(EnvFormat::Exr),
            _ => None,
        }
    }

    fn image_format(self) -> image::ImageFormat {
        match self {
            EnvFormat::Hdr => image::ImageFormat::Hdr,
            EnvFormat::Exr => image::ImageFormat::OpenExr,
        }
    }
}

/// Loads an equirectangular Radiance `.hdr` or OpenEXR file within [`DEFAULT_MAX_PIXELS`].
pub fn load(path: &Path) -> Result<Equirect, EnvError> {
    load_with(path, DEFAULT_MAX_PIXELS)
}

/// Loads an equirectangular `.hdr` or `.exr` file of at most `max_pixels` pixels. The path
/// must name a regular file (a FIFO, a device or a directory is refused before it is
/// opened) of at most 16 bytes a pixel of the budget.
pub fn load_with(path: &Path, max_pixels: u64) -> Result<Equirect, EnvError> {
    let name = path.display().to_string().escape_debug().to_string();
    let read_error = |reason: String| EnvError::Read {
        path: name.clone(),
        reason,
    };
    let format = EnvFormat::of(path).ok_or_else(|| EnvError::Decode {
        path: name.clone(),
        reason: "expected a .hdr or .exr file".into(),
    })?;
    let meta = std::fs::metadata(path).map_err(|e| read_error(e.to_string()))?;
    if !meta.is_file() {
        return Err(read_error("not a regular file".into()));
    }
    let cap = max_file_bytes(max_pixels);
    if meta.len() > cap {
        return Err(EnvError::TooLarge {
            path: name,
            reason: format!(
                "holds {} bytes, more than the {cap} a budget of {max_pixels} pixels reads (raise it with --max-pixels)",
                meta.len()
            ),
        });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|f| f.take(cap + 1).read_to_end(&mut bytes))
        .map_err(|e| read_error(e.to_string()))?;
    decode_named(&name, &bytes, format, max_pixels)
}

/// Decodes an equirectangular image of `format` from `bytes` within `max_pixels` pixels
/// (what [`load_with`] does after reading the file). Non-finite and negative radiance reads
/// as 0.
pub fn decode(bytes: &[u8], format: EnvFormat, max_pixels: u64) -> Result<Equirect, EnvError> {
    decode_named("(in memory)", bytes, format, max_pixels)
}

fn decode_named(
    name: &str,
    bytes: &[u8],
    format: EnvFormat,
    max_pixels: u64,
) -> Result<Equirect, EnvError> {
    let decode_error = |reason: String| EnvError::Decode {
        path: name.to_string(),
        reason: reason.escape_debug().to_string(),
    };
    // The header's dimensions against the budget before any pixel is decoded.
    let (width, height) =
        image::ImageReader::with_format(Cursor::new(bytes), format.image_format())
            .into_dimensions()
            .map_err(|e| decode_error(e.to_string()))?;
    let pixels = width as u64 * height as u64;
    if pixels == 0 {
        return Err(decode_error("the image is empty".into()));
    }
    if pixels > max_pixels {
        return Err(EnvError::TooLarge {
            path: name.to_string(),
            reason: format!(
                "is {width}x{height} = {pixels} pixels, over the budget of {max_pixels} (raise it with --max-pixels)"
            ),
        });
    }
    let mut reader = image::ImageReader::with_format(Cursor::new(bytes), format.image_format());
    let mut limits = image::Limits::default();
    // The decoded image as f32 RGBA and as much again for the decoder's own buffers.
    limits.max_alloc = Some(pixels.saturating_mul(32).saturating_add(1 << 26));
    reader.limits(limits);
    let decoded = reader
        .decode()
        .map_err(|e| decode_error(e.to_string()))?
        .into_rgb32f();
    let (width, height) = (decoded.width() as usize, decoded.height() as usize);
    let pixels = decoded
        .pixels()
        .map(|p| p.0.map(|c| if c.is_finite() { c.max(0.0) } else { 0.0 }))
        .collect();
    Ok(Equirect {
        width,
        height,
        pixels,
    })
}
