//! Pointwise physics of a BRDF: reciprocity f(v, l) = f(l, v) (Helmholtz), and values that
//! are finite everywhere and non-negative above the horizon.

use std::f64::consts::PI;
use std::fmt;

use glam::DVec3;

use super::{Check, Geometry};
use crate::inputs::SplitMix64;

/// The default bound on the relative asymmetry of an `f64` BRDF: a reciprocal formula
/// evaluated with its arguments swapped differs by rounding only.
pub const DEFAULT_RECIPROCITY_TOLERANCE: f64 = 1e-9;

/// The default bound on a GPU BRDF's relative asymmetry: f32 evaluation of the swapped call
/// may round differently (about 80 ulp).
pub const GPU_RECIPROCITY_TOLERANCE: f64 = 1e-5;

/// The default number of configurations of each check.
pub const DEFAULT_CONFIGURATIONS: usize = 4096;

/// A cosine for configuration `i`: mostly uniform, with a share at and near the horizon and
/// at normal incidence, where formulas divide by cosines.
fn cosine(rng: &mut SplitMix64, i: usize) -> f64 {
    match i % 8 {
        0 => 0.0,
        1 => 1e-4 * rng.next_f64(),
        2 => 1.0,
        _ => rng.next_f64(),
    }
}

fn direction(cos_theta: f64, phi: f64) -> DVec3 {
    let s = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), cos_theta)
}

/// `count` pairs (v, l) above the horizon (n·v, n·l ∈ [`min_cosine`, 1], the ends and values
/// near the lower one included), from `seed`; pairs whose half vector is undefined (v = −l)
/// are left out.
pub fn pairs(count: usize, seed: u64, min_cosine: f64) -> Vec<(DVec3, DVec3)> {
    let lo = min_cosine.clamp(0.0, 1.0);
    let cosine = |rng: &mut SplitMix64, i: usize| lo + (1.0 - lo) * cosine(rng, i);
    let mut rng = SplitMix64::new(seed);
    let mut out = Vec::with_capacity(count);
    let mut i = 0;
    while out.len() < count {
        let v = direction(cosine(&mut rng, i), 0.0);
        // l cycles through the special cosines eight times slower than v: every pair of them.
        let l = direction(cosine(&mut rng, i / 8), 2.0 * PI * rng.next_f64());
        i += 1;
        if (v + l).length() > 1e-6 {
            out.push((v, l));
        }
    }
    out
}

/// A configuration of the values check: a pair and whether one of it is below the horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Configuration {
    /// The view direction.
    pub v: DVec3,
    /// The light direction.
    pub l: DVec3,
    /// True when v or l is below the horizon: the value must be finite, of any sign.
    pub back_facing: bool,
}

/// The configurations of the values check: [`pairs`] above the horizon, the named special
/// ones (both grazing, the mirror pair h = n, v = l), and as many again with v or l below
/// the horizon.
pub fn configurations(count: usize, seed: u64) -> Vec<Configuration> {
    let up = |(v, l)| Configuration {
        v,
        l,
        back_facing: false,
    };
    let mut out: Vec<Configuration> = vec![
        up((DVec3::X, DVec3::X)),
        up((DVec3::X, -DVec3::X + DVec3::Z * 1e-9)),
        up((DVec3::X, DVec3::Y)),
        up((DVec3::Z, DVec3::Z)),
        up((direction(0.5, 0.0), direction(0.5, PI))),
    ];
    out.extend(pairs(count / 2, seed, 0.0).into_iter().map(up));
    out.extend(
        pairs(count - count / 2, seed ^ 0x5eed, 0.0)
            .into_iter()
            .enumerate()
            .map(|(i, (v, l))| {
                let flip = |d: DVec3| DVec3::new(d.x, d.y, -d.z);
                let (v, l) = if i % 2 == 0 {
                    (v, flip(l))
                } else {
                    (flip(v), l)
                };
                Configuration {
                    v,
                    l,
                    back_facing: true,
                }
            }),
    );
    out.retain(|c| (c.v + c.l).length() > 1e-6);
    out
}

/// The configurations [`values`] evaluates.
pub fn default_configurations() -> Vec<Configuration> {
    configurations(DEFAULT_CONFIGURATIONS, 0xf1_91_7e)
}

/// Values this far below the largest of a check are compared absolutely, at this share of
/// it: their relative asymmetry is rounding amplified by cancellation (Schlick's (1 − v·h)⁵
/// with f0 = 0 at v·h → 1), not a defect.
const ASYMMETRY_FLOOR: f64 = 1e-6;

fn relative_asymmetry(a: DVec3, b: DVec3, floor: f64) -> f64 {
    let scale = a.abs().max_element().max(b.abs().max_element()).max(floor);
    if scale == 0.0 {
        0.0
    } else {
        (a - b).abs().max_element() / scale
    }
}

/// The reciprocity check's finding.
#[derive(Clone, Debug, PartialEq)]
pub struct ReciprocityReport {
    /// Pairs compared.
    pub count: usize,
    /// The largest |f(v, l) − f(l, v)| over the larger of the two, per channel, or over 1e-6
    /// of the largest value of the check where both are smaller than that (non-finite values
    /// count as infinitely asymmetric).
    pub max_asymmetry: f64,
    /// The pair where it is reached, and the two values.
    pub worst: Option<(Geometry, DVec3, DVec3)>,
    /// The bound on the relative asymmetry.
    pub tolerance: f64,
}

impl ReciprocityReport {
    /// The report of values measured elsewhere: `forward[i]` = f(v, l) and `backward[i]` =
    /// f(l, v) of `pairs[i]`.
    pub fn from_values(
        pairs: &[(DVec3, DVec3)],
        forward: &[DVec3],
        backward: &[DVec3],
        tolerance: f64,
    ) -> ReciprocityReport {
        let mut report = ReciprocityReport {
            count: pairs.len(),
            max_asymmetry: 0.0,
            worst: None,
            tolerance,
        };
        let largest = forward
            .iter()
            .chain(backward)
            .filter(|f| f.is_finite())
            .map(|f| f.abs().max_element())
            .fold(0.0, f64::max);
        for ((&(v, l), &a), &b) in pairs.iter().zip(forward).zip(backward) {
            let asymmetry = if a.is_finite() && b.is_finite() {
                relative_asymmetry(a, b, largest * ASYMMETRY_FLOOR)
            } else {
                f64::INFINITY
            };
            if asymmetry > report.max_asymmetry
                || (report.worst.is_none() && asymmetry.is_infinite())
            {
                report.max_asymmetry = asymmetry;
                report.worst = Some((Geometry::local(v, l), a, b));
            }
        }
        report
    }
}

/// The reciprocity check's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Reciprocity {
    /// The bound on the relative asymmetry.
    pub tolerance: f64,
    /// Pairs have n·v and n·l at least this (0: grazing ones included). A BRDF that clamps
    /// one cosine away from 0 and not the other is not reciprocal below its clamp.
    pub min_cosine: f64,
    /// Pairs compared, at most 2²⁴ (more are clamped).
    pub count: usize,
    /// The seed of the pairs.
    pub seed: u64,
}

impl Default for Reciprocity {
    fn default() -> Reciprocity {
        Reciprocity {
            tolerance: DEFAULT_RECIPROCITY_TOLERANCE,
            min_cosine: 0.0,
            count: DEFAULT_CONFIGURATIONS,
            seed: 0x2e_c1_9c,
        }
    }
}

impl Reciprocity {
    /// The default check: 4,096 pairs, grazing ones included, relative asymmetry ≤ 1e-9.
    pub fn new() -> Reciprocity {
        Reciprocity::default()
    }

    /// Sets the bound on the relative asymmetry.
    pub fn tolerance(mut self, tolerance: f64) -> Reciprocity {
        self.tolerance = tolerance;
        self
    }

    /// Sets the smallest n·v and n·l of the pairs.
    pub fn min_cosine(mut self, min_cosine: f64) -> Reciprocity {
        self.min_cosine = min_cosine;
        self
    }

    /// The pairs compared.
    pub fn pairs(&self) -> Vec<(DVec3, DVec3)> {
        pairs(self.count.min(1 << 24), self.seed, self.min_cosine)
    }

    /// Compares `brdf(v, l)` with `brdf(l, v)` (local frame, n = +Z).
    pub fn check(&self, brdf: impl Fn(DVec3, DVec3) -> DVec3) -> ReciprocityReport {
        let pairs = self.pairs();
        let forward: Vec<DVec3> = pairs.iter().map(|&(v, l)| brdf(v, l)).collect();
        let backward: Vec<DVec3> = pairs.iter().map(|&(v, l)| brdf(l, v)).collect();
        ReciprocityReport::from_values(&pairs, &forward, &backward, self.tolerance)
    }
}

/// [`Reciprocity::check`] with the default check.
pub fn reciprocity(brdf: impl Fn(DVec3, DVec3) -> DVec3) -> ReciprocityReport {
    Reciprocity::new().check(brdf)
}

/// Panics with the report unless `brdf` is reciprocal within the default tolerance.
pub fn assert_reciprocal(brdf: impl Fn(DVec3, DVec3) -> DVec3) {
    reciprocity(brdf).assert();
}

impl Check for ReciprocityReport {
    fn pass(&self) -> bool {
        self.max_asymmetry <= self.tolerance
    }
}

impl fmt::Display for ReciprocityReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.pass() { "pass" } else { "FAIL" };
        write!(
            f,
            "reciprocity: {verdict}: max relative asymmetry {:.3e} over {} pairs (bound {:e})",
            self.max_asymmetry, self.count, self.tolerance
        )?;
        if let Some((g, a, b)) = &self.worst {
            write!(f, "; worst at {g}: f(v, l) = {a:.9}, f(l, v) = {b:.9}")?;
        }
        Ok(())
    }
}

/// The values check's finding.
#[derive(Clone, Debug, PartialEq)]
pub struct ValuesReport {
    /// Configurations evaluated.
    pub count: usize,
    /// Values with a NaN or infinite channel.
    pub nonfinite: usize,
    /// Values above the horizon with a negative channel.
    pub negative: usize,
    /// The first non-finite value's configuration and value, else the most negative one's.
    pub worst: Option<(Geometry, DVec3)>,
}

impl ValuesReport {
    /// The report of values measured elsewhere, `values[i]` at `configurations[i]`.
    pub fn from_values(configurations: &[Configuration], values: &[DVec3]) -> ValuesReport {
        let mut report = ValuesReport {
            count: configurations.len(),
            nonfinite: 0,
            negative: 0,
            worst: None,
        };
        let mut most_negative = 0.0;
        for (c, &f) in configurations.iter().zip(values) {
            if !f.is_finite() {
                if report.nonfinite == 0 {
                    report.worst = Some((Geometry::local(c.v, c.l), f));
                }
                report.nonfinite += 1;
            } else if !c.back_facing && f.min_element() < 0.0 {
                report.negative += 1;
                if report.nonfinite == 0 && f.min_element() < most_negative {
                    most_negative = f.min_element();
                    report.worst = Some((Geometry::local(c.v, c.l), f));
                }
            }
        }
        report
    }
}

/// Evaluates `brdf(v, l)` on [`DEFAULT_CONFIGURATIONS`] configurations, grazing and
/// back-facing ones included: every value must be finite, and non-negative above the horizon.
pub fn values(brdf: impl Fn(DVec3, DVec3) -> DVec3) -> ValuesReport {
    let configurations = default_configurations();
    let values: Vec<DVec3> = configurations.iter().map(|c| brdf(c.v, c.l)).collect();
    ValuesReport::from_values(&configurations, &values)
}

/// Panics with the report unless every value of `brdf` is finite, and non-negative above
/// the horizon.
pub fn assert_finite_and_non_negative(brdf: impl Fn(DVec3, DVec3) -> DVec3) {
    values(brdf).assert();
}

impl Check for ValuesReport {
    fn pass(&self) -> bool {
        self.nonfinite == 0 && self.negative == 0
    }
}

impl fmt::Display for ValuesReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.pass() { "pass" } else { "FAIL" };
        write!(
            f,
            "values: {verdict}: {} non-finite, {} negative above the horizon, of {}",
            self.nonfinite, self.negative, self.count
        )?;
        if let Some((g, v)) = &self.worst {
            write!(f, "; first at {g}: {v:.9}")?;
        }
        Ok(())
    }
}
