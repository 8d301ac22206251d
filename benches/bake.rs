//! Benchmarks of the bakers: `cargo bench --bench bake`.
//!
//! The DFG LUT (32², 128² and 512² by quadrature, 32² and 128² by Monte Carlo at the default
//! samples, both models) and the prefilter (a 256-texel cube, six levels, the default
//! samples), and the ratio of the time taken to an arithmetic floor: evaluations × counted
//! operations per evaluation over the machine's measured peak of scalar f64 adds and
//! multiplies on every core.

use std::hint::black_box;
use std::time::Instant;

use refshade::env::{self, PrefilterMethod, Source, PREFILTER_DEFAULT_SAMPLES};
use refshade::ibl::DfgModel;
use refshade::lut::{
    dfg_quadrature_nodes, DfgLut, LutMethod, LUT_DEFAULT_SAMPLES, LUT_QUADRATURE_ORDER,
};

/// Operations per DFG sample, counted in `ibl::dfg` and `importance_sample_ggx_visible`
/// (adds, multiplies, compares; each sqrt, division, sine and cosine counted as one).
const DFG_OPS_PER_SAMPLE: f64 = 90.0;
/// Operations per quadrature node, counted in `lut::dfg_quadrature` (its sine and cosine as
/// two, the height-correlated G2's two square roots and three divisions one each).
const QUADRATURE_OPS_PER_NODE: f64 = 45.0;
/// Operations per prefilter sample, counted in `env::prefilter`: the GGX sample and its
/// frame (about 45), D and the mip choice (15), and two bilinear cube reads (about 130).
const PREFILTER_OPS_PER_SAMPLE: f64 = 190.0;

/// Scalar f64 multiply-add pairs per second on all cores: 8 independent chains per thread.
fn peak_flops() -> f64 {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let iterations = 200_000_000u64;
    let start = Instant::now();
    std::thread::scope(|s| {
        for t in 0..threads {
            s.spawn(move || {
                let mut a = [1.0f64 + t as f64, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7];
                let (m, c) = (black_box(0.999_999_9), black_box(1e-9));
                for _ in 0..iterations / 8 {
                    for x in a.iter_mut() {
                        *x = *x * m + c;
                    }
                }
                black_box(a);
            });
        }
    });
    (threads as f64 * iterations as f64 * 2.0) / start.elapsed().as_secs_f64()
}

fn main() {
    let peak = peak_flops();
    println!(
        "measured peak: {:.2} Gop/s scalar f64 (all {} cores)",
        peak / 1e9,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    for &model in DfgModel::ALL {
        for size in [32, 128, 512] {
            // The median of five bakes (one of the largest), against this machine's noise.
            let mut times = Vec::new();
            let mut lut = None;
            for _ in 0..if size > 128 { 1 } else { 5 } {
                let start = Instant::now();
                lut = Some(DfgLut::bake(model, size, &|_| {}).unwrap());
                times.push(start.elapsed().as_secs_f64());
            }
            times.sort_by(f64::total_cmp);
            let seconds = times[times.len() / 2];
            let lut = lut.expect("one bake at least");
            // Both orders of every texel: the result and the estimate one order lower.
            let nodes: usize = (0..size * size)
                .map(|t| {
                    let (nv, r) = (
                        DfgLut::centre(t % size, size),
                        DfgLut::centre(t / size, size),
                    );
                    dfg_quadrature_nodes(nv, r, LUT_QUADRATURE_ORDER)
                        + dfg_quadrature_nodes(nv, r, LUT_QUADRATURE_ORDER - 1)
                })
                .sum();
            let worst = lut.estimated_error.iter().copied().fold(0.0, f64::max);
            println!(
                "LUT {size}x{size} {} by quadrature: {seconds:.3} s, {:.0} nodes per texel, estimated max error {worst:.1e}, {:.1}x the arithmetic floor",
                model.name(),
                nodes as f64 / (size * size) as f64,
                seconds * peak / (nodes as f64 * QUADRATURE_OPS_PER_NODE)
            );
        }
        for size in [32, 128] {
            let method = LutMethod::MonteCarlo {
                samples: LUT_DEFAULT_SAMPLES,
            };
            let start = Instant::now();
            let lut = DfgLut::bake_with(model, size, method, &|_| {}).unwrap();
            let seconds = start.elapsed().as_secs_f64();
            black_box(&lut);
            let rate = (size * size) as f64 * LUT_DEFAULT_SAMPLES as f64 / seconds;
            println!(
                "LUT {size}x{size} {} by Monte Carlo, {} samples: {seconds:.2} s, {:.3e} samples/s, {:.1}x the arithmetic floor",
                model.name(),
                LUT_DEFAULT_SAMPLES,
                rate,
                peak / (rate * DFG_OPS_PER_SAMPLE)
            );
        }
    }
    for size in [128usize, 256] {
        let cube = Source::Builtin.to_cube(size);
        let mut times: Vec<f64> = (0..3)
            .map(|_| {
                let start = Instant::now();
                black_box(env::prefilter(&cube, 6, PrefilterMethod::Convolution, &|_| {}).unwrap());
                start.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let levels = env::prefilter(&cube, 6, PrefilterMethod::Convolution, &|_| {}).unwrap();
        let mean0 = levels[0].stats().2[0];
        let drift = levels
            .iter()
            .map(|l| (l.stats().2[0] / mean0 - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "prefilter {size}-texel cube, 6 levels by convolution: {:.3} s (median of 3), levels' means within {drift:.1e} of level 0's",
            times[1]
        );
    }
    let cube = Source::Builtin.to_cube(256);
    let method = PrefilterMethod::ImportanceSampled {
        samples: PREFILTER_DEFAULT_SAMPLES,
    };
    let start = Instant::now();
    let levels = env::prefilter(&cube, 6, method, &|_| {}).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let mean0 = levels[0].stats().2[0];
    let drift = levels
        .iter()
        .map(|l| (l.stats().2[0] / mean0 - 1.0).abs())
        .fold(0.0, f64::max);
    let samples = env::prefilter_texels(256, 6) as f64 * PREFILTER_DEFAULT_SAMPLES as f64;
    let rate = samples / seconds;
    println!(
        "prefilter 256-texel cube, 6 levels x {} samples (importance-sampled): {seconds:.2} s, {:.3e} samples/s, {:.1}x the arithmetic floor, levels' means within {drift:.1e} of level 0's",
        PREFILTER_DEFAULT_SAMPLES,
        rate,
        peak / (rate * PREFILTER_OPS_PER_SAMPLE)
    );
}
