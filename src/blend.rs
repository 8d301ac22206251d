//! Transparency: the fixed-function blend equations of alpha compositing, and the draw order
//! that makes them right.
//!
//! Twin: `shaders/blend.wgsl` (the equations; the draw order is the host's). Porter and Duff
//! 1984's over, in the forms that a render pipeline's blend state computes: with
//! `SrcAlpha, OneMinusSrcAlpha` for straight alpha and `One, OneMinusSrcAlpha` for
//! premultiplied colour. Alpha is clamped to `[0, 1]`, colours to `[0, RADIANCE_CAP]` (HDR
//! targets blend too); NaN becomes 0.

use crate::catalogue::declare::catalogue;
use crate::ibl::radiance;
use crate::real::Real;

catalogue! {
    module: Blend;

    /// Straight-alpha over, src · a + dst · (1 − a): the blend state
    /// `color: SrcAlpha, OneMinusSrcAlpha, Add`.
    #[entry(formula = "src a + dst (1 − a)  (SrcAlpha, OneMinusSrcAlpha)",
            source = "Porter and Duff 1984", tolerance = Tolerance::new(4.0, 1e-7))]
    #[inline]
    pub fn blend_over<T: Real>(
        #[Reflectance] src: T::Vec3,
        #[Reflectance] src_alpha: T,
        #[Reflectance] dst: T::Vec3,
    ) -> T::Vec3 {
        let a = src_alpha.saturate();
        radiance::<T>(src) * a + radiance::<T>(dst) * (T::ONE - a)
    }

    /// Premultiplied over, src + dst · (1 − a): the blend state `color: One, OneMinusSrcAlpha,
    /// Add`, with `src` already multiplied by its alpha.
    #[entry(formula = "src + dst (1 − a)  (One, OneMinusSrcAlpha)",
            source = "Porter and Duff 1984", tolerance = Tolerance::new(4.0, 1e-7))]
    #[inline]
    pub fn blend_premultiplied<T: Real>(
        #[Reflectance] src: T::Vec3,
        #[Reflectance] src_alpha: T,
        #[Reflectance] dst: T::Vec3,
    ) -> T::Vec3 {
        radiance::<T>(src) + radiance::<T>(dst) * (T::ONE - src_alpha.saturate())
    }

    /// The destination alpha after over, a + d · (1 − a): the blend state
    /// `alpha: One, OneMinusSrcAlpha, Add` (the same for straight and premultiplied colour).
    #[entry(formula = "a + d (1 − a)  (alpha: One, OneMinusSrcAlpha)",
            source = "Porter and Duff 1984", tolerance = Tolerance::new(4.0, 1e-7))]
    #[inline]
    pub fn blend_over_alpha<T: Real>(#[Reflectance] src_alpha: T, #[Reflectance] dst_alpha: T) -> T {
        let a = src_alpha.saturate();
        a + dst_alpha.saturate() * (T::ONE - a)
    }
}

/// One object to draw: its distance to the camera and whether it blends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawItem {
    /// Distance from the camera (for instance to the object's centre); NaN sorts last.
    pub distance: f64,
    /// True for an object drawn with blending (depth test on, depth write off).
    pub transparent: bool,
}

/// The order to draw `items` in, as indices: the opaque objects first, in the order given
/// (the depth buffer resolves them), then the transparent ones back to front, the farthest
/// first. The sort is stable: equal distances keep the order given.
pub fn draw_order(items: &[DrawItem]) -> Vec<usize> {
    let mut opaque: Vec<usize> = (0..items.len())
        .filter(|&i| !items[i].transparent)
        .collect();
    let mut transparent: Vec<usize> = (0..items.len()).filter(|&i| items[i].transparent).collect();
    // Farthest first; NaN distances compare as larger than everything, so they go first and
    // keep their order among themselves.
    transparent.sort_by(|&a, &b| {
        let (da, db) = (items[a].distance, items[b].distance);
        match (da.is_nan(), db.is_nan()) {
            (true, true) => core::cmp::Ordering::Equal,
            (true, false) => core::cmp::Ordering::Less,
            (false, true) => core::cmp::Ordering::Greater,
            _ => db.partial_cmp(&da).unwrap(),
        }
    });
    opaque.append(&mut transparent);
    opaque
}
