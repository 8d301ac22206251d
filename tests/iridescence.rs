//! Thin-film iridescence against the film's exact reflectance: a transfer-matrix computation
//! of the three-layer stack (outside, film, base) for each polarisation, integrated over the
//! visible spectrum against the CIE 1931 colour matching functions (Wyman, Sloan and
//! Shirley's analytic fit, independent of the extension's Fourier-space Gaussians). The
//! transfer matrix is first held to what thin films are known to do: Airy's sum, the
//! quarter-wave antireflection coating, the half-wave absentee layer, and a film matched to
//! the outside medium. Then the extension's approximation is measured against it, and its
//! own limits (a thick film's incoherent sum, the f32 error away from the film's critical
//! angle, the jump where the base's index crosses the film's) are checked.

mod common;

use std::f64::consts::PI;

use common::{schlick, Complex as C};
use glam::{DVec3, Vec3};
use refshade::fresnel::CRITICAL_ANGLE_ABS;
use refshade::iridescence::*;

#[derive(Clone, Copy, PartialEq)]
enum Polarisation {
    S,
    P,
}

/// cos θ in a layer of index n, by Snell's law from the outside (index n1, cos θ₁ = c).
fn layer_cosine(n1: f64, c: f64, n: f64) -> C {
    let sin = n1 * (1.0 - c * c).max(0.0).sqrt() / n;
    C::re(1.0 - sin * sin).sqrt()
}

/// The tilted admittance of a layer: n cos θ for s, n / cos θ for p.
fn admittance(n: f64, cos: C, pol: Polarisation) -> C {
    match pol {
        Polarisation::S => C::re(n).mul(cos),
        Polarisation::P => C::re(n).div(cos),
    }
}

/// The amplitude reflection coefficient of a film (n2, d nm) between n1 and n3 at
/// wavelength λ nm, by the film's characteristic matrix [Born and Wolf §1.6; Macleod, Thin-Film
/// Optical Filters §2.2]: (B, C) = M (1, η₃), r = (η₁ B − C) / (η₁ B + C).
fn transfer_matrix_r(
    n1: f64,
    n2: f64,
    n3: f64,
    d: f64,
    lambda: f64,
    c: f64,
    pol: Polarisation,
) -> C {
    let (c2, c3) = (layer_cosine(n1, c, n2), layer_cosine(n1, c, n3));
    let (e1, e2, e3) = (
        admittance(n1, C::re(c), pol),
        admittance(n2, c2, pol),
        admittance(n3, c3, pol),
    );
    let delta = C::re(2.0 * PI * n2 * d / lambda).mul(c2);
    let (cos, sin) = (delta.cos(), delta.sin());
    let b = cos.add(C::i().mul(sin).mul(e3).div(e2));
    let cc = C::i().mul(e2).mul(sin).add(e3.mul(cos));
    let (num, den) = (e1.mul(b).sub(cc), e1.mul(b).add(cc));
    num.div(den)
}

/// The film's reflectance for unpolarised light, the mean of s and p.
fn film_reflectance(n1: f64, n2: f64, n3: f64, d: f64, lambda: f64, c: f64) -> f64 {
    let r = |pol| transfer_matrix_r(n1, n2, n3, d, lambda, c, pol).norm2();
    0.5 * (r(Polarisation::S) + r(Polarisation::P))
}

/// The bare interface n1 → n3 for unpolarised light, by Snell's law through the angles.
fn bare_interface(n1: f64, n3: f64, c: f64) -> f64 {
    let sin_t = n1 * (1.0 - c * c).sqrt() / n3;
    if sin_t >= 1.0 {
        return 1.0;
    }
    let ct = (1.0 - sin_t * sin_t).sqrt();
    let rs = (n1 * c - n3 * ct) / (n1 * c + n3 * ct);
    let rp = (n3 * c - n1 * ct) / (n3 * c + n1 * ct);
    0.5 * (rs * rs + rp * rp)
}

/// One lobe of Wyman, Sloan and Shirley's piecewise Gaussian.
fn piecewise_gaussian(x: f64, mu: f64, below: f64, above: f64) -> f64 {
    let s = if x < mu { below } else { above };
    (-0.5 * ((x - mu) / s).powi(2)).exp()
}

/// The CIE 1931 2° colour matching functions at λ nm, by Wyman, Sloan and Shirley 2013
/// ("Simple Analytic Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2),
/// the multi-lobe fit).
fn cie_1931(l: f64) -> [f64; 3] {
    let g = piecewise_gaussian;
    [
        1.056 * g(l, 599.8, 37.9, 31.0) + 0.362 * g(l, 442.0, 16.0, 26.7)
            - 0.065 * g(l, 501.1, 20.4, 26.2),
        0.821 * g(l, 568.8, 46.9, 40.5) + 0.286 * g(l, 530.9, 16.3, 31.1),
        1.217 * g(l, 437.0, 11.8, 36.0) + 0.681 * g(l, 459.0, 26.0, 13.8),
    ]
}

/// ∫ f(λ) x̄ȳz̄(λ) dλ over 360-830 nm, by Simpson's rule at 0.25 nm (the thickest film here,
/// 2.4 µm of index 2.5, turns its phase by at most 0.6 rad a nanometre).
fn spectral_xyz(f: impl Fn(f64) -> f64) -> [f64; 3] {
    let (a, b, n) = (360.0, 830.0, 1880);
    let h = (b - a) / n as f64;
    let mut xyz = [0.0; 3];
    for i in 0..=n {
        let l = a + h * i as f64;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (v, cmf) = (f(l), cie_1931(l));
        for k in 0..3 {
            xyz[k] += w * v * cmf[k] * h / 3.0;
        }
    }
    xyz
}

fn to_rec709(xyz: [f64; 3]) -> [f64; 3] {
    XYZ_TO_REC709.map(|row| row[0] * xyz[0] + row[1] * xyz[1] + row[2] * xyz[2])
}

/// The film's colour, exactly: for each channel, its spectral reflectance over a base of
/// that channel's index (a constant over the spectrum, as the extension reads base_f0), seen
/// under an equal-energy light in linear Rec. 709 and white-balanced there, so that a
/// spectrally flat reflectance ρ reads (ρ, ρ, ρ) as a renderer's white does.
fn exact_film_colour(c: f64, n1: f64, n2: f64, d: f64, base_f0: [f64; 3]) -> [f64; 3] {
    let white = to_rec709(spectral_xyz(|_| 1.0));
    let mut rgb = [0.0; 3];
    for ch in 0..3 {
        let s = base_f0[ch].sqrt();
        let n3 = (1.0 + s) / (1.0 - s);
        let colour = to_rec709(spectral_xyz(|l| film_reflectance(n1, n2, n3, d, l, c)));
        rgb[ch] = colour[ch] / white[ch];
    }
    rgb
}

fn approximate(c: f64, n1: f64, n2: f64, d: f64, base_f0: [f64; 3]) -> [f64; 3] {
    fresnel_iridescence::<f64>(c, n1, n2, d, DVec3::from(base_f0)).to_array()
}

#[test]
fn the_transfer_matrix_is_airys_sum() {
    // Airy's sum of the film's inner reflections, r = (r₁₂ + r₂₃ e^{iφ}) / (1 + r₁₂ r₂₃ e^{iφ})
    // with φ = 4π n₂ d cos θ₂ / λ: |r|² does not depend on the sign convention of φ.
    for (n1, n2, n3) in [
        (1.0, 1.3, 1.5),
        (1.0, 2.0, 1.5),
        (1.5, 1.33, 1.0),
        (1.0, 1.6, 4.0),
    ] {
        for c in [1.0, 0.8, 0.5, 0.2] {
            for d in [0.0, 80.0, 250.0, 1200.0] {
                for lambda in [400.0, 550.0, 700.0] {
                    let (c2, c3) = (layer_cosine(n1, c, n2).0, layer_cosine(n1, c, n3).0);
                    if layer_cosine(n1, c, n2).1 != 0.0 || layer_cosine(n1, c, n3).1 != 0.0 {
                        continue; // Airy's real form needs propagating waves in every layer
                    }
                    for (pol, e) in [
                        (Polarisation::S, [n1 * c, n2 * c2, n3 * c3]),
                        (Polarisation::P, [n1 / c, n2 / c2, n3 / c3]),
                    ] {
                        let r12 = (e[0] - e[1]) / (e[0] + e[1]);
                        let r23 = (e[1] - e[2]) / (e[1] + e[2]);
                        let phi = 4.0 * PI * n2 * d * c2 / lambda;
                        let airy = (r12 * r12 + r23 * r23 + 2.0 * r12 * r23 * phi.cos())
                            / (1.0 + (r12 * r23).powi(2) + 2.0 * r12 * r23 * phi.cos());
                        let tm = transfer_matrix_r(n1, n2, n3, d, lambda, c, pol).norm2();
                        assert!(
                            (tm - airy).abs() < 1e-12,
                            "{tm} against Airy's {airy} at {n1} {n2} {n3} c {c} d {d} λ {lambda}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_transfer_matrix_knows_its_special_films() {
    for lambda in [450.0, 550.0, 650.0] {
        // A quarter-wave film of index √(n₁ n₃) cancels the reflection at its wavelength.
        let n2 = 1.5f64.sqrt();
        let quarter = lambda / (4.0 * n2);
        assert!(film_reflectance(1.0, n2, 1.5, quarter, lambda, 1.0) < 1e-28);
        for c in [1.0, 0.7, 0.3] {
            // A half-wave film (in its own tilted thickness) is absent.
            let c2 = layer_cosine(1.0, c, 2.0).0;
            let half = lambda / (2.0 * 2.0 * c2);
            let bare = bare_interface(1.0, 1.5, c);
            assert!((film_reflectance(1.0, 2.0, 1.5, half, lambda, c) - bare).abs() < 1e-13);
            // A film of the outside's index, or of no thickness, is no film.
            assert!((film_reflectance(1.0, 1.0, 1.5, 300.0, lambda, c) - bare).abs() < 1e-13);
            assert!((film_reflectance(1.0, 2.0, 1.5, 0.0, lambda, c) - bare).abs() < 1e-13);
            // Energy: a lossless stack reflects at most what it receives, all of it past the
            // film's critical angle when the base is of the outside's index or less.
            let r = film_reflectance(1.5, 1.0, 1.5, 2000.0, lambda, 0.3);
            assert!((0.0..=1.0).contains(&r));
            assert!((film_reflectance(1.5, 1.2, 1.0, 300.0, lambda, 0.3) - 1.0).abs() < 1e-12);
        }
    }
    // The colour matching fit integrates as CIE 1931 does: the three areas nearly equal
    // (106.86, 106.86, 106.77 nm for the tabulated functions).
    let area = spectral_xyz(|_| 1.0);
    for a in area {
        assert!((a - 106.86).abs() < 1.5, "{area:?}");
    }
}

/// A thick film's colours average away: the Fourier terms decay and the film reflects the
/// constant term, the incoherent sum of its interfaces, R₁₂ + T₁₂₁² R₂₃ / (1 − R₁₂ R₂₃).
#[test]
fn a_thick_film_reflects_its_incoherent_sum() {
    for (n1, n2, f0) in [
        (1.0f64, 1.3f64, 0.04f64),
        (1.0, 2.0, 0.04),
        (1.5, 1.8, 0.9),
        (1.0, 1.5, 0.5),
    ] {
        for c in [1.0f64, 0.7, 0.3, 0.05] {
            let r12 = schlick(((n2 - n1) / (n2 + n1)).powi(2), 1.0, c);
            let c2 = (1.0 - (n1 / n2).powi(2) * (1.0 - c * c)).sqrt();
            let n3 = (1.0 + f64::sqrt(f0)) / (1.0 - f64::sqrt(f0));
            let r23 = schlick(((n3 - n2) / (n3 + n2)).powi(2), 1.0, c2);
            let incoherent = r12 + (1.0 - r12).powi(2) * r23 / (1.0 - r12 * r23);
            let thick = approximate(c, n1, n2, 1e5, [f0; 3]);
            for t in thick {
                assert!(
                    (t - incoherent).abs() < 1e-12,
                    "{t} against {incoherent} at {n1} {n2} {f0} c {c}"
                );
            }
        }
    }
}

/// The extension's approximation against the exact film, over the thicknesses it is authored
/// at (0 to 1.2 µm) and two bases: glTF's default dielectric (ior 1.5) and a gold-like metal
/// read as the extension reads it (a real index per channel from f0).
fn model_error(c: f64, n2: f64, base_f0: [f64; 3]) -> (f64, f64) {
    let mut worst: f64 = 0.0;
    let mut sum = 0.0;
    let thicknesses: Vec<f64> = (0..=24).map(|k| 50.0 * k as f64).collect();
    for &d in &thicknesses {
        let exact = exact_film_colour(c, 1.0, n2, d, base_f0);
        let approx = approximate(c, 1.0, n2, d, base_f0);
        for k in 0..3 {
            let e = (approx[k] - exact[k]).abs();
            worst = worst.max(e);
            sum += e;
        }
    }
    (worst, sum / (3 * thicknesses.len()) as f64)
}

/// (cos θ₁, film ior, base f0, the base's name, bound on the worst channel, on the mean).
type Case = (f64, f64, [f64; 3], &'static str, f64, f64);

#[test]
fn the_approximation_stays_near_the_exact_film() {
    let dielectric = [0.04; 3];
    let gold = [1.0, 0.71, 0.29].map(|x: f64| x.min(BASE_F0_MAX));
    // The measured errors (README, "Terms of glTF's material extensions") and a quarter more.
    let cases: [Case; 8] = [
        (1.0, 1.3, dielectric, "dielectric", 0.0075, 0.0022),
        (0.5, 1.3, dielectric, "dielectric", 0.023, 0.0086),
        (1.0, 2.0, dielectric, "dielectric", 0.031, 0.0083),
        (0.5, 2.0, dielectric, "dielectric", 0.086, 0.028),
        (0.2, 2.0, dielectric, "dielectric", 0.17, 0.048),
        (1.0, 1.3, gold, "gold", 0.012, 0.0039),
        (0.5, 1.3, gold, "gold", 0.093, 0.025),
        (0.5, 2.0, gold, "gold", 0.083, 0.019),
    ];
    for (c, n2, base, name, worst_bound, mean_bound) in cases {
        let (worst, mean) = model_error(c, n2, base);
        println!("cos θ {c}, film {n2}, {name}: worst {worst:.4}, mean {mean:.4}");
        assert!(
            worst <= worst_bound && mean <= mean_bound,
            "cos θ {c}, film {n2}, {name}: worst {worst}, mean {mean}"
        );
    }
}

/// Half of the error at normal incidence is the white of the Fourier terms: the extension
/// takes the constant term as grey but its sensitivities are XYZ of an equal-energy spectrum
/// converted to Rec. 709, (1.205, 0.948, 0.910) at zero path. Dividing them by that white
/// halves the worst error (Schlick is exact at normal incidence, and orders past the second
/// change nothing here).
#[test]
fn the_fourier_terms_are_not_white_balanced() {
    let white = iridescence_sensitivity::<f64>(0.0, DVec3::ZERO);
    let expected = DVec3::new(1.2054, 0.9483, 0.9100);
    assert!((white - expected).abs().max_element() < 1e-3, "{white}");
    let (n2, f0) = (2.0f64, 0.04f64);
    let r12 = ((n2 - 1.0) / (n2 + 1.0)).powi(2);
    let n3 = (1.0 + f0.sqrt()) / (1.0 - f0.sqrt());
    let r23 = ((n3 - n2) / (n3 + n2)).powi(2);
    let (t, r123) = (1.0 - r12, r12 * r23);
    let rs = t * t * r23 / (1.0 - r123);
    let (mut spec, mut balanced) = (0.0f64, 0.0f64);
    for k in 0..=24 {
        let d = 50.0 * k as f64;
        let exact = exact_film_colour(1.0, 1.0, n2, d, [f0; 3]);
        let approx = approximate(1.0, 1.0, n2, d, [f0; 3]);
        // The same series with each sensitivity divided by the white, phase π + π.
        let s1 = iridescence_sensitivity::<f64>(2.0 * n2 * d, DVec3::splat(2.0 * PI)) / white;
        let s2 = iridescence_sensitivity::<f64>(4.0 * n2 * d, DVec3::splat(4.0 * PI)) / white;
        let cm = rs - t;
        let own = DVec3::splat(r12 + rs) + 2.0 * cm * r123.sqrt() * s1 + 2.0 * cm * r123 * s2;
        for ch in 0..3 {
            spec = spec.max((approx[ch] - exact[ch]).abs());
            balanced = balanced.max((own[ch] - exact[ch]).abs());
        }
    }
    println!(
        "normal incidence, film 2 over ior 1.5: {spec:.4} as specified, {balanced:.4} balanced"
    );
    assert!(balanced < 0.55 * spec, "{balanced} against {spec}");
}

/// The extension's model jumps where the base's index crosses the film's: Schlick gives a
/// vanishing interface a reflectance (1 − cos θ₂)⁵ of its own, and the phase φ₂₃ flips
/// from π to 0 there. The exact film is continuous.
#[test]
fn the_model_jumps_where_the_base_meets_the_film() {
    let (c, n2, d) = (0.5, 1.5, 300.0);
    let film_f0 = ((n2 - 1.0f64) / (n2 + 1.0)).powi(2);
    let below = approximate(c, 1.0, n2, d, [film_f0 * (1.0 - 1e-9); 3]);
    let above = approximate(c, 1.0, n2, d, [film_f0 * (1.0 + 1e-9); 3]);
    let jump = (DVec3::from(below) - DVec3::from(above))
        .abs()
        .max_element();
    let exact = |f0: f64| exact_film_colour(c, 1.0, n2, d, [f0; 3]);
    let exact_jump = (DVec3::from(exact(film_f0 * (1.0 - 1e-9)))
        - DVec3::from(exact(film_f0 * (1.0 + 1e-9))))
    .abs()
    .max_element();
    println!("at cos θ {c}, film {n2}, {d} nm: the model jumps by {jump:.4}, the exact film by {exact_jump:.1e}");
    assert!(jump > 0.01 && exact_jump < 1e-6);
}

/// Every result is a reflectance: finite, in [0, 1], over the measured domain and past it.
#[test]
fn the_film_reflects_a_share() {
    let mut highest: f64 = 0.0;
    for c in [0.0, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0] {
        for n1 in [1.0, 1.33, 1.5, 2.0] {
            for n2 in [1.0, 1.2, 1.3, 1.5, 1.8, 2.4, 3.0] {
                for d in [
                    0.0, 10.0, 50.0, 100.0, 200.0, 300.0, 400.0, 600.0, 800.0, 1200.0, 2400.0,
                ] {
                    for f0 in [0.0, 0.02, 0.04, 0.2, 0.5, 0.9, 1.0] {
                        for v in approximate(c, n1, n2, d, [f0, 1.0 - f0, 0.5]) {
                            assert!(v.is_finite() && v >= 0.0);
                            highest = highest.max(v);
                        }
                    }
                }
            }
        }
    }
    println!("highest reflectance: {highest}");
    assert!(highest <= 1.0, "{highest}");
}

/// The `f32` term keeps to 2e-5 of the `f64` one away from the film's critical angle
/// (cos² θ₂ ≥ 0.01); the bound's absolute part, the exact dielectric's near its critical
/// angle, carries the rows nearer, where cos θ₂ has a square-root singularity.
#[test]
fn f32_error_away_from_the_critical_angle() {
    let mut rng = refshade::inputs::SplitMix64::new(0x1121_D35C);
    let mut next = || rng.next_f64();
    let (mut far, mut near): (f64, f64) = (0.0, 0.0);
    for _ in 0..300_000 {
        let c = next() as f32;
        let (n1, n2) = ((1.0 + 2.0 * next()) as f32, (1.0 + 2.0 * next()) as f32);
        let d = (2400.0 * next()) as f32;
        let f0 = Vec3::new(next() as f32, next() as f32, next() as f32);
        let single = fresnel_iridescence::<f32>(c, n1, n2, d, f0).as_dvec3();
        let double =
            fresnel_iridescence::<f64>(c.into(), n1.into(), n2.into(), d.into(), f0.as_dvec3());
        let error = (single - double).abs().max_element();
        let cos2_sq = 1.0 - (f64::from(n1) / f64::from(n2)).powi(2) * (1.0 - f64::from(c).powi(2));
        if cos2_sq >= 0.01 {
            far = far.max(error);
        } else {
            near = near.max(error);
        }
    }
    println!("f32 error: {far:.2e} away from the critical angle, {near:.2e} near it");
    assert!(far <= 2e-5, "{far}");
    assert!(near <= CRITICAL_ANGLE_ABS, "{near}");
}
