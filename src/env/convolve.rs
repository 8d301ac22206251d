//! The prefilter's GGX convolution, summed directly over the source texels: near the lobe's
//! peak over fine texels, in its tail over the coarse mips, so that every source texel's
//! energy is counted once and with its exact solid angle.
//!
//! Level l's texel at direction n is
//! Σ_cells K(n·l_c) ΔΩ_c L_c / Σ_cells K(n·l_c) ΔΩ_c, with K(μ) = D_GGX(√((1 + μ)/2)) μ / 4
//! for μ > 0 (the split-sum kernel with n = v = r: GGX half vectors weighted by n·l), the
//! cells a cover of the upper hemisphere by source mip texels, each the solid-angle-weighted
//! mean of the texels it covers. A cell is refined into its four children while its angular
//! radius exceeds [`REFINE`] times the larger of its distance from n and the lobe's width, so
//! the kernel is nearly linear over every cell it is read at. The kernel depends only on n·l,
//! so in the continuum it keeps the environment's mean exactly; what is left is the
//! quadrature of the kernel over the output texels, which a texel narrower than the lobe keeps
//! far below 0.1% (tests/env.rs measures suns at faces, edges and corners). The row
//! normalisation makes a uniform environment come back to rounding.

use glam::DVec3;

use super::resample::sub_texels;
use super::{face_direction, weighted_mean, Cube, Rgb};
use crate::real::Alpha;

/// A cell is read at its centre once its angular radius is at most this fraction of the
/// larger of its angular distance from the output direction and the lobe's width.
const REFINE: f64 = 0.5;

/// An output texel is read at points no farther apart than this fraction of the lobe's
/// width.
const OUTPUT_REFINE: f64 = 0.25;

/// Points along a face at which a level is read, at the least: a coarse level's mean is the
/// quadrature of its few texels (0.2% off at 4 points, within 0.03% at 16, for a sun).
const MIN_OUTPUT_SIDE: usize = 16;

/// The texels of the coarsest mip the traversal starts from: 4 × 4 per face (or the
/// source itself, if smaller).
const TOP_SIZE: usize = 4;

/// One face's texels of one mip: the unit direction through the texel's centre in face
/// coordinates, (sc, tc, 1) / |(sc, tc, 1)|, and its solid angle. The six faces share it.
type FaceTable = Vec<[f32; 4]>;

/// The pyramid as `shaders/prefilter.wgsl` binds it.
#[cfg(feature = "gpu")]
pub(crate) struct Flat {
    /// Every mip's texels face by face, row by row (radiance, 0).
    pub texels: Vec<[f32; 4]>,
    /// Every mip's face table.
    pub tables: Vec<[f32; 4]>,
    /// Per mip: its first texel, its first table entry, its size, 0.
    pub mips: Vec<[u32; 4]>,
}

/// The source mips of the convolution: level 0 borrowed, each coarser one the solid-angle
/// mean of four texels of the one before ([`Cube::downsample`]).
pub(crate) struct Pyramid<'a> {
    base: &'a Cube,
    coarser: Vec<Cube>,
    tables: Vec<FaceTable>,
}

impl<'a> Pyramid<'a> {
    /// The mips of `base`, whose size is a power of two, down to one texel a face.
    pub(crate) fn new(base: &'a Cube) -> Pyramid<'a> {
        debug_assert!(base.size.is_power_of_two());
        let mut coarser: Vec<Cube> = Vec::new();
        while coarser.last().unwrap_or(base).size > 1 {
            let next = coarser.last().unwrap_or(base).downsample();
            coarser.push(next);
        }
        let tables: Vec<FaceTable> = (0..=coarser.len())
            .map(|m| face_table(base.size >> m))
            .collect();
        Pyramid {
            base,
            coarser,
            tables,
        }
    }

    /// The cube of mip `m` (0 is the source).
    pub(super) fn mip(&self, m: usize) -> &Cube {
        if m == 0 {
            self.base
        } else {
            &self.coarser[m - 1]
        }
    }

    /// The number of mips, the source included.
    pub(super) fn len(&self) -> usize {
        self.coarser.len() + 1
    }

    /// Texel (x, y) of `face` of a level of `size` for a lobe of `alpha`: the solid-angle
    /// mean of the convolution over the texel, read at its [`output_points`].
    pub(super) fn texel(
        &self,
        size: usize,
        face: usize,
        x: usize,
        y: usize,
        alpha: Alpha<f64>,
    ) -> Rgb {
        weighted_mean(
            output_points(size, face, x, y, alpha).map(|(n, w)| (w, self.convolve(n, alpha, w))),
        )
    }

    /// The mip the traversal starts from: the one of [`TOP_SIZE`] texels a side, or the
    /// source itself if it is smaller.
    pub(crate) fn top(&self) -> usize {
        self.len().saturating_sub(1).min(
            self.base
                .size
                .trailing_zeros()
                .saturating_sub(TOP_SIZE.trailing_zeros()) as usize,
        )
    }

    /// The mips and their face tables as a GPU reads them (`shaders/prefilter.wgsl`).
    #[cfg(feature = "gpu")]
    pub(crate) fn flatten(&self) -> Flat {
        let (mut texels, mut tables, mut mips) = (Vec::new(), Vec::new(), Vec::new());
        for m in 0..self.len() {
            let cube = self.mip(m);
            mips.push([
                texels.len() as u32,
                tables.len() as u32,
                cube.size as u32,
                0,
            ]);
            for face in &cube.faces {
                texels.extend(face.iter().map(|t| [t[0], t[1], t[2], 0.0]));
            }
            tables.extend_from_slice(&self.tables[m]);
        }
        Flat {
            texels,
            tables,
            mips,
        }
    }

    /// The convolution at `n` (unit) for a lobe of `alpha`, averaged over an output region
    /// of `out_solid_angle` around `n`.
    pub(super) fn convolve(&self, n: DVec3, alpha: Alpha<f64>, out_solid_angle: f64) -> Rgb {
        let (mut sum, mut weight) = ([0.0f64; 3], 0.0f64);
        self.visit(n, alpha, out_solid_angle, |m, face, k, w| {
            let t = self.mip(m).faces[face][k];
            for c in 0..3 {
                sum[c] += w * t[c] as f64;
            }
            weight += w;
        });
        sum.map(|s| (s / weight.max(f64::MIN_POSITIVE)) as f32)
    }

    /// The cells the convolution at `n` reads (what the benchmark counts against the
    /// arithmetic floor).
    pub(super) fn cells(&self, n: DVec3, alpha: Alpha<f64>, out_solid_angle: f64) -> usize {
        let mut cells = 0;
        self.visit(n, alpha, out_solid_angle, |_, _, _, _| cells += 1);
        cells
    }

    /// Calls `read(mip, face, texel, weight)` for every cell the convolution at `n` reads,
    /// with the cell's kernel weight K ΔΩ.
    fn visit(
        &self,
        n: DVec3,
        alpha: Alpha<f64>,
        out_solid_angle: f64,
        mut read: impl FnMut(usize, usize, usize, f64),
    ) {
        let a2 = alpha.0 * alpha.0;
        // The lobe's width in l: its half maximum lies at about 1.3 α from its peak.
        let width = 2.0 * alpha.0;
        let top = self.top();
        // Cells still to visit: (mip, face, x, y). At most three siblings wait per level.
        let mut stack: Vec<(u8, u8, u16, u16)> = Vec::with_capacity(64);
        let top_size = self.base.size >> top;
        for face in 0..6u8 {
            for y in 0..top_size as u16 {
                for x in 0..top_size as u16 {
                    stack.push((top as u8, face, x, y));
                }
            }
        }
        // The mean of the kernel over a cell of `solid_angle` and the output texel, at μ.
        let kernel = |mu: f64, spread: f64, solid_angle: f64| -> f64 {
            // D_GGX(n·h) μ / 4 without its constant factors (they cancel in the ratio):
            // (n·h)² = (1 + μ)/2, and D's denominator (1 − (n·h)²) + (n·h)² α².
            let d = 0.5 * (1.0 - mu) + 0.5 * (1.0 + mu) * a2;
            let d2 = d * d;
            let k_mean = if mu >= spread {
                if mu <= 0.0 {
                    return 0.0;
                }
                // The mean of K over the cell and the output texel to second order:
                // K + ((ΔΩ_cell + ΔΩ_out) / 24) ∇²K, with the sphere's Laplacian of a function
                // of μ, (1 − μ²) K'' − 2μ K', K = μ / d², d' = β.
                let beta = 0.5 * (a2 - 1.0);
                let k1 = 1.0 / d2 - 2.0 * mu * beta / (d2 * d);
                let k2 = -4.0 * beta / (d2 * d) + 6.0 * mu * beta * beta / (d2 * d2);
                let lap = (1.0 - mu * mu) * k2 - 2.0 * mu * k1;
                mu / d2 + (solid_angle + out_solid_angle) / 24.0 * lap
            } else {
                // Across the horizon: the mean of max(μ, 0) for μ spread uniformly over
                // [μ − Δ, μ + Δ], times the smooth 1/d².
                (mu + spread).powi(2) / (4.0 * spread) / d2
            };
            k_mean.max(0.0)
        };
        while let Some((m, face, x, y)) = stack.pop() {
            let size = self.base.size >> m;
            let k = y as usize * size + x as usize;
            let [a, b, c, solid_angle] = self.tables[m as usize][k];
            let l = on_face(face, a as f64, b as f64, c as f64);
            let mu = n.dot(l);
            // The cell's angular radius is at most its half-diagonal on the face plane.
            let radius = core::f64::consts::SQRT_2 * c as f64 / size as f64;
            let solid_angle = solid_angle as f64;
            // μ's half-range over the cell and the output texel together, as a uniform
            // spread of the same variance: (1 − μ²)(ΔΩ_cell + ΔΩ_out)/12 = Δ²/3.
            let spread =
                || ((1.0 - mu * mu).max(0.0) * (solid_angle + out_solid_angle) / 4.0).sqrt();
            // Below the horizon by more than the cell's radius and the spread: no weight. (The
            // spread is computed only where the radius alone does not decide.)
            if mu < -radius && mu < -spread() {
                continue;
            }
            // Split while radius > REFINE · max(chord, width), compared squared: chord² =
            // 2 − 2μ.
            let chord2 = (2.0 - 2.0 * mu).max(0.0);
            if m > 0 && radius * radius > REFINE * REFINE * chord2.max(width * width) {
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    stack.push((m - 1, face, 2 * x + dx, 2 * y + dy));
                }
                continue;
            }
            let spread = spread();
            read(
                m as usize,
                face as usize,
                k,
                kernel(mu, spread, solid_angle) * solid_angle,
            );
        }
    }
}

/// The points texel (x, y) of `face` of a level of `size` for a lobe of `alpha` is read at,
/// with their solid angles: a q × q grid where the texel is wide against the lobe
/// (q = ⌈radius / (OUTPUT_REFINE · width)⌉), with at least [`MIN_OUTPUT_SIDE`] points along
/// a face, since the mean of a coarse level is the quadrature of its texels.
pub(crate) fn output_points(
    size: usize,
    face: usize,
    x: usize,
    y: usize,
    alpha: Alpha<f64>,
) -> impl Iterator<Item = (DVec3, f64)> {
    let radius = core::f64::consts::SQRT_2 / size as f64;
    let q = (radius / (OUTPUT_REFINE * 2.0 * alpha.0))
        .ceil()
        .max(MIN_OUTPUT_SIDE.div_ceil(size) as f64)
        .clamp(1.0, 16.0) as usize;
    sub_texels(size, face, x, y, q)
}

/// The direction on `face` of the face-coordinate direction (a, b, c) = (sc, tc, 1)/r
/// ([`face_direction`]'s table, without its square root).
#[inline]
fn on_face(face: u8, a: f64, b: f64, c: f64) -> DVec3 {
    match face {
        0 => DVec3::new(c, -b, -a),
        1 => DVec3::new(-c, -b, a),
        2 => DVec3::new(a, c, b),
        3 => DVec3::new(a, -c, -b),
        4 => DVec3::new(a, -b, c),
        _ => DVec3::new(-a, -b, -c),
    }
}

fn face_table(size: usize) -> FaceTable {
    (0..size * size)
        .map(|k| {
            let (x, y) = (k % size, k / size);
            let s = size as f64;
            let (sc, tc) = (
                2.0 * (x as f64 + 0.5) / s - 1.0,
                2.0 * (y as f64 + 0.5) / s - 1.0,
            );
            let r = (sc * sc + tc * tc + 1.0).sqrt();
            let w = Cube::texel_solid_angle(size, x, y);
            debug_assert!(
                (on_face(4, sc / r, tc / r, 1.0 / r) - face_direction(4, sc, tc)).length() < 1e-12
            );
            [(sc / r) as f32, (tc / r) as f32, (1.0 / r) as f32, w as f32]
        })
        .collect()
}
