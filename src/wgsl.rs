//! The WGSL twins, as source text that another renderer can paste or prepend.
//!
//! The shaders are plain WGSL without a preprocessor. WGSL has no imports, so a module that
//! calls into another is composed after it: [`compose`] returns the requested modules and
//! everything they depend on, each once, in dependency order. Every public function of a
//! module has the name and argument order of its Rust twin (docs/SPEC.md); private helpers and
//! constants carry a `refshade_` / `REFSHADE_` prefix so that they do not collide with the
//! host renderer's own names.

/// Declares [`Module`] from one list: each module's documentation, variant, name (which fixes
/// `shaders/<name>.wgsl`) and direct dependencies, in an order where each follows its
/// dependencies. The enum, [`Module::ALL`], the names, the sources and the dependencies are
/// derived from it, so a new module is one entry here (and its `catalogue!` block's part in
/// `catalogue::PARTS`).
macro_rules! modules {
    ($( $(#[$doc:meta])* $variant:ident = $name:literal needs [$($dep:ident),*] ),+ $(,)?) => {
        /// One shader module, `shaders/<name>.wgsl`, twin of `src/<name>.rs`.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Module {
            $( $(#[$doc])* $variant ),+
        }

        impl Module {
            /// Every module, in an order where each follows its dependencies.
            pub const ALL: [Module; [$($name),+].len()] = [$(Module::$variant),+];

            /// The module's name, as in `shaders/<name>.wgsl`.
            pub fn name(self) -> &'static str {
                match self {
                    $( Module::$variant => $name ),+
                }
            }

            /// The module's WGSL source, alone (see [`Module::dependencies`]).
            pub fn source(self) -> &'static str {
                match self {
                    $( Module::$variant => include_str!(concat!("../shaders/", $name, ".wgsl")) ),+
                }
            }

            /// The modules whose functions this one calls, directly.
            pub fn dependencies(self) -> &'static [Module] {
                match self {
                    $( Module::$variant => &[$(Module::$dep),*] ),+
                }
            }
        }
    };
}

modules! {
    /// `color.wgsl`: gamma and sRGB transfer functions.
    Color = "color" needs [],
    /// `tonemap.wgsl`: tone mapping operators.
    Tonemap = "tonemap" needs [],
    /// `brdf.wgsl`: microfacet and diffuse BRDF terms.
    Brdf = "brdf" needs [],
    /// `fresnel.wgsl`: f0 from an index of refraction, the exact dielectric and conductor
    /// Fresnel equations and the F82-tint model.
    Fresnel = "fresnel" needs [Brdf],
    /// `anisotropy.wgsl`: anisotropic GGX, its visibility and its visible-normal sampler
    /// (KHR_materials_anisotropy).
    Anisotropy = "anisotropy" needs [Brdf],
    /// `clearcoat.wgsl`: the clear coat's lobe, its visibility and its layering
    /// (KHR_materials_clearcoat).
    Clearcoat = "clearcoat" needs [Brdf],
    /// `ibl.wgsl`: Hammersley, GGX sampling, the DFG term and the IBL readers.
    Ibl = "ibl" needs [Brdf, Anisotropy],
    /// `sheen.wgsl`: the sheen lobe's visibility terms, its albedo scaling and the sampler
    /// of its albedo table (KHR_materials_sheen); after `ibl`, whose Hammersley set it uses.
    Sheen = "sheen" needs [Brdf, Ibl],
    /// `normal.wgsl`: normal mapping.
    Normal = "normal" needs [],
    /// `transmission.wgsl`: the refracted direction, the thin-walled transmission lobe and
    /// volume attenuation (KHR_materials_transmission, KHR_materials_volume).
    Transmission = "transmission" needs [Brdf, Fresnel, Normal],
    /// `iridescence.wgsl`: the thin-film Fresnel of KHR_materials_iridescence and its
    /// spectral sensitivity.
    Iridescence = "iridescence" needs [Brdf, Fresnel],
    /// `light.wgsl`: punctual lights, their falloffs and the light list.
    Light = "light" needs [Color, Normal],
    /// `material.wgsl`: material factors, texels and the linear surface.
    Material = "material" needs [Color, Fresnel, Iridescence],
    /// `shade.wgsl`: the per-fragment model with glTF's material extensions, indirect +
    /// direct + emission, tone mapped.
    Shade = "shade" needs [Color, Tonemap, Brdf, Fresnel, Anisotropy, Clearcoat, Ibl, Sheen, Normal, Transmission, Iridescence, Light, Material],
    /// `blend.wgsl`: the blend equations of alpha compositing.
    Blend = "blend" needs [],
}

impl Module {
    /// The module by its name, if there is one.
    pub fn from_name(name: &str) -> Option<Module> {
        Module::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Public WGSL functions that only a fragment shader can call (they take screen-space
/// derivatives), so they have no catalogue entry: each wraps one that has.
pub const FRAGMENT_ONLY: &[&str] = &["fragment_perturb_normal"];

/// Public functions, in Rust and WGSL alike, that take or return the structures of the
/// material, light and shade modules, which the catalogue's shapes do not spell: the
/// catalogue covers the functions they compose, and `refshade render` compares them on whole
/// images, CPU against GPU.
pub const COMPOSITE: &[&str] = &[
    "light_incidence",
    "neutral_material_texels",
    "resolve_material",
    "shade_light",
    "shade_indirect",
    "indirect_light",
    "anisotropic_bent_normal",
    "shade_radiance",
    "shade_fragment",
];

/// Public Rust functions with no WGSL function: the draw order of transparent objects, which
/// the host sorts, and the light loop, which a shader writes over its own binding (WGSL cannot
/// pass a pointer to a uniform or storage array into a function; see `shade_lights`).
pub const HOST_ONLY: &[&str] = &["draw_order", "shade_lights"];

/// The source of `modules` and of all they depend on, each once, in dependency order,
/// ready to prepend to a shader that calls them.
pub fn compose(modules: &[Module]) -> String {
    let mut wanted = [false; Module::ALL.len()];
    let mut stack: Vec<Module> = modules.to_vec();
    while let Some(m) = stack.pop() {
        let slot = &mut wanted[m as usize];
        if !*slot {
            *slot = true;
            stack.extend_from_slice(m.dependencies());
        }
    }
    let mut out = String::new();
    for m in Module::ALL.into_iter().filter(|m| wanted[*m as usize]) {
        out.push_str(&format!("// ---- refshade {}.wgsl ----\n", m.name()));
        out.push_str(m.source());
        out.push('\n');
    }
    out
}

/// Every module, composed: the whole WGSL library.
pub fn all() -> String {
    compose(&Module::ALL)
}

/// `shaders/render.wgsl`, the GPU twin of [`crate::render`]: not a library module (it declares
/// bindings and its entry point `refshade_render`), so it is not in [`Module::ALL`].
pub const RENDER_KERNEL: &str = include_str!("../shaders/render.wgsl");

/// `shaders/prefilter.wgsl`, the GPU twin of the prefilter's convolution
/// (`refshade::gpu::Gpu::prefilter`): not a library module (it declares bindings and its
/// entry point `refshade_prefilter`), so it is not in [`Module::ALL`].
pub const PREFILTER_KERNEL: &str = include_str!("../shaders/prefilter.wgsl");

/// The renderer's whole shader: the shade and blend modules with their dependencies, then
/// [`RENDER_KERNEL`].
pub fn render_kernel() -> String {
    let mut source = compose(&[Module::Shade, Module::Blend]);
    source.push_str("// ---- refshade render.wgsl ----\n");
    source.push_str(RENDER_KERNEL);
    source
}
