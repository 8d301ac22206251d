// refshade normal.wgsl: normal mapping. Twin of src/normal.rs. `texel` is the stored map
// value in [0, 1]^3 (linear); green: 0 = OpenGL (+Y up, glTF), 1 = DirectX (+Y down).

fn refshade_unpack_normal(texel: vec3<f32>, green: u32) -> vec3<f32> {
    let m = 2.0 * saturate(texel) - vec3<f32>(1.0);
    return vec3<f32>(m.x, select(m.y, -m.y, green == 1u), m.z);
}

fn refshade_normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len2 = dot(v, v);
    return select(fallback, v / sqrt(len2), len2 > 0.0 && len2 < 3.0e38);
}

// The largest magnitude among v's components.
fn refshade_largest_abs(v: vec3<f32>) -> f32 {
    return max(abs(v.x), max(abs(v.y), abs(v.z)));
}

// v at unit length: v itself where it is unit within 1e-6 or zero or not finite, else
// scaled by its largest component first so that no square overflows, then normalised.
fn refshade_unit_or_self(v: vec3<f32>) -> vec3<f32> {
    if abs(dot(v, v) - 1.0) <= 1e-6 {
        return v;
    }
    let largest = refshade_largest_abs(v);
    if !(largest > 0.0 && largest < 3.4028234e38) {
        return v;
    }
    return refshade_normalize_or(v / largest, v);
}

// Normal perturbation with the cotangent frame from screen-space derivatives
// normalize(T m.x + B m.y + n m.z), m = 2 texel − 1; T, B the cotangent frame of (dp, duv) scaled by 1/√max(|T|², |B|²)  [Schüler 2013]
// [Schuler 2013]: T = (dp_dy x n) duv_dx.x + (n x dp_dx) duv_dy.x, B likewise with .y, both
// scaled by 1 / sqrt(max(|T|^2, |B|^2)). A degenerate UV mapping returns n.
fn perturb_normal(n: vec3<f32>, dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, texel: vec3<f32>, green: u32) -> vec3<f32> {
    // Each derivative pair scaled to a largest component of 1 (the frame is the same), so
    // that no product of small derivatives underflows.
    let dp_scale = max(refshade_largest_abs(dp_dx), refshade_largest_abs(dp_dy));
    let uv_scale = max(max(abs(duv_dx.x), abs(duv_dx.y)), max(abs(duv_dy.x), abs(duv_dy.y)));
    if !(dp_scale > 0.0 && dp_scale < 3.4028234e38 && uv_scale > 0.0 && uv_scale < 3.4028234e38) {
        return refshade_unit_or_self(n);
    }
    let px = dp_dx / dp_scale;
    let py = dp_dy / dp_scale;
    let ux = duv_dx / uv_scale;
    let uy = duv_dy / uv_scale;
    let det = ux.x * uy.y - ux.y * uy.x;
    if !(abs(det) > 0.0) {
        return refshade_unit_or_self(n);
    }
    let dp_dy_perp = cross(py, n);
    let dp_dx_perp = cross(n, px);
    let t = dp_dy_perp * ux.x + dp_dx_perp * uy.x;
    let b = dp_dy_perp * ux.y + dp_dx_perp * uy.y;
    let scale2 = max(dot(t, t), dot(b, b));
    if !(scale2 > 0.0 && scale2 < 3.0e38) {
        return refshade_unit_or_self(n);
    }
    let inv = 1.0 / sqrt(scale2);
    let m = refshade_unpack_normal(texel, green);
    return refshade_normalize_or(t * (inv * m.x) + b * (inv * m.y) + n * m.z, refshade_unit_or_self(n));
}

// Normal perturbation with a vertex tangent and handedness w (glTF TANGENT.w): the tangent
// normalize(t m.x + w (n × t) m.y + n m.z), t = normalize(tangent − n (n·tangent)), m = 2 texel − 1  [glTF 2.0 tangent space; Mikkelsen 2008]
// made orthogonal to n, the bitangent w (n x t).
fn perturb_normal_tangent(n: vec3<f32>, tangent: vec3<f32>, w: f32, texel: vec3<f32>, green: u32) -> vec3<f32> {
    // The tangent brought to a largest component of 1, so that a short tangent nearly along
    // n keeps its residual.
    let scale = refshade_largest_abs(tangent);
    if !(scale > 0.0 && scale < 3.4028234e38) {
        return refshade_unit_or_self(n);
    }
    let t0 = tangent / scale - n * dot(n, tangent / scale);
    let len2 = dot(t0, t0);
    if !(len2 > 0.0 && len2 < 3.0e38) {
        return refshade_unit_or_self(n);
    }
    let t = t0 / sqrt(len2);
    let b = cross(n, t) * select(1.0, -1.0, w < 0.0);
    let m = refshade_unpack_normal(texel, green);
    return refshade_normalize_or(t * m.x + b * m.y + n * m.z, refshade_unit_or_self(n));
}

// The fragment-stage wrapper: perturb_normal fed by dpdx / dpdy of the fragment's world
// position and texture coordinate. Fragment shaders only.
fn fragment_perturb_normal(n: vec3<f32>, position: vec3<f32>, uv: vec2<f32>, texel: vec3<f32>, green: u32) -> vec3<f32> {
    return perturb_normal(n, dpdx(position), dpdy(position), dpdx(uv), dpdy(uv), texel, green);
}
