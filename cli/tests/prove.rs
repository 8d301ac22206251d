//! `refshade prove` and `refshade::testing::gpu`: a user's WGSL BRDF proven on the GPU (the
//! furnace integrated on the host, reciprocity and values from the GPU's own results), and a
//! catalogue function proven in f64 on the CPU; each check fails where the BRDF is wrong.

use std::process::{Command, Output};

use glam::DVec3;
use refshade::brdf::{d_ggx, v_smith_ggx_correlated};
use refshade::testing::gpu::{Prove, WgslBrdf};
use refshade::testing::{values, Check, Geometry, Reciprocity};
use refshade::Alpha;

mod support;
use support::adapter;

const SHADERS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/shaders/");
/// The white furnace proper: f0 = 1, so F = 1 and the lobe keeps at most what it receives.
const CALL: &str = "cook_torrance(n_dot_v, n_dot_l, n_dot_h, v_dot_h, 0.25, vec3(1.0))";

fn shader(name: &str) -> String {
    format!("{SHADERS}{name}")
}

fn prove(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refshade"))
        .arg("prove")
        .args(args)
        .output()
        .unwrap()
}

fn json(args: &[&str]) -> (serde_json::Value, Option<i32>) {
    let mut all = vec!["--json"];
    all.extend_from_slice(args);
    let out = prove(&all);
    let parsed = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (parsed, out.status.code())
}

/// The same lobe as tests/shaders/cook_torrance.wgsl, in Rust, in f64: its CPU twin.
fn cook_torrance_twin(v: DVec3, l: DVec3) -> DVec3 {
    let g = Geometry::local(v, l);
    let alpha = Alpha(0.25);
    let f0 = DVec3::splat(1.0);
    let f = f0 + (DVec3::ONE - f0) * (1.0 - g.v_dot_h.clamp(0.0, 1.0)).powi(5);
    f * d_ggx(g.n_dot_h, alpha)
        * v_smith_ggx_correlated(g.n_dot_v.max(0.0), g.n_dot_l.max(0.0), alpha)
}

#[test]
fn a_wgsl_lobe_passes_on_the_gpu_with_the_albedo_of_its_cpu_twin() {
    let Some(gpu) = adapter() else { return };
    let source = std::fs::read_to_string(shader("cook_torrance.wgsl")).unwrap();
    let brdf = WgslBrdf::new(&source, CALL).unwrap();
    let report = gpu.prove(&brdf, &Prove::default()).unwrap();
    assert!(report.pass(), "{report}");
    let cpu = refshade::testing::furnace(cook_torrance_twin);
    for ((n_dot_v, a), (_, b)) in report.furnace.albedo.iter().zip(&cpu.albedo) {
        // f32 evaluation, f64 sums: the albedos agree to f32's precision.
        assert!(
            (a - *b).abs().max_element() < 1e-5,
            "n·v {n_dot_v}: GPU {a}, CPU {b}"
        );
    }
}

#[test]
fn a_wgsl_lobe_finite_on_the_cpu_gives_nan_at_grazing_on_the_gpu() {
    // The Rust twin guards its division (as cook_torrance_twin does through V); the shader
    // was written without the guard. Only the GPU run shows it.
    let cpu = values(cook_torrance_twin);
    assert!(cpu.pass(), "{cpu}");
    let Some(gpu) = adapter() else { return };
    let source = std::fs::read_to_string(shader("cook_torrance_unguarded.wgsl")).unwrap();
    let report = gpu
        .prove(&WgslBrdf::new(&source, CALL).unwrap(), &Prove::default())
        .unwrap();
    assert!(
        !report.values.pass() && report.values.nonfinite > 0,
        "{report}"
    );
    let (g, f) = report.values.worst.expect("a first non-finite value");
    assert!(f.is_nan(), "{f}");
    assert!(g.n_dot_v == 0.0 || g.n_dot_l == 0.0, "not grazing: {g}");
    // The same shader through the command line: exit 1, the values check named.
    let (json, code) = json(&[
        "--shader",
        &shader("cook_torrance_unguarded.wgsl"),
        "--brdf",
        CALL,
    ]);
    assert_eq!(code, Some(1), "{json}");
    assert_eq!(json["values"]["pass"], false);
    assert!(json["values"]["nonfinite"].as_u64().unwrap() > 0);
    // The quadrature's nodes are inside the hemisphere, never on the horizon: the furnace
    // cannot see a NaN there, which is why the values check exists.
    assert_eq!(json["furnace"]["pass"], true, "{json}");
}

#[test]
fn the_lobe_without_its_denominator_fails_the_furnace_and_the_fixed_one_passes() {
    if adapter().is_none() {
        return;
    }
    let (broken, code) = json(&[
        "--shader",
        &shader("cook_torrance_no_denominator.wgsl"),
        "--brdf",
        CALL,
    ]);
    assert_eq!(code, Some(1), "{broken}");
    assert_eq!(broken["furnace"]["pass"], false);
    assert!(
        broken["furnace"]["max_albedo"].as_f64().unwrap() > 1.5,
        "{broken}"
    );
    let (fixed, code) = json(&["--shader", &shader("cook_torrance.wgsl"), "--brdf", CALL]);
    assert_eq!(code, Some(0), "{fixed}");
    assert_eq!(fixed["pass"], true);
    let device = fixed["device"].as_str().unwrap();
    assert!(
        support::required_backend().is_none_or(|b| device.contains(&b)),
        "{device}"
    );
}

#[test]
fn a_lopsided_burley_fails_reciprocity_on_the_gpu() {
    let Some(gpu) = adapter() else { return };
    let source = std::fs::read_to_string(shader("burley_lopsided.wgsl")).unwrap();
    let brdf = WgslBrdf::new(&source, "burley(n_dot_v, n_dot_l, v_dot_h, 0.5, vec3(0.8))").unwrap();
    let report = gpu.prove(&brdf, &Prove::default()).unwrap();
    assert!(
        !report.reciprocity.pass() && report.reciprocity.max_asymmetry > 0.1,
        "{report}"
    );
    assert!(report.values.pass(), "{report}");
}

#[test]
fn refshades_own_wgsl_brdf_passes_on_the_gpu() {
    let Some(gpu) = adapter() else { return };
    let source = refshade::wgsl::compose(&[refshade::wgsl::Module::Brdf]);
    let call = "brdf_metallic_roughness(vec3(0.8), 0.0, 0.3, n_dot_v, n_dot_l, n_dot_h, v_dot_h)";
    let brdf = WgslBrdf::new(&source, call).unwrap();
    // The shading clamps n·v to ≥ 1e-4 and n·l to ≥ 0: reciprocal above the clamp.
    let prove = Prove {
        reciprocity: Reciprocity::new().tolerance(1e-5).min_cosine(1e-4),
        ..Prove::default()
    };
    let report = gpu.prove(&brdf, &prove).unwrap();
    assert!(report.pass(), "{report}");
}

#[test]
fn a_catalogue_function_is_proven_on_the_cpu_by_name() {
    let (lambert, code) = json(&["--brdf", "diffuse_lambert(vec3(1.0, 0.5, 0.25))"]);
    assert_eq!(code, Some(0), "{lambert}");
    assert!((lambert["furnace"]["max_albedo"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    assert_eq!(lambert["device"], "CPU (f64)");
    // A white dielectric in the metallic-roughness model reflects more than it receives near
    // grazing (docs/SPEC.md's diffuse weight ignores the specular lobe's share).
    let (white, code) = json(&[
        "--brdf",
        "brdf_metallic_roughness(vec3(1.0), 0.0, 0.0, n_dot_v, n_dot_l, n_dot_h, v_dot_h)",
        "--min-cosine",
        "1e-4",
    ]);
    assert_eq!(code, Some(1), "{white}");
    assert_eq!(white["furnace"]["pass"], false);
    assert_eq!(white["reciprocity"]["pass"], true);
}

#[test]
fn bad_calls_exit_2_with_one_line() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--brdf", "d_ggx(n_dot_h, roughness)"],
            "`roughness` is neither a number",
        ),
        (
            &["--brdf", "no_such(n_dot_h)"],
            "no catalogue function is named no_such",
        ),
        (
            &["--brdf", "diffuse_lambert(vec3(1.0))", "--width", "0"],
            "--width: expected a number in",
        ),
        (
            &[
                "--brdf",
                "diffuse_lambert(vec3(1.0))",
                "--energy-tolerance",
                "nan",
            ],
            "--energy-tolerance",
        ),
        (
            &["--brdf", "x(n_dot_v)", "--shader", "/no/such.wgsl"],
            "cannot read /no/such.wgsl",
        ),
    ];
    for (args, needle) in cases {
        let out = prove(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
    if adapter().is_none() {
        return;
    }
    let source = shader("cook_torrance.wgsl");
    let shader_cases: &[(&str, &str)] = &[
        ("cook_torrence(n_dot_v)", "cook_torrence"),
        ("cook_torrance(n_dot_v, n_dot_l)", "does not compile"),
    ];
    for (call, needle) in shader_cases {
        let out = prove(&["--shader", &source, "--brdf", call]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{call}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{call}: {stderr}");
        assert!(stderr.contains(needle), "{call}: {stderr}");
    }
}
