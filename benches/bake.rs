//! Benchmarks of the bakers: `cargo bench --bench bake`.
//!
//! The sheen albedo table (32² and 64², by quadrature), the DFG LUT (32², 128² and 512² by quadrature and by Monte Carlo at the default samples,
//! both models, each with its measured max error) and the prefilter (128- and 256-texel
//! cubes, six levels, by convolution; 256 importance-sampled), and the ratio of the time
//! taken to an arithmetic floor: evaluations × counted operations per evaluation over the
//! machine's measured peak of scalar f64 adds and multiplies on every core. With
//! `--features gpu`, the GPU bakes on the default adapter too (lavapipe here).
//!
//! The quadrature's measured error is against the same quadrature at the audit's order 8
//! (tests/lut.rs measures the baker against an independent quadrature); Monte Carlo's is
//! against the quadrature bake.

use std::hint::black_box;
use std::time::Instant;

use refshade::env::{self, PrefilterMethod, Source, PREFILTER_DEFAULT_SAMPLES};
use refshade::ibl::DfgModel;
use refshade::lut::audit::AUDIT_ORDER;
use refshade::lut::{
    dfg_quadrature, dfg_quadrature_nodes, DfgLut, LutMethod, SheenLut, LUT_DEFAULT_SAMPLES,
    LUT_QUADRATURE_ORDER,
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
/// Operations per cell the convolution reads, counted in `env::convolve`: the cell's μ,
/// radius, spread and split test (about 25), the kernel's second-order mean (about 33), the
/// weighted sum (7); the cells split on the way are not counted.
const CONVOLUTION_OPS_PER_CELL: f64 = 65.0;

/// The largest difference of `lut` from the order-8 quadrature over every `stride`-th texel
/// in both axes.
fn measured_error(lut: &DfgLut, stride: usize) -> f64 {
    let n = lut.size;
    let texels: Vec<(usize, usize)> = (0..n)
        .step_by(stride)
        .flat_map(|j| (0..n).step_by(stride).map(move |i| (i, j)))
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|s| {
        let handles: Vec<_> = texels
            .chunks(texels.len().div_ceil(threads))
            .map(|part| {
                s.spawn(move || {
                    part.iter()
                        .map(|&(i, j)| {
                            let want = dfg_quadrature(
                                DfgLut::centre(i, n),
                                DfgLut::centre(j, n),
                                lut.model,
                                AUDIT_ORDER,
                            );
                            let got = lut.get(i, j);
                            (got[0] - want[0]).abs().max((got[1] - want[1]).abs())
                        })
                        .fold(0.0, f64::max)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap())
            .fold(0.0, f64::max)
    })
}

/// The largest difference of two LUTs of one size.
fn difference(a: &DfgLut, b: &DfgLut) -> f64 {
    a.texels
        .iter()
        .zip(&b.texels)
        .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
        .fold(0.0, f64::max)
}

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
    for size in [32, 64] {
        // The sheen albedo table, median of three bakes.
        let mut times = Vec::new();
        let mut lut = None;
        for _ in 0..3 {
            let start = Instant::now();
            lut = Some(SheenLut::bake(size, &|_| {}).unwrap());
            times.push(start.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        let lut = lut.expect("one bake at least");
        let estimated = lut.estimated_error.iter().copied().fold(0.0, f64::max);
        println!(
            "sheen albedo table {size}x{size} by quadrature: {:.3} s, {estimated:.1e} estimated error",
            times[1]
        );
        black_box(lut);
    }
    for &model in DfgModel::ALL {
        let mut quadrature = Vec::new();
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
            let estimated = lut.estimated_error.iter().copied().fold(0.0, f64::max);
            let stride = if size > 128 { 4 } else { 1 };
            let measured = measured_error(&lut, stride);
            println!(
                "LUT {size}x{size} {} by quadrature: {seconds:.3} s, {:.0} nodes per texel, max error {measured:.1e} measured (every {stride} texel), {estimated:.1e} estimated, {:.1}x the arithmetic floor",
                model.name(),
                nodes as f64 / (size * size) as f64,
                seconds * peak / (nodes as f64 * QUADRATURE_OPS_PER_NODE)
            );
            quadrature.push(lut);
        }
        for reference in &quadrature {
            let size = reference.size;
            let method = LutMethod::MonteCarlo {
                samples: LUT_DEFAULT_SAMPLES,
            };
            let start = Instant::now();
            let lut = DfgLut::bake_with(model, size, method, &|_| {}).unwrap();
            let seconds = start.elapsed().as_secs_f64();
            let rate = (size * size) as f64 * LUT_DEFAULT_SAMPLES as f64 / seconds;
            println!(
                "LUT {size}x{size} {} by Monte Carlo, {} samples: {seconds:.2} s, {:.3e} samples/s, max error {:.1e} (against the quadrature bake), {:.1}x the arithmetic floor",
                model.name(),
                LUT_DEFAULT_SAMPLES,
                rate,
                difference(&lut, reference),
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
        let cells = env::prefilter_cells(size, 6).unwrap() as f64;
        println!(
            "prefilter {size}-texel cube, 6 levels by convolution: {:.3} s (median of 3), {:.2e} cells, {:.1}x the arithmetic floor, levels' means within {:.1e} of level 0's",
            times[1],
            cells,
            times[1] * peak / (cells * CONVOLUTION_OPS_PER_CELL),
            drift(&levels)
        );
    }
    let cube = Source::Builtin.to_cube(256);
    let method = PrefilterMethod::ImportanceSampled {
        samples: PREFILTER_DEFAULT_SAMPLES,
    };
    let start = Instant::now();
    let levels = env::prefilter(&cube, 6, method, &|_| {}).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let drift = drift(&levels);
    let samples = env::prefilter_texels(256, 6) as f64 * PREFILTER_DEFAULT_SAMPLES as f64;
    let rate = samples / seconds;
    println!(
        "prefilter 256-texel cube, 6 levels x {} samples (importance-sampled): {seconds:.2} s, {:.3e} samples/s, {:.1}x the arithmetic floor, levels' means within {drift:.1e} of level 0's",
        PREFILTER_DEFAULT_SAMPLES,
        rate,
        peak / (rate * PREFILTER_OPS_PER_SAMPLE)
    );
    #[cfg(feature = "gpu")]
    gpu(peak);
}

/// The largest departure of a level's solid-angle mean from level 0's.
fn drift(levels: &[env::Cube]) -> f64 {
    let mean0 = levels[0].stats().2[0];
    levels
        .iter()
        .map(|l| (l.stats().2[0] / mean0 - 1.0).abs())
        .fold(0.0, f64::max)
}

/// The GPU bakes on the default adapter, each the median of three after a warm-up (the
/// pipeline's compilation), against the CPU bakes.
#[cfg(feature = "gpu")]
fn gpu(peak: f64) {
    let Ok(gpu) = refshade::gpu::Gpu::new(None) else {
        println!("no GPU adapter: the GPU bakes are skipped");
        return;
    };
    println!("GPU: {:?}", gpu.adapter());
    let median = |run: &dyn Fn()| {
        run();
        let mut times: Vec<f64> = (0..3)
            .map(|_| {
                let start = Instant::now();
                run();
                start.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        times[1]
    };
    for &model in DfgModel::ALL {
        let reference = DfgLut::bake(model, 128, &|_| {}).unwrap();
        for samples in [4096, LUT_DEFAULT_SAMPLES] {
            let seconds = median(&|| {
                black_box(gpu.bake_lut(model, 128, samples).unwrap());
            });
            let lut = gpu.bake_lut(model, 128, samples).unwrap();
            let rate = (128.0 * 128.0) * samples as f64 / seconds;
            println!(
                "GPU LUT 128x128 {} by Monte Carlo, {samples} samples: {seconds:.3} s, {rate:.3e} samples/s, max error {:.1e} (against the quadrature bake), {:.2}x the CPU's arithmetic floor",
                model.name(),
                difference(&lut, &reference),
                peak / (rate * DFG_OPS_PER_SAMPLE)
            );
        }
    }
    for size in [128usize, 256] {
        let cube = Source::Builtin.to_cube(size);
        let seconds = median(&|| {
            black_box(gpu.prefilter(cube.clone(), 6, &|_| {}).unwrap());
        });
        let on_gpu = gpu.prefilter(cube.clone(), 6, &|_| {}).unwrap();
        let on_cpu = env::prefilter(&cube, 6, PrefilterMethod::Convolution, &|_| {}).unwrap();
        let worst = on_gpu
            .iter()
            .zip(&on_cpu)
            .flat_map(|(g, c)| g.faces.iter().zip(&c.faces))
            .flat_map(|(g, c)| g.iter().zip(c))
            .flat_map(|(g, c)| {
                (0..3)
                    .map(move |k| (g[k] as f64 - c[k] as f64).abs() / (c[k] as f64).abs().max(1e-3))
            })
            .fold(0.0, f64::max);
        let cells = env::prefilter_cells(size, 6).unwrap() as f64;
        println!(
            "GPU prefilter {size}-texel cube, 6 levels by convolution: {seconds:.3} s, max relative difference from the CPU {worst:.1e}, {:.2}x the CPU's arithmetic floor",
            seconds * peak / (cells * CONVOLUTION_OPS_PER_CELL)
        );
    }
}
