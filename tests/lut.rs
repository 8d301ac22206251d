//! The DFG LUT baker: accuracy against independent quadrature at the default settings, and
//! docs/SPEC.md's layout (axes, texel centres, corners).

mod common;

use refshade::ibl::DfgModel;
use refshade::lut::{DfgLut, LutMethod, LUT_DEFAULT_SAMPLES};

fn bake(model: DfgModel, size: usize, samples: u32) -> DfgLut {
    DfgLut::bake_with(model, size, LutMethod::MonteCarlo { samples }, &|_| {}).unwrap()
}

#[test]
fn default_lut_is_within_1e4_of_the_integral_at_every_texel() {
    // Every texel of a 16 × 16 LUT, and the edge and corner texels of a 128 × 128 one
    // (where n·v and r come closest to 0), both models.
    let mut worst = 0.0f64;
    for (m, model) in DfgModel::ALL.iter().copied().enumerate() {
        let lut = bake(model, 16, LUT_DEFAULT_SAMPLES);
        let mut points: Vec<(f64, f64, [f64; 2])> = Vec::new();
        for j in 0..16 {
            for i in 0..16 {
                points.push((DfgLut::centre(i, 16), DfgLut::centre(j, 16), lut.get(i, j)));
            }
        }
        for (i, j) in [
            (0, 0),
            (1, 0),
            (0, 1),
            (0, 3),
            (3, 0),
            (0, 127),
            (127, 0),
            (127, 127),
            (5, 9),
            (64, 2),
        ] {
            let (nv, r) = (DfgLut::centre(i, 128), DfgLut::centre(j, 128));
            let v =
                refshade::ibl::dfg::<f64>(nv, refshade::Roughness(r), model, LUT_DEFAULT_SAMPLES);
            points.push((nv, r, [v.x, v.y]));
        }
        for (nv, r, [scale, bias]) in points {
            let (s, b) = common::dfg_quadrature(nv, r, m == 1);
            let err = (scale - s).abs().max((bias - b).abs());
            worst = worst.max(err);
            assert!(
                err <= 1e-4,
                "{} n·v {nv} r {r}: ({scale}, {bias}) vs ({s}, {b})",
                model.name()
            );
        }
    }
    println!("default LUT: max |error| {worst:.2e} against quadrature");
}

#[test]
fn lut_layout_follows_spec() {
    let n = 32;
    let lut = bake(DfgModel::SchlickGgx, n, 1024);
    assert_eq!(lut.texels.len(), n * n);
    assert_eq!(DfgLut::centre(0, n), 0.5 / n as f64);
    assert_eq!(DfgLut::centre(n - 1, n), 1.0 - 0.5 / n as f64);
    let sum = |i, j| {
        let [s, b] = lut.get(i, j);
        s + b
    };
    // Row 0 is roughness ≈ 0: nearly a mirror, whose directional albedo at f0 = 1 is 1 (less
    // the Schlick G of k = r²/2 at grazing n·v).
    for i in 0..n {
        assert!(
            (sum(i, 0) - 1.0).abs() < 0.02,
            "row 0 column {i}: {}",
            sum(i, 0)
        );
    }
    // Column n − 1 is n·v ≈ 1: no Fresnel boost, so bias ≈ 0 at low roughness ...
    assert!(lut.get(n - 1, 0)[1] < 1e-6 && lut.get(n - 1, 0)[0] > 0.99);
    // ... and column 0 is grazing: on the mirror row v·h = n·v, so bias / (scale + bias) is
    // the Schlick weight (1 − n·v)⁵ ≈ 0.92.
    let grazing = (1.0 - DfgLut::centre(0, n)).powi(5);
    assert!(
        (lut.get(0, 0)[1] / sum(0, 0) - grazing).abs() < 1e-3,
        "{:?}",
        lut.get(0, 0)
    );
    // The rough corner loses energy to the Schlick-GGX term.
    assert!(sum(n - 1, n - 1) < 0.4);
    // Each texel is the catalogue's dfg at its centre.
    let v = refshade::ibl::dfg::<f64>(
        DfgLut::centre(7, n),
        refshade::Roughness(DfgLut::centre(20, n)),
        DfgModel::SchlickGgx,
        1024,
    );
    assert_eq!(lut.get(7, 20), [v.x, v.y]);
}

#[test]
fn csv_export_has_specs_columns_and_round_trips() {
    let lut = bake(DfgModel::HeightCorrelated, 4, 256);
    let csv = lut.to_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("i,j,n_dot_v,roughness,scale,bias"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 16);
    for row in rows {
        let (i, j) = (row[0] as usize, row[1] as usize);
        assert_eq!(row[2], DfgLut::centre(i, 4));
        assert_eq!(row[3], DfgLut::centre(j, 4));
        assert_eq!([row[4], row[5]], lut.get(i, j));
    }
}

#[test]
fn bad_sizes_and_sample_counts_are_errors() {
    let mc = |samples| LutMethod::MonteCarlo { samples };
    assert!(DfgLut::bake_with(DfgModel::SchlickGgx, 0, mc(16), &|_| {}).is_err());
    assert!(DfgLut::bake_with(DfgModel::SchlickGgx, 8, mc(0), &|_| {}).is_err());
    assert!(DfgLut::bake_with(DfgModel::SchlickGgx, 100_000, mc(16), &|_| {}).is_err());
    assert!(DfgLut::bake(DfgModel::SchlickGgx, 0, &|_| {}).is_err());
}

#[test]
fn multiscatter_compensation_passes_the_white_furnace() {
    // f0 = 1 (a white metal): the single-scattering lobe's directional albedo E_ss, by
    // quadrature, times the compensation 1 + f0 (1/E − 1) with E from the DFG term, and the
    // IBL form FssEss + FmsEms, both stay within 2% of 1 for every roughness and n·v ≥ 0.1.
    use glam::{DVec2, DVec3};
    use refshade::ibl::{dfg, energy_compensation, multiscatter_ibl};
    let mut worst: f64 = 0.0;
    for nv in [0.1, 0.2, 0.4, 0.7, 1.0] {
        for r in [0.0f64, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0] {
            let alpha = (r * r).max(1e-4);
            let e_ss = common::directional_albedo(nv, alpha, |c| {
                common::d_ggx(c.n_dot_h, alpha) * common::v_correlated(c.n_dot_v, c.n_dot_l, alpha)
            });
            let lut = dfg::<f64>(nv, refshade::Roughness(r), DfgModel::HeightCorrelated, 4096);
            let direct = e_ss * energy_compensation::<f64>(DVec3::ONE, lut.x + lut.y).x;
            let ibl = multiscatter_ibl::<f64>(DVec3::ONE, DVec2::new(lut.x, lut.y)).x;
            worst = worst.max((direct - 1.0).abs()).max((ibl - 1.0).abs());
            assert!(
                (direct - 1.0).abs() < 0.02,
                "n·v {nv} r {r}: direct {direct}"
            );
            assert!((ibl - 1.0).abs() < 0.02, "n·v {nv} r {r}: IBL {ibl}");
            // Without compensation the rough lobe loses far more than 2%.
            if r >= 0.7 {
                assert!(e_ss < 0.9, "n·v {nv} r {r}: E_ss {e_ss}");
            }
        }
    }
    println!("white furnace with compensation: max |albedo − 1| = {worst:.2e}");
}

#[test]
fn quadrature_lut_is_within_1e6_of_an_independent_quadrature() {
    // A 128 × 128 LUT of each model against tests/common's quadrature in light directions (a
    // different parameterisation, its own panels): every eighth texel in both axes, and every
    // second texel of the grazing column i = 0 and of the smoothest row j = 0. The per-texel
    // estimate bounds the measured error (up to the reference's own 1e-7).
    let n = 128;
    let mut texels: Vec<(usize, usize)> = (0..n / 8)
        .flat_map(|j| (0..n / 8).map(move |i| (8 * i, 8 * j)))
        .collect();
    texels.extend((0..n / 2).flat_map(|k| [(0, 2 * k + 1), (2 * k + 1, 0)]));
    texels.extend([(n - 1, n - 1), (0, n - 1), (n - 1, 0), (1, 1)]);
    for (m, model) in DfgModel::ALL.iter().copied().enumerate() {
        let lut = DfgLut::bake(model, n, &|_| {}).unwrap();
        assert_eq!(lut.method, LutMethod::Quadrature);
        let (mut worst, mut worst_estimate) = (0.0f64, 0.0f64);
        for &(i, j) in &texels {
            let (nv, r) = (DfgLut::centre(i, n), DfgLut::centre(j, n));
            let (s, b) = common::dfg_quadrature(nv, r, m == 1);
            let [scale, bias] = lut.get(i, j);
            let err = (scale - s).abs().max((bias - b).abs());
            let estimate = lut.estimated_error[j * n + i];
            worst = worst.max(err);
            assert!(
                err <= 1e-6,
                "{} ({i}, {j}) n·v {nv} r {r}: ({scale}, {bias}) vs ({s}, {b})",
                model.name()
            );
            assert!(
                err <= estimate + 1e-7,
                "{} ({i}, {j}): error {err:.2e}, estimate {estimate:.2e}",
                model.name()
            );
        }
        worst_estimate =
            worst_estimate.max(lut.estimated_error.iter().copied().fold(0.0, f64::max));
        assert!(
            worst_estimate <= 1e-5,
            "{}: estimated {worst_estimate:.2e}",
            model.name()
        );
        println!(
            "{}: max error {worst:.2e} over {} texels, max estimate {worst_estimate:.2e} over all",
            model.name(),
            texels.len()
        );
    }
}

#[test]
fn the_quadrature_reaches_the_mirror_limit_as_roughness_vanishes() {
    // As α → 0 both models' G2 → 1 and the lobe is the mirror direction, where v·h = n·v:
    // scale = 1 − (1 − n·v)⁵, bias = (1 − n·v)⁵. A texel of roughness 1.2e-4 is the first
    // row of a 4096 LUT; Schlick's k = r²/2 keeps it k/n·v (2.4e-7 here) from the limit.
    for &model in DfgModel::ALL {
        for nv in [0.03, 0.2, 0.5, 0.9, 1.0] {
            let fc = (1.0f64 - nv).powi(5);
            for r in [0.0, 1.2e-4] {
                let [s, b] = refshade::lut::dfg_quadrature(
                    nv,
                    r,
                    model,
                    refshade::lut::LUT_QUADRATURE_ORDER,
                );
                assert!(
                    (s - (1.0 - fc)).abs() < 1e-6 && (b - fc).abs() < 1e-6,
                    "{} n·v {nv} r {r}: ({s}, {b})",
                    model.name()
                );
            }
        }
    }
}
