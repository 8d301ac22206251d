//! refshade's shaders imported the way renderers import them: a naga_oil composer holding
//! every module composes a consumer's `#import refshade::...`, the result validates, and the
//! imported function gives, on the GPU, bit for bit what the plain WGSL gives.

use std::collections::HashMap;

use naga_oil::compose::{NagaModuleDescriptor, ShaderType};
use refshade::catalogue::{find, Shape, CATALOGUE};
use refshade::gpu::{Custom, HostilePolicy, Plan, Signature};
use refshade::inputs::plan_inputs;
use refshade::packages::{naga_oil_composer, naga_oil_source};
use refshade::wgsl::{self, Module};

mod support;
use support::adapter;

const CONSUMER: &str = "
#import refshade::brdf::{d_ggx, fresnel_schlick}
#import refshade::shade

fn consumer_d_ggx(n_dot_h: f32, alpha: f32) -> f32 {
    return d_ggx(n_dot_h, alpha);
}

fn consumer_fresnel(f0: vec3<f32>, v_dot_h: f32) -> vec3<f32> {
    return fresnel_schlick(f0, v_dot_h);
}
";

fn validate(module: &naga::Module) -> naga::valid::ModuleInfo {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(module)
    .expect("the composed module validates")
}

/// The consumer composed by naga_oil, written back as WGSL.
fn composed_consumer() -> String {
    let mut composer = naga_oil_composer().expect("every refshade module adds");
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source: CONSUMER,
            file_path: "consumer.wgsl",
            shader_type: ShaderType::Wgsl,
            shader_defs: HashMap::new(),
            additional_imports: &[],
        })
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&composer)));
    let info = validate(&module);
    naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty()).unwrap()
}

/// A zero of a shape, as a WGSL expression.
fn zero(shape: Shape) -> &'static str {
    match shape {
        Shape::Scalar => "0.0",
        Shape::Uint => "0u",
        Shape::Vec2 => "vec2<f32>(0.0)",
        Shape::Vec3 => "vec3<f32>(0.0)",
    }
}

#[test]
fn every_catalogue_function_imports_from_its_module() {
    // One consumer that imports each function by name from its own module and calls it
    // (naga_oil brings in only what a shader uses, so each must be called).
    let mut shader = String::new();
    let mut body = String::new();
    for e in CATALOGUE {
        shader.push_str(&format!(
            "#import refshade::{}::{}\n",
            e.module.name(),
            e.name
        ));
        let args: Vec<&str> = e.args.iter().map(|a| zero(a.shape)).collect();
        body.push_str(&format!(
            "    let {} = {}({});\n",
            e.name,
            e.name,
            args.join(", ")
        ));
    }
    shader.push_str(&format!("\nfn consumer() {{\n{body}}}\n"));
    let mut composer = naga_oil_composer().unwrap();
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source: &shader,
            file_path: "all.wgsl",
            shader_type: ShaderType::Wgsl,
            ..Default::default()
        })
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&composer)));
    validate(&module);
    // The generated source names its path and imports its dependencies; plain naga refuses
    // it, which is why the files do not carry these lines.
    let ibl = naga_oil_source(Module::Ibl);
    assert!(ibl.starts_with(
        "#define_import_path refshade::ibl\n#import refshade::brdf as refshade_mod_brdf\n"
    ));
    assert!(ibl.contains("refshade_mod_brdf::lambda_ggx(nv, alpha)"));
    assert!(naga::front::wgsl::parse_str(&ibl).is_err());
}

#[test]
fn an_imported_function_matches_the_plain_wgsl_bit_for_bit() {
    let Some(gpu) = adapter() else {
        return;
    };
    let consumer = composed_consumer();
    let plan = Plan {
        count: 20_000,
        hostile: HostilePolicy::Fail,
        ..Plan::default()
    };
    for (term, consumer_name) in [
        ("d_ggx", "consumer_d_ggx"),
        ("fresnel_schlick", "consumer_fresnel"),
    ] {
        let entry = find(term).unwrap();
        let plain_sig = Signature::of(entry);
        let mut imported_sig = Signature::of(entry);
        imported_sig.name = consumer_name.to_string();
        let planned = plan_inputs(entry.args, &plan);
        let plain = wgsl::compose(&[entry.module]);
        for batch in [&planned.domain, &planned.edges, &planned.hostile] {
            let (a, _) = gpu.run_compute(&plain, &plain_sig, batch).unwrap();
            let (b, _) = gpu.run_compute(&consumer, &imported_sig, batch).unwrap();
            let same = a
                .iter()
                .zip(&b)
                .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()));
            assert!(
                same && a.len() == b.len(),
                "{term}: the imported results differ"
            );
        }
        // And the imported function passes the check itself.
        let custom = Custom::against(entry, consumer.as_str())
            .function(consumer_name)
            .build()
            .unwrap();
        let report = gpu.check_custom(&custom, &plan).unwrap();
        assert!(report.pass, "{term}: {report:?}");
    }
}
