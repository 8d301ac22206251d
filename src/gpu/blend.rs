//! The fixed-function blend unit itself, for comparison with the blend twins
//! (`crate::blend`): colours drawn one over another with a pipeline's blend state.

use super::{Gpu, GpuError};

/// Pixels across the blend target.
const BLEND_WIDTH: u32 = 256;

/// A full-screen triangle whose fragment (x, y) writes colour y · width + x.
const BLEND_SHADER: &str = "
struct Params { count: u32, width: u32, _a: u32, _b: u32 }
@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> colors: array<vec4<f32>>;

@vertex
fn refshade_harness_vs(@builtin(vertex_index) v: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((v << 1u) & 2u), f32(v & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn refshade_fs(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let i = u32(frag.y) * params.width + u32(frag.x);
    return colors[min(i, params.count - 1u)];
}
";

/// A half float's value.
fn half_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exponent = i32::from((h >> 10) & 0x1f);
    let mantissa = f32::from(h & 0x3ff);
    sign * match exponent {
        0 => mantissa * 2f32.powi(-24),
        31 if mantissa == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        e => (1.0 + mantissa / 1024.0) * 2f32.powi(e - 15),
    }
}

impl Gpu {
    /// The blend unit's over of `src` onto `dst` (same length, at most 2¹⁸): each `dst`
    /// texel is drawn into an `Rgba16Float` target (blendable on every adapter), then each
    /// `src` texel over it with the blend state colour `SrcAlpha, OneMinusSrcAlpha` (`One,
    /// OneMinusSrcAlpha` when `premultiplied`), alpha `One, OneMinusSrcAlpha`, both `Add`;
    /// returns what the target stored. Half floats: inputs and results carry their rounding
    /// to 11 bits.
    pub fn blend_fixed_function(
        &self,
        src: &[[f32; 4]],
        dst: &[[f32; 4]],
        premultiplied: bool,
    ) -> Result<Vec<[f32; 4]>, GpuError> {
        if src.len() != dst.len() || src.is_empty() || src.len() > super::CHUNK_ROWS {
            return Err(GpuError::BlendLengths {
                src: src.len(),
                dst: dst.len(),
            });
        }
        let format = wgpu::TextureFormat::Rgba16Float;
        let module = self.module("blend", BLEND_SHADER)?;
        let color = wgpu::BlendComponent {
            src_factor: if premultiplied {
                wgpu::BlendFactor::One
            } else {
                wgpu::BlendFactor::SrcAlpha
            },
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        };
        let alpha = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        };
        let error = |e: wgpu::Error| GpuError::Pass {
            what: "blend",
            message: e.to_string(),
        };
        let pipeline = |blend| {
            self.full_screen_pipeline("refshade blend", &module, format, blend, "refshade_fs")
        };
        let (opaque, over) = self
            .scoped(|| {
                (
                    pipeline(None),
                    pipeline(Some(wgpu::BlendState { color, alpha })),
                )
            })
            .map_err(error)?;
        let count = src.len() as u32;
        let height = count.div_ceil(BLEND_WIDTH);
        let params = self.params(count, BLEND_WIDTH);
        let layers = self
            .scoped(|| {
                [(&opaque, dst), (&over, src)].map(|(p, texels)| {
                    let buffer =
                        self.storage("refshade blend colors", bytemuck::cast_slice(texels));
                    let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: None,
                        layout: &p.get_bind_group_layout(0),
                        entries: &[
                            wgpu::BindGroupEntry {
                                binding: 0,
                                resource: params.as_entire_binding(),
                            },
                            wgpu::BindGroupEntry {
                                binding: 1,
                                resource: buffer.as_entire_binding(),
                            },
                        ],
                    });
                    (p, [bind])
                })
            })
            .map_err(error)?;
        let draws: Vec<(&wgpu::RenderPipeline, &[wgpu::BindGroup])> =
            layers.iter().map(|(p, b)| (*p, b.as_slice())).collect();
        let words = self.draw_and_read(format, BLEND_WIDTH, height, 8, &draws)?;
        let halves: &[u16] = bytemuck::cast_slice(&words);
        Ok(halves
            .chunks_exact(4)
            .take(src.len())
            .map(|t| [t[0], t[1], t[2], t[3]].map(half_to_f32))
            .collect())
    }
}
