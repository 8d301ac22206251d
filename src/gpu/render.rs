//! `refshade render --gpu`: the scene of [`crate::render`] through `shaders/render.wgsl`.

use std::time::Instant;

use wgpu::util::DeviceExt;

use super::{Gpu, GpuError};
use crate::light::{PunctualLight, MAX_LIGHTS};
use crate::render::{scene_draw_order, validate, Environment, Image, Scene, View};

/// A buffer's contents as 32-bit words, filled in the order of a WGSL struct's fields.
#[derive(Default)]
struct Words(Vec<u32>);

impl Words {
    fn f(&mut self, x: f32) -> &mut Self {
        self.0.push(x.to_bits());
        self
    }
    fn u(&mut self, x: u32) -> &mut Self {
        self.0.push(x);
        self
    }
    fn i(&mut self, x: i32) -> &mut Self {
        self.0.push(x as u32);
        self
    }
    fn v3(&mut self, v: [f32; 3]) -> &mut Self {
        self.f(v[0]).f(v[1]).f(v[2])
    }
    fn v4(&mut self, v: [f32; 4]) -> &mut Self {
        self.f(v[0]).f(v[1]).f(v[2]).f(v[3])
    }
    fn bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.0)
    }
}

/// `Frame` of render.wgsl.
fn frame_words(scene: &Scene, env: &Environment, view: &View) -> Words {
    let mut w = Words::default();
    let o = &scene.options;
    w.v3(view.eye).u(view.width);
    w.v3(view.forward).u(view.height);
    w.v3(view.right).u(scene.spheres.len() as u32);
    w.v3(view.up).u(env.levels.len() as u32);
    w.u(o.transfer.code())
        .u(o.scattering.code())
        .u(o.tonemap.code())
        .u(o.output.code());
    w.u(scene.textures.len() as u32)
        .u(scene.green.code())
        .u(0)
        .u(0);
    for c in env.sh9 {
        w.v3(c).f(0.0);
    }
    w
}

/// `LightList` of light.wgsl: the count, then every slot (unused ones zero).
fn light_words(lights: &[PunctualLight<f32>]) -> Words {
    let mut w = Words::default();
    let count = lights.len().min(MAX_LIGHTS);
    w.u(count as u32).u(0).u(0).u(0);
    for k in 0..MAX_LIGHTS {
        match lights.get(k).filter(|_| k < count) {
            Some(l) => {
                w.v3(l.position.to_array()).u(l.kind.code());
                w.v3(l.direction.to_array()).f(l.range);
                w.v3(l.color.to_array()).f(l.intensity);
                w.f(l.cos_outer).f(l.cos_inner).u(0).u(0);
            }
            None => {
                w.0.extend([0u32; 16]);
            }
        }
    }
    w
}

/// `Object`s of render.wgsl, in draw order.
fn object_words(scene: &Scene) -> Words {
    let mut w = Words::default();
    for i in scene_draw_order(scene) {
        let s = &scene.spheres[i];
        let f = &s.factors;
        w.v3(s.center).f(s.radius);
        w.v3(f.base_color.to_array()).f(f.base_alpha);
        w.v3(f.emissive.to_array()).f(f.metallic);
        w.f(f.roughness).f(f.emissive_strength).u(0).u(0);
        let slot = s.maps.slots().map(|m| m.map_or(-1, |t| t as i32));
        for k in slot {
            w.i(k);
        }
        w.f(s.uv_scale[0])
            .f(s.uv_scale[1])
            .u(u32::from(s.transparent))
            .u(0);
    }
    w
}

/// Edge bits of render.wgsl's `grids`: the axis clamps to the edge (else it repeats).
const CLAMP_X: u32 = 1;
const CLAMP_Y: u32 = 2;

/// Every grid the kernel reads, in render.wgsl's order (the textures, the environment's
/// levels, the LUT): their texels concatenated, and (offset, width, height, edges) of each.
fn grids(scene: &Scene, env: &Environment) -> (Words, Words) {
    let (mut texels, mut info) = (Words::default(), Words::default());
    let mut add =
        |width: usize, height: usize, edges: u32, data: &mut dyn Iterator<Item = [f32; 4]>| {
            info.u((texels.0.len() / 4) as u32)
                .u(width as u32)
                .u(height as u32)
                .u(edges);
            for t in data {
                texels.v4(t);
            }
        };
    for t in &scene.textures {
        add(t.width, t.height, 0, &mut t.texels.iter().copied());
    }
    for l in &env.levels {
        let level = &env.texels[l.offset..l.offset + l.width * l.height];
        add(l.width, l.height, CLAMP_Y, &mut level.iter().copied());
    }
    let n = env.lut_size;
    add(
        n,
        n,
        CLAMP_X | CLAMP_Y,
        &mut env.lut.iter().map(|t| [t[0], t[1], 0.0, 0.0]),
    );
    (texels, info)
}

impl Gpu {
    /// Renders `scene` with the library's WGSL and `shaders/render.wgsl`
    /// ([`wgsl::render_kernel`](crate::wgsl::render_kernel)); also returns the seconds the
    /// GPU work took (upload, dispatch and read-back; the pipeline is built on the first call).
    pub fn render(
        &self,
        scene: &Scene,
        env: &Environment,
        width: usize,
        height: usize,
    ) -> Result<(Image, f64), GpuError> {
        self.render_with(&crate::wgsl::render_kernel(), scene, env, width, height)
    }

    /// [`Gpu::render`] with another whole shader in place of
    /// [`wgsl::render_kernel`](crate::wgsl::render_kernel): the library's WGSL as you changed
    /// it, composed with the render kernel, to compare a change against the CPU render. It
    /// must keep `refshade_render` and the kernel's bindings.
    pub fn render_with(
        &self,
        source: &str,
        scene: &Scene,
        env: &Environment,
        width: usize,
        height: usize,
    ) -> Result<(Image, f64), GpuError> {
        validate(scene, env, width, height).map_err(|e| GpuError::Run(e.to_string()))?;
        let pipeline = {
            let mut cached = self
                .render_pipeline
                .lock()
                .map_err(|_| GpuError::Run("the render pipeline's lock is poisoned".into()))?;
            match &*cached {
                Some((s, p)) if s == source => p.clone(),
                _ => {
                    let p =
                        self.compute_pipeline_at("refshade_render", source, "refshade_render")?;
                    *cached = Some((source.to_string(), p.clone()));
                    p
                }
            }
        };
        let start = Instant::now();
        let view = View::new(&scene.camera, width as u32, height as u32);
        let uniform = |label: &str, w: &Words| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: w.bytes(),
                    usage: wgpu::BufferUsages::UNIFORM,
                })
        };
        let frame = uniform("refshade frame", &frame_words(scene, env, &view));
        let lights = uniform("refshade lights", &light_words(&scene.lights));
        let objects = self.storage("refshade objects", object_words(scene).bytes());
        let (texels, grid_info) = grids(scene, env);
        let buffers = [
            self.storage("refshade texels", texels.bytes()),
            self.storage("refshade grids", grid_info.bytes()),
        ];
        let size = (width * height * 16) as u64;
        let (output, staging) = self.output_buffers(size);
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: 0,
                resource: frame.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: lights.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: objects.as_entire_binding(),
            },
        ];
        for (k, b) in buffers.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: 3 + k as u32,
                resource: b.as_entire_binding(),
            });
        }
        entries.push(wgpu::BindGroupEntry {
            binding: 5,
            resource: output.as_entire_binding(),
        });
        let encoder = self
            .scoped(|| {
                let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("refshade render"),
                    layout: &pipeline.get_bind_group_layout(0),
                    entries: &entries,
                });
                let mut encoder = self.device.create_command_encoder(&Default::default());
                {
                    let mut pass = encoder.begin_compute_pass(&Default::default());
                    pass.set_pipeline(&pipeline);
                    pass.set_bind_group(0, &bind, &[]);
                    pass.dispatch_workgroups(
                        width.div_ceil(8) as u32,
                        height.div_ceil(8) as u32,
                        1,
                    );
                }
                encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
                encoder
            })
            .map_err(|e| GpuError::Run(format!("render: {e}")))?;
        let values = self.read_back(encoder, &staging)?;
        let seconds = start.elapsed().as_secs_f64();
        let pixels = values
            .chunks_exact(4)
            .map(|p| [p[0], p[1], p[2], p[3]].map(f64::from))
            .collect();
        Ok((
            Image {
                width,
                height,
                pixels,
            },
            seconds,
        ))
    }
}
