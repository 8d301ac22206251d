//! The known driver defects: each reproducer still shows its defect on the driver it names.
//! When one stops showing it (a new Mesa, say), this test fails: drop the defect from
//! `refshade::catalogue::KNOWN_DEFECTS` and let the check measure those rows again.

use refshade::catalogue::{find, Shape, KNOWN_DEFECTS, LLVMPIPE_LOOP_LIMIT};
use refshade::gpu::{self, Plan, Signature};
use refshade::inputs::Batch;

mod support;
use support::adapter;

#[test]
fn every_known_defect_still_shows_on_its_driver() {
    let Some(gpu) = adapter() else { return };
    let name = gpu.adapter().name.clone();
    for defect in KNOWN_DEFECTS {
        let [got, owed] = gpu.run_reproducer(defect.reproducer).unwrap();
        if defect.drivers.contain(gpu.adapter().id()) {
            assert_ne!(
                got, owed,
                "{} no longer shows on {name}: remove it from KNOWN_DEFECTS",
                defect.name
            );
        } else {
            assert_eq!(got, owed, "{} shows on {name} too", defect.name);
        }
    }
}

#[test]
fn the_loop_limit_is_65535_iterations_per_invocation() {
    let Some(gpu) = adapter() else { return };
    if !gpu.adapter().name.contains("llvmpipe") {
        return;
    }
    let [got, _] = gpu.run_reproducer(KNOWN_DEFECTS[0].reproducer).unwrap();
    // The first loop runs its 40,000 iterations, the second what is left of the limit (the
    // last iteration or two depend on where the counter is tested).
    let got = got as u64;
    assert!(
        (LLVMPIPE_LOOP_LIMIT - 4..=LLVMPIPE_LOOP_LIMIT).contains(&got),
        "{got} iterations"
    );
}

#[test]
fn the_check_leaves_out_the_rows_a_defect_affects_by_name() {
    let Some(gpu) = adapter() else { return };
    let dfg = find("dfg").unwrap();
    let report = gpu
        .check_entry(
            dfg,
            &Plan {
                count: 2_000,
                ..Plan::default()
            },
        )
        .unwrap();
    if gpu.adapter().name.contains("llvmpipe") {
        // The edge cases hold 100,000 samples, past the limit.
        assert_eq!(report.defects.len(), 1, "{:?}", report.defects);
        assert_eq!(report.defects[0].name, "llvmpipe-loop-limit");
        assert!(report.defects[0].rows > 0);
    } else {
        assert!(report.defects.is_empty());
    }
    assert!(report.pass, "{report:?}");
    let _ = gpu::gpu_required_by_env();
}

/// `mesa-glsl-pow-scalar-exponent`'s expression, exp2(2 · log2(c)) with a scalar 2, as naga's
/// constant evaluator folds it: the squares, so the GLSL naga writes asks for them.
#[test]
fn naga_folds_the_scalar_exponent_form_to_the_squares() {
    let module = naga::front::wgsl::parse_str(
        "const S: vec3<f32> = exp2(2.0 * log2(vec3<f32>(0.2, 0.5, 0.7)));",
    )
    .unwrap();
    let (_, constant) = module.constants.iter().next().unwrap();
    let naga::Expression::Compose { components, .. } = &module.global_expressions[constant.init]
    else {
        panic!(
            "not folded to a vector: {:?}",
            module.global_expressions[constant.init]
        );
    };
    let folded: Vec<f32> = components
        .iter()
        .map(|c| match module.global_expressions[*c] {
            naga::Expression::Literal(naga::Literal::F32(x)) => x,
            ref e => panic!("not a literal: {e:?}"),
        })
        .collect();
    for (got, want) in folded.iter().zip([0.04f32, 0.25, 0.49]) {
        assert!((got - want).abs() < 1e-6, "{folded:?}");
    }
}

/// volume_attenuation as it was written before the defect was found: the scalar ratio times
/// the vector log2.
const SCALAR_EXPONENT_ATTENUATION: &str = "
fn scalar_exponent_attenuation(attenuation_color: vec3<f32>, attenuation_distance: f32, distance: f32) -> vec3<f32> {
    let ratio = clamp(max(distance, 0.0) / max(attenuation_distance, 1.17549435e-38), 0.0, 1e18);
    let c = saturate(attenuation_color);
    let powered = exp2(ratio * log2(max(c, vec3<f32>(1.17549435e-38))));
    return select(select(vec3<f32>(1.0), vec3<f32>(0.0), ratio > 0.0), powered, c > vec3<f32>(0.0));
}
";

/// The defect in the function it was found in: the scalar-exponent form of
/// volume_attenuation through the literal path (constant arguments) and the compute path
/// (the same rows from buffers). On Mesa's GL the literal path returns 1 in the second and
/// third channels; the compute path, and every path elsewhere, the reference.
#[test]
fn the_scalar_exponent_form_is_wrong_only_when_mesas_gl_folds_constants() {
    let Some(gpu) = adapter() else { return };
    let entry = find("volume_attenuation").unwrap();
    let sig = Signature::new(
        "scalar_exponent_attenuation",
        entry.args.to_vec(),
        Shape::Vec3,
    );
    let mut batch = Batch::new(entry.args);
    for c in [0.2, 0.5, 0.7] {
        batch
            .reals
            .extend_from_slice(&[c, c * 0.5, c * 0.25, 1.0, 2.0]);
    }
    let (reference, _) = refshade::measure::evaluate(entry, &batch);
    let (compute, _) = gpu
        .run_compute(SCALAR_EXPONENT_ATTENUATION, &sig, &batch)
        .unwrap();
    let (rows, literal) = gpu
        .run_literal(SCALAR_EXPONENT_ATTENUATION, &sig, &batch)
        .unwrap();
    assert_eq!(rows, [0, 1, 2]);
    let near = |values: &[f32]| {
        values
            .iter()
            .zip(&reference)
            .all(|(v, r)| (f64::from(*v) - r).abs() < 1e-6)
    };
    assert!(
        near(&compute),
        "compute {compute:?}, reference {reference:?}"
    );
    let defect = KNOWN_DEFECTS
        .iter()
        .find(|d| d.name == "mesa-glsl-pow-scalar-exponent")
        .unwrap();
    if defect.drivers.contain(gpu.adapter().id()) {
        for row in literal.chunks_exact(3) {
            assert_eq!(
                &row[1..],
                [1.0, 1.0],
                "literal {literal:?}: gone? drop the defect"
            );
        }
        assert!(
            near(&literal[..1]),
            "the first channel stays right: {literal:?}"
        );
    } else {
        assert!(
            near(&literal),
            "literal {literal:?}, reference {reference:?}"
        );
    }
}
