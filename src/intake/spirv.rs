//! A SPIR-V module taken in as WGSL: naga's SPIR-V front end reads it, its functions get
//! back the names their authors gave them, and each function that takes its parameters by
//! pointer (glslang's SPIR-V passes every parameter so) gets a by-value twin of its name, so
//! that the rest of the intake reads it as it reads a user's WGSL.

use naga::{AddressSpace, Module, TypeInner};

use super::shader_error::ShaderError;
use crate::wrapper::HARNESS_PREFIX;

/// The prefix of the names the harness gives the user's own code.
pub const USER: &str = "refshade_harness_user_";

/// The prefix a pointer-taking function is renamed with, its by-value twin taking its name.
const BY_POINTER: &str = "refshade_harness_user_ptr_";

/// The name before a front end's mangling: glslang names an HLSL or GLSL function
/// `F(vf3;f1;`, its parameter types after the parenthesis.
fn unmangled(name: &str) -> &str {
    let name = name.trim_start_matches('@');
    name.split('(').next().unwrap_or(name)
}

/// `bytes`, a SPIR-V module, as WGSL text: every function under its unmangled name (an
/// overload keeps a suffix where two would clash), the entry points left out, and a
/// by-value twin for each function that takes pointers.
pub fn spirv_to_wgsl(bytes: &[u8]) -> Result<String, ShaderError> {
    let parse_error = |message: String| ShaderError::Parse {
        language: "SPIR-V",
        line: None,
        message,
    };
    let options = naga::front::spv::Options::default();
    let mut module = naga::front::spv::parse_u8_slice(bytes, &options)
        .map_err(|e| parse_error(e.to_string()))?;
    module.entry_points.clear();
    let mut taken: Vec<String> = Vec::new();
    let mut twins = Vec::new();
    let handles: Vec<_> = module.functions.iter().map(|(h, _)| h).collect();
    for h in handles {
        let f = &module.functions[h];
        let Some(raw) = f.name.clone() else { continue };
        let mut name = unmangled(&raw).to_string();
        // A name the harness gives the user's code (the entry point glslang needed) stays.
        if name.starts_with(HARNESS_PREFIX) && !name.starts_with(USER) {
            return Err(ShaderError::Reserved { name });
        }
        if taken.contains(&name) {
            name = format!("{name}_{}", taken.len());
        }
        taken.push(name.clone());
        let by_pointer = f.arguments.iter().any(|a| {
            matches!(
                module.types[a.ty].inner,
                TypeInner::Pointer {
                    space: AddressSpace::Function,
                    ..
                }
            )
        });
        if by_pointer {
            twins.push(by_value_twin(&module, h, &name).map_err(parse_error)?);
            module.functions[h].name = Some(format!("{BY_POINTER}{name}"));
        } else {
            module.functions[h].name = Some(name);
        }
    }
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| parse_error(format!("naga does not validate it: {}", e.into_inner())))?;
    let mut wgsl =
        naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
            .map_err(|e| parse_error(format!("naga cannot write it as WGSL: {e}")))?;
    for twin in twins {
        wgsl.push('\n');
        wgsl.push_str(&twin);
    }
    Ok(wgsl)
}

/// WGSL's name of a scalar or vector type of `f32`, `u32`, `i32` or `bool`.
fn wgsl_type(module: &Module, ty: naga::Handle<naga::Type>) -> Option<String> {
    let scalar = |s: naga::Scalar| match (s.kind, s.width) {
        (naga::ScalarKind::Float, 4) => Some("f32"),
        (naga::ScalarKind::Uint, 4) => Some("u32"),
        (naga::ScalarKind::Sint, 4) => Some("i32"),
        (naga::ScalarKind::Bool, _) => Some("bool"),
        _ => None,
    };
    match module.types[ty].inner {
        TypeInner::Scalar(s) => scalar(s).map(str::to_string),
        TypeInner::Vector { size, scalar: s } => {
            scalar(s).map(|t| format!("vec{}<{t}>", size as u8))
        }
        _ => None,
    }
}

/// `fn name(p0: T0, …) -> R { var v0 = p0; …; return refshade_harness_user_ptr_name(&v0, …); }`.
fn by_value_twin(
    module: &Module,
    h: naga::Handle<naga::Function>,
    name: &str,
) -> Result<String, String> {
    let f = &module.functions[h];
    let mut params = Vec::new();
    let mut locals = String::new();
    let mut args = Vec::new();
    for (k, a) in f.arguments.iter().enumerate() {
        let (ty, pointer) = match module.types[a.ty].inner {
            TypeInner::Pointer { base, .. } => (base, true),
            _ => (a.ty, false),
        };
        let t = wgsl_type(module, ty).ok_or_else(|| {
            format!(
                "{name}: parameter {} is not a scalar or vector, which the check cannot pass",
                k + 1
            )
        })?;
        params.push(format!("p{k}: {t}"));
        if pointer {
            locals.push_str(&format!("    var v{k} = p{k};\n"));
            args.push(format!("&v{k}"));
        } else {
            args.push(format!("p{k}"));
        }
    }
    let result = match &f.result {
        Some(r) => format!(
            " -> {}",
            wgsl_type(module, r.ty)
                .ok_or_else(|| format!("{name}: its result is not a scalar or vector"))?
        ),
        None => String::new(),
    };
    Ok(format!(
        "fn {name}({}){result} {{\n{locals}    return {BY_POINTER}{name}({});\n}}\n",
        params.join(", "),
        args.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mangled_names_lose_their_parameter_types() {
        assert_eq!(unmangled("F_Schlick(vf3;f1;"), "F_Schlick");
        assert_eq!(unmangled("plain"), "plain");
        assert_eq!(unmangled("@main("), "main");
    }

    #[test]
    fn a_module_that_is_not_spirv_is_a_parse_error() {
        let e = spirv_to_wgsl(b"not a module").unwrap_err();
        assert!(e.to_string().contains("SPIR-V"), "{e}");
    }
}
