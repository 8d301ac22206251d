// The lobe of cook_torrance.wgsl with the separable Smith G and its 4 n·v n·l written out,
// and no guard: at the horizon n·v n·l = 0, and G / (4 n·v n·l) is 0 / 0.
const PI: f32 = 3.14159265358979;

fn cook_torrance(n_dot_v: f32, n_dot_l: f32, n_dot_h: f32, v_dot_h: f32, alpha: f32, f0: vec3<f32>) -> vec3<f32> {
    let a2 = alpha * alpha;
    let t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    let d = a2 / (PI * t * t);
    let k = alpha / 2.0;
    let g = n_dot_v / (n_dot_v * (1.0 - k) + k) * (n_dot_l / (n_dot_l * (1.0 - k) + k));
    let f = f0 + (vec3<f32>(1.0) - f0) * pow(1.0 - saturate(v_dot_h), 5.0);
    return d * g * f / (4.0 * n_dot_v * n_dot_l);
}
