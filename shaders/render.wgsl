// refshade render.wgsl: the analytic-scene renderer of `refshade render --gpu`. Twin of
// src/render.rs. Not a library module (it declares bindings and an entry point): it is
// composed after shade.wgsl and blend.wgsl and calls them as any renderer would. Every
// texture read is bilinear written out as a + (b - a) t, as on the CPU.

struct Frame {
    eye: vec3<f32>,
    width: u32,
    forward: vec3<f32>,
    height: u32,
    right: vec3<f32>,          // scaled by tan(fov / 2) aspect
    object_count: u32,
    up: vec3<f32>,             // scaled by tan(fov / 2)
    level_count: u32,
    options: ShadeOptions,
    first_env_grid: u32,       // the environment's levels, then the LUT, follow the textures
    green: u32,
    _pad0: u32,
    _pad1: u32,
    sh: array<vec4<f32>, 9>,   // SH9 radiance coefficients, xyz
}

// A sphere; maps0 = (base colour, packed metallic-roughness, normal, emissive), maps1 =
// (occlusion, opacity, metallic, roughness), maps2 = (clear coat, sheen, specular,
// transmission), maps3 = (iridescence, anisotropy, -, -): texture indices, -1 for a missing map.
struct Object {
    center: vec3<f32>,
    radius: f32,
    factors: MaterialFactors,
    maps0: vec4<i32>,
    maps1: vec4<i32>,
    maps2: vec4<i32>,
    maps3: vec4<i32>,
    uv_scale: vec2<f32>,
    transparent: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> lights: LightList;
@group(0) @binding(2) var<storage, read> objects: array<Object>;
// Every grid the kernel reads, in one buffer: the material textures, then the environment's
// levels, then the LUT (scale, bias, 0, 0). grids[g] = (offset, width, height, edges), edges
// bit 0 clamping x and bit 1 clamping y (otherwise the axis repeats).
@group(0) @binding(3) var<storage, read> texels: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> grids: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read_write> pixels: array<vec4<f32>>;

const REFSHADE_TWO_PI: f32 = 6.283185307179586;

// The most transparent objects a scene may hold (render::MAX_TRANSPARENT).
const REFSHADE_MAX_TRANSPARENT: u32 = 8u;

fn refshade_lerp4(a: vec4<f32>, b: vec4<f32>, t: f32) -> vec4<f32> {
    return a + (b - a) * t;
}

// A tap index along an axis of n texels: clamped to the edge, or repeated.
fn refshade_edge(i: i32, n: i32, clamp_axis: bool) -> i32 {
    return select(((i % n) + n) % n, clamp(i, 0, n - 1), clamp_axis);
}

// Bilinear read of grid g at uv (texel centres at (i + 0.5) / n), each axis clamped or
// repeated by the grid's edges: the one reader of textures, environment levels and the LUT.
fn refshade_bilinear(g: u32, uv: vec2<f32>) -> vec4<f32> {
    let info = grids[g];
    let w = i32(info.y);
    let h = i32(info.z);
    let clamp_x = (info.w & 1u) != 0u;
    let clamp_y = (info.w & 2u) != 0u;
    var fx = uv.x * f32(info.y) - 0.5;
    var fy = uv.y * f32(info.z) - 0.5;
    if clamp_x {
        fx = clamp(fx, 0.0, f32(info.y - 1u));
    }
    if clamp_y {
        fy = clamp(fy, 0.0, f32(info.z - 1u));
    }
    let x0 = floor(fx);
    let y0 = floor(fy);
    let tx = fx - x0;
    let ty = fy - y0;
    let xa = refshade_edge(i32(x0), w, clamp_x);
    let xb = refshade_edge(i32(x0) + 1, w, clamp_x);
    let ya = u32(refshade_edge(i32(y0), h, clamp_y) * w);
    let yb = u32(refshade_edge(i32(y0) + 1, h, clamp_y) * w);
    let top = refshade_lerp4(texels[info.x + ya + u32(xa)], texels[info.x + ya + u32(xb)], tx);
    let bottom = refshade_lerp4(texels[info.x + yb + u32(xa)], texels[info.x + yb + u32(xb)], tx);
    return refshade_lerp4(top, bottom, ty);
}

// atan(a) for a in [0, 1], |error| <= 2e-8 [Abramowitz and Stegun 1964, 4.4.49], written
// out so that every GPU computes what the CPU does (built-in acos may be off by 5e-5).
fn refshade_atan_unit(a: f32) -> f32 {
    let s = a * a;
    var p = 0.0028662257;
    p = p * s - 0.0161657367;
    p = p * s + 0.0429096138;
    p = p * s - 0.0752896400;
    p = p * s + 0.1065626393;
    p = p * s - 0.1420889944;
    p = p * s + 0.1999355085;
    p = p * s - 0.3333314528;
    return a + a * (s * p);
}

// atan2(y, x) by octant from refshade_atan_unit; 0 for (0, 0).
fn refshade_atan2(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let hi = max(ax, ay);
    let a = select(0.0, min(ax, ay) / hi, hi > 0.0);
    var r = refshade_atan_unit(a);
    if ay > ax {
        r = REFSHADE_PI / 2.0 - r;
    }
    if x < 0.0 {
        r = REFSHADE_PI - r;
    }
    return select(r, -r, y < 0.0);
}

fn refshade_acos(x: f32) -> f32 {
    let c = clamp(x, -1.0, 1.0);
    return refshade_atan2(sqrt((1.0 - c) * (1.0 + c)), c);
}

// Equirectangular coordinates of a unit direction: u = 0.5 + atan2(x, -z) / 2pi, v = acos(y) / pi.
fn refshade_equirect_uv(d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(0.5 + refshade_atan2(d.x, -d.z) / REFSHADE_TWO_PI, refshade_acos(d.y) / REFSHADE_PI);
}

fn refshade_sample_level(level: u32, d: vec3<f32>) -> vec4<f32> {
    return refshade_bilinear(frame.first_env_grid + level, refshade_equirect_uv(d));
}

// The environment at a fractional level, linear between two levels.
fn refshade_sample_environment(d: vec3<f32>, lod: f32) -> vec3<f32> {
    let top = frame.level_count - 1u;
    let l = clamp(lod, 0.0, f32(top));
    let lo = floor(l);
    let lo_index = min(u32(lo), top);
    let hi_index = min(lo_index + 1u, top);
    return refshade_lerp4(refshade_sample_level(lo_index, d), refshade_sample_level(hi_index, d), l - lo).xyz;
}

// The DFG LUT, bilinear with clamp to edge: the grid after the environment's levels.
fn refshade_sample_lut(uv: vec2<f32>) -> vec2<f32> {
    return refshade_bilinear(frame.first_env_grid + frame.level_count, uv).xy;
}

// The sheen table's E at (n.v, r_s): the grid after the LUT.
fn refshade_sample_sheen(n_dot_v: f32, sheen_roughness: f32) -> f32 {
    return refshade_bilinear(frame.first_env_grid + frame.level_count + 1u, dfg_lut_uv(n_dot_v, sheen_roughness)).x;
}

// The roughness clamped as the shading functions clamp it.
fn refshade_shade_roughness(r: f32) -> f32 {
    return clamp(r, REFSHADE_MIN_SHADE_ROUGHNESS, 1.0);
}

// reflect(-v, n), unit.
fn refshade_reflect_view(n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    return refshade_normalize_or(n * (2.0 * dot(n, v)) - v, n);
}

// The unit ray direction through the continuous pixel position (px, py).
fn refshade_ray_direction(px: f32, py: f32) -> vec3<f32> {
    let sx = 2.0 * px / f32(frame.width) - 1.0;
    let sy = 1.0 - 2.0 * py / f32(frame.height);
    return refshade_normalize_or(frame.forward + frame.right * sx + frame.up * sy, frame.forward);
}

// The nearest front-facing hit t > 1e-4 of a ray with a sphere, or -1. The discriminant is
// r^2 - |oc - (oc.d) d|^2 [Haines et al. 2019], which does not cancel at the silhouette as
// b^2 - (|oc|^2 - r^2) does, so that rounding or fused multiply-adds do not flip pixels.
fn refshade_intersect(o: vec3<f32>, d: vec3<f32>, center: vec3<f32>, radius: f32) -> f32 {
    let oc = o - center;
    let b = dot(oc, d);
    let perp = oc - d * b;
    let disc = radius * radius - dot(perp, perp);
    if !(disc >= 0.0) {
        return -1.0;
    }
    let t = -b - sqrt(disc);
    return select(-1.0, t, t > 1e-4);
}

// Where a neighbouring pixel's ray meets the tangent plane at p, as an offset from p
// [Igehy 1999]; zero at the silhouette.
fn refshade_tangent_plane_offset(o: vec3<f32>, d: vec3<f32>, p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let den = dot(d, n);
    if !(abs(den) >= 1e-6) {
        return vec3<f32>(0.0);
    }
    let t = dot(p - o, n) / den;
    return o + d * t - p;
}

// The change of the sphere's (u, v) for a change dq of its unit normal q.
fn refshade_uv_differential(q: vec3<f32>, dq: vec3<f32>) -> vec2<f32> {
    let s2 = max(q.x * q.x + q.z * q.z, 1e-8);
    return vec2<f32>((q.x * dq.z - q.z * dq.x) / (REFSHADE_TWO_PI * s2), -dq.y / (REFSHADE_PI * sqrt(s2)));
}

// A map slot: its texture at uv, or the neutral texel when it is missing.
fn refshade_map(index: i32, uv: vec2<f32>, neutral: vec4<f32>) -> vec4<f32> {
    if index < 0 {
        return neutral;
    }
    return refshade_bilinear(u32(index), uv);
}

fn refshade_shade_hit(s: Object, x: f32, y: f32, d: vec3<f32>, t: f32) -> vec4<f32> {
    let o = frame.eye;
    let position = o + d * t;
    let n0 = refshade_normalize_or(position - s.center, -d);
    let uv0 = refshade_equirect_uv(n0);
    let uv = vec2<f32>(uv0.x * s.uv_scale.x, uv0.y * s.uv_scale.y);
    let dp_dx = refshade_tangent_plane_offset(o, refshade_ray_direction(x + 0.5 + 1.0, y + 0.5), position, n0);
    let dp_dy = refshade_tangent_plane_offset(o, refshade_ray_direction(x + 0.5, y + 0.5 + 1.0), position, n0);
    let gx = refshade_uv_differential(n0, dp_dx / s.radius);
    let gy = refshade_uv_differential(n0, dp_dy / s.radius);
    let duv_dx = vec2<f32>(gx.x * s.uv_scale.x, gx.y * s.uv_scale.y);
    let duv_dy = vec2<f32>(gy.x * s.uv_scale.x, gy.y * s.uv_scale.y);
    let white = vec4<f32>(1.0);
    let base = refshade_map(s.maps0.x, uv, white);
    let mr = metallic_roughness_from_packed(refshade_map(s.maps0.y, uv, white).xyz);
    let normal = refshade_map(s.maps0.z, uv, vec4<f32>(0.5, 0.5, 1.0, 1.0));
    let emissive = refshade_map(s.maps0.w, uv, white);
    // Every map multiplies: the packed map's B and G by the separate maps' R.
    let metallic = mr.x * refshade_map(s.maps1.z, uv, white).x;
    let roughness = mr.y * refshade_map(s.maps1.w, uv, white).x;
    let coat = refshade_map(s.maps2.x, uv, white);
    let sheen = refshade_map(s.maps2.y, uv, white);
    let specular = refshade_map(s.maps2.z, uv, white);
    let transmission = refshade_map(s.maps2.w, uv, white);
    let iridescence = refshade_map(s.maps3.x, uv, white);
    let anisotropy = refshade_map(s.maps3.y, uv, vec4<f32>(1.0, 0.5, 1.0, 1.0));
    let texels = MaterialTexels(base.xyz, base.w, metallic, roughness, emissive.xyz, refshade_map(s.maps1.x, uv, white).x, refshade_map(s.maps1.y, uv, white).x,
        specular.w, specular.xyz, coat.x, coat.y, sheen.xyz, sheen.w, anisotropy.xyz, iridescence.x, iridescence.y, transmission.x, transmission.y);
    let options = frame.options;
    var surface = resolve_material(s.factors, texels, options.transfer);
    // The coat keeps the geometric normal; the tangent runs along increasing u, (-z, 0, x).
    surface.clearcoat_normal = n0;
    surface.tangent = vec3<f32>(-n0.z, 0.0, n0.x);
    let n = perturb_normal(n0, dp_dx, dp_dy, duv_dx, duv_dy, normal.xyz, frame.green);
    let v = -d;
    let r = refshade_shade_roughness(surface.roughness);
    let lod = roughness_to_lod(r, frame.level_count);
    let bent = anisotropic_bent_normal(surface, n, v);
    let n_dot_v = clamp(dot(n, v), REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let c = frame.sh;
    var indirect = indirect_light(
        refshade_sample_environment(refshade_reflect_view(bent, v), lod),
        sh9_irradiance(n, c[0].xyz, c[1].xyz, c[2].xyz, c[3].xyz, c[4].xyz, c[5].xyz, c[6].xyz, c[7].xyz, c[8].xyz),
        refshade_sample_lut(dfg_lut_uv(n_dot_v, r)),
    );
    if surface.clearcoat > 0.0 {
        let n_c = surface.clearcoat_normal;
        let r_c = refshade_shade_roughness(surface.clearcoat_roughness);
        let n_c_dot_v = clamp(dot(n_c, v), REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
        indirect.clearcoat_prefiltered = refshade_sample_environment(refshade_reflect_view(n_c, v), roughness_to_lod(r_c, frame.level_count));
        indirect.clearcoat_dfg = refshade_sample_lut(dfg_lut_uv(n_c_dot_v, r_c));
    }
    let has_sheen = dot(surface.sheen_color, surface.sheen_color) > 0.0;
    var sheen_v = 0.0;
    if has_sheen {
        let r_s = refshade_shade_roughness(surface.sheen_roughness);
        indirect.sheen_prefiltered = refshade_sample_environment(refshade_reflect_view(n, v), roughness_to_lod(r_s, frame.level_count));
        sheen_v = refshade_sample_sheen(n_dot_v, surface.sheen_roughness);
        indirect.sheen_albedo = sheen_v;
    }
    if surface.transmission > 0.0 {
        // Through a volume the ray refracts on entry; a thin wall lets it go straight on.
        var through = d;
        if surface.thickness > 0.0 {
            through = refshade_normalize_or(refraction_direction(v, n, 1.0 / surface.ior), d);
        }
        let narrowed = refshade_shade_roughness(surface.roughness * saturate(2.0 * surface.ior - 2.0));
        indirect.transmitted = refshade_sample_environment(through, roughness_to_lod(narrowed, frame.level_count));
    }
    // The one pass over the lights, leaving at the count (shade.rs's shade_lights).
    var direct = vec3<f32>(0.0);
    let count = min(lights.count, REFSHADE_MAX_LIGHTS);
    for (var i = 0u; i < count; i++) {
        let incidence = light_incidence(lights.lights[i], position, options.transfer);
        var sheen_l = 0.0;
        if has_sheen {
            sheen_l = refshade_sample_sheen(saturate(dot(n, incidence.l)), surface.sheen_roughness);
        }
        direct += shade_light(surface, n, v, incidence, vec2<f32>(sheen_v, sheen_l));
    }
    return shade_fragment(surface, n, v, indirect, direct, options);
}

// One pixel: the sky, the nearest opaque hit over it, then the transparent hits in front of
// it in draw order (the host sorts `objects`), each blended over.
@compute @workgroup_size(8, 8)
fn refshade_render(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= frame.width || id.y >= frame.height {
        return;
    }
    let x = f32(id.x);
    let y = f32(id.y);
    let d = refshade_ray_direction(x + 0.5, y + 0.5);
    let o = frame.eye;
    let options = frame.options;
    var depth = 1e30;
    var nearest = -1;
    for (var i = 0u; i < frame.object_count; i++) {
        let s = objects[i];
        if s.transparent != 0u {
            continue;
        }
        let t = refshade_intersect(o, d, s.center, s.radius);
        if t > 0.0 && t < depth {
            depth = t;
            nearest = i32(i);
        }
    }
    // The sky only where no opaque sphere covers it.
    var color: vec3<f32>;
    if nearest >= 0 {
        color = refshade_shade_hit(objects[nearest], x, y, d, depth).xyz;
    } else {
        color = display_color(refshade_sample_environment(d, 0.0), options.tonemap, options.output);
    }
    var alpha = 1.0;
    // The transparent hits in front of the opaque one, in draw order (back to front; the host
    // allows at most REFSHADE_MAX_TRANSPARENT transparent objects), shaded after the search
    // rather than inside it, where a compiler may run the call on every iteration
    // (docs/pipeline.md).
    var hit_object: array<u32, REFSHADE_MAX_TRANSPARENT>;
    var hit_t: array<f32, REFSHADE_MAX_TRANSPARENT>;
    var hits = 0u;
    for (var i = 0u; i < frame.object_count; i++) {
        let s = objects[i];
        if s.transparent == 0u {
            continue;
        }
        let t = refshade_intersect(o, d, s.center, s.radius);
        if t > 0.0 && t < depth && hits < REFSHADE_MAX_TRANSPARENT {
            hit_object[hits] = i;
            hit_t[hits] = t;
            hits += 1u;
        }
    }
    for (var k = 0u; k < hits; k++) {
        let c = refshade_shade_hit(objects[hit_object[k]], x, y, d, hit_t[k]);
        color = blend_over(c.xyz, c.w, color);
        alpha = blend_over_alpha(c.w, alpha);
    }
    pixels[id.y * frame.width + id.x] = vec4<f32>(color, alpha);
}
