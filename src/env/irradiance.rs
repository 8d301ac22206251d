//! Diffuse irradiance of an environment: nine spherical-harmonic coefficients, and the
//! brute-force cosine convolution they are tested against.

use glam::DVec3;

use super::{Cube, Rgb};
use crate::ibl::{sh9_basis, sh9_irradiance};

/// The nine SH coefficients of a cube's radiance, ∫ L(ω) Y_k(ω) dω with exact texel solid
/// angles, in the order of [`sh9_irradiance`].
pub fn project_sh9(cube: &Cube) -> [[f64; 3]; 9] {
    let mut c = [[0.0f64; 3]; 9];
    for (d, w, t) in cube.texels() {
        let y = sh9_basis::<f64>(d);
        for k in 0..9 {
            for ch in 0..3 {
                c[k][ch] += t[ch] as f64 * y[k] * w;
            }
        }
    }
    c
}

/// Irradiance E(n) from nine SH coefficients ([`sh9_irradiance`] in `f64`).
pub fn sh9_irradiance_at(c: &[[f64; 3]; 9], n: DVec3) -> [f64; 3] {
    let v: Vec<DVec3> = c.iter().map(|k| DVec3::from_array(*k)).collect();
    sh9_irradiance::<f64>(n, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]).to_array()
}

/// The cosine-convolved irradiance cube, E(n) = Σ L(ω) max(0, n·ω) Ω over every texel of
/// `source` (brute force, for comparison with the SH evaluation).
pub fn irradiance_cube(source: &Cube, size: usize) -> Cube {
    let texels: Vec<(DVec3, f64, Rgb)> = source.texels().collect();
    Cube::from_fn(size, |n| {
        let mut e = [0.0f64; 3];
        for (d, w, t) in &texels {
            let c = n.dot(*d);
            if c > 0.0 {
                for k in 0..3 {
                    e[k] += t[k] as f64 * c * w;
                }
            }
        }
        e.map(|x| x as f32)
    })
}
