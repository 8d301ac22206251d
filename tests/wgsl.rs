//! The WGSL twins: every module parses and validates with naga, alone and composed; the
//! catalogue, the Rust functions and the WGSL functions name the same set, with the same
//! argument order and types; and the documented WGSL examples compile against the library.

use naga::valid::{Capabilities, ValidationFlags, Validator};
use refshade::catalogue::{Shape, CATALOGUE};
use refshade::wgsl::{self, Module};

fn validate(label: &str, source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(source)));
    Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(source)));
    module
}

fn wgsl_type(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
    use naga::{ScalarKind, TypeInner, VectorSize};
    let scalar = |s: naga::Scalar| match (s.kind, s.width) {
        (ScalarKind::Float, 4) => "f32",
        (ScalarKind::Uint, 4) => "u32",
        _ => "other",
    };
    match module.types[ty].inner {
        TypeInner::Scalar(s) => scalar(s).to_string(),
        TypeInner::Vector { size, scalar: s } => {
            let n = match size {
                VectorSize::Bi => 2,
                VectorSize::Tri => 3,
                VectorSize::Quad => 4,
            };
            format!("vec{n}<{}>", scalar(s))
        }
        ref other => format!("{other:?}"),
    }
}

#[test]
fn every_module_validates_alone_with_its_dependencies_and_all_together() {
    for m in Module::ALL {
        if m.dependencies().is_empty() {
            validate(m.name(), m.source());
        }
        validate(m.name(), &wgsl::compose(&[m]));
    }
    validate("all", &wgsl::all());
    // Composition is idempotent and order-free: each module once, in dependency order.
    assert_eq!(
        wgsl::compose(&[Module::Ibl, Module::Brdf, Module::Ibl]),
        wgsl::compose(&[Module::Ibl])
    );
    assert_eq!(wgsl::compose(&Module::ALL), wgsl::all());
}

/// Module::ALL lists every module after the modules it needs: the order in which naga_oil
/// and WESL packagers add them (cli/tests/packages.rs) and `compose` emits them.
#[test]
fn modules_are_listed_after_their_dependencies() {
    for (at, module) in Module::ALL.iter().enumerate() {
        for dep in module.dependencies() {
            let dep_at = Module::ALL.iter().position(|m| m == dep).unwrap();
            assert!(
                dep_at < at,
                "{} needs {}, listed after it",
                module.name(),
                dep.name()
            );
        }
    }
}

#[test]
fn catalogue_and_wgsl_name_the_same_functions_with_the_same_signatures() {
    let module = validate("all", &wgsl::all());
    let mut public: Vec<String> = Vec::new();
    let mut composite: Vec<String> = Vec::new();
    for (_, f) in module.functions.iter() {
        let name = f.name.clone().unwrap_or_default();
        if name.starts_with("refshade_") {
            continue; // a private helper
        }
        if wgsl::FRAGMENT_ONLY.contains(&name.as_str()) {
            continue; // needs derivatives: wraps a catalogue function for fragment shaders
        }
        if wgsl::COMPOSITE.contains(&name.as_str()) {
            composite.push(name);
            continue; // takes structures: compared on whole images by `refshade render`
        }
        let args: Vec<String> = f
            .arguments
            .iter()
            .map(|a| wgsl_type(&module, a.ty))
            .collect();
        let result = f
            .result
            .as_ref()
            .map(|r| wgsl_type(&module, r.ty))
            .unwrap_or_default();
        let Some(entry) = CATALOGUE.iter().find(|e| e.name == name) else {
            panic!("WGSL function {name} has no catalogue entry (prefix private helpers with refshade_)");
        };
        let want: Vec<&str> = entry.args.iter().map(|a| a.shape.wgsl()).collect();
        assert_eq!(args, want, "{name}: argument types");
        assert_eq!(result, entry.output.wgsl(), "{name}: result type");
        let names: Vec<String> = f
            .arguments
            .iter()
            .map(|a| a.name.clone().unwrap_or_default())
            .collect();
        let want_names: Vec<&str> = entry.args.iter().map(|a| a.name).collect();
        assert_eq!(names, want_names, "{name}: argument names");
        public.push(name);
    }
    for name in wgsl::COMPOSITE {
        assert!(
            composite.iter().any(|n| n == name),
            "composite {name} has no WGSL function"
        );
    }
    for entry in CATALOGUE {
        assert!(
            public.iter().any(|n| n == entry.name),
            "catalogue entry {} has no WGSL twin",
            entry.name
        );
        assert!(
            entry
                .module
                .source()
                .contains(&format!("\nfn {}(", entry.name)),
            "{} is not in shaders/{}.wgsl",
            entry.name,
            entry.module.name()
        );
    }
}

#[test]
fn catalogue_and_rust_modules_name_the_same_functions() {
    let root = env!("CARGO_MANIFEST_DIR");
    for m in Module::ALL {
        // src/<module>.rs, or src/<module>/mod.rs where the module has parts.
        let rust = std::fs::read_to_string(format!("{root}/src/{}.rs", m.name()))
            .or_else(|_| std::fs::read_to_string(format!("{root}/src/{}/mod.rs", m.name())))
            .unwrap();
        let public: Vec<&str> = rust
            .lines()
            // Catalogued functions stand indented inside their module's `catalogue!` block.
            .filter_map(|l| l.trim_start().strip_prefix("pub fn "))
            .map(|l| l.split(['<', '(']).next().unwrap())
            .filter(|name| !wgsl::COMPOSITE.contains(name) && !wgsl::HOST_ONLY.contains(name))
            // Constructors of the modules' structures (`IndirectLight::new`).
            .filter(|name| *name != "new")
            .collect();
        let listed: Vec<&str> = CATALOGUE
            .iter()
            .filter(|e| e.module == m)
            .map(|e| e.name)
            .collect();
        assert_eq!(
            public,
            listed,
            "src/{}.rs and the catalogue, in order",
            m.name()
        );
    }
}

#[test]
fn shapes_spell_their_wgsl_types() {
    assert_eq!(Shape::Scalar.wgsl(), "f32");
    assert_eq!(Shape::Uint.wgsl(), "u32");
    assert_eq!(Shape::Vec2.wgsl(), "vec2<f32>");
    assert_eq!(Shape::Vec3.wgsl(), "vec3<f32>");
}

#[test]
fn documented_wgsl_examples_compile_against_the_library() {
    for (page, text) in [
        ("README.md", include_str!("../README.md")),
        ("docs/pipeline.md", include_str!("../docs/pipeline.md")),
    ] {
        let blocks: Vec<&str> = text
            .split("```wgsl\n")
            .skip(1)
            .map(|b| b.split("```").next().unwrap())
            .collect();
        assert!(!blocks.is_empty(), "{page} has a ```wgsl example");
        for block in blocks {
            validate(page, &format!("{}\n{block}", wgsl::all()));
        }
    }
}

#[test]
fn the_render_kernel_validates_over_the_library() {
    let module = validate("render.wgsl", &wgsl::render_kernel());
    assert!(module
        .entry_points
        .iter()
        .any(|e| e.name == "refshade_render"));
}

/// The comment block right above `fn name(` in the WGSL twin.
fn wgsl_header(entry: &refshade::catalogue::Entry) -> String {
    let source = entry.module.source();
    let at = source
        .find(&format!("\nfn {}(", entry.name))
        .unwrap_or_else(|| panic!("{} has no WGSL function", entry.name));
    let lines: Vec<&str> = source[..at].lines().collect();
    let start = lines
        .iter()
        .rposition(|l| !l.starts_with("//"))
        .map_or(0, |k| k + 1);
    lines[start..].join("\n")
}

#[test]
fn wgsl_headers_carry_the_declared_formula_and_source() {
    for entry in CATALOGUE {
        let header = wgsl_header(entry);
        assert!(
            header.contains(entry.formula),
            "shaders/{}.wgsl: the comment above {} lacks its formula `{}`:\n{header}",
            entry.module.name(),
            entry.name,
            entry.formula
        );
        assert!(
            header.contains(&format!("[{}]", entry.source)),
            "shaders/{}.wgsl: the comment above {} lacks its source [{}]:\n{header}",
            entry.module.name(),
            entry.name,
            entry.source
        );
    }
}

#[test]
fn every_harness_wrapper_validates_without_an_adapter() {
    use refshade::inputs::{plan_inputs, Plan};
    use refshade::wrapper::{compute_wrapper, fragment_wrapper, literal_wrapper, Signature};
    let plan = Plan {
        count: 64,
        ..Plan::default()
    };
    for entry in CATALOGUE {
        let library = wgsl::compose(&[entry.module]);
        let sig = Signature::of(entry);
        validate(entry.name, &compute_wrapper(&library, &sig));
        validate(entry.name, &fragment_wrapper(&library, &sig));
        let batch = plan_inputs(entry.args, &plan).domain;
        let (source, kept) = literal_wrapper(&library, &sig, &batch);
        assert!(!kept.is_empty(), "{}: no literal rows", entry.name);
        validate(entry.name, &source);
    }
}

/// The value of a WGSL constant, as naga's constant evaluation leaves it, and `rust` in the
/// same type (an `f32` literal is the Rust value rounded to `f32`).
fn constant_values(module: &naga::Module, c: &naga::Constant, rust: f64) -> (f64, f64) {
    match module.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::F32(x)) => (f64::from(x), f64::from(rust as f32)),
        naga::Expression::Literal(naga::Literal::U32(x)) => (f64::from(x), rust),
        ref other => panic!("{:?} is not a literal: {other:?}", c.name),
    }
}

#[test]
fn wgsl_constants_are_the_rust_constants() {
    use refshade::{brdf, clearcoat, fresnel, ibl, iridescence, light, render, tonemap};
    // Each REFSHADE_* constant of the WGSL and the Rust value it mirrors, rounded to f32 as
    // the WGSL literal is.
    let mirrored: &[(&str, f64)] = &[
        ("REFSHADE_PI", std::f64::consts::PI),
        ("REFSHADE_FRAC_1_PI", std::f64::consts::FRAC_1_PI),
        ("REFSHADE_TWO_PI", 2.0 * std::f64::consts::PI),
        ("REFSHADE_ALPHA_FLOOR", brdf::ALPHA_FLOOR),
        ("REFSHADE_COSINE_FLOOR", brdf::COSINE_FLOOR),
        ("REFSHADE_MIN_SHADE_ROUGHNESS", brdf::MIN_SHADE_ROUGHNESS),
        ("REFSHADE_MIN_SHADE_N_DOT_V", brdf::MIN_SHADE_N_DOT_V),
        ("REFSHADE_RADIANCE_CAP", ibl::RADIANCE_CAP),
        ("REFSHADE_HDR_CAP", tonemap::HDR_CAP),
        ("REFSHADE_PBR_NEUTRAL_F90", tonemap::PBR_NEUTRAL_F90),
        ("REFSHADE_PBR_NEUTRAL_START", tonemap::PBR_NEUTRAL_START),
        (
            "REFSHADE_PBR_NEUTRAL_DESATURATION",
            tonemap::PBR_NEUTRAL_DESATURATION,
        ),
        ("REFSHADE_MAX_LIGHTS", light::MAX_LIGHTS as f64),
        ("REFSHADE_MAX_TRANSPARENT", render::MAX_TRANSPARENT as f64),
        ("REFSHADE_IOR_MAX", fresnel::IOR_MAX),
        ("REFSHADE_ETA_MIN", fresnel::ETA_MIN),
        ("REFSHADE_EXTINCTION_MAX", fresnel::EXTINCTION_MAX),
        ("REFSHADE_CLEARCOAT_F0", clearcoat::CLEARCOAT_F0),
        ("REFSHADE_THICKNESS_MAX", iridescence::THICKNESS_MAX),
        ("REFSHADE_OPD_MAX", iridescence::OPD_MAX),
        ("REFSHADE_BASE_F0_MAX", iridescence::BASE_F0_MAX),
    ];
    let module = validate("render kernel", &wgsl::render_kernel());
    let mut seen = Vec::new();
    for (_, c) in module.constants.iter() {
        let Some(name) = c.name.as_deref().filter(|n| n.starts_with("REFSHADE_")) else {
            continue;
        };
        let Some((_, rust)) = mirrored.iter().find(|(n, _)| *n == name) else {
            panic!("{name} mirrors no Rust constant: add it to this table");
        };
        let (wgsl_value, rust_value) = constant_values(&module, c, *rust);
        assert_eq!(wgsl_value, rust_value, "{name}");
        seen.push(name.to_string());
    }
    for (name, _) in mirrored {
        assert!(seen.iter().any(|n| n == name), "{name} is not in the WGSL");
    }
    // The light list's array length is the same constant.
    let (_, list) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("LightList"))
        .expect("LightList");
    let naga::TypeInner::Struct { members, .. } = &list.inner else {
        panic!("LightList is not a struct")
    };
    let lights = members
        .iter()
        .find(|m| m.name.as_deref() == Some("lights"))
        .unwrap();
    match module.types[lights.ty].inner {
        naga::TypeInner::Array {
            size: naga::ArraySize::Constant(n),
            ..
        } => assert_eq!(n.get() as usize, light::MAX_LIGHTS, "LightList.lights"),
        ref other => panic!("LightList.lights: {other:?}"),
    }
}
