// A D_GGX that reads a uniform: a check passes arguments only.
@group(0) @binding(0) var<uniform> scale: f32;
fn D_GGX(alpha: f32, n_dot_h: f32) -> f32 {
    return alpha * scale;
}
