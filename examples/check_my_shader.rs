//! Cross-check your own WGSL function against your own Rust reference on the GPU:
//! `cargo run --release --features gpu --example check_my_shader`.

use refshade::catalogue::{Arg, Domain, Shape, Tolerance};
use refshade::gpu::{Custom, Gpu, HostilePolicy, Plan, Signature};

/// A renderer's own Schlick Fresnel. Without the `saturate`, the harness's hostile inputs
/// (a cosine of -1e30, say) make `pow` return +inf, and the hostile verdict fails.
const MY_SHADER: &str = "
fn my_fresnel(f0: f32, cos_theta: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - saturate(cos_theta), 5.0);
}
";

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gpu = match Gpu::new(None) {
        Ok(gpu) => gpu,
        Err(e) => {
            println!("skipped: {e}");
            return Ok(());
        }
    };
    // README:start
    // The reference may borrow what it reads: here a table built at run time.
    let weights: Vec<f64> = (0..=5)
        .map(|k| [1.0, 5.0, 10.0, 10.0, 5.0, 1.0][k])
        .collect();
    let pow5 = |x: f64| weights[5] * x.powi(5);
    let report = gpu.check_custom(
        &Custom {
            source: MY_SHADER.into(),
            signature: Signature::new(
                "my_fresnel",
                vec![
                    Arg::positional("f0", Shape::Scalar, Domain::Reflectance),
                    Arg::positional("cos_theta", Shape::Scalar, Domain::Cosine),
                ],
                Shape::Scalar,
            ),
            // The clamp is the reference's too: it says what an out-of-domain cosine gives.
            reference: Box::new(|x, _| {
                vec![x[0] + (1.0 - x[0]) * pow5(1.0 - x[1].clamp(0.0, 1.0))]
            }),
            tolerance: Tolerance::new(16.0, 1e-7),
            term: None,
        },
        &Plan {
            count: 100_000,
            // Reported, not counted: an f0 of 1e30 overflows in f32 and not in the reference.
            hostile: HostilePolicy::Report,
            ..Plan::default()
        },
    )?;
    let gpu_errors = report.gpu.as_ref().expect("an adapter ran it");
    let hostile = report.hostile.as_ref().expect("the hostile table ran");
    println!(
        "{}: max {:.2} ulp (p99 {:.2}), {:.2e} relative; hostile: {} outside, {} non-finite; pass: {}",
        report.name,
        gpu_errors.max_ulp,
        gpu_errors.p99_ulp,
        gpu_errors.max_rel,
        hostile.errors.failures,
        hostile.errors.nonfinite,
        report.pass
    );
    // README:end
    assert!(report.pass, "worst input {:?}", gpu_errors.worst_input);
    Ok(())
}
