//! `refshade check --shader FILE --against TERM` through the binary, with shading functions
//! written in the style of public engines (tests/shaders/): each verdict fails where the
//! function is wrong and only there, and bad calls exit 2 with one line.

use std::process::{Command, Output};

mod support;
use support::adapter;

fn check(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_refshade"))
        .arg("check")
        .args(args)
        .output()
        .unwrap()
}

/// The JSON report of a check that ran, with its exit status.
fn report(args: &[&str]) -> (serde_json::Value, Option<i32>) {
    let mut all = vec!["--json", "--count", "100000"];
    all.extend_from_slice(args);
    let out = check(&all);
    let json = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (json, out.status.code())
}

/// `check` with `args` exits 2 with one line on standard error that contains `needle`.
fn assert_refused(args: &[&str], needle: &str) {
    let out = check(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr}");
}

/// The verdicts that failed.
fn failed(json: &serde_json::Value) -> Vec<String> {
    json["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v["pass"] == false)
        .map(|v| v["verdict"].as_str().unwrap().to_string())
        .collect()
}

const SHADERS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/shaders/");

fn shader(name: &str) -> String {
    format!("{SHADERS}{name}")
}

#[test]
fn the_unfactored_ggx_fails_accuracy_with_its_real_error() {
    if adapter().is_none() {
        return;
    }
    let narrowed = [
        "--call",
        "D_GGX(alpha, n_dot_h)",
        "--domain",
        "alpha=0.002..1",
    ];
    let (factored, code) = report(
        &[
            &[
                "--shader",
                &shader("ggx_factored.wgsl"),
                "--against",
                "d_ggx",
            ],
            &narrowed[..],
        ]
        .concat(),
    );
    assert_eq!(code, Some(0), "{factored}");
    assert!(factored["gpu"]["max_ulp"].as_f64().unwrap() <= 8.0);
    let (unfactored, code) = report(
        &[
            &[
                "--shader",
                &shader("ggx_unfactored.wgsl"),
                "--against",
                "d_ggx",
            ],
            &narrowed[..],
        ]
        .concat(),
    );
    assert_eq!(code, Some(1));
    assert_eq!(failed(&unfactored)[0], "accuracy", "{unfactored}");
    // The error is finite and large: the cancellation near the peak, not a NaN on an edge.
    let gpu = &unfactored["gpu"];
    assert!(gpu["max_ulp"].as_f64().unwrap() > 100.0, "{gpu}");
    assert!(gpu["max_ulp"].as_f64().unwrap().is_finite());
    assert_eq!(gpu["nonfinite"], 0);
    assert!(gpu["p50_ulp"].as_f64().unwrap() < 2.0, "{gpu}");
    let worst = gpu["worst_input"].as_array().unwrap();
    assert!(
        worst[0].as_f64().unwrap() > 0.99,
        "near the peak: {worst:?}"
    );
}

#[test]
fn an_unclamped_pow_schlick_fails_only_its_hostile_verdict() {
    if adapter().is_none() {
        return;
    }
    let args = [
        "--shader",
        &shader("schlick_pow.wgsl"),
        "--against",
        "fresnel_schlick",
        "--function",
        "F_Schlick",
    ];
    let (json, code) = report(&args);
    assert_eq!(failed(&json), ["hostile"], "{json}");
    assert_eq!(
        code,
        Some(0),
        "the hostile verdict does not count by default"
    );
    let counted = [&args[..], &["--hostile", "fail"]].concat();
    let (json, code) = report(&counted);
    assert_eq!(failed(&json), ["hostile"]);
    assert_eq!(code, Some(1), "--hostile=fail counts it");
    let skipped = [&args[..], &["--hostile", "skip"]].concat();
    let (json, code) = report(&skipped);
    assert!(json["hostile"].is_null());
    assert_eq!(code, Some(0));
}

#[test]
fn a_glsl_smith_visibility_with_its_own_guard_is_checked() {
    if adapter().is_none() {
        return;
    }
    let args = [
        "--shader",
        &shader("smith_correlated.frag"),
        "--against",
        "v_smith_ggx_correlated",
        "--call",
        "V_GGX(n_dot_l, n_dot_v, alpha)",
    ];
    // At the horizon the guard returns 0 where the catalogue clamps the cosines to a floor.
    let (json, code) = report(&args);
    assert_eq!(code, Some(1));
    assert!(failed(&json).contains(&"edges".to_string()), "{json}");
    // Inside what a renderer guarantees, it is accurate.
    let narrowed = [
        &args[..],
        &["--domain", "n_dot_v=0.001..1,n_dot_l=0.001..1"],
    ]
    .concat();
    let (json, code) = report(&narrowed);
    assert_eq!(code, Some(0), "{json}");
    assert!(json["gpu"]["max_ulp"].as_f64().unwrap() <= 6.0);
}

#[test]
fn refshades_own_brdf_passes_every_verdict_for_every_brdf_term() {
    if adapter().is_none() {
        return;
    }
    let brdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../shaders/brdf.wgsl");
    for entry in refshade::catalogue::CATALOGUE
        .iter()
        .filter(|e| e.module == refshade::wgsl::Module::Brdf)
    {
        let (json, code) = report(&[
            "--shader",
            brdf,
            "--against",
            entry.name,
            "--hostile",
            "fail",
        ]);
        assert_eq!(code, Some(0), "{}: {json}", entry.name);
        assert!(failed(&json).is_empty(), "{}: {json}", entry.name);
    }
}

#[test]
fn bad_shaders_and_calls_exit_2_with_one_line_naming_what_to_change() {
    let unfactored = shader("ggx_unfactored.wgsl");
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "--shader",
                &unfactored,
                "--against",
                "d_ggx",
                "--call",
                "D_GGX(alpha, roughness)",
            ],
            "roughness",
        ),
        (
            &[
                "--shader",
                &unfactored,
                "--against",
                "d_ggx",
                "--call",
                "D_GGX(alpha, n_dot_h, 1.0)",
            ],
            "Requires 2 arguments",
        ),
        (
            &[
                "--shader",
                &shader("schlick_pow.wgsl"),
                "--against",
                "fresnel_schlick",
                "--function",
                "F_Schlick_scalar",
            ],
            "takes 3 argument(s)",
        ),
        (
            &[
                "--shader",
                &shader("schlick_overloads.glsl"),
                "--against",
                "fresnel_schlick",
                "--function",
                "F_Schlick",
            ],
            "overloaded",
        ),
        (
            &["--shader", &unfactored, "--against", "d_gg"],
            "unknown function 'd_gg'",
        ),
        (
            &[
                "--shader",
                &unfactored,
                "--against",
                "fresnel_schlick",
                "--function",
                "D_GGX",
            ],
            "vec3<f32>",
        ),
        (
            &[
                "--shader",
                &unfactored,
                "--against",
                "d_ggx",
                "--function",
                "nope",
            ],
            "D_GGX",
        ),
        (
            &[
                "--shader",
                &unfactored,
                "--against",
                "d_ggx",
                "--domain",
                "alpha=0..2",
            ],
            "inside 0..1",
        ),
        (&["--shader", &unfactored], "--against TERM"),
        (&["--against", "d_ggx"], "--shader FILE"),
    ];
    for (args, needle) in cases {
        assert_refused(args, needle);
    }
    let dir = std::env::temp_dir().join(format!("refshade-shader-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text, needle) in [
        (
            "imports.wgsl",
            "#import bevy_pbr::utils\nfn f(x: f32) -> f32 { return x; }\n",
            "naga_oil",
        ),
        (
            "wesl.wgsl",
            "import package::brdf::d_ggx;\nfn f(x: f32) -> f32 { return x; }\n",
            "WESL",
        ),
        (
            "const_in.glsl",
            "float F(const in float f0, float v) { return f0; }\n",
            "`const in`",
        ),
        (
            "reserved.wgsl",
            "fn refshade_harness_x(x: f32) -> f32 { return x; }\n",
            "reserves",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let args = [
            "--shader",
            path.to_str().unwrap(),
            "--against",
            "d_ggx",
            "--function",
            "F",
        ];
        assert_refused(&args, needle);
    }
}

#[test]
fn a_user_group_0_binding_moves_the_harness_to_a_free_group() {
    if adapter().is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("refshade-group-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bound.wgsl");
    std::fs::write(
        &path,
        "@group(0) @binding(0) var<uniform> view: vec4<f32>;\n\
         fn lambert(albedo: vec3<f32>) -> vec3<f32> { return albedo * 0.31830988618379067; }\n",
    )
    .unwrap();
    let (json, code) = report(&[
        "--shader",
        path.to_str().unwrap(),
        "--against",
        "diffuse_lambert",
        "--function",
        "lambert",
    ]);
    assert_eq!(code, Some(0), "{json}");
}

#[test]
fn an_ill_conditioned_row_still_owes_a_finite_result() {
    if adapter().is_none() {
        return;
    }
    // ξ past 0.999 is ill-conditioned, so its accuracy is not compared; the NaN that a
    // sampler guarding ξ from below only gives there still fails the hostile verdict.
    let args = [
        "--shader",
        &shader("ggx_sample_unclamped.wgsl"),
        "--against",
        "importance_sample_ggx",
        "--function",
        "ImportanceSampleGGX",
        "--hostile",
        "fail",
    ];
    let (json, code) = report(&args);
    assert_eq!(failed(&json), ["hostile"], "{json}");
    assert_eq!(code, Some(1));
    let hostile = &json["hostile"];
    assert_eq!(hostile["errors"]["failures"], 0, "{hostile}");
    assert_eq!(hostile["errors"]["nonfinite"], 0, "{hostile}");
    assert!(hostile["ill_conditioned_nonfinite"].as_u64().unwrap() > 0);
    let first = hostile["ill_conditioned_nonfinite_input"]
        .as_array()
        .unwrap();
    assert!(first[1].as_f64().unwrap() > 1.0, "ξ.y past 1: {first:?}");
}

/// The command line with every Vulkan driver and EGL hidden, so that no adapter is found.
fn without_drivers() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_refshade"));
    c.env("VK_DRIVER_FILES", "/nonexistent")
        .env("VK_ICD_FILENAMES", "/nonexistent")
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent");
    c
}

/// `refshade check --json` in the number model `model` with `args`, with every Vulkan
/// driver and EGL hidden: its JSON and exit status.
fn check_in_model(model: &str, args: &[&str]) -> (serde_json::Value, Option<i32>) {
    let out = without_drivers()
        .args(["check", "--model", model, "--json"])
        .args(args)
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    assert_eq!(json["model"], model);
    assert!(json["adapter"].is_null());
    (json, out.status.code())
}

/// `check --shader --model exact` on the naga IR evaluator, with every Vulkan driver and EGL
/// hidden, so that no adapter could be found: the same verdicts as on a GPU, from the model.
#[test]
fn users_wgsl_and_glsl_are_checked_in_the_exact_model_without_a_gpu() {
    let run = |args: &[&str]| check_in_model("exact", &[&["--count", "20000"], args].concat());
    let ggx = |file: &str| {
        run(&[
            "--shader",
            &shader(file),
            "--against",
            "d_ggx",
            "--call",
            "D_GGX(alpha, n_dot_h)",
            "--domain",
            "alpha=0.002..1",
        ])
    };
    let (factored, code) = ggx("ggx_factored.wgsl");
    assert_eq!(code, Some(0), "{factored}");
    let (unfactored, code) = ggx("ggx_unfactored.wgsl");
    assert_eq!(code, Some(1), "{unfactored}");
    assert_eq!(failed(&unfactored)[0], "accuracy", "{unfactored}");
    assert!(unfactored["gpu"]["max_ulp"].as_f64().unwrap() > 100.0);
    // GLSL, translated by naga, through the same evaluator.
    let glsl = [
        "--shader",
        &shader("smith_correlated.frag"),
        "--against",
        "v_smith_ggx_correlated",
        "--call",
        "V_GGX(n_dot_l, n_dot_v, alpha)",
        "--domain",
        "n_dot_v=0.001..1,n_dot_l=0.001..1",
    ];
    let (json, code) = run(&glsl);
    assert_eq!(code, Some(0), "{json}");
    assert!(json["gpu"]["max_ulp"].as_f64().unwrap() <= 6.0, "{json}");
    // The hostile table in the model: an unclamped pow Schlick fails it, and only it.
    let (json, code) = run(&[
        "--shader",
        &shader("schlick_pow.wgsl"),
        "--against",
        "fresnel_schlick",
        "--function",
        "F_Schlick",
        "--hostile",
        "fail",
    ]);
    assert_eq!(failed(&json), ["hostile"], "{json}");
    assert_eq!(code, Some(1));
}

#[test]
fn the_pow_schlick_may_fail_on_a_conformant_gpu_at_every_count_and_pow_decides_it() {
    // With every Vulkan and EGL driver hidden: the conformant model needs none. At each
    // count the exact result passes everywhere, and some rows reach past the 10-ulp bound
    // on some conformant GPU, by pow's exp2(y · log2 x) allowance (at VoH = 1, pow(0, 5) is
    // outside log2's domain: anything).
    for count in ["10000", "100000"] {
        let (json, code) = check_in_model(
            "conformant",
            &[
                "--count",
                count,
                "--shader",
                &shader("schlick_pow.wgsl"),
                "--against",
                "fresnel_schlick",
                "--function",
                "F_Schlick",
                "--hostile",
                "skip",
            ],
        );
        assert_eq!(code, Some(1), "{json}");
        assert_eq!(failed(&json), ["conformant"], "{json}");
        let c = &json["conformant"];
        assert_eq!(c["fails"], 0, "{c}");
        assert_eq!(c["exact_outside"], 0, "{c}");
        assert!(c["may_fail"].as_u64().unwrap() > 0, "{c}");
        let decided = c["blamed"][0]["op"].as_str().unwrap();
        assert!(decided.starts_with("pow"), "{c}");
        assert!(
            c["worst_blame"]
                .as_str()
                .unwrap()
                .starts_with("pow of x <= 0"),
            "{c}"
        );
    }
}

/// Whether glslangValidator is on PATH; without it (outside CI) the HLSL tests say so and
/// skip, and in CI, which installs glslang-tools, that is a failure.
fn have_glslang() -> bool {
    let found = Command::new("glslangValidator")
        .arg("--version")
        .output()
        .is_ok();
    assert!(
        found || std::env::var("CI").is_err(),
        "CI=true, but glslangValidator is not on PATH"
    );
    if !found {
        eprintln!("skipping: glslangValidator is not on PATH (apt-get install glslang-tools)");
    }
    found
}

#[test]
fn hlsl_and_spirv_functions_are_checked_without_a_gpu() {
    if !have_glslang() {
        return;
    }
    let hlsl = shader("schlick.hlsl");
    let term = ["--against", "fresnel_schlick", "--function", "F_Schlick"];
    let count = ["--count", "20000", "--hostile", "skip"];
    let (json, code) = check_in_model("exact", &[&["--shader", &hlsl][..], &term, &count].concat());
    assert_eq!(code, Some(0), "{json}");
    assert!(json["gpu"]["max_ulp"].as_f64().unwrap() <= 10.0, "{json}");
    // In the conformant model no row fails with the exact result; this form
    // (f0 + (1 − f0) m⁵) may reach past 10 ULP on a row or so of 20,000 on some GPU.
    let (hlsl_json, _) = check_in_model(
        "conformant",
        &[&["--shader", &hlsl][..], &term, &count].concat(),
    );
    let conformant = &hlsl_json["conformant"];
    assert_eq!(conformant["fails"], 0, "{hlsl_json}");
    assert_eq!(conformant["exact_outside"], 0, "{hlsl_json}");
    assert!(conformant["may_fail"].as_u64().unwrap() < 10, "{hlsl_json}");
    // The same function as a SPIR-V module, compiled as a renderer's build would (glslang
    // mangles its name to `F_Schlick(vf3;f1;` and passes its parameters by pointer).
    let dir = std::env::temp_dir().join(format!("refshade-spirv-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = dir.join("schlick.hlsl");
    let module = dir.join("schlick.spv");
    std::fs::write(
        &source,
        format!(
            "{}\nfloat4 main() : SV_Target {{ return float4(F_Schlick(float3(0.5, 0.5, 0.5), 0.5), 1.0); }}\n",
            std::fs::read_to_string(&hlsl).unwrap()
        ),
    )
    .unwrap();
    let out = Command::new("glslangValidator")
        .args(["-D", "-V", "-Od", "-S", "frag", "-e", "main", "-o"])
        .args([&module, &source])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let spv = module.display().to_string();
    // The module reads as the HLSL did: the same rows in the same classes.
    let (json, _) = check_in_model(
        "conformant",
        &[&["--shader", &spv][..], &term, &count].concat(),
    );
    assert_eq!(json["conformant"], hlsl_json["conformant"], "{json}");
    assert_eq!(json["gpu"], hlsl_json["gpu"], "{json}");
    // Compiled with inlining, the function is gone: the error says how to keep it.
    let inlined = dir.join("inlined.spv");
    let out = Command::new("glslangValidator")
        .args(["-D", "-V", "-S", "frag", "-e", "main", "-o"])
        .args([&inlined, &source])
        .output()
        .unwrap();
    assert!(out.status.success());
    let out = Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args(["check", "--model", "exact", "--shader"])
        .arg(&inlined)
        .args(term)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("-Od") && err.lines().count() == 1, "{err}");
}

#[test]
fn hlsl_without_glslang_or_with_a_call_is_refused_in_one_line() {
    let hlsl = shader("schlick.hlsl");
    for (args, path, says) in [
        (
            vec!["--function", "F_Schlick"],
            "/nonexistent",
            "needs glslangValidator on PATH",
        ),
        (
            vec!["--call", "F_Schlick(f0, v_dot_h)"],
            env!("PATH"),
            "--call is written in WGSL or GLSL",
        ),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_refshade"))
            .args([
                "check",
                "--model",
                "exact",
                "--against",
                "fresnel_schlick",
                "--shader",
                &hlsl,
            ])
            .args(&args)
            .env("PATH", path)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says) && err.lines().count() == 1, "{err}");
    }
}

#[test]
fn without_an_adapter_or_a_model_the_shader_is_checked_in_the_conformant_model() {
    let schlick = ["--against", "fresnel_schlick", "--function", "F_Schlick"];
    let out = without_drivers()
        .args(["check", "--json", "--count", "2000", "--shader"])
        .arg(shader("schlick_pow.wgsl"))
        .args(schlick)
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["model"], "conformant", "{json}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("checking in the conformant model instead"),
        "{err}"
    );
    // With --require-gpu, no adapter is an error, as before.
    let out = without_drivers()
        .args(["check", "--require-gpu", "--shader"])
        .arg(shader("schlick_pow.wgsl"))
        .args(schlick)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
}

/// A function whose loop never ends, or that reads a binding, is refused in one line by the
/// preflight in the exact model, before any GPU work (on a device the loop would hang the
/// command, and the binding crash it in wgpu's error handler).
#[test]
fn a_runaway_loop_or_a_binding_is_refused_before_the_gpu_runs_it() {
    for (file, says) in [
        ("runaway_loop.wgsl", "loops ran past the budget"),
        ("uniform_binding.wgsl", "global variable 'scale'"),
        ("uniform_block.glsl", "global variable"),
    ] {
        let started = std::time::Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_refshade"))
            .args(["check", "--shader", &shader(file), "--against", "d_ggx"])
            .args(["--call", "D_GGX(alpha, n_dot_h)"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        assert!(
            err.contains(says) && err.lines().count() == 1,
            "{file}: {err}"
        );
        assert!(started.elapsed().as_secs() < 10, "{file}");
    }
}

/// The messages name the user's code in full: every function of the shader when the one
/// asked for is missing (not the first twelve), and the worst input as `name = value`.
#[test]
fn the_function_list_is_complete_and_the_worst_input_is_named() {
    let dir = std::env::temp_dir().join(format!("refshade-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("many.wgsl");
    let source: String = (0..14)
        .map(|k| format!("fn helper_{k}(x: f32) -> f32 {{ return x + {k}.0; }}\n"))
        .collect();
    std::fs::write(&path, source).unwrap();
    let out = without_drivers()
        .args([
            "check",
            "--model",
            "exact",
            "--against",
            "d_ggx",
            "--shader",
        ])
        .arg(&path)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("helper_0,") && err.contains("helper_13"),
        "{err}"
    );
    let out = without_drivers()
        .args(["check", "--model", "exact", "--count", "2000", "--shader"])
        .arg(shader("schlick_pow.wgsl"))
        .args(["--against", "fresnel_schlick", "--function", "F_Schlick"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let accuracy = text.lines().find(|l| l.starts_with("accuracy")).unwrap();
    assert!(
        accuracy.contains("f0 = (") && accuracy.contains("v_dot_h = "),
        "{accuracy}"
    );
}
