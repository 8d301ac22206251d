//! The environment, prepared once: GGX-prefiltered equirectangular levels, SH9 irradiance,
//! the DFG LUT and the sheen albedo table.

use super::*;
use crate::env::{self, Equirect, Source};
use crate::ibl::DfgModel;
use crate::lut::{DfgLut, SheenLut};

/// How the environment is prepared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnvironmentSettings {
    /// Cube face size of level 0 (each level halves it).
    pub size: usize,
    /// Prefiltered levels, roughness 0 to 1 ([`roughness_to_lod`](crate::ibl::roughness_to_lod)).
    pub levels: usize,
    /// How the levels are prefiltered.
    pub prefilter: env::PrefilterMethod,
    /// The DFG model of the LUT.
    pub lut_model: DfgModel,
    /// LUT side (baked by quadrature).
    pub lut_size: usize,
    /// Side of the sheen albedo table (KHR_materials_sheen's E, baked by quadrature); 0
    /// leaves it out, for scenes without sheen (16² takes 150 ms on a 2-core machine, more
    /// than half again the rest of the preparation).
    pub sheen_lut_size: usize,
}

impl Default for EnvironmentSettings {
    fn default() -> Self {
        EnvironmentSettings {
            size: 128,
            levels: 6,
            prefilter: env::PrefilterMethod::Convolution,
            lut_model: DfgModel::SchlickGgx,
            lut_size: 32,
            sheen_lut_size: 16,
        }
    }
}

/// One equirectangular level of a prepared environment inside [`Environment::texels`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Level {
    /// First texel.
    pub offset: usize,
    /// Texels across.
    pub width: usize,
    /// Texels down.
    pub height: usize,
}

/// An environment ready to shade with: GGX-prefiltered equirectangular levels (level 0 the
/// environment itself, also the sky), SH9 irradiance, the DFG LUT and the sheen table.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The levels, roughness `level / (levels − 1)`.
    pub levels: Vec<Level>,
    /// Every level's linear RGB texels (A unused), level after level.
    pub texels: Vec<[f32; 4]>,
    /// Nine SH coefficients of radiance.
    pub sh9: [[f32; 3]; 9],
    /// LUT side.
    pub lut_size: usize,
    /// LUT texels (scale, bias), row 0 roughness ≈ 0.
    pub lut: Vec<[f32; 2]>,
    /// Sheen table side; 0 where it was left out.
    pub sheen_lut_size: usize,
    /// Sheen table texels E(n·v, r_s), in the LUT's layout.
    pub sheen_lut: Vec<f32>,
}

/// Settings for `scene`: the defaults, without the sheen table where no sphere has sheen.
pub fn settings_for(scene: &Scene) -> EnvironmentSettings {
    let defaults = EnvironmentSettings::default();
    EnvironmentSettings {
        sheen_lut_size: if scene.has_sheen() {
            defaults.sheen_lut_size
        } else {
            0
        },
        ..defaults
    }
}

/// Prefilters `source` into an [`Environment`].
pub fn prepare_environment(
    source: &Source,
    settings: &EnvironmentSettings,
) -> Result<Environment, RenderError> {
    if !(1..=MAX_ENV_SIZE).contains(&settings.size) || !settings.size.is_power_of_two() {
        return Err(RenderError::EnvironmentSize(settings.size));
    }
    let cube = source.to_cube(settings.size);
    let cubes = env::prefilter_owned(cube, settings.levels, settings.prefilter, &|_| {})
        .map_err(RenderError::Env)?;
    let (mut levels, mut texels) = (Vec::new(), Vec::new());
    for c in &cubes {
        let e = Equirect::from_cube(c, (4 * c.size).max(8));
        levels.push(Level {
            offset: texels.len(),
            width: e.width,
            height: e.height,
        });
        texels.extend(e.pixels.iter().map(|p| [p[0], p[1], p[2], 0.0]));
    }
    let sh = env::project_sh9(&cubes[0]);
    let lut =
        DfgLut::bake(settings.lut_model, settings.lut_size, &|_| {}).map_err(RenderError::Lut)?;
    let sheen_lut = if settings.sheen_lut_size == 0 {
        Vec::new()
    } else {
        let sheen = SheenLut::bake(settings.sheen_lut_size, &|_| {}).map_err(RenderError::Lut)?;
        sheen.texels.iter().map(|&e| e as f32).collect()
    };
    Ok(Environment {
        levels,
        texels,
        sh9: sh.map(|c| c.map(|x| x as f32)),
        lut_size: lut.size,
        lut: lut.texels.iter().map(|t| t.map(|x| x as f32)).collect(),
        sheen_lut_size: settings.sheen_lut_size,
        sheen_lut,
    })
}
