//! `refshade render` on a real adapter (lavapipe in CI): the CPU and GPU images of every
//! scene agree, a hundred lights sum like their single renders on the GPU too, missing maps
//! render as their neutral maps there, and a broken shader fails the comparison. Without an
//! adapter each test says why it skips, unless REFSHADE_REQUIRE_GPU=1 makes that a failure.

use std::process::Command;

use refshade::gpu;
use refshade::render::{builtin_scene, compare, render_cpu, Texture, MAP_NAMES};

mod support;
use support::adapter;

#[path = "../../tests/scenes/mod.rs"]
mod scenes;
use scenes::{
    hundred_lights, image_hash, lit_grid, neutral_texel, small_env, sum_of_single_renders,
    with_every_extension, worst_relative,
};

#[test]
fn every_scene_agrees_on_cpu_and_gpu_at_256() {
    let dir = std::env::temp_dir().join(format!("refshade-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for scene in refshade::render::SCENES {
        let (out, diff) = (
            dir.join(format!("{scene}.png")),
            dir.join(format!("{scene}-diff.png")),
        );
        let run = Command::new(env!("CARGO_BIN_EXE_refshade"))
            .args([
                "render",
                "--scene",
                scene,
                "--size",
                "256",
                "--json",
                "--compare",
            ])
            .arg(&diff)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        if run.status.code() == Some(3) {
            assert!(
                !gpu::gpu_required_by_env(),
                "REFSHADE_REQUIRE_GPU=1, but no adapter"
            );
            eprintln!("skipping: {}", String::from_utf8_lossy(&run.stderr));
            return;
        }
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert!(
            run.status.success(),
            "{scene}: {stdout} {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        println!("{scene}: {report}");
        for key in [
            "scene",
            "size",
            "cpu_ms",
            "gpu_ms",
            "adapter",
            "psnr_db",
            "max_abs_8bit",
            "mean",
        ] {
            assert!(!report[key].is_null(), "{scene}: {key} missing in {report}");
        }
        let (psnr, max) = (
            report["psnr_db"].as_f64().unwrap(),
            report["max_abs_8bit"].as_u64().unwrap(),
        );
        assert!(psnr >= 45.0 && max <= 3, "{report}");
        // On lavapipe, where this was measured (93 dB / 1 step at worst), hold it tighter.
        if report["adapter"]["name"]
            .as_str()
            .unwrap_or("")
            .starts_with("llvmpipe")
        {
            assert!(psnr >= 85.0 && max <= 1, "lavapipe: {report}");
        }
        for file in [&out, &diff] {
            let image = image::open(file).unwrap();
            assert_eq!((image.width(), image.height()), (256, 256));
        }
    }
}

#[test]
fn a_broken_shade_wgsl_fails_the_comparison() {
    let Some(gpu) = adapter() else { return };
    let scene = builtin_scene("grid").unwrap();
    let env = small_env(&scene.env);
    let cpu = render_cpu::<f32>(&scene, &env, 64, 64).unwrap();
    let (good, _) = gpu.render(&scene, &env, 64, 64).unwrap();
    let fine = compare(&cpu, &good);
    assert!(fine.psnr_db >= 45.0 && fine.max_abs_8bit <= 3, "{fine:?}");
    // The diffuse weight (1 - F)(1 - m) of indirect light without its (1 - m).
    let source = refshade::wgsl::render_kernel();
    let broken = source.replace(
        "* max(vec3<f32>(1.0) - s.f, vec3<f32>(0.0)) * (1.0 - saturate(surface.metallic))",
        "* max(vec3<f32>(1.0) - s.f, vec3<f32>(0.0))",
    );
    assert_ne!(broken, source);
    let (bad, _) = gpu.render_with(&broken, &scene, &env, 64, 64).unwrap();
    let caught = compare(&cpu, &bad);
    println!("intact {fine:?}, broken {caught:?}");
    assert!(
        caught.psnr_db < 45.0 || caught.max_abs_8bit > 3,
        "{caught:?}"
    );
}

#[test]
fn a_broken_extension_layer_fails_the_comparison() {
    let Some(gpu) = adapter() else { return };
    let scene = builtin_scene("extensions").unwrap();
    let env = small_env(&scene.env);
    let cpu = render_cpu::<f32>(&scene, &env, 96, 96).unwrap();
    let (good, _) = gpu.render(&scene, &env, 96, 96).unwrap();
    let fine = compare(&cpu, &good);
    assert!(fine.psnr_db >= 45.0 && fine.max_abs_8bit <= 3, "{fine:?}");
    let source = refshade::wgsl::render_kernel();
    for (what, from, to) in [
        // KHR_materials_specular's strength left out of the dielectric's f0. (The f90 term's
        // sign moves 6 channels by 1 step at 96², within these bounds; `check` holds it in
        // the catalogue's brdf_metallic_roughness_specular.)
        (
            "the specular strength",
            "saturate(surface.f0_dielectric) * saturate(surface.specular)",
            "saturate(surface.f0_dielectric)",
        ),
        // The sheen not scaling what lies beneath it.
        (
            "the sheen's scaling",
            "return lobe + below * sheen_albedo_scaling(surface.sheen_color, albedo_v, albedo_l);",
            "return lobe + below;",
        ),
        // The coat taking nothing from beneath in indirect light.
        (
            "the coat's share",
            "light = refshade_under_coat(surface, light, coat, albedo);",
            "light = refshade_under_coat(surface, light, coat, 0.0);",
        ),
    ] {
        let broken = source.replace(from, to);
        assert_ne!(broken, source, "{what}: the shader no longer has the text");
        let (bad, _) = gpu.render_with(&broken, &scene, &env, 96, 96).unwrap();
        let caught = compare(&cpu, &bad);
        println!("{what}: intact {fine:?}, broken {caught:?}");
        assert!(
            caught.psnr_db < 45.0 || caught.max_abs_8bit > 3,
            "{what}: {caught:?}"
        );
    }
}

#[test]
fn a_hundred_lights_on_the_gpu_sum_like_their_single_renders() {
    let Some(gpu) = adapter() else { return };
    let lights = hundred_lights(0x9e37_79b9);
    let env = small_env(&refshade::env::Source::Uniform([0.0; 3]));
    let size = 32;
    let render = |scene| gpu.render(&scene, &env, size, size).unwrap().0.pixels;
    let all = render(lit_grid(lights.clone()));
    let sum = sum_of_single_renders(&lights, size * size, render);
    let worst = worst_relative(&all, &sum, 1e-2);
    println!("GPU: hundred lights vs the sum of singles, worst relative {worst:.2e}");
    // f32 sums of 100 terms in another order: a few ulps per term.
    assert!(worst < 2e-5, "{worst:e}");
    // And the GPU's hundred-light image is the f64 reference's, as closely as f32 allows at
    // each pixel: within 1e-3 relative (to no less than 0.01), plus four times the CPU f32
    // render's own error there. Near a sharp highlight the f32 half vector's rounding moves
    // GGX by parts in a thousand (2.6e-3 at one pixel of this scene, in the CPU f32 render
    // and lavapipe's alike); Mesa's GL rounds it elsewhere, 3.0e-3 from the CPU f32 render
    // and 4.3e-4 from the reference.
    let scene = lit_grid(lights);
    let cpu = render_cpu::<f32>(&scene, &env, size, size).unwrap();
    let reference = render_cpu::<f64>(&scene, &env, size, size).unwrap();
    let mut worst = 0.0f64;
    for ((gpu, cpu), want) in all.iter().zip(&cpu.pixels).zip(&reference.pixels) {
        for c in 0..3 {
            let allowed = 1e-3 * want[c].abs().max(1e-2) + 4.0 * (cpu[c] - want[c]).abs();
            worst = worst.max((gpu[c] - want[c]).abs() / allowed);
        }
    }
    println!("GPU vs the f64 reference, hundred lights: worst {worst:.3} of the bound");
    assert!(
        worst <= 1.0,
        "GPU vs the f64 reference, hundred lights: {worst:.3} of the bound"
    );
}

#[test]
fn missing_maps_render_as_their_neutral_maps_on_the_gpu() {
    let Some(gpu) = adapter() else { return };
    let scene = with_every_extension(builtin_scene("textured").unwrap());
    let env = small_env(&scene.env);
    for (slot, name) in MAP_NAMES.iter().enumerate() {
        let mut missing = scene.clone();
        *missing.spheres[0].maps.slot_mut(slot) = None;
        let mut neutral = scene.clone();
        neutral.textures.push(Texture {
            width: 4,
            height: 4,
            texels: vec![neutral_texel(slot); 16],
        });
        *neutral.spheres[0].maps.slot_mut(slot) = Some(neutral.textures.len() - 1);
        let (a, _) = gpu.render(&missing, &env, 48, 48).unwrap();
        let (b, _) = gpu.render(&neutral, &env, 48, 48).unwrap();
        assert!(a == b, "{name}: missing and neutral maps differ on the GPU");
    }
}

/// (scene, hash of its 40 x 40 render on lavapipe) at commit 0c67200, the last before
/// the material extensions (tests/absent_extensions.rs holds the CPU renders likewise).
const LAVAPIPE_BEFORE_EXTENSIONS: [(&str, u64); 3] = [
    ("grid", 0x11d1_8f22_80dc_0cc9),
    ("textured", 0x3fbe_17df_8234_f18a),
    ("furnace", 0xbd87_b730_23b7_a3c5),
];

/// The driver the hashes were taken on: another compiler may round differently.
const LAVAPIPE: &str = "llvmpipe Mesa 22.3.6 (LLVM 15.0.6)";

#[test]
fn the_older_scenes_render_on_lavapipe_as_before_the_extensions() {
    let Some(gpu) = adapter() else { return };
    if gpu.adapter().driver != LAVAPIPE {
        eprintln!(
            "skipping: the hashes are of {LAVAPIPE}, not {}",
            gpu.adapter().driver
        );
        return;
    }
    for (name, want) in LAVAPIPE_BEFORE_EXTENSIONS {
        let scene = builtin_scene(name).unwrap();
        let env = refshade::render::prepare_environment(&scene.env, &Default::default()).unwrap();
        let (image, _) = gpu.render(&scene, &env, 40, 40).unwrap();
        assert_eq!(
            image_hash(&image),
            want,
            "{name}: the lavapipe render changed"
        );
    }
}
