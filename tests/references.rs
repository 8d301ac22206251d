//! Every catalogue function against an independent f64 transcription of docs/SPEC.md (naive
//! closed forms, a digit-loop radical inverse, the GGX CDF, quadrature for DFG), through the
//! same `Entry::eval` that `refshade eval` uses: f64 within 1e-11 relative, f32 within 2e-5
//! relative (or the catalogue's absolute bound, for results near zero).

mod common;

use std::f64::consts::PI;

use common::{d_ggx, dfg_quadrature, g1_schlick, lambda_ggx, schlick, v_correlated, Complex};
use glam::DVec3;
use refshade::catalogue::{self, Inputs, CATALOGUE};
use refshade::inputs;

type Reference = fn(&[f64], &[u32]) -> Vec<f64>;

fn v3(r: &[f64]) -> [f64; 3] {
    [r[0], r[1], r[2]]
}

fn hable(x: f64) -> f64 {
    let (a, b, c, d, e, f) = (0.15, 0.50, 0.10, 0.20, 0.02, 0.30);
    (x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f) - e / f
}

/// docs/SPEC.md's shade-level clamps: perceptual roughness >= 0.045, n·v >= 1e-4.
fn cook_torrance(f0: f64, nv: f64, nl: f64, nh: f64, vh: f64, r: f64) -> f64 {
    let (r, nv) = (r.max(0.045), nv.max(1e-4));
    let k = (r + 1.0) * (r + 1.0) / 8.0;
    d_ggx(nh, r * r) * g1_schlick(nv, k) * g1_schlick(nl, k) * schlick(f0, 1.0, vh)
        / (4.0 * nv * nl)
}

/// The Fresnel equations as Born and Wolf write them, by Snell's law through the angles:
/// r_s = (cos θ_i − η cos θ_t) / (cos θ_i + η cos θ_t), r_p = (η cos θ_i − cos θ_t) /
/// (η cos θ_i + cos θ_t), unpolarised F = (r_s² + r_p²) / 2; 1 past the critical angle.
fn dielectric_by_snell(c: f64, eta: f64) -> f64 {
    let eta = eta.clamp(1e-4, 1e4);
    let theta_i = c.acos();
    let sin_t = theta_i.sin() / eta;
    if sin_t > 1.0 {
        return 1.0;
    }
    if eta == 1.0 {
        return 0.0; // no interface (documented, also at grazing incidence)
    }
    let cos_t = sin_t.asin().cos();
    let rs = (c - eta * cos_t) / (c + eta * cos_t);
    let rp = (eta * c - cos_t) / (eta * c + cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// Wrensch's minimal AgX as his post prints it: GLSL matrices given column by column (so
/// `M · v` sums v's components against each printed triple), the log2 encoding, the sigmoid
/// in monomials, the punchy look (CDL power 1.35, saturation 1.4 about the luma before the
/// power), and the 2.2 display exponent back to linear, clamped.
fn agx_reference(rgb: [f64; 3], punchy: bool) -> [f64; 3] {
    let columns = |m: [f64; 9], v: [f64; 3]| {
        [0, 1, 2].map(|i| m[i] * v[0] + m[3 + i] * v[1] + m[6 + i] * v[2])
    };
    let inset = [
        0.842479062253094,
        0.0423282422610123,
        0.0423756549057051,
        0.0784335999999992,
        0.878468636469772,
        0.0784336,
        0.0792237451477643,
        0.0791661274605434,
        0.879142973793104,
    ];
    let outset = [
        1.19687900512017,
        -0.0528968517574562,
        -0.0529716355144438,
        -0.0980208811401368,
        1.15190312990417,
        -0.0980434501171241,
        -0.0990297440797205,
        -0.0989611768448433,
        1.15107367264116,
    ];
    let (min_ev, max_ev) = (-12.47393, 4.026069);
    let v = columns(inset, rgb.map(|x| x.clamp(0.0, 1e18)));
    let mut s = v.map(|x| {
        let t = ((x.max(1e-10).log2() - min_ev) / (max_ev - min_ev)).clamp(0.0, 1.0);
        15.5 * t.powi(6) - 40.14 * t.powi(5) + 31.96 * t.powi(4) - 6.868 * t.powi(3)
            + 0.4298 * t * t
            + 0.1191 * t
            - 0.00232
    });
    if punchy {
        let luma = 0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2];
        s = s.map(|x| luma + 1.4 * (x.max(0.0).powf(1.35) - luma));
    }
    columns(outset, s).map(|x| x.max(0.0).powf(2.2).clamp(0.0, 1.0))
}

/// Estevez and Kulla 2017's Charlie Λ as their paper tabulates it: ln Λ fitted by
/// L(x) = a / (1 + b x^c) + d x + e at r = 0 and r = 1, mixed by (1 − r)² (r = α, floored at
/// 0.045² as `d_charlie`), mirrored about x = 1/2.
fn charlie_lambda(x: f64, alpha: f64) -> f64 {
    let r = alpha.clamp(0.045 * 0.045, 1.0);
    let t = (1.0 - r).powi(2);
    let mix = |at_one: f64, at_zero: f64| at_one * (1.0 - t) + at_zero * t;
    let l = |x: f64| {
        mix(21.5473, 25.3245) / (1.0 + mix(3.82987, 3.32435) * x.powf(mix(0.19823, 0.16801)))
            + mix(-1.97760, -1.27393) * x
            + mix(-4.32054, -4.85967)
    };
    let x = x.clamp(0.0, 1.0);
    if x < 0.5 {
        l(x).exp()
    } else {
        (2.0 * l(0.5) - l(1.0 - x)).exp()
    }
}

/// The Fresnel equations with a complex index n = η + i k: w = n cos θ_t = √(n² − sin² θ_i)
/// on the branch with Re w ≥ 0 (a wave that decays into the metal), r_s = (c − w)/(c + w),
/// r_p = (n² c − w)/(n² c + w), F = (|r_s|² + |r_p|²) / 2.
fn conductor_by_complex_snell(c: f64, eta: f64, k: f64) -> f64 {
    let n = Complex(eta.clamp(1e-4, 1e4), k.clamp(0.0, 1e4));
    let n2 = n.mul(n);
    let w = n2.sub(Complex(1.0 - c * c, 0.0)).sqrt();
    let cc = Complex(c, 0.0);
    let (s_num, s_den) = (cc.sub(w), cc.add(w));
    let n2c = n2.mul(cc);
    let (p_num, p_den) = (n2c.sub(w), n2c.add(w));
    if s_den.norm2() == 0.0 {
        return 0.0; // n = 1 at grazing incidence: no interface (documented)
    }
    0.5 * (s_num.norm2() / s_den.norm2() + p_num.norm2() / p_den.norm2())
}

/// KHR_materials_iridescence's `evalSensitivity` as the extension prints it: the phase
/// 2π · OPD · 1e-9, each Gaussian val √(2π var) cos(pos · phase + shift) e^(−phase² var),
/// the second x̄ lobe added to X, XYZ over 1.0685e-7, then the XYZ to Rec. 709 matrix
/// (GLSL's columns read as columns). OPD clamped to [0, 4e10], shifts to [0, 8π].
fn film_sensitivity(opd: f64, shift: [f64; 3]) -> [f64; 3] {
    let phase = 2.0 * PI * opd.clamp(0.0, 4e10) * 1.0e-9;
    let shift = shift.map(|s| s.clamp(0.0, 8.0 * PI));
    let gauss = |val: f64, pos: f64, var: f64, shift: f64| {
        val * (2.0 * PI * var).sqrt() * (pos * phase + shift).cos() * (-phase * phase * var).exp()
    };
    let mut xyz = [
        gauss(5.4856e-13, 1.6810e+06, 4.3278e+09, shift[0]),
        gauss(4.4201e-13, 1.7953e+06, 9.3046e+09, shift[1]),
        gauss(5.2481e-13, 2.2084e+06, 6.6121e+09, shift[2]),
    ];
    xyz[0] += gauss(9.7470e-14, 2.2399e+06, 4.5282e+09, shift[0]);
    let xyz = xyz.map(|c| c / 1.0685e-7);
    let columns = [
        [3.2404542, -0.9692660, 0.0556434],
        [-1.5371385, 1.8760108, -0.2040259],
        [-0.4985314, 0.0415560, 1.0572252],
    ];
    [0, 1, 2].map(|row| (0..3).map(|k| columns[k][row] * xyz[k]).sum())
}

/// KHR_materials_iridescence's `iridescent_fresnel` step by step, as its appendix writes
/// it: Snell's law into the film, Schlick at both interfaces, phases 0 or π, the compound
/// terms and the first two orders; with the clamps refshade documents (cosine to [0, 1],
/// indices to [1, 1e4], thickness to [0, 1e6], base f0 to [0, 0.9999] in place of + 1e-4).
fn iridescent_fresnel(
    c1: f64,
    outside: f64,
    film: f64,
    thickness: f64,
    base_f0: [f64; 3],
) -> [f64; 3] {
    let c1 = c1.clamp(0.0, 1.0);
    let (n1, n2) = (outside.clamp(1.0, 1e4), film.clamp(1.0, 1e4));
    let d = thickness.clamp(0.0, 1e6);
    let sin2_sq = (n1 / n2).powi(2) * (1.0 - c1 * c1);
    let cos2_sq = 1.0 - sin2_sq;
    if cos2_sq < 0.0 {
        return [1.0; 3];
    }
    let c2 = cos2_sq.sqrt();
    let ior_to_f0 = |t: f64, i: f64| ((t - i) / (t + i)).powi(2);
    let r12 = schlick(ior_to_f0(n2, n1), 1.0, c1);
    let t121 = 1.0 - r12;
    let phi12 = if n2 < n1 { PI } else { 0.0 };
    let phi21 = PI - phi12;
    let opd = 2.0 * n2 * d * c2;
    let mut r23 = [0.0; 3];
    let mut phi = [0.0; 3];
    for c in 0..3 {
        let sqrt_f0 = base_f0[c].clamp(0.0, 0.9999).sqrt();
        let base_ior = (1.0 + sqrt_f0) / (1.0 - sqrt_f0);
        r23[c] = schlick(ior_to_f0(base_ior, n2), 1.0, c2);
        phi[c] = phi21 + if base_ior < n2 { PI } else { 0.0 };
    }
    let s1 = film_sensitivity(opd, phi);
    let s2 = film_sensitivity(2.0 * opd, phi.map(|p| 2.0 * p));
    [0, 1, 2].map(|c| {
        let r123 = (r12 * r23[c]).clamp(1e-5, 0.9999);
        let rs = t121 * t121 * r23[c] / (1.0 - r123);
        let c0 = r12 + rs;
        let cm1 = (rs - t121) * r123.sqrt();
        let cm2 = cm1 * r123.sqrt();
        // The extension's max(I, 0), and refshade's documented cap at 1.
        (c0 + cm1 * 2.0 * s1[c] + cm2 * 2.0 * s2[c]).clamp(0.0, 1.0)
    })
}

fn rows(m: [[f64; 3]; 3], c: [f64; 3]) -> [f64; 3] {
    m.map(|row| row[0] * c[0] + row[1] * c[1] + row[2] * c[2])
}

/// Another function's reference, for the ones that dispatch by a code.
fn by_name(name: &str, r: &[f64], u: &[u32]) -> Vec<f64> {
    let refs = references();
    let (_, f) = refs.iter().find(|(n, _)| *n == name).unwrap();
    f(r, u)
}

fn encode(c: &[f64], transfer: u32) -> Vec<f64> {
    match ["linear_to_gamma", "linear_to_srgb"].get(transfer as usize) {
        // The display encodings take [0, 1], as a render target does (documented clamp).
        Some(name) => c
            .iter()
            .map(|x| by_name(name, &[x.clamp(0.0, 1.0)], &[])[0])
            .collect(),
        None => c.iter().map(|x| x.clamp(0.0, 1e18)).collect(),
    }
}

fn tonemap(c: &[f64], code: u32) -> Vec<f64> {
    let per_channel = |name: &str| c.iter().map(|x| by_name(name, &[*x], &[])[0]).collect();
    match code {
        0 => per_channel("uncharted2"),
        1 => per_channel("aces_narkowicz"),
        2 => by_name("aces_hill", c, &[]),
        3 => per_channel("reinhard"),
        4 => by_name("khr_pbr_neutral", c, &[]),
        5 => by_name("agx", c, &[]),
        6 => by_name("agx_punchy", c, &[]),
        _ => c.iter().map(|x| x.clamp(0.0, 1e18)).collect(),
    }
}

fn references() -> Vec<(&'static str, Reference)> {
    vec![
        ("d_ggx", |r, _| vec![d_ggx(r[0], r[1])]),
        ("d_charlie", |r, _| {
            // Estevez and Kulla 2017, eq. 2, in sin θ itself; α floored at 0.045² (documented).
            let inv_alpha = 1.0 / r[1].max(0.045 * 0.045);
            let sin_theta = (1.0 - r[0] * r[0]).sqrt();
            vec![(2.0 + inv_alpha) * sin_theta.powf(inv_alpha) / (2.0 * PI)]
        }),
        ("g1_schlick_ggx", |r, _| vec![g1_schlick(r[0], r[1])]),
        ("g_smith_schlick_ggx", |r, _| {
            vec![g1_schlick(r[0], r[2]) * g1_schlick(r[1], r[2])]
        }),
        ("k_direct", |r, _| vec![(r[0] + 1.0).powi(2) / 8.0]),
        ("k_ibl", |r, _| vec![r[0] * r[0] / 2.0]),
        ("lambda_ggx", |r, _| vec![lambda_ggx(r[0], r[1])]),
        ("g_smith_ggx_correlated", |r, _| {
            vec![1.0 / (1.0 + lambda_ggx(r[0], r[2]) + lambda_ggx(r[1], r[2]))]
        }),
        ("v_smith_ggx_correlated", |r, _| {
            vec![v_correlated(r[0], r[1], r[2])]
        }),
        ("fresnel_schlick", |r, _| {
            v3(r).iter().map(|f0| schlick(*f0, 1.0, r[3])).collect()
        }),
        ("fresnel_schlick_f90", |r, _| {
            v3(r).iter().map(|f0| schlick(*f0, r[3], r[4])).collect()
        }),
        ("fresnel_schlick_roughness", |r, _| {
            v3(r)
                .iter()
                .map(|f0| schlick(*f0, (1.0 - r[4]).max(*f0), r[3]))
                .collect()
        }),
        ("f0_from_ior", |r, _| {
            let n = r[0].clamp(1.0, 1e4);
            vec![((n - 1.0) / (n + 1.0)).powi(2)]
        }),
        ("dielectric_f0", |r, _| {
            let n = r[0].clamp(1.0, 1e4);
            let f0 = ((n - 1.0) / (n + 1.0)).powi(2);
            (1..4).map(|c| (f0 * r[c]).min(1.0) * r[4]).collect()
        }),
        ("fresnel_dielectric", |r, _| {
            vec![dielectric_by_snell(r[0], r[1])]
        }),
        ("fresnel_conductor", |r, _| {
            (0..3)
                .map(|c| conductor_by_complex_snell(r[0], r[1 + c], r[4 + c]))
                .collect()
        }),
        ("fresnel_f82_tint", |r, _| {
            let schlick = |f0: f64, mu: f64| f0 + (1.0 - f0) * (1.0 - mu).powi(5);
            let mu_bar = 1.0 / 7.0;
            (0..3)
                .map(|c| {
                    let (f0, tint) = (r[1 + c], r[4 + c]);
                    // b fixed by F(1/7) = tint · F_s(1/7): F_s(1/7) − b (1/7)(6/7)⁶ = tint F_s.
                    let b = schlick(f0, mu_bar) * (1.0 - tint) / (mu_bar * (1.0 - mu_bar).powi(6));
                    (schlick(f0, r[0]) - b * r[0] * (1.0 - r[0]).powi(6)).max(0.0)
                })
                .collect()
        }),
        ("anisotropic_alphas", |r, _| {
            let (rough, s) = (r[0].clamp(0.0, 1.0), r[1].clamp(0.0, 1.0));
            let a = rough * rough;
            vec![a + (1.0 - a) * s * s, a]
        }),
        ("d_ggx_anisotropic", |r, _| {
            // Heitz 2014, eq. 83, with the documented floors (α ≥ 1e-8, x² ≥ 1).
            let (at, ab) = (r[3].clamp(1e-8, 1.0), r[4].clamp(1e-8, 1.0));
            let (nh, th, bh) = (
                r[0].clamp(0.0, 1.0),
                r[1].clamp(-1.0, 1.0),
                r[2].clamp(-1.0, 1.0),
            );
            let x2 = (th * th / (at * at) + bh * bh / (ab * ab) + nh * nh).max(1.0);
            vec![1.0 / (PI * at * ab * x2 * x2)]
        }),
        ("v_smith_ggx_correlated_anisotropic", |r, _| {
            // Through Heitz's Λ(ω) = (−1 + √(1 + (α_t² t² + α_b² b²) / n²)) / 2 and
            // G2 = 1 / (1 + Λ(v) + Λ(l)), V = G2 / (4 n·v n·l).
            let (nv, nl) = (r[0].clamp(1e-18, 1.0), r[1].clamp(1e-18, 1.0));
            let (at, ab) = (r[6].clamp(0.0, 1.0), r[7].clamp(0.0, 1.0));
            let lambda = |t: f64, b: f64, n: f64| {
                let (t, b) = (t.clamp(-1.0, 1.0), b.clamp(-1.0, 1.0));
                (-1.0 + (1.0 + (at * at * t * t + ab * ab * b * b) / (n * n)).sqrt()) / 2.0
            };
            let g2 = 1.0 / (1.0 + lambda(r[2], r[3], nv) + lambda(r[4], r[5], nl));
            vec![g2 / (4.0 * nv * nl)]
        }),
        ("v_kelemen", |r, _| {
            vec![1.0 / (4.0 * r[0].max(1e-18).powi(2))]
        }),
        ("specular_clearcoat", |r, u| {
            // Shade level: r_c >= 0.045, n·v >= 1e-4.
            let (nv, nl, nh, vh) = (r[0].max(1e-4), r[1], r[2], r[3]);
            let alpha = r[4].max(0.045).powi(2);
            let v = match u[0] {
                0 => 1.0 / (4.0 * vh.max(1e-4).powi(2)),
                _ => v_correlated(nv, nl.max(1e-18), alpha),
            };
            vec![d_ggx(nh, alpha) * v * schlick(0.04, 1.0, vh)]
        }),
        ("clearcoat_layer", |r, _| {
            let (coat, c, e) = (
                r[3].clamp(0.0, 1e18),
                r[4].clamp(0.0, 1.0),
                r[5].clamp(0.0, 1.0),
            );
            v3(r)
                .iter()
                .map(|b| b.clamp(0.0, 1e18) * (1.0 - c * e) + c * coat)
                .collect()
        }),
        ("v_neubelt", |r, _| {
            let (nv, nl) = (r[0].max(1e-18), r[1].max(1e-18));
            vec![1.0 / (4.0 * (nl + nv - nl * nv))]
        }),
        ("lambda_sheen", |r, _| vec![charlie_lambda(r[0], r[1])]),
        ("v_sheen_charlie", |r, _| {
            let (nv, nl) = (r[0].max(1e-18), r[1].max(1e-18));
            vec![
                1.0 / ((1.0 + charlie_lambda(nv, r[2]) + charlie_lambda(nl, r[2])) * 4.0 * nv * nl),
            ]
        }),
        ("kulla_conty_multiscatter", |r, _| {
            let (eo, ei, ea) = (r[0], r[1], r[2]);
            let white = (1.0 - eo) * (1.0 - ei) / (PI * (1.0 - ea).max(1e-6));
            r[3..6]
                .iter()
                .map(|f| f * f * ea / (1.0 - f * (1.0 - ea)).max(1e-6) * white)
                .collect()
        }),
        ("refraction_direction", |r, _| {
            // The vector form of Snell's law (as GLSL's refract writes it), for the incident
            // direction −v and the index ratio 1/η.
            let unit = |x: DVec3, fallback: DVec3| {
                let l2 = x.length_squared();
                if l2 > 0.0 && l2.is_finite() {
                    x / l2.sqrt()
                } else {
                    fallback
                }
            };
            let n = unit(DVec3::new(r[3], r[4], r[5]), DVec3::Z);
            let v = unit(DVec3::new(r[0], r[1], r[2]), n);
            let c = n.dot(v).clamp(0.0, 1.0);
            let i = 1.0 / r[6].clamp(1e-4, 1e4);
            let k = 1.0 - i * i * (1.0 - c * c);
            if k < 0.0 {
                return vec![0.0; 3];
            }
            let t = -i * v + (i * c - k.sqrt()) * n;
            (t / t.length()).to_array().to_vec()
        }),
        ("specular_transmission_thin", |r, _| {
            let (nv, nl, nh, vh) = (r[6].max(1e-4), r[7], r[8], r[9]);
            let rough = r[10].clamp(0.045, 1.0);
            let alpha = rough * rough * (2.0 * (r[11].clamp(1.0, 1e4) - 1.0)).clamp(0.0, 1.0);
            let lobe = d_ggx(nh, alpha.max(1e-8)) * v_correlated(nv, nl.max(1e-18), alpha);
            (0..3)
                .map(|c| (1.0 - schlick(r[3 + c], 1.0, vh)) * r[c] * lobe)
                .collect()
        }),
        ("volume_attenuation", |r, _| {
            // Beer-Lambert as KHR_materials_volume writes it: σ = −ln(c) / d_att, T = e^(−σ d).
            let (d_att, d) = (r[3].max(f32::MIN_POSITIVE as f64), r[4].max(0.0));
            v3(r)
                .iter()
                .map(|c| {
                    if d == 0.0 {
                        1.0
                    } else if *c <= 0.0 {
                        0.0
                    } else {
                        let sigma = -c.min(1.0).ln() / d_att;
                        (-sigma * d).exp()
                    }
                })
                .collect()
        }),
        ("sheen_albedo_scaling", |r, _| {
            // glTF's min(1 − max3(c) E(n·v), 1 − max3(c) E(n·l)), clamped (documented).
            let m = v3(r).iter().map(|c| c.clamp(0.0, 1.0)).fold(0.0, f64::max);
            let (ev, el) = (r[3].max(0.0), r[4].max(0.0));
            vec![(1.0 - m * ev).min(1.0 - m * el).clamp(0.0, 1.0)]
        }),
        ("iridescence_sensitivity", |r, _| {
            film_sensitivity(r[0], [r[1], r[2], r[3]]).to_vec()
        }),
        ("fresnel_iridescence", |r, _| {
            iridescent_fresnel(r[0], r[1], r[2], r[3], [r[4], r[5], r[6]]).to_vec()
        }),
        ("diffuse_lambert", |r, _| {
            v3(r).iter().map(|a| a / PI).collect()
        }),
        ("diffuse_burley", |r, _| {
            let f90 = 0.5 + 2.0 * r[6] * r[5] * r[5];
            let s = |x: f64| 1.0 + (f90 - 1.0) * (1.0 - x).powi(5);
            v3(r).iter().map(|a| a / PI * s(r[4]) * s(r[3])).collect()
        }),
        ("specular_cook_torrance", |r, _| {
            // Shade level: at n·l = 0 the BRDF's limit, not 0/0.
            v3(r)
                .iter()
                .map(|f0| cook_torrance(*f0, r[3], r[4].max(1e-300), r[5], r[6], r[7]))
                .collect()
        }),
        ("brdf_metallic_roughness", |r, _| {
            let (m, rough, nv, nl, nh, vh) = (r[3], r[4], r[5], r[6], r[7], r[8]);
            v3(r)
                .iter()
                .map(|albedo| {
                    let f0 = 0.04 * (1.0 - m) + albedo * m;
                    let f = schlick(f0, 1.0, vh);
                    // Shade level: at n·l = 0 the BRDF's limit, not 0/0.
                    let nl = nl.max(1e-300);
                    (1.0 - f) * (1.0 - m) * albedo / PI + cook_torrance(f0, nv, nl, nh, vh, rough)
                })
                .collect()
        }),
        ("brdf_metallic_roughness_specular", |r, _| {
            let (m, rough) = (r[3], r[4]);
            let (f0d, s) = ([r[5], r[6], r[7]], r[8]);
            let (nv, nl, nh, vh) = (r[9], r[10].max(1e-300), r[11], r[12]);
            // D G / (4 n·v n·l): the Cook-Torrance term at f0 = 1, where Schlick's F is 1.
            let dg = cook_torrance(1.0, nv, nl, nh, vh, rough);
            (0..3)
                .map(|c| {
                    let albedo = r[c];
                    let f0 = s * f0d[c] * (1.0 - m) + albedo * m;
                    let f90 = s * (1.0 - m) + m;
                    let f = schlick(f0, f90, vh);
                    (1.0 - f) * (1.0 - m) * albedo / PI + f * dg
                })
                .collect()
        }),
        ("gamma_to_linear", |r, _| vec![r[0].powf(2.2)]),
        ("linear_to_gamma", |r, _| vec![r[0].powf(1.0 / 2.2)]),
        ("srgb_to_linear", |r, _| {
            vec![if r[0] <= 0.04045 {
                r[0] / 12.92
            } else {
                ((r[0] + 0.055) / 1.055).powf(2.4)
            }]
        }),
        ("linear_to_srgb", |r, _| {
            vec![if r[0] <= 0.0031308 {
                12.92 * r[0]
            } else {
                1.055 * r[0].powf(1.0 / 2.4) - 0.055
            }]
        }),
        ("hable", |r, _| vec![hable(r[0])]),
        ("uncharted2", |r, _| {
            vec![(hable(2.0 * r[0]) / hable(11.2)).min(1.0)]
        }),
        ("aces_narkowicz", |r, _| {
            let x = r[0];
            vec![(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)]
        }),
        ("aces_hill", |r, _| {
            let input = [
                [0.59719, 0.35458, 0.04823],
                [0.07600, 0.90834, 0.01566],
                [0.02840, 0.13383, 0.83777],
            ];
            let output = [
                [1.60475, -0.53108, -0.07367],
                [-0.10208, 1.10813, -0.00605],
                [-0.00327, -0.07276, 1.07602],
            ];
            let fit = |v: f64| {
                (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081)
            };
            rows(output, rows(input, v3(r)).map(fit))
                .iter()
                .map(|c| c.clamp(0.0, 1.0))
                .collect()
        }),
        ("reinhard", |r, _| vec![r[0] / (1.0 + r[0])]),
        ("reinhard_extended", |r, _| {
            let (x, w) = (r[0], r[1]);
            vec![(x * (1.0 + x / (w * w)) / (1.0 + x)).min(1.0)]
        }),
        ("khr_pbr_neutral", |r, _| {
            // The Khronos sample code's shape: offset, peak test, newPeak, then mix with
            // 1 - 1/(...) as the weight of white.
            let mut c = v3(r);
            let x = c[0].min(c[1]).min(c[2]);
            let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
            c = c.map(|v| v - offset);
            let peak = c[0].max(c[1]).max(c[2]);
            let start = 0.8 - 0.04;
            if peak < start {
                return c.to_vec();
            }
            let d = 1.0 - start;
            let new_peak = 1.0 - d * d / (peak + d - start);
            let g = 1.0 - 1.0 / (0.15 * (peak - new_peak) + 1.0);
            c.map(|v| v * new_peak / peak * (1.0 - g) + new_peak * g)
                .to_vec()
        }),
        ("agx", |r, _| agx_reference(v3(r), false).to_vec()),
        ("agx_punchy", |r, _| agx_reference(v3(r), true).to_vec()),
        ("hammersley", |_, u| {
            let (i, n) = (u[0], u[1]);
            let (mut bits, mut inverse, mut place) = (i, 0.0, 0.5);
            while bits > 0 {
                inverse += (bits & 1) as f64 * place;
                bits >>= 1;
                place /= 2.0;
            }
            vec![i as f64 / n as f64, inverse]
        }),
        ("importance_sample_ggx", |r, _| {
            // From the GGX CDF in θ, P = tan²θ / (α² + tan²θ): tan²θ = α² ξ / (1 − ξ).
            let (u, w, alpha) = (r[0], r[1], r[2]);
            let tan2 = alpha * alpha * w / (1.0 - w);
            let (cos_t, sin_t) = (1.0 / (1.0 + tan2).sqrt(), (tan2 / (1.0 + tan2)).sqrt());
            let phi = 2.0 * PI * u;
            vec![sin_t * phi.cos(), sin_t * phi.sin(), cos_t]
        }),
        ("roughness_to_lod", |r, u| vec![r[0] * (u[0] as f64 - 1.0)]),
        ("specular_ibl", |r, _| {
            let (nv, rough, scale, bias) = (r[6], r[7], r[8], r[9]);
            (0..3)
                .map(|c| r[c] * (schlick(r[3 + c], (1.0 - rough).max(r[3 + c]), nv) * scale + bias))
                .collect()
        }),
        ("multiscatter_ibl", |r, _| {
            let (scale, bias) = (r[3], r[4]);
            let ess = (scale + bias).min(1.0); // the documented clamp: a LUT never exceeds 1
            (0..3)
                .map(|c| {
                    let f0 = r[c];
                    let fss_ess = f0 * scale + bias;
                    let f_avg = f0 + (1.0 - f0) / 21.0;
                    let ems = 1.0 - ess;
                    fss_ess + ems * fss_ess * f_avg / (1.0 - f_avg * ems)
                })
                .collect()
        }),
        ("energy_compensation", |r, _| {
            (0..3)
                .map(|c| 1.0 + r[c] * (1.0 / r[3].max(1e-4) - 1.0))
                .collect()
        }), // E >= 1e-4, as documented
        ("dfg_lut_uv", |r, _| vec![r[0], r[1]]),
        ("sh9_irradiance", |r, _| {
            // Ramamoorthi and Hanrahan 2001, eq. 13, with its constants in closed form.
            let (x, y, z) = (r[0], r[1], r[2]);
            let c1 = PI / 4.0 * (15.0 / (16.0 * PI)).sqrt();
            let c2 = PI / 3.0 * (3.0 / (4.0 * PI)).sqrt();
            let c3 = 3.0 * PI / 4.0 * (5.0 / (16.0 * PI)).sqrt();
            let c4 = PI * 0.5 / PI.sqrt();
            let c5 = PI / 4.0 * (5.0 / (16.0 * PI)).sqrt();
            (0..3)
                .map(|k| {
                    let l = |i: usize| r[3 + 3 * i + k];
                    let (l00, l1m1, l10, l11, l2m2, l2m1, l20, l21, l22) =
                        (l(0), l(1), l(2), l(3), l(4), l(5), l(6), l(7), l(8));
                    c1 * l22 * (x * x - y * y) + c3 * l20 * z * z + c4 * l00 - c5 * l20
                        + 2.0 * c1 * (l2m2 * x * y + l21 * x * z + l2m1 * y * z)
                        + 2.0 * c2 * (l11 * x + l1m1 * y + l10 * z)
                })
                .collect()
        }),
        ("diffuse_ibl", |r, _| {
            (0..3).map(|c| r[c] * r[3 + c] / PI).collect()
        }),
        ("perturb_normal", |r, u| {
            // Schüler 2013's cotangent frame, transcribed.
            let v = |k: usize| DVec3::new(r[k], r[k + 1], r[k + 2]);
            let (n, dp1, dp2) = (v(0), v(3), v(6));
            let (duv1, duv2) = ((r[9], r[10]), (r[11], r[12]));
            if duv1.0 * duv2.1 - duv1.1 * duv2.0 == 0.0 {
                // A degenerate mapping leaves the normal, at unit length.
                return n.try_normalize().unwrap_or(n).to_array().to_vec();
            }
            let (dp2perp, dp1perp) = (dp2.cross(n), n.cross(dp1));
            let t = dp2perp * duv1.0 + dp1perp * duv2.0;
            let b = dp2perp * duv1.1 + dp1perp * duv2.1;
            let invmax = 1.0 / t.dot(t).max(b.dot(b)).sqrt();
            let mut m = v(13) * 2.0 - DVec3::ONE;
            if u[0] == 1 {
                m.y = -m.y;
            }
            (t * invmax * m.x + b * invmax * m.y + n * m.z)
                .normalize()
                .to_array()
                .to_vec()
        }),
        ("perturb_normal_tangent", |r, u| {
            let v = |k: usize| DVec3::new(r[k], r[k + 1], r[k + 2]);
            let (n, tangent, w) = (v(0), v(3), r[6]);
            let t = (tangent - n * n.dot(tangent)).normalize();
            let b = n.cross(t) * if w < 0.0 { -1.0 } else { 1.0 };
            let mut m = v(7) * 2.0 - DVec3::ONE;
            if u[0] == 1 {
                m.y = -m.y;
            }
            (t * m.x + b * m.y + n * m.z)
                .normalize()
                .to_array()
                .to_vec()
        }),
        ("decode_color", |r, u| {
            let curve = ["gamma_to_linear", "srgb_to_linear"].get(u[0] as usize);
            (0..3)
                .map(|c| match curve {
                    Some(name) => by_name(name, &[r[c]], &[])[0],
                    None => r[c].clamp(0.0, 1.0),
                })
                .collect()
        }),
        ("encode_color", |r, u| encode(&r[..3], u[0])),
        ("tonemap", |r, u| tonemap(&r[..3], u[0])),
        ("metallic_roughness_from_packed", |r, _| vec![r[2], r[1]]),
        ("anisotropy_direction", |r, _| {
            // The rotation as a complex multiplication: (x + iy) e^{iθ}.
            let d = (r[0] * 2.0 - 1.0, r[1] * 2.0 - 1.0);
            let (s, c) = r[3].sin_cos();
            let (x, y) = (d.0 * c - d.1 * s, d.0 * s + d.1 * c);
            let len = x.hypot(y);
            if len == 0.0 {
                vec![1.0, 0.0]
            } else {
                vec![x / len, y / len]
            }
        }),
        ("display_color", |r, u| {
            encode(&tonemap(&r[..3], u[0]), u[1])
        }),
        ("blend_over", |r, _| {
            (0..3)
                .map(|c| r[c] * r[3] + r[4 + c] * (1.0 - r[3]))
                .collect()
        }),
        ("blend_premultiplied", |r, _| {
            (0..3).map(|c| r[c] + r[4 + c] * (1.0 - r[3])).collect()
        }),
        ("blend_over_alpha", |r, _| vec![r[0] + r[1] * (1.0 - r[0])]),
        ("distance_falloff", |r, _| {
            let (d, radius) = (r[0], r[1]);
            vec![(1.0 - (d / radius).powi(4)).clamp(0.0, 1.0).powi(2) / (d * d + 1.0)]
        }),
        ("spot_falloff", |r, _| {
            vec![((r[0] - r[1]) / (r[2] - r[1]).max(1e-4))
                .clamp(0.0, 1.0)
                .powi(2)]
        }),
    ]
}

fn relative(value: f64, reference: f64) -> f64 {
    if value == reference {
        0.0
    } else {
        (value - reference).abs() / reference.abs()
    }
}

#[test]
fn every_function_matches_its_independent_reference() {
    let refs = references();
    let mut failures = Vec::new();
    // dfg and sheen_albedo are checked against quadrature below; the visible-normal sampler has no closed form
    // of its ξ-to-h map, and is checked by its distribution (chi-square) in physics.rs, its
    // anisotropic form in anisotropy.rs.
    for entry in CATALOGUE.iter().filter(|e| {
        ![
            "dfg",
            "sheen_albedo",
            "importance_sample_ggx_visible",
            "importance_sample_ggx_visible_anisotropic",
        ]
        .contains(&e.name)
    }) {
        let reference = refs.iter().find(|(n, _)| *n == entry.name).map(|(_, f)| *f);
        let Some(reference) = reference else {
            failures.push(format!("{}: no independent reference", entry.name));
            continue;
        };
        let mut batch = inputs::random(entry.args, 0x0DDBA11, 400);
        batch.extend(&inputs::grid(entry.args, 600));
        let (mut worst64, mut worst32) = (0.0f64, 0.0f64);
        for i in 0..batch.len() {
            let (reals, uints) = batch.row(i);
            if entry.name == "importance_sample_ggx" && reals[2] == 0.0 {
                continue; // α = 0 is outside the closed form's domain (a delta).
            }
            let want = reference(reals, uints);
            let r64 = Inputs {
                reals: reals.to_vec(),
                uints: uints.to_vec(),
            };
            let r32 = Inputs {
                reals: reals.iter().map(|x| *x as f32).collect(),
                uints: uints.to_vec(),
            };
            let got64 = entry.eval::<f64>(&r64).unwrap();
            let got32 = entry.eval::<f32>(&r32).unwrap();
            for c in 0..want.len() {
                if !want[c].is_finite() {
                    continue; // a pole of the naive form (a cosine of exactly 0)
                }
                let e64 = relative(got64[c], want[c]);
                let e32 = relative(got32[c] as f64, want[c]);
                let abs32 = (got32[c] as f64 - want[c]).abs();
                if e64 > 1e-11 && (got64[c] - want[c]).abs() > 1e-14 {
                    failures.push(format!(
                        "{} f64 at {:?} {:?}: {} vs {}",
                        entry.name, reals, uints, got64[c], want[c]
                    ));
                }
                if e32 > 2e-5 && abs32 > entry.tolerance.abs.max(1e-12) {
                    failures.push(format!(
                        "{} f32 at {:?} {:?}: {} vs {}",
                        entry.name, reals, uints, got32[c], want[c]
                    ));
                }
                if abs32 > entry.tolerance.abs {
                    worst32 = worst32.max(e32);
                }
                if (got64[c] - want[c]).abs() > 1e-14 {
                    worst64 = worst64.max(e64);
                }
            }
        }
        println!(
            "{:<26} f64 rel {:>9.2e}   f32 rel {:>9.2e}",
            entry.name, worst64, worst32
        );
    }
    let shown: Vec<&String> = failures.iter().take(20).collect();
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{:#?}",
        failures.len(),
        shown
    );
}

#[test]
fn every_reference_names_a_catalogue_function() {
    for (name, _) in references() {
        assert!(catalogue::find(name).is_ok(), "{name}");
    }
}

#[test]
fn dfg_converges_to_the_quadrature_integral() {
    let dfg = catalogue::find("dfg").unwrap();
    let mut worst = [0.0f64; 3];
    for (code, model) in refshade::ibl::DfgModel::NAMES.iter().enumerate() {
        for n_dot_v in [0.05, 0.2, 0.5, 0.8, 1.0] {
            for roughness in [0.05, 0.25, 0.5, 0.75, 1.0] {
                let (scale, bias) = dfg_quadrature(n_dot_v, roughness, code == 1);
                for (slot, samples) in [(0, 65536u32), (1, 1024)] {
                    let uints = vec![code as u32, samples];
                    let r64 = Inputs {
                        reals: vec![n_dot_v, roughness],
                        uints: uints.clone(),
                    };
                    let r32 = Inputs {
                        reals: vec![n_dot_v as f32, roughness as f32],
                        uints,
                    };
                    let got64 = dfg.eval::<f64>(&r64).unwrap();
                    let got32 = dfg.eval::<f32>(&r32).unwrap();
                    for (got, want) in [
                        (got64[0], scale),
                        (got64[1], bias),
                        (got32[0] as f64, scale),
                        (got32[1] as f64, bias),
                    ] {
                        let err = (got - want).abs();
                        worst[slot] = worst[slot].max(err);
                        let bound = if samples == 65536 { 1e-4 } else { 1e-3 };
                        assert!(err <= bound, "{model} n·v {n_dot_v} r {roughness} {samples} samples: {got} vs {want}");
                    }
                }
            }
        }
    }
    println!(
        "dfg max |error| vs quadrature: 65536 samples {:.2e}, 1024 samples {:.2e}",
        worst[0], worst[1]
    );
}

#[test]
fn quadrature_is_accurate_where_the_answer_is_known() {
    // Lambert's directional albedo is exactly 1 from every direction.
    for n_dot_v in [0.05, 0.5, 1.0] {
        let lambert = common::directional_albedo(n_dot_v, 0.5, |_| 1.0 / PI);
        assert!((lambert - 1.0).abs() < 1e-7, "{lambert}");
    }
    // From v = n, l = reflect(v, h) lies above the horizon exactly for θ_h < 45°, so
    // ∫ D (n·h) / (4 v·h) dω_l = P(θ_h < 45°) = tan²45° / (α² + tan²45°) = 1 / (1 + α²).
    for alpha in [0.002, 0.05, 0.3, 1.0] {
        let d = common::directional_albedo(1.0, alpha, |c| {
            d_ggx(c.n_dot_h, alpha) * c.n_dot_h / (4.0 * c.v_dot_h * c.n_dot_l)
        });
        let want = 1.0 / (1.0 + alpha * alpha);
        assert!((d - want).abs() < 1e-7, "α {alpha}: {d} vs {want}");
    }
}

#[test]
#[ignore]
fn dfg_error_map() {
    let dfg = catalogue::find("dfg").unwrap();
    for code in 0..2u32 {
        for n_dot_v in [0.01, 0.05, 0.2, 0.5, 1.0] {
            for roughness in [0.05, 0.25, 0.5, 0.75, 1.0] {
                let (scale, bias) = dfg_quadrature(n_dot_v, roughness, code == 1);
                let got = dfg
                    .eval::<f64>(&Inputs {
                        reals: vec![n_dot_v, roughness],
                        uints: vec![code, 65536],
                    })
                    .unwrap();
                let (s2, b2) = {
                    let alpha = roughness * roughness;
                    let f = |c: common::Cosines| {
                        d_ggx(c.n_dot_h, alpha)
                            * if code == 1 {
                                v_correlated(c.n_dot_v, c.n_dot_l, alpha)
                            } else {
                                let k = alpha / 2.0;
                                g1_schlick(c.n_dot_v, k) * g1_schlick(c.n_dot_l, k)
                                    / (4.0 * c.n_dot_v * c.n_dot_l)
                            }
                    };
                    let fc = |c: common::Cosines| (1.0 - c.v_dot_h).powi(5);
                    (
                        common::directional_albedo_with(n_dot_v, alpha, 32, |c| {
                            (1.0 - fc(c)) * f(c)
                        }),
                        common::directional_albedo_with(n_dot_v, alpha, 32, |c| fc(c) * f(c)),
                    )
                };
                let got1k = dfg
                    .eval::<f64>(&Inputs {
                        reals: vec![n_dot_v, roughness],
                        uints: vec![code, 1024],
                    })
                    .unwrap();
                println!(
                    "{code} nv {n_dot_v} r {roughness}: {:+.2e} {:+.2e}  1024: {:+.2e} {:+.2e}  quad 16 vs 32: {:.1e} {:.1e}",
                    got[0] - scale,
                    got[1] - bias,
                    got1k[0] - scale,
                    got1k[1] - bias,
                    scale - s2,
                    bias - b2
                );
            }
        }
    }
}

#[test]
#[ignore]
fn dfg_sample_count_map() {
    let dfg = catalogue::find("dfg").unwrap();
    for n in [16usize, 128] {
        let centres: Vec<f64> = if n == 16 {
            (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect()
        } else {
            vec![
                0.5 / 128.0,
                1.5 / 128.0,
                3.5 / 128.0,
                10.5 / 128.0,
                40.5 / 128.0,
                127.5 / 128.0,
            ]
        };
        for samples in [8192u32, 16384] {
            let mut worst = (0.0f64, 0.0, 0.0);
            for code in 0..2u32 {
                for &nv in &centres {
                    for &r in &centres {
                        let (s, b) = dfg_quadrature(nv, r, code == 1);
                        let got = dfg
                            .eval::<f64>(&Inputs {
                                reals: vec![nv, r],
                                uints: vec![code, samples],
                            })
                            .unwrap();
                        let e = (got[0] - s).abs().max((got[1] - b).abs());
                        if e > worst.0 {
                            worst = (e, nv, r);
                        }
                    }
                }
            }
            println!(
                "N {n} samples {samples}: max {:.2e} at nv {:.4} r {:.4}",
                worst.0, worst.1, worst.2
            );
        }
    }
}

/// The sheen albedo's Monte Carlo estimate converges to the sheen table's quadrature (itself
/// within 8.4e-7 of an independent one, tests/sheen.rs): in f64 and f32 at 65,536 samples,
/// and the error shrinks from 1,024 samples.
#[test]
fn sheen_albedo_converges_to_the_quadrature() {
    let entry = catalogue::find("sheen_albedo").unwrap();
    let (mut worst_many, mut worst_few, mut worst32) = (0.0f64, 0.0f64, 0.0f64);
    for n_dot_v in [0.02, 0.1, 0.3, 0.6, 1.0] {
        for roughness in [0.045, 0.1, 0.3, 0.6, 1.0] {
            let exact = refshade::lut::sheen_albedo_quadrature(n_dot_v, roughness, 16);
            let at = |samples: u32| {
                let r64 = Inputs {
                    reals: vec![n_dot_v, roughness],
                    uints: vec![samples],
                };
                let r32 = Inputs {
                    reals: vec![n_dot_v as f32, roughness as f32],
                    uints: vec![samples],
                };
                (
                    entry.eval::<f64>(&r64).unwrap()[0],
                    entry.eval::<f32>(&r32).unwrap()[0] as f64,
                )
            };
            let (many, many32) = at(65536);
            let (few, _) = at(1024);
            let scale = exact.max(1.0);
            worst_many = worst_many.max((many - exact).abs() / scale);
            worst_few = worst_few.max((few - exact).abs() / scale);
            worst32 = worst32.max((many32 - many).abs() / scale);
        }
    }
    println!("sheen_albedo against quadrature: {worst_many:.1e} at 65,536 samples, {worst_few:.1e} at 1,024; f32 against f64 {worst32:.1e}");
    assert!(worst_many < 1e-5, "{worst_many}");
    assert!(worst_few < 5e-3, "{worst_few}");
    assert!(worst_many < worst_few, "{worst_many} {worst_few}");
    assert!(worst32 < 1e-4, "{worst32}");
}
