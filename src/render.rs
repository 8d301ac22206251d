//! A small renderer of analytic scenes, to prove the shading model on whole images: each pixel
//! is intersected with spheres, textured, shaded by [`shade_fragment`] and blended, on the CPU
//! here and on a GPU by `shaders/render.wgsl` (its twin, run by `refshade::gpu`).
//!
//! Geometry is intersected per pixel on both sides, so that a comparison measures shading, not
//! rasterisation. Texture and environment reads are bilinear, written out the same way on both
//! sides (a + (b − a) t, which returns a constant map's value exactly). The environment is
//! prefiltered once ([`prepare_environment`]) into equirectangular levels, its irradiance
//! projected to nine SH coefficients, and the DFG LUT baked; CPU and GPU read the same texels.
//! Transparent objects are drawn after the opaque ones, back to front ([`draw_order`]), each
//! blended over what lies behind it with [`blend_over`] when it passes the depth test of the
//! opaque objects, as a rasteriser with depth writes off would.

use core::f64::consts::PI;
use std::fmt;

use glam::DVec3;

use crate::blend::{blend_over, blend_over_alpha, draw_order, DrawItem};
use crate::env::{self, EnvError, Equirect, Source};
use crate::ibl::{dfg_lut_uv, roughness_to_lod, sh9_irradiance, DfgModel};
use crate::light::{LightKind, PunctualLight};
use crate::lut::{DfgLut, LutError};
use crate::material::{
    metallic_roughness_from_packed, resolve_material, MaterialFactors, MaterialTexels,
};
use crate::normal::{perturb_normal, GreenConvention};
use crate::real::{Real, Vector2, Vector3};
use crate::shade::{display_color, shade_fragment, shade_lights, IndirectLight, ShadeOptions};
use crate::tonemap::Tonemapper;

/// The built-in scenes, by `--scene` name.
pub const SCENES: &[&str] = &["grid", "textured", "furnace"];

/// The largest image side the renderer takes: 2048² RGBA f32 pixels are 64 MiB, half the
/// storage-buffer binding that every wgpu adapter offers.
pub const MAX_SIZE: usize = 2048;

/// The most transparent objects a scene may hold: the GPU kernel collects a pixel's
/// transparent hits into a list this long before it shades them.
pub const MAX_TRANSPARENT: usize = 8;

/// The largest environment cube face [`prepare_environment`] takes: level 0 becomes a
/// 2048 × 1024 equirectangular image, 32 MiB of RGBA f32.
pub const MAX_ENV_SIZE: usize = 512;

/// Why a render could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RenderError {
    /// The environment could not be read or prefiltered.
    Env(EnvError),
    /// The DFG LUT could not be baked.
    Lut(LutError),
    /// A size or setting is out of range.
    Setting(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Env(e) => write!(f, "{e}"),
            RenderError::Lut(e) => write!(f, "{e}"),
            RenderError::Setting(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// An RGBA texture of stored values in `[0, 1]` (colour maps display-encoded, as in a UNORM
/// texture that is not sRGB-typed), row 0 at v = 0, sampled bilinearly with repeat.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Texels across.
    pub width: usize,
    /// Texels down.
    pub height: usize,
    /// Row-major RGBA.
    pub texels: Vec<[f32; 4]>,
}

impl Texture {
    /// A texture whose texel centres take `f(u, v)`.
    pub fn from_fn(width: usize, height: usize, f: impl Fn(f64, f64) -> [f32; 4]) -> Texture {
        let texels = (0..width * height)
            .map(|k| {
                let u = ((k % width) as f64 + 0.5) / width as f64;
                let v = ((k / width) as f64 + 0.5) / height as f64;
                f(u, v)
            })
            .collect();
        Texture {
            width,
            height,
            texels,
        }
    }
}

/// The map slots of a material, in the order of [`Maps::slots`] and of the WGSL twin.
pub const MAP_NAMES: [&str; 8] = [
    "base_color",
    "metallic_roughness",
    "normal",
    "emissive",
    "occlusion",
    "opacity",
    "metallic",
    "roughness",
];

/// The texel a missing map reads as, per slot of [`MAP_NAMES`]: white (glTF's multiplicative
/// identity) except the normal map's flat (0.5, 0.5, 1).
pub const NEUTRAL_TEXELS: [[f32; 4]; 8] = [
    [1.0, 1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
    [0.5, 0.5, 1.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
];

/// Which texture (an index into [`Scene::textures`]) each map slot reads; `None` is missing.
/// Metallic-roughness is glTF's packed map (G roughness, B metallic); the separate metallic
/// and roughness maps, occlusion and opacity read R. A material may use the packed map, the
/// separate ones, or both: like every map, each multiplies (metallic = factor × packed B ×
/// separate R).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Maps {
    /// Base colour (RGB display-encoded, A coverage).
    pub base_color: Option<usize>,
    /// glTF packed metallic (B) and roughness (G).
    pub metallic_roughness: Option<usize>,
    /// Tangent-space normal map.
    pub normal: Option<usize>,
    /// Emissive colour, display-encoded.
    pub emissive: Option<usize>,
    /// Ambient occlusion (R).
    pub occlusion: Option<usize>,
    /// Opacity (R).
    pub opacity: Option<usize>,
    /// Separate metallic map (R).
    pub metallic: Option<usize>,
    /// Separate roughness map (R).
    pub roughness: Option<usize>,
}

impl Maps {
    /// The slots in the order of [`MAP_NAMES`].
    pub fn slots(&self) -> [Option<usize>; 8] {
        [
            self.base_color,
            self.metallic_roughness,
            self.normal,
            self.emissive,
            self.occlusion,
            self.opacity,
            self.metallic,
            self.roughness,
        ]
    }

    /// The slot `index` of [`MAP_NAMES`], to set.
    pub fn slot_mut(&mut self, index: usize) -> &mut Option<usize> {
        match index {
            0 => &mut self.base_color,
            1 => &mut self.metallic_roughness,
            2 => &mut self.normal,
            3 => &mut self.emissive,
            4 => &mut self.occlusion,
            5 => &mut self.opacity,
            6 => &mut self.metallic,
            _ => &mut self.roughness,
        }
    }
}

/// A sphere with a material. Texture coordinates are the equirectangular mapping of its
/// normal (u = 0.5 + atan2(x, −z)/2π, v = acos(y)/π), times `uv_scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: [f32; 3],
    /// Radius, > 0.
    pub radius: f32,
    /// Authored material constants.
    pub factors: MaterialFactors<f32>,
    /// Its maps.
    pub maps: Maps,
    /// Repeats of the maps across and down.
    pub uv_scale: [f32; 2],
    /// Drawn with blending (after the opaque objects, back to front).
    pub transparent: bool,
}

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Position.
    pub eye: [f32; 3],
    /// The point looked at.
    pub target: [f32; 3],
    /// The up direction (not parallel to the view).
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    pub fov_y_degrees: f32,
}

/// A scene: camera, spheres, lights, textures, environment and shading options.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Its name, for reports.
    pub name: String,
    /// The camera.
    pub camera: Camera,
    /// The objects.
    pub spheres: Vec<Sphere>,
    /// The lights; at most [`MAX_LIGHTS`](crate::light::MAX_LIGHTS) are used.
    pub lights: Vec<PunctualLight<f32>>,
    /// The textures the maps index.
    pub textures: Vec<Texture>,
    /// The environment.
    pub env: Source,
    /// Shading options (tone mapper, transfers, multiple scattering).
    pub options: ShadeOptions,
    /// Normal-map green convention.
    pub green: GreenConvention,
}

/// The camera basis and pixel mapping of a render, in `f32` as both sides use it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Camera position.
    pub eye: [f32; 3],
    /// Unit view direction.
    pub forward: [f32; 3],
    /// Right, scaled by tan(fov/2) · aspect.
    pub right: [f32; 3],
    /// Up, scaled by tan(fov/2).
    pub up: [f32; 3],
    /// Pixels across.
    pub width: u32,
    /// Pixels down.
    pub height: u32,
}

impl View {
    /// The view of `camera` for an image of `width` × `height`.
    pub fn new(camera: &Camera, width: u32, height: u32) -> View {
        let eye = DVec3::from_array(camera.eye.map(f64::from));
        let forward = (DVec3::from_array(camera.target.map(f64::from)) - eye).normalize();
        let right = forward
            .cross(DVec3::from_array(camera.up.map(f64::from)))
            .normalize();
        let up = right.cross(forward);
        let tan = (f64::from(camera.fov_y_degrees).to_radians() / 2.0).tan();
        let aspect = f64::from(width) / f64::from(height);
        let f32s = |v: DVec3| v.to_array().map(|x| x as f32);
        View {
            eye: camera.eye,
            forward: f32s(forward),
            right: f32s(right * (tan * aspect)),
            up: f32s(up * tan),
            width,
            height,
        }
    }
}

/// How the environment is prepared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnvironmentSettings {
    /// Cube face size of level 0 (each level halves it).
    pub size: usize,
    /// Prefiltered levels, roughness 0 to 1 ([`roughness_to_lod`]).
    pub levels: usize,
    /// GGX samples per prefiltered texel.
    pub samples: u32,
    /// The DFG model of the LUT.
    pub lut_model: DfgModel,
    /// LUT side.
    pub lut_size: usize,
    /// Samples per LUT texel.
    pub lut_samples: u32,
}

impl Default for EnvironmentSettings {
    fn default() -> Self {
        EnvironmentSettings {
            size: 128,
            levels: 6,
            samples: env::PREFILTER_DEFAULT_SAMPLES,
            lut_model: DfgModel::SchlickGgx,
            lut_size: 32,
            lut_samples: 4096,
        }
    }
}

/// One equirectangular level of a prepared environment inside [`Environment::texels`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Level {
    /// First texel.
    pub offset: usize,
    /// Texels across.
    pub width: usize,
    /// Texels down.
    pub height: usize,
}

/// An environment ready to shade with: GGX-prefiltered equirectangular levels (level 0 the
/// environment itself, also the sky), SH9 irradiance, and the DFG LUT.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The levels, roughness `level / (levels − 1)`.
    pub levels: Vec<Level>,
    /// Every level's linear RGB texels (A unused), level after level.
    pub texels: Vec<[f32; 4]>,
    /// Nine SH coefficients of radiance.
    pub sh9: [[f32; 3]; 9],
    /// LUT side.
    pub lut_size: usize,
    /// LUT texels (scale, bias), row 0 roughness ≈ 0.
    pub lut: Vec<[f32; 2]>,
}

/// Prefilters `source` into an [`Environment`].
pub fn prepare_environment(
    source: &Source,
    settings: &EnvironmentSettings,
) -> Result<Environment, RenderError> {
    if !(1..=MAX_ENV_SIZE).contains(&settings.size) || !settings.size.is_power_of_two() {
        return Err(RenderError::Setting(format!(
            "environment size must be a power of two in [1, {MAX_ENV_SIZE}], got {}",
            settings.size
        )));
    }
    let cube = source.to_cube(settings.size);
    let cubes = env::prefilter(&cube, settings.levels, settings.samples, &|_| {})
        .map_err(RenderError::Env)?;
    let (mut levels, mut texels) = (Vec::new(), Vec::new());
    for c in &cubes {
        let e = Equirect::from_cube(c, (4 * c.size).max(8));
        levels.push(Level {
            offset: texels.len(),
            width: e.width,
            height: e.height,
        });
        texels.extend(e.pixels.iter().map(|p| [p[0], p[1], p[2], 0.0]));
    }
    let sh = env::project_sh9(&cube);
    let lut = DfgLut::bake(
        settings.lut_model,
        settings.lut_size,
        settings.lut_samples,
        &|_| {},
    )
    .map_err(RenderError::Lut)?;
    Ok(Environment {
        levels,
        texels,
        sh9: sh.map(|c| c.map(|x| x as f32)),
        lut_size: lut.size,
        lut: lut.texels.iter().map(|t| t.map(|x| x as f32)).collect(),
    })
}

/// Rendered pixels: display RGB (linear for the `linear` output transfer) and alpha.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Row-major RGBA, top row first.
    pub pixels: Vec<[f64; 4]>,
}

impl Image {
    /// 8-bit RGB, each channel round(saturate(c) · 255).
    pub fn to_rgb8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| [p[0], p[1], p[2]].map(quantize))
            .collect()
    }

    /// The mean of each RGB channel.
    pub fn mean(&self) -> [f64; 3] {
        let mut m = [0.0; 3];
        for p in &self.pixels {
            for c in 0..3 {
                m[c] += p[c];
            }
        }
        m.map(|x| x / self.pixels.len().max(1) as f64)
    }
}

#[inline]
fn quantize(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// How two renders of the same size differ, on their 8-bit RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// 10 log10(255² / MSE) over every channel; [`PSNR_IDENTICAL`] when they are identical.
    pub psnr_db: f64,
    /// The largest difference of a channel, in 8-bit steps.
    pub max_abs_8bit: u8,
    /// Channels that differ at all.
    pub differing: usize,
}

/// The PSNR reported for identical images (the true value is infinite).
pub const PSNR_IDENTICAL: f64 = 999.0;

/// Compares `a` and `b` (same size) on their 8-bit RGB.
pub fn compare(a: &Image, b: &Image) -> Comparison {
    let (qa, qb) = (a.to_rgb8(), b.to_rgb8());
    let (mut sum, mut max, mut differing) = (0.0f64, 0u8, 0usize);
    for (x, y) in qa.iter().zip(&qb) {
        let d = x.abs_diff(*y);
        sum += f64::from(d) * f64::from(d);
        max = max.max(d);
        differing += usize::from(d > 0);
    }
    let mse = sum / qa.len().max(1) as f64;
    Comparison {
        psnr_db: if mse == 0.0 {
            PSNR_IDENTICAL
        } else {
            10.0 * (255.0 * 255.0 / mse).log10()
        },
        max_abs_8bit: max,
        differing,
    }
}

/// The 8-bit difference |a − b| × `gain` per channel, as an image to look at.
pub fn difference_image(a: &Image, b: &Image, gain: f64) -> Image {
    let pixels = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| {
            let d = |c: usize| {
                (f64::from(quantize(p[c]).abs_diff(quantize(q[c]))) * gain / 255.0).min(1.0)
            };
            [d(0), d(1), d(2), 1.0]
        })
        .collect();
    Image {
        width: a.width,
        height: a.height,
        pixels,
    }
}

/// The order the objects of `scene` are drawn in: [`draw_order`] by the distance from the
/// eye to each centre.
pub fn scene_draw_order(scene: &Scene) -> Vec<usize> {
    let eye = DVec3::from_array(scene.camera.eye.map(f64::from));
    let items: Vec<DrawItem> = scene
        .spheres
        .iter()
        .map(|s| DrawItem {
            distance: DVec3::from_array(s.center.map(f64::from)).distance(eye),
            transparent: s.transparent,
        })
        .collect();
    draw_order(&items)
}

/// Checks a scene, its environment and the size before a render.
pub fn validate(
    scene: &Scene,
    env: &Environment,
    width: usize,
    height: usize,
) -> Result<(), RenderError> {
    if !(1..=MAX_SIZE).contains(&width) || !(1..=MAX_SIZE).contains(&height) {
        return Err(RenderError::Setting(format!(
            "image size must be in [1, {MAX_SIZE}], got {width} x {height}"
        )));
    }
    let c = &scene.camera;
    let v = |a: [f32; 3]| DVec3::from_array(a.map(f64::from));
    let view = v(c.target) - v(c.eye);
    let finite = [c.eye, c.target, c.up]
        .iter()
        .flatten()
        .all(|x| x.is_finite());
    if !finite
        || view.length() == 0.0
        || view.cross(v(c.up)).length() <= 1e-9 * view.length() * v(c.up).length()
        || !(c.fov_y_degrees > 0.0 && c.fov_y_degrees < 180.0)
    {
        return Err(RenderError::Setting(
            "the camera needs finite eye, target and up, eye != target, up not along the \
             view, and a field of view in (0, 180) degrees"
                .into(),
        ));
    }
    let levels_fit = !env.levels.is_empty()
        && env.levels.iter().all(|l| {
            l.width > 0 && l.height > 0 && l.offset + l.width * l.height <= env.texels.len()
        });
    if !levels_fit || env.lut_size == 0 || env.lut.len() != env.lut_size * env.lut_size {
        return Err(RenderError::Setting(
            "the environment's levels or LUT do not fit its texels".into(),
        ));
    }
    let transparent = scene.spheres.iter().filter(|s| s.transparent).count();
    if transparent > MAX_TRANSPARENT {
        return Err(RenderError::Setting(format!(
            "at most {MAX_TRANSPARENT} transparent spheres, got {transparent}"
        )));
    }
    for (i, s) in scene.spheres.iter().enumerate() {
        if !(s.radius > 0.0 && s.radius.is_finite()) {
            return Err(RenderError::Setting(format!(
                "sphere {i}: radius must be finite and > 0"
            )));
        }
        for t in s.maps.slots().into_iter().flatten() {
            let ok = scene
                .textures
                .get(t)
                .is_some_and(|t| t.width > 0 && t.height > 0);
            if !ok {
                return Err(RenderError::Setting(format!(
                    "sphere {i}: map texture {t} is missing or empty"
                )));
            }
        }
    }
    Ok(())
}

// ---- the per-pixel model, generic so that f64 gives the reference render ----

#[inline]
fn v3<T: Real>(a: [f32; 3]) -> T::Vec3 {
    T::Vec3::new(
        T::lit(f64::from(a[0])),
        T::lit(f64::from(a[1])),
        T::lit(f64::from(a[2])),
    )
}

#[inline]
fn lerp<T: Real>(a: T, b: T, t: T) -> T {
    a + (b - a) * t
}

#[inline]
fn lerp_n<T: Real, const N: usize>(a: [T; N], b: [T; N], t: T) -> [T; N] {
    core::array::from_fn(|c| lerp(a[c], b[c], t))
}

/// How a grid extends past its edges along one axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Edge {
    /// Wrap around (textures across and down, environments across).
    Repeat,
    /// Clamp to the edge texel (environments at the poles, the LUT).
    Clamp,
}

/// Bilinear read of a row-major `width` × `height` grid at `uv` (texel centres at
/// (i + 0.5) / n), each axis extended by its [`Edge`]; `fetch` returns texel `y · width + x`.
/// The one reader of textures, environment levels and the LUT, as `refshade_bilinear` is on
/// the GPU.
#[inline]
fn bilinear<T: Real, const N: usize>(
    fetch: impl Fn(usize) -> [f32; N],
    width: usize,
    height: usize,
    uv: T::Vec2,
    edges: [Edge; 2],
) -> [T; N] {
    let coordinate = |u: T, n: usize, edge: Edge| {
        let f = u * T::from_u32(n as u32) - T::lit(0.5);
        match edge {
            Edge::Repeat => f,
            Edge::Clamp => f.clamp_to(T::ZERO, T::from_u32(n as u32 - 1)),
        }
    };
    let fx = coordinate(uv.x(), width, edges[0]);
    let fy = coordinate(uv.y(), height, edges[1]);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let (xi, yi) = (x0.to_f64() as i64, y0.to_f64() as i64);
    let index = |i: i64, n: usize, edge: Edge| match edge {
        Edge::Repeat => i.rem_euclid(n as i64) as usize,
        Edge::Clamp => i.clamp(0, n as i64 - 1) as usize,
    };
    let tap = |x: i64, y: i64| {
        fetch(index(y, height, edges[1]) * width + index(x, width, edges[0]))
            .map(|c| T::lit(f64::from(c)))
    };
    let top = lerp_n(tap(xi, yi), tap(xi + 1, yi), tx);
    let bottom = lerp_n(tap(xi, yi + 1), tap(xi + 1, yi + 1), tx);
    lerp_n(top, bottom, ty)
}

/// A texture read with repeat in both directions.
#[inline]
fn sample_texture<T: Real>(t: &Texture, uv: T::Vec2) -> [T; 4] {
    bilinear(|i| t.texels[i], t.width, t.height, uv, [Edge::Repeat; 2])
}

/// atan(a) for a ∈ [0, 1], |error| ≤ 2e-8 [Abramowitz and Stegun 1964, 4.4.49]. Written out
/// with + and × so that the CPU and every GPU compute the same thing: GPU atan2 and acos may
/// be far less accurate (lavapipe's acos is off by 5e-5, which moved texture reads by 1/150
/// of a texel and showed at the edges of the normal map).
#[inline]
fn atan_unit<T: Real>(a: T) -> T {
    const C: [f64; 8] = [
        0.0028662257,
        -0.0161657367,
        0.0429096138,
        -0.0752896400,
        0.1065626393,
        -0.1420889944,
        0.1999355085,
        -0.3333314528,
    ];
    let s = a * a;
    let mut p = T::lit(C[0]);
    for c in &C[1..] {
        p = p * s + T::lit(*c);
    }
    a + a * (s * p)
}

/// atan2(y, x) in [−π, π] from [`atan_unit`] by octant; 0 for (0, 0).
#[inline]
fn atan2_poly<T: Real>(y: T, x: T) -> T {
    let (ax, ay) = (x.max(-x), y.max(-y));
    let hi = ax.max(ay);
    let a = if hi > T::ZERO {
        ax.min(ay) / hi
    } else {
        T::ZERO
    };
    let mut r = atan_unit(a);
    if ay > ax {
        r = T::lit(PI / 2.0) - r;
    }
    if x < T::ZERO {
        r = T::PI - r;
    }
    if y < T::ZERO {
        -r
    } else {
        r
    }
}

/// acos(x) = atan2(√((1 − x)(1 + x)), x), x clamped to [−1, 1].
#[inline]
fn acos_poly<T: Real>(x: T) -> T {
    let x = x.clamp_to(-T::ONE, T::ONE);
    atan2_poly(((T::ONE - x) * (T::ONE + x)).sqrt(), x)
}

/// Equirectangular coordinates of a unit direction (as [`Equirect::coordinates`]).
#[inline]
fn equirect_uv<T: Real>(d: T::Vec3) -> T::Vec2 {
    let two_pi = T::lit(2.0 * PI);
    T::Vec2::new(
        T::lit(0.5) + atan2_poly(d.x(), -d.z()) / two_pi,
        acos_poly(d.y()) / T::PI,
    )
}

/// One environment level towards the unit direction `d`: wrapped across, clamped at the poles.
#[inline]
fn sample_level<T: Real>(env: &Environment, level: usize, d: T::Vec3) -> [T; 4] {
    let l = env.levels[level];
    bilinear(
        |i| env.texels[l.offset + i],
        l.width,
        l.height,
        equirect_uv::<T>(d),
        [Edge::Repeat, Edge::Clamp],
    )
}

/// The environment towards `d` at a fractional level, linear between the two levels.
#[inline]
fn sample_environment<T: Real>(env: &Environment, d: T::Vec3, lod: T) -> T::Vec3 {
    let top = env.levels.len() - 1;
    let lod = lod.clamp_to(T::ZERO, T::from_u32(top as u32));
    let lo = lod.floor();
    let lo_index = (lo.to_f64() as usize).min(top);
    let hi_index = (lo_index + 1).min(top);
    let c = lerp_n(
        sample_level(env, lo_index, d),
        sample_level(env, hi_index, d),
        lod - lo,
    );
    T::Vec3::new(c[0], c[1], c[2])
}

/// The LUT's (scale, bias) at `uv`, bilinear with clamp to edge.
#[inline]
fn sample_lut<T: Real>(env: &Environment, uv: T::Vec2) -> T::Vec2 {
    let n = env.lut_size;
    let c = bilinear(|i| env.lut[i], n, n, uv, [Edge::Clamp; 2]);
    T::Vec2::new(c[0], c[1])
}

/// The unit ray direction through the continuous pixel position (px, py).
#[inline]
fn ray_direction<T: Real>(view: &View, px: T, py: T) -> T::Vec3 {
    let two = T::lit(2.0);
    let sx = two * px / T::from_u32(view.width) - T::ONE;
    let sy = T::ONE - two * py / T::from_u32(view.height);
    (v3::<T>(view.forward) + v3::<T>(view.right) * sx + v3::<T>(view.up) * sy)
        .normalize_or(v3::<T>(view.forward))
}

/// The nearest front-facing hit of the ray (o, d) (d unit) with a sphere: t > 0, or none.
///
/// The discriminant is r² − |oc − (oc·d) d|², the squared half-chord from the ray's closest
/// approach [Haines et al. 2019, Ray Tracing Gems ch. 7], not b² − (|oc|² − r²): near the
/// silhouette the latter cancels (b² ≈ |oc|² ≈ 100 here), so rounding, or a GPU compiler's
/// fused multiply-add, could flip a pixel between hit and miss.
#[inline]
fn intersect<T: Real>(o: T::Vec3, d: T::Vec3, center: T::Vec3, radius: T) -> Option<T> {
    let oc = o - center;
    let b = oc.dot(d);
    let perp = oc - d * b;
    let disc = radius * radius - perp.dot(perp);
    if disc.is_nan() || disc < T::ZERO {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > T::lit(1e-4)).then_some(t)
}

/// The offset from `p` to where the ray (o, d) meets the tangent plane at p (normal n): the
/// surface's screen-space derivative for a neighbouring pixel's ray [Igehy 1999]; zero at the
/// silhouette, where the plane is edge-on.
#[inline]
fn tangent_plane_offset<T: Real>(o: T::Vec3, d: T::Vec3, p: T::Vec3, n: T::Vec3) -> T::Vec3 {
    let den = d.dot(n);
    if den.is_nan() || den.max(-den) < T::lit(1e-6) {
        return T::Vec3::splat(T::ZERO);
    }
    let t = (p - o).dot(n) / den;
    o + d * t - p
}

/// The change of the sphere's (u, v) for a change `dq` of its unit normal q.
#[inline]
fn uv_differential<T: Real>(q: T::Vec3, dq: T::Vec3) -> T::Vec2 {
    let s2 = (q.x() * q.x() + q.z() * q.z()).max(T::lit(1e-8));
    T::Vec2::new(
        (q.x() * dq.z() - q.z() * dq.x()) / (T::lit(2.0 * PI) * s2),
        -dq.y() / (T::PI * s2.sqrt()),
    )
}

/// A render's scene data converted to `T` once.
struct Prepared<'a, T: Real> {
    scene: &'a Scene,
    env: &'a Environment,
    view: View,
    order: Vec<usize>,
    lights: Vec<PunctualLight<T>>,
    sh9: [T::Vec3; 9],
}

fn light_to<T: Real>(l: &PunctualLight<f32>) -> PunctualLight<T> {
    let s = |x: f32| T::lit(f64::from(x));
    let v = |a: glam::Vec3| v3::<T>(a.to_array());
    PunctualLight {
        position: v(l.position),
        kind: l.kind,
        direction: v(l.direction),
        range: s(l.range),
        color: v(l.color),
        intensity: s(l.intensity),
        cos_outer: s(l.cos_outer),
        cos_inner: s(l.cos_inner),
    }
}

fn factors_to<T: Real>(f: &MaterialFactors<f32>) -> MaterialFactors<T> {
    let s = |x: f32| T::lit(f64::from(x));
    let v = |a: glam::Vec3| v3::<T>(a.to_array());
    MaterialFactors {
        base_color: v(f.base_color),
        base_alpha: s(f.base_alpha),
        emissive: v(f.emissive),
        metallic: s(f.metallic),
        roughness: s(f.roughness),
        emissive_strength: s(f.emissive_strength),
    }
}

/// Shades the hit of the ray through pixel (x, y) with sphere `s` at distance t.
fn shade_hit<T: Real>(p: &Prepared<T>, s: &Sphere, x: T, y: T, d: T::Vec3, t: T) -> [T; 4] {
    let o = v3::<T>(p.view.eye);
    let center = v3::<T>(s.center);
    let radius = T::lit(f64::from(s.radius));
    let position = o + d * t;
    let n = (position - center).normalize_or(d * -T::ONE);
    let scale = T::Vec2::new(
        T::lit(f64::from(s.uv_scale[0])),
        T::lit(f64::from(s.uv_scale[1])),
    );
    let uv0 = equirect_uv::<T>(n);
    let uv = T::Vec2::new(uv0.x() * scale.x(), uv0.y() * scale.y());
    let half = T::lit(0.5);
    let dp_dx = tangent_plane_offset::<T>(
        o,
        ray_direction::<T>(&p.view, x + half + T::ONE, y + half),
        position,
        n,
    );
    let dp_dy = tangent_plane_offset::<T>(
        o,
        ray_direction::<T>(&p.view, x + half, y + half + T::ONE),
        position,
        n,
    );
    let duv = |dp: T::Vec3| {
        let g = uv_differential::<T>(n, dp / radius);
        T::Vec2::new(g.x() * scale.x(), g.y() * scale.y())
    };
    let slots = s.maps.slots();
    let texel = |slot: usize| match slots[slot] {
        Some(i) => sample_texture::<T>(&p.scene.textures[i], uv),
        None => NEUTRAL_TEXELS[slot].map(|c| T::lit(f64::from(c))),
    };
    let base = texel(0);
    let mr = texel(1);
    let mr = metallic_roughness_from_packed::<T>(T::Vec3::new(mr[0], mr[1], mr[2]));
    let normal = texel(2);
    let emissive = texel(3);
    let texels = MaterialTexels {
        base_color: T::Vec3::new(base[0], base[1], base[2]),
        base_alpha: base[3],
        metallic: mr.x() * texel(6)[0],
        roughness: mr.y() * texel(7)[0],
        emissive: T::Vec3::new(emissive[0], emissive[1], emissive[2]),
        occlusion: texel(4)[0],
        opacity: texel(5)[0],
    };
    let options = &p.scene.options;
    let surface = resolve_material(&factors_to::<T>(&s.factors), &texels, options.transfer);
    let n = perturb_normal::<T>(
        n,
        dp_dx,
        dp_dy,
        duv(dp_dx),
        duv(dp_dy),
        T::Vec3::new(normal[0], normal[1], normal[2]),
        p.scene.green,
    );
    let v = d * -T::ONE;
    let r = surface
        .roughness
        .clamp_to(T::lit(crate::brdf::MIN_SHADE_ROUGHNESS), T::ONE);
    let lod = roughness_to_lod(crate::real::Roughness(r), p.env.levels.len() as u32);
    let reflected = n * (T::lit(2.0) * n.dot(v)) - v;
    let n_dot_v = n
        .dot(v)
        .clamp_to(T::lit(crate::brdf::MIN_SHADE_N_DOT_V), T::ONE);
    let c = &p.sh9;
    let indirect = IndirectLight {
        prefiltered: sample_environment::<T>(p.env, reflected.normalize_or(n), lod),
        irradiance: sh9_irradiance::<T>(n, c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]),
        dfg: sample_lut::<T>(p.env, dfg_lut_uv(n_dot_v, crate::real::Roughness(r))),
    };
    let direct = shade_lights(&surface, n, v, position, &p.lights, options.transfer);
    let f = shade_fragment(&surface, n, v, &indirect, direct, options);
    [f.color.x(), f.color.y(), f.color.z(), f.alpha]
}

/// Pixel (x, y): the sky, the nearest opaque hit over it, then the transparent hits in front
/// of that, in draw order, each blended over.
fn pixel<T: Real>(p: &Prepared<T>, x: usize, y: usize) -> [T; 4] {
    let (xf, yf) = (T::from_u32(x as u32), T::from_u32(y as u32));
    let half = T::lit(0.5);
    let d = ray_direction::<T>(&p.view, xf + half, yf + half);
    let o = v3::<T>(p.view.eye);
    let hit = |s: &Sphere| intersect::<T>(o, d, v3::<T>(s.center), T::lit(f64::from(s.radius)));
    let mut depth = T::lit(1e30);
    let mut nearest = None;
    for &i in &p.order {
        let s = &p.scene.spheres[i];
        if s.transparent {
            continue;
        }
        if let Some(t) = hit(s).filter(|t| *t < depth) {
            depth = t;
            nearest = Some(i);
        }
    }
    // The sky only where no opaque sphere covers it.
    let mut color = match nearest {
        Some(i) => {
            let c = shade_hit(p, &p.scene.spheres[i], xf, yf, d, depth);
            T::Vec3::new(c[0], c[1], c[2])
        }
        None => {
            let options = &p.scene.options;
            let sky = sample_environment::<T>(p.env, d, T::ZERO);
            display_color::<T>(sky, options.tonemap, options.output)
        }
    };
    let mut alpha = T::ONE;
    for &i in &p.order {
        let s = &p.scene.spheres[i];
        if !s.transparent {
            continue;
        }
        if let Some(t) = hit(s).filter(|t| *t < depth) {
            let c = shade_hit(p, s, xf, yf, d, t);
            color = blend_over::<T>(T::Vec3::new(c[0], c[1], c[2]), c[3], color);
            alpha = blend_over_alpha(c[3], alpha);
        }
    }
    [color.x(), color.y(), color.z(), alpha]
}

/// Renders `scene` on the CPU in precision `T` (`f32` to compare with a GPU, `f64` as the
/// reference), on every core.
pub fn render_cpu<T: Real>(
    scene: &Scene,
    env: &Environment,
    width: usize,
    height: usize,
) -> Result<Image, RenderError> {
    validate(scene, env, width, height)?;
    let prepared = Prepared::<T> {
        scene,
        env,
        view: View::new(&scene.camera, width as u32, height as u32),
        order: scene_draw_order(scene),
        lights: scene
            .lights
            .iter()
            .take(crate::light::MAX_LIGHTS)
            .map(light_to::<T>)
            .collect(),
        sh9: env.sh9.map(v3::<T>),
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // Bands of a few rows dealt out in turn, so that every thread gets its share of the
    // spheres and of the cheap sky.
    const BAND_ROWS: usize = 4;
    let mut pixels = vec![[0.0f64; 4]; width * height];
    // (band index, its pixels), per thread.
    type Band<'a> = (usize, &'a mut [[f64; 4]]);
    let mut work: Vec<Vec<Band>> = (0..threads).map(|_| Vec::new()).collect();
    for (band, out) in pixels.chunks_mut(BAND_ROWS * width).enumerate() {
        work[band % threads].push((band, out));
    }
    std::thread::scope(|scope| {
        for bands in work {
            let prepared = &prepared;
            scope.spawn(move || {
                for (band, out) in bands {
                    for (k, px) in out.iter_mut().enumerate() {
                        let (x, y) = (k % width, band * BAND_ROWS + k / width);
                        *px = pixel(prepared, x, y).map(T::to_f64);
                    }
                }
            });
        }
    });
    Ok(Image {
        width,
        height,
        pixels,
    })
}

// ---- the built-in scenes ----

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

/// A built-in scene by name ([`SCENES`]).
pub fn builtin_scene(name: &str) -> Option<Scene> {
    match name {
        "grid" => Some(grid_scene()),
        "textured" => Some(textured_scene()),
        "furnace" => Some(furnace_scene()),
        _ => None,
    }
}
