// Burley's diffuse [Burley 2012] with a slip: the retro-reflection factor S(n·l) squared
// instead of S(n·l) S(n·v), so f(v, l) ≠ f(l, v).
const PI: f32 = 3.14159265358979;

fn schlick_weight(c: f32, f90: f32) -> f32 {
    return 1.0 + (f90 - 1.0) * pow(1.0 - saturate(c), 5.0);
}

fn burley(n_dot_v: f32, n_dot_l: f32, v_dot_h: f32, roughness: f32, albedo: vec3<f32>) -> vec3<f32> {
    let f90 = 0.5 + 2.0 * roughness * v_dot_h * v_dot_h;
    return albedo / PI * schlick_weight(n_dot_l, f90) * schlick_weight(n_dot_l, f90);
}
