//! Environments: cube-map orientation and seams, the equirectangular round trip, the
//! prefilter (constant, firefly-free, energy-keeping), SH projection and irradiance, and
//! the typed errors of bad files.

use approx::assert_abs_diff_eq;
use std::f64::consts::PI;

use glam::DVec3;
use refshade::env::{self, face_direction, face_of, Cube, Equirect, PrefilterMethod, Source};
use refshade::Roughness;

fn smooth(d: DVec3) -> [f32; 3] {
    let v = 1.0 + 0.5 * d.y + 0.3 * d.x - 0.2 * d.z * d.x;
    [v as f32, (2.0 * v) as f32, 0.5]
}

#[test]
fn cube_faces_follow_webgpu_and_vulkan() {
    // Face order +X, −X, +Y, −Y, +Z, −Z; texel (0, 0) is the top-left as Vulkan samples it.
    let axes = [
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    for (f, axis) in axes.iter().enumerate() {
        assert!((face_direction(f, 0.0, 0.0) - *axis).length() < 1e-15);
        for (sc, tc) in [(-0.9, 0.3), (0.5, -0.7), (0.0, 0.99)] {
            let (g, s, t) = face_of(face_direction(f, sc, tc));
            assert_eq!(g, f);
            assert!((s - sc).abs() < 1e-12 && (t - tc).abs() < 1e-12);
        }
    }
    let corner = |f: usize| Cube::texel_direction(2, f, 0, 0);
    let sign = |d: DVec3| (d.x.signum(), d.y.signum(), d.z.signum());
    // Vulkan §16.5.4: +X face has s along −z, t along −y; +Y: s along +x, t along +z; +Z: s along +x, t along −y.
    assert_eq!(sign(corner(0)), (1.0, 1.0, 1.0));
    assert_eq!(sign(corner(1)), (-1.0, 1.0, -1.0));
    assert_eq!(sign(corner(2)), (-1.0, 1.0, -1.0));
    assert_eq!(sign(corner(3)), (-1.0, -1.0, 1.0));
    assert_eq!(sign(corner(4)), (-1.0, 1.0, 1.0));
    assert_eq!(sign(corner(5)), (1.0, 1.0, -1.0));
    let total: f64 = Cube::from_fn(16, |_| [1.0; 3])
        .texels()
        .map(|(_, w, _)| w)
        .sum();
    assert_abs_diff_eq!(total, 4.0 * PI, epsilon = 1e-12);
}

#[test]
fn cube_sampling_has_no_seams_and_round_trips_through_equirect() {
    let cube = Cube::from_fn(64, smooth);
    // Just either side of every edge and corner the bilinear sample is continuous.
    let mut worst_seam = 0.0f32;
    for f in 0..6 {
        // Along every edge, short of the corners (where three faces meet and a bilinear
        // footprint has no square shape).
        for k in 1..32 {
            let t = -0.95 + 1.9 * k as f64 / 32.0;
            for (sc, tc) in [(1.0, t), (-1.0, t), (t, 1.0), (t, -1.0)] {
                let d = face_direction(f, sc, tc);
                let side = d.cross(DVec3::new(0.3, 0.7, 0.2)).normalize() * 1e-6;
                let (a, b) = (cube.sample(d + side), cube.sample(d - side));
                worst_seam = worst_seam.max((a[0] - b[0]).abs().max((a[1] - b[1]).abs()));
            }
        }
    }
    assert!(worst_seam < 1e-4, "seam {worst_seam}");
    let image = Equirect::from_cube(&cube, 256);
    let back = Cube::from_equirect(&image, 32);
    for (d, _, t) in back.texels() {
        let want = smooth(d);
        assert!(
            (t[0] - want[0]).abs() < 2e-3 && (t[1] - want[1]).abs() < 4e-3,
            "{d}: {t:?} vs {want:?}"
        );
    }
    // The equirectangular convention: the top row is +Y, the centre column looks along −Z.
    assert!((Equirect::direction(0.5, 0.5) - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
    assert!((Equirect::direction(0.3, 0.0) - DVec3::Y).length() < 1e-12);
}

#[test]
fn uniform_environment_prefilters_to_itself_and_irradiates_pi_l() {
    let l = [1.5f32, 0.25, 3.0];
    let cube = Source::Uniform(l).to_cube(32);
    for method in [
        PrefilterMethod::Convolution,
        PrefilterMethod::ImportanceSampled { samples: 64 },
    ] {
        let levels = env::prefilter(&cube, 6, method, &|_| {}).unwrap();
        assert_eq!(levels.len(), 6);
        for (k, level) in levels.iter().enumerate() {
            assert_eq!(level.size, (32 >> k).max(1));
            for (_, _, t) in level.texels() {
                for c in 0..3 {
                    assert!(
                        (t[c] - l[c]).abs() <= 1e-6 * l[c],
                        "{method:?} level {k}: {t:?}"
                    );
                }
            }
        }
    }
    let sh = env::project_sh9(&cube);
    for n in [DVec3::Y, DVec3::new(0.6, 0.0, -0.8), -DVec3::Z] {
        let e = env::sh9_irradiance_at(&sh, n);
        for c in 0..3 {
            assert!((e[c] - PI * l[c] as f64).abs() < 1e-9, "{n}: {e:?}");
        }
    }
}

/// The largest ratio of a texel to the brightest of its eight neighbours, over the faces'
/// interiors: an isolated firefly makes it large, a smooth blob keeps it near 1.
fn worst_isolation(level: &Cube) -> f32 {
    let n = level.size;
    let mut worst = 0.0f32;
    for face in &level.faces {
        for y in 1..n.saturating_sub(1) {
            for x in 1..n - 1 {
                let mut brightest = 0.0f32;
                for (dx, dy) in [
                    (-1i64, -1i64),
                    (0, -1),
                    (1, -1),
                    (-1, 0),
                    (1, 0),
                    (-1, 1),
                    (0, 1),
                    (1, 1),
                ] {
                    brightest = brightest
                        .max(face[((y as i64 + dy) as usize) * n + (x as i64 + dx) as usize][0]);
                }
                worst = worst.max(face[y * n + x][0] / brightest.max(1e-6));
            }
        }
    }
    worst
}

#[test]
fn a_bright_texel_spreads_smoothly_and_keeps_its_energy() {
    let mut cube = Cube::from_fn(32, |_| [0.01; 3]);
    cube.faces[4][16 * 32 + 11] = [5000.0; 3];
    let levels = env::prefilter(&cube, 6, PrefilterMethod::Convolution, &|_| {}).unwrap();
    let energy = |c: &Cube| c.stats().2[0];
    let total = energy(&levels[0]);
    let ratios: Vec<f64> = levels.iter().map(|l| energy(l) / total).collect();
    let isolation: Vec<f32> = levels.iter().map(worst_isolation).collect();
    println!("energy of each level / the environment's: {ratios:.5?}; isolation: {isolation:.2?}");
    for k in 1..levels.len() {
        // Energy: a single texel is the hardest case (all of its energy sits in one cell of
        // every mip); every level keeps it within 0.5%.
        assert!(
            (ratios[k] - 1.0).abs() < 5e-3,
            "level {k}: energy ratio {}",
            ratios[k]
        );
        // No fireflies: no texel stands out from its brightest neighbour by more than 3×. (At
        // level 1 the true lobe is about a texel wide, so its peak stands above its
        // neighbours; undersampled fireflies stand out by orders of magnitude.)
        assert!(
            isolation[k] < 3.0,
            "level {k}: a texel {}× its brightest neighbour",
            isolation[k]
        );
    }
}

#[test]
fn a_smooth_environment_keeps_its_energy_at_every_level() {
    let levels = env::prefilter(
        &Cube::from_fn(64, smooth),
        6,
        PrefilterMethod::Convolution,
        &|_| {},
    )
    .unwrap();
    let total = levels[0].stats().2[0];
    for (k, level) in levels.iter().enumerate() {
        let ratio = level.stats().2[0] / total;
        assert!((ratio - 1.0).abs() < 1e-4, "level {k}: {ratio}");
    }
}

/// The split-sum kernel D(n·h) μ / 4 of [`env::prefilter`], written out here: GGX with
/// α = r², (n·h)² = (1 + μ)/2.
fn kernel(mu: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    let nh2 = 0.5 * (1.0 + mu);
    let d = nh2 * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d) * mu / 4.0
}

/// λ_l = ∫ K(μ) P_l(μ) dμ / ∫ K(μ) dμ over μ ∈ [0, 1] (Funk-Hecke: a zonal kernel scales a
/// degree-l harmonic by λ_l), by Gauss-Legendre on panels graded towards μ = 1 where a narrow
/// lobe lives.
fn funk_hecke(alpha: f64, legendre: impl Fn(f64) -> f64) -> f64 {
    let rule = refshade::quadrature::gauss_legendre(24);
    let mut breaks = vec![0.0];
    let mut gap = 1.0;
    while gap > 1e-7 {
        gap *= 0.5;
        breaks.push(1.0 - gap);
    }
    breaks.push(1.0);
    let integral =
        |f: &dyn Fn(f64) -> f64| refshade::quadrature::integrate_panels(&breaks, &rule, f);
    integral(&|mu| kernel(mu, alpha) * legendre(mu)) / integral(&|mu| kernel(mu, alpha))
}

#[test]
fn convolution_follows_the_funk_hecke_closed_form_texel_by_texel() {
    // smooth = 1 + 0.5 y + 0.3 x − 0.2 zx: degree 0, 1 and 2 harmonics (zx is one), so each
    // level is 1 + λ₁ (0.5 y + 0.3 x) − 0.2 λ₂ zx at its texels, averaged over each texel.
    let levels = env::prefilter(
        &Cube::from_fn(64, smooth),
        6,
        PrefilterMethod::Convolution,
        &|_| {},
    )
    .unwrap();
    for (k, level) in levels.iter().enumerate().skip(1) {
        let alpha = env::level_roughness(k, 6).powi(2);
        let l1 = funk_hecke(alpha, |mu| mu);
        let l2 = funk_hecke(alpha, |mu| 0.5 * (3.0 * mu * mu - 1.0));
        let closed_form = |n: DVec3| 1.0 + l1 * (0.5 * n.y + 0.3 * n.x) - 0.2 * l2 * n.z * n.x;
        let mut worst = 0.0f64;
        for (face, texels) in level.faces.iter().enumerate() {
            for (i, t) in texels.iter().enumerate() {
                let want = texel_mean(
                    level.size,
                    face,
                    i % level.size,
                    i / level.size,
                    closed_form,
                );
                worst = worst.max((t[0] as f64 - want).abs() / want);
            }
        }
        println!("level {k}: λ₁ {l1:.6}, λ₂ {l2:.6}, worst relative error {worst:.2e}");
        // Measured: 2.9e-3, 1.4e-2, 2.2e-2, 1.7e-2 and 1.5e-2 at levels 1 to 5. The tail's coarse
        // cells read the kernel at their centres times their mean radiance, which misses the
        // covariance of the two across a cell (Karis's estimator at 4096 samples is within 1e-3
        // here; the energy tests above are what the convolution wins).
        let bound = [0.0, 4e-3, 2e-2, 3e-2, 2.5e-2, 2e-2][k];
        assert!(worst < bound, "level {k}: {worst}");
    }
}

/// The solid-angle mean of `f` over texel (x, y) of `face` of a cube of `size`, by the
/// midpoint rule on a 32 × 32 grid with the face's area element (1 + s² + t²)^(−3/2).
fn texel_mean(size: usize, face: usize, x: usize, y: usize, f: impl Fn(DVec3) -> f64) -> f64 {
    let q = 32;
    let side = 2.0 / (size * q) as f64;
    let (mut sum, mut weight) = (0.0, 0.0);
    for j in 0..q {
        for i in 0..q {
            let sc = (x * q + i) as f64 * side - 1.0 + 0.5 * side;
            let tc = (y * q + j) as f64 * side - 1.0 + 0.5 * side;
            let w = (1.0 + sc * sc + tc * tc).powf(-1.5);
            sum += w * f(face_direction(face, sc, tc));
            weight += w;
        }
    }
    sum / weight
}

/// An equirectangular sky of 0.25 with a disc of `radiance` and angular radius `radius_deg`
/// towards `sun`, `width` × `width / 2` pixels, each pixel inside or outside by its centre.
fn sun_sky(sun: DVec3, radius_deg: f64, radiance: f32, width: usize) -> Equirect {
    let (sun, cos_radius) = (sun.normalize(), radius_deg.to_radians().cos());
    let height = width / 2;
    let pixels = (0..width * height)
        .map(|k| {
            let d = Equirect::direction(
                ((k % width) as f64 + 0.5) / width as f64,
                ((k / width) as f64 + 0.5) / height as f64,
            );
            if d.dot(sun) > cos_radius {
                [radiance; 3]
            } else {
                [0.25; 3]
            }
        })
        .collect();
    Equirect {
        width,
        height,
        pixels,
    }
}

#[test]
fn a_sun_keeps_its_energy_at_every_level_wherever_it_sits_on_the_cube() {
    // A 3° sun of 1000 over a 0.25 sky holds 41% of the energy. At a face's centre (a texel
    // corner), on an edge and at a corner of the cube; at 64 and 128 texels.
    let places = [
        ("face", DVec3::new(0.01, 0.02, 1.0)),
        ("edge", DVec3::new(1.0, 0.02, 1.0)),
        ("corner", DVec3::new(1.0, 1.0, 1.0)),
    ];
    for (place, sun) in places {
        let image = sun_sky(sun, 1.5, 1000.0, 1024);
        let source = image.stats().2[0];
        for size in [64, 128] {
            let cube = Cube::from_equirect(&image, size);
            let levels =
                env::prefilter_owned(cube, 6, PrefilterMethod::Convolution, &|_| {}).unwrap();
            let level0 = levels[0].stats().2[0];
            let drift: Vec<f64> = levels
                .iter()
                .map(|l| l.stats().2[0] / level0 - 1.0)
                .collect();
            println!(
                "{place} {size}: level 0 / source − 1 = {:+.5}; levels / level 0 − 1 = {drift:+.5?}",
                level0 / source - 1.0
            );
            assert!(
                (level0 / source - 1.0).abs() < 1e-3,
                "{place} {size}: level 0 {level0} vs {source}"
            );
            for (k, d) in drift.iter().enumerate() {
                assert!(d.abs() < 1e-3, "{place} {size}: level {k} drifts {d:+.5}");
            }
        }
    }
}

/// The mean of [`env::builtin_sky`] over the sphere, independently: its sun disc (1000 ×
/// (1, 0.9, 0.7) within 1.5° of its direction, all above the horizon) in closed form, the
/// rest by Gauss-Legendre in (cos θ, φ) with the horizon as a panel edge.
fn builtin_sky_mean() -> f64 {
    let sun = DVec3::new(0.3, 0.57, -0.76).normalize();
    let cos_disc = 1.5f64.to_radians().cos();
    let disc = 1000.0 * 2.0 * PI * (1.0 - cos_disc);
    let rule = refshade::quadrature::gauss_legendre(32);
    let z_breaks: Vec<f64> = (0..=64).map(|i| -1.0 + i as f64 / 32.0).collect();
    let phi_breaks: Vec<f64> = (0..=128).map(|i| 2.0 * PI * i as f64 / 128.0).collect();
    let rest = refshade::quadrature::integrate_panels(&z_breaks, &rule, |z| {
        let s = (1.0 - z * z).max(0.0).sqrt();
        refshade::quadrature::integrate_panels(&phi_breaks, &rule, |phi| {
            let d = DVec3::new(s * phi.cos(), z, s * phi.sin());
            let inside = d.dot(sun) > cos_disc;
            env::builtin_sky(d)[0] as f64 - if inside { 1000.0 } else { 0.0 }
        })
    });
    (disc + rest) / (4.0 * PI)
}

#[test]
fn the_builtin_sky_keeps_its_energy_from_the_source_to_every_level() {
    let source = builtin_sky_mean();
    for size in [64, 128] {
        let levels = env::prefilter_owned(
            Source::Builtin.to_cube(size),
            6,
            PrefilterMethod::Convolution,
            &|_| {},
        )
        .unwrap();
        let level0 = levels[0].stats().2[0];
        println!("builtin {size}: level 0 {level0:.6} vs the sky's {source:.6}");
        assert!(
            (level0 / source - 1.0).abs() < 1e-3,
            "{size}: {level0} vs {source}"
        );
        for (k, l) in levels.iter().enumerate() {
            let d = l.stats().2[0] / level0 - 1.0;
            assert!(d.abs() < 1e-3, "{size}: level {k} drifts {d:+.5}");
        }
    }
}

#[test]
fn analytic_environment_projects_onto_its_sh_coefficients() {
    // L = Σ a_k Y_k with the real basis written out here, independently of refshade's.
    let a = [2.0, 0.5, -0.3, 0.8, 0.1, -0.2, 0.4, 0.05, -0.15];
    let basis = |d: DVec3| {
        let (x, y, z) = (d.x, d.y, d.z);
        [
            0.5 / PI.sqrt(),
            (3.0 / (4.0 * PI)).sqrt() * y,
            (3.0 / (4.0 * PI)).sqrt() * z,
            (3.0 / (4.0 * PI)).sqrt() * x,
            (15.0 / (4.0 * PI)).sqrt() * x * y,
            (15.0 / (4.0 * PI)).sqrt() * y * z,
            (5.0 / (16.0 * PI)).sqrt() * (3.0 * z * z - 1.0),
            (15.0 / (4.0 * PI)).sqrt() * x * z,
            (15.0 / (16.0 * PI)).sqrt() * (x * x - y * y),
        ]
    };
    let cube = Cube::from_fn(64, |d| {
        let v: f64 = basis(d).iter().zip(a).map(|(y, a)| y * a).sum();
        [v as f32; 3]
    });
    let sh = env::project_sh9(&cube);
    for k in 0..9 {
        assert!(
            (sh[k][0] - a[k]).abs() < 2e-3,
            "coefficient {k}: {} vs {}",
            sh[k][0],
            a[k]
        );
    }
    // Its irradiance matches the brute-force cosine convolution.
    let irradiance = env::irradiance_cube(
        &Cube::from_fn(16, |d| {
            let v: f64 = basis(d).iter().zip(a).map(|(y, a)| y * a).sum();
            [v as f32; 3]
        }),
        4,
    );
    for (n, _, e) in irradiance.texels() {
        let sh_e = env::sh9_irradiance_at(&sh, n)[0];
        assert!(
            (e[0] as f64 - sh_e).abs() < 0.01 * sh_e.abs().max(1.0),
            "{n}: {} vs {sh_e}",
            e[0]
        );
    }
}

#[test]
fn baker_levels_and_the_reader_agree_on_lod() {
    for levels in 1..=16usize {
        for level in 0..levels {
            let r = env::level_roughness(level, levels);
            assert_eq!(
                refshade::ibl::roughness_to_lod(Roughness(r), levels as u32),
                level as f64
            );
            // The WGSL reader computes in f32: within an ulp of the level.
            let lod32 = refshade::ibl::roughness_to_lod(Roughness(r as f32), levels as u32);
            assert!(
                (lod32 - level as f32).abs() <= f32::EPSILON * level as f32,
                "{levels} levels, level {level}: {lod32}"
            );
        }
    }
}

#[test]
fn builtin_environment_is_hdr_and_specs_parse() {
    let (_, max, mean) = Source::Builtin.to_cube(128).stats();
    assert!(max[0] > 100.0, "a sun well above 1: {max:?}");
    assert!(mean[0] > 0.1 && mean[0] < 10.0);
    assert_eq!(
        Source::parse("uniform:1,2,3"),
        Some(Ok(Source::Uniform([1.0, 2.0, 3.0])))
    );
    assert!(matches!(Source::parse("uniform:1,-2,3"), Some(Err(_))));
    assert!(matches!(Source::parse("uniform:1,2"), Some(Err(_))));
    assert_eq!(Source::parse("sky.hdr"), None);
}

#[cfg(feature = "io")]
#[test]
fn bad_files_give_typed_errors_that_name_them() {
    let dir = std::env::temp_dir().join(format!("refshade-env-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.hdr");
    assert!(matches!(
        env::load(&missing),
        Err(env::EnvError::Read { .. })
    ));
    let garbage = dir.join("garbage.hdr");
    std::fs::write(&garbage, b"#?RADIANCE\nnot really\n").unwrap();
    let e = env::load(&garbage).unwrap_err();
    assert!(
        matches!(e, env::EnvError::Decode { .. }) && e.to_string().contains("garbage.hdr"),
        "{e}"
    );
    let truncated = dir.join("truncated.exr");
    std::fs::write(&truncated, [0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0]).unwrap();
    assert!(matches!(
        env::load(&truncated),
        Err(env::EnvError::Decode { .. })
    ));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn prefiltering_in_place_gives_the_same_levels() {
    let cube = Source::Builtin.to_cube(16);
    let method = PrefilterMethod::Convolution;
    let borrowed = env::prefilter(&cube, 4, method, &|_| {}).unwrap();
    let owned = env::prefilter_owned(cube.clone(), 4, method, &|_| {}).unwrap();
    assert!(borrowed == owned);
    assert!(owned[0] == cube);
    assert_eq!(
        env::prefilter_owned(cube.clone(), 0, method, &|_| {}),
        Err(env::EnvError::Levels(0))
    );
    let no_samples = PrefilterMethod::ImportanceSampled { samples: 0 };
    assert_eq!(
        env::prefilter(&cube, 4, no_samples, &|_| {}),
        Err(env::EnvError::Samples(0))
    );
    let odd = Cube::from_fn(12, |_| [1.0; 3]);
    let e = env::prefilter(&odd, 4, method, &|_| {}).unwrap_err();
    assert_eq!(e, env::EnvError::Size(12));
    assert!(e.to_string().contains("power-of-two"), "{e}");
}
