//! `refshade lut --audit`: LUTs written in wrong layouts on purpose, in every file format the
//! audit reads, each named correctly; refshade's own LUT shown within 1e-6; bad requests
//! refused before any work.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use refshade::ibl::DfgModel;
use refshade::lut::dfg_quadrature;
use refshade::lut::file::{ktx2_bytes, Ktx2Format};

const N: usize = 32;

fn refshade(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args(args)
        .output()
        .expect("the refshade binary runs")
}

/// A scratch directory of its own for each test (they run in parallel).
fn dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("refshade-audit-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn centre(i: usize) -> f64 {
    (i as f64 + 0.5) / N as f64
}

/// Texels row by row, each (scale, bias) at the coordinates `at` gives texel (x, y).
fn texels(at: impl Fn(usize, usize) -> (f64, f64)) -> Vec<[f64; 2]> {
    (0..N * N)
        .map(|k| {
            let (nv, r) = at(k % N, k / N);
            dfg_quadrature(nv, r, DfgModel::HeightCorrelated, 5)
        })
        .collect()
}

fn audit_json(file: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["lut", "--audit", file.to_str().unwrap(), "--json"];
    args.extend(extra);
    let out = refshade(&args);
    assert!(
        out.status.success(),
        "{file:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    println!("{}: {}", file.display(), report["layout"]);
    report
}

#[test]
fn refshade_s_own_luts_in_every_format_read_back_within_1e6_or_their_quantisation() {
    let dir = dir("own");
    // (file, the largest error its storage allows): f32 the baker's 1e-7, 16-bit half a step,
    // f16 half an ulp at 1 (2.4e-4).
    for (name, bound) in [
        ("own.exr", 1e-6),
        ("own.ktx2", 1e-6),
        ("own.png", 0.5 / 65535.0 + 1e-7),
    ] {
        let file = dir.join(name);
        let out = refshade(&[
            "lut",
            "--size",
            "32",
            "--model",
            "height-correlated",
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(out.status.success());
        let report = audit_json(&file, &[]);
        assert_eq!(report["layout"]["spec"], true, "{name}");
        assert_eq!(report["model"], "height-correlated", "{name}");
        for term in ["scale", "bias"] {
            let max = report[term]["max"].as_f64().unwrap();
            assert!(max < bound, "{name} {term}: {max:.2e}");
        }
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn every_wrong_layout_in_every_format_is_named() {
    let dir = dir("layouts");
    let e = |i: usize| i as f64 / (N - 1) as f64;
    // Flipped in roughness, as an 8-bit PNG (R scale, G bias, B and A constant).
    let flipped = texels(|x, y| (centre(x), centre(N - 1 - y)));
    let png8 = dir.join("flipped.png");
    image::RgbaImage::from_fn(N as u32, N as u32, |x, y| {
        let [s, b] = flipped[y as usize * N + x as usize];
        let q = |v: f64| (v * 255.0).round() as u8;
        image::Rgba([q(s), q(b), 0, 255])
    })
    .save(&png8)
    .unwrap();
    let r = audit_json(&png8, &[]);
    assert_eq!(r["layout"]["roughness"], "decreasing");
    assert_eq!(r["layout"]["n_dot_v"], "increasing");
    assert_eq!(r["model"], "height-correlated");

    // Transposed, as a 16-bit PNG.
    let transposed = texels(|x, y| (centre(y), centre(x)));
    let png16 = dir.join("transposed.png");
    image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_fn(N as u32, N as u32, |x, y| {
        let [s, b] = transposed[y as usize * N + x as usize];
        let q = |v: f64| (v * 65535.0).round() as u16;
        image::Rgb([q(s), q(b), 0])
    })
    .save(&png16)
    .unwrap();
    let r = audit_json(&png16, &[]);
    assert_eq!(r["layout"]["n_dot_v_axis"], "rows");

    // α for r, as a float HDR (RGBE keeps about 8 bits of mantissa).
    let alpha = texels(|x, y| (centre(x), centre(y).sqrt()));
    let hdr = dir.join("alpha.hdr");
    image::Rgb32FImage::from_fn(N as u32, N as u32, |x, y| {
        let [s, b] = alpha[y as usize * N + x as usize];
        image::Rgb([s as f32, b as f32, 0.0])
    })
    .save(&hdr)
    .unwrap();
    let r = audit_json(&hdr, &[]);
    assert_eq!(r["layout"]["roughness_parameter"], "alpha");

    // Edges, as RGBA32F KTX2, with scale and bias swapped into B and R.
    let edges = texels(|x, y| (e(x), e(y)));
    let data: Vec<u8> = edges
        .iter()
        .flat_map(|[s, b]| [*b as f32, 0.5, *s as f32, 1.0])
        .flat_map(f32::to_le_bytes)
        .collect();
    let ktx = dir.join("edges.ktx2");
    std::fs::write(
        &ktx,
        ktx2_bytes(Ktx2Format::R32G32B32A32_SFLOAT, N, N, &data),
    )
    .unwrap();
    let r = audit_json(&ktx, &[]);
    assert_eq!(r["layout"]["sampling"], "edges");
    assert_eq!(r["layout"]["channels"], serde_json::json!(["B", "R"]));

    // Half a texel off along n·v, as RG16F KTX2.
    let half_off = texels(|x, y| (centre(x) + 0.5 / N as f64, centre(y)));
    let data: Vec<u8> = half_off
        .iter()
        .flat_map(|t| t.map(|v| half::f16::from_f64(v).to_le_bytes()))
        .flatten()
        .collect();
    let ktx = dir.join("half-texel.ktx2");
    std::fs::write(&ktx, ktx2_bytes(Ktx2Format::R16G16_SFLOAT, N, N, &data)).unwrap();
    let r = audit_json(&ktx, &[]);
    let off = r["layout"]["offset_texels"]["n_dot_v"].as_f64().unwrap();
    assert!((off - 0.5).abs() < 0.05, "{off}");
    assert_eq!(r["layout"]["offset_texels"]["roughness"], 0.0);

    // A texel off along roughness, as raw f32.
    let texel_off = texels(|x, y| (centre(x), centre(y) + 1.0 / N as f64));
    let raw = dir.join("texel.f32");
    let data: Vec<u8> = texel_off
        .iter()
        .flat_map(|t| t.map(|v| (v as f32).to_le_bytes()))
        .flatten()
        .collect();
    std::fs::write(&raw, data).unwrap();
    let r = audit_json(&raw, &["--dims", "32x32", "--channels", "2"]);
    let off = r["layout"]["offset_texels"]["roughness"].as_f64().unwrap();
    assert!((off - 1.0).abs() < 0.05, "{off}");

    // Filament's (bias, scale + bias), as raw f16 (told apart from f32 by the length).
    let own = texels(|x, y| (centre(x), centre(y)));
    let raw = dir.join("filament.bin");
    let data: Vec<u8> = own
        .iter()
        .flat_map(|[s, b]| [*b, s + b].map(|v| half::f16::from_f64(v).to_le_bytes()))
        .flatten()
        .collect();
    std::fs::write(&raw, data).unwrap();
    let r = audit_json(&raw, &["--dims", "32x32", "--channels", "2"]);
    assert_eq!(r["layout"]["encoding"], "bias-and-sum");

    // The error map: one grey texel per LUT texel.
    let map = dir.join("map.png");
    let out = refshade(&[
        "lut",
        "--audit",
        png8.to_str().unwrap(),
        "--error-map",
        map.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("roughness along the rows (decreasing"),
        "{text}"
    );
    let grey = image::open(&map).unwrap().into_luma8();
    assert_eq!(grey.dimensions(), (N as u32, N as u32));
    // 8-bit rounding is up to 2e-3: about 206 of 255 on the map's scale; none is near white.
    assert!(
        grey.pixels().all(|p| p.0[0] < 230),
        "{:?}",
        grey.pixels().map(|p| p.0[0]).max()
    );
    assert!(grey.pixels().any(|p| p.0[0] > 150));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_audits_exit_2_with_one_line_before_any_work() {
    let dir = dir("bad");
    let folder = dir.join("folder.png");
    std::fs::create_dir_all(&folder).unwrap();
    let short = dir.join("short.f32");
    std::fs::write(&short, [0u8; 100]).unwrap();
    let tiny = dir.join("tiny.png");
    image::RgbImage::new(4, 4).save(&tiny).unwrap();
    let grey = dir.join("grey.png");
    image::GrayImage::new(16, 16).save(&grey).unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--audit".into(), s(&dir.join("missing.png"))],
            "No such file",
        ),
        (vec!["--audit".into(), s(&folder)], "not a regular file"),
        (
            vec!["--audit".into(), s(&short)],
            "expected a .png, .exr, .hdr or .ktx2",
        ),
        (
            vec![
                "--audit".into(),
                s(&short),
                "--dims".into(),
                "32x32".into(),
                "--channels".into(),
                "2".into(),
            ],
            "neither f16 nor f32",
        ),
        (
            vec![
                "--audit".into(),
                s(&short),
                "--dims".into(),
                "32by32".into(),
                "--channels".into(),
                "2".into(),
            ],
            "--dims takes WIDTHxHEIGHT",
        ),
        (
            vec!["--audit".into(), s(&short), "--dims".into(), "32x32".into()],
            "both --dims",
        ),
        (vec!["--audit".into(), s(&tiny)], "sides in [8, 4096]"),
        (vec!["--audit".into(), s(&grey)], "2 to 4 channels"),
        (
            vec![
                "--audit".into(),
                s(&tiny),
                "--error-map".into(),
                s(&dir.join("map.jpg")),
            ],
            "expected a .png file",
        ),
        (
            vec![
                "--audit".into(),
                s(&tiny),
                "--error-map".into(),
                s(&dir.join("no/such/map.png")),
            ],
            "directory does not exist",
        ),
        (
            vec!["--out".into(), s(&dir.join("x.csv")), "--half".into()],
            "--half is for a .ktx2",
        ),
        (
            vec!["--audit".into(), s(&tiny), "--size".into(), "64".into()],
            "cannot be used with",
        ),
    ];
    for (args, expected) in cases {
        let mut all = vec!["lut".to_string()];
        all.extend(args);
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        let out = refshade(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {stderr}");
        assert!(
            stderr.contains(expected) && stderr.lines().count() == 1,
            "{all:?}: {stderr}"
        );
    }
    std::fs::remove_dir_all(dir).ok();
}
