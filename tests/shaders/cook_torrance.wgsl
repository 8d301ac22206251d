// A user's specular lobe: GGX D [Walter et al. 2007], the height-correlated Smith V
// [Heitz 2014] and Schlick's Fresnel [Schlick 1994], with its 4 n·v n·l folded into V.
const PI: f32 = 3.14159265358979;

fn cook_torrance(n_dot_v: f32, n_dot_l: f32, n_dot_h: f32, v_dot_h: f32, alpha: f32, f0: vec3<f32>) -> vec3<f32> {
    let a2 = alpha * alpha;
    let t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    let d = a2 / (PI * t * t);
    // V = G2 / (4 n·v n·l); the guard keeps it finite when both cosines are 0, and is
    // symmetric in them, so the lobe stays reciprocal.
    let lv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    let ll = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    let v = 0.5 / max(lv + ll, 1e-7);
    let f = f0 + (vec3<f32>(1.0) - f0) * pow(1.0 - saturate(v_dot_h), 5.0);
    return d * v * f;
}
