//! Area-weighted resampling onto a cube: each texel the mean of the radiance over its solid
//! angle, where point sampling at the texel's centre would alias a source finer than the cube
//! (a sun of a few texels gains or loses a large share of its energy to where the centres
//! happen to fall). A grid of readings finds a smooth source's mean to second order; a hard
//! edge needs readings well inside the features it bounds (the built-in sun's disc is
//! integrated apart, [`super::builtin_sky_cube`]).

use glam::DVec3;

use super::{face_direction, square_solid_angle, Cube, Rgb};

/// How a texel is averaged: read at the centres of a `base` × `base` grid of cells over it,
/// each weighted by its exact solid angle.
#[derive(Clone, Copy, Debug)]
pub(super) struct Averaging {
    pub base: usize,
}

impl Cube {
    /// A cube each of whose texels is the mean of `radiance` over its solid angle.
    pub(super) fn averaged(
        size: usize,
        averaging: Averaging,
        radiance: impl Fn(DVec3) -> Rgb + Sync,
    ) -> Cube {
        let s = size as f64;
        let cell = |face: usize, x: usize, y: usize| -> Rgb {
            let n = (s * averaging.base as f64).recip();
            let (mut sum, mut total) = ([0.0f64; 3], 0.0);
            for j in 0..averaging.base {
                for i in 0..averaging.base {
                    let x0 = 2.0 * ((x * averaging.base + i) as f64 * n) - 1.0;
                    let y0 = 2.0 * ((y * averaging.base + j) as f64 * n) - 1.0;
                    let w = square_solid_angle(x0, y0, x0 + 2.0 * n, y0 + 2.0 * n);
                    let r = radiance(face_direction(face, x0 + n, y0 + n));
                    for c in 0..3 {
                        sum[c] += r[c] as f64 * w;
                    }
                    total += w;
                }
            }
            sum.map(|v| (v / total) as f32)
        };
        Cube::from_fn_texel(size, cell)
    }
}
