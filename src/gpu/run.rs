//! The harness's three paths (compute, literal, fragment) and the fragment runner for a
//! user's own `refshade_fs`.

use std::time::Instant;

use super::{Gpu, GpuError, CHUNK_ROWS, FRAGMENT_WIDTH, LITERAL_ROWS};
use crate::inputs::Batch;
use crate::report::Timing;
use crate::wrapper::{
    compute_wrapper, fragment_wrapper, literal_wrapper, Signature, FULL_SCREEN_VERTEX,
};

/// The target of every fragment path: the results' `f32` bits, bit-cast to `u32`. Every wgpu
/// backend renders to `Rgba32Uint` (one of WebGPU's core formats), where `Rgba32Float` is not
/// renderable on OpenGL and GLES adapters without `EXT_color_buffer_float` (Mesa's llvmpipe
/// through GL, for one); and a bit-cast keeps every bit, NaN payloads and subnormals
/// included, where a float target may canonicalise or flush them.
const FRAGMENT_TARGET: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// The entry point the harness adds around a user's `refshade_fs` (see
/// [`Gpu::run_fragment_shader`]), writing its result's bits to [`FRAGMENT_TARGET`].
const USER_FRAGMENT_ENTRY: &str = "@fragment
fn refshade_harness_fs(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(refshade_fs(frag));
}
";

impl Gpu {
    /// Runs the compute wrapper of `sig` (over `library`) on every row of `batch`, returning
    /// the results flattened, `sig.output.len()` per row.
    pub fn run_compute(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<(Vec<f32>, Timing), GpuError> {
        let (mut outs, timing) = self.run_compute_batches(library, sig, &[batch])?;
        Ok((outs.pop().expect("one batch in, one out"), timing))
    }

    /// [`Gpu::run_compute`] on several batches through one pipeline, built once: the results
    /// of each batch, and the build time and the run time of them all.
    pub fn run_compute_batches(
        &self,
        library: &str,
        sig: &Signature,
        batches: &[&Batch],
    ) -> Result<(Vec<Vec<f32>>, Timing), GpuError> {
        for batch in batches {
            self.check_batch(sig, batch)?;
        }
        let start = Instant::now();
        let pipeline = self.compute_pipeline(&sig.name, &compute_wrapper(library, sig))?;
        let build_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let outs = batches
            .iter()
            .map(|batch| self.dispatch_rows(&pipeline, sig, batch))
            .collect::<Result<_, _>>()?;
        Ok((
            outs,
            Timing {
                build_s,
                run_s: start.elapsed().as_secs_f64(),
                reference_s: 0.0,
            },
        ))
    }

    /// [`Gpu::run_compute_batches`] on `count` batches made one at a time by `batch(i)`, so
    /// that one is in memory at a time; `each(i, context, results)` receives each one's
    /// results with what `batch(i)` returned beside it (its quadrature weights, say).
    pub fn run_compute_each<C>(
        &self,
        library: &str,
        sig: &Signature,
        count: usize,
        mut batch: impl FnMut(usize) -> (Batch, C),
        mut each: impl FnMut(usize, C, Vec<f32>),
    ) -> Result<Timing, GpuError> {
        let start = Instant::now();
        let pipeline = self.compute_pipeline(&sig.name, &compute_wrapper(library, sig))?;
        let build_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        for i in 0..count {
            let (rows, context) = batch(i);
            self.check_batch(sig, &rows)?;
            each(i, context, self.dispatch_rows(&pipeline, sig, &rows)?);
        }
        Ok(Timing {
            build_s,
            run_s: start.elapsed().as_secs_f64(),
            reference_s: 0.0,
        })
    }

    /// Every row of `batch` through the compute `pipeline`, chunk by chunk.
    pub(super) fn dispatch_rows(
        &self,
        pipeline: &wgpu::ComputePipeline,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<Vec<f32>, GpuError> {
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
                layout: &pipeline.get_bind_group_layout(sig.group),
                entries: &Self::bind_entries(
                    &params,
                    reals.as_ref(),
                    uints.as_ref(),
                    Some(&output),
                ),
            });
            let empty = self.empty_groups(|g| pipeline.get_bind_group_layout(g), sig.group);
            let mut encoder = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(pipeline);
                for (g, e) in empty.iter().enumerate() {
                    pass.set_bind_group(g as u32, e, &[]);
                }
                pass.set_bind_group(sig.group, &bind, &[]);
                pass.dispatch_workgroups(rows.div_ceil(64) as u32, 1, 1);
            }
            encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
            out.extend(self.read_back(encoder, &staging)?);
        }
        Ok(out)
    }

    pub(super) fn check_batch(&self, sig: &Signature, batch: &Batch) -> Result<(), GpuError> {
        if batch.real_slots != sig.real_slots() || batch.uint_slots != sig.uint_slots() {
            return Err(GpuError::BatchMismatch {
                function: sig.name.clone(),
            });
        }
        Ok(())
    }

    /// Runs a known defect's reproducer ([`crate::catalogue::KnownDefect::reproducer`]): one
    /// invocation of its `main`, returning `out[0]` (what this adapter computes) and `out[1]`
    /// (what WGSL says it must).
    pub fn run_reproducer(&self, source: &str) -> Result<[f32; 2], GpuError> {
        let pipeline = self.compute_pipeline_at("reproducer", source, "main")?;
        let (output, staging) = self.output_buffers(8);
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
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
        encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, 8);
        let v = self.read_back(encoder, &staging)?;
        Ok([v[0], v[1]])
    }

    /// Runs the literal wrapper on the finite rows of `batch` (at most 64 of them, to keep the
    /// shader small), one invocation per row; returns the rows kept and their results.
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
            layout: &pipeline.get_bind_group_layout(sig.group),
            entries: &[wgpu::BindGroupEntry {
                binding: 3,
                resource: output.as_entire_binding(),
            }],
        });
        let empty = self.empty_groups(|g| pipeline.get_bind_group_layout(g), sig.group);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            for (g, e) in empty.iter().enumerate() {
                pass.set_bind_group(g as u32, e, &[]);
            }
            pass.set_bind_group(sig.group, &bind, &[]);
            pass.dispatch_workgroups(kept.len() as u32, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
        let values = self.read_back(encoder, &staging)?;
        Ok((kept.iter().map(|k| picked[*k]).collect(), values))
    }

    /// Runs the fragment wrapper of `sig` on every row of `batch` through a render pipeline
    /// into an `Rgba32Uint` target (the bits of the results), returning them flattened as
    /// [`Gpu::run_compute`] does.
    pub fn run_fragment(
        &self,
        library: &str,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<Vec<f32>, GpuError> {
        self.check_batch(sig, batch)?;
        let pipeline = self.fragment_pipeline(library, sig)?;
        self.draw_rows(&pipeline, sig, batch)
    }

    /// The render pipeline of `sig`'s fragment wrapper over `library`.
    pub(super) fn fragment_pipeline(
        &self,
        library: &str,
        sig: &Signature,
    ) -> Result<wgpu::RenderPipeline, GpuError> {
        let module = self.module(&sig.name, &fragment_wrapper(library, sig))?;
        self.scoped(|| {
            self.full_screen_pipeline(
                &sig.name,
                &module,
                FRAGMENT_TARGET,
                None,
                "refshade_harness_fs",
            )
        })
        .map_err(|e| GpuError::shader(&sig.name, e))
    }

    /// Every row of `batch` through the fragment `pipeline`, chunk by chunk.
    pub(super) fn draw_rows(
        &self,
        pipeline: &wgpu::RenderPipeline,
        sig: &Signature,
        batch: &Batch,
    ) -> Result<Vec<f32>, GpuError> {
        let os = sig.output.len();
        let mut out = Vec::with_capacity(batch.len() * os);
        for first in (0..batch.len()).step_by(CHUNK_ROWS) {
            let rows = CHUNK_ROWS.min(batch.len() - first);
            let height = (rows as u32).div_ceil(FRAGMENT_WIDTH);
            let (reals, uints) = self.upload_rows(batch, first, rows);
            let params = self.params(rows as u32, FRAGMENT_WIDTH);
            let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &pipeline.get_bind_group_layout(sig.group),
                entries: &Self::bind_entries(&params, reals.as_ref(), uints.as_ref(), None),
            });
            let mut groups = self.empty_groups(|g| pipeline.get_bind_group_layout(g), sig.group);
            groups.push(bind);
            let texels = self.draw_and_read(
                FRAGMENT_TARGET,
                FRAGMENT_WIDTH,
                height,
                16,
                &[(pipeline, groups.as_slice())],
            )?;
            for i in 0..rows {
                out.extend_from_slice(&texels[i * 4..i * 4 + os]);
            }
        }
        Ok(out)
    }

    /// A pipeline that draws `module`'s full-screen triangle (`refshade_harness_vs`) with its
    /// fragment entry point `fs` into one target of `format`, blended by `blend`.
    pub(super) fn full_screen_pipeline(
        &self,
        label: &str,
        module: &wgpu::ShaderModule,
        format: wgpu::TextureFormat,
        blend: Option<wgpu::BlendState>,
        fs: &str,
    ) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: None,
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("refshade_harness_vs"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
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

    /// Runs your fragment shader over a `width` × `height` target and returns its pixels,
    /// row-major from the top: `source` (your WGSL, with any library modules it calls
    /// prepended) must define `fn refshade_fs(frag: vec4<f32>) -> vec4<f32>`, a plain function
    /// of the fragment's `@builtin(position)`, and no bindings. The harness adds the
    /// full-screen vertex stage `refshade_harness_vs` ([`FULL_SCREEN_VERTEX`]) and the
    /// fragment entry point `refshade_harness_fs`, which calls it and writes its bits to an
    /// `Rgba32Uint` target, so that every backend runs it and every bit comes back. For what
    /// only a fragment stage can do, such as `dpdx`/`dpdy` (`fragment_perturb_normal`).
    /// Width and height are at most 4096.
    pub fn run_fragment_shader(
        &self,
        source: &str,
        width: u32,
        height: u32,
    ) -> Result<Vec<[f32; 4]>, GpuError> {
        if !(1..=4096).contains(&width) || !(1..=4096).contains(&height) {
            return Err(GpuError::TargetSize { width, height });
        }
        let module = self.module(
            "fragment shader",
            &format!("{source}\n{USER_FRAGMENT_ENTRY}{FULL_SCREEN_VERTEX}"),
        )?;
        let (pipeline, bind) = self
            .scoped(|| {
                let pipeline = self.full_screen_pipeline(
                    "fragment shader",
                    &module,
                    FRAGMENT_TARGET,
                    None,
                    "refshade_harness_fs",
                );
                let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &pipeline.get_bind_group_layout(0),
                    entries: &[],
                });
                (pipeline, bind)
            })
            .map_err(|e| GpuError::shader("refshade_fs", e))?;
        let texels = self.draw_and_read(
            FRAGMENT_TARGET,
            width,
            height,
            16,
            &[(&pipeline, std::slice::from_ref(&bind))],
        )?;
        Ok(texels
            .chunks_exact(4)
            .map(|t| [t[0], t[1], t[2], t[3]])
            .collect())
    }

    /// Empty bind groups for the groups below `group`, which an automatic layout holds
    /// empty when the harness's bindings sit above a user's unused groups.
    pub(super) fn empty_groups(
        &self,
        layout: impl Fn(u32) -> wgpu::BindGroupLayout,
        group: u32,
    ) -> Vec<wgpu::BindGroup> {
        (0..group)
            .map(|g| {
                self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &layout(g),
                    entries: &[],
                })
            })
            .collect()
    }

    /// Draws a full-screen triangle per (pipeline, bind groups 0, 1, …), in order and in one pass, into
    /// a fresh `width` × `height` target of `format` cleared to black (so a later draw blends
    /// over an earlier one), and reads the target back as 32-bit words, rows packed.
    pub(super) fn draw_and_read(
        &self,
        format: wgpu::TextureFormat,
        width: u32,
        height: u32,
        bytes_per_texel: u32,
        draws: &[(&wgpu::RenderPipeline, &[wgpu::BindGroup])],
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
            for (pipeline, groups) in draws {
                pass.set_pipeline(pipeline);
                for (g, bind) in groups.iter().enumerate() {
                    pass.set_bind_group(g as u32, bind, &[]);
                }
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
}
