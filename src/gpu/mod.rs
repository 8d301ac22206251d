//! The GPU parity harness: runs WGSL functions on a wgpu adapter and measures them against
//! the `f64` reference (feature `gpu`).
//!
//! The wrappers it runs are generated as text by [`crate::wrapper`] from a function's
//! signature alone, and what it reports is [`crate::report`]'s: nothing per function is
//! hand-written, so catalogue entries and users' own functions go through the same code.
//! The device plumbing is in `device`, the three paths in `run`, the measurement of a function
//! in `check`.

use core::fmt;

pub use crate::inputs::{plan_inputs, HostilePolicy, Plan, Planned};
pub use crate::intake::{Against, Custom, Language, Reference, ShaderError, PROBE};
pub use crate::report::{
    cpu_report, AdapterReport, DefectRows, ErrorReport, FunctionReport, HostileReport, Timing,
    Verdict,
};
pub use crate::wrapper::{
    compute_wrapper, fragment_wrapper, literal_wrapper, Signature, FULL_SCREEN_VERTEX,
    HARNESS_PREFIX,
};
pub use bake::GpuBakeError;
/// naga's shader stages, for [`Language::Glsl`].
pub use naga::ShaderStage;
/// wgpu's set of backends, re-exported so that a caller can name one without depending on wgpu.
pub use wgpu::Backends;

mod bake;
mod blend;
mod check;
mod device;
mod layout;
mod render;
mod run;

/// Rows per dispatch: 2¹⁸ rows are 4096 workgroups of 64, within every adapter's limits.
pub const CHUNK_ROWS: usize = 1 << 18;

/// Rows the literal wrapper spells out; each is a call inlined into one shader.
const LITERAL_ROWS: usize = 64;

/// Width of the fragment-stage target; rows fill it line by line.
const FRAGMENT_WIDTH: u32 = 1024;

/// Why the harness could not run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GpuError {
    /// No adapter of the requested backends exists.
    NoAdapter {
        /// The backends that were asked for.
        backends: String,
    },
    /// The adapter refused a device.
    Device(String),
    /// A generated or user shader did not compile or validate.
    Shader {
        /// The function under test.
        function: String,
        /// The compiler's message.
        message: String,
    },
    /// A batch whose slots per row are not those of the function's signature.
    BatchMismatch {
        /// The function.
        function: String,
    },
    /// A fragment target outside 1 to 4096 texels on a side.
    TargetSize {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
    },
    /// Blend inputs of different lengths, none, or more than [`CHUNK_ROWS`].
    BlendLengths {
        /// Source texels.
        src: usize,
        /// Destination texels.
        dst: usize,
    },
    /// The scene, its environment or the size cannot be rendered.
    Render(crate::render::RenderError),
    /// wgpu refused a pass (`what`: blend or render) after its pipeline was built.
    Pass {
        /// The pass.
        what: &'static str,
        /// wgpu's message.
        message: String,
    },
    /// The results could not be read back from the device.
    ReadBack(String),
    /// A reference returned another number of components than the function's result has.
    ReferenceLength {
        /// The function under test.
        function: String,
        /// Components of its result.
        expected: usize,
        /// Components the reference returned.
        got: usize,
    },
    /// A thread panicked while it held the cached render pipeline.
    Poisoned,
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter { backends } => write!(
                f,
                "no GPU adapter found (backends: {backends}); on Debian or Ubuntu without a GPU, \
                 `apt-get install mesa-vulkan-drivers` provides Mesa's lavapipe"
            ),
            GpuError::Device(m) => write!(f, "the adapter refused a device: {m}"),
            GpuError::Shader { function, message } => {
                write!(f, "the shader for {function} failed: {message}")
            }
            GpuError::BatchMismatch { function } => {
                write!(f, "the batch does not fit the signature of {function}")
            }
            GpuError::TargetSize { width, height } => write!(
                f,
                "fragment target must be 1 to 4096 texels on a side, got {width} x {height}"
            ),
            GpuError::BlendLengths { src, dst } => write!(
                f,
                "blend: src and dst must have the same length in [1, {CHUNK_ROWS}], got {src} and {dst}"
            ),
            GpuError::Render(e) => write!(f, "{e}"),
            GpuError::Pass { what, message } => write!(f, "{what}: {message}"),
            GpuError::ReadBack(m) => write!(f, "read-back: {m}"),
            GpuError::ReferenceLength {
                function,
                expected,
                got,
            } => write!(
                f,
                "the reference of {function} returned {got} value(s) for a row; its result has \
                 {expected} component(s)"
            ),
            GpuError::Poisoned => f.write_str("the cached render pipeline's lock is poisoned"),
        }
    }
}

impl std::error::Error for GpuError {}

impl GpuError {
    /// A shader of `function` that wgpu refused.
    fn shader(function: &str, error: wgpu::Error) -> GpuError {
        GpuError::Shader {
            function: function.into(),
            message: error.to_string(),
        }
    }
}

/// The backend of a `--backend` name: `vulkan`, `gl`, `metal` or `dx12`.
pub fn parse_backend(name: &str) -> Option<wgpu::Backends> {
    match name {
        "vulkan" => Some(wgpu::Backends::VULKAN),
        "gl" => Some(wgpu::Backends::GL),
        "metal" => Some(wgpu::Backends::METAL),
        "dx12" => Some(wgpu::Backends::DX12),
        _ => None,
    }
}

/// A wgpu device on one adapter.
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    report: AdapterReport,
    /// The renderer's pipeline and its source, built on first use (lavapipe takes seconds to
    /// compile it).
    render_pipeline: std::sync::Mutex<Option<(String, wgpu::ComputePipeline)>>,
}

impl Gpu {
    /// The first adapter of `backends` (all of them when `None`), preferring a hardware one.
    pub fn new(backends: Option<wgpu::Backends>) -> Result<Gpu, GpuError> {
        let backends = backends.unwrap_or(wgpu::Backends::all());
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|_| GpuError::NoAdapter {
            backends: format!("{backends:?}"),
        })?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("refshade harness"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        let report = AdapterReport {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            driver: format!("{} {}", info.driver, info.driver_info)
                .trim()
                .to_string(),
        };
        Ok(Gpu {
            device,
            queue,
            report,
            render_pipeline: std::sync::Mutex::new(None),
        })
    }

    /// The adapter this device runs on.
    pub fn adapter(&self) -> &AdapterReport {
        &self.report
    }
}

/// Whether the tests must find an adapter: `REFSHADE_REQUIRE_GPU=1`.
pub fn gpu_required_by_env() -> bool {
    std::env::var("REFSHADE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}
