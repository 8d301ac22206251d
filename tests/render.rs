//! The renderer's physics and bookkeeping on the CPU: the furnace, a hundred lights as the sum
//! of their single renders, missing maps as their neutral maps, and the draw order of
//! transparent objects. CPU against GPU is in cli/tests/render.rs.

use refshade::color::Transfer;
use refshade::env::Source;
use refshade::light::PunctualLight;
use refshade::render::{
    builtin_scene, render_cpu, Environment, Image, Scene, Texture, View, MAP_NAMES,
};
use refshade::shade::Scattering;

mod scenes;
use scenes::{
    hundred_lights, lit_grid, neutral_texel, small_env, sum_of_single_renders,
    with_every_extension, worst_relative,
};

/// Pixels whose centre ray hits a sphere well inside its silhouette, found in f64 here
/// (independently of the renderer's intersection): the discriminant must exceed 1% of r².
fn sphere_pixels(scene: &Scene, size: usize) -> Vec<bool> {
    let view = View::new(&scene.camera, size as u32, size as u32);
    let v = |a: [f32; 3]| glam::DVec3::from_array(a.map(f64::from));
    (0..size * size)
        .map(|k| {
            let (x, y) = ((k % size) as f64 + 0.5, (k / size) as f64 + 0.5);
            let sx = 2.0 * x / size as f64 - 1.0;
            let sy = 1.0 - 2.0 * y / size as f64;
            let d = (v(view.forward) + v(view.right) * sx + v(view.up) * sy).normalize();
            scene.spheres.iter().any(|s| {
                let oc = v(view.eye) - v(s.center);
                let b = oc.dot(d);
                let r2 = f64::from(s.radius).powi(2);
                b * b - (oc.dot(oc) - r2) > 0.01 * r2
            })
        })
        .collect()
}

/// The largest relative deviation from 0.5 of any channel of a sphere pixel.
fn furnace_worst(scattering: Scattering) -> (f64, usize) {
    let mut scene = builtin_scene("furnace").unwrap();
    scene.options.output = Transfer::Linear; // the test reads radiance
    scene.options.scattering = scattering;
    let env = small_env(&scene.env);
    let size = 96;
    let image = render_cpu::<f32>(&scene, &env, size, size).unwrap();
    let mask = sphere_pixels(&scene, size);
    let mut worst = 0.0f64;
    let mut count = 0;
    for (p, hit) in image.pixels.iter().zip(&mask) {
        if *hit {
            count += 1;
            for c in &p[..3] {
                worst = worst.max((c - 0.5).abs() / 0.5);
            }
        }
    }
    (worst, count)
}

#[test]
fn the_furnace_spheres_reflect_the_environment_within_two_percent() {
    let (worst, pixels) = furnace_worst(Scattering::Multiple);
    eprintln!("furnace, multiple scattering: worst {worst:.3e} over {pixels} pixels");
    assert!(pixels > 1000, "the mask found {pixels} sphere pixels");
    assert!(
        worst <= 0.02,
        "worst deviation {worst:.5} of 0.5 on {pixels} pixels"
    );
}

#[test]
fn without_multiple_scattering_the_furnace_shows_the_spheres() {
    // The check above can fail: the single-scattering split sum of Karis 2013 loses the energy of
    // rough metals (and the dielectric lobe's overshoot).
    let (worst, _) = furnace_worst(Scattering::Single);
    eprintln!("furnace, single scattering: worst {worst:.4}");
    assert!(worst > 0.05, "single scattering stays within {worst:.4}");
}

#[test]
fn a_hundred_lights_render_as_the_sum_of_their_single_renders() {
    let lights = hundred_lights(0x1234_5678);
    let env = small_env(&Source::Uniform([0.0; 3]));
    let size = 40;
    let render = |scene| render_cpu::<f64>(&scene, &env, size, size).unwrap().pixels;
    let all = render(lit_grid(lights.clone()));
    let sum = sum_of_single_renders(&lights, size * size, render);
    let lit = all
        .iter()
        .flat_map(|p| &p[..3])
        .filter(|c| **c > 1e-3)
        .count();
    let worst = worst_relative(&all, &sum, 1e-3);
    eprintln!(
        "hundred lights vs the sum of singles: worst relative {worst:.2e} over {lit} lit channels"
    );
    assert!(lit > 1000, "only {lit} lit channels");
    assert!(
        worst < 1e-12,
        "hundred-light render vs sum of singles: {worst:e}"
    );
}

#[test]
fn lights_past_the_hundredth_are_ignored() {
    let env = small_env(&Source::Uniform([0.0; 3]));
    let mut lights = hundred_lights(0x1234_5678);
    let hundred = render_cpu::<f32>(&lit_grid(lights.clone()), &env, 24, 24).unwrap();
    lights.push(PunctualLight {
        intensity: 1000.0,
        ..lights[1]
    });
    let more = render_cpu::<f32>(&lit_grid(lights.clone()), &env, 24, 24).unwrap();
    assert_eq!(hundred, more);
    lights.truncate(99);
    let fewer = render_cpu::<f32>(&lit_grid(lights), &env, 24, 24).unwrap();
    assert_ne!(hundred, fewer, "the hundredth light must count");
}

fn with_constant_map(scene: &Scene, slot: usize, texel: Option<[f32; 4]>) -> Scene {
    let mut s = scene.clone();
    let target = s.spheres[0].maps.slot_mut(slot);
    *target = texel.map(|t| {
        s.textures.push(Texture {
            width: 4,
            height: 4,
            texels: vec![t; 16],
        });
        s.textures.len() - 1
    });
    s
}

fn render_small(scene: &Scene, env: &Environment) -> Image {
    render_cpu::<f32>(scene, env, 64, 64).unwrap()
}

#[test]
fn a_missing_map_renders_exactly_as_its_neutral_map() {
    let scene = with_every_extension(builtin_scene("textured").unwrap());
    let env = small_env(&scene.env);
    for (slot, name) in MAP_NAMES.iter().enumerate() {
        let missing = render_small(&with_constant_map(&scene, slot, None), &env);
        let neutral = render_small(
            &with_constant_map(&scene, slot, Some(neutral_texel(slot))),
            &env,
        );
        assert!(
            missing == neutral,
            "{name}: missing and neutral maps differ"
        );
        // And the map matters: a value that is not neutral changes the picture.
        let other = render_small(
            &with_constant_map(&scene, slot, Some([0.25, 0.3, 0.9, 0.4])),
            &env,
        );
        assert!(
            missing != other,
            "{name}: a non-neutral map changed nothing"
        );
    }
}

#[test]
fn cpu_f32_renders_stay_close_to_the_f64_reference() {
    for name in refshade::render::SCENES {
        let scene = builtin_scene(name).unwrap();
        let env = small_env(&scene.env);
        let a = render_cpu::<f32>(&scene, &env, 64, 64).unwrap();
        let b = render_cpu::<f64>(&scene, &env, 64, 64).unwrap();
        let cmp = refshade::render::compare(&a, &b);
        eprintln!("{name}: f32 vs f64 {cmp:?}");
        assert!(
            cmp.psnr_db >= 60.0 && cmp.max_abs_8bit <= 2,
            "{name}: f32 vs f64 {cmp:?}"
        );
    }
}

#[test]
fn bad_cameras_and_environments_are_errors_not_panics() {
    let scene = builtin_scene("furnace").unwrap();
    let env = small_env(&scene.env);
    let mut same = scene.clone();
    same.camera.target = same.camera.eye;
    let mut along = scene.clone();
    along.camera.up = [0.0, 0.0, -1.0];
    let mut nan = scene.clone();
    nan.camera.eye[1] = f32::NAN;
    let mut wide = scene.clone();
    wide.camera.fov_y_degrees = 180.0;
    for bad in [same, along, nan, wide] {
        assert!(render_cpu::<f32>(&bad, &env, 8, 8).is_err());
    }
    let mut no_lut = env.clone();
    no_lut.lut_size = 0;
    let mut short = env.clone();
    short.texels.truncate(3);
    for bad in [no_lut, short] {
        assert!(render_cpu::<f32>(&scene, &bad, 8, 8).is_err());
    }
    assert!(render_cpu::<f32>(&scene, &env, 0, 8).is_err());
    let mut crowded = scene.clone();
    let glass = refshade::render::Sphere {
        transparent: true,
        ..crowded.spheres[0]
    };
    crowded.spheres.extend(std::iter::repeat_n(
        glass,
        refshade::render::MAX_TRANSPARENT + 1,
    ));
    assert!(render_cpu::<f32>(&crowded, &env, 8, 8).is_err());
    assert!(render_cpu::<f32>(&scene, &env, 8, 8).is_ok());
    // The sheen table may be left out only where no sphere has sheen.
    let mut no_sheen = env.clone();
    no_sheen.sheen_lut_size = 0;
    no_sheen.sheen_lut.clear();
    assert!(render_cpu::<f32>(&scene, &no_sheen, 8, 8).is_ok());
    let sheen = builtin_scene("extensions").unwrap();
    assert!(render_cpu::<f32>(&sheen, &no_sheen, 8, 8).is_err());
    assert_eq!(refshade::render::settings_for(&scene).sheen_lut_size, 0);
    assert!(refshade::render::settings_for(&sheen).sheen_lut_size > 0);
}
