// refshade blend.wgsl: the blend equations of alpha compositing [Porter and Duff 1984], as a
// pipeline's blend state computes them, for shaders that composite by hand. Twin of
// src/blend.rs. Alpha is saturated first, colours clamped to [0, 1e18] (NaN to 0).

fn refshade_blend_color(c: vec3<f32>) -> vec3<f32> {
    return clamp(c, vec3<f32>(0.0), vec3<f32>(1e18));
}

// Straight-alpha over, blend state SrcAlpha, OneMinusSrcAlpha: src a + dst (1 - a).
// src a + dst (1 − a)  (SrcAlpha, OneMinusSrcAlpha)  [Porter and Duff 1984]
fn blend_over(src: vec3<f32>, src_alpha: f32, dst: vec3<f32>) -> vec3<f32> {
    let a = saturate(src_alpha);
    return refshade_blend_color(src) * a + refshade_blend_color(dst) * (1.0 - a);
}

// Premultiplied over, blend state One, OneMinusSrcAlpha: src + dst (1 - a).
// src + dst (1 − a)  (One, OneMinusSrcAlpha)  [Porter and Duff 1984]
fn blend_premultiplied(src: vec3<f32>, src_alpha: f32, dst: vec3<f32>) -> vec3<f32> {
    return refshade_blend_color(src) + refshade_blend_color(dst) * (1.0 - saturate(src_alpha));
}

// Destination alpha after over, blend state One, OneMinusSrcAlpha: a + d (1 - a).
// a + d (1 − a)  (alpha: One, OneMinusSrcAlpha)  [Porter and Duff 1984]
fn blend_over_alpha(src_alpha: f32, dst_alpha: f32) -> f32 {
    let a = saturate(src_alpha);
    return a + saturate(dst_alpha) * (1.0 - a);
}
