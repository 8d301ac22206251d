//! `refshade lut --audit FILE`: a third-party DFG LUT's layout, model and error against the
//! converged integral, as text or JSON, and as an error-map PNG.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use refshade::lut::audit::{audit, Audit, Encoding, ErrorStats, NdotVAxis, AUDIT_ORDER};
use refshade::lut::file::{read_table, LutFile};

use crate::CliError;

/// What `lut --audit` was asked.
pub struct AuditRequest<'a> {
    pub file: &'a Path,
    /// `--dims WxH`, for raw data.
    pub dims: Option<&'a str>,
    /// `--channels N`, for raw data.
    pub channels: Option<usize>,
    pub json: bool,
    pub error_map: Option<&'a PathBuf>,
}

/// (width, height, channels) of `--dims WxH --channels N`, both or neither.
fn raw_dims(
    dims: Option<&str>,
    channels: Option<usize>,
) -> Result<Option<(usize, usize, usize)>, CliError> {
    match (dims, channels) {
        (None, None) => Ok(None),
        (Some(d), Some(c)) => {
            let parsed = d
                .split_once(['x', 'X'])
                .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)));
            let (w, h) = parsed.ok_or_else(|| {
                CliError::Usage(format!(
                    "--dims takes WIDTHxHEIGHT, e.g. 128x128; got '{}'",
                    d.escape_debug()
                ))
            })?;
            Ok(Some((w, h, c)))
        }
        _ => Err(CliError::Usage(
            "raw data needs both --dims WxH and --channels N".into(),
        )),
    }
}

pub fn run(request: &AuditRequest<'_>) -> Result<ExitCode, CliError> {
    let raw = raw_dims(request.dims, request.channels)?;
    // The error map's path is checked before the work.
    if let Some(map) = request.error_map {
        crate::bake::check_output(map, &["png"])?;
    }
    let format = LutFile::of(request.file, raw).map_err(|e| CliError::Usage(e.to_string()))?;
    let table = read_table(request.file, format).map_err(|e| CliError::Usage(e.to_string()))?;
    let report = audit(&table, &crate::bake::progress(table.height, "audited rows"));
    if let Some(map) = request.error_map {
        write_error_map(&report, table.width, table.height, map)?;
    }
    if request.json {
        println!(
            "{}",
            json(
                &report,
                request.file,
                table.width,
                table.height,
                table.channels
            )
        );
    } else {
        print!("{}", text(&report, table.width, table.height));
    }
    Ok(ExitCode::SUCCESS)
}

const CHANNEL_NAMES: [&str; 4] = ["R", "G", "B", "A"];

fn stats(s: &ErrorStats) -> serde_json::Value {
    serde_json::json!({"max": s.max, "mean": s.mean, "p99": s.p99})
}

/// Whether an offset is a whole texel or more, or at least a quarter of one.
fn offset_words(offset: f64) -> String {
    if offset == 0.0 {
        "none".into()
    } else {
        format!("{offset:+.3} texel")
    }
}

fn json(
    report: &Audit,
    file: &Path,
    width: usize,
    height: usize,
    channels: usize,
) -> serde_json::Value {
    let l = &report.layout;
    serde_json::json!({
        "file": file.display().to_string(),
        "width": width,
        "height": height,
        "channels": channels,
        "layout": {
            "n_dot_v_axis": l.n_dot_v_axis.name(),
            "n_dot_v": l.n_dot_v.name(),
            "roughness": l.roughness.name(),
            "sampling": l.sampling.name(),
            "roughness_parameter": l.parameter.name(),
            "encoding": l.encoding.name(),
            "channels": l.channels.map(|c| CHANNEL_NAMES[c]),
            "offset_texels": {"n_dot_v": l.offset[0], "roughness": l.offset[1]},
            "spec": *l == refshade::lut::audit::Layout::SPEC,
        },
        "model": report.model.map(|m| m.name()),
        "compared_with": report.compared_with.name(),
        "reference": format!("dfg_quadrature at order {AUDIT_ORDER}"),
        "probe_mean_error": report.probe_error.iter().map(|(m, e)| (m.name().to_string(), serde_json::json!(e))).collect::<serde_json::Map<_, _>>(),
        "scale": stats(&report.scale),
        "bias": stats(&report.bias),
        "worst": {
            "x": report.worst.x,
            "y": report.worst.y,
            "n_dot_v": report.worst.n_dot_v,
            "roughness": report.worst.roughness,
            "got": report.worst.got,
            "want": report.worst.want,
        },
    })
}

fn text(report: &Audit, width: usize, height: usize) -> String {
    let l = &report.layout;
    let (nv_axis, r_axis) = match l.n_dot_v_axis {
        NdotVAxis::Columns => ("columns", "rows"),
        NdotVAxis::Rows => ("rows", "columns"),
    };
    let mut out = format!("{width}x{height} LUT\n");
    out += &format!(
        "layout: n·v along the {nv_axis} ({}), roughness along the {r_axis} ({}, {} roughness), texel {}\n",
        l.n_dot_v.name(),
        l.roughness.name(),
        l.parameter.name(),
        l.sampling.name(),
    );
    let [a, b] = l.channels.map(|c| CHANNEL_NAMES[c]);
    out += &match l.encoding {
        Encoding::ScaleBias => format!("channels: scale in {a}, bias in {b}\n"),
        Encoding::BiasAndSum => {
            format!("channels: bias in {a}, scale + bias in {b} (as Filament stores them)\n")
        }
    };
    out += &format!(
        "offset: n·v {}, roughness {}\n",
        offset_words(l.offset[0]),
        offset_words(l.offset[1])
    );
    if *l == refshade::lut::audit::Layout::SPEC {
        out += "(docs/SPEC.md's layout)\n";
    }
    let probes: Vec<String> = report
        .probe_error
        .iter()
        .map(|(m, e)| format!("{} {e:.1e}", m.name()))
        .collect();
    out += &match report.model {
        Some(m) => format!(
            "model: {} (mean probe error: {})\n",
            m.name(),
            probes.join(", ")
        ),
        None => format!(
            "model: neither (mean probe error: {}); errors below against {}\n",
            probes.join(", "),
            report.compared_with.name()
        ),
    };
    for (name, s) in [("scale", &report.scale), ("bias", &report.bias)] {
        out += &format!(
            "{name}: max {:.2e}, mean {:.2e}, p99 {:.2e}\n",
            s.max, s.mean, s.p99
        );
    }
    let w = &report.worst;
    out += &format!(
        "worst texel ({}, {}) at n·v {:.4}, roughness {:.4}: ({:.8}, {:.8}) where the integral is ({:.8}, {:.8})\n",
        w.x, w.y, w.n_dot_v, w.roughness, w.got[0], w.got[1], w.want[0], w.want[1]
    );
    out
}

/// The per-texel error as an 8-bit grey PNG in the table's own layout: black at 1e-8 or
/// less, white at 1e-1 or more, a step of grey per factor of 10^(7/255).
fn write_error_map(
    report: &Audit,
    width: usize,
    height: usize,
    path: &Path,
) -> Result<(), CliError> {
    let image = image::GrayImage::from_fn(width as u32, height as u32, |x, y| {
        let e = report.errors[y as usize * width + x as usize].max(1e-30);
        image::Luma([(((e.log10() + 8.0) / 7.0).clamp(0.0, 1.0) * 255.0).round() as u8])
    });
    image
        .save(path)
        .map_err(|e| CliError::Usage(format!("cannot write {}: {e}", path.display())))
}
