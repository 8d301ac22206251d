//! glTF's material extensions in the pipeline (`shade_light`, `shade_indirect`): the stacks
//! of a coat, a sheen, transmission, a specular strength and a film over a white base keep to
//! the furnace, in direct light (by quadrature over the light's direction) and in a uniform
//! environment (with exact reads).

use glam::{DVec2, DVec3};
use refshade::color::Transfer;
use refshade::light::Incidence;
use refshade::lut::SheenLut;
use refshade::material::{
    neutral_material_texels, resolve_material, MaterialFactors, MaterialSurface,
};
use refshade::shade::{shade_indirect, shade_light, IndirectLight, Scattering};

mod common;
use common::{dfg_quadrature, directional_albedo, Cosines};

/// A white dielectric of roughness `roughness` with `extend` applied.
fn white(roughness: f64, extend: impl FnOnce(&mut MaterialFactors<f64>)) -> MaterialSurface<f64> {
    let mut f = MaterialFactors::<f64> {
        base_color: DVec3::ONE,
        metallic: 0.0,
        roughness,
        ..MaterialFactors::default()
    };
    extend(&mut f);
    resolve_material(&f, &neutral_material_texels(), Transfer::Linear)
}

/// v at cos θ_v in the xz-plane, and l rebuilt from the integrator's cosines (φ ∈ [0, π]).
fn directions(c: &Cosines) -> (DVec3, DVec3) {
    let sv = (1.0 - c.n_dot_v * c.n_dot_v).max(0.0).sqrt();
    let v = DVec3::new(sv, 0.0, c.n_dot_v);
    let v_dot_l = 2.0 * c.v_dot_h * c.v_dot_h - 1.0;
    let lx = if sv > 0.0 {
        (v_dot_l - c.n_dot_v * c.n_dot_l) / sv
    } else {
        0.0
    };
    let ly = (1.0 - c.n_dot_l * c.n_dot_l - lx * lx).max(0.0).sqrt();
    (v, DVec3::new(lx, ly, c.n_dot_l))
}

/// What `surface` reflects towards v (at cos θ_v = `n_dot_v`) of a uniform unit light from
/// the whole upper hemisphere: ∫ shade_light dω, red channel (the stacks are grey).
fn direct_furnace(
    surface: &MaterialSurface<f64>,
    n_dot_v: f64,
    alpha: f64,
    sheen: Option<&SheenLut>,
) -> f64 {
    let e = |mu: f64| sheen.map_or(0.0, |t| t.sample(mu, surface.sheen_roughness));
    directional_albedo(n_dot_v, alpha, |c| {
        if c.n_dot_l <= 0.0 {
            return 0.0;
        }
        let (v, l) = directions(&c);
        let incidence = Incidence {
            l,
            radiance: DVec3::ONE,
        };
        let out = shade_light(
            surface,
            DVec3::Z,
            v,
            &incidence,
            DVec2::new(e(n_dot_v), e(c.n_dot_l)),
        );
        // shade_light carries n·l, which the integrator applies.
        out.x / c.n_dot_l
    })
}

const VIEWS: [f64; 5] = [0.1, 0.3, 0.6, 0.9, 1.0];

#[test]
fn a_coat_over_a_white_base_keeps_to_the_furnace_in_direct_light() {
    let mut worst: f64 = 0.0;
    for base_r in [0.5, 1.0] {
        for coat_r in [0.1, 0.3, 0.6, 1.0] {
            for nv in VIEWS {
                let base = white(base_r, |_| {});
                let coated = white(base_r, |f| {
                    f.clearcoat = 1.0;
                    f.clearcoat_roughness = coat_r;
                });
                let alone = direct_furnace(&base, nv, base_r * base_r, None);
                let stack =
                    direct_furnace(&coated, nv, (coat_r * coat_r).min(base_r * base_r), None);
                assert!(
                    alone <= 1.0,
                    "base {base_r} alone reflects {alone} at n·v {nv}"
                );
                worst = worst.max(stack);
            }
        }
    }
    println!("coat over a white base, direct light: at most {worst}");
    // The coat's Fresnel at v·h exceeds its Fresnel at n·v, by which the base is dimmed
    // (clearcoat_layer's documentation): a few parts in 10⁴ over the furnace.
    assert!(worst <= 1.0 + 1e-3, "{worst}");
}

#[test]
fn sheen_over_a_white_base_keeps_to_the_furnace_in_direct_light() {
    let table = SheenLut::bake(32, &|_| {}).unwrap();
    let mut worst: f64 = 0.0;
    // At low roughness and grazing views (E(0.02, 0.045) = 2.43) Estevez and Kulla's Λ lets
    // the lobe alone reflect more than it receives; the pipeline scales it back
    // (shade_light). Without that the stack returns 2.43 there.
    for sheen_r in [0.045, 0.1, 0.3, 0.5, 0.8, 1.0] {
        for nv in [0.02, 0.05].into_iter().chain(VIEWS) {
            let cloth = white(1.0, |f| {
                f.sheen_color = DVec3::ONE;
                f.sheen_roughness = sheen_r;
            });
            worst = worst.max(direct_furnace(&cloth, nv, 1.0, Some(&table)));
        }
    }
    println!("sheen over a white base, direct light: at most {worst}");
    assert!(worst <= 1.0 + 1e-3, "{worst}");
}

/// A uniform environment of radiance 1 read exactly: every prefiltered read 1, the
/// irradiance π, the DFG terms by quadrature at (n·v, r) and (n_c·v, r_c), the sheen table's
/// E(n·v), and the same light arriving through the surface.
fn uniform_environment(
    surface: &MaterialSurface<f64>,
    n_dot_v: f64,
    sheen: &SheenLut,
) -> IndirectLight<f64> {
    let r = surface.roughness.clamp(0.045, 1.0);
    let r_c = surface.clearcoat_roughness.clamp(0.045, 1.0);
    let (a, b) = dfg_quadrature(n_dot_v, r, false);
    let (ca, cb) = dfg_quadrature(n_dot_v, r_c, false);
    IndirectLight {
        prefiltered: DVec3::ONE,
        irradiance: DVec3::splat(std::f64::consts::PI),
        dfg: DVec2::new(a, b),
        clearcoat_prefiltered: DVec3::ONE,
        clearcoat_dfg: DVec2::new(ca, cb),
        sheen_prefiltered: DVec3::ONE,
        sheen_albedo: sheen.sample(n_dot_v, surface.sheen_roughness),
        transmitted: DVec3::ONE,
    }
}

#[test]
fn every_stack_over_a_white_base_keeps_to_a_uniform_environment() {
    let table = SheenLut::bake(32, &|_| {}).unwrap();
    type Stack = (&'static str, fn(&mut MaterialFactors<f64>));
    let stacks: [Stack; 7] = [
        ("coat", |f| {
            f.clearcoat = 1.0;
            f.clearcoat_roughness = 0.3;
        }),
        ("sheen", |f| {
            f.sheen_color = DVec3::ONE;
            f.sheen_roughness = 0.6;
        }),
        // Where E(n·v) passes 1 at grazing views.
        ("sheen 0.045", |f| {
            f.sheen_color = DVec3::ONE;
            f.sheen_roughness = 0.045;
        }),
        ("transmission", |f| f.transmission = 1.0),
        ("specular 0.3", |f| f.specular = 0.3),
        ("iridescence", |f| f.iridescence = 1.0),
        ("all", |f| {
            f.clearcoat = 0.7;
            f.sheen_color = DVec3::splat(0.8);
            f.sheen_roughness = 0.8;
            f.transmission = 0.5;
            f.specular = 0.6;
            f.iridescence = 0.5;
            f.ior = 1.8;
        }),
    ];
    for (name, extend) in stacks {
        let mut worst: f64 = 0.0;
        let mut least: f64 = 2.0;
        // Multiple scattering: single scattering's roughness-aware Fresnel lets the base
        // alone pass the furnace at grazing views, so it is no test of the layers.
        for r in [0.1, 0.5, 1.0] {
            for nv in [0.02].into_iter().chain(VIEWS) {
                let surface = white(r, extend);
                let v = DVec3::new((1.0 - nv * nv).sqrt(), 0.0, nv);
                let light = uniform_environment(&surface, nv, &table);
                let out = shade_indirect(&surface, DVec3::Z, v, &light, Scattering::Multiple);
                worst = worst.max(out.max_element());
                least = least.min(out.min_element());
                assert!(
                    out.max_element() <= 1.0 + 1e-9,
                    "{name}: {out} at r {r}, n·v {nv}"
                );
            }
        }
        println!("{name}: a uniform environment returns {least} to {worst}");
        // A white dielectric returns what the environment sends, whatever it carries.
        assert!(
            (least - 1.0).abs() <= 1e-9 && (worst - 1.0).abs() <= 1e-9,
            "{name}"
        );
    }
}
