//! A small renderer of analytic scenes, to prove the shading model on whole images: each pixel
//! is intersected with spheres, textured, shaded by [`shade_fragment`](crate::shade::shade_fragment) and blended, on the CPU
//! here and on a GPU by `shaders/render.wgsl` (its twin, run by `refshade::gpu`).
//!
//! Geometry is intersected per pixel on both sides, so that a comparison measures shading, not
//! rasterisation. Texture and environment reads are bilinear, written out the same way on both
//! sides (a + (b − a) t, which returns a constant map's value exactly). The environment is
//! prefiltered once ([`prepare_environment`]) into equirectangular levels, its irradiance
//! projected to nine SH coefficients, and the DFG LUT baked; CPU and GPU read the same texels.
//! Transparent objects are drawn after the opaque ones, back to front ([`draw_order`](crate::blend::draw_order)), each
//! blended over what lies behind it with [`blend_over`](crate::blend::blend_over) when it passes the depth test of the
//! opaque objects, as a rasteriser with depth writes off would.
//!
//! The scene description is in `scene`, the environment's preparation in `environment`, the
//! per-pixel trace and shading in `trace`, the comparison of two renders in `compare`, and the
//! built-in scenes, as data, in `scenes`.

use std::fmt;

use crate::env::EnvError;
use crate::lut::LutError;

mod compare;
mod environment;
mod scene;
mod scenes;
mod trace;

pub use compare::{compare, difference_image, Comparison, Image, PSNR_IDENTICAL};
pub use environment::{prepare_environment, settings_for, Environment, EnvironmentSettings, Level};
pub use scene::{
    scene_draw_order, validate, Camera, Maps, Scene, Sphere, Texture, View, MAP_NAMES, MAP_SLOTS,
    NEUTRAL_TEXELS,
};
pub use scenes::{builtin_scene, GRID_METALLIC, GRID_ROUGHNESS};
pub use trace::render_cpu;

/// The built-in scenes, by `--scene` name.
pub const SCENES: &[&str] = &["grid", "textured", "furnace", "extensions"];

pub use crate::limits::RENDER_MAX_SIZE as MAX_SIZE;

pub use crate::limits::MAX_TRANSPARENT;

pub use crate::limits::RENDER_MAX_ENV_SIZE as MAX_ENV_SIZE;

/// Why a render could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RenderError {
    /// The environment could not be read or prefiltered.
    Env(EnvError),
    /// The DFG LUT could not be baked.
    Lut(LutError),
    /// The image's width or height is 0 or past [`MAX_SIZE`].
    ImageSize {
        /// The width asked for.
        width: usize,
        /// The height asked for.
        height: usize,
    },
    /// The environment's cube face is not a power of two in `[1, MAX_ENV_SIZE]`.
    EnvironmentSize(usize),
    /// The camera has a non-finite position, eye = target, up along the view, or a field of
    /// view outside (0°, 180°).
    Camera,
    /// A prepared environment whose levels or tables do not fit its texels, or without the
    /// sheen table that a sphere with sheen reads.
    Environment,
    /// More transparent spheres than [`MAX_TRANSPARENT`].
    TooManyTransparent(usize),
    /// A sphere whose radius is not finite and positive.
    Radius {
        /// The sphere's index.
        sphere: usize,
    },
    /// A sphere whose map names a texture that is missing or empty.
    Texture {
        /// The sphere's index.
        sphere: usize,
        /// The texture's index.
        texture: usize,
    },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Env(e) => write!(f, "{e}"),
            RenderError::Lut(e) => write!(f, "{e}"),
            RenderError::ImageSize { width, height } => write!(
                f,
                "image size must be in [1, {MAX_SIZE}], got {width} x {height}"
            ),
            RenderError::EnvironmentSize(size) => write!(
                f,
                "environment size must be a power of two in [1, {MAX_ENV_SIZE}], got {size}"
            ),
            RenderError::Camera => f.write_str(
                "the camera needs finite eye, target and up, eye != target, up not along the \
                 view, and a field of view in (0, 180) degrees",
            ),
            RenderError::Environment => {
                f.write_str("the environment's levels or tables do not fit its texels, or it lacks the sheen table a sphere needs")
            }
            RenderError::TooManyTransparent(n) => {
                write!(f, "at most {MAX_TRANSPARENT} transparent spheres, got {n}")
            }
            RenderError::Radius { sphere } => {
                write!(f, "sphere {sphere}: radius must be finite and > 0")
            }
            RenderError::Texture { sphere, texture } => write!(
                f,
                "sphere {sphere}: map texture {texture} is missing or empty"
            ),
        }
    }
}

impl std::error::Error for RenderError {}
