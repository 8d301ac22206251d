// refshade ibl.wgsl: split-sum image-based lighting. Twin of src/ibl.rs. Needs brdf.wgsl.

// The codes of the `model` argument of dfg.
const DFG_MODEL_SCHLICK_GGX: u32 = 0u;
const DFG_MODEL_HEIGHT_CORRELATED: u32 = 1u;
// Terms per partial sum in dfg.
const DFG_SUM_BLOCK: u32 = 256u;

// Hammersley point [Hammersley 1964; Dammertz 2012]: (i / n, radical inverse of i); n = 0 as 1.
fn hammersley(i: u32, n: u32) -> vec2<f32> {
    let radical_inverse = f32(reverseBits(i)) * 2.3283064365386963e-10;
    return vec2<f32>(f32(i) / f32(max(n, 1u)), radical_inverse);
}

// GGX half vector in tangent space [Walter et al. 2007; Karis 2013]:
// phi = 2 pi xi.x, cos^2 theta = (1 - xi.y) / (1 + (alpha^2 - 1) xi.y), density D(h) (n.h).
fn importance_sample_ggx(xi: vec2<f32>, alpha: f32) -> vec3<f32> {
    let a = clamp(alpha, REFSHADE_ALPHA_FLOOR, 1.0);
    let a2 = a * a;
    let u = saturate(xi.x);
    let w = saturate(xi.y);
    let phi = (2.0 * REFSHADE_PI) * u;
    let denom = (1.0 - w) + a2 * w;
    let cos_theta = sqrt((1.0 - w) / denom);
    // sin theta from its own closed form keeps the tiny angles of small alpha.
    let sin_theta = sqrt(a2 * w / denom);
    return vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// Split-sum DFG term (scale, bias), E_spec = f0 scale + bias [Karis 2013]:
// the integral of ((1 - Fc), Fc) f/F cos(theta_l), Fc = (1 - v.h)^5, by GGX importance
// sampling at the Hammersley set. model: DFG_MODEL_SCHLICK_GGX or DFG_MODEL_HEIGHT_CORRELATED.
fn dfg(n_dot_v: f32, roughness: f32, model: u32, samples: u32) -> vec2<f32> {
    let nv = clamp(n_dot_v, REFSHADE_MIN_SHADE_N_DOT_V, 1.0);
    let r = saturate(roughness);
    let alpha = r * r;
    let k = k_ibl(r);
    let v = vec3<f32>(sqrt((1.0 - nv) * (1.0 + nv)), 0.0, nv);
    let n = max(samples, 1u);
    var scale = 0.0;
    var bias = 0.0;
    // Blocked summation (partial sums of DFG_SUM_BLOCK terms) keeps the f32 rounding error
    // near (block + n / block) eps rather than n eps.
    for (var first = 0u; first < n; first += DFG_SUM_BLOCK) {
        var block_scale = 0.0;
        var block_bias = 0.0;
        let last = min(n, first + DFG_SUM_BLOCK);
        for (var i = first; i < last; i++) {
            let h = importance_sample_ggx(hammersley(i, n), alpha);
            let v_dot_h = saturate(dot(v, h));
            let l = h * (2.0 * v_dot_h) - v;
            let n_dot_l = l.z;
            let n_dot_h = h.z;
            if n_dot_l > 0.0 && n_dot_h > 0.0 {
                // f/F cos(theta_l) / pdf(l), pdf(l) = D (n.h) / (4 v.h).
                var weight: f32;
                if model == DFG_MODEL_SCHLICK_GGX {
                    weight = g_smith_schlick_ggx(nv, n_dot_l, k) * v_dot_h / (n_dot_h * nv);
                } else {
                    weight = 4.0 * v_smith_ggx_correlated(nv, n_dot_l, alpha) * n_dot_l * v_dot_h / n_dot_h;
                }
                let fc = refshade_pow5(1.0 - v_dot_h);
                block_scale += (1.0 - fc) * weight;
                block_bias += fc * weight;
            }
        }
        scale += block_scale;
        bias += block_bias;
    }
    return vec2<f32>(scale, bias) / f32(n);
}
