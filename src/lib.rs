#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod anisotropy;
pub mod blend;
pub mod brdf;
pub mod catalogue;
pub mod choice;
pub mod clearcoat;
pub mod color;
pub mod env;
#[cfg(feature = "eval")]
pub mod eval;
pub mod fresnel;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod ibl;
pub mod inputs;
#[cfg(any(feature = "gpu", feature = "eval"))]
pub mod intake;
pub mod iridescence;
pub mod light;
pub mod limits;
pub mod lut;
pub mod material;
pub mod measure;
pub mod normal;
pub mod packages;
pub mod quadrature;
pub mod real;
pub mod render;
pub mod report;
pub mod shade;
pub mod sheen;
#[cfg(feature = "testing")]
pub mod testing;
pub mod tonemap;
pub mod transmission;
pub mod wgsl;
pub mod wrapper;

pub use real::{Alpha, Real, Roughness, Vector2, Vector3};

/// The longer pages of `docs/`, here so that docs.rs shows them and their examples are tested.
pub mod guide {
    #[doc = include_str!("../docs/SPEC.md")]
    pub mod spec {}
    #[doc = include_str!("../docs/conventions.md")]
    pub mod conventions {}
    #[doc = include_str!("../docs/parity.md")]
    pub mod parity {}
    #[doc = include_str!("../docs/ibl.md")]
    pub mod ibl {}
    #[doc = include_str!("../docs/pipeline.md")]
    pub mod pipeline {}
    #[doc = include_str!("../docs/cli.md")]
    pub mod cli {}
}
