//! The f32 evaluation of every catalogue function against its f64 reference, over a dense
//! grid, the in-domain edge cases and seeded random points, within the catalogue's bound.

use refshade::catalogue::CATALOGUE;
use refshade::{inputs, measure};

const SEED: u64 = 0x5EED_2026_1214;

#[test]
fn f32_is_within_each_catalogue_bound() {
    let mut failures = Vec::new();
    println!(
        "{:<26} {:>7} {:>10} {:>10} {:>10} {:>10}  bound",
        "function", "inputs", "max ulp", "ulp>abs", "max abs", "max rel"
    );
    for entry in CATALOGUE {
        let mut batch = inputs::grid(entry.args, 20_000);
        batch.extend(&inputs::edges(entry.args));
        batch.extend(&inputs::random(entry.args, SEED, 20_000));
        let stats = measure::cpu_f32(entry, &batch).expect("batch rows match the entry");
        println!(
            "{:<26} {:>7} {:>10.2} {:>10.2} {:>10.3e} {:>10.3e}  {} ulp / {:e}",
            entry.name,
            stats.count,
            stats.max_ulp,
            stats.max_ulp_beyond_abs,
            stats.max_abs,
            stats.max_rel,
            entry.tolerance.ulp,
            entry.tolerance.abs
        );
        if !stats.pass() {
            let worst = stats.worst_row.map(|r| batch.row(r));
            failures.push(format!(
                "{}: {} rows out of bound, worst input {:?}",
                entry.name, stats.failures, worst
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "f32 outside its bound:\n{}",
        failures.join("\n")
    );
}

/// Inputs far below the grid's spacing that once left the bound: α² underflowing f32 in
/// Λ (α = 1e-30 at grazing n·v gave 0 against 5e-25), and pow's literal exponents rounded to
/// f32 (x^(1/2.2) at 1e-37 was 19 ULP off).
#[test]
fn tiny_inputs_keep_the_f32_bound() {
    use refshade::catalogue::find;
    use refshade::inputs::Batch;
    let rows: [(&str, &[f64], &[u32]); 9] = [
        ("lambda_ggx", &[0.0, 1e-30], &[]),
        ("lambda_ggx", &[1e-12, 1e-25], &[]),
        ("lambda_ggx", &[0.5, 1e-20], &[]),
        ("linear_to_gamma", &[1e-37], &[]),
        ("linear_to_gamma", &[4.656612873077393e-10], &[]),
        ("gamma_to_linear", &[7.105427357601002e-15], &[]),
        ("decode_color", &[1.0030865027488289e-13, 0.0, 0.0], &[0]),
        ("encode_color", &[3.8e-43, 1e-30, 1e-20], &[0]),
        ("srgb_to_linear", &[0.5], &[]),
    ];
    for (name, reals, uints) in rows {
        let entry = find(name).unwrap();
        let batch = Batch {
            reals: reals.iter().map(|x| *x as f32 as f64).collect(),
            uints: uints.to_vec(),
            real_slots: entry.real_slots(),
            uint_slots: entry.uint_slots(),
        };
        let stats = measure::cpu_f32(entry, &batch).unwrap();
        assert!(
            stats.pass(),
            "{name} at {reals:?}: {:.1} ULP, {:.1e} (bound {:?})",
            stats.max_ulp,
            stats.max_abs,
            entry.tolerance
        );
    }
}
