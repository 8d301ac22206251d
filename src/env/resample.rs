//! Area-weighted resampling onto a cube: each texel the mean of the radiance over its solid
//! angle, where point sampling at the texel's centre would alias a source finer than the cube
//! (a sun of a few texels gains or loses a large share of its energy to where the centres
//! happen to fall). A grid of readings finds a smooth source's mean to second order; a hard
//! edge needs readings well inside the features it bounds (the built-in sun's disc is
//! integrated apart, [`super::builtin_sky_cube`]).

use glam::DVec3;

use super::{face_direction, square_solid_angle, weighted_mean, Cube, Rgb};

/// The centre directions and exact solid angles of a `q` × `q` grid of squares over texel
/// (x, y) of `face` of a cube of `size`, row by row.
pub(super) fn sub_texels(
    size: usize,
    face: usize,
    x: usize,
    y: usize,
    q: usize,
) -> impl Iterator<Item = (DVec3, f64)> {
    let side = 2.0 / (size * q) as f64;
    (0..q * q).map(move |k| {
        let x0 = (x * q + k % q) as f64 * side - 1.0;
        let y0 = (y * q + k / q) as f64 * side - 1.0;
        (
            face_direction(face, x0 + 0.5 * side, y0 + 0.5 * side),
            square_solid_angle(x0, y0, x0 + side, y0 + side),
        )
    })
}

impl Cube {
    /// A cube each of whose texels is the mean of `radiance` over its solid angle, read at
    /// the centres of a `readings` × `readings` grid of squares over it ([`sub_texels`]),
    /// each weighted by its exact solid angle.
    pub(super) fn averaged(
        size: usize,
        readings: usize,
        radiance: impl Fn(DVec3) -> Rgb + Sync,
    ) -> Cube {
        Cube::from_fn_texel(size, |face, x, y| {
            weighted_mean(sub_texels(size, face, x, y, readings).map(|(d, w)| (w, radiance(d))))
        })
    }
}
