//! Benchmarks of the renderer: `cargo bench --features gpu --bench render`.
//!
//! The default scene (grid, 512 × 512: 31 spheres, 5 lights, the built-in sky) on the CPU in
//! f32 and f64 on every core, and through the GPU path (upload, dispatch, read-back) on the
//! first adapter, warm: the pipeline is built by a first render that is not timed. Also the
//! grid with 100 lights, the most one pass takes, and the environment's preparation.

use std::hint::black_box;
use std::time::Instant;

use refshade::gpu::Gpu;
use refshade::light::{PunctualLight, MAX_LIGHTS};
use refshade::render::{builtin_scene, prepare_environment, render_cpu, settings_for};

const SIZE: usize = 512;
const RUNS: usize = 5;

/// The median of `RUNS` timings of `f`, in milliseconds.
fn median_ms(mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[RUNS / 2]
}

fn report(what: &str, ms: f64) {
    let mpix = (SIZE * SIZE) as f64 / (ms * 1e3);
    println!("{what:<44} {ms:>9.1} ms  {mpix:>7.2} Mpixel/s");
}

fn main() {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let scene = builtin_scene("grid").unwrap();
    let start = Instant::now();
    // The grid has no sheen, so no sheen table (render::settings_for).
    let env = prepare_environment(&scene.env, &settings_for(&scene)).unwrap();
    println!(
        "environment (builtin sky, 128-texel cube, 6 levels by convolution, LUT 32x32 by quadrature): {:.0} ms",
        start.elapsed().as_secs_f64() * 1e3
    );
    let mut many = scene.clone();
    let base = scene.lights[0];
    many.lights = (0..MAX_LIGHTS)
        .map(|k| {
            // Field by field: `..base` inside this closure trips a rustc 1.95 ICE.
            let mut light: PunctualLight<f32> = base;
            light.position = glam::Vec3::new((k % 10) as f32 - 4.5, (k / 10) as f32 - 4.5, 3.0);
            light.intensity = 0.3;
            light
        })
        .collect();
    report(
        &format!(
            "CPU f32, grid, {} lights ({threads} threads)",
            scene.lights.len()
        ),
        median_ms(|| {
            black_box(render_cpu::<f32>(&scene, &env, SIZE, SIZE).unwrap());
        }),
    );
    report(
        &format!(
            "CPU f64, grid, {} lights ({threads} threads)",
            scene.lights.len()
        ),
        median_ms(|| {
            black_box(render_cpu::<f64>(&scene, &env, SIZE, SIZE).unwrap());
        }),
    );
    report(
        &format!("CPU f32, grid, 100 lights ({threads} threads)"),
        median_ms(|| {
            black_box(render_cpu::<f32>(&many, &env, SIZE, SIZE).unwrap());
        }),
    );
    let gpu = match Gpu::new(None) {
        Ok(g) => g,
        Err(e) => {
            println!("GPU: skipped ({e})");
            return;
        }
    };
    let start = Instant::now();
    gpu.render(&scene, &env, SIZE, SIZE).unwrap();
    println!(
        "GPU adapter: {} ({}); first render, pipeline build included: {:.0} ms",
        gpu.adapter().name,
        gpu.adapter().backend,
        start.elapsed().as_secs_f64() * 1e3
    );
    report(
        &format!("GPU, grid, {} lights", scene.lights.len()),
        median_ms(|| {
            black_box(gpu.render(&scene, &env, SIZE, SIZE).unwrap());
        }),
    );
    report(
        "GPU, grid, 100 lights",
        median_ms(|| {
            black_box(gpu.render(&many, &env, SIZE, SIZE).unwrap());
        }),
    );
}
