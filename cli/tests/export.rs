//! `refshade export`: every language writes and reads back; SPIR-V and GLSL pass Khronos'
//! validators where installed (CI installs them); a chosen module brings what it needs and
//! no more; and the exported GLSL passes the GPU check for every catalogue function, so that a
//! translation defect would show as a failed check.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use refshade::catalogue::CATALOGUE;

mod support;
use support::adapter;

fn refshade(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("refshade-export-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn export(dir: &Path, args: &[&str]) -> PathBuf {
    let mut all = vec!["export", "--out", dir.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = refshade(&all);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = String::from_utf8_lossy(&out.stdout);
    PathBuf::from(line.split(':').next().unwrap())
}

/// A Khronos validator's verdict on `file`, or None when the tool is not installed (a
/// failure under REFSHADE_REQUIRE_TOOLS=1, as in CI).
fn validator(tool: &str, file: &Path) -> Option<Output> {
    match Command::new(tool).arg(file).output() {
        Ok(out) => Some(out),
        Err(_) if std::env::var("REFSHADE_REQUIRE_TOOLS").as_deref() == Ok("1") => {
            panic!("REFSHADE_REQUIRE_TOOLS=1, but {tool} does not run")
        }
        Err(_) => {
            eprintln!("skipping {tool}: not installed");
            None
        }
    }
}

#[test]
fn every_language_exports_and_validates() {
    let dir = scratch("all");
    for (lang, version) in [
        ("glsl", "450"),
        ("glsl", "es310"),
        ("hlsl", "5.1"),
        ("hlsl", "6.0"),
        ("msl", "1.2"),
        ("msl", "2.4"),
    ] {
        let file = export(&dir, &["--lang", lang, "--version", version]);
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(
            text.contains("refshade 0.1.0 shading library"),
            "{lang} {version}"
        );
        // The library's own names, not naga's `uncharted2_`.
        for name in [
            "d_ggx",
            "uncharted2",
            "fresnel_schlick_f90",
            "sh9_irradiance",
        ] {
            assert!(
                text.contains(&format!("{name}(")),
                "{lang} {version}: {name}"
            );
        }
        if lang == "glsl" {
            assert!(text.starts_with("#version"), "{lang} {version}");
            assert!(text.contains("fragment_perturb_normal("));
            if let Some(out) = validator("glslangValidator", &file) {
                assert!(
                    out.status.success(),
                    "{version}: {}",
                    String::from_utf8_lossy(&out.stdout)
                );
            }
        }
    }
    for lang in ["spirv", "wgsl"] {
        let file = export(&dir, &["--lang", lang]);
        if lang == "spirv" {
            if let Some(out) = validator("spirv-val", &file) {
                assert!(
                    out.status.success(),
                    "{}",
                    String::from_utf8_lossy(&out.stderr)
                );
            }
        }
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_module_brings_its_dependencies_and_no_more() {
    let dir = scratch("ibl");
    let file = export(&dir, &["--lang", "hlsl", "--module", "ibl"]);
    let text = std::fs::read_to_string(file).unwrap();
    assert!(text.contains("modules brdf, anisotropy, ibl"));
    assert!(text.contains("dfg(") && text.contains("lambda_ggx("));
    assert!(!text.contains("aces_hill("));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_exports_exit_2_with_one_line() {
    let dir = scratch("bad");
    let d = dir.to_str().unwrap();
    for args in [
        &["export", "--lang", "glsl", "--version", "es300", "--out", d][..],
        &["export", "--lang", "spirv", "--version", "1.5", "--out", d],
        &["export", "--lang", "msl", "--module", "nope", "--out", d],
        &["export", "--lang", "cobol", "--out", d],
    ] {
        let out = refshade(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_glsl_export_passes_the_check_for_every_function() {
    if adapter().is_none() {
        return;
    }
    let dir = scratch("check");
    let file = export(&dir, &["--lang", "glsl"]);
    let mut failed = Vec::new();
    for entry in CATALOGUE {
        let out = refshade(&[
            "check",
            "--shader",
            file.to_str().unwrap(),
            "--against",
            entry.name,
            "--count",
            "5000",
            "--hostile",
            "fail",
            "--json",
        ]);
        if out.status.code() != Some(0) {
            failed.push(format!(
                "{}: {}{}",
                entry.name,
                String::from_utf8_lossy(&out.stderr),
                String::from_utf8_lossy(&out.stdout)
                    .chars()
                    .take(400)
                    .collect::<String>()
            ));
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
    std::fs::remove_dir_all(dir).ok();
}
