//! The composite functions of the shading pipeline (material, light, shade), which the
//! catalogue's shapes cannot spell: against independent transcriptions, the energy of the
//! multiple-scattering split sum, and finite results for hostile inputs.

use approx::assert_abs_diff_eq;
use glam::{DVec2, DVec3, Vec2, Vec3};
use proptest::prelude::*;
use refshade::color::Transfer;
use refshade::light::{light_incidence, LightKind, PunctualLight};
use refshade::material::{
    neutral_material_texels, resolve_material, MaterialFactors, MaterialSurface, MaterialTexels,
};
use refshade::shade::{
    shade_fragment, shade_indirect, shade_light, shade_lights, IndirectLight, Scattering,
    ShadeOptions,
};
use refshade::tonemap::Tonemapper;

fn srgb_decode(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

mod common;
use common::strategies::{rgb, unit};

/// The surface of glTF's default material: every extension absent.
fn core_surface() -> MaterialSurface<f64> {
    resolve_material(
        &MaterialFactors::default(),
        &neutral_material_texels(),
        Transfer::Linear,
    )
}

proptest! {
    #[test]
    fn resolve_material_multiplies_decoded_factors_and_texels(
        base in rgb(), base_alpha in unit(), emissive in rgb(), metallic in unit(), roughness in unit(),
        strength in 0.0..10.0f64, tex_base in rgb(), tex_alpha in unit(), tex_m in unit(), tex_r in unit(),
        tex_e in rgb(), occlusion in unit(), opacity in unit(), code in 0u32..3,
    ) {
        let factors = MaterialFactors::<f64> {
            base_color: base, base_alpha, emissive, metallic, roughness, emissive_strength: strength,
            ..MaterialFactors::default()
        };
        let texels = MaterialTexels::<f64> {
            base_color: tex_base, base_alpha: tex_alpha, metallic: tex_m, roughness: tex_r,
            emissive: tex_e, occlusion, opacity, ..neutral_material_texels()
        };
        let s = resolve_material(&factors, &texels, Transfer::ALL[code as usize]);
        let decode = |c: f64| match code { 0 => c.powf(2.2), 1 => srgb_decode(c), _ => c };
        for k in 0..3 {
            assert_abs_diff_eq!(s.albedo[k], decode(base[k]) * decode(tex_base[k]), epsilon = 1e-15);
            assert_abs_diff_eq!(s.emissive[k], decode(emissive[k]) * decode(tex_e[k]) * strength, epsilon = 1e-14);
        }
        assert_abs_diff_eq!(s.alpha, base_alpha * tex_alpha * opacity, epsilon = 1e-15);
        assert_abs_diff_eq!(s.metallic, metallic * tex_m, epsilon = 1e-15);
        assert_abs_diff_eq!(s.roughness, roughness * tex_r, epsilon = 1e-15);
        prop_assert_eq!(s.occlusion, occlusion);
    }

    #[test]
    fn multiple_scattering_returns_a_uniform_environment_exactly(
        scale in unit(), bias_share in unit(), metallic in prop_oneof![Just(0.0), Just(1.0)],
        roughness in unit(), n_dot_v in 0.001..=1.0f64,
    ) {
        // White, dielectric or metal, in a uniform radiance L = 1: any LUT value (scale + bias
        // <= 1) gives back L, the energy identity of Fdez-Aguera's split sum.
        let bias = bias_share * (1.0 - scale);
        let surface = MaterialSurface::<f64> {
            albedo: DVec3::ONE, alpha: 1.0, metallic, roughness, emissive: DVec3::ZERO, occlusion: 1.0,
            ..core_surface()
        };
        let v = DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
        let indirect = IndirectLight::<f64>::new(
            DVec3::ONE, DVec3::splat(std::f64::consts::PI), DVec2::new(scale, bias),
        );
        let out = shade_indirect(&surface, DVec3::Z, v, &indirect, Scattering::Multiple);
        prop_assert!((out - DVec3::ONE).abs().max_element() <= 1e-12, "{:?}", out);
    }

    #[test]
    fn single_scattering_is_learnopengls_ambient_term(
        albedo in rgb(), metallic in unit(), roughness in unit(), n_dot_v in 0.001..=1.0f64,
        scale in unit(), bias in 0.0..0.2f64, pre in rgb(), irr in rgb(), occlusion in unit(),
    ) {
        // LearnOpenGL's IBL ambient, transcribed: kS = F_roughness, kD = (1 - kS)(1 - m),
        // (kD albedo irradiance / pi + prefiltered (F scale + bias)) ao.
        let surface = MaterialSurface::<f64> {
            albedo, alpha: 1.0, metallic, roughness, emissive: DVec3::ZERO, occlusion, ..core_surface()
        };
        let v = DVec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
        let indirect = IndirectLight::<f64>::new(pre, irr, DVec2::new(scale, bias));
        let out = shade_indirect(&surface, DVec3::Z, v, &indirect, Scattering::Single);
        let r = roughness.clamp(0.045, 1.0);
        for k in 0..3 {
            let f0 = 0.04 * (1.0 - metallic) + albedo[k] * metallic;
            let f = f0 + ((1.0 - r).max(f0) - f0) * (1.0 - n_dot_v.max(1e-4)).powi(5);
            let kd = (1.0 - f) * (1.0 - metallic);
            let want = (kd * albedo[k] * irr[k] / std::f64::consts::PI + pre[k] * (f * scale + bias)) * occlusion;
            prop_assert!((out[k] - want).abs() <= 1e-12 * want.max(1.0), "{k}: {} vs {want}", out[k]);
        }
    }
}

fn point(position: DVec3, intensity: f64) -> PunctualLight<f64> {
    PunctualLight {
        position,
        kind: LightKind::Point,
        direction: DVec3::NEG_Z,
        range: 10.0,
        color: DVec3::ONE,
        intensity,
        cos_outer: 0.8,
        cos_inner: 0.9,
    }
}

#[test]
fn light_incidence_of_each_kind() {
    let p = DVec3::ZERO;
    // Point: towards the light, intensity times the windowed inverse square.
    let light = point(DVec3::new(0.0, 0.0, 2.0), 8.0);
    let i = light_incidence(&light, p, Transfer::Linear);
    let window = (1.0 - (2.0f64 / 10.0).powi(4)).powi(2);
    assert!((i.l - DVec3::Z).length() < 1e-15);
    assert!(
        (i.radiance - DVec3::splat(8.0 * window / 5.0))
            .abs()
            .max_element()
            < 1e-14
    );
    // Spot: on its axis fully lit; outside the outer cone dark.
    let spot = PunctualLight {
        kind: LightKind::Spot,
        ..light
    };
    assert_eq!(
        light_incidence(&spot, p, Transfer::Linear).radiance,
        i.radiance
    );
    let aside = light_incidence(&spot, DVec3::new(3.0, 0.0, 0.0), Transfer::Linear);
    assert_eq!(aside.radiance, DVec3::ZERO);
    // Directional: against its direction, no falloff; the colour decoded by the transfer.
    let sun = PunctualLight {
        kind: LightKind::Directional,
        direction: DVec3::new(0.0, -2.0, 0.0),
        color: DVec3::splat(0.5),
        ..light
    };
    let s = light_incidence(&sun, DVec3::splat(1e6), Transfer::Gamma);
    assert!((s.l - DVec3::Y).length() < 1e-15);
    assert!(
        (s.radiance - DVec3::splat(8.0 * 0.5f64.powf(2.2)))
            .abs()
            .max_element()
            < 1e-14
    );
    // A light at the point itself sends nothing usable.
    let here = light_incidence(&point(p, 8.0), p, Transfer::Linear);
    assert_eq!(here.l, DVec3::ZERO);
}

#[test]
fn shade_light_is_the_brdf_times_irradiance_times_cosine() {
    let surface = resolve_material(
        &MaterialFactors::<f64> {
            base_color: DVec3::new(0.8, 0.5, 0.2),
            metallic: 0.3,
            roughness: 0.4,
            ..Default::default()
        },
        &neutral_material_texels(),
        Transfer::Linear,
    );
    let n = DVec3::Z;
    let v = DVec3::new(0.6, 0.0, 0.8);
    let l = DVec3::new(-0.28, 0.96, 0.0).normalize() * 0.6 + DVec3::Z * 0.8;
    let l = l.normalize();
    let incidence = refshade::light::Incidence {
        l,
        radiance: DVec3::new(2.0, 3.0, 4.0),
    };
    let out = shade_light(&surface, n, v, &incidence, DVec2::ZERO);
    let h = (v + l).normalize();
    let f = refshade::brdf::brdf_metallic_roughness::<f64>(
        surface.albedo,
        surface.metallic,
        refshade::Roughness(surface.roughness),
        n.dot(v),
        n.dot(l),
        n.dot(h),
        v.dot(h),
    );
    assert!(
        (out - f * incidence.radiance * n.dot(l))
            .abs()
            .max_element()
            < 1e-15
    );
    // From below the surface: nothing.
    let below = refshade::light::Incidence { l: -l, ..incidence };
    assert_eq!(
        shade_light(&surface, n, v, &below, DVec2::ZERO),
        DVec3::ZERO
    );
}

const HOSTILE: [f32; 9] = [
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    f32::MAX,
    -f32::MAX,
    1e30,
    -1e30,
    0.0,
    -0.0,
];

#[test]
fn hostile_inputs_give_finite_fragments() {
    let mut bad = 0;
    let mut cases = 0;
    let mut rng = refshade::inputs::SplitMix64::new(7);
    let mut pick = || HOSTILE[rng.below(HOSTILE.len())];
    for k in 0..20_000 {
        let v3 = |p: &mut dyn FnMut() -> f32| Vec3::new(p(), p(), p());
        let core = MaterialFactors::<f32> {
            base_color: v3(&mut pick),
            base_alpha: pick(),
            emissive: v3(&mut pick),
            metallic: pick(),
            roughness: pick(),
            emissive_strength: pick(),
            ..MaterialFactors::default()
        };
        // Every other material has every extension, hostile too.
        let factors = if k % 2 == 0 {
            core
        } else {
            MaterialFactors::<f32> {
                ior: pick(),
                specular: pick(),
                specular_color: v3(&mut pick),
                clearcoat: pick(),
                clearcoat_roughness: pick(),
                sheen_color: v3(&mut pick),
                sheen_roughness: pick(),
                anisotropy_strength: pick(),
                anisotropy_rotation: pick(),
                iridescence: pick(),
                iridescence_ior: pick(),
                iridescence_thickness_min: pick(),
                iridescence_thickness_max: pick(),
                transmission: pick(),
                thickness: pick(),
                attenuation_distance: pick(),
                attenuation_color: v3(&mut pick),
                ..core
            }
        };
        let texels = MaterialTexels::<f32> {
            base_color: v3(&mut pick),
            base_alpha: pick(),
            metallic: pick(),
            roughness: pick(),
            emissive: v3(&mut pick),
            occlusion: pick(),
            opacity: pick(),
            specular: pick(),
            specular_color: v3(&mut pick),
            clearcoat: pick(),
            clearcoat_roughness: pick(),
            sheen_color: v3(&mut pick),
            sheen_roughness: pick(),
            anisotropy: v3(&mut pick),
            iridescence: pick(),
            iridescence_thickness: pick(),
            transmission: pick(),
            thickness: pick(),
        };
        let light = PunctualLight::<f32> {
            position: v3(&mut pick),
            kind: LightKind::ALL[(pick().to_bits() % 3) as usize],
            direction: v3(&mut pick),
            range: pick(),
            color: v3(&mut pick),
            intensity: pick(),
            cos_outer: pick(),
            cos_inner: pick(),
        };
        let indirect = IndirectLight::<f32> {
            prefiltered: v3(&mut pick),
            irradiance: v3(&mut pick),
            dfg: Vec2::new(pick(), pick()),
            clearcoat_prefiltered: v3(&mut pick),
            clearcoat_dfg: Vec2::new(pick(), pick()),
            sheen_prefiltered: v3(&mut pick),
            sheen_albedo: pick(),
            transmitted: v3(&mut pick),
        };
        let mut surface = resolve_material(&factors, &texels, Transfer::Gamma);
        surface.tangent = v3(&mut pick);
        surface.clearcoat_normal = v3(&mut pick);
        // Unit n and v, as the functions require; everything else hostile.
        let (n, v) = (Vec3::Z, Vec3::new(0.6, 0.0, 0.8));
        let (e_v, e_l) = (pick(), pick());
        let direct = shade_lights(
            &surface,
            n,
            v,
            v3(&mut pick),
            &[light; 3],
            Transfer::Gamma,
            e_v,
            |_| e_l,
        );
        let bent = refshade::shade::anisotropic_bent_normal(&surface, n, v);
        if !bent.is_finite() {
            bad += 1;
        }
        for options in [
            ShadeOptions::default(),
            ShadeOptions {
                scattering: Scattering::Single,
                tonemap: Tonemapper::Identity,
                output: Transfer::Linear,
                transfer: Transfer::Srgb,
            },
        ] {
            let f = shade_fragment(&surface, n, v, &indirect, direct, &options);
            cases += 1;
            if !(f.color.is_finite() && f.alpha.is_finite()) {
                bad += 1;
            }
        }
    }
    assert_eq!(bad, 0, "{bad} of {cases} hostile fragments were not finite");
}
