//! What a scene is: spheres with materials and maps, lights, a camera, an environment and
//! the shading options; the view it is seen through; and the checks a scene must pass.

use glam::DVec3;

use super::*;
use crate::blend::{draw_order, DrawItem};
use crate::env::Source;
use crate::light::PunctualLight;
use crate::material::MaterialFactors;
use crate::normal::GreenConvention;
use crate::shade::ShadeOptions;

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

/// The map slots of a material, in the order of [`Maps::slots`] and of the WGSL twin: the
/// core model's eight, then the extensions'.
pub const MAP_NAMES: [&str; MAP_SLOTS] = [
    "base_color",
    "metallic_roughness",
    "normal",
    "emissive",
    "occlusion",
    "opacity",
    "metallic",
    "roughness",
    "clearcoat",
    "sheen",
    "specular",
    "transmission",
    "iridescence",
    "anisotropy",
];

/// How many map slots a material has.
pub const MAP_SLOTS: usize = 14;

/// The texel a missing map reads as, per slot of [`MAP_NAMES`]: white (glTF's multiplicative
/// identity) except the normal map's flat (0.5, 0.5, 1) and the anisotropy map's
/// (1, 0.5, 1), the tangent's direction at full strength.
pub const NEUTRAL_TEXELS: [[f32; 4]; MAP_SLOTS] = {
    let mut t = [[1.0; 4]; MAP_SLOTS];
    t[2] = [0.5, 0.5, 1.0, 1.0];
    t[13] = [1.0, 0.5, 1.0, 1.0];
    t
};

/// Which texture (an index into [`Scene::textures`]) each map slot reads; `None` is missing.
/// Metallic-roughness is glTF's packed map (G roughness, B metallic); the separate metallic
/// and roughness maps, occlusion and opacity read R. A material may use the packed map, the
/// separate ones, or both: like every map, each multiplies (metallic = factor × packed B ×
/// separate R). The extensions' maps pack what glTF lets one image carry for two textures.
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
    /// Clear coat strength (R, `clearcoatTexture`) and roughness (G,
    /// `clearcoatRoughnessTexture`).
    pub clearcoat: Option<usize>,
    /// Sheen colour (RGB display-encoded, `sheenColorTexture`) and roughness (A,
    /// `sheenRoughnessTexture`).
    pub sheen: Option<usize>,
    /// Specular colour (RGB display-encoded, `specularColorTexture`) and strength (A,
    /// `specularTexture`).
    pub specular: Option<usize>,
    /// Transmission (R, `transmissionTexture`) and the volume's thickness (G,
    /// `thicknessTexture`).
    pub transmission: Option<usize>,
    /// Iridescence strength (R, `iridescenceTexture`) and film thickness (G,
    /// `iridescenceThicknessTexture`).
    pub iridescence: Option<usize>,
    /// Anisotropy direction (RG) and strength (B), `anisotropyTexture`.
    pub anisotropy: Option<usize>,
}

impl Maps {
    /// The slots in the order of [`MAP_NAMES`].
    pub fn slots(&self) -> [Option<usize>; MAP_SLOTS] {
        [
            self.base_color,
            self.metallic_roughness,
            self.normal,
            self.emissive,
            self.occlusion,
            self.opacity,
            self.metallic,
            self.roughness,
            self.clearcoat,
            self.sheen,
            self.specular,
            self.transmission,
            self.iridescence,
            self.anisotropy,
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
            7 => &mut self.roughness,
            8 => &mut self.clearcoat,
            9 => &mut self.sheen,
            10 => &mut self.specular,
            11 => &mut self.transmission,
            12 => &mut self.iridescence,
            _ => &mut self.anisotropy,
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

impl Scene {
    /// Whether a sphere has sheen (a sheen colour factor that is not black), and so reads
    /// the environment's sheen table.
    pub fn has_sheen(&self) -> bool {
        self.spheres
            .iter()
            .any(|s| s.factors.sheen_color.max_element() > 0.0)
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
        return Err(RenderError::ImageSize { width, height });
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
        return Err(RenderError::Camera);
    }
    let levels_fit = !env.levels.is_empty()
        && env.levels.iter().all(|l| {
            l.width > 0 && l.height > 0 && l.offset + l.width * l.height <= env.texels.len()
        });
    // The sheen table may be left out where no sphere has sheen.
    let tables_fit = env.lut_size > 0
        && env.lut.len() == env.lut_size * env.lut_size
        && env.sheen_lut.len() == env.sheen_lut_size * env.sheen_lut_size
        && (env.sheen_lut_size > 0 || !scene.has_sheen());
    if !levels_fit || !tables_fit {
        return Err(RenderError::Environment);
    }
    let transparent = scene.spheres.iter().filter(|s| s.transparent).count();
    if transparent > MAX_TRANSPARENT {
        return Err(RenderError::TooManyTransparent(transparent));
    }
    for (i, s) in scene.spheres.iter().enumerate() {
        if !(s.radius > 0.0 && s.radius.is_finite()) {
            return Err(RenderError::Radius { sphere: i });
        }
        for t in s.maps.slots().into_iter().flatten() {
            let ok = scene
                .textures
                .get(t)
                .is_some_and(|t| t.width > 0 && t.height > 0);
            if !ok {
                return Err(RenderError::Texture {
                    sphere: i,
                    texture: t,
                });
            }
        }
    }
    Ok(())
}
