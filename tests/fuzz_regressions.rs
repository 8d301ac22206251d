//! The fuzz targets' checks (fuzz/checks.rs) on every input kept in fuzz/seeds/<target>/
//! (small real files the project writes, which must decode) and fuzz/regressions/<target>/
//! (inputs that once broke a check): a crash found once fails `cargo test` from then on.

#[allow(dead_code)]
#[path = "../fuzz/checks.rs"]
mod checks;

use std::path::Path;

/// Every file of `fuzz/<dir>/<target>/`, if the folder exists.
fn inputs(dir: &str, target: &str) -> Vec<(String, Vec<u8>)> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz")
        .join(dir)
        .join(target);
    let Ok(entries) = std::fs::read_dir(&folder) else {
        return Vec::new();
    };
    let mut files: Vec<(String, Vec<u8>)> = entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| (p.display().to_string(), std::fs::read(&p).unwrap()))
        .collect();
    files.sort();
    files
}

type Check = fn(&[u8]);

const TARGETS: [(&str, Check); 5] = [
    ("env_decode", checks::env_decode),
    ("lut_decode", checks::lut_decode),
    ("catalogue_eval", checks::catalogue_eval),
    ("catalogue_accuracy", checks::catalogue_accuracy),
    ("wgsl_compose", checks::wgsl_compose),
];

#[test]
fn every_kept_input_passes_its_target_s_check() {
    let mut ran = 0;
    for (target, check) in TARGETS {
        for dir in ["seeds", "regressions"] {
            for (name, bytes) in inputs(dir, target) {
                println!("{name}");
                check(&bytes);
                ran += 1;
            }
        }
    }
    assert!(ran >= 8, "only {ran} kept inputs");
}

#[test]
fn the_seeds_decode() {
    // A seed that no longer decodes would leave the fuzzer at the decoders' front doors.
    use refshade::env::EnvFormat;
    use refshade::lut::file::{decode_table, LutFile};
    let env = inputs("seeds", "env_decode");
    assert!(env.len() >= 2);
    for (name, bytes) in env {
        let format = if bytes[0] & 1 == 0 {
            EnvFormat::Hdr
        } else {
            EnvFormat::Exr
        };
        refshade::env::decode(&bytes[1..], format, 1 << 16)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let luts = inputs("seeds", "lut_decode");
    assert!(luts.len() >= 6);
    for (name, bytes) in luts {
        let format = match bytes[0] {
            0 => LutFile::Png,
            1 => LutFile::Exr,
            2 => LutFile::Hdr,
            3 => LutFile::Ktx2,
            _ => LutFile::Raw {
                width: bytes[1] as usize,
                height: bytes[2] as usize,
                channels: bytes[3] as usize,
            },
        };
        let skip = if bytes[0] >= 4 { 4 } else { 1 };
        decode_table(&bytes[skip..], format).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn sample_counts_above_the_cap_are_the_cap() {
    // The fuzzer found dfg's block loop overflowing u32 at counts near 2³²: the count is
    // clamped to MAX_SAMPLES, in the WGSL twin too.
    use refshade::ibl::{dfg, DfgModel, MAX_SAMPLES};
    use refshade::Roughness;
    let at = |samples| dfg::<f32>(0.5, Roughness(0.5), DfgModel::SchlickGgx, samples);
    assert_eq!(at(u32::MAX), at(MAX_SAMPLES));
    assert_eq!(at(0), at(1));
}
