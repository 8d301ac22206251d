//! The bakers on a GPU, by the library's own WGSL, as an engine bakes at load time: the DFG
//! LUT by the `dfg` twin (Monte Carlo with visible-normal samples) over every texel through
//! the harness's compute path, the sheen albedo table by the `sheen_albedo` twin (Monte Carlo
//! over light directions) the same way, and the prefilter by `shaders/prefilter.wgsl`, the twin of the
//! CPU's convolution. The CPU bakes are their references (tests bound the differences).

use wgpu::util::DeviceExt;

use super::{Gpu, GpuError};
use crate::catalogue;
use crate::env::convolve::{output_points, Pyramid};
use crate::env::prefilter::level_alpha;
use crate::env::{check_prefilter, weighted_mean, Cube, EnvError, PrefilterMethod};
use crate::ibl::{DfgModel, MAX_SAMPLES};
use crate::inputs::Batch;
use crate::lut::{DfgLut, LutError, LutMethod, SheenLut, LUT_MAX_SIZE};
use crate::wgsl;
use crate::wrapper::Signature;

/// Why a GPU bake failed: a request the baker refuses, or the GPU's own failure.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuBakeError {
    /// The LUT's size or sample count is out of range.
    Lut(LutError),
    /// The prefilter's request is out of range (its level count or the cube's size).
    Env(EnvError),
    /// The environment's mips need a larger storage buffer than the adapter binds.
    TooLarge {
        /// The bytes one binding would need.
        bytes: u64,
        /// The adapter's largest storage binding.
        limit: u64,
    },
    /// The GPU refused the work.
    Gpu(GpuError),
}

impl core::fmt::Display for GpuBakeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            GpuBakeError::Lut(e) => e.fmt(f),
            GpuBakeError::Env(e) => e.fmt(f),
            GpuBakeError::TooLarge { bytes, limit } => write!(
                f,
                "the environment's mips need a {bytes}-byte storage buffer; this adapter binds at most {limit}: use a smaller cube or the CPU"
            ),
            GpuBakeError::Gpu(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for GpuBakeError {}

impl Gpu {
    /// Bakes a `size`² DFG LUT of `model` with `samples` visible-normal samples per texel by
    /// the WGSL `dfg` on this adapter (docs/SPEC.md's layout, as [`DfgLut::bake`]).
    pub fn bake_lut(
        &self,
        model: DfgModel,
        size: usize,
        samples: u32,
    ) -> Result<DfgLut, GpuBakeError> {
        let out = self.bake_table("dfg", size, samples, &[model.code(), samples])?;
        Ok(DfgLut {
            size,
            model,
            method: LutMethod::MonteCarlo { samples },
            texels: out
                .chunks_exact(2)
                .map(|t| [t[0] as f64, t[1] as f64])
                .collect(),
            estimated_error: Vec::new(),
        })
    }

    /// Bakes a `size`² sheen albedo table with `samples` light directions per texel by the
    /// WGSL `sheen_albedo` on this adapter (the layout of [`SheenLut::bake`], whose
    /// quadrature is the reference; no error estimate).
    pub fn bake_sheen_lut(&self, size: usize, samples: u32) -> Result<SheenLut, GpuBakeError> {
        let out = self.bake_table("sheen_albedo", size, samples, &[samples])?;
        Ok(SheenLut {
            size,
            texels: out.iter().map(|e| *e as f64).collect(),
            estimated_error: Vec::new(),
        })
    }

    /// The catalogue sampler `name` at every texel centre (n·v, roughness) of a `size`²
    /// table in docs/SPEC.md's layout, with the integer arguments `uints`, through the
    /// harness's compute path: its results, row-major. `size` and `samples` are checked
    /// first.
    fn bake_table(
        &self,
        name: &str,
        size: usize,
        samples: u32,
        uints: &[u32],
    ) -> Result<Vec<f32>, GpuBakeError> {
        if size == 0 || size > LUT_MAX_SIZE {
            return Err(GpuBakeError::Lut(LutError::Size(size)));
        }
        if samples == 0 || samples > MAX_SAMPLES {
            return Err(GpuBakeError::Lut(LutError::Samples(samples)));
        }
        let entry = catalogue::find(name).expect("the catalogue declares the table's sampler");
        let mut batch = Batch::new(entry.args);
        for j in 0..size {
            for i in 0..size {
                batch
                    .reals
                    .extend([DfgLut::centre(i, size), DfgLut::centre(j, size)]);
                batch.uints.extend_from_slice(uints);
            }
        }
        let (out, _) = self
            .run_compute(
                &wgsl::compose(&[entry.module]),
                &Signature::of(entry),
                &batch,
            )
            .map_err(GpuBakeError::Gpu)?;
        Ok(out)
    }

    /// The GGX prefilter of `env` into `levels` roughness levels on this adapter, by
    /// `shaders/prefilter.wgsl`: the same convolution as [`crate::env::prefilter`] with
    /// [`PrefilterMethod::Convolution`] (the same cells, the same output points, the kernel
    /// in f32), so its levels are the CPU's to f32 rounding. Level 0 is `env` itself.
    /// `progress` is called with the texels finished so far (of
    /// [`crate::env::prefilter_texels`]).
    pub fn prefilter(
        &self,
        env: Cube,
        levels: usize,
        progress: &dyn Fn(usize),
    ) -> Result<Vec<Cube>, GpuBakeError> {
        check_prefilter(env.size, levels, PrefilterMethod::Convolution)
            .map_err(GpuBakeError::Env)?;
        let mut out = Vec::with_capacity(levels);
        {
            let pyramid = Pyramid::new(&env);
            let crate::env::convolve::Flat {
                texels,
                tables,
                mips,
            } = pyramid.flatten();
            let limit = self.device.limits().max_storage_buffer_binding_size;
            let bytes = (texels.len() * 16) as u64;
            if bytes > limit {
                return Err(GpuBakeError::TooLarge { bytes, limit });
            }
            let pipeline = self
                .compute_pipeline_at(
                    "prefilter",
                    crate::wgsl::PREFILTER_KERNEL,
                    "refshade_prefilter",
                )
                .map_err(GpuBakeError::Gpu)?;
            let texels = self.storage("refshade mips", bytemuck::cast_slice(&texels));
            let tables = self.storage("refshade face tables", bytemuck::cast_slice(&tables));
            let mips = self.storage("refshade mip offsets", bytemuck::cast_slice(&mips));
            let mut done = 0;
            let points_limit = limit / 16;
            for level in 1..levels {
                let size = (env.size >> level).max(1);
                let alpha = level_alpha(level, levels);
                // Every texel's output points, face by face, row by row; q² per texel.
                let mut points: Vec<(glam::DVec3, f64)> = Vec::new();
                for face in 0..6 {
                    for y in 0..size {
                        for x in 0..size {
                            points.extend(output_points(size, face, x, y, alpha));
                        }
                    }
                }
                let per_texel = points.len() / (6 * size * size);
                if points.len() as u64 > points_limit {
                    let bytes = points.len() as u64 * 16;
                    return Err(GpuBakeError::TooLarge { bytes, limit });
                }
                let packed: Vec<[f32; 4]> = points
                    .iter()
                    .map(|(n, w)| [n.x as f32, n.y as f32, n.z as f32, *w as f32])
                    .collect();
                let packed = self.storage("refshade output points", bytemuck::cast_slice(&packed));
                let mut values = Vec::with_capacity(points.len());
                for first in (0..points.len()).step_by(PREFILTER_CHUNK) {
                    let count = PREFILTER_CHUNK.min(points.len() - first);
                    values.extend(self.prefilter_chunk(
                        &pipeline,
                        [&packed, &texels, &tables, &mips],
                        [count as u32, first as u32, pyramid.top() as u32, 0],
                        alpha.0 as f32,
                    )?);
                    progress(done + (first + count) / per_texel);
                }
                done += 6 * size * size;
                out.push(Cube::from_fn_texel(size, |face, x, y| {
                    let first = ((face * size + y) * size + x) * per_texel;
                    weighted_mean((first..first + per_texel).map(|k| {
                        let v = values[k];
                        (points[k].1, [v[0], v[1], v[2]])
                    }))
                }));
            }
        }
        out.insert(0, env);
        Ok(out)
    }

    /// One dispatch of the prefilter kernel: `count` output points from `first`.
    fn prefilter_chunk(
        &self,
        pipeline: &wgpu::ComputePipeline,
        inputs: [&wgpu::Buffer; 4],
        counts: [u32; 4],
        alpha: f32,
    ) -> Result<Vec<[f32; 4]>, GpuBakeError> {
        let mut params = [0u8; 32];
        params[..16].copy_from_slice(bytemuck::cast_slice(&counts));
        params[16..20].copy_from_slice(&alpha.to_le_bytes());
        let params = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("refshade prefilter params"),
                contents: &params,
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let size = counts[0] as u64 * 16;
        let (output, staging) = self.output_buffers(size);
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: params.as_entire_binding(),
        }];
        for (binding, buffer) in (1..).zip(inputs.into_iter().chain([&output])) {
            entries.push(wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            });
        }
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(counts[0].div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
        let values = self
            .read_back(encoder, &staging)
            .map_err(GpuBakeError::Gpu)?;
        Ok(values
            .chunks_exact(4)
            .map(|v| [v[0], v[1], v[2], v[3]])
            .collect())
    }
}

/// Output points per prefilter dispatch: short enough that no driver's watchdog ends one on a
/// slow adapter, and a progress report between them.
const PREFILTER_CHUNK: usize = 1 << 14;
