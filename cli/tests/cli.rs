//! The real `refshade` binary: `eval` against closed forms written here, its output format,
//! `list`, and every kind of bad input (exit status 2, one line on stderr, no panic).

use approx::assert_abs_diff_eq;
use std::f64::consts::PI;
use std::path::Path;
use std::process::{Command, Output};

fn refshade(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn values(args: &[&str]) -> Vec<f64> {
    let out = refshade(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect()
}

fn assert_close(args: &[&str], want: &[f64]) {
    let f32_values = values(args);
    let mut reference_args = args.to_vec();
    reference_args.push("--f64");
    let f64_values = values(&reference_args);
    assert_eq!(f32_values.len(), want.len(), "{args:?}");
    for ((a, b), w) in f32_values.iter().zip(&f64_values).zip(want) {
        assert!((a - w).abs() <= 2e-5 * w.abs(), "{args:?} f32: {a} vs {w}");
        assert!((b - w).abs() <= 1e-11 * w.abs(), "{args:?} f64: {b} vs {w}");
    }
}

fn hable(x: f64) -> f64 {
    (x * (0.15 * x + 0.05) + 0.004) / (x * (0.15 * x + 0.5) + 0.06) - 0.02 / 0.3
}

#[test]
fn eval_agrees_with_closed_forms() {
    let d = |x: f64, a: f64| a * a / (PI * (x * x * (a * a - 1.0) + 1.0).powi(2));
    assert_close(&["eval", "d_ggx", "0.5", "0.25"], &[d(0.5, 0.25)]);
    // 0.875 is exact in f32: near the peak, D's sensitivity to n·h would otherwise show the
    // rounding of the input itself (at 0.999 and α = 0.01, 2.4e-5 relative).
    assert_close(&["eval", "d_ggx", "0.875", "0.01"], &[d(0.875, 0.01)]);
    let schlick = |f0: f64, c: f64| f0 + (1.0 - f0) * (1.0 - c).powi(5);
    assert_close(
        &["eval", "fresnel_schlick", "0.04,0.5,1", "0.3"],
        &[schlick(0.04, 0.3), schlick(0.5, 0.3), schlick(1.0, 0.3)],
    );
    assert_close(&["eval", "uncharted2", "0.8"], &[hable(1.6) / hable(11.2)]);
    assert_close(
        &["eval", "srgb_to_linear", "0.5"],
        &[((0.5f64 + 0.055) / 1.055).powf(2.4)],
    );
    assert_close(&["eval", "k_direct", "0.3"], &[1.3 * 1.3 / 8.0]);
    assert_close(&["eval", "hammersley", "3", "8"], &[0.375, 0.75]);
    let reinhard_ext = |x: f64, w: f64| x * (1.0 + x / (w * w)) / (1.0 + x);
    assert_close(
        &["eval", "reinhard_extended", "2", "4"],
        &[reinhard_ext(2.0, 4.0)],
    );
}

#[test]
fn eval_prints_round_trip_digits() {
    let out = refshade(&["eval", "diffuse_lambert", "1,1,1"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text, "0.318309873 0.318309873 0.318309873\n");
    let out = refshade(&["eval", "diffuse_lambert", "1,1,1", "--f64"]);
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        "0.31830988618379069 0.31830988618379069 0.31830988618379069\n"
    );
}

#[test]
fn eval_dfg_takes_model_and_samples_in_any_position() {
    let a = values(&[
        "eval",
        "dfg",
        "0.5",
        "0.5",
        "--model",
        "height-correlated",
        "--samples",
        "256",
    ]);
    let b = values(&[
        "eval",
        "--samples=256",
        "dfg",
        "--model=height-correlated",
        "0.5",
        "0.5",
    ]);
    assert_eq!(a, b);
    let schlick = values(&["eval", "dfg", "0.5", "0.5"]);
    assert_ne!(a, schlick, "the model option changes the result");
    assert_eq!(a.len(), 2);
}

#[test]
fn negative_numbers_are_arguments_not_options() {
    assert_eq!(
        values(&["eval", "d_ggx", "-0.5", "0.25"]),
        values(&["eval", "d_ggx", "0", "0.25"])
    );
    assert_eq!(
        values(&["eval", "fresnel_schlick", "-1,0,2", "0.5"]).len(),
        3
    );
}

#[test]
fn list_names_every_function_with_formula_and_source() {
    let out = refshade(&["list"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for name in refshade::catalogue::names() {
        assert!(text.contains(&format!("{name}(")), "{name}");
    }
    assert!(text.contains("source: Trowbridge-Reitz 1975"));
    assert!(text.contains("--model schlick-ggx|height-correlated (default schlick-ggx)"));
    let markdown = refshade(&["list", "--markdown"]);
    assert_eq!(
        String::from_utf8(markdown.stdout).unwrap(),
        refshade::catalogue::markdown_table()
    );
}

#[test]
fn bad_input_exits_2_with_one_line_that_names_what_was_expected() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["eval", "nope", "1"],
            "unknown function 'nope'; expected one of: d_ggx",
        ),
        (
            &["eval", "d_ggx", "0.5"],
            "d_ggx takes 2 arguments, got 1: expected d_ggx(n_dot_h, alpha)",
        ),
        (
            &["eval", "d_ggx", "0.5", "0.2", "0.1"],
            "takes 2 arguments, got 3",
        ),
        (
            &["eval", "d_ggx", "abc", "0.2"],
            "argument n_dot_h of d_ggx: expected a number, got 'abc'",
        ),
        (
            &["eval", "fresnel_schlick", "1,2", "0.5"],
            "argument f0 of fresnel_schlick: expected 3 numbers as x,y,z, got '1,2'",
        ),
        (
            &["eval", "hammersley", "1.5", "8"],
            "argument i of hammersley: expected an integer",
        ),
        (
            &["eval", "hammersley", "-1", "8"],
            "expected an integer in [0, 4294967295]",
        ),
        (
            &["eval", "dfg", "0.5", "0.5", "--model", "ggx"],
            "expected one of schlick-ggx, height-correlated, got 'ggx'",
        ),
        (
            &["eval", "dfg", "0.5", "0.5", "--samples", "0"],
            "expected an integer in [1, 16777216], got '0'",
        ),
        (
            &["eval", "dfg", "0.5", "0.5", "--samples"],
            "option --samples needs a value",
        ),
        (
            &["eval", "d_ggx", "0.5", "0.5", "--model", "x"],
            "d_ggx has no option --model",
        ),
        (&["eval"], "eval needs a function name"),
        (&["frobnicate"], "unrecognized subcommand 'frobnicate'"),
        (&["list", "--bogus"], "unexpected argument '--bogus'"),
        (
            &[],
            "expected a command: eval, check, lut, prefilter, render, export, vectors, prove or list",
        ),
    ];
    for (args, expected) in cases {
        let out = refshade(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            stderr.lines().count(),
            1,
            "{args:?}: one line, got {stderr:?}"
        );
        assert!(
            stderr.contains(expected),
            "{args:?}: {stderr:?} should say {expected:?}"
        );
        assert!(!stderr.contains("panicked"), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn hostile_numbers_do_not_panic() {
    for word in ["nan", "inf", "-inf", "1e30", "-1e-3", "1.0000001"] {
        for name in [
            "d_ggx",
            "lambda_ggx",
            "v_smith_ggx_correlated",
            "importance_sample_ggx",
        ] {
            let entry = refshade::catalogue::find(name).unwrap();
            let mut args = vec!["eval", name];
            for a in entry.positional() {
                args.push(if a.shape == refshade::catalogue::Shape::Vec2 {
                    "0.5,0.5"
                } else {
                    word
                });
            }
            let out = refshade(&args);
            assert!(
                out.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }
}

#[test]
fn help_and_version_exit_0() {
    for args in [
        &["--help"][..],
        &["--version"],
        &["eval", "--help"],
        &["help"],
    ] {
        let out = refshade(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(!out.stdout.is_empty());
    }
}

#[test]
fn lut_writes_csv_exr_and_png_and_rejects_bad_requests() {
    let dir = std::env::temp_dir().join(format!("refshade-lut-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (model, ext, method) in [
        (
            "schlick-ggx",
            "csv",
            &["--method", "monte-carlo", "--samples", "256"][..],
        ),
        ("height-correlated", "exr", &[][..]),
        ("schlick-ggx", "png", &["--method", "quadrature"][..]),
    ] {
        let path = dir.join(format!("lut.{ext}"));
        let mut args = vec![
            "lut",
            "--model",
            model,
            "--size",
            "8",
            "--out",
            path.to_str().unwrap(),
        ];
        args.extend_from_slice(method);
        let out = refshade(&args);
        assert!(
            out.status.success(),
            "{ext}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(std::fs::metadata(&path).unwrap().len() > 0);
    }
    // The EXR holds exactly two float channels, R (scale) and G (bias).
    let meta = exr::meta::MetaData::read_from_file(dir.join("lut.exr"), false).unwrap();
    let channels: Vec<String> = meta.headers[0]
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    assert_eq!(channels, ["G", "R"]);
    assert!(meta.headers[0]
        .channels
        .list
        .iter()
        .all(|c| c.sample_type == exr::meta::attribute::SampleType::F32));
    let csv = std::fs::read_to_string(dir.join("lut.csv")).unwrap();
    assert_eq!(csv.lines().count(), 65);
    assert!(csv.starts_with("i,j,n_dot_v,roughness,scale,bias\n"));
    let bad: &[(&[&str], &str)] = &[
        (
            &["lut", "--model", "ggx", "--out", "x.csv"],
            "unknown model 'ggx'",
        ),
        (
            &["lut", "--out", "x.txt"],
            "x.txt: expected a .csv, .exr, .png or .ktx2 file",
        ),
        (
            &["lut", "--size", "0", "--out", "x.csv"],
            "LUT size must be in [1, 4096]",
        ),
        (
            &[
                "lut",
                "--method",
                "monte-carlo",
                "--samples",
                "0",
                "--out",
                "x.csv",
            ],
            "samples must be in",
        ),
        (
            &["lut", "--samples", "64", "--out", "x.csv"],
            "--samples is for --method monte-carlo",
        ),
        (
            &["lut", "--method", "gauss", "--out", "x.csv"],
            "unknown --method 'gauss'",
        ),
        (
            &["lut", "--gpu", "--out", "x.csv"],
            "--gpu bakes by Monte Carlo",
        ),
        (
            &[
                "lut",
                "--gpu",
                "--method",
                "monte-carlo",
                "--size",
                "0",
                "--out",
                "x.csv",
            ],
            "LUT size must be in [1, 4096]",
        ),
        (
            &["prefilter", "--gpu", "--method", "importance-sampled"],
            "--gpu convolves",
        ),
        (&["prefilter", "--gpu", "--size", "48"], "power-of-two size"),
    ];
    for (args, expected) in bad {
        assert_refused(args, expected);
    }
    std::fs::remove_dir_all(dir).ok();
}

/// `args` exit with status 2 and one line of stderr that contains `expected`.
fn assert_refused(args: &[&str], expected: &str) {
    let out = refshade(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(
        stderr.contains(expected) && stderr.lines().count() == 1,
        "{args:?}: {stderr}"
    );
}

#[test]
fn lut_sheen_writes_the_sheen_albedo_table_in_float_formats_only() {
    let dir = std::env::temp_dir().join(format!("refshade-sheen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["csv", "exr", "ktx2"] {
        let path = dir.join(format!("sheen.{ext}"));
        let out = refshade(&[
            "lut",
            "--sheen",
            "--size",
            "4",
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{ext}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // One float channel.
    let meta = exr::meta::MetaData::read_from_file(dir.join("sheen.exr"), false).unwrap();
    assert_eq!(meta.headers[0].channels.list.len(), 1);
    let csv = std::fs::read_to_string(dir.join("sheen.csv")).unwrap();
    assert!(csv.starts_with("i,j,n_dot_v,sheen_roughness,albedo\n"));
    assert_eq!(csv.lines().count(), 17);
    let first: f64 = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(4)
        .unwrap()
        .parse()
        .unwrap();
    // R32_SFLOAT: its one level, 16 texels of 4 bytes, ends the file, row 0 first.
    let ktx2 = std::fs::read(dir.join("sheen.ktx2")).unwrap();
    let level = &ktx2[ktx2.len() - 64..];
    let texel = f32::from_le_bytes(level[..4].try_into().unwrap());
    assert_eq!(texel, first as f32);
    for (args, expected) in [
        (
            &["lut", "--sheen", "--out", "x.png"][..],
            "expected a .csv, .exr or .ktx2 file",
        ),
        (
            &["lut", "--sheen", "--samples", "64", "--out", "x.csv"][..],
            "--samples is for --sheen --gpu",
        ),
        (
            &["lut", "--sheen", "--size", "0", "--out", "x.csv"][..],
            "LUT size must be in [1, 4096]",
        ),
        (
            &["lut", "--sheen", "--half", "--out", "x.csv"][..],
            "--half is for a .ktx2 output",
        ),
    ] {
        assert_refused(args, expected);
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn prefilter_a_uniform_environment_reports_its_radiance_everywhere() {
    let out = refshade(&[
        "prefilter",
        "--env",
        "uniform:1.5,1.5,1.5",
        "--size",
        "32",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let levels = json["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 6);
    for (l, level) in levels.iter().enumerate() {
        assert_eq!(level["level"], l);
        assert_eq!(level["size"], 32 >> l);
        assert_eq!(level["roughness"].as_f64().unwrap(), l as f64 / 5.0);
        for key in ["min", "max", "mean"] {
            for c in level[key].as_array().unwrap() {
                assert!(
                    (c.as_f64().unwrap() - 1.5).abs() < 1e-3,
                    "level {l} {key}: {c}"
                );
            }
        }
    }
    for c in json["diffuse_up"].as_array().unwrap() {
        assert_abs_diff_eq!(c.as_f64().unwrap(), 1.5, epsilon = 1e-3);
    }
    assert_eq!(json["sh9"].as_array().unwrap().len(), 9);
}

#[test]
fn prefilter_writes_one_exr_cube_per_level_and_sh9_json() {
    let dir = std::env::temp_dir().join(format!("refshade-prefilter-{}", std::process::id()));
    let out = refshade(&[
        "prefilter",
        "--size",
        "16",
        "--levels",
        "3",
        "--method",
        "importance-sampled",
        "--samples",
        "32",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for l in 0..3 {
        assert!(
            std::fs::metadata(dir.join(format!("level_{l}.exr")))
                .unwrap()
                .len()
                > 0
        );
    }
    let sh: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sh9.json")).unwrap()).unwrap();
    assert_eq!(sh["sh9"].as_array().unwrap().len(), 9);
    // A level written out loads back as an environment.
    let again = refshade(&[
        "prefilter",
        "--env",
        dir.join("level_0.exr").to_str().unwrap(),
        "--size",
        "4",
        "--levels",
        "1",
        "--json",
    ]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn malformed_environments_exit_2_with_a_clear_message() {
    let dir = std::env::temp_dir().join(format!("refshade-badenv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hdr = dir.join("broken.hdr");
    std::fs::write(
        &hdr,
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n\x02\x02",
    )
    .unwrap();
    let exr = dir.join("broken.exr");
    std::fs::write(&exr, [0x76u8, 0x2f, 0x31, 0x01, 0x02, 0x00]).unwrap();
    let missing = dir.join("missing.hdr");
    for (path, expected) in [
        (&hdr, "is not a valid .hdr or .exr image"),
        (&exr, "is not a valid .hdr or .exr image"),
        (&missing, "cannot read environment"),
    ] {
        let out = refshade(&["prefilter", "--env", path.to_str().unwrap(), "--size", "4"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains(expected)
                && stderr.contains(path.file_name().unwrap().to_str().unwrap()),
            "{stderr}"
        );
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
    let out = refshade(&["prefilter", "--env", "uniform:1,2", "--size", "4"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn render_rejects_bad_options_with_one_line() {
    let dir = std::env::temp_dir().join(format!("refshade-badrender-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.hdr");
    let jpg = dir.join("out.jpg");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--scene", "teapot"], "unknown scene 'teapot'"),
        (vec!["--size", "0"], "--size must be in [1, 2048]"),
        (vec!["--size", "9000"], "--size must be in [1, 2048]"),
        (vec!["--tonemap", "filmic"], "unknown tone mapper 'filmic'"),
        (vec!["--transfer", "rec709"], "unknown transfer 'rec709'"),
        (vec!["--output", "pq"], "unknown output transfer 'pq'"),
        (vec!["--backend", "glide"], "unknown backend 'glide'"),
        (vec!["--env", missing.to_str().unwrap()], "missing.hdr"),
        (vec!["--env", "uniform:1,-2,3"], "uniform:R,G,B"),
        (
            vec!["--size", "4", "--out", jpg.to_str().unwrap()],
            "expected a .png file",
        ),
    ];
    for (args, expected) in cases {
        let mut all = vec!["render"];
        all.extend(&args);
        let out = refshade(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    }
    std::fs::remove_dir_all(dir).ok();
}

/// `refshade render ARGS --json`, which must succeed, and its report.
fn render_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["render", "--json"];
    all.extend(args);
    let out = refshade(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = std::env::temp_dir().join(format!("refshade-render-cpu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("grid.png");
    let report = render_json(&["--size", "48", "--out", png.to_str().unwrap()]);
    assert_eq!(report["scene"], "grid");
    assert_eq!(report["size"], 48);
    assert!(report["gpu_ms"].is_null() && report["psnr_db"].is_null());
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (48, 48));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn readme_pictures_are_what_the_renderer_draws() {
    // docs/*.png are `refshade render --size 384` of each scene (CPU, f32): re-render and
    // compare, so that a change to the shading cannot leave the README's pictures stale.
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    for (file, args) in [
        ("grid.png", vec!["--scene", "grid"]),
        ("textured.png", vec!["--scene", "textured"]),
        ("furnace.png", vec!["--scene", "furnace"]),
        (
            "furnace-single-scatter.png",
            vec!["--scene", "furnace", "--single-scatter"],
        ),
    ] {
        let committed = image::open(format!("{root}/docs/{file}"))
            .unwrap()
            .to_rgb8();
        let dir = std::env::temp_dir().join(format!("refshade-readme-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fresh_path = dir.join(file);
        let mut all = vec![
            "render",
            "--size",
            "384",
            "--out",
            fresh_path.to_str().unwrap(),
        ];
        all.extend(&args);
        let out = refshade(&all);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let fresh = image::open(&fresh_path).unwrap().to_rgb8();
        assert_eq!(fresh.dimensions(), committed.dimensions(), "{file}");
        let (mut sum, mut max) = (0.0f64, 0u8);
        for (a, b) in fresh.as_raw().iter().zip(committed.as_raw()) {
            let d = a.abs_diff(*b);
            sum += f64::from(d).powi(2);
            max = max.max(d);
        }
        let mse = sum / fresh.as_raw().len() as f64;
        let psnr = 10.0 * (255.0f64.powi(2) / mse.max(1e-12)).log10();
        assert!(
            psnr >= 45.0 && max <= 3,
            "docs/{file} is stale (PSNR {psnr:.1} dB, max {max}): regenerate it with \
             `cargo run --release -- render --size 384 --out docs/{file} {}`",
            args.join(" ")
        );
        std::fs::remove_dir_all(dir).ok();
    }
}

#[test]
fn render_lights_a_scene_with_an_hdr_file() {
    let dir = std::env::temp_dir().join(format!("refshade-render-hdr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hdr = dir.join("sky.hdr");
    // A 16 x 8 equirectangular image: bright above the horizon, dark below.
    let pixels: Vec<image::Rgb<f32>> = (0..16 * 8)
        .map(|k| {
            image::Rgb(if k / 16 < 4 {
                [2.0, 2.5, 3.0]
            } else {
                [0.1, 0.08, 0.05]
            })
        })
        .collect();
    let file = std::fs::File::create(&hdr).unwrap();
    image::codecs::hdr::HdrEncoder::new(file)
        .encode(&pixels, 16, 8)
        .unwrap();
    let png = dir.join("lit.png");
    let report = render_json(&[
        "--scene",
        "furnace",
        "--size",
        "32",
        "--env",
        hdr.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    // Tone mapping is off and the output gamma encoded: the top half (sky 2-3) saturates,
    // the bottom (ground 0.1) does not, so the mean lies between.
    let mean = report["mean"][0].as_f64().unwrap();
    assert!(mean > 0.4 && mean < 0.95, "{report}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn render_without_the_asked_for_adapter_exits_3() {
    // No DirectX 12 adapter exists on Linux (or Metal off macOS): --gpu and --compare need one.
    let backend = if cfg!(target_os = "windows") {
        "metal"
    } else {
        "dx12"
    };
    for mode in [vec!["--gpu"], vec!["--compare", "never-written.png"]] {
        let mut args = vec!["render", "--size", "4", "--backend", backend];
        args.extend(&mode);
        let out = refshade(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(3), "{mode:?}: {stderr}");
        assert!(stderr.contains("no GPU adapter"), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
}

#[test]
fn env_files_that_are_not_regular_or_over_budget_exit_2_at_once() {
    // A FIFO would block a reader forever and /dev/zero never ends: neither is opened.
    let dir = std::env::temp_dir().join(format!("refshade-env-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("f.hdr");
    let made = Command::new("mkfifo").arg(&fifo).status();
    let zero = dir.join("zero.hdr");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let folder = dir.join("folder.hdr");
    std::fs::create_dir_all(&folder).unwrap();
    let (loop_a, loop_b) = (dir.join("a.hdr"), dir.join("b.hdr"));
    std::os::unix::fs::symlink(&loop_b, &loop_a).unwrap();
    std::os::unix::fs::symlink(&loop_a, &loop_b).unwrap();
    // A valid 16 x 8 image: 128 pixels.
    let small = dir.join("small.hdr");
    image::Rgb32FImage::from_pixel(16, 8, image::Rgb([0.5, 0.5, 0.5]))
        .save(&small)
        .unwrap();
    let mut cases = vec![
        (zero.clone(), "not a regular file"),
        (folder.clone(), "not a regular file"),
        (loop_a.clone(), "symbolic links"),
        (
            Path::new("/dev/zero").to_path_buf(),
            "expected a .hdr or .exr",
        ),
    ];
    if made.is_ok_and(|s| s.success()) {
        cases.push((fifo.clone(), "not a regular file"));
    }
    for (env, expected) in cases {
        let start = std::time::Instant::now();
        let out = refshade(&["prefilter", "--env", env.to_str().unwrap(), "--size", "8"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{env:?}: {stderr}");
        assert!(
            stderr.contains(expected) && stderr.lines().count() == 1,
            "{env:?}: {stderr}"
        );
        assert!(
            start.elapsed().as_secs_f64() < 1.0,
            "{env:?} took {:?}",
            start.elapsed()
        );
    }
    let small = small.to_str().unwrap();
    let over = refshade(&[
        "prefilter",
        "--env",
        small,
        "--size",
        "8",
        "--max-pixels",
        "100",
    ]);
    let stderr = String::from_utf8_lossy(&over.stderr);
    assert_eq!(over.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("16x8 = 128 pixels, over the budget of 100 (raise it with --max-pixels)"),
        "{stderr}"
    );
    let within = refshade(&[
        "prefilter",
        "--env",
        small,
        "--size",
        "8",
        "--max-pixels",
        "128",
    ]);
    assert!(
        within.status.success(),
        "{}",
        String::from_utf8_lossy(&within.stderr)
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn errors_are_one_line_with_every_missing_option_and_no_control_characters() {
    let dir = std::env::temp_dir().join(format!("refshade-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing").join("dfg.csv");
    let deep = dir.join("new").join("deeper");
    let cases: Vec<(Vec<String>, &str)> = vec![
        // clap's list of missing options, not only its first line.
        (
            vec!["lut".into(), "--size".into(), "2".into()],
            "were not provided: --out <OUT>",
        ),
        // A newline and an escape sequence in user text come back escaped.
        (
            vec!["eval".into(), "d_ggx\n".into(), "0.5".into()],
            "unknown function",
        ),
        (
            vec!["eval".into(), "d_\u{1b}[2Jggx".into(), "0.5".into()],
            "'d_\\u{1b}[2Jggx'",
        ),
        // Output paths are checked before the work.
        (
            vec!["lut".into(), "--out".into(), missing.display().to_string()],
            "its directory does not exist",
        ),
        (
            vec!["render".into(), "--out".into(), "r.jpg".into()],
            "r.jpg: expected a .png file",
        ),
        (
            vec![
                "prefilter".into(),
                "--out".into(),
                deep.display().to_string(),
            ],
            "its parent folder does not exist",
        ),
    ];
    for (args, expected) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_quick_usage_error(&args, expected);
    }
    assert!(!deep.exists() && !dir.join("new").exists());
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn eval_refuses_numbers_past_the_precision_and_indices_past_the_count() {
    for (args, expected) in [
        (vec!["eval", "d_ggx", "1e400", "0.5"], "within f32's range"),
        (vec!["eval", "d_ggx", "1e39", "0.5"], "within f32's range"),
        (
            vec!["eval", "d_ggx", "1e400", "0.5", "--f64"],
            "within f64's range",
        ),
        (
            vec!["eval", "hammersley", "5", "4"],
            "an index below the count, 4",
        ),
        (
            vec!["eval", "hammersley", "4", "4"],
            "an index below the count, 4",
        ),
    ] {
        let out = refshade(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
    // Spelled infinities and in-range values still read.
    for args in [
        vec!["eval", "d_ggx", "inf", "0.5"],
        vec!["eval", "d_ggx", "1e39", "0.5", "--f64"],
        vec!["eval", "hammersley", "3", "4"],
    ] {
        assert!(refshade(&args).status.success(), "{args:?}");
    }
}

/// The reproductions of unbounded samples and non-finite or non-unit results, through
/// the binary: each exits 2 at once or gives what the documentation promises.
#[test]
fn hostile_magnitudes_give_finite_unit_and_capped_results() {
    assert_quick_usage_error(
        &[
            "prefilter",
            "--samples",
            "4294967295",
            "--method",
            "importance-sampled",
        ],
        "samples must be in [1, 16777216], got 4294967295",
    );
    let numbers = |args: &[&str]| -> Vec<f64> {
        let out = refshade(args);
        assert!(out.status.success(), "{args:?}");
        String::from_utf8(out.stdout)
            .unwrap()
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect()
    };
    // Burley's albedo is saturated: 3e38 (and 1e308 in f64) is white, not infinity.
    for args in [
        vec![
            "eval",
            "diffuse_burley",
            "3e38,3e38,3e38",
            "0",
            "0",
            "1",
            "1",
        ],
        vec![
            "eval",
            "diffuse_burley",
            "1e308,0.5,0.5",
            "0",
            "0",
            "1",
            "1",
            "--f64",
        ],
    ] {
        let v = numbers(&args);
        assert!(
            v.iter().all(|x| x.is_finite() && *x > 0.0 && *x < 2.0),
            "{args:?}: {v:?}"
        );
    }
    // A normal far from unit length still perturbs to a unit vector.
    let n = numbers(&[
        "eval",
        "perturb_normal",
        "1e20,0,0",
        "1,0,0",
        "0,1,0",
        "1,0",
        "0,1",
        "0.5,0.5,1",
    ]);
    let length = n.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((length - 1.0).abs() < 1e-6, "{n:?}");
    // Radiance past the cap: the nine coefficients are scaled together, so the irradiance
    // stays positive (it was −2.59e17 when each was clamped on its own).
    let out = refshade(&[
        "prefilter",
        "--env",
        "uniform:1e34,1e34,1e34",
        "--size",
        "8",
        "--levels",
        "1",
        "--json",
    ]);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for up in json["diffuse_up"].as_array().unwrap() {
        let up = up.as_f64().unwrap();
        assert!(up > 1e17 && up <= 1e18, "diffuse_up {up}");
    }
}

#[cfg(unix)]
#[path = "support/peak.rs"]
mod peak;

/// The rows stream through in chunks: a hundred times the rows, about the same peak memory.
#[cfg(unix)]
#[test]
fn check_memory_does_not_grow_with_the_count() {
    // Memory is the point, not the adapter's verdict: exit 0 or 1, as long as every row went
    // through every path (an error on a path would have ended the run early).
    let at = |count: &str| {
        let run = peak::run(&["check", "--only", "d_ggx", "--count", count, "--json"]);
        assert!(
            matches!(run.code, 0 | 1),
            "check --count {count}: exit {}",
            run.code
        );
        let report: serde_json::Value = serde_json::from_str(&run.stdout).expect("one JSON object");
        let d_ggx = &report["functions"][0];
        assert!(d_ggx["error"].is_null(), "check --count {count}: {d_ggx}");
        assert_eq!(
            d_ggx["count"].as_u64(),
            count.parse().ok(),
            "check --count {count}: {d_ggx}"
        );
        run.peak_mb
    };
    let (small, large) = (at("100000"), at("10000000"));
    // 10⁷ rows held whole would be over 300 MB more (inputs, reference, results, per-row
    // errors); streamed, the peak moves by the allocator's noise (up to about 30 MB under a
    // loaded machine, where more chunks meet more threads' arenas).
    assert!(
        large < small + 64.0,
        "peak {small:.0} MB at 10⁵ rows, {large:.0} MB at 10⁷"
    );
}

#[test]
fn check_refuses_a_count_past_its_maximum_before_any_work() {
    for count in ["4294967297", "1000000000000", "18446744073709551615", "0"] {
        assert_quick_usage_error(
            &["check", "--count", count, "--only", "d_ggx"],
            &format!("--count must be in 1 to 4294967296, got {count}"),
        );
    }
}

/// `refshade args` exits 2 in under a second with one line naming `expected` and no control
/// characters.
fn assert_quick_usage_error(args: &[&str], expected: &str) {
    let start = std::time::Instant::now();
    let out = refshade(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(expected) && stderr.lines().count() == 1,
        "{args:?}: {stderr}"
    );
    assert!(
        !stderr.trim_end().chars().any(char::is_control),
        "{args:?}: {stderr:?}"
    );
    assert!(start.elapsed().as_secs_f64() < 1.0, "{args:?}");
}

/// `check --model exact` runs the twins on the naga IR evaluator: no adapter is asked for
/// (none is found with every Vulkan driver and EGL hidden), and the verdicts come from it.
#[test]
fn check_in_the_exact_model_needs_no_gpu() {
    let out = Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args([
            "check",
            "--model",
            "exact",
            "--only",
            "d_ggx,aces_hill,linear_to_srgb",
            "--count",
            "2000",
            "--json",
        ])
        .env("VK_DRIVER_FILES", "/nonexistent")
        .env("VK_ICD_FILENAMES", "/nonexistent")
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["model"], "exact");
    assert!(json["adapter"].is_null());
    let functions = json["functions"].as_array().unwrap();
    assert_eq!(functions.len(), 3);
    for f in functions {
        assert_eq!(f["pass"], true, "{f}");
        assert!(f["gpu"]["count"].as_u64().unwrap() > 1_000, "{f}");
    }
    // d_ggx's twin is the Rust body's operations in the same order: the same bits.
    assert_eq!(functions[0]["gpu"]["bit_identical"], 1.0);
    assert_quick_usage_error(
        &["check", "--model", "exact", "--backend", "gl"],
        "--model exact runs no GPU",
    );
    assert_quick_usage_error(
        &["check", "--model", "interval"],
        "expected one of gpu, exact",
    );
}
