//! The shaders as import packages, generated from the plain `shaders/*.wgsl` files, which stay
//! the single source: naga_oil modules (`#define_import_path refshade::<module>` and
//! `#import` lines, which plain WGSL does not allow, so they are added here rather than
//! written into the files) and a WESL package (`import package::<dependency>::{...};`).

use crate::wgsl::Module;

/// The names a module declares at its top level (functions, constants, structs, aliases):
/// what a module that depends on it may use. The shader files start each top-level
/// declaration at the beginning of a line.
pub fn items(module: Module) -> Vec<&'static str> {
    module
        .source()
        .lines()
        .filter_map(|line| {
            let rest = ["fn ", "const ", "struct ", "alias ", "override "]
                .iter()
                .find_map(|k| line.strip_prefix(k))?;
            let end = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            Some(&rest[..end])
        })
        .filter(|name| !name.is_empty())
        .collect()
}

/// The naga_oil import path of a module: `refshade::<module>`.
pub fn import_path(module: Module) -> String {
    format!("refshade::{}", module.name())
}

/// Calls `f` with each identifier of `line` outside its comment that is a use of a name: not
/// a field (`x.dfg`) nor a declared name (`dfg: vec2<f32>`, a parameter or struct member),
/// with its byte range; returns the line rebuilt from what `f` gives for each (the name
/// itself, or a replacement).
fn map_uses(line: &str, mut f: impl FnMut(&str) -> Option<String>) -> String {
    let (code, comment) = match line.find("//") {
        Some(at) => line.split_at(at),
        None => (line, ""),
    };
    let bytes = code.as_bytes();
    let mut out = String::with_capacity(line.len());
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let word = &code[start..i];
            let field = code[..start].trim_end().ends_with('.');
            let declared = code[i..].trim_start().starts_with(':');
            let replacement = if field || declared { None } else { f(word) };
            match replacement {
                Some(replacement) => out.push_str(&replacement),
                None => out.push_str(word),
            }
        } else {
            let next = code[i..].chars().next().expect("inside the line");
            out.push(next);
            i += next.len_utf8();
        }
    }
    out.push_str(comment);
    out
}

/// The name a dependent module imports `module` under: not the module's own name, which
/// naga_oil would also substitute for struct members of that name (light's `color` field).
fn alias(module: Module) -> String {
    format!("refshade_mod_{}", module.name())
}

/// `module`'s source as a naga_oil module: its `#define_import_path`, an `#import` of each
/// module it depends on (as `refshade_mod_<dependency>`), then the plain WGSL with every use of a
/// dependency's item qualified (`refshade_mod_brdf::lambda_ggx`). naga_oil substitutes a name imported unqualified wherever it
/// appears, field accessors included, and shade has both `tonemap(...)` and
/// `options.tonemap`; qualified names are only ever uses.
pub fn naga_oil_source(module: Module) -> String {
    let mut out = format!("#define_import_path {}\n", import_path(module));
    let mut owners: Vec<(&str, Module)> = Vec::new();
    for dep in module.dependencies() {
        out.push_str(&format!(
            "#import {} as {}\n",
            import_path(*dep),
            alias(*dep)
        ));
        owners.extend(items(*dep).into_iter().map(|i| (i, *dep)));
    }
    for line in module.source().lines() {
        out.push_str(&map_uses(line, |word| {
            owners
                .iter()
                .find(|(item, _)| *item == word)
                .map(|(item, dep)| format!("{}::{item}", alias(*dep)))
        }));
        out.push('\n');
    }
    out
}

/// A naga_oil composer holding every refshade module, so that a shader's
/// `#import refshade::brdf::{d_ggx, fresnel_schlick}` (or `#import refshade::shade`) composes.
/// Modules are added in dependency order.
#[cfg(feature = "naga_oil")]
#[allow(clippy::result_large_err)] // naga_oil's own error type, returned as it comes.
pub fn naga_oil_composer() -> Result<naga_oil::compose::Composer, naga_oil::compose::ComposerError>
{
    let mut composer = naga_oil::compose::Composer::default();
    add_naga_oil_modules(&mut composer)?;
    Ok(composer)
}

/// Adds every refshade module to a composer of the caller's.
#[cfg(feature = "naga_oil")]
#[allow(clippy::result_large_err)] // naga_oil's own error type, returned as it comes.
pub fn add_naga_oil_modules(
    composer: &mut naga_oil::compose::Composer,
) -> Result<(), naga_oil::compose::ComposerError> {
    for module in Module::ALL {
        let source = naga_oil_source(module);
        let path = format!("refshade/{}.wgsl", module.name());
        composer.add_composable_module(naga_oil::compose::ComposableModuleDescriptor {
            source: &source,
            file_path: &path,
            language: naga_oil::compose::ShaderLanguage::Wgsl,
            ..Default::default()
        })?;
    }
    Ok(())
}

/// The items of `dependency` that `module` uses (not as a field or a declared name).
pub fn used_items(module: Module, dependency: Module) -> Vec<&'static str> {
    let offered = items(dependency);
    let mut used = std::collections::BTreeSet::new();
    for line in module.source().lines() {
        map_uses(line, |word| {
            if let Some(item) = offered.iter().find(|i| **i == word) {
                used.insert(*item);
            }
            None
        });
    }
    offered.into_iter().filter(|i| used.contains(i)).collect()
}

/// `module`'s source as a WESL module of the package: an `import package::<dependency>::{...};`
/// of what it uses of each module it depends on, then the plain WGSL.
pub fn wesl_source(module: Module) -> String {
    let mut out = String::new();
    for dep in module.dependencies() {
        let used = used_items(module, *dep);
        if !used.is_empty() {
            out.push_str(&format!(
                "import package::{}::{{{}}};\n",
                dep.name(),
                used.join(", ")
            ));
        }
    }
    out.push_str(module.source());
    out
}

/// refshade as a WESL package named `refshade`, one submodule per shader module, for
/// `Wesl::add_package`; a consumer writes `import refshade::brdf::{d_ggx, fresnel_schlick};`.
/// Built once, on first use, and kept for the life of the program.
#[cfg(feature = "wesl")]
pub fn wesl_package() -> &'static wesl::CodegenPkg {
    use wesl::{CodegenModule, CodegenPkg};
    static PACKAGE: std::sync::OnceLock<&'static CodegenPkg> = std::sync::OnceLock::new();
    PACKAGE.get_or_init(|| {
        let submodules: Vec<&'static CodegenModule> = Module::ALL
            .iter()
            .map(|m| {
                &*Box::leak(Box::new(CodegenModule {
                    name: m.name(),
                    source: Box::leak(wesl_source(*m).into_boxed_str()),
                    submodules: &[],
                }))
            })
            .collect();
        let root = Box::leak(Box::new(CodegenModule {
            name: "refshade",
            source: "",
            submodules: Box::leak(submodules.into_boxed_slice()),
        }));
        Box::leak(Box::new(CodegenPkg {
            crate_name: "refshade",
            root,
            dependencies: &[],
        }))
    })
}
