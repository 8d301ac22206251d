//! The structures the renderer's kernel binds, as `#[repr(C)]` bytemuck types laid out as
//! WGSL lays out `shaders/render.wgsl`'s and `shaders/light.wgsl`'s structs (a vec3 takes 12
//! bytes and aligns to 16, so a scalar follows it in the same 16). A test reads the WGSL
//! structs' offsets and sizes from naga and holds every field here to them.

use bytemuck::{Pod, Zeroable};

use crate::light::MAX_LIGHTS;

/// Declares a `#[repr(C)]` Pod struct and `FIELDS`, each field's name and byte offset, for
/// the layout test. Fields whose names start with `_` are padding that WGSL may leave implicit.
macro_rules! gpu_struct {
    (
        $(#[$meta:meta])*
        pub struct $name:ident { $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty ),* $(,)? }
    ) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
        pub struct $name { $( $(#[$fmeta])* pub $field: $ty ),* }

        impl Default for $name {
            /// All zeros, padding included.
            fn default() -> $name {
                $name::zeroed()
            }
        }

        impl $name {
            /// Every field's name and byte offset, in order.
            #[allow(dead_code)]
            pub const FIELDS: &'static [(&'static str, usize)] =
                &[$( (stringify!($field), core::mem::offset_of!($name, $field)) ),*];
        }
    };
}

gpu_struct! {
    /// `ShadeOptions` of shade.wgsl: the choices' codes.
    pub struct GpuShadeOptions {
        pub transfer: u32,
        pub multiscatter: u32,
        pub tonemap: u32,
        pub output: u32,
    }
}

gpu_struct! {
    /// `Frame` of render.wgsl: the view, the counts, the options and the SH9 radiance.
    pub struct GpuFrame {
        pub eye: [f32; 3],
        pub width: u32,
        pub forward: [f32; 3],
        pub height: u32,
        pub right: [f32; 3],
        pub object_count: u32,
        pub up: [f32; 3],
        pub level_count: u32,
        pub options: GpuShadeOptions,
        pub first_env_grid: u32,
        pub green: u32,
        pub _pad0: u32,
        pub _pad1: u32,
        pub sh: [[f32; 4]; 9],
    }
}

gpu_struct! {
    /// `PunctualLight` of light.wgsl.
    pub struct GpuLight {
        pub position: [f32; 3],
        pub kind: u32,
        pub direction: [f32; 3],
        pub range: f32,
        pub color: [f32; 3],
        pub intensity: f32,
        pub cos_outer: f32,
        pub cos_inner: f32,
        pub _tail: [u32; 2],
    }
}

gpu_struct! {
    /// `LightList` of light.wgsl: the count, then [`MAX_LIGHTS`] slots (unused ones zero).
    pub struct GpuLightList {
        pub count: u32,
        pub _pad: [u32; 3],
        pub lights: [GpuLight; MAX_LIGHTS],
    }
}

gpu_struct! {
    /// `MaterialFactors` of material.wgsl.
    pub struct GpuMaterialFactors {
        pub base_color: [f32; 3],
        pub base_alpha: f32,
        pub emissive: [f32; 3],
        pub metallic: f32,
        pub roughness: f32,
        pub emissive_strength: f32,
        pub ior: f32,
        pub specular: f32,
        pub specular_color: [f32; 3],
        pub clearcoat: f32,
        pub sheen_color: [f32; 3],
        pub sheen_roughness: f32,
        pub attenuation_color: [f32; 3],
        pub attenuation_distance: f32,
        pub clearcoat_roughness: f32,
        pub anisotropy_strength: f32,
        pub anisotropy_rotation: f32,
        pub iridescence: f32,
        pub iridescence_ior: f32,
        pub iridescence_thickness_min: f32,
        pub iridescence_thickness_max: f32,
        pub transmission: f32,
        pub thickness: f32,
        pub _tail: [u32; 3],
    }
}

gpu_struct! {
    /// `Object` of render.wgsl: a sphere, its factors, its map slots (-1: none).
    pub struct GpuObject {
        pub center: [f32; 3],
        pub radius: f32,
        pub factors: GpuMaterialFactors,
        pub maps0: [i32; 4],
        pub maps1: [i32; 4],
        pub maps2: [i32; 4],
        pub maps3: [i32; 4],
        pub uv_scale: [f32; 2],
        pub transparent: u32,
        pub _pad: u32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The offsets and size of the WGSL struct `name` in the composed render kernel.
    fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let (handle, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("render.wgsl has no struct {name}"));
        let naga::TypeInner::Struct { members, .. } = &ty.inner else {
            panic!("{name} is not a struct");
        };
        let fields = members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
            .collect();
        (fields, layouter[handle].size)
    }

    fn assert_layout(module: &naga::Module, name: &str, rust: &[(&str, usize)], size: usize) {
        let (wgsl, wgsl_size) = wgsl_layout(module, name);
        assert_eq!(size, wgsl_size as usize, "{name}: size");
        for (field, offset) in &wgsl {
            let found = rust.iter().find(|(n, _)| n == field);
            assert_eq!(
                found.map(|(_, o)| *o),
                Some(*offset as usize),
                "{name}.{field}: offset in Rust against WGSL"
            );
        }
        for (field, _) in rust.iter().filter(|(n, _)| !n.starts_with('_')) {
            assert!(
                wgsl.iter().any(|(n, _)| n == field),
                "{name}.{field} is not in the WGSL struct"
            );
        }
    }

    #[test]
    fn rust_structs_have_the_wgsl_layout() {
        let source = crate::wgsl::render_kernel();
        let module = naga::front::wgsl::parse_str(&source).unwrap();
        use core::mem::size_of;
        assert_layout(
            &module,
            "ShadeOptions",
            GpuShadeOptions::FIELDS,
            size_of::<GpuShadeOptions>(),
        );
        assert_layout(&module, "Frame", GpuFrame::FIELDS, size_of::<GpuFrame>());
        assert_layout(
            &module,
            "PunctualLight",
            GpuLight::FIELDS,
            size_of::<GpuLight>(),
        );
        assert_layout(
            &module,
            "LightList",
            GpuLightList::FIELDS,
            size_of::<GpuLightList>(),
        );
        assert_layout(
            &module,
            "MaterialFactors",
            GpuMaterialFactors::FIELDS,
            size_of::<GpuMaterialFactors>(),
        );
        assert_layout(&module, "Object", GpuObject::FIELDS, size_of::<GpuObject>());
    }
}
