//! The device plumbing: shader modules and pipelines built under one validation error scope,
//! buffers, and read-back.

use wgpu::util::DeviceExt;

use super::{Gpu, GpuError};
use crate::inputs::Batch;

impl Gpu {
    /// `make()` under a validation error scope, with what wgpu reported there.
    pub(super) fn scoped<T>(&self, make: impl FnOnce() -> T) -> Result<T, wgpu::Error> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = make();
        match pollster::block_on(scope.pop()) {
            Some(e) => Err(e),
            None => Ok(value),
        }
    }

    pub(super) fn module(
        &self,
        function: &str,
        source: &str,
    ) -> Result<wgpu::ShaderModule, GpuError> {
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
        self.scoped(|| {
            self.device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(function),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
        })
        .map_err(|e| GpuError::shader(function, e))
    }

    pub(super) fn compute_pipeline(
        &self,
        function: &str,
        source: &str,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        self.compute_pipeline_at(function, source, "refshade_harness_main")
    }

    pub(super) fn compute_pipeline_at(
        &self,
        function: &str,
        source: &str,
        entry_point: &str,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        let module = self.module(function, source)?;
        self.scoped(|| {
            self.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(function),
                    layout: None,
                    module: &module,
                    entry_point: Some(entry_point),
                    compilation_options: Default::default(),
                    cache: None,
                })
        })
        .map_err(|e| GpuError::shader(function, e))
    }

    pub(super) fn storage(&self, label: &str, bytes: &[u8]) -> wgpu::Buffer {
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
    pub(super) fn upload_rows(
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

    pub(super) fn params(&self, count: u32, width: u32) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("refshade params"),
                contents: bytemuck::cast_slice(&[count, width, 0u32, 0u32]),
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    pub(super) fn read_back(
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
            .map_err(|e| GpuError::ReadBack(format!("waiting for the GPU: {e}")))?;
        rx.recv()
            .map_err(|e| GpuError::ReadBack(e.to_string()))?
            .map_err(|e| GpuError::ReadBack(e.to_string()))?;
        let data = staging
            .get_mapped_range(..)
            .map_err(|e| GpuError::ReadBack(e.to_string()))?;
        let values = bytemuck::cast_slice::<u8, f32>(&data).to_vec();
        drop(data);
        staging.unmap();
        Ok(values)
    }

    pub(super) fn bind_entries<'a>(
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

    /// A storage buffer of `size` bytes for results, and its read-back twin.
    pub(super) fn output_buffers(&self, size: u64) -> (wgpu::Buffer, wgpu::Buffer) {
        let output = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("refshade out"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        (output, self.staging(size))
    }

    pub(super) fn staging(&self, size: u64) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("refshade staging"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }
}
