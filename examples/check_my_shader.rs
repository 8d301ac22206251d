//! Cross-check your own WGSL function against your own Rust reference on the GPU:
//! `cargo run --release --features gpu --example check_my_shader`.

use refshade::catalogue::{Arg, Domain, Shape, Tolerance};
use refshade::gpu::{Custom, Gpu, Plan, Signature};

/// A renderer's own Schlick Fresnel. Without the `saturate`, the harness's hostile inputs
/// (a cosine of -1e30, say) make `pow` return +inf, and the check fails.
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
    let report = gpu.check_custom(
        &Custom {
            source: MY_SHADER,
            signature: Signature {
                name: "my_fresnel".into(),
                args: vec![
                    Arg::positional("f0", Shape::Scalar, Domain::Reflectance),
                    Arg::positional("cos_theta", Shape::Scalar, Domain::Cosine),
                ],
                output: Shape::Scalar,
            },
            reference: &|x, _| vec![x[0] + (1.0 - x[0]) * (1.0 - x[1]).powi(5)],
            tolerance: Tolerance::new(16.0, 1e-7),
        },
        &Plan {
            count: 100_000,
            ..Plan::default()
        },
    )?;
    let gpu_errors = report.gpu.as_ref().expect("an adapter ran it");
    println!(
        "{}: max {:.2} ulp, {:.2e} relative, {} non-finite results for finite hostile inputs; pass: {}",
        report.name, gpu_errors.max_ulp, gpu_errors.max_rel, report.hostile_nonfinite, report.pass
    );
    // README:end
    assert!(report.pass, "worst input {:?}", gpu_errors.worst_input);
    Ok(())
}
