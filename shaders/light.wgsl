// refshade light.wgsl: punctual light falloffs. Twin of src/light.rs. Needs color and normal
// (refshade_normalize_or).

// Windowed inverse-square falloff: saturate(1 - (d/r)^4)^2 / (d^2 + 1).
// saturate(1 − (d/r)⁴)² / (d² + 1)  [Karis 2013]
fn distance_falloff(distance: f32, radius: f32) -> f32 {
    let d = clamp(distance, 0.0, 1e18);
    let r = max(radius, 1e-18);
    let x = min(d / r, 1.0);
    // 1 - x^4 = (1 - x)(1 + x)(1 + x^2), 1 - x = (r - d)/r: exact near the edge.
    let window = saturate(max(r - d, 0.0) / r * (1.0 + x) * (1.0 + x * x));
    return window * window / (d * d + 1.0);
}

// Smooth spot cone falloff: t^2,
// t², t = saturate((cos θ − cos_outer) / (cos_inner − cos_outer))  [Lagarde and de Rousiers 2014]
// t = saturate((cos - cos_outer) / (cos_inner - cos_outer)).
fn spot_falloff(cos_theta: f32, cos_outer: f32, cos_inner: f32) -> f32 {
    let c = clamp(cos_theta, -1.0, 1.0);
    let outer = clamp(cos_outer, -1.0, 1.0);
    let inner = clamp(cos_inner, -1.0, 1.0);
    let t = saturate((c - outer) / max(inner - outer, 1e-4));
    return t * t;
}

// The most lights one pass takes: the length of LightList's array.
const REFSHADE_MAX_LIGHTS: u32 = 100u;

// A punctual light [KHR_lights_punctual]; 64 bytes, the layout of uniform and storage
// buffers. kind: 0 directional, 1 point, 2 spot; other codes emit nothing.
struct PunctualLight {
    position: vec3<f32>,
    kind: u32,
    direction: vec3<f32>,   // the direction the light travels
    range: f32,             // influence radius of distance_falloff
    color: vec3<f32>,       // display-encoded
    intensity: f32,         // linear
    cos_outer: f32,
    cos_inner: f32,
}

// Up to REFSHADE_MAX_LIGHTS lights; the loop leaves at count.
struct LightList {
    count: u32,
    lights: array<PunctualLight, 100>,
}

// Light arriving at a point: unit direction towards it (zero when none), and irradiance at
// normal incidence.
struct Incidence {
    l: vec3<f32>,
    radiance: vec3<f32>,
}

// decode(colour) intensity, times distance_falloff (point, spot) and spot_falloff (spot).
fn light_incidence(light: PunctualLight, position: vec3<f32>, transfer: u32) -> Incidence {
    let emitted = decode_color(light.color, transfer) * clamp(light.intensity, 0.0, 1e18);
    let axis = refshade_normalize_or(light.direction, vec3<f32>(0.0));
    if light.kind == 0u {
        return Incidence(-axis, emitted);
    }
    if light.kind > 2u {
        return Incidence(vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let to_light = light.position - position;
    let d2 = dot(to_light, to_light);
    let l = refshade_normalize_or(to_light, vec3<f32>(0.0));
    var attenuation = distance_falloff(sqrt(d2), light.range);
    if light.kind == 2u {
        attenuation = attenuation * spot_falloff(-dot(l, axis), light.cos_outer, light.cos_inner);
    }
    return Incidence(l, emitted * attenuation);
}
