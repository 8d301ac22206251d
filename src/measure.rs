//! Error measurement of an `f32` evaluation against the `f64` reference.

use crate::catalogue::{Entry, InputError, Tolerance};
use crate::inputs::Batch;

/// The spacing of `f32` values at `|x|` (one ULP), with the subnormal spacing as its floor.
pub fn ulp_f32(x: f64) -> f64 {
    let a = x.abs();
    if !a.is_finite() {
        return f64::INFINITY;
    }
    let min_normal = f32::MIN_POSITIVE as f64;
    if a < min_normal {
        return 2f64.powi(-149);
    }
    2f64.powi(a.log2().floor() as i32 - 23)
}

/// The error of one approximate value: (ULPs of `f32` at the reference, absolute, relative).
/// A non-finite reference counts as exact only where the value is the same.
pub fn error_of(value: f64, reference: f64) -> (f64, f64, f64) {
    if value == reference || (value.is_nan() && reference.is_nan()) {
        return (0.0, 0.0, 0.0);
    }
    if !value.is_finite() || !reference.is_finite() {
        return (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    }
    let abs = (value - reference).abs();
    let rel = if reference != 0.0 {
        abs / reference.abs()
    } else {
        f64::INFINITY
    };
    (abs / ulp_f32(reference), abs, rel)
}

/// The worst errors seen over a batch, and where.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Rows measured.
    pub count: usize,
    /// Largest absolute error.
    pub max_abs: f64,
    /// Largest relative error (over components with a nonzero reference).
    pub max_rel: f64,
    /// Largest error in ULPs of `f32`.
    pub max_ulp: f64,
    /// Largest error in ULPs among the components that the tolerance's absolute bound does
    /// not already admit: the figure a ULP bound has to cover.
    pub max_ulp_beyond_abs: f64,
    /// Rows outside the tolerance.
    pub failures: usize,
    /// The row of the largest `max_ulp_beyond_abs` (or of the largest ULP error).
    pub worst_row: Option<usize>,
}

impl Stats {
    /// Whether every row was within the tolerance.
    pub fn pass(&self) -> bool {
        self.failures == 0
    }

    /// Adds one result's components against the reference's.
    pub fn add(&mut self, row: usize, values: &[f64], reference: &[f64], tolerance: &Tolerance) {
        self.count += 1;
        let mut failed = false;
        for (v, r) in values.iter().zip(reference) {
            let (ulp, abs, rel) = error_of(*v, *r);
            if rel.is_finite() {
                self.max_rel = self.max_rel.max(rel);
            }
            self.max_abs = self.max_abs.max(abs);
            if ulp > self.max_ulp {
                self.max_ulp = ulp;
                if self.max_ulp_beyond_abs == 0.0 {
                    self.worst_row = Some(row);
                }
            }
            if abs > tolerance.abs && ulp > self.max_ulp_beyond_abs {
                self.max_ulp_beyond_abs = ulp;
                self.worst_row = Some(row);
            }
            failed |= !tolerance.admits(ulp, abs);
        }
        self.failures += failed as usize;
    }
}

/// Evaluates `entry` in `f32` and in `f64` on every row of `batch` and measures the first
/// against the second with the entry's tolerance.
pub fn cpu_f32(entry: &Entry, batch: &Batch) -> Result<Stats, InputError> {
    let mut stats = Stats::default();
    let n = entry.output.len();
    let mut reals32 = Vec::with_capacity(batch.real_slots);
    for i in 0..batch.len() {
        let (reals, uints) = batch.row(i);
        reals32.clear();
        reals32.extend(reals.iter().map(|x| *x as f32));
        let value = entry.eval_slices::<f32>(&reals32, uints)?;
        let reference = entry.eval_slices::<f64>(reals, uints)?;
        let value: Vec<f64> = value[..n].iter().map(|x| *x as f64).collect();
        stats.add(i, &value, &reference[..n], &entry.tolerance);
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulp_is_the_spacing_of_f32() {
        assert_eq!(ulp_f32(1.0), f32::EPSILON as f64);
        assert_eq!(ulp_f32(1.5), f32::EPSILON as f64);
        assert_eq!(ulp_f32(0.75), f32::EPSILON as f64 / 2.0);
        assert_eq!(ulp_f32(-3.0), 2.0 * f32::EPSILON as f64);
        assert_eq!(ulp_f32(0.0), 2f64.powi(-149));
        let next = f32::from_bits(1.0f32.to_bits() + 1) as f64;
        assert_eq!(error_of(next, 1.0).0, 1.0);
        assert_eq!(error_of(f64::NAN, f64::NAN), (0.0, 0.0, 0.0));
        assert!(error_of(f64::INFINITY, 1.0).0.is_infinite());
    }

    #[test]
    fn stats_count_rows_outside_the_tolerance() {
        let tol = Tolerance::new(2.0, 1e-9);
        let mut s = Stats::default();
        s.add(0, &[1.0 + 2.0 * f32::EPSILON as f64], &[1.0], &tol);
        assert!(s.pass());
        s.add(1, &[1.0 + 3.0 * f32::EPSILON as f64], &[1.0], &tol);
        s.add(2, &[1e-10], &[0.0], &tol);
        assert_eq!((s.failures, s.worst_row, s.count), (1, Some(1), 3));
        assert_eq!(s.max_ulp_beyond_abs, 3.0);
    }
}
