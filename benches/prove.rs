//! Benchmark of the physics checks: `cargo bench --features gpu --bench prove`.
//!
//! A full white furnace (directional albedo at 32 view angles down to n·v = 0.01, lobes
//! resolved down to α = 0.045², order 16) of one GGX Cook-Torrance lobe: as a Rust closure on
//! the CPU, and as WGSL through `Gpu::prove` (the furnace plus the reciprocity and values
//! checks, whose 12,000 rows are 0.2% of the furnace's), with the GPU run split into shader
//! build and run. Median of five.

use std::hint::black_box;
use std::time::Instant;

use glam::DVec3;
use refshade::brdf::{d_ggx, v_smith_ggx_correlated};
use refshade::gpu::Gpu;
use refshade::testing::gpu::{Prove, WgslBrdf};
use refshade::testing::{Furnace, Geometry};
use refshade::Alpha;

const WGSL: &str = include_str!("../tests/shaders/cook_torrance.wgsl");
const CALL: &str = "cook_torrance(n_dot_v, n_dot_l, n_dot_h, v_dot_h, 0.25, vec3(1.0))";

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn lobe(v: DVec3, l: DVec3) -> DVec3 {
    let g = Geometry::local(v, l);
    let alpha = Alpha(0.25);
    DVec3::splat(d_ggx(g.n_dot_h, alpha) * v_smith_ggx_correlated(g.n_dot_v, g.n_dot_l, alpha))
}

fn main() {
    let furnace = Furnace::new();
    let evaluations: usize = furnace
        .views()
        .iter()
        .map(|v| furnace.nodes(*v).len())
        .sum();
    println!(
        "furnace: {} views, {evaluations} BRDF evaluations",
        furnace.view_angles
    );
    let cpu: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            black_box(furnace.check(lobe));
            start.elapsed().as_secs_f64()
        })
        .collect();
    let cpu = median(cpu);
    println!(
        "CPU, Rust closure (one thread): {cpu:.3} s, {:.1} M evaluations/s",
        evaluations as f64 / cpu / 1e6
    );
    let gpu = match Gpu::new(None) {
        Ok(g) => g,
        Err(e) => {
            println!("no GPU run: {e}");
            return;
        }
    };
    let brdf = WgslBrdf::new(WGSL, CALL).expect("the benchmark's shader compiles");
    let mut runs = Vec::new();
    for _ in 0..5 {
        let start = Instant::now();
        let report = gpu
            .prove(&brdf, &Prove::default())
            .expect("the GPU runs it");
        runs.push((start.elapsed().as_secs_f64(), report.timing));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (total, timing) = runs[runs.len() / 2].clone();
    println!(
        "GPU, WGSL on {} ({}): {total:.3} s (shader build {:.3} s, run {:.3} s), {:.1} M evaluations/s; GPU / CPU time {:.2}",
        gpu.adapter().name,
        gpu.adapter().backend,
        timing.build_s,
        timing.run_s,
        evaluations as f64 / total / 1e6,
        total / cpu
    );
}
