//! The naga IR evaluator's speed: `cargo bench --features eval --bench eval`.
//!
//! Rows a second of catalogue twins in the `exact` and `conformant` models on one core (the
//! conformant rows following every path of their undecided comparisons), over the rows
//! `refshade check` draws, beside the Rust `f32` body's on the same rows (both include
//! making the arguments). With `--features gpu`, `refshade check`'s GPU figures for the
//! same functions are in `cargo bench --features gpu --bench harness`.

use std::hint::black_box;
use std::time::Instant;

use refshade::catalogue::{find, Shape};
use refshade::eval::rows::Compiled;
use refshade::eval::Exact;
use refshade::inputs::random;

fn main() {
    let rows = 200_000;
    println!(
        "| function | exact model, rows/s (one core) | conformant model, rows/s | Rust f32 body, rows/s | body / exact |"
    );
    println!("|---|---|---|---|---|");
    for name in [
        "d_ggx",
        "brdf_metallic_roughness",
        "uncharted2",
        "srgb_to_linear",
    ] {
        let entry = find(name).unwrap();
        let compiled = Compiled::entry(entry).unwrap();
        let shapes: Vec<Shape> = entry.args.iter().map(|a| a.shape).collect();
        let batch = random(entry.args, 0x5EED, rows);
        let start = Instant::now();
        let values = compiled.run_batch::<Exact>(&shapes, &batch).unwrap();
        let model = rows as f64 / start.elapsed().as_secs_f64();
        black_box(values);
        let start = Instant::now();
        for i in 0..batch.len() {
            black_box(compiled.enclose_row(&shapes, &batch, i, 1 << 16).unwrap());
        }
        let conformant = rows as f64 / start.elapsed().as_secs_f64();
        let start = Instant::now();
        let mut reals = Vec::new();
        for i in 0..batch.len() {
            let (r, u) = batch.row(i);
            reals.clear();
            reals.extend(r.iter().map(|x| *x as f32));
            black_box(entry.eval_slices::<f32>(&reals, u).unwrap());
        }
        let body = rows as f64 / start.elapsed().as_secs_f64();
        println!(
            "| `{name}` | {model:.3e} | {conformant:.3e} | {body:.3e} | {:.0} |",
            body / model
        );
    }
}
