// refshade light.wgsl: punctual light falloffs. Twin of src/light.rs.

// Windowed inverse-square falloff [Karis 2013]: saturate(1 - (d/r)^4)^2 / (d^2 + 1).
fn distance_falloff(distance: f32, radius: f32) -> f32 {
    let d = clamp(distance, 0.0, 1e18);
    let r = max(radius, 1e-18);
    let x = min(d / r, 1.0);
    // 1 - x^4 = (1 - x)(1 + x)(1 + x^2), 1 - x = (r - d)/r: exact near the edge.
    let window = saturate(max(r - d, 0.0) / r * (1.0 + x) * (1.0 + x * x));
    return window * window / (d * d + 1.0);
}

// Smooth spot cone falloff [Lagarde and de Rousiers 2014]: t^2,
// t = saturate((cos - cos_outer) / (cos_inner - cos_outer)).
fn spot_falloff(cos_theta: f32, cos_outer: f32, cos_inner: f32) -> f32 {
    let c = clamp(cos_theta, -1.0, 1.0);
    let outer = clamp(cos_outer, -1.0, 1.0);
    let inner = clamp(cos_inner, -1.0, 1.0);
    let t = saturate((c - outer) / max(inner - outer, 1e-4));
    return t * t;
}
