//! An absent extension changes nothing: the built-in scenes render bit for bit as they did
//! before the extensions joined the pipeline, and an extension at strength 0 leaves the
//! shading functions' bits alone whatever its other parameters say.
//!
//! The hashes below are of the renders of commit 0c67200, the last without the extensions
//! (the same on lavapipe: cli/tests/render.rs).

use glam::{DVec2, DVec3};
use refshade::brdf::brdf_metallic_roughness;
use refshade::color::Transfer;
use refshade::light::Incidence;
use refshade::material::{
    neutral_material_texels, resolve_material, MaterialFactors, MaterialSurface,
};
use refshade::real::Components;
use refshade::render::{builtin_scene, prepare_environment, render_cpu, EnvironmentSettings};
use refshade::shade::{shade_indirect, shade_light, IndirectLight, Scattering};
use refshade::Roughness;
use refshade::{Real, Vector2, Vector3};

mod scenes;
use scenes::image_hash as hash;

/// (scene, hash of its 40 x 40 `f32` render, of its `f64` render) at 0c67200.
const BEFORE_EXTENSIONS: [(&str, u64, u64); 3] = [
    ("grid", 0x4bd3_f9d0_e8cd_8696, 0x4860_95e0_1d2e_af5e),
    ("textured", 0xc6d3_0ab6_de46_1385, 0xf03e_6ab3_f23a_c6b0),
    ("furnace", 0x2f41_6b2a_ef5c_5345, 0xea5a_769a_9a62_9e27),
];

#[test]
fn the_older_scenes_render_as_before_the_extensions() {
    for (name, f32_hash, f64_hash) in BEFORE_EXTENSIONS {
        let scene = builtin_scene(name).unwrap();
        let env = prepare_environment(&scene.env, &EnvironmentSettings::default()).unwrap();
        let a = render_cpu::<f32>(&scene, &env, 40, 40).unwrap();
        let b = render_cpu::<f64>(&scene, &env, 40, 40).unwrap();
        assert_eq!(hash(&a), f32_hash, "{name}: f32 render changed");
        assert_eq!(hash(&b), f64_hash, "{name}: f64 render changed");
    }
}

/// Each extension at strength 0 (or, for KHR_materials_ior and specular, at its defaults)
/// with every other parameter of it set to something else.
fn absent_with_other_parameters<T: Real>(core: MaterialFactors<T>) -> [MaterialFactors<T>; 6] {
    let v3 = |x: f64, y: f64, z: f64| T::Vec3::new(T::lit(x), T::lit(y), T::lit(z));
    let t = T::lit;
    [
        MaterialFactors {
            clearcoat_roughness: t(0.3),
            ..core
        },
        MaterialFactors {
            sheen_roughness: t(0.5),
            ..core
        },
        MaterialFactors {
            anisotropy_rotation: t(1.1),
            ..core
        },
        MaterialFactors {
            iridescence_ior: t(2.0),
            iridescence_thickness_min: t(50.0),
            iridescence_thickness_max: t(900.0),
            ..core
        },
        MaterialFactors {
            thickness: t(3.0),
            attenuation_distance: t(0.2),
            attenuation_color: v3(0.9, 0.3, 0.1),
            ..core
        },
        // The specular colour at 1 and the index at 1.5 are the defaults themselves.
        MaterialFactors {
            ior: t(1.5),
            specular: T::ONE,
            ..core
        },
    ]
}

/// The components' bits, so that equality is bit for bit (−0 against +0 included).
fn bits<T: Real>(v: T::Vec3) -> [u64; 3] {
    v.components().map(|c| c.to_f64().to_bits())
}

/// shade_light and shade_indirect of `surface` against the core model's formulas,
/// composed from the catalogue functions as the pipeline composed them before the
/// extensions, bit for bit.
fn assert_core_bits<T: Real>(surface: &MaterialSurface<T>, what: &str) {
    let n = T::Vec3::new(T::ZERO, T::ZERO, T::ONE);
    let v = T::Vec3::new(T::lit(0.6), T::ZERO, T::lit(0.8));
    for l in [
        T::Vec3::new(T::lit(-0.48), T::lit(0.6), T::lit(0.64)),
        T::Vec3::new(T::lit(0.8), T::ZERO, T::lit(0.6)),
        T::Vec3::new(T::lit(0.6), T::ZERO, T::lit(-0.8)),
    ] {
        let incidence = Incidence {
            l,
            radiance: T::Vec3::new(T::lit(2.0), T::lit(3.0), T::lit(4.0)),
        };
        let got = shade_light(
            surface,
            n,
            v,
            &incidence,
            T::Vec2::new(T::lit(0.7), T::lit(0.9)),
        );
        let n_dot_l = n.dot(l);
        let want = if n_dot_l > T::ZERO {
            let h = (v + l).normalize_or(n);
            brdf_metallic_roughness::<T>(
                surface.albedo,
                surface.metallic,
                Roughness(surface.roughness),
                n.dot(v),
                n_dot_l,
                n.dot(h).saturate(),
                v.dot(h).saturate(),
            ) * incidence.radiance
                * n_dot_l.min(T::ONE)
        } else {
            T::Vec3::splat(T::ZERO)
        };
        assert_eq!(
            bits::<T>(got),
            bits::<T>(want),
            "{what}: shade_light at l = {l:?}"
        );
    }
    // Every extension read hostile: an absent layer must not read it.
    let reads = IndirectLight {
        clearcoat_prefiltered: T::Vec3::splat(T::lit(7.0)),
        clearcoat_dfg: T::Vec2::new(T::lit(0.3), T::lit(0.2)),
        sheen_prefiltered: T::Vec3::splat(T::lit(5.0)),
        sheen_albedo: T::lit(0.8),
        transmitted: T::Vec3::splat(T::lit(9.0)),
        ..IndirectLight::new(
            T::Vec3::new(T::lit(0.7), T::lit(0.5), T::lit(0.3)),
            T::Vec3::new(T::lit(1.2), T::lit(1.4), T::lit(1.6)),
            T::Vec2::new(T::lit(0.6), T::lit(0.05)),
        )
    };
    let plain = IndirectLight::new(reads.prefiltered, reads.irradiance, reads.dfg);
    for scattering in [Scattering::Multiple, Scattering::Single] {
        let with_reads = shade_indirect(surface, n, v, &reads, scattering);
        let without = shade_indirect(surface, n, v, &plain, scattering);
        assert_eq!(
            bits::<T>(with_reads),
            bits::<T>(without),
            "{what}: {scattering:?}"
        );
    }
}

/// The core model's indirect light, composed as the pipeline composed it before.
fn core_indirect(
    surface: &MaterialSurface<f64>,
    n: DVec3,
    v: DVec3,
    i: &IndirectLight<f64>,
) -> DVec3 {
    let m = surface.metallic.clamp(0.0, 1.0);
    let f0 = DVec3::splat(0.04 * (1.0 - m)) + surface.albedo.clamp(DVec3::ZERO, DVec3::ONE) * m;
    let e = refshade::ibl::multiscatter_ibl::<f64>(f0, i.dfg);
    let diffuse = refshade::ibl::diffuse_ibl::<f64>(surface.albedo, i.irradiance);
    let _ = (n, v);
    (i.prefiltered.clamp(DVec3::ZERO, DVec3::splat(1e18)) * e
        + diffuse * (DVec3::ONE - e).max(DVec3::ZERO) * (1.0 - m))
        * surface.occlusion.clamp(0.0, 1.0)
}

#[test]
fn an_extension_at_strength_zero_leaves_the_core_bits() {
    let mut rng = refshade::inputs::SplitMix64::new(15);
    for k in 0..400 {
        let mut pick = || rng.next_f64();
        let core64 = MaterialFactors::<f64> {
            base_color: DVec3::new(pick(), pick(), pick()),
            metallic: if k % 3 == 0 { 0.0 } else { pick() },
            roughness: pick(),
            ..MaterialFactors::default()
        };
        let core32 = MaterialFactors::<f32> {
            base_color: core64.base_color.as_vec3(),
            metallic: core64.metallic as f32,
            roughness: core64.roughness as f32,
            ..MaterialFactors::default()
        };
        let texels = neutral_material_texels();
        for (j, factors) in absent_with_other_parameters(core64).iter().enumerate() {
            let surface = resolve_material(factors, &texels, Transfer::Gamma);
            assert_core_bits(&surface, &format!("f64 material {k}, absent extension {j}"));
            if j == 0 {
                let n = DVec3::Z;
                let v = DVec3::new(0.6, 0.0, 0.8);
                let i = IndirectLight::new(
                    DVec3::new(0.7, 0.5, 0.3),
                    DVec3::new(1.2, 1.4, 1.6),
                    DVec2::new(0.6, 0.05),
                );
                assert_eq!(
                    bits::<f64>(shade_indirect(&surface, n, v, &i, Scattering::Multiple)),
                    bits::<f64>(core_indirect(&surface, n, v, &i)),
                    "f64 material {k}: indirect light"
                );
            }
        }
        for (j, factors) in absent_with_other_parameters(core32).iter().enumerate() {
            let surface = resolve_material(factors, &neutral_material_texels(), Transfer::Srgb);
            assert_core_bits(&surface, &format!("f32 material {k}, absent extension {j}"));
        }
    }
    // The default index's f0 is the core model's 0.04 in both precisions.
    assert_eq!(refshade::fresnel::f0_from_ior(1.5f32), 0.04f32);
    assert_eq!(refshade::fresnel::f0_from_ior(1.5f64), 0.04f64);
}
