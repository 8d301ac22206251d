//! Scenes and environments that the render tests share (tests/render.rs on the CPU,
//! cli/tests/render.rs on a GPU).
#![allow(dead_code)]

use refshade::env::Source;
use refshade::light::{PunctualLight, MAX_LIGHTS};
use refshade::render::{
    builtin_scene, prepare_environment, Environment, EnvironmentSettings, Image, Scene,
};

/// FNV-1a over the bits of every pixel, rows in order: a render's fingerprint, to hold it
/// bit for bit to one taken earlier.
pub fn image_hash(image: &Image) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for p in &image.pixels {
        for c in p {
            for b in c.to_bits().to_le_bytes() {
                h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}

/// A small environment, quick to prepare: the identities the tests check do not depend on its
/// size.
pub fn small_env(source: &Source) -> Environment {
    let settings = EnvironmentSettings {
        size: 32,
        levels: 5,
        ..EnvironmentSettings::default()
    };
    prepare_environment(source, &settings).unwrap()
}

/// A fixed pseudo-random set of the most lights a pass takes; kinds cycle directional, point,
/// spot.
pub fn hundred_lights(seed: u32) -> Vec<PunctualLight<f32>> {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        f32::from(u16::try_from(state >> 16).unwrap()) / 65535.0
    };
    (0..MAX_LIGHTS)
        .map(|k| PunctualLight {
            position: glam::Vec3::new(8.0 * next() - 4.0, 8.0 * next() - 4.0, 1.0 + 4.0 * next()),
            kind: refshade::light::LightKind::ALL[k % 3],
            direction: glam::Vec3::new(next() - 0.5, next() - 0.5, -1.0),
            range: 6.0 + 10.0 * next(),
            color: glam::Vec3::new(next(), next(), next()),
            intensity: 0.2 + 3.0 * next(),
            cos_outer: 0.7 + 0.2 * next(),
            cos_inner: 0.92 + 0.07 * next(),
        })
        .collect()
}

/// The grid in linear output (no tone mapping, no transfer) with no environment light, lit
/// by `lights` alone: its image is linear in the lights.
pub fn lit_grid(lights: Vec<PunctualLight<f32>>) -> Scene {
    let mut scene = builtin_scene("grid").unwrap();
    scene.env = Source::Uniform([0.0; 3]);
    scene.options.tonemap = refshade::tonemap::Tonemapper::Identity;
    scene.options.output = refshade::color::Transfer::Linear;
    scene.lights = lights;
    scene
}

/// The largest relative difference of the RGB of two pixel lists, relative to `a` and never
/// to less than `floor`.
pub fn worst_relative(a: &[[f64; 4]], b: &[[f64; 3]], floor: f64) -> f64 {
    let mut worst = 0.0f64;
    for (p, q) in a.iter().zip(b) {
        for c in 0..3 {
            worst = worst.max((p[c] - q[c]).abs() / p[c].abs().max(floor));
        }
    }
    worst
}

/// The per-pixel RGB sum of the renders `render` makes for each light alone.
pub fn sum_of_single_renders(
    lights: &[PunctualLight<f32>],
    pixels: usize,
    mut render: impl FnMut(Scene) -> Vec<[f64; 4]>,
) -> Vec<[f64; 3]> {
    let mut sum = vec![[0.0f64; 3]; pixels];
    for light in lights {
        for (s, p) in sum.iter_mut().zip(render(lit_grid(vec![*light]))) {
            for c in 0..3 {
                s[c] += p[c];
            }
        }
    }
    sum
}

/// The neutral texel of map slot `slot` (render::MAP_NAMES order), written here rather than
/// taken from the library: white for every map (glTF's multiplicative identity), the flat
/// normal (0.5, 0.5, 1) for the normal map, and for the anisotropy map (slot 13) the
/// direction (1, 0) encoded as (1, 0.5) at strength 1.
pub fn neutral_texel(slot: usize) -> [f32; 4] {
    match slot {
        2 => [0.5, 0.5, 1.0, 1.0],
        13 => [1.0, 0.5, 1.0, 1.0],
        _ => [1.0; 4],
    }
}

/// `scene` with every extension on every sphere, so that each extension's map has
/// something to scale.
pub fn with_every_extension(mut scene: Scene) -> Scene {
    for s in &mut scene.spheres {
        let f = &mut s.factors;
        f.ior = 1.7;
        f.specular = 0.8;
        f.specular_color = glam::Vec3::new(1.0, 0.9, 0.8);
        f.clearcoat = 0.8;
        f.clearcoat_roughness = 0.3;
        f.sheen_color = glam::Vec3::new(0.8, 0.5, 0.6);
        f.sheen_roughness = 0.6;
        f.anisotropy_strength = 0.7;
        f.anisotropy_rotation = 0.4;
        f.iridescence = 0.8;
        f.transmission = 0.6;
        f.thickness = 0.5;
        f.attenuation_distance = 1.0;
        f.attenuation_color = glam::Vec3::new(0.9, 0.6, 0.3);
    }
    scene
}
