//! `refshade::lut::audit` on LUTs refshade writes in wrong layouts on purpose: each layout is
//! named, each model told apart, and refshade's own LUT shows its 1e-7.

use refshade::ibl::DfgModel;
use refshade::lut::audit::{
    audit, Audit, Direction, Encoding, NdotVAxis, RoughnessParameter, Sampling, Table,
};
use refshade::lut::{dfg_quadrature, DfgLut, LUT_QUADRATURE_ORDER};

const N: usize = 32;

/// A table from a function of texel (x, y) to its channels.
fn table(channels: usize, step: Option<f64>, texel: impl Fn(usize, usize) -> Vec<f64>) -> Table {
    let mut values = Vec::new();
    for y in 0..N {
        for x in 0..N {
            let t = texel(x, y);
            assert_eq!(t.len(), channels);
            values.extend(t);
        }
    }
    Table::new(N, N, channels, values, step).unwrap()
}

/// (scale, bias) at n·v = `nv` and roughness `r` (the baker's quadrature, not the audit's).
fn dfg(nv: f64, r: f64, model: DfgModel) -> [f64; 2] {
    dfg_quadrature(nv, r, model, LUT_QUADRATURE_ORDER)
}

fn centre(i: usize) -> f64 {
    (i as f64 + 0.5) / N as f64
}

fn run(name: &str, table: &Table) -> Audit {
    let report = audit(table, &|_| {});
    println!(
        "{name}: {:?}, model {:?}, probe errors {:?}, max {:.1e}/{:.1e}",
        report.layout, report.model, report.probe_error, report.scale.max, report.bias.max
    );
    report
}

#[test]
fn refshade_s_own_lut_is_named_spec_and_shows_its_1e7() {
    for &model in DfgModel::ALL {
        let lut = DfgLut::bake(model, N, &|_| {}).unwrap();
        let t = table(2, None, |x, y| lut.get(x, y).to_vec());
        let report = run(model.name(), &t);
        assert_eq!(report.model, Some(model));
        assert_eq!(report.layout, refshade::lut::audit::Layout::SPEC);
        // The baker at order 5 against the audit's order 8: about 1e-7.
        assert!(
            report.scale.max < 1e-6 && report.bias.max < 1e-6,
            "{report:?}"
        );
    }
}

#[test]
fn every_deliberately_wrong_layout_is_named() {
    let model = DfgModel::HeightCorrelated;
    let lut = DfgLut::bake(model, N, &|_| {}).unwrap();
    let flipped = table(2, None, |x, y| lut.get(x, N - 1 - y).to_vec());
    let report = run("roughness flipped", &flipped);
    assert_eq!(report.layout.roughness, Direction::Decreasing);
    assert_eq!(report.layout.n_dot_v, Direction::Increasing);
    assert!(report.scale.max < 1e-6);

    let both = table(2, None, |x, y| lut.get(N - 1 - x, N - 1 - y).to_vec());
    let report = run("both flipped", &both);
    assert_eq!(report.layout.roughness, Direction::Decreasing);
    assert_eq!(report.layout.n_dot_v, Direction::Decreasing);

    let transposed = table(2, None, |x, y| lut.get(y, x).to_vec());
    let report = run("transposed", &transposed);
    assert_eq!(report.layout.n_dot_v_axis, NdotVAxis::Rows);
    assert_eq!(report.layout.roughness, Direction::Increasing);
    assert!(report.scale.max < 1e-6);

    let swapped = table(3, None, |x, y| {
        let [s, b] = lut.get(x, y);
        vec![0.25, b, s]
    });
    let report = run("channels swapped", &swapped);
    assert_eq!(report.layout.channels, [2, 1]);
    assert_eq!(report.layout.encoding, Encoding::ScaleBias);

    let filament = table(2, None, |x, y| {
        let [s, b] = lut.get(x, y);
        vec![b, s + b]
    });
    let report = run("bias and sum", &filament);
    assert_eq!(report.layout.encoding, Encoding::BiasAndSum);
    assert!(report.scale.max < 1e-6);

    let alpha = table(2, None, |x, y| {
        dfg(centre(x), centre(y).sqrt(), model).to_vec()
    });
    let report = run("alpha for r", &alpha);
    assert_eq!(report.layout.parameter, RoughnessParameter::Alpha);
    assert!(report.scale.max < 1e-6);

    let edges = table(2, None, |x, y| {
        let e = |i: usize| i as f64 / (N - 1) as f64;
        dfg(e(x), e(y), model).to_vec()
    });
    let report = run("edges", &edges);
    assert_eq!(report.layout.sampling, Sampling::Edges);
    assert_eq!(report.layout.offset, [0.0, 0.0]);

    for (shift, name) in [(0.5, "half a texel"), (1.0, "a texel")] {
        let along_nv = table(2, None, |x, y| {
            dfg(centre(x) + shift / N as f64, centre(y), model).to_vec()
        });
        let report = run(&format!("n·v shifted {name}"), &along_nv);
        assert_eq!(report.layout.sampling, Sampling::Centres);
        assert!((report.layout.offset[0] - shift).abs() < 0.05, "{report:?}");
        assert_eq!(report.layout.offset[1], 0.0);

        let along_r = table(2, None, |x, y| {
            dfg(centre(x), centre(y) + shift / N as f64, model).to_vec()
        });
        let report = run(&format!("roughness shifted {name}"), &along_r);
        assert_eq!(report.layout.offset[0], 0.0);
        assert!((report.layout.offset[1] - shift).abs() < 0.05, "{report:?}");
    }
}

#[test]
fn eight_bit_luts_keep_their_layout_and_model_and_show_their_quantisation() {
    for &model in DfgModel::ALL {
        let lut = DfgLut::bake(model, N, &|_| {}).unwrap();
        let q = |v: f64| (v * 255.0).round() / 255.0;
        let t = table(4, Some(1.0 / 255.0), |x, y| {
            let [s, b] = lut.get(x, y);
            vec![q(s), q(b), 0.0, 1.0]
        });
        let report = run(model.name(), &t);
        assert_eq!(report.model, Some(model));
        assert_eq!(report.layout, refshade::lut::audit::Layout::SPEC);
        // Rounding to 1/255 is at most half a step off.
        assert!(report.scale.max <= 0.5 / 255.0 + 1e-6, "{report:?}");
        assert!(report.scale.max > 0.3 / 255.0, "{report:?}");
    }
}

#[test]
fn the_two_models_are_told_apart_and_an_analytic_fit_is_neither() {
    let schlick = DfgLut::bake(DfgModel::SchlickGgx, N, &|_| {}).unwrap();
    let report = run(
        "schlick-ggx",
        &table(2, None, |x, y| schlick.get(x, y).to_vec()),
    );
    assert_eq!(report.model, Some(DfgModel::SchlickGgx));
    // Karis's analytic fit of the split sum for mobile (2014): close to both, neither.
    let karis = table(2, None, |x, y| {
        let (nv, r) = (centre(x), centre(y));
        let rx = 1.0 - r;
        let ry = r * -0.0275 + 0.0425;
        let rz = r * -0.572 + 1.04;
        let rw = r * 0.022 - 0.04;
        let a004 = (rx * rx).min((-9.28 * nv).exp2()) * rx + ry;
        vec![-1.04 * a004 + rz, 1.04 * a004 + rw]
    });
    let report = run("Karis's analytic fit", &karis);
    assert_eq!(report.model, None);
    assert!(report.scale.max > 1e-2, "{report:?}");
}

#[test]
fn bad_tables_are_refused() {
    assert!(Table::new(4, 32, 2, vec![0.0; 256], None).is_err());
    assert!(Table::new(32, 32, 1, vec![0.0; 1024], None).is_err());
    assert!(Table::new(32, 32, 2, vec![0.0; 100], None).is_err());
    let mut values = vec![0.5; 2048];
    values[77] = f64::NAN;
    assert!(Table::new(32, 32, 2, values, None).is_err());
}
