//! The directional albedo of KHR_materials_sheen's lobe, E(μ, r): what the Charlie sheen
//! lobe of colour 1 reflects of uniform light, E = ∫ D_Charlie(n·h) V_Charlie(n·v, n·l) n·l dω_l,
//! baked by quadrature into a table in the DFG LUT's layout (u = n·v, v = sheen roughness,
//! texel centres at (i + 0.5) / N, row 0 the smoothest). The extension scales the layer
//! beneath by it ([`sheen_albedo_scaling`](crate::sheen::sheen_albedo_scaling)), and the
//! sheen's image-based light is the prefiltered radiance times the sheen colour times it.
//!
//! The lobe is the extension's: `brdf::d_charlie` with `sheen::v_sheen_charlie` (Estevez and
//! Kulla's fit of Λ). With that fit the lobe reflects more than it receives at low sheen
//! roughness and grazing views (E reaches 2.43 at roughness 0.045, n·v 0.02), so the table
//! holds values above 1, and its files are float-only.

use std::f64::consts::PI;

use super::{bake_rows, LutError, LUT_MAX_SIZE};
use crate::brdf::MIN_SHADE_ROUGHNESS;
use crate::quadrature::gauss_legendre;
use crate::real::Alpha;
use crate::sheen::SheenView;

/// Points per panel of the baker's Gauss-Legendre rule.
pub const SHEEN_QUADRATURE_ORDER: usize = 16;

/// Panels in n·l: narrow towards the horizon, where Λ's fit rises as (n·l)^0.17 and the
/// smoothest sheen's half vectors lie.
const MU_BREAKS: [f64; 11] = [0.0, 1e-4, 1e-3, 5e-3, 0.02, 0.05, 0.1, 0.2, 0.35, 0.6, 1.0];

/// Panels in the azimuth from the view's, over [0, π] (the lobe is symmetric about the
/// plane of v and n).
const PHI_PANELS: usize = 4;

/// E(n·v, r) by Gauss-Legendre quadrature of `order` points per panel (1 to 64), over n·l
/// (on panels narrowing towards the horizon) and the azimuth. n·v is clamped to `[1e-4, 1]`, the sheen roughness r to
/// `[MIN_SHADE_ROUGHNESS, 1]` (as `d_charlie` floors α = r²).
pub fn sheen_albedo_quadrature(n_dot_v: f64, sheen_roughness: f64, order: usize) -> f64 {
    let mu_v = n_dot_v.clamp(1e-4, 1.0);
    let r = sheen_roughness.clamp(MIN_SHADE_ROUGHNESS, 1.0);
    let view = SheenView::new(mu_v, Alpha(r * r));
    let rule = gauss_legendre(order.clamp(1, 64));
    let phi_breaks: Vec<f64> = (0..=PHI_PANELS)
        .map(|k| PI * k as f64 / PHI_PANELS as f64)
        .collect();
    let mu_nodes = crate::quadrature::panel_nodes(&MU_BREAKS, &rule);
    let mut sum = 0.0;
    for (phi, w_phi) in crate::quadrature::panel_nodes(&phi_breaks, &rule) {
        let cos_phi = phi.cos();
        for &(mu_l, w_mu) in &mu_nodes {
            sum += w_phi * w_mu * view.lobe_cosine_weighted(mu_l, cos_phi);
        }
    }
    // Both halves of the azimuth.
    2.0 * sum
}

/// A baked sheen albedo table.
#[derive(Clone, Debug, PartialEq)]
pub struct SheenLut {
    /// Texels per side.
    pub size: usize,
    /// E per texel, row-major: index j · size + i (column i: n·v, row j: sheen roughness).
    pub texels: Vec<f64>,
    /// Per texel, the difference from the same rule one order lower: an upper bound on the
    /// error in practice (tests/sheen.rs holds the table to an independent quadrature).
    pub estimated_error: Vec<f64>,
}

impl SheenLut {
    /// Bakes the table by quadrature on every available core; `progress` is called with the
    /// rows finished so far. The size is 1 to [`LUT_MAX_SIZE`].
    pub fn bake(size: usize, progress: &(dyn Fn(usize) + Sync)) -> Result<SheenLut, LutError> {
        if size == 0 || size > LUT_MAX_SIZE {
            return Err(LutError::Size(size));
        }
        let texel = |nv: f64, r: f64| {
            let e = sheen_albedo_quadrature(nv, r, SHEEN_QUADRATURE_ORDER);
            let low = sheen_albedo_quadrature(nv, r, SHEEN_QUADRATURE_ORDER - 1);
            (e, (e - low).abs())
        };
        let (texels, estimated_error) = bake_rows(size, progress, texel).into_iter().unzip();
        Ok(SheenLut {
            size,
            texels,
            estimated_error,
        })
    }

    /// E of texel column `i` (n·v) and row `j` (sheen roughness).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.texels[j * self.size + i]
    }

    /// E at (n·v, r) as a GPU's bilinear sampler with clamp-to-edge reads the table at
    /// `dfg_lut_uv(n·v, r)`: between texel centres, constant past the outer ones; NaN reads
    /// as 0.
    pub fn sample(&self, n_dot_v: f64, sheen_roughness: f64) -> f64 {
        let n = self.size;
        // The texel below, the one above (the same at the last) and the weight between.
        let at = |x: f64| {
            // NaN reads as 0, which `clamp` would pass on.
            let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
            let t = (x * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
            let i = t.floor() as usize;
            (i, (i + 1).min(n - 1), t - i as f64)
        };
        let ((i0, i1, tx), (j0, j1, ty)) = (at(n_dot_v), at(sheen_roughness));
        let row = |j: usize| self.get(i0, j) + (self.get(i1, j) - self.get(i0, j)) * tx;
        row(j0) + (row(j1) - row(j0)) * ty
    }

    /// The CSV export: a header `i,j,n_dot_v,sheen_roughness,albedo`, then one line per
    /// texel, rows of roughness in order, values with 17 significant digits.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("i,j,n_dot_v,sheen_roughness,albedo\n");
        for j in 0..self.size {
            for i in 0..self.size {
                s.push_str(&format!(
                    "{i},{j},{:.17e},{:.17e},{:.17e}\n",
                    super::DfgLut::centre(i, self.size),
                    super::DfgLut::centre(j, self.size),
                    self.get(i, j)
                ));
            }
        }
        s
    }
}
