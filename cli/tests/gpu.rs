//! The GPU parity harness on a real adapter (lavapipe in CI). Without an adapter each test
//! says why it skips, unless REFSHADE_REQUIRE_GPU=1 makes that a failure.

use std::process::Command;

use refshade::catalogue::{self, Entry, CATALOGUE};
use refshade::gpu::{self, Custom, FunctionReport, Gpu, HostilePolicy, Plan, Signature};
use refshade::wgsl::{self, Module};

#[path = "../../examples/check_my_shader.rs"]
mod example;

mod support;
use support::adapter;

fn small_plan() -> Plan {
    Plan {
        count: 20_000,
        fragment: true,
        hostile: HostilePolicy::Fail,
        ..Plan::default()
    }
}

/// Checks `entry`'s WGSL as given in `library` (perhaps altered) against the f64 reference.
fn check_source(gpu: &Gpu, entry: &'static Entry, library: &str) -> FunctionReport {
    let reference = move |r: &[f64], u: &[u32]| {
        entry.eval_slices::<f64>(r, u).unwrap()[..entry.output.len()].to_vec()
    };
    let custom = Custom {
        source: library.into(),
        signature: Signature::of(entry),
        reference: Box::new(reference),
        tolerance: entry.gpu_bound(),
        term: Some(entry.name),
    };
    gpu.check_custom(&custom, &small_plan()).unwrap()
}

#[test]
fn every_catalogue_function_passes_on_every_path() {
    let Some(gpu) = adapter() else { return };
    println!("adapter: {:?}", gpu.adapter());
    let mut failed = Vec::new();
    for entry in CATALOGUE {
        let r = gpu.check_entry(entry, &small_plan()).unwrap();
        let g = r.gpu.as_ref().unwrap();
        println!(
            "{:<30} gpu {:>7.2} ulp  literal {:>7.2}  fragment {:>7.2}  bit-same {:>5.1}%",
            r.name,
            g.max_ulp,
            r.literal.as_ref().unwrap().max_ulp,
            r.fragment.as_ref().unwrap().max_ulp,
            100.0 * g.bit_identical.unwrap()
        );
        if !r.pass {
            failed.push(format!("{}: {:?}", r.name, r));
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

#[test]
fn wrong_twins_fail_the_check() {
    let Some(gpu) = adapter() else { return };
    let brdf = Module::Brdf.source();
    let tonemap = Module::Tonemap.source();
    let d_ggx = catalogue::find("d_ggx").unwrap();
    let specular = catalogue::find("specular_cook_torrance").unwrap();
    let uncharted2 = catalogue::find("uncharted2").unwrap();
    // The untouched sources pass through the same path, so a failure below is the mutation's.
    assert!(check_source(&gpu, d_ggx, brdf).pass);
    assert!(check_source(&gpu, uncharted2, tonemap).pass);
    let cases = [
        (
            d_ggx,
            brdf.replace("3.14159265358979323846", "3.1416"),
            "π written as 3.1416",
        ),
        (
            specular,
            brdf.replace("d_ggx(n_dot_h, r * r)", "d_ggx(n_dot_h, r)"),
            "roughness passed where α belongs",
        ),
        (
            uncharted2,
            tonemap.replace("hable(11.2)", "hable(11.0)"),
            "white point 11.0",
        ),
    ];
    for (entry, source, what) in cases {
        assert_ne!(
            source,
            entry.module.source(),
            "{what}: the mutation applies"
        );
        let report = check_source(&gpu, entry, &source);
        assert!(!report.pass, "{what} passed the check: {report:?}");
    }
}

#[test]
fn users_own_shader_example_passes() {
    example::main().unwrap();
}

#[test]
fn compute_literal_and_fragment_paths_agree_where_exact() {
    // k_ibl is one multiply and one divide: every path must give the CPU's f32 bits.
    let Some(gpu) = adapter() else { return };
    let r = gpu
        .check_entry(catalogue::find("k_ibl").unwrap(), &small_plan())
        .unwrap();
    assert_eq!(r.gpu.as_ref().unwrap().bit_identical, Some(1.0));
    assert!(r.literal.unwrap().max_ulp <= 0.5 && r.fragment.unwrap().max_ulp <= 0.5);
}

#[test]
fn refshade_check_json_reports_every_function() {
    let out = Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args(["check", "--json", "--count", "100000"])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let functions = json["functions"].as_array().unwrap();
    assert_eq!(functions.len(), CATALOGUE.len());
    for (f, entry) in functions.iter().zip(CATALOGUE) {
        assert_eq!(f["name"], entry.name);
        assert!(f["count"].as_u64().unwrap() >= 100_000);
        assert!(f["cpu_f32"]["max_ulp"].is_number());
    }
    let seed = json["seed"].as_u64().unwrap();
    assert_eq!(seed, Plan::default().seed);
    if json["adapter"].is_null() {
        assert!(
            !gpu::gpu_required_by_env(),
            "REFSHADE_REQUIRE_GPU=1, but no adapter"
        );
        assert_eq!(
            out.status.code(),
            Some(0),
            "no adapter: CPU columns and exit 0"
        );
        assert!(String::from_utf8_lossy(&out.stderr).contains("mesa-vulkan-drivers"));
    } else {
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(functions
            .iter()
            .all(|f| f["pass"] == true && f["gpu"]["max_ulp"].is_number()));
        assert!(json["adapter"]["backend"].is_string());
    }
}

#[test]
fn refshade_check_rejects_bad_options() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_refshade"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&["check", "--backend", "glide"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown backend 'glide'"));
    let out = run(&["check", "--only", "d_gg"]);
    assert_eq!(out.status.code(), Some(2));
    #[cfg(not(target_os = "macos"))]
    {
        // No Metal adapter exists off Apple platforms: --require-gpu makes that exit 3.
        let out = run(&[
            "check",
            "--backend",
            "metal",
            "--require-gpu",
            "--count",
            "10",
        ]);
        assert_eq!(out.status.code(), Some(3));
        let out = run(&[
            "check",
            "--backend",
            "metal",
            "--count",
            "1000",
            "--only",
            "d_ggx",
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "without --require-gpu the CPU column still runs"
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("adapter: none"));
    }
}

#[test]
fn wrappers_validate_for_every_entry() {
    // Generated shaders are checked by naga before any device sees them; here without one.
    for entry in CATALOGUE {
        let sig = Signature::of(entry);
        let library = wgsl::compose(&[entry.module]);
        for source in [
            gpu::compute_wrapper(&library, &sig),
            gpu::fragment_wrapper(&library, &sig),
        ] {
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{}: {}", entry.name, e.emit_to_string(&source)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", entry.name, e.emit_to_string(&source)));
        }
    }
}

/// `x` rounded to the nearest half float (11 significant bits), for inputs that an
/// `Rgba16Float` target stores exactly. Normal range only, which [0, 1] values above 2⁻¹⁴ are.
fn to_half_grid(x: f32) -> f32 {
    if x < 2f32.powi(-14) {
        return 0.0;
    }
    let e = x.log2().floor();
    let step = 2f32.powf(e - 10.0);
    (x / step).round() * step
}

#[test]
fn the_blend_twins_agree_with_the_fixed_function_blend_unit() {
    let Some(gpu) = adapter() else { return };
    let mut state = 0x2545_f491_u32;
    let mut next = || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        to_half_grid(f32::from(u16::try_from(state >> 16).unwrap()) / 65535.0)
    };
    let n = 4096;
    let texel = |next: &mut dyn FnMut() -> f32| [next(), next(), next(), next()];
    let mut src: Vec<[f32; 4]> = (0..n).map(|_| texel(&mut next)).collect();
    let dst: Vec<[f32; 4]> = (0..n).map(|_| texel(&mut next)).collect();
    // The ends of alpha, exactly.
    src[0][3] = 0.0;
    src[1][3] = 1.0;
    for premultiplied in [false, true] {
        let src: Vec<[f32; 4]> = if premultiplied {
            let p = |s: &[f32; 4], c: usize| to_half_grid(s[c] * s[3]);
            src.iter()
                .map(|s| [p(s, 0), p(s, 1), p(s, 2), s[3]])
                .collect()
        } else {
            src.clone()
        };
        let hardware = gpu.blend_fixed_function(&src, &dst, premultiplied).unwrap();
        let (mut worst, mut worst_wrong) = (0.0f32, 0.0f32);
        for ((s, d), h) in src.iter().zip(&dst).zip(&hardware) {
            let (rgb, a) = (glam::Vec3::new(s[0], s[1], s[2]), s[3]);
            let d3 = glam::Vec3::new(d[0], d[1], d[2]);
            let ours = if premultiplied {
                refshade::blend::blend_premultiplied::<f32>(rgb, a, d3)
            } else {
                refshade::blend::blend_over::<f32>(rgb, a, d3)
            };
            let ours_alpha = refshade::blend::blend_over_alpha(a, d[3]);
            for (c, want) in [ours.x, ours.y, ours.z, ours_alpha].into_iter().enumerate() {
                // One half-float step of the result (2⁻¹⁰ relative: the unit may round its
                // products as well as its sum), and 2⁻¹⁴ absolute.
                let err = (h[c] - want).abs() / (want.abs() * 2f32.powi(-10) + 2f32.powi(-14));
                worst = worst.max(err);
            }
            // A plausible mistake, dst weighted by (1 - a)², is far outside that.
            let wrong = rgb * a + d3 * (1.0 - a) * (1.0 - a);
            worst_wrong = worst_wrong.max((h[0] - wrong.x).abs());
        }
        println!("blend unit vs twins (premultiplied {premultiplied}): worst {worst:.2} of the bound; a wrong equation misses by {worst_wrong:.3}");
        assert!(worst <= 1.0, "premultiplied {premultiplied}: {worst}");
        assert!(worst_wrong > 0.05);
        assert_eq!(&hardware[1][..3], &src[1][..3], "alpha 1 keeps src");
    }
}

#[test]
fn fragment_perturb_normal_takes_the_derivatives_of_the_fragment_stage() {
    let Some(gpu) = adapter() else { return };
    // A tilted plane and a planar UV mapping, linear in the pixel position, so that dpdx and
    // dpdy are exact: dp/dx = (0.01, 0, 0.003), dp/dy = (0, 0.02, 0), duv/dx = (1/64, 0),
    // duv/dy = (0, -1/32). The texel varies per pixel; both green conventions.
    let (w, h) = (64u32, 32u32);
    for &green in refshade::normal::GreenConvention::ALL {
        let source = format!(
            "{}\nfn texel_at(frag: vec4<f32>) -> vec3<f32> {{
    return vec3<f32>(fract(frag.x * 0.37), fract(frag.y * 0.23), 0.5 + 0.5 * fract(frag.x * 0.11 + frag.y * 0.07));
}}
fn refshade_fs(frag: vec4<f32>) -> vec4<f32> {{
    let position = vec3<f32>(0.01 * frag.x, 0.02 * frag.y, 0.003 * frag.x);
    let uv = vec2<f32>(frag.x / 64.0, 1.0 - frag.y / 32.0);
    let n = normalize(vec3<f32>(-0.003, 0.0, 0.01));
    return vec4<f32>(fragment_perturb_normal(n, position, uv, texel_at(frag), {code}u), 1.0);
}}",
            wgsl::compose(&[Module::Normal]),
            code = green.code()
        );
        let pixels = gpu.run_fragment_shader(&source, w, h).unwrap();
        let mut worst = 0.0f64;
        for (k, p) in pixels.iter().enumerate() {
            let (fx, fy) = ((k as u32 % w) as f64 + 0.5, (k as u32 / w) as f64 + 0.5);
            let fract = |x: f64| x - x.floor();
            let texel = glam::DVec3::new(
                fract(fx * 0.37),
                fract(fy * 0.23),
                0.5 + 0.5 * fract(fx * 0.11 + fy * 0.07),
            );
            let want = refshade::normal::perturb_normal::<f64>(
                glam::DVec3::new(-0.003, 0.0, 0.01).normalize(),
                glam::DVec3::new(0.01, 0.0, 0.003),
                glam::DVec3::new(0.0, 0.02, 0.0),
                glam::DVec2::new(1.0 / 64.0, 0.0),
                glam::DVec2::new(0.0, -1.0 / 32.0),
                texel,
                green,
            );
            for c in 0..3 {
                worst = worst.max((f64::from(p[c]) - want[c]).abs());
            }
        }
        println!("fragment_perturb_normal (green {green}) vs perturb_normal with exact derivatives: {worst:.2e}");
        // f32 derivatives of f32 positions: 1.1e-5 measured on lavapipe.
        assert!(worst < 5e-5, "green {green}: {worst:e}");
    }
}

#[test]
fn the_gpu_lut_bake_matches_the_cpu_quadrature_within_its_monte_carlo_bound() {
    // The WGSL dfg at 4,096 samples per texel on the GPU against the CPU quadrature (within
    // 1e-7 of the integral): the difference is the Monte Carlo error at that count (about
    // 2e-4 by the N^-0.8 law from 4.4e-5 at 32,768) plus f32 rounding. Bound: 5e-4.
    use refshade::ibl::DfgModel;
    use refshade::lut::DfgLut;
    let Some(gpu) = adapter() else { return };
    for &model in DfgModel::ALL {
        let on_gpu = gpu.bake_lut(model, 32, 4096).unwrap();
        let on_cpu = DfgLut::bake(model, 32, &|_| {}).unwrap();
        let worst = on_gpu
            .texels
            .iter()
            .zip(&on_cpu.texels)
            .map(|(g, c)| (g[0] - c[0]).abs().max((g[1] - c[1]).abs()))
            .fold(0.0, f64::max);
        println!("{}: GPU LUT max |difference| {worst:.2e}", model.name());
        assert!(worst < 5e-4, "{}: {worst:.2e}", model.name());
    }
    assert!(gpu.bake_lut(DfgModel::SchlickGgx, 0, 16).is_err());
    assert!(gpu.bake_lut(DfgModel::SchlickGgx, 8, 0).is_err());
}

#[test]
fn the_gpu_sheen_table_matches_the_cpu_quadrature() {
    // The WGSL sheen_albedo by Monte Carlo at 4,096 light directions per texel against the
    // CPU's quadrature, every texel of a 32² table, relative to max(1, E) (E passes 1 at low
    // sheen roughness): 3.2e-4 measured on lavapipe, at the smoothest row's grazing texel.
    use refshade::lut::SheenLut;
    let Some(gpu) = adapter() else { return };
    let on_gpu = gpu.bake_sheen_lut(32, 4096).unwrap();
    let on_cpu = SheenLut::bake(32, &|_| {}).unwrap();
    let worst = on_gpu
        .texels
        .iter()
        .zip(&on_cpu.texels)
        .map(|(g, c)| (g - c).abs() / c.max(1.0))
        .fold(0.0, f64::max);
    println!("GPU sheen table max relative difference {worst:.2e}");
    assert!(worst < 1e-3, "{worst:.2e}");
    assert!(gpu.bake_sheen_lut(0, 16).is_err());
    assert!(gpu.bake_sheen_lut(8, 0).is_err());
}

#[test]
fn the_gpu_prefilter_matches_the_cpu_convolution_texel_by_texel() {
    // shaders/prefilter.wgsl walks the same cells and output points as the CPU's convolution
    // with the kernel in f32: the built-in sky (its sun a sharp disc) and a smooth
    // environment, 32 texels and 6 levels, every texel of every level compared; a uniform
    // environment comes back to rounding, and bad requests are refused.
    use refshade::env::{self, Cube, PrefilterMethod, Source};
    let Some(gpu) = adapter() else { return };
    let smooth = Cube::from_fn(32, |d| {
        let v = 1.0 + 0.5 * d.y + 0.3 * d.x - 0.2 * d.z * d.x;
        [v as f32, (2.0 * v) as f32, 0.5]
    });
    for (name, cube) in [("builtin", Source::Builtin.to_cube(32)), ("smooth", smooth)] {
        let on_cpu = env::prefilter(&cube, 6, PrefilterMethod::Convolution, &|_| {}).unwrap();
        let on_gpu = gpu.prefilter(cube, 6, &|_| {}).unwrap();
        for (level, (g, c)) in on_gpu.iter().zip(&on_cpu).enumerate() {
            assert_eq!(g.size, c.size);
            let mut worst = 0.0f64;
            for (gf, cf) in g.faces.iter().zip(&c.faces) {
                for (gt, ct) in gf.iter().zip(cf) {
                    for k in 0..3 {
                        let (a, b) = (gt[k] as f64, ct[k] as f64);
                        worst = worst.max((a - b).abs() / b.abs().max(1e-3));
                    }
                }
            }
            println!("{name} level {level}: GPU/CPU max relative difference {worst:.2e}");
            // Measured on lavapipe: 1.2e-4 and 2.6e-4 at levels 1 and 2 (a cell at the split
            // threshold split on one side and read whole on the other, f32 against f64),
            // 1e-7 elsewhere. Bound: 5e-4, far below the convolution's own error.
            assert!(worst < 5e-4, "{name} level {level}: {worst:.2e}");
        }
    }
    let flat = Cube::from_fn(8, |_| [1.0; 3]);
    assert!(gpu.prefilter(flat.clone(), 0, &|_| {}).is_err());
    assert!(gpu
        .prefilter(Cube::from_fn(6, |_| [1.0; 3]), 2, &|_| {})
        .is_err());
    let uniform = gpu.prefilter(flat, 4, &|_| {}).unwrap();
    for level in &uniform {
        for face in &level.faces {
            for t in face {
                assert!(t.iter().all(|c| (c - 1.0).abs() < 1e-6), "{t:?}");
            }
        }
    }
}
