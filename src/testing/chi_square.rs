//! Goodness of fit of an importance sampler to the density it states, by Pearson's χ² test
//! over bins of the sphere, the method of pbrt-v4's and Mitsuba's `chi2` tests: expected
//! counts by numerical integration of the density per bin, low-expectation bins pooled, and
//! the p-value of the statistic against a significance level.

use std::f64::consts::PI;
use std::fmt;

use glam::{DVec2, DVec3};

use super::quadrature::{gauss_legendre, integrate_panels};
use super::Check;
use crate::inputs::SplitMix64;

/// Bins whose expected count is below this are pooled (Cochran's rule for Pearson's χ²).
const MIN_EXPECTED: f64 = 5.0;

/// The test's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ChiSquare {
    /// Bins in θ ∈ [0, π], at equal probability of the stated density's θ marginal, so that
    /// a narrow lobe is resolved as finely as a wide one; 1 to 256 (others are clamped).
    pub theta_bins: usize,
    /// Bins in φ ∈ [0, 2π), uniform; 1 to 256 (others are clamped).
    pub phi_bins: usize,
    /// Samples drawn.
    pub samples: u64,
    /// The seed of the uniform ξ ∈ [0, 1)² (SplitMix64).
    pub seed: u64,
    /// The test fails when the p-value is below this.
    pub significance: f64,
}

impl Default for ChiSquare {
    fn default() -> ChiSquare {
        ChiSquare {
            theta_bins: 16,
            phi_bins: 16,
            samples: 200_000,
            seed: 0x000c_415a,
            significance: 1e-3,
        }
    }
}

/// The test's finding.
#[derive(Clone, Debug, PartialEq)]
pub struct ChiSquareReport {
    /// Pearson's statistic over the (pooled) bins.
    pub statistic: f64,
    /// Its degrees of freedom: bins used − 1.
    pub dof: usize,
    /// P(χ² ≥ statistic) for that many degrees of freedom.
    pub p_value: f64,
    /// The significance level.
    pub significance: f64,
    /// Samples drawn.
    pub samples: u64,
    /// Samples that were not finite unit vectors.
    pub invalid: u64,
    /// Samples in bins where the density integrates to zero.
    pub outside: u64,
    /// The stated density's integral over the sphere (1 for a density).
    pub density_integral: f64,
    /// The bin that contributes most: its θ range, φ range, observed and expected counts.
    pub worst_bin: Option<([f64; 2], [f64; 2], u64, f64)>,
}

impl ChiSquare {
    /// The default test: 16 × 16 bins, 200,000 samples, significance 1e-3.
    pub fn new() -> ChiSquare {
        ChiSquare::default()
    }

    /// Sets the number of samples.
    pub fn samples(mut self, samples: u64) -> ChiSquare {
        self.samples = samples;
        self
    }

    /// Sets the seed.
    pub fn seed(mut self, seed: u64) -> ChiSquare {
        self.seed = seed;
        self
    }

    /// Sets the significance level.
    pub fn significance(mut self, significance: f64) -> ChiSquare {
        self.significance = significance;
        self
    }

    /// Tests `sample(ξ)` (ξ uniform in [0, 1)², a unit direction out) against `pdf(ω)`, its
    /// stated density per unit solid angle over the whole sphere.
    pub fn check(
        &self,
        mut sample: impl FnMut(DVec2) -> DVec3,
        pdf: impl Fn(DVec3) -> f64,
    ) -> ChiSquareReport {
        let (tb, pb) = (self.theta_bins.clamp(1, 256), self.phi_bins.clamp(1, 256));
        let theta_edges = equal_probability_edges(&pdf, tb);
        let tb = theta_edges.len() - 1;
        let phi_edges: Vec<f64> = (0..=pb).map(|i| 2.0 * PI * i as f64 / pb as f64).collect();
        let expected = bin_probabilities(&pdf, &theta_edges, &phi_edges);
        let density_integral = expected.iter().sum();
        let mut observed = vec![0u64; tb * pb];
        let mut rng = SplitMix64::new(self.seed);
        let mut invalid = 0;
        for _ in 0..self.samples {
            let w = sample(DVec2::new(rng.next_f64(), rng.next_f64()));
            if !w.is_finite() || (w.length() - 1.0).abs() > 1e-6 {
                invalid += 1;
                continue;
            }
            let theta = w.z.clamp(-1.0, 1.0).acos();
            let t = theta_edges.partition_point(|e| *e <= theta).clamp(1, tb) - 1;
            let phi = w.y.atan2(w.x).rem_euclid(2.0 * PI);
            let p = ((phi / (2.0 * PI) * pb as f64) as usize).min(pb - 1);
            observed[t * pb + p] += 1;
        }
        let n = self.samples as f64;
        let mut outside = 0;
        let mut bins: Vec<(f64, u64, usize)> = Vec::with_capacity(tb * pb);
        for (k, (&p, &o)) in expected.iter().zip(&observed).enumerate() {
            if p <= 0.0 {
                outside += o;
            } else {
                bins.push((p * n, o, k));
            }
        }
        // Pool the bins expecting too few (Cochran's rule); a pool that still expects too few
        // joins the least expected regular bin.
        let (mut regular, pooled): (Vec<_>, Vec<_>) =
            bins.into_iter().partition(|b| b.0 >= MIN_EXPECTED);
        regular.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut pool = pooled
            .iter()
            .fold((0.0, 0u64), |(e, o), b| (e + b.0, o + b.1));
        if pool.0 < MIN_EXPECTED {
            if let Some(first) = regular.first_mut() {
                first.0 += pool.0;
                first.1 += pool.1;
                pool = (0.0, 0);
            }
        }
        let (mut statistic, mut used) = (0.0, 0usize);
        let mut worst: Option<([f64; 2], [f64; 2], u64, f64)> = None;
        let mut worst_term = -1.0;
        for &(e, o, k) in &regular {
            let term = (o as f64 - e).powi(2) / e;
            statistic += term;
            used += 1;
            if term > worst_term {
                worst_term = term;
                let (t, p) = (k / pb, k % pb);
                worst = Some((
                    [theta_edges[t], theta_edges[t + 1]],
                    [phi_edges[p], phi_edges[p + 1]],
                    o,
                    e,
                ));
            }
        }
        if pool.0 > 0.0 {
            statistic += (pool.1 as f64 - pool.0).powi(2) / pool.0;
            used += 1;
        }
        let dof = used.saturating_sub(1).max(1);
        ChiSquareReport {
            statistic,
            dof,
            p_value: chi_square_survival(statistic, dof as f64),
            significance: self.significance,
            samples: self.samples,
            invalid,
            outside,
            density_integral,
            worst_bin: worst,
        }
    }
}

/// θ edges of `bins` bins at equal probability of the θ marginal of `pdf`, from its
/// cumulative on a fine grid (whose panel edges include π/2: `FINE` is even).
fn equal_probability_edges(pdf: &impl Fn(DVec3) -> f64, bins: usize) -> Vec<f64> {
    const FINE: usize = 4096;
    let rule = gauss_legendre(4);
    let phi: Vec<f64> = (0..=16).map(|i| 2.0 * PI * i as f64 / 16.0).collect();
    let marginal = |theta: f64| {
        let (st, ct) = theta.sin_cos();
        st * integrate_panels(&phi, &rule, |p| {
            pdf(DVec3::new(st * p.cos(), st * p.sin(), ct)).max(0.0)
        })
    };
    let mut cumulative = vec![0.0; FINE + 1];
    for i in 0..FINE {
        let (a, b) = (
            PI * i as f64 / FINE as f64,
            PI * (i + 1) as f64 / FINE as f64,
        );
        cumulative[i + 1] = cumulative[i] + integrate_panels(&[a, b], &rule, marginal);
    }
    let total = cumulative[FINE];
    let mut edges = vec![0.0];
    for k in 1..bins {
        let target = total * k as f64 / bins as f64;
        let i = cumulative.partition_point(|c| *c < target).clamp(1, FINE);
        let (c0, c1) = (cumulative[i - 1], cumulative[i]);
        let f = if c1 > c0 {
            (target - c0) / (c1 - c0)
        } else {
            0.0
        };
        let edge = PI * (i as f64 - 1.0 + f) / FINE as f64;
        edges.push(edge.max(*edges.last().expect("an edge")));
    }
    // A density with no mass below the horizon gets the lower hemisphere as a bin of its
    // own, where any sample is a failure by itself.
    let upper = cumulative[FINE / 2];
    if upper >= total && *edges.last().expect("an edge") < PI / 2.0 {
        edges.push(PI / 2.0);
    }
    edges.push(PI);
    edges
}

/// The probability of each bin (θ-major) under `pdf`, by Gauss-Legendre quadrature on 4 × 4
/// sub-panels of each bin.
fn bin_probabilities(
    pdf: &impl Fn(DVec3) -> f64,
    theta_edges: &[f64],
    phi_edges: &[f64],
) -> Vec<f64> {
    let rule = gauss_legendre(8);
    // A density that ends at the horizon (a hemisphere sampler's) is cut there: θ = π/2 is
    // a sub-panel edge wherever a bin spans it.
    let split = |a: f64, b: f64| -> Vec<f64> {
        let mut s: Vec<f64> = (0..=4).map(|k| a + (b - a) * k as f64 / 4.0).collect();
        if a < PI / 2.0 && b > PI / 2.0 {
            s.push(PI / 2.0);
            s.sort_by(f64::total_cmp);
        }
        s
    };
    let mut out = Vec::with_capacity((theta_edges.len() - 1) * (phi_edges.len() - 1));
    for t in theta_edges.windows(2) {
        for p in phi_edges.windows(2) {
            let (ts, ps) = (split(t[0], t[1]), split(p[0], p[1]));
            out.push(integrate_panels(&ts, &rule, |theta| {
                let (st, ct) = theta.sin_cos();
                st * integrate_panels(&ps, &rule, |phi| {
                    pdf(DVec3::new(st * phi.cos(), st * phi.sin(), ct)).max(0.0)
                })
            }));
        }
    }
    out
}

/// ln Γ(x) for x > 0, by Lanczos' approximation (g = 7, nine terms; relative error ~1e-15).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // The reflection formula Γ(x) Γ(1 − x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + G + 0.5;
    let sum = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |s, (i, c)| s + c / (x + i as f64 + 1.0));
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// The regularised upper incomplete gamma function Q(a, x) = Γ(a, x) / Γ(a): by its series
/// below x = a + 1 and by Lentz's continued fraction above.
fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let log_prefix = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * log_prefix.exp()).clamp(0.0, 1.0)
    } else {
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (log_prefix.exp() * h).clamp(0.0, 1.0)
    }
}

/// P(X ≥ statistic) for X ~ χ² with `dof` degrees of freedom.
pub fn chi_square_survival(statistic: f64, dof: f64) -> f64 {
    if statistic.is_nan() {
        return 0.0;
    }
    gamma_q(dof / 2.0, statistic / 2.0)
}

/// [`ChiSquare::check`] with the default test.
pub fn chi_square(
    sample: impl FnMut(DVec2) -> DVec3,
    pdf: impl Fn(DVec3) -> f64,
) -> ChiSquareReport {
    ChiSquare::new().check(sample, pdf)
}

/// Panics with the report unless `sample` fits `pdf` at the default test.
pub fn assert_sampler_matches(sample: impl FnMut(DVec2) -> DVec3, pdf: impl Fn(DVec3) -> f64) {
    chi_square(sample, pdf).assert();
}

impl Check for ChiSquareReport {
    fn pass(&self) -> bool {
        self.invalid == 0 && self.outside == 0 && self.p_value >= self.significance
    }
}

impl fmt::Display for ChiSquareReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.pass() { "pass" } else { "FAIL" };
        write!(
            f,
            "chi-square: {verdict}: χ² {:.1} with {} dof, p = {:.3e} (significance {:e}), {} samples, density integrates to {:.6}",
            self.statistic, self.dof, self.p_value, self.significance, self.samples, self.density_integral
        )?;
        if self.invalid > 0 {
            write!(f, "; {} samples not finite unit vectors", self.invalid)?;
        }
        if self.outside > 0 {
            write!(f, "; {} samples where the density is zero", self.outside)?;
        }
        if let Some((t, p, o, e)) = self.worst_bin {
            write!(
                f,
                "; worst bin θ ∈ [{:.4}, {:.4}], φ ∈ [{:.3}, {:.3}]: {o} observed, {e:.1} expected",
                t[0], t[1], p[0], p[1]
            )?;
        }
        Ok(())
    }
}
