// refshade iridescence.wgsl: the thin-film Fresnel of KHR_materials_iridescence (Belcour and
// Barla 2017 in the extension's approximate form) and its spectral sensitivity. Twin of
// src/iridescence.rs; needs brdf.wgsl and fresnel.wgsl. Lengths in nanometres, indices
// absolute, the cosine first.

// The thickest film distinguished, 1 mm; far below it the film's colours have decayed.
const REFSHADE_THICKNESS_MAX: f32 = 1e6;
// The longest optical path difference: the second order's at REFSHADE_IOR_MAX.
const REFSHADE_OPD_MAX: f32 = 4e10;
// The largest base f0 read; its index (1 + sqrt f0) / (1 - sqrt f0) is 4e4.
const REFSHADE_BASE_F0_MAX: f32 = 0.9999;

// One Gaussian of the fit: amplitude a = val sqrt(2 pi var) / (integral of y-bar), mean
// frequency `pos` in cycles per nanometre, decay (2 pi 1e-9)^2 var per nm^2. The cosine's
// argument is reduced to within half a cycle first: WGSL's cos is accurate in [-pi, pi].
fn refshade_film_lobe(a: f32, pos: f32, decay: f32, opd: f32, shift: f32) -> f32 {
    let cycles = pos * opd + shift * 0.159154937;
    let turn = cycles - floor(cycles + 0.5);
    return a * cos(6.28318548 * turn) * exp(-(decay * opd * opd));
}

// n2^2 cos^2(theta_2) = n2^2 - n1^2 sin^2(theta_1), from whichever of that form and
// (n2 - n1)(n2 + n1) + (n1 c)^2 cancels less near the critical angle.
fn refshade_film_cosine_squared_scaled(n1: f32, n2: f32, c: f32) -> f32 {
    let nc = n1 * c;
    if n2 * n2 < nc * nc {
        return n2 * n2 - n1 * n1 * ((1.0 - c) * (1.0 + c));
    }
    return (n2 - n1) * (n2 + n1) + nc * nc;
}

// The colour of cos(2 pi opd / lambda + shift) through the CIE 1931 matching functions.
// M_709 · Σ_k val_k √(2π var_k) cos(2π pos_k opd + shift) exp(−(2π opd)² var_k) / ∫ȳ  [Belcour and Barla 2017, §4 and supplemental; Khronos KHR_materials_iridescence]
// The Gaussians are the fits of x-bar (two lobes), y-bar and z-bar in Fourier space.
fn iridescence_sensitivity(opd: f32, shift: vec3<f32>) -> vec3<f32> {
    let p = clamp(opd, 0.0, REFSHADE_OPD_MAX);
    let s = clamp(shift, vec3<f32>(0.0), vec3<f32>(8.0 * REFSHADE_PI));
    let x = refshade_film_lobe(0.846589983, 0.00168099999, 1.7085469e-07, p, s.x)
        + refshade_film_lobe(0.153868303, 0.00223989994, 1.78766172e-07, p, s.x);
    let y = refshade_film_lobe(1.00022185, 0.00179530005, 3.67330898e-07, p, s.y);
    let z = refshade_film_lobe(1.00112247, 0.00220840005, 2.6103524e-07, p, s.z);
    // XYZ to linear Rec. 709, D65 white, by rows.
    return vec3<f32>(
        3.2404542 * x + -1.5371385 * y + -0.4985314 * z,
        -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
        0.0556434 * x + -0.2040259 * y + 1.0572252 * z,
    );
}

// The Fresnel reflectance of a thin dielectric film over a base of reflectance base_f0.
// clamp(R₁₂ + R_s + Σ_{m=1,2} 2 (R_s − T₁₂₁) √R₁₂₃^m S_m(m OPD, m φ), 0, 1), R_s = T₁₂₁² R₂₃ / (1 − R₁₂₃), OPD = 2 n₂ d cos θ₂  [Belcour and Barla 2017, A Practical Extension to Microfacet Theory for the Modeling of Varying Iridescence; Khronos KHR_materials_iridescence]
fn fresnel_iridescence(
    cos_theta_i: f32,
    outside_ior: f32,
    film_ior: f32,
    thickness: f32,
    base_f0: vec3<f32>,
) -> vec3<f32> {
    let c1 = saturate(cos_theta_i);
    let n1 = clamp(outside_ior, 1.0, REFSHADE_IOR_MAX);
    let n2 = clamp(film_ior, 1.0, REFSHADE_IOR_MAX);
    let d = clamp(thickness, 0.0, REFSHADE_THICKNESS_MAX);
    // Snell's law into the film, cos(theta_2) = sqrt(g) / n2; total internal reflection in
    // the film reflects everything.
    let g = refshade_film_cosine_squared_scaled(n1, n2, c1);
    if g < 0.0 {
        return vec3<f32>(1.0);
    }
    let c2 = sqrt(g) / n2;
    // Outside to film: Schlick's R12 and its complement T121 without cancellation.
    let q12 = (n2 - n1) / (n2 + n1);
    let r0 = q12 * q12;
    let r12 = r0 + (1.0 - r0) * refshade_pow5(1.0 - c1);
    let t121 = (1.0 - r0) * refshade_one_minus_pow5_complement(c1);
    var phi21 = REFSHADE_PI;
    if n2 < n1 {
        phi21 = 0.0;
    }
    // 2 n2 d cos(theta_2), with n2 cos(theta_2) = sqrt(g).
    let opd = 2.0 * d * sqrt(g);
    // The base's index is below the film's where its f0 is below the film's own f0 (the
    // comparison in f0, where it does not round as the index does).
    let film_f0 = refshade_f0_quotient(n2);
    // Film to base: the base's index from its f0 against air, per channel.
    let f0 = clamp(base_f0, vec3<f32>(0.0), vec3<f32>(REFSHADE_BASE_F0_MAX));
    let s = sqrt(f0);
    let n3 = (vec3<f32>(1.0) + s) / (vec3<f32>(1.0) - s);
    let q3 = (n3 - vec3<f32>(n2)) / (n3 + vec3<f32>(n2));
    let r1 = q3 * q3;
    let r23 = r1 + (vec3<f32>(1.0) - r1) * refshade_pow5(1.0 - c2);
    let phi = vec3<f32>(phi21) + select(vec3<f32>(0.0), vec3<f32>(REFSHADE_PI), f0 < vec3<f32>(film_f0));
    // The Airy series: its constant term, then two orders of inner reflections.
    let r123 = clamp(r23 * r12, vec3<f32>(1e-5), vec3<f32>(0.9999));
    let root = sqrt(r123);
    let rs = r23 * (t121 * t121) / (vec3<f32>(1.0) - r123);
    var sum = rs + vec3<f32>(r12);
    var cm = rs - vec3<f32>(t121);
    for (var m = 1; m <= 2; m++) {
        let fm = f32(m);
        cm = cm * root;
        let sm = iridescence_sensitivity(fm * opd, phi * fm);
        sum = sum + cm * sm * 2.0;
    }
    // The series overshoots 1 where both interfaces reflect strongly: a reflectance is a share.
    return saturate(sum);
}
