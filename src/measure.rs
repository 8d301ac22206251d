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

/// The worst errors seen over a batch, and where. Rows whose result is non-finite (or whose
/// reference is) and differs from the reference are counted in `nonfinite` and kept out of
/// the error figures, so that one NaN on an edge does not hide the error everywhere else.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Rows measured.
    pub count: usize,
    /// Largest absolute error over finite results.
    pub max_abs: f64,
    /// Largest relative error (over finite results with a nonzero reference).
    pub max_rel: f64,
    /// Largest error in ULPs of `f32` over finite results.
    pub max_ulp: f64,
    /// Largest error in ULPs among the components that the tolerance's absolute bound does
    /// not already admit: the figure a ULP bound has to cover.
    pub max_ulp_beyond_abs: f64,
    /// Rows with a finite result outside the tolerance.
    pub failures: usize,
    /// Rows where the result or the reference is NaN or infinite and the two differ.
    pub nonfinite: usize,
    /// The finite row of the largest `max_ulp_beyond_abs` (or of the largest ULP error).
    pub worst_row: Option<usize>,
    /// The first row counted in `nonfinite`.
    pub first_nonfinite: Option<usize>,
    /// Each finite row's largest error in ULPs (over its components), in row order, for
    /// [`Stats::percentile`].
    pub row_ulps: Vec<f32>,
    /// Sum over the finite components of the signed error (value − reference) as a share
    /// of the component's bound, max(ulp · ULP(reference), abs), clipped to [−1, 1]; see
    /// [`Stats::bias`].
    pub signed_share_sum: f64,
    /// Components in `signed_share_sum`.
    pub signed_count: usize,
}

impl Stats {
    /// Whether every row was finite where its reference is and within the tolerance.
    pub fn pass(&self) -> bool {
        self.failures == 0 && self.nonfinite == 0
    }

    /// The `p`-quantile (0 to 1) of the finite rows' ULP errors, by the nearest rank; 0 when
    /// there are none.
    pub fn percentile(&self, p: f64) -> f64 {
        self.percentiles([p])[0]
    }

    /// The mean signed error as a share of the bound: how far the results sit above
    /// (positive) or below the reference on average, each component as a share of what the
    /// tolerance allows it, clipped to ±1 so that rows outside the bound (which fail accuracy
    /// anyway) do not decide it. Rounding errors of a correct `f32` evaluation mostly cancel
    /// in it; a constant or step that is off by a part in a million does not. 0 when no
    /// component was measured or the tolerance is zero.
    pub fn bias(&self) -> f64 {
        if self.signed_count == 0 {
            0.0
        } else {
            self.signed_share_sum / self.signed_count as f64
        }
    }

    /// [`Stats::percentile`] of each of `ps`, from one sort.
    pub fn percentiles<const N: usize>(&self, ps: [f64; N]) -> [f64; N] {
        if self.row_ulps.is_empty() {
            return [0.0; N];
        }
        let mut sorted = self.row_ulps.clone();
        sorted.sort_unstable_by(|a, b| a.total_cmp(b));
        ps.map(|p| {
            let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
            f64::from(sorted[rank])
        })
    }

    /// Adds one result's components against the reference's.
    pub fn add(&mut self, row: usize, values: &[f64], reference: &[f64], tolerance: &Tolerance) {
        self.count += 1;
        let errors: Vec<(f64, f64, f64)> = values
            .iter()
            .zip(reference)
            .map(|(v, r)| error_of(*v, *r))
            .collect();
        if errors.iter().any(|e| e.0.is_infinite()) {
            self.nonfinite += 1;
            self.first_nonfinite.get_or_insert(row);
            return;
        }
        for (v, r) in values.iter().zip(reference) {
            let bound = (tolerance.ulp * ulp_f32(*r)).max(tolerance.abs);
            if bound > 0.0 {
                self.signed_share_sum += ((v - r) / bound).clamp(-1.0, 1.0);
                self.signed_count += 1;
            }
        }
        let mut failed = false;
        let mut row_ulp = 0.0f64;
        for (ulp, abs, rel) in errors {
            if rel.is_finite() {
                self.max_rel = self.max_rel.max(rel);
            }
            self.max_abs = self.max_abs.max(abs);
            row_ulp = row_ulp.max(ulp);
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
        self.row_ulps.push(row_ulp as f32);
        self.failures += failed as usize;
    }
}

/// The statistics of `entry`'s `f32` evaluation against its `f64` reference over `batch`.
pub fn cpu_f32(entry: &Entry, batch: &Batch) -> Result<Stats, InputError> {
    if batch.real_slots != entry.real_slots() || batch.uint_slots != entry.uint_slots() {
        return Err(InputError::Slots {
            function: entry.name,
            reals: (entry.real_slots(), batch.real_slots),
            uints: (entry.uint_slots(), batch.uint_slots),
        });
    }
    let (reference, values) = evaluate(entry, batch);
    Ok(compare(
        0..batch.len(),
        entry.output.len(),
        &values,
        &reference,
        &entry.tolerance,
    ))
}

/// The statistics of `f32` results against the `f64` reference: `values` holds `components`
/// per row for the rows `rows` yields, in order; `reference` holds every row of the batch.
pub fn compare(
    rows: impl IntoIterator<Item = usize>,
    components: usize,
    values: &[f32],
    reference: &[f64],
    tolerance: &Tolerance,
) -> Stats {
    let mut stats = Stats::default();
    let mut widened = vec![0.0; components];
    for (k, row) in rows.into_iter().enumerate() {
        for (w, v) in widened
            .iter_mut()
            .zip(&values[k * components..(k + 1) * components])
        {
            *w = *v as f64;
        }
        stats.add(
            row,
            &widened,
            &reference[row * components..(row + 1) * components],
            tolerance,
        );
    }
    stats
}

/// The `f64` reference (flattened) and the CPU `f32` results of `entry` on every row of
/// `batch`, computed on every available core: the one CPU evaluation that the accuracy test,
/// `refshade check` and the GPU harness share. Panics if the rows do not fit the entry.
pub fn evaluate(entry: &Entry, batch: &Batch) -> (Vec<f64>, Vec<f32>) {
    let os = entry.output.len();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per_thread = batch.len().div_ceil(threads).max(1);
    let parts: Vec<(Vec<f64>, Vec<f32>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..batch.len())
            .step_by(per_thread)
            .map(|first| {
                scope.spawn(move || {
                    let rows = first..batch.len().min(first + per_thread);
                    let mut reference = Vec::with_capacity(rows.len() * os);
                    let mut cpu = Vec::with_capacity(rows.len() * os);
                    let mut reals32 = Vec::new();
                    for i in rows {
                        let (r, u) = batch.row(i);
                        reals32.clear();
                        reals32.extend(r.iter().map(|x| *x as f32));
                        let want = entry.eval_slices::<f64>(r, u).expect("rows fit the entry");
                        let got = entry
                            .eval_slices::<f32>(&reals32, u)
                            .expect("rows fit the entry");
                        reference.extend_from_slice(&want[..os]);
                        cpu.extend_from_slice(&got[..os]);
                    }
                    (reference, cpu)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a reference thread panicked"))
            .collect()
    });
    let (mut reference, mut cpu) = (
        Vec::with_capacity(batch.len() * os),
        Vec::with_capacity(batch.len() * os),
    );
    for (r, c) in parts {
        reference.extend(r);
        cpu.extend(c);
    }
    (reference, cpu)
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
        // A NaN is counted apart and leaves the worst finite row where it was.
        s.add(3, &[f64::NAN], &[1.0], &tol);
        assert_eq!(
            (s.nonfinite, s.first_nonfinite, s.worst_row),
            (1, Some(3), Some(1))
        );
        assert_eq!(s.max_ulp_beyond_abs, 3.0);
        assert!(!s.pass());
    }

    #[test]
    fn percentiles_are_nearest_rank() {
        let tol = Tolerance::ulp(1000.0);
        let mut s = Stats::default();
        for k in 1..=1000 {
            let v = 1.0 + k as f64 * f32::EPSILON as f64;
            s.add(k, &[v], &[1.0], &tol);
        }
        assert_eq!(s.percentile(0.5), 500.0);
        assert_eq!(s.percentile(0.99), 990.0);
        assert_eq!(s.percentile(0.999), 999.0);
        assert_eq!(s.percentile(1.0), 1000.0);
    }

    #[test]
    fn bias_is_the_mean_signed_share_of_the_bound() {
        let tol = Tolerance::ulp(8.0);
        let eps = f32::EPSILON as f64;
        // Errors of ±4 ulp in turn cancel; a steady +4 ulp is half the bound.
        let mut s = Stats::default();
        for k in 0..100 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            s.add(k, &[1.0 + sign * 4.0 * eps], &[1.0], &tol);
        }
        assert_eq!(s.bias(), 0.0);
        let mut s = Stats::default();
        for k in 0..100 {
            s.add(k, &[1.0 + 4.0 * eps], &[1.0], &tol);
        }
        assert_eq!(s.bias(), 0.5);
        assert!(s.bias() > tol.bias());
        // A row far outside the bound counts as one whole bound, no more.
        s.add(100, &[2.0], &[1.0], &tol);
        assert!(s.bias() < 0.51);
        // With an absolute bound, a component near zero is a share of that bound.
        let mut s = Stats::default();
        s.add(0, &[1e-7], &[0.0], &Tolerance::new(8.0, 4e-7));
        assert_eq!(s.bias(), 0.25);
    }

    #[test]
    fn the_bias_bound_is_a_quarter_and_at_least_two_ulps() {
        assert_eq!(Tolerance::ulp(16.0).bias(), 0.25);
        assert_eq!(Tolerance::ulp(4.0).bias(), 0.5);
        assert_eq!(Tolerance::ulp(1.0).bias(), 1.0);
        assert_eq!(Tolerance::ulp(0.0).bias(), 1.0);
    }
}
