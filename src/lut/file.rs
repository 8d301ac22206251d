//! DFG LUTs in files, for the audit and for shipping: PNG (8 or 16 bit), OpenEXR, Radiance
//! HDR, KTX2 (uncompressed 8-bit, 16-bit and float formats of two or four channels) and raw
//! little-endian f16 or f32, read into a [`Table`]; a baked LUT written as KTX2.
//!
//! Every reader checks the dimensions a file claims before it allocates for them, and reads
//! only regular files of a bounded size.

use std::io::{Cursor, Read};
use std::path::Path;

use super::layout::{AuditError, Table};
use super::{DfgLut, SheenLut};
use crate::limits::AUDIT_MAX_SIDE;

/// The KTX2 formats, for [`ktx2_bytes`].
pub use ktx2::Format as Ktx2Format;

pub use crate::limits::MAX_LUT_FILE_BYTES;

/// How a file holds its table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LutFile {
    /// PNG, 8 or 16 bits per channel.
    Png,
    /// OpenEXR, f16, f32 or u32 channels (R, G, B, A in that order; others after).
    Exr,
    /// Radiance RGBE.
    Hdr,
    /// KTX2, level 0 of its first layer and face, uncompressed.
    Ktx2,
    /// Little-endian f16 or f32 (told apart by the length), `width` × `height` texels of
    /// `channels`, row by row from the top.
    Raw {
        /// Texels per row.
        width: usize,
        /// Rows.
        height: usize,
        /// Values per texel.
        channels: usize,
    },
}

impl LutFile {
    /// The format of `path` by its extension (`.png`, `.exr`, `.hdr`, `.ktx2`), or raw with
    /// `raw`'s dimensions (width, height, channels) whatever the extension.
    pub fn of(path: &Path, raw: Option<(usize, usize, usize)>) -> Result<LutFile, LutFileError> {
        if let Some((width, height, channels)) = raw {
            return Ok(LutFile::Raw {
                width,
                height,
                channels,
            });
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "png" => Ok(LutFile::Png),
            "exr" => Ok(LutFile::Exr),
            "hdr" => Ok(LutFile::Hdr),
            "ktx2" => Ok(LutFile::Ktx2),
            _ => Err(LutFileError::Format(
                "expected a .png, .exr, .hdr or .ktx2 file, or raw data with its dimensions".into(),
            )),
        }
    }
}

/// Why a LUT file could not be had.
#[derive(Clone, Debug, PartialEq)]
pub enum LutFileError {
    /// The file could not be read, is not a regular file, or is larger than
    /// [`MAX_LUT_FILE_BYTES`].
    Read(String),
    /// The bytes are not a valid file of the format, or a format variant the reader does not
    /// take.
    Format(String),
    /// The table decoded but cannot be audited.
    Table(AuditError),
}

impl core::fmt::Display for LutFileError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LutFileError::Read(m) | LutFileError::Format(m) => f.write_str(m),
            LutFileError::Table(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for LutFileError {}

impl From<AuditError> for LutFileError {
    fn from(e: AuditError) -> LutFileError {
        LutFileError::Table(e)
    }
}

/// The table in the file at `path`, of format `format`.
pub fn read_table(path: &Path, format: LutFile) -> Result<Table, LutFileError> {
    let name = path.display();
    let meta = std::fs::metadata(path).map_err(|e| LutFileError::Read(format!("{name}: {e}")))?;
    if !meta.is_file() {
        return Err(LutFileError::Read(format!("{name} is not a regular file")));
    }
    if meta.len() > MAX_LUT_FILE_BYTES {
        return Err(LutFileError::Read(format!(
            "{name} holds {} bytes, more than a 4096 x 4096 LUT of four f32 channels",
            meta.len()
        )));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_LUT_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| LutFileError::Read(format!("{name}: {e}")))?;
    decode_table(&bytes, format).map_err(|e| match e {
        LutFileError::Format(m) => LutFileError::Format(format!("{name}: {m}")),
        other => other,
    })
}

/// The table in `bytes`, of format `format`.
pub fn decode_table(bytes: &[u8], format: LutFile) -> Result<Table, LutFileError> {
    match format {
        LutFile::Png | LutFile::Hdr => decode_image(bytes, format),
        LutFile::Exr => decode_exr(bytes),
        LutFile::Ktx2 => decode_ktx2(bytes),
        LutFile::Raw {
            width,
            height,
            channels,
        } => decode_raw(bytes, width, height, channels),
    }
}

/// Checks the dimensions a file claims before anything is allocated for them.
fn check_claim(width: usize, height: usize, channels: usize) -> Result<(), LutFileError> {
    if width > AUDIT_MAX_SIDE || height > AUDIT_MAX_SIDE || width == 0 || height == 0 {
        return Err(AuditError::Size { width, height }.into());
    }
    if !(2..=4).contains(&channels) {
        return Err(AuditError::Channels(channels).into());
    }
    Ok(())
}

fn decode_image(bytes: &[u8], format: LutFile) -> Result<Table, LutFileError> {
    let image_format = match format {
        LutFile::Png => image::ImageFormat::Png,
        _ => image::ImageFormat::Hdr,
    };
    let mut reader = image::ImageReader::with_format(Cursor::new(bytes), image_format);
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(AUDIT_MAX_SIDE as u32);
    limits.max_image_height = Some(AUDIT_MAX_SIDE as u32);
    limits.max_alloc = Some(2 * MAX_LUT_FILE_BYTES);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|e| match e {
        image::ImageError::Limits(_) => LutFileError::Table(AuditError::Size {
            width: AUDIT_MAX_SIDE + 1,
            height: AUDIT_MAX_SIDE + 1,
        }),
        other => LutFileError::Format(other.to_string()),
    })?;
    let (width, height) = (decoded.width() as usize, decoded.height() as usize);
    let channels = decoded.color().channel_count() as usize;
    check_claim(width, height, channels)?;
    let (values, step): (Vec<f64>, Option<f64>) = match decoded {
        image::DynamicImage::ImageLumaA8(_)
        | image::DynamicImage::ImageRgb8(_)
        | image::DynamicImage::ImageRgba8(_) => (
            decoded
                .as_bytes()
                .iter()
                .map(|&v| v as f64 / 255.0)
                .collect(),
            Some(1.0 / 255.0),
        ),
        image::DynamicImage::ImageLumaA16(_)
        | image::DynamicImage::ImageRgb16(_)
        | image::DynamicImage::ImageRgba16(_) => (
            bytemuck_u16(decoded.as_bytes())
                .map(|v| v as f64 / 65535.0)
                .collect(),
            Some(1.0 / 65535.0),
        ),
        image::DynamicImage::ImageRgb32F(ref i) => (i.iter().map(|&v| v as f64).collect(), None),
        image::DynamicImage::ImageRgba32F(ref i) => (i.iter().map(|&v| v as f64).collect(), None),
        other => {
            return Err(LutFileError::Format(format!(
                "a {:?} image is not a LUT the audit reads",
                other.color()
            )))
        }
    };
    Ok(Table::new(width, height, channels, values, step)?)
}

/// Native-endian u16 values of an image buffer's bytes.
fn bytemuck_u16(bytes: &[u8]) -> impl Iterator<Item = u16> + '_ {
    bytes
        .chunks_exact(2)
        .map(|b| u16::from_ne_bytes([b[0], b[1]]))
}

fn decode_exr(bytes: &[u8]) -> Result<Table, LutFileError> {
    use exr::prelude::{FlatSamples, ReadChannels, ReadLayers};
    let bad = |e: exr::error::Error| LutFileError::Format(e.to_string());
    // The header first: its claimed size is checked before the pixels are read.
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(bad)?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| LutFileError::Format("the file has no layer".into()))?;
    let size = header.layer_size;
    check_claim(size.0, size.1, header.channels.list.len().clamp(2, 4))?;
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(bad)?;
    let layer = image.layer_data;
    let (width, height) = (layer.size.0, layer.size.1);
    let mut channels: Vec<&exr::prelude::AnyChannel<FlatSamples>> =
        layer.channel_data.list.iter().collect();
    // R, G, B, A first, in that order; the file lists its channels alphabetically.
    let rank = |name: &str| {
        ["R", "G", "B", "A"]
            .iter()
            .position(|c| *c == name)
            .unwrap_or(4)
    };
    channels.sort_by_key(|c| rank(&c.name.to_string()));
    channels.truncate(4);
    check_claim(width, height, channels.len())?;
    let n = width * height;
    let mut values = vec![0.0; n * channels.len()];
    for (c, channel) in channels.iter().enumerate() {
        let samples: Vec<f64> = match &channel.sample_data {
            FlatSamples::F16(v) => v.iter().map(|x| x.to_f64()).collect(),
            FlatSamples::F32(v) => v.iter().map(|&x| x as f64).collect(),
            FlatSamples::U32(v) => v.iter().map(|&x| x as f64).collect(),
        };
        if samples.len() != n {
            return Err(LutFileError::Format("a subsampled channel".into()));
        }
        for (k, v) in samples.into_iter().enumerate() {
            values[k * channels.len() + c] = v;
        }
    }
    Ok(Table::new(width, height, channels.len(), values, None)?)
}

/// The KTX2 formats the reader takes: (format, channels, bytes per channel, kind).
const KTX2_FORMATS: [(ktx2::Format, usize, usize, Sample); 8] = [
    (ktx2::Format::R8G8_UNORM, 2, 1, Sample::Unorm),
    (ktx2::Format::R8G8B8A8_UNORM, 4, 1, Sample::Unorm),
    (ktx2::Format::R16G16_UNORM, 2, 2, Sample::Unorm),
    (ktx2::Format::R16G16B16A16_UNORM, 4, 2, Sample::Unorm),
    (ktx2::Format::R16G16_SFLOAT, 2, 2, Sample::Float),
    (ktx2::Format::R16G16B16A16_SFLOAT, 4, 2, Sample::Float),
    (ktx2::Format::R32G32_SFLOAT, 2, 4, Sample::Float),
    (ktx2::Format::R32G32B32A32_SFLOAT, 4, 4, Sample::Float),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sample {
    Unorm,
    Float,
}

/// Little-endian samples of `size` bytes (1, 2 or 4) of `kind` as f64.
fn samples(bytes: &[u8], size: usize, kind: Sample) -> Vec<f64> {
    bytes
        .chunks_exact(size)
        .map(|b| match (size, kind) {
            (1, _) => b[0] as f64 / 255.0,
            (2, Sample::Unorm) => u16::from_le_bytes([b[0], b[1]]) as f64 / 65535.0,
            (2, Sample::Float) => half::f16::from_le_bytes([b[0], b[1]]).to_f64(),
            _ => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
        })
        .collect()
}

/// Whether any data-format-descriptor block of a KTX2 file declares a texel block dimension
/// of 255 (stored as dimension − 1), which ktx2 0.5 turns into a panic; other faults of the
/// descriptor are ktx2's to report.
fn ktx2_dfd_overflows(bytes: &[u8]) -> bool {
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    let (Some(offset), Some(length)) = (word(48), word(52)) else {
        return false;
    };
    let end = offset.saturating_add(length).min(bytes.len());
    // The section's total length, then blocks of an 8-byte header and their data.
    let mut at = offset.saturating_add(4);
    while at.saturating_add(16) <= end {
        let size = u16::from_le_bytes([bytes[at + 6], bytes[at + 7]]) as usize;
        if bytes[at + 12..at + 16].contains(&255) {
            return true;
        }
        if size == 0 {
            break;
        }
        at = at.saturating_add(size);
    }
    false
}

fn decode_ktx2(bytes: &[u8]) -> Result<Table, LutFileError> {
    if ktx2_dfd_overflows(bytes) {
        return Err(LutFileError::Format(
            "KTX2: a data format descriptor with a texel block dimension of 256".into(),
        ));
    }
    let reader =
        ktx2::Reader::new(bytes).map_err(|e| LutFileError::Format(format!("KTX2: {e:?}")))?;
    let header = reader.header();
    if header.supercompression_scheme.is_some() {
        return Err(LutFileError::Format(
            "a supercompressed KTX2 file; the audit reads uncompressed ones".into(),
        ));
    }
    let (_, channels, size, kind) = KTX2_FORMATS
        .iter()
        .copied()
        .find(|(f, ..)| Some(*f) == header.format)
        .ok_or_else(|| {
            LutFileError::Format(format!(
                "KTX2 format {:?}; the audit reads R8G8, R8G8B8A8, R16G16 and R16G16B16A16 UNORM and SFLOAT, R32G32 and R32G32B32A32 SFLOAT",
                header.format
            ))
        })?;
    let (width, height) = (header.pixel_width as usize, header.pixel_height as usize);
    check_claim(width, height, channels)?;
    let level = reader
        .levels()
        .next()
        .ok_or_else(|| LutFileError::Format("a KTX2 file with no level".into()))?;
    let need = width * height * channels * size;
    if level.data.len() < need {
        return Err(LutFileError::Format(format!(
            "KTX2 level 0 holds {} bytes where {width}x{height} texels need {need}",
            level.data.len()
        )));
    }
    let step = (kind == Sample::Unorm).then(|| 1.0 / ((1u32 << (8 * size)) - 1) as f64);
    let values = samples(&level.data[..need], size, kind);
    Ok(Table::new(width, height, channels, values, step)?)
}

fn decode_raw(
    bytes: &[u8],
    width: usize,
    height: usize,
    channels: usize,
) -> Result<Table, LutFileError> {
    check_claim(width, height, channels)?;
    let values = width * height * channels;
    let size = if bytes.len() == values * 2 {
        2
    } else if bytes.len() == values * 4 {
        4
    } else {
        return Err(LutFileError::Format(format!(
            "{} bytes are neither f16 nor f32 of {width}x{height} texels of {channels} channels ({} or {} bytes)",
            bytes.len(),
            values * 2,
            values * 4
        )));
    };
    Ok(Table::new(
        width,
        height,
        channels,
        samples(bytes, size, Sample::Float),
        None,
    )?)
}

/// The LUT as a KTX2 file of one level: R32G32_SFLOAT (`half` false) or R16G16_SFLOAT,
/// docs/SPEC.md's layout (row 0, roughness ≈ 0, first).
pub fn lut_to_ktx2(lut: &DfgLut, half: bool) -> Vec<u8> {
    let format = if half {
        ktx2::Format::R16G16_SFLOAT
    } else {
        ktx2::Format::R32G32_SFLOAT
    };
    let data = float_bytes(lut.texels.iter().flatten().copied(), half);
    ktx2_bytes(format, lut.size, lut.size, &data)
}

/// The sheen albedo table as a KTX2 file of one level: R32_SFLOAT (`half` false) or
/// R16_SFLOAT, in the DFG LUT's layout.
pub fn sheen_to_ktx2(lut: &SheenLut, half: bool) -> Vec<u8> {
    let format = if half {
        ktx2::Format::R16_SFLOAT
    } else {
        ktx2::Format::R32_SFLOAT
    };
    let data = float_bytes(lut.texels.iter().copied(), half);
    ktx2_bytes(format, lut.size, lut.size, &data)
}

/// `values` as little-endian half floats (`half`) or `f32`s, in order.
fn float_bytes(values: impl Iterator<Item = f64>, half: bool) -> Vec<u8> {
    let mut data = Vec::new();
    for v in values {
        if half {
            data.extend(half::f16::from_f64(v).to_le_bytes());
        } else {
            data.extend((v as f32).to_le_bytes());
        }
    }
    data
}

/// A KTX2 file of one 2D level of `format` holding `data`.
pub fn ktx2_bytes(format: ktx2::Format, width: usize, height: usize, data: &[u8]) -> Vec<u8> {
    let (basic, type_size) =
        ktx2::dfd::Basic::from_format(format).expect("an uncompressed format has a DFD");
    let block = ktx2::dfd::Block::Basic(basic).to_vec();
    // The DFD: its total length, then its one block.
    let mut dfd = ((block.len() + 4) as u32).to_le_bytes().to_vec();
    dfd.extend(block);
    let dfd_offset = ktx2::Header::LENGTH + ktx2::LevelIndex::LENGTH;
    // Level data aligned to 16 bytes (a multiple of every texel size).
    let data_offset = (dfd_offset + dfd.len()).div_ceil(16) * 16;
    let header = ktx2::Header {
        format: Some(format),
        type_size,
        pixel_width: width as u32,
        pixel_height: height as u32,
        pixel_depth: 0,
        layer_count: 0,
        face_count: 1,
        level_count: 1,
        supercompression_scheme: None,
        index: ktx2::Index {
            dfd_byte_offset: dfd_offset as u32,
            dfd_byte_length: dfd.len() as u32,
            kvd_byte_offset: 0,
            kvd_byte_length: 0,
            sgd_byte_offset: 0,
            sgd_byte_length: 0,
        },
    };
    let level = ktx2::LevelIndex {
        byte_offset: data_offset as u64,
        byte_length: data.len() as u64,
        uncompressed_byte_length: data.len() as u64,
    };
    let mut bytes = header.as_bytes().to_vec();
    bytes.extend(level.as_bytes());
    bytes.extend(dfd);
    bytes.resize(data_offset, 0);
    bytes.extend_from_slice(data);
    bytes
}
