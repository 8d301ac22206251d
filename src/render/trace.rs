//! The per-pixel model, generic so that `f64` gives the reference render: rays, sphere
//! intersections, bilinear reads, shading and blending.

use core::f64::consts::PI;

use super::*;
use crate::blend::{blend_over, blend_over_alpha};
use crate::ibl::{dfg_lut_uv, roughness_to_lod, sh9_irradiance};
use crate::light::PunctualLight;
use crate::material::{
    metallic_roughness_from_packed, resolve_material, MaterialFactors, MaterialTexels,
};
use crate::normal::perturb_normal;
use crate::real::{Real, Vector2, Vector3};
use crate::shade::{
    anisotropic_bent_normal, display_color, has_sheen, shade_fragment, shade_lights, IndirectLight,
};
use crate::transmission::refraction_direction;

#[inline]
fn v3<T: Real>(a: [f32; 3]) -> T::Vec3 {
    T::Vec3::new(
        T::lit(f64::from(a[0])),
        T::lit(f64::from(a[1])),
        T::lit(f64::from(a[2])),
    )
}

#[inline]
fn lerp<T: Real>(a: T, b: T, t: T) -> T {
    a + (b - a) * t
}

#[inline]
fn lerp_n<T: Real, const N: usize>(a: [T; N], b: [T; N], t: T) -> [T; N] {
    core::array::from_fn(|c| lerp(a[c], b[c], t))
}

/// How a grid extends past its edges along one axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Edge {
    /// Wrap around (textures across and down, environments across).
    Repeat,
    /// Clamp to the edge texel (environments at the poles, the LUT).
    Clamp,
}

/// Bilinear read of a row-major `width` × `height` grid at `uv` (texel centres at
/// (i + 0.5) / n), each axis extended by its [`Edge`]; `fetch` returns texel `y · width + x`.
/// The one reader of textures, environment levels and the LUT, as `refshade_bilinear` is on
/// the GPU.
#[inline]
fn bilinear<T: Real, const N: usize>(
    fetch: impl Fn(usize) -> [f32; N],
    width: usize,
    height: usize,
    uv: T::Vec2,
    edges: [Edge; 2],
) -> [T; N] {
    let coordinate = |u: T, n: usize, edge: Edge| {
        let f = u * T::from_u32(n as u32) - T::lit(0.5);
        match edge {
            Edge::Repeat => f,
            Edge::Clamp => f.clamp_to(T::ZERO, T::from_u32(n as u32 - 1)),
        }
    };
    let fx = coordinate(uv.x(), width, edges[0]);
    let fy = coordinate(uv.y(), height, edges[1]);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let (xi, yi) = (x0.to_f64() as i64, y0.to_f64() as i64);
    let index = |i: i64, n: usize, edge: Edge| match edge {
        Edge::Repeat => i.rem_euclid(n as i64) as usize,
        Edge::Clamp => i.clamp(0, n as i64 - 1) as usize,
    };
    let tap = |x: i64, y: i64| {
        fetch(index(y, height, edges[1]) * width + index(x, width, edges[0]))
            .map(|c| T::lit(f64::from(c)))
    };
    let top = lerp_n(tap(xi, yi), tap(xi + 1, yi), tx);
    let bottom = lerp_n(tap(xi, yi + 1), tap(xi + 1, yi + 1), tx);
    lerp_n(top, bottom, ty)
}

/// A texture read with repeat in both directions.
#[inline]
fn sample_texture<T: Real>(t: &Texture, uv: T::Vec2) -> [T; 4] {
    bilinear(|i| t.texels[i], t.width, t.height, uv, [Edge::Repeat; 2])
}

/// atan(a) for a ∈ [0, 1], |error| ≤ 2e-8 [Abramowitz and Stegun 1964, 4.4.49]. Written out
/// with + and × so that the CPU and every GPU compute the same thing: WGSL bounds no GPU's
/// atan2 or acos, and texture coordinates derived from them must agree to a fraction of a
/// texel (docs/pipeline.md).
#[inline]
fn atan_unit<T: Real>(a: T) -> T {
    const C: [f64; 8] = [
        0.0028662257,
        -0.0161657367,
        0.0429096138,
        -0.0752896400,
        0.1065626393,
        -0.1420889944,
        0.1999355085,
        -0.3333314528,
    ];
    let s = a * a;
    let mut p = T::lit(C[0]);
    for c in &C[1..] {
        p = p * s + T::lit(*c);
    }
    a + a * (s * p)
}

/// atan2(y, x) in [−π, π] from [`atan_unit`] by octant; 0 for (0, 0).
#[inline]
fn atan2_poly<T: Real>(y: T, x: T) -> T {
    let (ax, ay) = (x.max(-x), y.max(-y));
    let hi = ax.max(ay);
    let a = if hi > T::ZERO {
        ax.min(ay) / hi
    } else {
        T::ZERO
    };
    let mut r = atan_unit(a);
    if ay > ax {
        r = T::lit(PI / 2.0) - r;
    }
    if x < T::ZERO {
        r = T::PI - r;
    }
    if y < T::ZERO {
        -r
    } else {
        r
    }
}

/// acos(x) = atan2(√((1 − x)(1 + x)), x), x clamped to [−1, 1].
#[inline]
fn acos_poly<T: Real>(x: T) -> T {
    let x = x.clamp_to(-T::ONE, T::ONE);
    atan2_poly(((T::ONE - x) * (T::ONE + x)).sqrt(), x)
}

/// Equirectangular coordinates of a unit direction (as [`Equirect::coordinates`]).
#[inline]
fn equirect_uv<T: Real>(d: T::Vec3) -> T::Vec2 {
    let two_pi = T::lit(2.0 * PI);
    T::Vec2::new(
        T::lit(0.5) + atan2_poly(d.x(), -d.z()) / two_pi,
        acos_poly(d.y()) / T::PI,
    )
}

/// One environment level towards the unit direction `d`: wrapped across, clamped at the poles.
#[inline]
fn sample_level<T: Real>(env: &Environment, level: usize, d: T::Vec3) -> [T; 4] {
    let l = env.levels[level];
    bilinear(
        |i| env.texels[l.offset + i],
        l.width,
        l.height,
        equirect_uv::<T>(d),
        [Edge::Repeat, Edge::Clamp],
    )
}

/// The environment towards `d` at a fractional level, linear between the two levels.
#[inline]
fn sample_environment<T: Real>(env: &Environment, d: T::Vec3, lod: T) -> T::Vec3 {
    let top = env.levels.len() - 1;
    let lod = lod.clamp_to(T::ZERO, T::from_u32(top as u32));
    let lo = lod.floor();
    let lo_index = (lo.to_f64() as usize).min(top);
    let hi_index = (lo_index + 1).min(top);
    let c = lerp_n(
        sample_level(env, lo_index, d),
        sample_level(env, hi_index, d),
        lod - lo,
    );
    T::Vec3::new(c[0], c[1], c[2])
}

/// The LUT's (scale, bias) at `uv`, bilinear with clamp to edge.
#[inline]
fn sample_lut<T: Real>(env: &Environment, uv: T::Vec2) -> T::Vec2 {
    let n = env.lut_size;
    let c = bilinear(|i| env.lut[i], n, n, uv, [Edge::Clamp; 2]);
    T::Vec2::new(c[0], c[1])
}

/// The unit ray direction through the continuous pixel position (px, py).
#[inline]
fn ray_direction<T: Real>(view: &View, px: T, py: T) -> T::Vec3 {
    let two = T::lit(2.0);
    let sx = two * px / T::from_u32(view.width) - T::ONE;
    let sy = T::ONE - two * py / T::from_u32(view.height);
    (v3::<T>(view.forward) + v3::<T>(view.right) * sx + v3::<T>(view.up) * sy)
        .normalize_or(v3::<T>(view.forward))
}

/// The nearest front-facing hit of the ray (o, d) (d unit) with a sphere: t > 0, or none.
///
/// The discriminant is r² − |oc − (oc·d) d|², the squared half-chord from the ray's closest
/// approach [Haines et al. 2019, Ray Tracing Gems ch. 7], not b² − (|oc|² − r²): near the
/// silhouette the latter cancels (b² ≈ |oc|² ≈ 100 here), so rounding, or a GPU compiler's
/// fused multiply-add, could flip a pixel between hit and miss.
#[inline]
fn intersect<T: Real>(o: T::Vec3, d: T::Vec3, center: T::Vec3, radius: T) -> Option<T> {
    let oc = o - center;
    let b = oc.dot(d);
    let perp = oc - d * b;
    let disc = radius * radius - perp.dot(perp);
    if disc.is_nan() || disc < T::ZERO {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > T::lit(1e-4)).then_some(t)
}

/// The offset from `p` to where the ray (o, d) meets the tangent plane at p (normal n): the
/// surface's screen-space derivative for a neighbouring pixel's ray [Igehy 1999]; zero at the
/// silhouette, where the plane is edge-on.
#[inline]
fn tangent_plane_offset<T: Real>(o: T::Vec3, d: T::Vec3, p: T::Vec3, n: T::Vec3) -> T::Vec3 {
    let den = d.dot(n);
    if den.is_nan() || den.max(-den) < T::lit(1e-6) {
        return T::Vec3::splat(T::ZERO);
    }
    let t = (p - o).dot(n) / den;
    o + d * t - p
}

/// The change of the sphere's (u, v) for a change `dq` of its unit normal q.
#[inline]
fn uv_differential<T: Real>(q: T::Vec3, dq: T::Vec3) -> T::Vec2 {
    let s2 = (q.x() * q.x() + q.z() * q.z()).max(T::lit(1e-8));
    T::Vec2::new(
        (q.x() * dq.z() - q.z() * dq.x()) / (T::lit(2.0 * PI) * s2),
        -dq.y() / (T::PI * s2.sqrt()),
    )
}

/// A render's scene data converted to `T` once.
struct Prepared<'a, T: Real> {
    scene: &'a Scene,
    env: &'a Environment,
    view: View,
    order: Vec<usize>,
    lights: Vec<PunctualLight<T>>,
    sh9: [T::Vec3; 9],
}

fn light_to<T: Real>(l: &PunctualLight<f32>) -> PunctualLight<T> {
    let s = |x: f32| T::lit(f64::from(x));
    let v = |a: glam::Vec3| v3::<T>(a.to_array());
    PunctualLight {
        position: v(l.position),
        kind: l.kind,
        direction: v(l.direction),
        range: s(l.range),
        color: v(l.color),
        intensity: s(l.intensity),
        cos_outer: s(l.cos_outer),
        cos_inner: s(l.cos_inner),
    }
}

fn factors_to<T: Real>(f: &MaterialFactors<f32>) -> MaterialFactors<T> {
    let s = |x: f32| T::lit(f64::from(x));
    let v = |a: glam::Vec3| v3::<T>(a.to_array());
    MaterialFactors {
        base_color: v(f.base_color),
        base_alpha: s(f.base_alpha),
        emissive: v(f.emissive),
        metallic: s(f.metallic),
        roughness: s(f.roughness),
        emissive_strength: s(f.emissive_strength),
        ior: s(f.ior),
        specular: s(f.specular),
        specular_color: v(f.specular_color),
        clearcoat: s(f.clearcoat),
        clearcoat_roughness: s(f.clearcoat_roughness),
        sheen_color: v(f.sheen_color),
        sheen_roughness: s(f.sheen_roughness),
        anisotropy_strength: s(f.anisotropy_strength),
        anisotropy_rotation: s(f.anisotropy_rotation),
        iridescence: s(f.iridescence),
        iridescence_ior: s(f.iridescence_ior),
        iridescence_thickness_min: s(f.iridescence_thickness_min),
        iridescence_thickness_max: s(f.iridescence_thickness_max),
        transmission: s(f.transmission),
        thickness: s(f.thickness),
        attenuation_distance: s(f.attenuation_distance),
        attenuation_color: v(f.attenuation_color),
    }
}

/// The sheen table's E at (n·v, r_s), bilinear with clamp to edge.
#[inline]
fn sample_sheen<T: Real>(env: &Environment, n_dot_v: T, sheen_roughness: T) -> T {
    let n = env.sheen_lut_size;
    let uv = dfg_lut_uv(n_dot_v, crate::real::Roughness(sheen_roughness));
    bilinear(|i| [env.sheen_lut[i]], n, n, uv, [Edge::Clamp; 2])[0]
}

/// The lod of the prefiltered levels for a perceptual roughness, clamped as the shading
/// functions clamp it.
#[inline]
fn lod_of<T: Real>(env: &Environment, roughness: T) -> (T, T) {
    let r = roughness.clamp_to(T::lit(crate::brdf::MIN_SHADE_ROUGHNESS), T::ONE);
    (
        r,
        roughness_to_lod(crate::real::Roughness(r), env.levels.len() as u32),
    )
}

/// reflect(−v, n) = 2 (n·v) n − v, unit.
#[inline]
fn reflect_view<T: Real>(n: T::Vec3, v: T::Vec3) -> T::Vec3 {
    (n * (T::lit(2.0) * n.dot(v)) - v).normalize_or(n)
}

/// Shades the hit of the ray through pixel (x, y) with sphere `s` at distance t.
fn shade_hit<T: Real>(p: &Prepared<T>, s: &Sphere, x: T, y: T, d: T::Vec3, t: T) -> [T; 4] {
    let o = v3::<T>(p.view.eye);
    let center = v3::<T>(s.center);
    let radius = T::lit(f64::from(s.radius));
    let position = o + d * t;
    let n = (position - center).normalize_or(d * -T::ONE);
    let scale = T::Vec2::new(
        T::lit(f64::from(s.uv_scale[0])),
        T::lit(f64::from(s.uv_scale[1])),
    );
    let uv0 = equirect_uv::<T>(n);
    let uv = T::Vec2::new(uv0.x() * scale.x(), uv0.y() * scale.y());
    let half = T::lit(0.5);
    let dp_dx = tangent_plane_offset::<T>(
        o,
        ray_direction::<T>(&p.view, x + half + T::ONE, y + half),
        position,
        n,
    );
    let dp_dy = tangent_plane_offset::<T>(
        o,
        ray_direction::<T>(&p.view, x + half, y + half + T::ONE),
        position,
        n,
    );
    let duv = |dp: T::Vec3| {
        let g = uv_differential::<T>(n, dp / radius);
        T::Vec2::new(g.x() * scale.x(), g.y() * scale.y())
    };
    let slots = s.maps.slots();
    let texel = |slot: usize| match slots[slot] {
        Some(i) => sample_texture::<T>(&p.scene.textures[i], uv),
        None => NEUTRAL_TEXELS[slot].map(|c| T::lit(f64::from(c))),
    };
    let rgb = |t: [T; 4]| T::Vec3::new(t[0], t[1], t[2]);
    let base = texel(0);
    let mr = texel(1);
    let mr = metallic_roughness_from_packed::<T>(rgb(mr));
    let normal = texel(2);
    let (clearcoat, sheen, specular) = (texel(8), texel(9), texel(10));
    let (transmission, iridescence) = (texel(11), texel(12));
    let texels = MaterialTexels {
        base_color: rgb(base),
        base_alpha: base[3],
        metallic: mr.x() * texel(6)[0],
        roughness: mr.y() * texel(7)[0],
        emissive: rgb(texel(3)),
        occlusion: texel(4)[0],
        opacity: texel(5)[0],
        specular: specular[3],
        specular_color: rgb(specular),
        clearcoat: clearcoat[0],
        clearcoat_roughness: clearcoat[1],
        sheen_color: rgb(sheen),
        sheen_roughness: sheen[3],
        anisotropy: rgb(texel(13)),
        iridescence: iridescence[0],
        iridescence_thickness: iridescence[1],
        transmission: transmission[0],
        thickness: transmission[1],
    };
    let options = &p.scene.options;
    let mut surface = resolve_material(&factors_to::<T>(&s.factors), &texels, options.transfer);
    // The coat keeps the geometric normal (glTF's coat without its own normal map), and the
    // tangent runs along increasing u, the sphere's azimuth: ∂(x, z)/∂φ ∝ (−z, x).
    surface.clearcoat_normal = n;
    surface.tangent = T::Vec3::new(-n.z(), T::ZERO, n.x());
    let n = perturb_normal::<T>(
        n,
        dp_dx,
        dp_dy,
        duv(dp_dx),
        duv(dp_dy),
        rgb(normal),
        p.scene.green,
    );
    let v = d * -T::ONE;
    let (r, lod) = lod_of(p.env, surface.roughness);
    let bent = anisotropic_bent_normal(&surface, n, v);
    let n_dot_v = n
        .dot(v)
        .clamp_to(T::lit(crate::brdf::MIN_SHADE_N_DOT_V), T::ONE);
    let c = &p.sh9;
    let mut indirect = IndirectLight::new(
        sample_environment::<T>(p.env, reflect_view::<T>(bent, v), lod),
        sh9_irradiance::<T>(n, c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]),
        sample_lut::<T>(p.env, dfg_lut_uv(n_dot_v, crate::real::Roughness(r))),
    );
    if surface.clearcoat > T::ZERO {
        let n_c = surface.clearcoat_normal;
        let (r_c, lod_c) = lod_of(p.env, surface.clearcoat_roughness);
        let n_c_dot_v = n_c
            .dot(v)
            .clamp_to(T::lit(crate::brdf::MIN_SHADE_N_DOT_V), T::ONE);
        indirect.clearcoat_prefiltered =
            sample_environment::<T>(p.env, reflect_view::<T>(n_c, v), lod_c);
        indirect.clearcoat_dfg =
            sample_lut::<T>(p.env, dfg_lut_uv(n_c_dot_v, crate::real::Roughness(r_c)));
    }
    let sheen_v = if has_sheen(&surface) {
        let (_, lod_s) = lod_of(p.env, surface.sheen_roughness);
        indirect.sheen_prefiltered = sample_environment::<T>(p.env, reflect_view::<T>(n, v), lod_s);
        indirect.sheen_albedo = sample_sheen(p.env, n_dot_v, surface.sheen_roughness);
        indirect.sheen_albedo
    } else {
        T::ZERO
    };
    if surface.transmission > T::ZERO {
        // Through a volume the ray refracts on entry; a thin wall lets it go straight on.
        let through = if surface.thickness > T::ZERO {
            refraction_direction(v, n, T::ONE / surface.ior).normalize_or(d)
        } else {
            d
        };
        let narrowed = surface.roughness * (T::lit(2.0) * surface.ior - T::lit(2.0)).saturate();
        let (_, lod_t) = lod_of(p.env, narrowed);
        indirect.transmitted = sample_environment::<T>(p.env, through, lod_t);
    }
    let direct = shade_lights(
        &surface,
        n,
        v,
        position,
        &p.lights,
        options.transfer,
        sheen_v,
        |n_dot_l| sample_sheen(p.env, n_dot_l, surface.sheen_roughness),
    );
    let f = shade_fragment(&surface, n, v, &indirect, direct, options);
    [f.color.x(), f.color.y(), f.color.z(), f.alpha]
}

/// Pixel (x, y): the sky, the nearest opaque hit over it, then the transparent hits in front
/// of that, in draw order, each blended over.
fn pixel<T: Real>(p: &Prepared<T>, x: usize, y: usize) -> [T; 4] {
    let (xf, yf) = (T::from_u32(x as u32), T::from_u32(y as u32));
    let half = T::lit(0.5);
    let d = ray_direction::<T>(&p.view, xf + half, yf + half);
    let o = v3::<T>(p.view.eye);
    let hit = |s: &Sphere| intersect::<T>(o, d, v3::<T>(s.center), T::lit(f64::from(s.radius)));
    let mut depth = T::lit(1e30);
    let mut nearest = None;
    for &i in &p.order {
        let s = &p.scene.spheres[i];
        if s.transparent {
            continue;
        }
        if let Some(t) = hit(s).filter(|t| *t < depth) {
            depth = t;
            nearest = Some(i);
        }
    }
    // The sky only where no opaque sphere covers it.
    let mut color = match nearest {
        Some(i) => {
            let c = shade_hit(p, &p.scene.spheres[i], xf, yf, d, depth);
            T::Vec3::new(c[0], c[1], c[2])
        }
        None => {
            let options = &p.scene.options;
            let sky = sample_environment::<T>(p.env, d, T::ZERO);
            display_color::<T>(sky, options.tonemap, options.output)
        }
    };
    let mut alpha = T::ONE;
    for &i in &p.order {
        let s = &p.scene.spheres[i];
        if !s.transparent {
            continue;
        }
        if let Some(t) = hit(s).filter(|t| *t < depth) {
            let c = shade_hit(p, s, xf, yf, d, t);
            color = blend_over::<T>(T::Vec3::new(c[0], c[1], c[2]), c[3], color);
            alpha = blend_over_alpha(c[3], alpha);
        }
    }
    [color.x(), color.y(), color.z(), alpha]
}

/// Renders `scene` on the CPU in precision `T` (`f32` to compare with a GPU, `f64` as the
/// reference), on every core.
pub fn render_cpu<T: Real>(
    scene: &Scene,
    env: &Environment,
    width: usize,
    height: usize,
) -> Result<Image, RenderError> {
    validate(scene, env, width, height)?;
    let prepared = Prepared::<T> {
        scene,
        env,
        view: View::new(&scene.camera, width as u32, height as u32),
        order: scene_draw_order(scene),
        lights: scene
            .lights
            .iter()
            .take(crate::light::MAX_LIGHTS)
            .map(light_to::<T>)
            .collect(),
        sh9: env.sh9.map(v3::<T>),
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // Bands of a few rows dealt out in turn, so that every thread gets its share of the
    // spheres and of the cheap sky.
    const BAND_ROWS: usize = 4;
    let mut pixels = vec![[0.0f64; 4]; width * height];
    // (band index, its pixels), per thread.
    type Band<'a> = (usize, &'a mut [[f64; 4]]);
    let mut work: Vec<Vec<Band>> = (0..threads).map(|_| Vec::new()).collect();
    for (band, out) in pixels.chunks_mut(BAND_ROWS * width).enumerate() {
        work[band % threads].push((band, out));
    }
    std::thread::scope(|scope| {
        for bands in work {
            let prepared = &prepared;
            scope.spawn(move || {
                for (band, out) in bands {
                    for (k, px) in out.iter_mut().enumerate() {
                        let (x, y) = (k % width, band * BAND_ROWS + k / width);
                        *px = pixel(prepared, x, y).map(T::to_f64);
                    }
                }
            });
        }
    });
    Ok(Image {
        width,
        height,
        pixels,
    })
}
