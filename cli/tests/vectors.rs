//! `refshade vectors` round-trips: every row of every function's file, read back, is the
//! catalogue's own input and f64 reference bit for bit, owed what the check owes it; the JSON
//! says the same; and a check written in Python reads a file and passes (or, given a wrong
//! formula, fails).

use std::path::{Path, PathBuf};
use std::process::Command;

use refshade::catalogue::{find, Shape, CATALOGUE};
use refshade::inputs::{owed, plan_inputs, HostilePolicy, Owed, Plan};

fn vectors(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_refshade"))
        .arg("vectors")
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("refshade-vectors-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn parse(word: &str) -> f64 {
    match word {
        "NaN" => f64::NAN,
        "inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        w => w.parse().unwrap_or_else(|e| panic!("{w}: {e}")),
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn owed_word(o: Owed) -> &'static str {
    match o {
        Owed::Tolerance => "tolerance",
        Owed::Finite => "finite",
        Owed::Nothing => "nothing",
    }
}

#[test]
fn every_csv_row_is_the_catalogue_input_and_reference() {
    let dir = scratch("all");
    let out = vectors(&[
        "all",
        "--count",
        "300",
        "--seed",
        "7",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for entry in CATALOGUE {
        let text = std::fs::read_to_string(dir.join(format!("{}.csv", entry.name))).unwrap();
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let planned = plan_inputs(
            entry.args,
            &Plan {
                count: 300,
                seed: 7,
                fragment: false,
                hostile: HostilePolicy::Report,
            },
        );
        let mut rows = 0;
        for (kind, batch) in [
            ("domain", &planned.domain),
            ("edge", &planned.edges),
            ("hostile", &planned.hostile),
        ] {
            for i in 0..batch.len() {
                let line = lines
                    .next()
                    .unwrap_or_else(|| panic!("{}: too few rows", entry.name));
                let words: Vec<&str> = line.split(',').collect();
                assert_eq!(words.len(), header.len(), "{}: {line}", entry.name);
                assert_eq!(words[0], kind, "{}: {line}", entry.name);
                let (reals, uints) = batch.row(i);
                assert_eq!(
                    words[1],
                    owed_word(owed(entry.args, reals)),
                    "{}: {line}",
                    entry.name
                );
                // The arguments, in order, then the result.
                let (mut r, mut u) = (reals.iter(), uints.iter());
                let mut at = 2;
                for a in entry.args {
                    for _ in 0..a.shape.len() {
                        let want = if a.shape == Shape::Uint {
                            f64::from(*u.next().unwrap())
                        } else {
                            *r.next().unwrap()
                        };
                        assert!(
                            same(parse(words[at]), want),
                            "{} {}: {line}",
                            entry.name,
                            header[at]
                        );
                        at += 1;
                    }
                }
                let reference = entry.eval_slices::<f64>(reals, uints).unwrap();
                for k in 0..entry.output.len() {
                    assert!(
                        same(parse(words[at + k]), reference[k]),
                        "{} {}: {line}",
                        entry.name,
                        header[at + k]
                    );
                }
                rows += 1;
            }
        }
        assert!(lines.next().is_none(), "{}: rows past the plan", entry.name);
        assert!(rows > 300, "{}", entry.name);
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_json_holds_the_same_rows() {
    let dir = scratch("json");
    let csv = dir.join("f.csv");
    let json = dir.join("f.json");
    for (format, path) in [("csv", &csv), ("json", &json)] {
        let out = vectors(&[
            "fresnel_schlick_roughness",
            "--count",
            "50",
            "--format",
            format,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let csv_rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    let json_rows = value["rows"].as_array().unwrap();
    assert_eq!(csv_rows.len(), json_rows.len());
    assert_eq!(
        value["tolerance"]["ulp"],
        find("fresnel_schlick_roughness").unwrap().tolerance.ulp
    );
    for (c, j) in csv_rows.iter().zip(json_rows) {
        let words: Vec<&str> = c.split(',').collect();
        let j = j.as_array().unwrap();
        assert_eq!(words[0], j[0].as_str().unwrap());
        for (w, v) in words[2..].iter().zip(&j[2..]) {
            let v = v.as_f64().unwrap_or_else(|| parse(v.as_str().unwrap()));
            assert!(same(parse(w), v), "{c}");
        }
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_requests_exit_2_with_one_line() {
    for args in [
        &["nope"][..],
        &["d_ggx", "--count", "0"],
        &["all", "--format", "csv"],
        &["d_ggx", "--format", "xml"],
    ] {
        let out = vectors(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    }
}

fn python() -> Option<&'static str> {
    let found = Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    // CI installs python3; elsewhere the check is skipped, unless REFSHADE_REQUIRE_PYTHON=1.
    if !found && std::env::var("REFSHADE_REQUIRE_PYTHON").as_deref() == Ok("1") {
        panic!("REFSHADE_REQUIRE_PYTHON=1, but python3 does not run");
    }
    found.then_some("python3")
}

#[test]
fn a_python_check_reads_the_vectors() {
    let Some(python) = python() else { return };
    let dir = scratch("python");
    let file = dir.join("d_ggx.csv");
    let out = vectors(&["d_ggx", "--count", "5000", "--out", file.to_str().unwrap()]);
    assert!(out.status.success());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/vectors_check.py");
    let run = |script: &Path| {
        Command::new(python)
            .arg(script)
            .arg(&file)
            .output()
            .unwrap()
    };
    let good = run(&script);
    assert!(
        good.status.success(),
        "{}",
        String::from_utf8_lossy(&good.stderr)
    );
    assert!(String::from_utf8_lossy(&good.stdout).contains("pass"));
    // The textbook denominator, (n·h)² (α² − 1) + 1, loses the peak at α → 0 even in f64.
    let wrong = std::fs::read_to_string(&script).unwrap().replace(
        "denom = (1.0 - x) * (1.0 + x) + x * x * a2",
        "denom = x * x * (a2 - 1.0) + 1.0",
    );
    let wrong_script = dir.join("wrong.py");
    std::fs::write(&wrong_script, wrong).unwrap();
    let bad = run(&wrong_script);
    assert_eq!(
        bad.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&bad.stdout)
    );
    std::fs::remove_dir_all(dir).ok();
}
