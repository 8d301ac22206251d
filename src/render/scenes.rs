//! The built-in scenes (`--scene`), as data.

use core::f64::consts::PI;

use glam::DVec3;

use super::*;
use crate::env::Source;
use crate::light::{LightKind, PunctualLight};
use crate::material::MaterialFactors;
use crate::normal::GreenConvention;
use crate::shade::ShadeOptions;
use crate::tonemap::Tonemapper;

fn sphere(center: [f32; 3], radius: f32, factors: MaterialFactors<f32>) -> Sphere {
    Sphere {
        center,
        radius,
        factors,
        maps: Maps::default(),
        uv_scale: [1.0, 1.0],
        transparent: false,
    }
}

fn factors(base: [f32; 3], metallic: f32, roughness: f32) -> MaterialFactors<f32> {
    MaterialFactors {
        base_color: glam::Vec3::from_array(base),
        metallic,
        roughness,
        ..MaterialFactors::default()
    }
}

fn point_light(position: [f32; 3], color: [f32; 3], intensity: f32) -> PunctualLight<f32> {
    PunctualLight {
        position: glam::Vec3::from_array(position),
        kind: LightKind::Point,
        direction: glam::Vec3::NEG_Z,
        range: 40.0,
        color: glam::Vec3::from_array(color),
        intensity,
        cos_outer: 0.0,
        cos_inner: 0.0,
    }
}

fn front_camera(distance: f32, fov_y_degrees: f32) -> Camera {
    Camera {
        eye: [0.0, 0.0, distance],
        target: [0.0; 3],
        up: [0.0, 1.0, 0.0],
        fov_y_degrees,
    }
}

/// The grid's rows of metallic and columns of roughness.
pub const GRID_METALLIC: [f32; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
/// The grid's (and the furnace's) columns of perceptual roughness.
pub const GRID_ROUGHNESS: [f32; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];

/// `grid`: spheres in rows of metallic (top 0, bottom 1) and columns of roughness (left 0,
/// right 1) under the built-in sky, a semi-transparent sphere in front, and coloured point,
/// spot and directional lights.
fn grid_scene() -> Scene {
    let mut spheres = Vec::new();
    for (row, &m) in GRID_METALLIC.iter().enumerate() {
        for (col, &r) in GRID_ROUGHNESS.iter().enumerate() {
            let center = [col as f32 - 2.5, 2.0 - row as f32, 0.0];
            spheres.push(sphere(center, 0.42, factors([0.95, 0.55, 0.3], m, r)));
        }
    }
    let mut glass = sphere([1.1, -0.9, 2.6], 0.85, factors([0.55, 0.8, 1.0], 0.0, 0.15));
    glass.factors.base_alpha = 0.35;
    glass.transparent = true;
    spheres.push(glass);
    let spot = PunctualLight {
        position: glam::Vec3::new(-3.0, 3.5, 4.0),
        kind: LightKind::Spot,
        direction: glam::Vec3::new(0.6, -0.7, -0.8),
        range: 30.0,
        color: glam::Vec3::new(1.0, 0.95, 0.8),
        intensity: 60.0,
        cos_outer: 0.88,
        cos_inner: 0.97,
    };
    let sun = PunctualLight {
        kind: LightKind::Directional,
        direction: glam::Vec3::new(-0.3, -0.6, -1.0),
        color: glam::Vec3::new(1.0, 0.9, 0.75),
        intensity: 1.2,
        ..spot
    };
    Scene {
        name: "grid".into(),
        camera: front_camera(10.0, 38.0),
        spheres,
        lights: vec![
            point_light([-4.0, 3.0, 3.5], [1.0, 0.35, 0.25], 18.0),
            point_light([4.0, -2.5, 3.0], [0.3, 0.55, 1.0], 18.0),
            point_light([0.5, 0.5, 2.0], [0.9, 1.0, 0.6], 3.0),
            spot,
            sun,
        ],
        textures: Vec::new(),
        env: Source::Builtin,
        options: ShadeOptions::default(),
        green: GreenConvention::OpenGl,
    }
}

#[inline]
fn fract(x: f64) -> f64 {
    x - x.floor()
}

/// The procedural maps of `textured`, on a tile grid of 8 × 4 per repeat: a two-colour
/// checker, packed metallic-roughness (metal on alternate tiles, roughness varying across),
/// a normal map of rounded tiles with grooves, emissive groove lines, occlusion darkening the
/// grooves, opacity holes in some tiles, and separate roughness (streaks) and metallic
/// (dielectric specks) maps that multiply the packed one.
fn textured_maps() -> Vec<Texture> {
    const W: usize = 256;
    const H: usize = 128;
    let tile = |u: f64, v: f64| {
        (
            fract(u * 8.0),
            fract(v * 4.0),
            (u * 8.0) as i64 + (v * 4.0) as i64,
        )
    };
    // Height of a rounded tile: 1 inside, falling to 0 in a groove of width 0.08 at its edge.
    let height = |u: f64, v: f64| {
        let (a, b, _) = tile(u, v);
        let edge = a.min(1.0 - a).min(b).min(1.0 - b);
        (edge / 0.08).min(1.0).powi(2)
    };
    let base = Texture::from_fn(W, H, |u, v| {
        let (_, _, k) = tile(u, v);
        if k % 2 == 0 {
            [0.78, 0.36, 0.22, 1.0]
        } else {
            [0.92, 0.88, 0.78, 1.0]
        }
    });
    let metal_rough = Texture::from_fn(W, H, |u, v| {
        let (_, _, k) = tile(u, v);
        let metallic = if k % 2 == 0 { 0.0 } else { 1.0 };
        [0.0, (0.15 + 0.7 * u) as f32, metallic, 1.0]
    });
    let normal = Texture::from_fn(W, H, |u, v| {
        let e = 0.5 / W as f64;
        let du = (height(u + e, v) - height(u - e, v)) / (2.0 * e);
        let dv = (height(u, v + e) - height(u, v - e)) / (2.0 * e);
        // The tangent-space normal of the height field h(u, v) scaled to 0.02 of a repeat:
        // T along +u, B along +v.
        let n = DVec3::new(-0.02 * du, -0.02 * dv, 1.0).normalize();
        [
            (0.5 + 0.5 * n.x) as f32,
            (0.5 + 0.5 * n.y) as f32,
            (0.5 + 0.5 * n.z) as f32,
            1.0,
        ]
    });
    let emissive = Texture::from_fn(W, H, |u, v| {
        let glow = (1.0 - height(u, v) * 4.0).max(0.0) as f32;
        let (_, _, k) = tile(u, v);
        let on = if k % 3 == 0 { glow } else { 0.0 };
        [on, 0.45 * on, 0.1 * on, 1.0]
    });
    let occlusion = Texture::from_fn(W, H, |u, v| {
        let o = (0.35 + 0.65 * height(u, v)) as f32;
        [o, o, o, 1.0]
    });
    let opacity = Texture::from_fn(W, H, |u, v| {
        let (a, b, k) = tile(u, v);
        let r2 = (a - 0.5).powi(2) + (b - 0.5).powi(2);
        let o = if k % 5 == 1 && r2 < 0.09 { 0.15 } else { 1.0 };
        [o, o, o, 1.0]
    });
    // A separate roughness map over the packed one: brushed diagonal streaks.
    let streaks = Texture::from_fn(W, H, |u, v| {
        let r = (0.75 + 0.25 * (40.0 * (u + v) * PI).sin()) as f32;
        [r, r, r, 1.0]
    });
    // A separate metallic map over the packed one: dielectric specks (rust) on the metal.
    let specks = Texture::from_fn(W, H, |u, v| {
        let (a, b) = (fract(u * 48.0), fract(v * 24.0));
        let m = if (a - 0.5).powi(2) + (b - 0.5).powi(2) < 0.04 {
            0.0
        } else {
            1.0
        };
        [m, m, m, 1.0]
    });
    vec![
        base,
        metal_rough,
        normal,
        emissive,
        occlusion,
        opacity,
        streaks,
        specks,
    ]
}

/// `textured`: one sphere with every map (procedural), lit by the sky and three lights.
fn textured_scene() -> Scene {
    let mut ball = sphere([0.0, 0.0, 0.0], 1.55, factors([1.0; 3], 1.0, 1.0));
    ball.factors.emissive = glam::Vec3::ONE;
    ball.factors.emissive_strength = 3.0;
    ball.maps = Maps {
        base_color: Some(0),
        metallic_roughness: Some(1),
        normal: Some(2),
        emissive: Some(3),
        occlusion: Some(4),
        opacity: Some(5),
        metallic: Some(7),
        roughness: Some(6),
        ..Maps::default()
    };
    ball.uv_scale = [2.0, 1.0];
    ball.transparent = true;
    Scene {
        name: "textured".into(),
        camera: Camera {
            eye: [1.2, 1.6, 4.6],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_y_degrees: 42.0,
        },
        spheres: vec![ball],
        lights: vec![
            point_light([-3.0, 2.5, 3.0], [1.0, 0.9, 0.8], 25.0),
            point_light([3.0, -1.0, 2.5], [0.4, 0.6, 1.0], 12.0),
            PunctualLight {
                kind: LightKind::Directional,
                direction: glam::Vec3::new(0.4, -0.5, -0.8),
                ..point_light([0.0; 3], [1.0, 1.0, 1.0], 1.5)
            },
        ],
        textures: textured_maps(),
        env: Source::Builtin,
        options: ShadeOptions::default(),
        green: GreenConvention::OpenGl,
    }
}

/// `furnace`: white dielectric (top row) and white metal (bottom row) spheres of every
/// roughness in a uniform environment of 0.5, no lights, tone mapping off. With multiple
/// scattering every sphere reflects exactly what it receives, so it vanishes.
fn furnace_scene() -> Scene {
    let mut spheres = Vec::new();
    for (row, m) in [0.0f32, 1.0].into_iter().enumerate() {
        for (col, &r) in GRID_ROUGHNESS.iter().enumerate() {
            let center = [col as f32 - 2.5, 0.6 - 1.2 * row as f32, 0.0];
            spheres.push(sphere(center, 0.45, factors([1.0; 3], m, r)));
        }
    }
    Scene {
        name: "furnace".into(),
        camera: front_camera(10.0, 34.0),
        spheres,
        lights: Vec::new(),
        textures: Vec::new(),
        env: Source::Uniform([0.5; 3]),
        options: ShadeOptions {
            tonemap: Tonemapper::Identity,
            ..ShadeOptions::default()
        },
        green: GreenConvention::OpenGl,
    }
}

/// `base` changed by `change`.
fn edit(
    mut base: MaterialFactors<f32>,
    change: impl FnOnce(&mut MaterialFactors<f32>),
) -> MaterialFactors<f32> {
    change(&mut base);
    base
}

/// The maps of `extensions`' last column, one per extension, in the order of its rows.
fn extension_maps() -> Vec<Texture> {
    const W: usize = 128;
    const H: usize = 64;
    let band = |x: f64, n: f64| fract(x * n) < 0.5;
    // Clear coat: strength in bands down the sphere, roughness rising across it.
    let coat = Texture::from_fn(W, H, |u, v| {
        let c = if band(v, 6.0) { 1.0 } else { 0.25 };
        [c, (0.05 + 0.6 * u) as f32, 0.0, 1.0]
    });
    // Sheen: a two-colour checker (display-encoded) and roughness rising across.
    let sheen = Texture::from_fn(W, H, |u, v| {
        let checker = band(u, 8.0) ^ band(v, 4.0);
        let c = if checker {
            [1.0, 0.85, 0.4]
        } else {
            [0.5, 0.8, 1.0]
        };
        [c[0], c[1], c[2], (0.3 + 0.7 * u) as f32]
    });
    // Specular: colour by hue across, strength falling down the sphere.
    let specular = Texture::from_fn(W, H, |u, v| {
        let hue = |k: f64| (0.5 + 0.5 * (2.0 * PI * (u + k / 3.0)).cos()) as f32;
        [hue(0.0), hue(1.0), hue(2.0), (1.0 - 0.8 * v) as f32]
    });
    // Transmission in bands across, the volume's thickness falling down the sphere.
    let transmission = Texture::from_fn(W, H, |u, v| {
        let t = if band(u, 6.0) { 1.0 } else { 0.2 };
        [t, (1.0 - v) as f32, 0.0, 1.0]
    });
    // Iridescence everywhere, the film thinning down the sphere.
    let iridescence = Texture::from_fn(W, H, |_, v| [1.0, (1.0 - v) as f32, 0.0, 1.0]);
    // Anisotropy: the direction turning with latitude (a swirl), full strength.
    let anisotropy = Texture::from_fn(W, H, |_, v| {
        let a = 4.0 * PI * v;
        [
            (0.5 + 0.5 * a.cos()) as f32,
            (0.5 + 0.5 * a.sin()) as f32,
            1.0,
            1.0,
        ]
    });
    vec![coat, sheen, anisotropy, iridescence, transmission, specular]
}

/// `extensions`: a row per glTF material extension, each starting from the material without
/// it (first column), then three settings of the extension, then its map (last column):
/// clear coat (roughness 0, 0.2, 0.5) over a rough red dielectric; sheen (roughness 0.3,
/// 0.6, 1) over dark blue cloth; anisotropy (strength 0.3, 0.6, 0.95) on a brushed metal;
/// iridescence (films of 250, 450, 650 nm) on a dark dielectric; transmission (thin walls of
/// roughness 0.05 and 0.3, and a volume of thickness 0.8 that attenuates to orange); and
/// KHR_materials_ior and specular (ior 1.2, ior 2.4, specular 0.3) on a green dielectric.
/// Lit by the sky, two lights in front and one behind, which the transmitting row lets
/// through.
fn extensions_scene() -> Scene {
    let mut spheres = Vec::new();
    // The sphere at (row, col); `map`, the texture `row` of extension_maps in the slot of
    // that name.
    let mut place = |row: usize, col: usize, f: MaterialFactors<f32>, map: Option<&str>| {
        let center = [col as f32 - 2.0, 2.5 - row as f32, 0.0];
        let mut s = sphere(center, 0.42, f);
        if let Some(name) = map {
            let slot = MAP_NAMES.iter().position(|n| *n == name).unwrap();
            *s.maps.slot_mut(slot) = Some(row);
        }
        spheres.push(s);
    };
    let coat = factors([0.7, 0.12, 0.1], 0.0, 0.7);
    let cloth = factors([0.08, 0.1, 0.35], 0.0, 0.9);
    let brushed = factors([0.95, 0.93, 0.88], 1.0, 0.35);
    let film = factors([0.05, 0.05, 0.08], 0.0, 0.25);
    let glass = factors([0.92, 0.96, 1.0], 0.0, 0.05);
    let green = factors([0.2, 0.5, 0.2], 0.0, 0.3);
    let with_coat = |r: f32| {
        edit(coat, |f| {
            f.clearcoat = 1.0;
            f.clearcoat_roughness = r;
        })
    };
    let with_sheen = |c: [f32; 3], r: f32| {
        edit(cloth, |f| {
            f.sheen_color = glam::Vec3::from_array(c);
            f.sheen_roughness = r;
        })
    };
    let pink = [1.0, 0.55, 0.7];
    let with_anisotropy = |a: f32| edit(brushed, |f| f.anisotropy_strength = a);
    let with_film = |thin: f32, thick: f32| {
        edit(film, |f| {
            f.iridescence = 1.0;
            f.iridescence_thickness_min = thin;
            f.iridescence_thickness_max = thick;
        })
    };
    let with_transmission = |r: f32, thickness: f32, color: [f32; 3]| {
        edit(glass, |f| {
            f.transmission = 1.0;
            f.roughness = r;
            f.thickness = thickness;
            f.attenuation_distance = 0.5;
            f.attenuation_color = glam::Vec3::from_array(color);
        })
    };
    let orange = [0.95, 0.55, 0.2];
    // Each row: the material without the extension, four with it (the last with its map),
    // and the map's slot.
    let rows = [
        (
            coat,
            [
                with_coat(0.0),
                with_coat(0.2),
                with_coat(0.5),
                with_coat(1.0),
            ],
            "clearcoat",
        ),
        (
            cloth,
            [
                with_sheen(pink, 0.3),
                with_sheen(pink, 0.6),
                with_sheen(pink, 1.0),
                with_sheen([1.0; 3], 1.0),
            ],
            "sheen",
        ),
        (
            brushed,
            [
                with_anisotropy(0.3),
                with_anisotropy(0.6),
                with_anisotropy(0.95),
                with_anisotropy(0.8),
            ],
            "anisotropy",
        ),
        (
            film,
            [
                with_film(100.0, 250.0),
                with_film(100.0, 450.0),
                with_film(100.0, 650.0),
                with_film(200.0, 800.0),
            ],
            "iridescence",
        ),
        (
            glass,
            [
                with_transmission(0.05, 0.0, [1.0; 3]),
                with_transmission(0.3, 0.0, [1.0; 3]),
                with_transmission(0.1, 0.8, orange),
                with_transmission(0.1, 0.8, [1.0; 3]),
            ],
            "transmission",
        ),
        (
            green,
            [
                edit(green, |f| f.ior = 1.2),
                edit(green, |f| f.ior = 2.4),
                edit(green, |f| f.specular = 0.3),
                green,
            ],
            "specular",
        ),
    ];
    for (row, (plain, settings, slot)) in rows.into_iter().enumerate() {
        place(row, 0, plain, None);
        for (k, f) in settings.into_iter().enumerate() {
            place(row, k + 1, f, (k == 3).then_some(slot));
        }
    }
    let behind = point_light([0.5, 0.0, -4.0], [1.0, 0.95, 0.85], 30.0);
    Scene {
        name: "extensions".into(),
        camera: front_camera(10.0, 40.0),
        spheres,
        lights: vec![
            point_light([-4.0, 3.0, 4.0], [1.0, 0.9, 0.8], 22.0),
            point_light([4.0, -1.5, 3.5], [0.6, 0.75, 1.0], 14.0),
            behind,
        ],
        textures: extension_maps(),
        env: Source::Builtin,
        options: ShadeOptions::default(),
        green: GreenConvention::OpenGl,
    }
}

/// A built-in scene by name ([`SCENES`]).
pub fn builtin_scene(name: &str) -> Option<Scene> {
    match name {
        "grid" => Some(grid_scene()),
        "textured" => Some(textured_scene()),
        "furnace" => Some(furnace_scene()),
        "extensions" => Some(extensions_scene()),
        _ => None,
    }
}
