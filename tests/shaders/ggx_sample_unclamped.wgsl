// A renderer's GGX importance sample that guards ξ from below only: the same as the catalogue's
// in the domain and on every well-conditioned out-of-range input, NaN once ξ.y passes 1.
const PI: f32 = 3.14159265358979;

fn ImportanceSampleGGX(Xi: vec2<f32>, alpha: f32) -> vec3<f32> {
    let a = clamp(alpha, 1e-8, 1.0);
    let a2 = a * a;
    let phi = 2.0 * PI * saturate(Xi.x);
    let w = max(Xi.y, 0.0);
    let denom = (1.0 - w) + a2 * w;
    let cosTheta = sqrt((1.0 - w) / denom);
    let sinTheta = sqrt(a2 * w / denom);
    return vec3<f32>(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
}
