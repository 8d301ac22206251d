//! The GPU the commands use: refshade's wgpu harness with the `gpu` feature, and without it a
//! stand-in that finds no adapter, so that `check` reports the CPU columns and `render` draws
//! on the CPU in a build without wgpu.

#[cfg(feature = "gpu")]
pub use refshade::gpu::{parse_backend, Backends, Gpu};

#[cfg(not(feature = "gpu"))]
pub use nogpu::{parse_backend, Backends, Gpu};

/// The backends of a `--backend` word, if one was given.
pub fn backends(word: Option<&str>) -> Result<Option<Backends>, crate::CliError> {
    word.map(|b| {
        parse_backend(b).ok_or_else(|| {
            crate::CliError::Usage(format!(
                "unknown backend '{b}'; expected one of vulkan, gl, metal, dx12"
            ))
        })
    })
    .transpose()
}

#[cfg(not(feature = "gpu"))]
mod nogpu {
    use refshade::catalogue::Entry;
    use refshade::inputs::Plan;
    use refshade::render::{Environment, Image, Scene};
    use refshade::report::{AdapterReport, FunctionReport};

    /// The backends a `--backend` name can select (none is built in).
    #[derive(Clone, Copy, Debug)]
    pub struct Backends;

    /// Why no adapter exists.
    #[derive(Debug)]
    pub struct NoGpu;

    impl core::fmt::Display for NoGpu {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("no GPU adapter: this refshade was built without its `gpu` feature")
        }
    }

    /// The names `--backend` accepts, as in the `gpu` build.
    pub fn parse_backend(name: &str) -> Option<Backends> {
        ["vulkan", "gl", "metal", "dx12"]
            .contains(&name)
            .then_some(Backends)
    }

    /// An adapter, of which this build has none: the type has no values.
    pub enum Gpu {}

    impl Gpu {
        pub fn new(_: Option<Backends>) -> Result<Gpu, NoGpu> {
            Err(NoGpu)
        }

        pub fn adapter(&self) -> &AdapterReport {
            match *self {}
        }

        pub fn check_entry(&self, _: &Entry, _: &Plan) -> Result<FunctionReport, NoGpu> {
            match *self {}
        }

        pub fn bake_lut(
            &self,
            _: refshade::ibl::DfgModel,
            _: usize,
            _: u32,
        ) -> Result<refshade::lut::DfgLut, NoGpu> {
            match *self {}
        }

        pub fn bake_sheen_lut(&self, _: usize, _: u32) -> Result<refshade::lut::SheenLut, NoGpu> {
            match *self {}
        }

        pub fn prefilter(
            &self,
            _: refshade::env::Cube,
            _: usize,
            _: &dyn Fn(usize),
        ) -> Result<Vec<refshade::env::Cube>, NoGpu> {
            match *self {}
        }

        pub fn render(
            &self,
            _: &Scene,
            _: &Environment,
            _: usize,
            _: usize,
        ) -> Result<(Image, f64), NoGpu> {
            match *self {}
        }
    }
}
