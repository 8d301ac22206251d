#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod blend;
pub mod brdf;
pub mod catalogue;
pub mod choice;
pub mod color;
pub mod env;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod ibl;
pub mod inputs;
pub mod light;
pub mod lut;
pub mod material;
pub mod measure;
pub mod normal;
pub mod real;
pub mod render;
pub mod shade;
pub mod tonemap;
pub mod wgsl;

pub use real::{Alpha, Real, Roughness, Vector2, Vector3};
