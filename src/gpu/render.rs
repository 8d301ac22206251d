//! `refshade render --gpu`: the scene of [`crate::render`] through `shaders/render.wgsl`.

use std::time::Instant;

use wgpu::util::DeviceExt;

use super::layout::{
    GpuFrame, GpuLight, GpuLightList, GpuMaterialFactors, GpuObject, GpuShadeOptions,
};
use super::{Gpu, GpuError};
use crate::light::{PunctualLight, MAX_LIGHTS};
use crate::render::{scene_draw_order, validate, Environment, Image, Scene, View};

/// `Frame` of render.wgsl.
fn frame(scene: &Scene, env: &Environment, view: &View) -> GpuFrame {
    let o = &scene.options;
    let mut sh = [[0.0; 4]; 9];
    for (slot, c) in sh.iter_mut().zip(env.sh9) {
        *slot = [c[0], c[1], c[2], 0.0];
    }
    GpuFrame {
        eye: view.eye,
        width: view.width,
        forward: view.forward,
        height: view.height,
        right: view.right,
        object_count: scene.spheres.len() as u32,
        up: view.up,
        level_count: env.levels.len() as u32,
        options: GpuShadeOptions {
            transfer: o.transfer.code(),
            multiscatter: o.scattering.code(),
            tonemap: o.tonemap.code(),
            output: o.output.code(),
        },
        first_env_grid: scene.textures.len() as u32,
        green: scene.green.code(),
        sh,
        ..GpuFrame::default()
    }
}

/// `LightList` of light.wgsl: the count, then every slot (unused ones zero).
fn light_list(lights: &[PunctualLight<f32>]) -> GpuLightList {
    let mut list = GpuLightList::default();
    let count = lights.len().min(MAX_LIGHTS);
    list.count = count as u32;
    for (slot, l) in list.lights.iter_mut().zip(&lights[..count]) {
        *slot = GpuLight {
            position: l.position.to_array(),
            kind: l.kind.code(),
            direction: l.direction.to_array(),
            range: l.range,
            color: l.color.to_array(),
            intensity: l.intensity,
            cos_outer: l.cos_outer,
            cos_inner: l.cos_inner,
            _tail: [0; 2],
        };
    }
    list
}

/// `Object`s of render.wgsl, in draw order.
fn objects(scene: &Scene) -> Vec<GpuObject> {
    scene_draw_order(scene)
        .into_iter()
        .map(|i| {
            let s = &scene.spheres[i];
            let f = &s.factors;
            let slot = s.maps.slots().map(|m| m.map_or(-1, |t| t as i32));
            GpuObject {
                center: s.center,
                radius: s.radius,
                factors: GpuMaterialFactors {
                    base_color: f.base_color.to_array(),
                    base_alpha: f.base_alpha,
                    emissive: f.emissive.to_array(),
                    metallic: f.metallic,
                    roughness: f.roughness,
                    emissive_strength: f.emissive_strength,
                    ior: f.ior,
                    specular: f.specular,
                    specular_color: f.specular_color.to_array(),
                    clearcoat: f.clearcoat,
                    sheen_color: f.sheen_color.to_array(),
                    sheen_roughness: f.sheen_roughness,
                    attenuation_color: f.attenuation_color.to_array(),
                    attenuation_distance: f.attenuation_distance,
                    clearcoat_roughness: f.clearcoat_roughness,
                    anisotropy_strength: f.anisotropy_strength,
                    anisotropy_rotation: f.anisotropy_rotation,
                    iridescence: f.iridescence,
                    iridescence_ior: f.iridescence_ior,
                    iridescence_thickness_min: f.iridescence_thickness_min,
                    iridescence_thickness_max: f.iridescence_thickness_max,
                    transmission: f.transmission,
                    thickness: f.thickness,
                    _tail: [0; 3],
                },
                maps0: [slot[0], slot[1], slot[2], slot[3]],
                maps1: [slot[4], slot[5], slot[6], slot[7]],
                maps2: [slot[8], slot[9], slot[10], slot[11]],
                maps3: [slot[12], slot[13], -1, -1],
                uv_scale: s.uv_scale,
                transparent: u32::from(s.transparent),
                _pad: 0,
            }
        })
        .collect()
}

/// Edge bits of render.wgsl's `grids`: the axis clamps to the edge (else it repeats).
const CLAMP_X: u32 = 1;
const CLAMP_Y: u32 = 2;

/// Every grid the kernel reads, in render.wgsl's order (the textures, the environment's
/// levels, the LUT, the sheen table): their texels concatenated, and (offset, width, height, edges) of each.
fn grids(scene: &Scene, env: &Environment) -> (Vec<[f32; 4]>, Vec<[u32; 4]>) {
    let (mut texels, mut info) = (Vec::new(), Vec::new());
    let mut add =
        |width: usize, height: usize, edges: u32, data: &mut dyn Iterator<Item = [f32; 4]>| {
            info.push([texels.len() as u32, width as u32, height as u32, edges]);
            texels.extend(data);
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
    // The sheen table, or one texel of 0 where it was left out (then no sphere reads it).
    let (n, sheen): (usize, &[f32]) = match env.sheen_lut_size {
        0 => (1, &[0.0]),
        n => (n, &env.sheen_lut),
    };
    add(
        n,
        n,
        CLAMP_X | CLAMP_Y,
        &mut sheen.iter().map(|&e| [e, 0.0, 0.0, 0.0]),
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
        validate(scene, env, width, height).map_err(GpuError::Render)?;
        let pipeline = {
            let mut cached = self
                .render_pipeline
                .lock()
                .map_err(|_| GpuError::Poisoned)?;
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
        let uniform = |label: &str, bytes: &[u8]| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage: wgpu::BufferUsages::UNIFORM,
                })
        };
        let frame = uniform(
            "refshade frame",
            bytemuck::bytes_of(&frame(scene, env, &view)),
        );
        let lights = uniform(
            "refshade lights",
            bytemuck::bytes_of(&light_list(&scene.lights)),
        );
        let objects = self.storage("refshade objects", bytemuck::cast_slice(&objects(scene)));
        let (texels, grid_info) = grids(scene, env);
        let buffers = [
            self.storage("refshade texels", bytemuck::cast_slice(&texels)),
            self.storage("refshade grids", bytemuck::cast_slice(&grid_info)),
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
            .map_err(|e| GpuError::Pass {
                what: "render",
                message: e.to_string(),
            })?;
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
