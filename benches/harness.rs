//! Benchmark of the GPU parity harness: `cargo bench --features gpu --bench harness`.
//!
//! For a few catalogue functions: the fixed cost of one run (shader build, pipeline, bind
//! group, one dispatch and its read-back, measured on a single row) and the throughput of the
//! compute path on a million rows; the time from command to verdict of a user's shader
//! (`refshade check --shader`) at a million inputs, split into shader build, GPU and reference;
//! then the whole catalogue as `refshade check` runs it.

use std::time::Instant;

use refshade::catalogue::{self, CATALOGUE};
use refshade::gpu::{self, Custom, Gpu, Plan, Signature};
use refshade::inputs;
use refshade::wgsl;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn main() {
    let gpu = match Gpu::new(None) {
        Ok(g) => g,
        Err(e) => {
            println!("no benchmark: {e}");
            return;
        }
    };
    println!("adapter: {:?}", gpu.adapter());
    println!(
        "{:<26} {:>14} {:>16} {:>14}",
        "function", "fixed cost ms", "1M rows ms", "evals/s"
    );
    for name in [
        "d_ggx",
        "brdf_metallic_roughness",
        "uncharted2",
        "srgb_to_linear",
        "dfg",
    ] {
        let entry = catalogue::find(name).unwrap();
        let library = wgsl::compose(&[entry.module]);
        let sig = Signature::of(entry);
        let plan = Plan::default();
        let one = inputs::random(entry.args, 1, 1);
        let million = gpu::plan_inputs(
            entry.args,
            &Plan {
                count: 1_000_000,
                ..plan
            },
        )
        .domain;
        let fixed = median(
            (0..5)
                .map(|_| {
                    let t = Instant::now();
                    gpu.run_compute(&library, &sig, &one).unwrap();
                    t.elapsed().as_secs_f64()
                })
                .collect(),
        );
        let full = median(
            (0..3)
                .map(|_| {
                    let t = Instant::now();
                    gpu.run_compute(&library, &sig, &million).unwrap();
                    t.elapsed().as_secs_f64()
                })
                .collect(),
        );
        let rate = million.len() as f64 / (full - fixed).max(1e-9);
        println!(
            "{:<26} {:>14.2} {:>16.1} {:>14.3e}",
            name,
            fixed * 1e3,
            full * 1e3,
            rate
        );
    }
    let user = include_str!("../tests/shaders/ggx_factored.wgsl");
    let d_ggx = catalogue::find("d_ggx").unwrap();
    for _ in 0..2 {
        let t = Instant::now();
        let custom = Custom::against(d_ggx, user)
            .call("D_GGX(alpha, n_dot_h)")
            .narrow("alpha", 0.002, 1.0)
            .build()
            .unwrap();
        let read_s = t.elapsed().as_secs_f64();
        let r = gpu.check_custom(&custom, &Plan::default()).unwrap();
        let total = t.elapsed().as_secs_f64();
        println!(
            "check --shader ggx_factored.wgsl --against d_ggx, {} inputs: {total:.2} s to the verdict \
             (reading the shader {read_s:.3} s, shader build {:.3} s, GPU {:.3} s, reference {:.3} s, \
             the rest: inputs, edges, literal and hostile paths, statistics)",
            r.count, r.timing.build_s, r.timing.run_s, r.timing.reference_s
        );
    }
    let t = Instant::now();
    let mut gpu_s = 0.0;
    for entry in CATALOGUE {
        let r = gpu.check_entry(entry, &Plan::default()).unwrap();
        gpu_s += r.timing.build_s + r.timing.run_s;
    }
    let total = t.elapsed().as_secs_f64();
    println!(
        "whole catalogue, {} functions x 1M rows (compute, literal, hostile; fragment off): {total:.1} s, of which GPU compute {gpu_s:.1} s",
        CATALOGUE.len()
    );
}
