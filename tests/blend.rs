//! The blend equations against the fixed-function blend equation of a render pipeline, and
//! the draw order of transparent objects.

use approx::assert_abs_diff_eq;
use glam::DVec3;
use proptest::prelude::*;
use refshade::blend::{blend_over, blend_over_alpha, blend_premultiplied, draw_order, DrawItem};

/// The fixed-function blend equation with the Add operation: src · Fs + dst · Fd per channel.
fn fixed_function(src: f64, src_factor: f64, dst: f64, dst_factor: f64) -> f64 {
    src * src_factor + dst * dst_factor
}

mod common;
use common::strategies::{rgb, unit};

proptest! {
    #[test]
    fn over_is_src_alpha_one_minus_src_alpha(src in rgb(), a in unit(), dst in rgb()) {
        let out = blend_over::<f64>(src, a, dst);
        for c in 0..3 {
            let want = fixed_function(src[c], a, dst[c], 1.0 - a);
            prop_assert!((out[c] - want).abs() <= 1e-15, "{c}: {} vs {want}", out[c]);
        }
    }

    #[test]
    fn premultiplied_over_is_one_one_minus_src_alpha(src in rgb(), a in unit(), dst in rgb()) {
        let premultiplied = src * a;
        let out = blend_premultiplied::<f64>(premultiplied, a, dst);
        for c in 0..3 {
            let want = fixed_function(premultiplied[c], 1.0, dst[c], 1.0 - a);
            assert_abs_diff_eq!(out[c], want, epsilon = 1e-15);
        }
        // Premultiplied colour composites to the same result as straight alpha.
        let straight = blend_over::<f64>(src, a, dst);
        prop_assert!((out - straight).abs().max_element() <= 1e-15);
    }

    #[test]
    fn over_alpha_is_one_one_minus_src_alpha(a in unit(), d in unit()) {
        let want = fixed_function(a, 1.0, d, 1.0 - a);
        assert_abs_diff_eq!(blend_over_alpha(a, d), want, epsilon = 1e-15);
    }

    #[test]
    fn premultiplied_over_is_associative(
        x in rgb(), ax in unit(), y in rgb(), ay in unit(), z in rgb(), az in unit()
    ) {
        // (X over Y) over Z = X over (Y over Z) in premultiplied form [Porter and Duff 1984].
        let (px, py, pz) = (x * ax, y * ay, z * az);
        let xy = blend_premultiplied::<f64>(px, ax, py);
        let axy = blend_over_alpha(ax, ay);
        let left = blend_premultiplied::<f64>(xy, axy, pz);
        let yz = blend_premultiplied::<f64>(py, ay, pz);
        let right = blend_premultiplied::<f64>(px, ax, yz);
        prop_assert!((left - right).abs().max_element() <= 1e-14);
    }
}

#[test]
fn over_at_the_ends_of_alpha() {
    let (src, dst) = (DVec3::new(0.2, 0.4, 0.6), DVec3::new(0.9, 0.1, 0.5));
    assert_eq!(blend_over::<f64>(src, 1.0, dst), src);
    assert_eq!(blend_over::<f64>(src, 0.0, dst), dst);
    // Alpha outside [0, 1] and NaN are clamped as a UNORM target would store them.
    assert_eq!(blend_over::<f64>(src, 2.0, dst), src);
    assert_eq!(blend_over::<f64>(src, f64::NAN, dst), dst);
}

fn item(distance: f64, transparent: bool) -> DrawItem {
    DrawItem {
        distance,
        transparent,
    }
}

#[test]
fn opaque_first_in_order_then_transparent_back_to_front() {
    let items = [
        item(5.0, true),
        item(1.0, false),
        item(9.0, true),
        item(0.5, false),
        item(7.0, true),
    ];
    assert_eq!(draw_order(&items), vec![1, 3, 2, 4, 0]);
}

#[test]
fn equal_distances_keep_their_order() {
    let items = [
        item(3.0, true),
        item(3.0, true),
        item(4.0, true),
        item(3.0, true),
    ];
    assert_eq!(draw_order(&items), vec![2, 0, 1, 3]);
}

#[test]
fn nan_distances_draw_first_among_the_transparent() {
    let items = [item(1.0, true), item(f64::NAN, true), item(2.0, true)];
    assert_eq!(draw_order(&items), vec![1, 2, 0]);
}

#[test]
fn back_to_front_compositing_matches_the_blend_equation_applied_in_turn() {
    // Three layers over a background, drawn in draw_order: the result is the fixed-function
    // equation applied farthest first.
    let layers = [
        (2.0, DVec3::new(1.0, 0.0, 0.0), 0.5),
        (6.0, DVec3::new(0.0, 1.0, 0.0), 0.25),
        (4.0, DVec3::new(0.0, 0.0, 1.0), 0.75),
    ];
    let items: Vec<DrawItem> = layers.iter().map(|l| item(l.0, true)).collect();
    let mut color = DVec3::splat(0.1);
    for i in draw_order(&items) {
        color = blend_over::<f64>(layers[i].1, layers[i].2, color);
    }
    // Farthest (green, 6) first, then blue (4), then red (2).
    let mut want = [0.1f64; 3];
    for (_, c, a) in [layers[1], layers[2], layers[0]] {
        for k in 0..3 {
            want[k] = fixed_function(c[k], a, want[k], 1.0 - a);
        }
    }
    assert!((color - DVec3::from_array(want)).abs().max_element() < 1e-15);
}
