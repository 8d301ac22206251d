//! refshade's shaders imported the way renderers import them: a naga_oil composer holding
//! every module composes a consumer's `#import refshade::...`, and a WESL compiler with the
//! refshade package compiles `import refshade::...;`; the results validate, and the imported
//! functions give, on the GPU, bit for bit what the plain WGSL gives.

use std::collections::HashMap;

use naga_oil::compose::{NagaModuleDescriptor, ShaderType};
use refshade::catalogue::{find, Shape, CATALOGUE};
use refshade::gpu::{Custom, HostilePolicy, Plan, Signature};
use refshade::inputs::plan_inputs;
use refshade::packages::{naga_oil_composer, naga_oil_source, wesl_package, wesl_source};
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

/// A consumer that imports each catalogue function by name from its own module (the line
/// `import` writes) and calls it with zeros: naga_oil and WESL bring in only what a shader
/// uses, so each must be called.
fn every_function(import: impl Fn(&str, &str) -> String) -> String {
    let mut shader = String::new();
    let mut body = String::new();
    for e in CATALOGUE {
        shader.push_str(&import(e.module.name(), e.name));
        let args: Vec<&str> = e.args.iter().map(|a| zero(a.shape)).collect();
        body.push_str(&format!(
            "    let {} = {}({});\n",
            e.name,
            e.name,
            args.join(", ")
        ));
    }
    shader.push_str(&format!("\nfn consumer() {{\n{body}}}\n"));
    shader
}

#[test]
fn every_catalogue_function_imports_from_its_module() {
    let shader = every_function(|module, name| format!("#import refshade::{module}::{name}\n"));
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

/// `consumer_d_ggx` and `consumer_fresnel` of `consumer` give the plain WGSL's results bit
/// for bit on every domain, edge and hostile row, and pass the check.
fn assert_matches_plain(gpu: &refshade::gpu::Gpu, consumer: &str, how: &str) {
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
        let mut imported_sig = Signature::of(entry);
        imported_sig.name = consumer_name.to_string();
        let planned = plan_inputs(entry.args, &plan);
        let plain = wgsl::compose(&[entry.module]);
        for batch in [&planned.domain, &planned.edges, &planned.hostile] {
            let (a, _) = gpu
                .run_compute(&plain, &Signature::of(entry), batch)
                .unwrap();
            let (b, _) = gpu.run_compute(consumer, &imported_sig, batch).unwrap();
            let same = a
                .iter()
                .zip(&b)
                .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()));
            assert!(
                same && a.len() == b.len(),
                "{term} {how}: the results differ"
            );
        }
        let custom = Custom::against(entry, consumer)
            .function(consumer_name)
            .build()
            .unwrap();
        let report = gpu.check_custom(&custom, &plan).unwrap();
        assert!(report.pass, "{term} {how}: {report:?}");
    }
}

#[test]
fn an_imported_function_matches_the_plain_wgsl_bit_for_bit() {
    let Some(gpu) = adapter() else {
        return;
    };
    assert_matches_plain(&gpu, &composed_consumer(), "through naga_oil");
}

/// `main.wesl` compiled with the refshade package, names unmangled, nothing stripped.
fn compile_wesl(main: &str) -> String {
    let dir = std::env::temp_dir().join(format!(
        "refshade-wesl-{}-{}",
        std::process::id(),
        main.len()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("main.wesl"), main).unwrap();
    let mut compiler = wesl::Wesl::new(&dir);
    compiler
        .add_package(wesl_package())
        .set_mangler(wesl::ManglerKind::None)
        .use_stripping(false);
    let wgsl = compiler
        .compile(&"package::main".parse().unwrap())
        .unwrap_or_else(|e| panic!("{e}"))
        .to_string();
    std::fs::remove_dir_all(dir).ok();
    wgsl
}

#[test]
fn every_catalogue_function_imports_from_its_wesl_module() {
    let shader = every_function(|module, name| format!("import refshade::{module}::{name};\n"));
    let wgsl = compile_wesl(&shader);
    validate(
        &naga::front::wgsl::parse_str(&wgsl)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&wgsl))),
    );
    // Dependent modules import what they use; plain naga refuses the lines.
    let ibl = wesl_source(Module::Ibl);
    assert!(
        ibl.starts_with("import package::brdf::{"),
        "{}",
        &ibl[..200]
    );
    assert!(naga::front::wgsl::parse_str(&ibl).is_err());
}

#[test]
fn a_wesl_imported_function_matches_the_plain_wgsl_bit_for_bit() {
    let Some(gpu) = adapter() else {
        return;
    };
    let consumer = compile_wesl(
        "import refshade::brdf::{d_ggx, fresnel_schlick};\n\
         fn consumer_d_ggx(n_dot_h: f32, alpha: f32) -> f32 { return d_ggx(n_dot_h, alpha); }\n\
         fn consumer_fresnel(f0: vec3<f32>, v_dot_h: f32) -> vec3<f32> { return fresnel_schlick(f0, v_dot_h); }\n",
    );
    assert_matches_plain(&gpu, &consumer, "through WESL");
}
