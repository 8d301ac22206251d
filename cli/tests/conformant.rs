//! The `conformant` model against a real implementation: every result the adapter (lavapipe
//! in CI, Mesa's GL in the second run) computes for a catalogue function, over the check's
//! domain rows and edges, lies inside the row's conformant interval. A result outside is a
//! non-conformance of the driver or a fault of the model; either is named here.

use refshade::catalogue::{Shape, CATALOGUE, KNOWN_DEFECTS};
use refshade::eval::rows::Compiled;
use refshade::gpu::{HostilePolicy, Plan, Signature};
use refshade::inputs::plan_inputs;
use refshade::wgsl;

mod support;
use support::adapter;

/// Results outside their intervals that a driver is known to return, each held by
/// [`llvmpipe_rounds_a_product_by_a_constant_one_ulp_low`]: (driver name, function, row).
const NONCONFORMANCES: &[(&str, &str, &[f64])] = &[(
    "llvmpipe",
    "diffuse_ibl",
    &[
        0.13797034323215485,
        0.8862510919570923,
        0.8722996115684509,
        5.570492744445801,
        0.11411545425653458,
        2.956291427835822e-5,
    ],
)];

/// Rows a function takes more than 2,000 loop iterations on (the samplers' largest edges)
/// are left out, as the exact model's test leaves them out.
const BUDGET: u64 = 2_000;

#[test]
fn every_adapter_result_lies_inside_its_conformant_interval() {
    let Some(gpu) = adapter() else { return };
    let plan = Plan {
        count: 1_000,
        hostile: HostilePolicy::Skip,
        ..Plan::default()
    };
    let id = gpu.adapter().id();
    let mut outside = Vec::new();
    let mut compared = 0usize;
    for entry in CATALOGUE {
        let defects: Vec<_> = KNOWN_DEFECTS
            .iter()
            .filter(|d| d.drivers.contain(id) && d.functions.contains(&entry.name))
            .collect();
        let compiled = Compiled::entry(entry).unwrap();
        let shapes: Vec<Shape> = entry.args.iter().map(|a| a.shape).collect();
        let planned = plan_inputs(entry.args, &plan);
        let library = wgsl::compose(&[entry.module]);
        let os = entry.output.len();
        for batch in [&planned.domain, &planned.edges] {
            let (values, _) = gpu
                .run_compute(&library, &Signature::of(entry), batch)
                .unwrap();
            for i in 0..batch.len() {
                let (reals, uints) = batch.row(i);
                if defects.iter().any(|d| (d.affects)(reals, uints)) {
                    continue;
                }
                let e = match compiled.enclose_row(&shapes, batch, i, BUDGET) {
                    Ok(e) => e,
                    Err(refshade::eval::EvalError::LoopBudget { .. }) => continue,
                    Err(e) => panic!("{}: {e}", entry.name),
                };
                compared += 1;
                let got = &values[i * os..(i + 1) * os];
                let inside = e.bounds.is_empty()
                    || got.iter().zip(&e.bounds).all(|(v, (lo, hi))| {
                        let anything = !(lo.is_finite() && hi.is_finite());
                        anything || (lo <= v && v <= hi)
                    });
                let known = NONCONFORMANCES.iter().any(|(driver, f, row)| {
                    gpu.adapter().name.contains(driver) && *f == entry.name && *row == reals
                });
                if !inside && !known {
                    outside.push(format!(
                        "{}({reals:?}, {uints:?}) = {got:?}, outside {:?}",
                        entry.name, e.bounds
                    ));
                }
            }
        }
    }
    println!("{compared} rows compared on {:?}", gpu.adapter());
    assert!(compared > 50_000, "{compared}");
    assert!(
        outside.is_empty(),
        "{} rows outside their conformant intervals, the first: {:#?}",
        outside.len(),
        &outside[..outside.len().min(10)]
    );
}

/// llvmpipe (Mesa 22.3.6) multiplies 0.7685628 (0x3f44c088) by the constant 0.31830987
/// (1/π, 0x3ea2f983) to 0x3e7a8333, one ULP below the correctly rounded 0x3e7a8334 (the
/// exact product is 0.24464112553), which WGSL's `*` must return; by a runtime operand of
/// the same value, and in a division by π, it rounds correctly. `diffuse_ibl` meets this on
/// one row of the check (its `albedo · E · 1/π`), 1 ULP inside its 3-ULP bound.
#[test]
fn llvmpipe_rounds_a_product_by_a_constant_one_ulp_low() {
    let Some(gpu) = adapter() else { return };
    if !gpu.adapter().name.contains("llvmpipe") {
        eprintln!("skipping: not llvmpipe");
        return;
    }
    let entry = refshade::catalogue::find("diffuse_ibl").unwrap();
    let mut batch = refshade::inputs::Batch::new(entry.args);
    batch.reals.extend_from_slice(NONCONFORMANCES[0].2);
    let run = |body: &str| {
        let source = format!(
            "fn diffuse_ibl(albedo: vec3<f32>, irradiance: vec3<f32>) -> vec3<f32> {{
                let x = albedo.x * irradiance.x;
                return vec3<f32>({body}, 0.0, 0.0);
            }}"
        );
        let (v, _) = gpu
            .run_compute(&source, &Signature::of(entry), &batch)
            .unwrap();
        v[0].to_bits()
    };
    let x = f32::from_bits(0x3f44c088);
    assert_eq!((x * core::f32::consts::FRAC_1_PI).to_bits(), 0x3e7a8334);
    assert_eq!(run("x * 0.31830987"), 0x3e7a8333, "{:?}", gpu.adapter());
    assert_eq!(run("x / 3.1415927"), 0x3e7a8334);
    assert_eq!(run("x * (irradiance.y * 2.7893195)"), 0x3e7a821c);
}
