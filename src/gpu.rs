//! The GPU parity harness: runs WGSL functions on a wgpu adapter and measures them against
//! the `f64` reference (feature `gpu`).
//!
//! From a function's signature alone the harness generates a compute shader that calls the
//! function once per input row, read from storage buffers; a second wrapper passes the same
//! inputs as WGSL literals (so that the compiler's constant evaluation meets the run-time
//! path); a third runs the function in a fragment shader over a full-screen triangle into an
//! `Rgba32Float` target. Nothing per function is hand-written: catalogue entries and users'
//! own functions go through the same code.

use core::fmt;
use std::time::Instant;

use wgpu::util::DeviceExt;

use crate::catalogue::{Arg, Entry, Shape, Tolerance};
use crate::inputs::Batch;
use crate::measure::Stats;
use crate::wgsl;

mod blend;
mod render;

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
    /// The batch does not fit the signature, or the results could not be read back.
    Run(String),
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
            GpuError::Run(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// What the adapter says of itself.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct AdapterReport {
    /// The adapter's name (lavapipe: `llvmpipe (LLVM …)`).
    pub name: String,
    /// `Vulkan`, `Gl`, `Metal` or `Dx12`.
    pub backend: String,
    /// The driver and its version.
    pub driver: String,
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

/// The signature of a WGSL function under test.
#[derive(Clone, Debug, PartialEq)]
pub struct Signature {
    /// The function's name in the WGSL source.
    pub name: String,
    /// Its arguments, in order, with their domains (inputs are drawn from them).
    pub args: Vec<Arg>,
    /// Its result type.
    pub output: Shape,
}

impl Signature {
    /// The signature of a catalogue entry.
    pub fn of(entry: &Entry) -> Signature {
        Signature {
            name: entry.name.to_string(),
            args: entry.args.to_vec(),
            output: entry.output,
        }
    }

    fn real_slots(&self) -> usize {
        crate::catalogue::real_slots(&self.args)
    }

    fn uint_slots(&self) -> usize {
        crate::catalogue::uint_slots(&self.args)
    }

    /// The call `name(args…)` reading row `r` (reals) and `u` (integers) through `real(k)`
    /// and `uint(k)`, which render the k-th slot of the row.
    fn call(&self, real: impl Fn(usize) -> String, uint: impl Fn(usize) -> String) -> String {
        let (mut r, mut u) = (0, 0);
        let mut args = Vec::new();
        for a in &self.args {
            let mut next_real = || {
                r += 1;
                real(r - 1)
            };
            args.push(match a.shape {
                Shape::Scalar => next_real(),
                Shape::Vec2 => format!("vec2<f32>({}, {})", next_real(), next_real()),
                Shape::Vec3 => format!(
                    "vec3<f32>({}, {}, {})",
                    next_real(),
                    next_real(),
                    next_real()
                ),
                Shape::Uint => {
                    u += 1;
                    uint(u - 1)
                }
            });
        }
        format!("{}({})", self.name, args.join(", "))
    }

    /// The result's components as WGSL expressions of `result`.
    fn components(&self) -> Vec<&'static str> {
        match self.output {
            Shape::Scalar => vec!["result"],
            Shape::Uint => vec!["f32(result)"],
            Shape::Vec2 => vec!["result.x", "result.y"],
            Shape::Vec3 => vec!["result.x", "result.y", "result.z"],
        }
    }
}

/// What the compute and fragment wrappers share: the library, the parameters and input
/// bindings, and (as `body`) the row's indices and the call into `result`.
fn wrapper_parts(library: &str, sig: &Signature, kind: &str) -> (String, String) {
    let (rs, us, os) = (sig.real_slots(), sig.uint_slots(), sig.output.len());
    let mut head = format!(
        "{library}\n// ---- refshade harness: {kind} wrapper for {} ----\n",
        sig.name
    );
    head.push_str("struct RefshadeParams { count: u32, width: u32, pad0: u32, pad1: u32 }\n");
    head.push_str("@group(0) @binding(0) var<uniform> refshade_params: RefshadeParams;\n");
    if rs > 0 {
        head.push_str("@group(0) @binding(1) var<storage, read> refshade_reals: array<f32>;\n");
    }
    if us > 0 {
        head.push_str("@group(0) @binding(2) var<storage, read> refshade_uints: array<u32>;\n");
    }
    let call = sig.call(
        |k| format!("refshade_reals[r + {k}u]"),
        |k| format!("refshade_uints[u + {k}u]"),
    );
    let body = format!("    let r = i * {rs}u;\n    let u = i * {us}u;\n    let o = i * {os}u;\n    let result = {call};\n");
    (head, body)
}

/// The compute wrapper: one invocation per row, inputs from storage buffers.
pub fn compute_wrapper(library: &str, sig: &Signature) -> String {
    let (mut s, body) = wrapper_parts(library, sig, "compute");
    s.push_str("@group(0) @binding(3) var<storage, read_write> refshade_out: array<f32>;\n");
    s.push_str("@compute @workgroup_size(64)\nfn refshade_main(@builtin(global_invocation_id) gid: vec3<u32>) {\n");
    s.push_str("    let i = gid.x;\n    if i >= refshade_params.count { return; }\n");
    s.push_str(&body);
    for (k, c) in sig.components().iter().enumerate() {
        s.push_str(&format!("    refshade_out[o + {k}u] = {c};\n"));
    }
    s.push_str("}\n");
    s
}

/// The vertex stage of a full-screen triangle, `refshade_vs`.
pub const FULL_SCREEN_VERTEX: &str = "@vertex
fn refshade_vs(@builtin(vertex_index) v: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((v << 1u) & 2u), f32(v & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}
";

/// The fragment wrapper: a full-screen triangle whose fragment (x, y) evaluates row
/// y · width + x into an `Rgba32Float` target.
pub fn fragment_wrapper(library: &str, sig: &Signature) -> String {
    let (mut s, body) = wrapper_parts(library, sig, "fragment");
    s.push_str(FULL_SCREEN_VERTEX);
    s.push_str("@fragment\nfn refshade_fs(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {\n");
    s.push_str("    let i = u32(frag.y) * refshade_params.width + u32(frag.x);\n");
    s.push_str("    if i >= refshade_params.count { return vec4<f32>(0.0); }\n");
    s.push_str(&body);
    let mut c: Vec<String> = sig.components().iter().map(|c| c.to_string()).collect();
    c.resize(4, "0.0".to_string());
    s.push_str(&format!("    return vec4<f32>({});\n}}\n", c.join(", ")));
    s
}

/// A WGSL `f32` literal that parses back to exactly `x`; `None` for NaN and ±∞, which WGSL
/// cannot spell.
fn f32_literal(x: f32) -> Option<String> {
    x.is_finite().then(|| format!("{x:e}f"))
}

/// The literal wrapper: a single invocation that calls the function on each row with its
/// arguments spelled as WGSL literals. Returns the shader and the rows it kept (those with
/// finite reals).
pub fn literal_wrapper(library: &str, sig: &Signature, batch: &Batch) -> (String, Vec<usize>) {
    let os = sig.output.len();
    let mut s = format!(
        "{library}\n// ---- refshade harness: literal wrapper for {} ----\n",
        sig.name
    );
    s.push_str("@group(0) @binding(3) var<storage, read_write> refshade_out: array<f32>;\n");
    s.push_str("@compute @workgroup_size(1)\nfn refshade_main() {\n");
    let mut kept = Vec::new();
    for i in 0..batch.len() {
        let (reals, uints) = batch.row(i);
        let literals: Option<Vec<String>> = reals.iter().map(|x| f32_literal(*x as f32)).collect();
        let Some(literals) = literals else { continue };
        let call = sig.call(|k| literals[k].clone(), |k| format!("{}u", uints[k]));
        let o = kept.len() * os;
        s.push_str(&format!("    {{\n        let result = {call};\n"));
        for (k, c) in sig.components().iter().enumerate() {
            s.push_str(&format!("        refshade_out[{}u] = {c};\n", o + k));
        }
        s.push_str("    }\n");
        kept.push(i);
    }
    s.push_str("}\n");
    (s, kept)
}

/// Largest error between two sets of results, in the terms of [`crate::measure`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorReport {
    /// Largest absolute error.
    pub max_abs: f64,
    /// Largest relative error over components with a nonzero reference.
    pub max_rel: f64,
    /// Largest error in ULPs of `f32`, over components the absolute bound does not admit.
    pub max_ulp: f64,
    /// Share of results bit-identical to the CPU `f32` evaluation, when there is one.
    pub bit_identical: Option<f64>,
    /// The input row (reals, then integers) of the largest error.
    pub worst_input: Vec<f64>,
    /// Rows outside the tolerance.
    pub failures: usize,
    /// Rows compared.
    pub count: usize,
}

impl ErrorReport {
    /// Compares `values` (flattened, `components` per row, one row per entry of `rows`)
    /// with `reference` (flattened over all of `batch`), through [`Stats`].
    fn measure(
        batch: &Batch,
        rows: &[usize],
        components: usize,
        values: &[f32],
        reference: &[f64],
        cpu_f32: Option<&[f32]>,
        tolerance: &Tolerance,
    ) -> ErrorReport {
        let mut stats = Stats::default();
        let mut identical = 0usize;
        let mut widened = vec![0.0; components];
        for (k, &row) in rows.iter().enumerate() {
            let got = &values[k * components..(k + 1) * components];
            for (w, v) in widened.iter_mut().zip(got) {
                *w = *v as f64;
            }
            stats.add(
                row,
                &widened,
                &reference[row * components..(row + 1) * components],
                tolerance,
            );
            if let Some(cpu) = cpu_f32 {
                let cpu = &cpu[row * components..(row + 1) * components];
                identical += cpu.iter().zip(got).all(|(a, b)| a.to_bits() == b.to_bits()) as usize;
            }
        }
        let worst_input = stats.worst_row.map_or_else(Vec::new, |row| {
            let (reals, uints) = batch.row(row);
            reals
                .iter()
                .copied()
                .chain(uints.iter().map(|u| *u as f64))
                .collect()
        });
        ErrorReport {
            max_abs: stats.max_abs,
            max_rel: stats.max_rel,
            max_ulp: stats.max_ulp_beyond_abs,
            bit_identical: (cpu_f32.is_some() && !rows.is_empty())
                .then(|| identical as f64 / rows.len() as f64),
            worst_input,
            failures: stats.failures,
            count: rows.len(),
        }
    }

    /// Whether every row was within the tolerance.
    pub fn pass(&self) -> bool {
        self.failures == 0
    }
}

/// How long the GPU took for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timing {
    /// Shader compilation and pipeline creation, seconds.
    pub build_s: f64,
    /// Upload, dispatch and read-back of every row, seconds.
    pub run_s: f64,
}

/// The harness's results for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FunctionReport {
    /// The function.
    pub name: String,
    /// Input rows measured.
    pub count: usize,
    /// The bound the GPU paths are held to (the CPU `f32` column is held to the catalogue's
    /// `tolerance`).
    pub tolerance: Tolerance,
    /// Every measured path within the bound, and every finite hostile input gave a finite
    /// result on the GPU.
    pub pass: bool,
    /// The compute path against the `f64` reference; `None` without an adapter.
    pub gpu: Option<ErrorReport>,
    /// Arguments as WGSL literals against the reference; `None` without an adapter.
    pub literal: Option<ErrorReport>,
    /// The fragment-stage path against the reference, where it was run.
    pub fragment: Option<ErrorReport>,
    /// The CPU `f32` evaluation against the reference; `None` for a user's function.
    pub cpu_f32: Option<ErrorReport>,
    /// Finite hostile inputs for which the GPU returned a non-finite result.
    pub hostile_nonfinite: usize,
    /// GPU time.
    pub timing: Timing,
}

/// A reference implementation: one row's flattened reals and integers in, the result's
/// components out.
pub type Reference = dyn Fn(&[f64], &[u32]) -> Vec<f64>;

/// A user's WGSL function and the Rust reference it is checked against.
pub struct Custom<'a> {
    /// WGSL source that defines the function (and whatever it calls).
    pub source: &'a str,
    /// The function's name, arguments (with domains) and result type.
    pub signature: Signature,
    /// The reference: flattened reals and integers of one row in, the result's components
    /// out (an `f64` implementation, for instance).
    pub reference: &'a Reference,
    /// The bound on the GPU's error against the reference.
    pub tolerance: Tolerance,
}

/// What to run: how many inputs, from which seed, on which stages.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Input rows per function (grid, edges and random; the hostile table comes on top).
    pub count: usize,
    /// Seed of the random inputs.
    pub seed: u64,
    /// Also run the fragment-stage path.
    pub fragment: bool,
    /// Sample counts (`samples` options) are capped at this during GPU runs, so that a
    /// million rows of `dfg` stay cheap; the code path is the same.
    pub max_samples: u32,
}

impl Default for Plan {
    fn default() -> Self {
        Plan {
            count: 1_000_000,
            seed: 0x5EED,
            fragment: false,
            max_samples: 16,
        }
    }
}

/// The inputs of a plan: a grid over a quarter of the rows, the edge cases, and seeded
/// random rows for the rest; then the hostile table (checked for finiteness only).
pub fn plan_inputs(args: &[Arg], plan: &Plan) -> (Batch, Batch) {
    let mut batch = crate::inputs::grid(args, plan.count / 4);
    batch.extend(&crate::inputs::edges(args));
    let rest = plan.count.saturating_sub(batch.len());
    batch.extend(&crate::inputs::random(args, plan.seed, rest));
    let mut hostile = crate::inputs::hostile(args, plan.seed ^ 0xBAD, 2000);
    for b in [&mut batch, &mut hostile] {
        cap_samples(args, b, plan.max_samples);
    }
    (batch, hostile)
}

fn cap_samples(args: &[Arg], batch: &mut Batch, max: u32) {
    let uint_domains: Vec<_> = args
        .iter()
        .filter(|a| a.shape == Shape::Uint)
        .map(|a| a.domain)
        .collect();
    if batch.uint_slots == 0 {
        return;
    }
    for (k, u) in batch.uints.iter_mut().enumerate() {
        if uint_domains[k % batch.uint_slots] == crate::catalogue::Domain::SampleCount {
            *u = (*u).clamp(1, max.max(1));
        }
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

    fn module(&self, function: &str, source: &str) -> Result<wgpu::ShaderModule, GpuError> {
        // naga first, for a message with line and column rather than a device error.
        let parsed = naga::front::wgsl::parse_str(source).map_err(|e| GpuError::Shader {
            function: function.into(),
            message: e.emit_to_string(source),
        })?;
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&parsed)
        .map_err(|e| GpuError::Shader {
            function: function.into(),
            message: e.emit_to_string(source),
        })?;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(function),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
        match pollster::block_on(scope.pop()) {
            Some(e) => Err(GpuError::Shader {
                function: function.into(),
                message: e.to_string(),
            }),
            None => Ok(module),
        }
    }

    fn compute_pipeline(
        &self,
        function: &str,
        source: &str,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        self.compute_pipeline_at(function, source, "refshade_main")
    }

    fn compute_pipeline_at(
        &self,
        function: &str,
        source: &str,
        entry_point: &str,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        let module = self.module(function, source)?;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipeline = self
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(function),
                layout: None,
                module: &module,
                entry_point: Some(entry_point),
                compilation_options: Default::default(),
                cache: None,
            });
        match pollster::block_on(scope.pop()) {
            Some(e) => Err(GpuError::Shader {
                function: function.into(),
                message: e.to_string(),
            }),
            None => Ok(pipeline),
        }
    }

    fn storage(&self, label: &str, bytes: &[u8]) -> wgpu::Buffer {
        // A binding may not be empty; pad to one word.
        let padded: Vec<u8> = if bytes.is_empty() {
            vec![0; 4]
        } else {
            bytes.to_vec()
        };
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: &padded,
                usage: wgpu::BufferUsages::STORAGE,
            })
    }

    /// Storage buffers with rows `first..first + rows` of the batch: its reals as `f32` and
    /// its integers, each `None` where the signature has none.
    fn upload_rows(
        &self,
        batch: &Batch,
        first: usize,
        rows: usize,
    ) -> (Option<wgpu::Buffer>, Option<wgpu::Buffer>) {
        let (rs, us) = (batch.real_slots, batch.uint_slots);
        let reals: Vec<f32> = batch.reals[first * rs..(first + rows) * rs]
            .iter()
            .map(|x| *x as f32)
            .collect();
        let reals = (rs > 0).then(|| self.storage("refshade reals", bytemuck::cast_slice(&reals)));
        let uints = (us > 0).then(|| {
            self.storage(
                "refshade uints",
                bytemuck::cast_slice(&batch.uints[first * us..(first + rows) * us]),
            )
        });
        (reals, uints)
    }

    fn params(&self, count: u32, width: u32) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("refshade params"),
                contents: bytemuck::cast_slice(&[count, width, 0u32, 0u32]),
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    fn read_back(
        &self,
        encoder: wgpu::CommandEncoder,
        staging: &wgpu::Buffer,
    ) -> Result<Vec<f32>, GpuError> {
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| GpuError::Run(format!("waiting for the GPU: {e}")))?;
        rx.recv()
            .map_err(|e| GpuError::Run(format!("read-back: {e}")))?
            .map_err(|e| GpuError::Run(format!("read-back: {e}")))?;
        let data = staging
            .get_mapped_range(..)
            .map_err(|e| GpuError::Run(format!("read-back: {e}")))?;
        let values = bytemuck::cast_slice::<u8, f32>(&data).to_vec();
        drop(data);
        staging.unmap();
        Ok(values)
    }

    fn bind_entries<'a>(
        params: &'a wgpu::Buffer,
        reals: Option<&'a wgpu::Buffer>,
        uints: Option<&'a wgpu::Buffer>,
        out: Option<&'a wgpu::Buffer>,
    ) -> Vec<wgpu::BindGroupEntry<'a>> {
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: params.as_entire_binding(),
        }];
        for (binding, buffer) in [(1, reals), (2, uints), (3, out)] {
            if let Some(b) = buffer {
                entries.push(wgpu::BindGroupEntry {
                    binding,
                    resource: b.as_entire_binding(),
                });
            }
        }
        entries
    }

    /// Runs the compute wrapper of `sig` (over `library`) on every row of `batch`, returning
    /// the results flattened, `sig.output.len()` per row.
    pub fn run_compute(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<(Vec<f32>, Timing), GpuError> {
        self.check_batch(sig, batch)?;
        let start = Instant::now();
        let pipeline = self.compute_pipeline(&sig.name, &compute_wrapper(library, sig))?;
        let build_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let os = sig.output.len();
        let mut out = Vec::with_capacity(batch.len() * os);
        for first in (0..batch.len()).step_by(CHUNK_ROWS) {
            let rows = CHUNK_ROWS.min(batch.len() - first);
            let (reals, uints) = self.upload_rows(batch, first, rows);
            let size = (rows * os * 4) as u64;
            let (output, staging) = self.output_buffers(size);
            let params = self.params(rows as u32, 0);
            let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &pipeline.get_bind_group_layout(0),
                entries: &Self::bind_entries(
                    &params,
                    reals.as_ref(),
                    uints.as_ref(),
                    Some(&output),
                ),
            });
            let mut encoder = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups(rows.div_ceil(64) as u32, 1, 1);
            }
            encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
            out.extend(self.read_back(encoder, &staging)?);
        }
        Ok((
            out,
            Timing {
                build_s,
                run_s: start.elapsed().as_secs_f64(),
            },
        ))
    }

    /// A storage buffer of `size` bytes for results, and its read-back twin.
    fn output_buffers(&self, size: u64) -> (wgpu::Buffer, wgpu::Buffer) {
        let output = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("refshade out"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        (output, self.staging(size))
    }

    fn staging(&self, size: u64) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("refshade staging"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn check_batch(&self, sig: &Signature, batch: &Batch) -> Result<(), GpuError> {
        if batch.real_slots != sig.real_slots() || batch.uint_slots != sig.uint_slots() {
            return Err(GpuError::Run(format!(
                "the batch does not fit the signature of {}",
                sig.name
            )));
        }
        Ok(())
    }

    /// Runs the literal wrapper on the finite rows of `batch` (at most 64 of them, to keep the
    /// shader small); returns the rows kept and their results.
    pub fn run_literal(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<(Vec<usize>, Vec<f32>), GpuError> {
        self.check_batch(sig, batch)?;
        let mut small = Batch {
            real_slots: batch.real_slots,
            uint_slots: batch.uint_slots,
            ..Batch::default()
        };
        let step = (batch.len() / LITERAL_ROWS).max(1);
        let picked: Vec<usize> = (0..batch.len()).step_by(step).take(LITERAL_ROWS).collect();
        for &i in &picked {
            let (r, u) = batch.row(i);
            small.reals.extend_from_slice(r);
            small.uints.extend_from_slice(u);
        }
        let (source, kept) = literal_wrapper(library, sig, &small);
        if kept.is_empty() {
            return Ok((Vec::new(), Vec::new()));
        }
        let pipeline = self.compute_pipeline(&sig.name, &source)?;
        let size = (kept.len() * sig.output.len() * 4) as u64;
        let (output, staging) = self.output_buffers(size);
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 3,
                resource: output.as_entire_binding(),
            }],
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
        let values = self.read_back(encoder, &staging)?;
        Ok((kept.iter().map(|k| picked[*k]).collect(), values))
    }

    /// Runs the fragment wrapper of `sig` on every row of `batch` through a render pipeline
    /// into an `Rgba32Float` target, returning the results flattened as
    /// [`Gpu::run_compute`] does.
    pub fn run_fragment(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<Vec<f32>, GpuError> {
        self.check_batch(sig, batch)?;
        let module = self.module(&sig.name, &fragment_wrapper(library, sig))?;
        let format = wgpu::TextureFormat::Rgba32Float;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipeline = self.full_screen_pipeline(&sig.name, &module, format, None);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Shader {
                function: sig.name.clone(),
                message: e.to_string(),
            });
        }
        let os = sig.output.len();
        let mut out = Vec::with_capacity(batch.len() * os);
        for first in (0..batch.len()).step_by(CHUNK_ROWS) {
            let rows = CHUNK_ROWS.min(batch.len() - first);
            let height = (rows as u32).div_ceil(FRAGMENT_WIDTH);
            let (reals, uints) = self.upload_rows(batch, first, rows);
            let params = self.params(rows as u32, FRAGMENT_WIDTH);
            let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &pipeline.get_bind_group_layout(0),
                entries: &Self::bind_entries(&params, reals.as_ref(), uints.as_ref(), None),
            });
            let texels =
                self.draw_and_read(format, FRAGMENT_WIDTH, height, 16, &[(&pipeline, &bind)])?;
            for i in 0..rows {
                out.extend_from_slice(&texels[i * 4..i * 4 + os]);
            }
        }
        Ok(out)
    }

    /// A pipeline that draws `module`'s full-screen triangle (`refshade_vs`) with its
    /// `refshade_fs` into one target of `format`, blended by `blend`.
    fn full_screen_pipeline(
        &self,
        label: &str,
        module: &wgpu::ShaderModule,
        format: wgpu::TextureFormat,
        blend: Option<wgpu::BlendState>,
    ) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: None,
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("refshade_vs"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("refshade_fs"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    }

    /// Runs your fragment shader over a `width` × `height` `Rgba32Float` target and returns
    /// its pixels, row-major from the top: `source` (your WGSL, with any library modules it
    /// calls prepended) must define `refshade_fs(@builtin(position) frag: vec4<f32>) ->
    /// @location(0) vec4<f32>` and no bindings; the full-screen vertex stage `refshade_vs`
    /// ([`FULL_SCREEN_VERTEX`]) is added. For what only a fragment stage can do, such as
    /// `dpdx`/`dpdy` (`fragment_perturb_normal`). Width and height are at most 4096.
    pub fn run_fragment_shader(
        &self,
        source: &str,
        width: u32,
        height: u32,
    ) -> Result<Vec<[f32; 4]>, GpuError> {
        if !(1..=4096).contains(&width) || !(1..=4096).contains(&height) {
            return Err(GpuError::Run(format!(
                "fragment target must be 1 to 4096 texels on a side, got {width} x {height}"
            )));
        }
        let module = self.module(
            "fragment shader",
            &format!("{source}\n{FULL_SCREEN_VERTEX}"),
        )?;
        let format = wgpu::TextureFormat::Rgba32Float;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipeline = self.full_screen_pipeline("fragment shader", &module, format, None);
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[],
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Shader {
                function: "refshade_fs".into(),
                message: e.to_string(),
            });
        }
        let texels = self.draw_and_read(format, width, height, 16, &[(&pipeline, &bind)])?;
        Ok(texels
            .chunks_exact(4)
            .map(|t| [t[0], t[1], t[2], t[3]])
            .collect())
    }

    /// Draws a full-screen triangle per (pipeline, bind group), in order and in one pass, into
    /// a fresh `width` × `height` target of `format` cleared to black (so a later draw blends
    /// over an earlier one), and reads the target back as 32-bit words, rows packed.
    fn draw_and_read(
        &self,
        format: wgpu::TextureFormat,
        width: u32,
        height: u32,
        bytes_per_texel: u32,
        draws: &[(&wgpu::RenderPipeline, &wgpu::BindGroup)],
    ) -> Result<Vec<f32>, GpuError> {
        let extent = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let target = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("refshade target"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = target.create_view(&Default::default());
        // A copy's rows are padded to a multiple of 256 bytes.
        let bytes_per_row = (width * bytes_per_texel).div_ceil(256) * 256;
        let staging = self.staging(u64::from(bytes_per_row) * u64::from(height));
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            for (pipeline, bind) in draws {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, *bind, &[]);
                pass.draw(0..3, 0..1);
            }
        }
        encoder.copy_texture_to_buffer(
            target.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            extent,
        );
        let words = self.read_back(encoder, &staging)?;
        let (row_words, pitch) = (
            (width * bytes_per_texel / 4) as usize,
            (bytes_per_row / 4) as usize,
        );
        Ok(words
            .chunks_exact(pitch)
            .flat_map(|row| &row[..row_words])
            .copied()
            .collect())
    }

    /// Runs one catalogue entry through every path of `plan` and measures it.
    pub fn check_entry(&self, entry: &Entry, plan: &Plan) -> Result<FunctionReport, GpuError> {
        let (batch, hostile) = plan_inputs(entry.args, plan);
        let library = wgsl::compose(&[entry.module]);
        let sig = Signature::of(entry);
        let (reference, cpu) = cpu_results(entry, &batch);
        let mut report = cpu_report(entry, &batch, &reference, &cpu);
        report.tolerance = entry.gpu_bound();
        self.measure_paths(
            &library,
            &sig,
            &batch,
            &hostile,
            &reference,
            Some(&cpu),
            plan,
            &mut report,
        )?;
        Ok(report)
    }

    /// Checks a user's WGSL function against their Rust reference, the same way.
    pub fn check_custom(
        &self,
        custom: &Custom<'_>,
        plan: &Plan,
    ) -> Result<FunctionReport, GpuError> {
        let sig = &custom.signature;
        let (batch, hostile) = plan_inputs(&sig.args, plan);
        let os = sig.output.len();
        let mut reference = Vec::with_capacity(batch.len() * os);
        for i in 0..batch.len() {
            let (r, u) = batch.row(i);
            let mut v = (custom.reference)(r, u);
            v.resize(os, f64::NAN);
            reference.extend(v);
        }
        let mut report = FunctionReport {
            name: sig.name.clone(),
            count: batch.len(),
            tolerance: custom.tolerance,
            pass: true,
            ..FunctionReport::default()
        };
        self.measure_paths(
            custom.source,
            sig,
            &batch,
            &hostile,
            &reference,
            None,
            plan,
            &mut report,
        )?;
        Ok(report)
    }

    #[allow(clippy::too_many_arguments)]
    fn measure_paths(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
        hostile: &Batch,
        reference: &[f64],
        cpu: Option<&[f32]>,
        plan: &Plan,
        report: &mut FunctionReport,
    ) -> Result<(), GpuError> {
        let os = sig.output.len();
        let all: Vec<usize> = (0..batch.len()).collect();
        // GPUs flush subnormals to zero: a subnormal reference admits an error of the
        // smallest normal f32.
        let tolerance = Tolerance::new(
            report.tolerance.ulp,
            report.tolerance.abs.max(f32::MIN_POSITIVE as f64),
        );
        let (values, timing) = self.run_compute(library, sig, batch)?;
        let gpu = ErrorReport::measure(batch, &all, os, &values, reference, cpu, &tolerance);
        let (rows, literal_values) = self.run_literal(library, sig, batch)?;
        let literal = ErrorReport::measure(
            batch,
            &rows,
            os,
            &literal_values,
            reference,
            None,
            &tolerance,
        );
        let fragment = if plan.fragment {
            let values = self.run_fragment(library, sig, batch)?;
            Some(ErrorReport::measure(
                batch, &all, os, &values, reference, None, &tolerance,
            ))
        } else {
            None
        };
        let (hostile_values, _) = self.run_compute(library, sig, hostile)?;
        report.hostile_nonfinite = (0..hostile.len())
            .filter(|&i| {
                let (r, _) = hostile.row(i);
                r.iter().all(|x| (*x as f32).is_finite())
                    && hostile_values[i * os..(i + 1) * os]
                        .iter()
                        .any(|v| !v.is_finite())
            })
            .count();
        report.pass &= gpu.pass()
            && literal.pass()
            && fragment.as_ref().is_none_or(|f| f.pass())
            && report.hostile_nonfinite == 0;
        report.gpu = Some(gpu);
        report.literal = Some(literal);
        report.fragment = fragment;
        report.timing = timing;
        Ok(())
    }
}

/// The `f64` reference (flattened) and the CPU `f32` results of `entry` on every row,
/// computed on every available core.
pub fn cpu_results(entry: &Entry, batch: &Batch) -> (Vec<f64>, Vec<f32>) {
    let os = entry.output.len();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per_thread = batch.len().div_ceil(threads).max(1);
    let parts: Vec<(Vec<f64>, Vec<f32>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..batch.len())
            .step_by(per_thread)
            .map(|first| {
                scope.spawn(move || {
                    let rows = first..batch.len().min(first + per_thread);
                    let mut reference = Vec::with_capacity(rows.len() * os);
                    let mut cpu = Vec::with_capacity(rows.len() * os);
                    let mut reals32 = Vec::new();
                    for i in rows {
                        let (r, u) = batch.row(i);
                        reals32.clear();
                        reals32.extend(r.iter().map(|x| *x as f32));
                        let want = entry.eval_slices::<f64>(r, u).expect("rows fit the entry");
                        let got = entry
                            .eval_slices::<f32>(&reals32, u)
                            .expect("rows fit the entry");
                        reference.extend_from_slice(&want[..os]);
                        cpu.extend_from_slice(&got[..os]);
                    }
                    (reference, cpu)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a reference thread panicked"))
            .collect()
    });
    let (mut reference, mut cpu) = (
        Vec::with_capacity(batch.len() * os),
        Vec::with_capacity(batch.len() * os),
    );
    for (r, c) in parts {
        reference.extend(r);
        cpu.extend(c);
    }
    (reference, cpu)
}

/// A report with the CPU column alone (what `refshade check` shows without an adapter).
pub fn cpu_report(entry: &Entry, batch: &Batch, reference: &[f64], cpu: &[f32]) -> FunctionReport {
    let all: Vec<usize> = (0..batch.len()).collect();
    let cpu_f32 = ErrorReport::measure(
        batch,
        &all,
        entry.output.len(),
        cpu,
        reference,
        None,
        &entry.tolerance,
    );
    FunctionReport {
        name: entry.name.to_string(),
        count: batch.len(),
        tolerance: entry.tolerance,
        pass: cpu_f32.pass(),
        cpu_f32: Some(cpu_f32),
        ..FunctionReport::default()
    }
}

/// Whether the tests must find an adapter: `REFSHADE_REQUIRE_GPU=1`.
pub fn gpu_required_by_env() -> bool {
    std::env::var("REFSHADE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}
