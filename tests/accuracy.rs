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
