//! The clear coat's physics, by quadrature over the hemisphere, over a white Lambert base
//! (the brightest there is) under coats of every roughness, from every view: layered by the
//! coat's albedo from the DFG table the stack never reflects more than it receives, layered
//! by glTF's F_c(n·v) it exceeds that by at most 4e-4; an absent coat leaves the base as it
//! was, bit for bit, and the coat's lobe is reciprocal.

mod common;

use common::{directional_albedo, Cosines};
use glam::DVec3;
use refshade::clearcoat::*;
use refshade::Roughness;

fn coat(c: Cosines, roughness: f64, visibility: CoatVisibility) -> f64 {
    specular_clearcoat::<f64>(
        c.n_dot_v,
        c.n_dot_l,
        c.n_dot_h,
        c.v_dot_h,
        Roughness(roughness),
        visibility,
    )
}

/// The stack's directional albedo over a white Lambert base:
/// ∫ clearcoat_layer(1/π, coat, c, E) n·l dω, E given the view's cosine.
fn stack_albedo(
    n_dot_v: f64,
    roughness: f64,
    strength: f64,
    visibility: CoatVisibility,
    e: f64,
) -> f64 {
    let lambert = std::f64::consts::FRAC_1_PI;
    let alpha = roughness.max(0.045).powi(2);
    directional_albedo(n_dot_v, alpha, |c| {
        clearcoat_layer::<f64>(
            DVec3::splat(lambert),
            coat(c, roughness, visibility),
            strength,
            e,
        )
        .x
    })
}

const ROUGHNESSES: [f64; 5] = [0.045, 0.2, 0.5, 0.8, 1.0];
const VIEWS: [f64; 5] = [1.0, 0.7, 0.3, 0.1, 0.02];

#[test]
fn gltf_fresnel_layering_exceeds_the_furnace_by_at_most_4e_4() {
    // E = F_c(n·v): the coat's lobe takes F at v·h, which exceeds F at n·v, so the stack
    // gives back a little more than it receives.
    let mut worst = (0.0f64, 0.0, 0.0, CoatVisibility::Kelemen);
    for visibility in [CoatVisibility::HeightCorrelated, CoatVisibility::Kelemen] {
        for roughness in ROUGHNESSES {
            for n_dot_v in VIEWS {
                let fc =
                    refshade::brdf::fresnel_schlick::<f64>(DVec3::splat(CLEARCOAT_F0), n_dot_v).x;
                let e = stack_albedo(n_dot_v, roughness, 1.0, visibility, fc);
                if e > worst.0 {
                    worst = (e, n_dot_v, roughness, visibility);
                }
            }
        }
    }
    println!(
        "F_c layering's largest albedo: {:.6} at n·v {}, coat roughness {}, {:?}",
        worst.0, worst.1, worst.2, worst.3
    );
    assert!(worst.0 > 1.0 && worst.0 <= 1.0 + 4e-4, "{worst:?}");
}

#[test]
fn albedo_scaled_layering_never_exceeds_the_furnace() {
    // E = the coat lobe's albedo from the DFG term: 0.04 scale + bias, height-correlated. The
    // stack then reflects 1 to the term's accuracy: at 65,536 samples within 2.5e-5 of the
    // quadrature at n·v = 0.02; the default 1,024 samples leave 5.3e-4 there (coat roughness
    // 0.045), more than F_c's excess.
    use refshade::ibl::{dfg, DfgModel};
    let mut worst = 0.0f64;
    for roughness in ROUGHNESSES {
        for n_dot_v in VIEWS {
            for strength in [0.5, 1.0] {
                let t = dfg::<f64>(
                    n_dot_v,
                    Roughness(roughness.max(0.045)),
                    DfgModel::HeightCorrelated,
                    65_536,
                );
                let e_c = CLEARCOAT_F0 * t.x + t.y;
                let e = stack_albedo(
                    n_dot_v,
                    roughness,
                    strength,
                    CoatVisibility::HeightCorrelated,
                    e_c,
                );
                worst = worst.max(e);
            }
        }
    }
    println!("albedo-scaled layering's largest albedo: {worst:.7}");
    assert!(worst <= 1.0 + 5e-5, "{worst}");
}

#[test]
fn an_absent_coat_leaves_the_base_bit_for_bit() {
    for base in [
        DVec3::new(0.3, 0.5, 0.9),
        DVec3::splat(1e-30),
        DVec3::splat(7.0),
    ] {
        for coat in [0.0, 0.5, 40.0] {
            for ncv in [0.0, 0.5, 1.0] {
                assert_eq!(clearcoat_layer::<f64>(base, coat, 0.0, ncv), base);
                let b32 = base.as_vec3();
                assert_eq!(
                    clearcoat_layer::<f32>(b32, coat as f32, 0.0, ncv as f32),
                    b32
                );
            }
        }
    }
}

#[test]
fn the_coat_lobe_is_reciprocal() {
    for (nv, nl, nh, vh) in [
        (0.9, 0.4, 0.8, 0.7),
        (0.2, 0.95, 0.6, 0.5),
        (0.5, 0.5, 1.0, 0.5),
    ] {
        for visibility in [CoatVisibility::HeightCorrelated, CoatVisibility::Kelemen] {
            let a = specular_clearcoat::<f64>(nv, nl, nh, vh, Roughness(0.3), visibility);
            let b = specular_clearcoat::<f64>(nl, nv, nh, vh, Roughness(0.3), visibility);
            assert!((a - b).abs() <= 1e-15 * a.abs(), "{a} {b}");
        }
    }
}
