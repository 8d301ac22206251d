//! A user's shader taken in for a check (features `gpu` or `eval`): its language (WGSL, or
//! GLSL through naga; SPIR-V, and HLSL compiled to it, as WGSL by [`spirv_to_wgsl`]), the probe that calls it with a catalogue term's arguments, the
//! reference it is measured against, and the errors that name what is wrong in the user's
//! terms. [`crate::gpu`] runs it on an adapter, [`crate::eval`] on the naga IR evaluator.

mod custom;
mod shader_error;
pub(crate) mod source;
mod spirv;

pub use custom::{Against, Custom, Reference, PROBE};
pub use shader_error::ShaderError;
pub use source::Language;
pub use spirv::{spirv_to_wgsl, USER};
