// refshade prefilter.wgsl: the prefilter's GGX convolution of `refshade prefilter --gpu`.
// Twin of src/env/convolve.rs. Not a library module (it declares bindings and an entry
// point). One invocation reads the environment's mips for one output point, by the same
// traversal as the CPU: a cell is split while its angular radius exceeds REFINE times the
// larger of its distance from n and the lobe's width, and each cell weighs its mean radiance
// by the kernel's mean over it to second order.
//
// Σ_cells K(n·l_c) ΔΩ_c L_c / Σ_cells K(n·l_c) ΔΩ_c, K(μ) = μ / d², d = (1 − μ)/2 + (1 + μ) α²/2
// (D_GGX(√((1 + μ)/2)) μ / 4 without its constants)  [Karis 2013; the split sum with n = v = r]

struct Params {
    count: u32,        // output points in this dispatch
    first: u32,        // the first point's index in `points`
    top: u32,          // the mip the traversal starts from
    _pad: u32,
    alpha: f32,
    _pad1: f32,
    _pad2: f32,
    _pad3: f32,
}

// A cell is read at its centre once its angular radius is at most this fraction of the larger
// of its distance from the output direction and the lobe's width.
const REFINE: f32 = 0.5;
const STACK: u32 = 64u;

@group(0) @binding(0) var<uniform> params: Params;
// Output points: direction xyz, the solid angle of the region they stand for.
@group(0) @binding(1) var<storage, read> points: array<vec4<f32>>;
// Every mip's texels, face by face, row by row: radiance xyz.
@group(0) @binding(2) var<storage, read> texels: array<vec4<f32>>;
// Every mip's face table: (sc, tc, 1) / |(sc, tc, 1)| and the texel's solid angle.
@group(0) @binding(3) var<storage, read> tables: array<vec4<f32>>;
// Per mip: its first texel, its first table entry, its size.
@group(0) @binding(4) var<storage, read> mips: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read_write> out: array<vec4<f32>>;

// The direction on `face` of the face-coordinate direction (a, b, c): Vulkan's face table.
fn on_face(face: u32, a: f32, b: f32, c: f32) -> vec3<f32> {
    switch face {
        case 0u: { return vec3(c, -b, -a); }
        case 1u: { return vec3(-c, -b, a); }
        case 2u: { return vec3(a, c, b); }
        case 3u: { return vec3(a, -c, -b); }
        case 4u: { return vec3(a, -b, c); }
        default: { return vec3(-a, -b, -c); }
    }
}

// The kernel's mean over a cell of `solid_angle` and the output region, at μ with
// 1 − μ = `one_minus_mu` (kept apart from μ: near the peak 1 − μ is far below f32's step at 1).
// Above the horizon K + ((ΔΩ_cell + ΔΩ_out) / 24) ∇²K, ∇²K = (1 − μ²) K'' − 2μ K'; across it
// the mean of max(μ, 0) over [μ − Δ, μ + Δ] times 1/d².
fn kernel_mean(mu: f32, one_minus_mu: f32, spread: f32, solid_angle: f32, out_solid_angle: f32) -> f32 {
    let a2 = params.alpha * params.alpha;
    let d = 0.5 * one_minus_mu + 0.5 * (1.0 + mu) * a2;
    let d2 = d * d;
    if mu < spread {
        let m = mu + spread;
        return max(m * m / (4.0 * spread) / d2, 0.0);
    }
    if mu <= 0.0 {
        return 0.0;
    }
    let beta = 0.5 * (a2 - 1.0);
    let k1 = 1.0 / d2 - 2.0 * mu * beta / (d2 * d);
    let k2 = -4.0 * beta / (d2 * d) + 6.0 * mu * beta * beta / (d2 * d2);
    let lap = one_minus_mu * (1.0 + mu) * k2 - 2.0 * mu * k1;
    return max(mu / d2 + (solid_angle + out_solid_angle) / 24.0 * lap, 0.0);
}

@compute @workgroup_size(64)
fn refshade_prefilter(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.count {
        return;
    }
    let point = points[params.first + id.x];
    let n = point.xyz;
    let out_solid_angle = point.w;
    let width = 2.0 * params.alpha;
    let top = mips[params.top];
    var sum = vec3(0.0);
    var weight = 0.0;
    // Cells still to visit: (mip, face, x, y); each split pops one and pushes four, so the
    // depth stays under 1 + 3 × the top mip.
    var stack: array<vec4<u32>, STACK>;
    for (var start = 0u; start < 6u * top.z * top.z; start++) {
        let face0 = start / (top.z * top.z);
        let k0 = start % (top.z * top.z);
        stack[0] = vec4(params.top, face0, k0 % top.z, k0 / top.z);
        var depth = 1u;
        while depth > 0u {
            depth--;
            let cell = stack[depth];
            let mip = mips[cell.x];
            let size = mip.z;
            let face = cell.y;
            let k = cell.w * size + cell.z;
            let t = tables[mip.y + k];
            let l = on_face(face, t.x, t.y, t.z);
            let solid_angle = t.w;
            let mu = dot(n, l);
            let chord = length(n - l);
            let one_minus_mu = 0.5 * chord * chord;
            // The cell's angular radius is at most its half-diagonal on the face plane.
            let radius = 1.41421356 * t.z / f32(size);
            // μ's half-range over the cell and the output region as a uniform spread of
            // the same variance: (1 − μ²)(ΔΩ_cell + ΔΩ_out)/12 = Δ²/3.
            let spread = sqrt(max(one_minus_mu * (1.0 + mu), 0.0) * (solid_angle + out_solid_angle) / 4.0);
            if mu < -max(radius, spread) {
                continue;
            }
            // The CPU compares this squared with chord² = 2 − 2μ, which costs it no square
            // root; in f32 that difference cancels for small chords, so the chord is the
            // length of n − l here.
            if cell.x > 0u && radius > REFINE * max(chord, width) && depth + 4u <= STACK {
                for (var c = 0u; c < 4u; c++) {
                    stack[depth] = vec4(cell.x - 1u, face, 2u * cell.z + (c & 1u), 2u * cell.w + (c >> 1u));
                    depth++;
                }
                continue;
            }
            let w = kernel_mean(mu, one_minus_mu, spread, solid_angle, out_solid_angle) * solid_angle;
            sum += w * texels[mip.x + face * size * size + k].xyz;
            weight += w;
        }
    }
    out[id.x] = vec4(sum / max(weight, 1.17549435e-38), 0.0);
}
