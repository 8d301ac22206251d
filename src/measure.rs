//! Error measurement of an `f32` evaluation against the `f64` reference.

use crate::catalogue::{Entry, InputError, Tolerance};
use crate::inputs::Batch;

/// The spacing of `f32` values at `|x|` (one ULP), with the subnormal spacing as its floor.
/// Read from `x`'s exponent bits, so that it is exact at every power of two.
pub fn ulp_f32(x: f64) -> f64 {
    ulp_f32_and_inverse(x).0
}

/// [`ulp_f32`] and its inverse (both powers of two, or infinity and 0 at a non-finite `x`).
fn ulp_f32_and_inverse(x: f64) -> (f64, f64) {
    let a = x.abs();
    if !a.is_finite() {
        return (f64::INFINITY, 0.0);
    }
    let exponent = if a < f32::MIN_POSITIVE as f64 {
        -149 + 23
    } else {
        ((a.to_bits() >> 52) & 0x7ff) as i64 - 1023
    };
    let power = |e: i64| f64::from_bits(((e + 1023) as u64) << 52);
    (power(exponent - 23), power(23 - exponent))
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
    /// Each finite row's largest error in ULPs (over its components), binned for
    /// [`Stats::percentile`]: memory stays the same whatever the count.
    pub row_ulps: UlpHistogram,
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

    /// [`Stats::percentile`] of each of `ps`.
    pub fn percentiles<const N: usize>(&self, ps: [f64; N]) -> [f64; N] {
        ps.map(|p| self.row_ulps.quantile(p))
    }

    /// Adds one result's components against the reference's.
    pub fn add(&mut self, row: usize, values: &[f64], reference: &[f64], tolerance: &Tolerance) {
        self.count += 1;
        let pairs = || values.iter().copied().zip(reference.iter().copied());
        // A component that is non-finite (in the result or the reference) and not the
        // same as the reference's makes the row non-finite (error_of's infinite error).
        let differs = |(v, r): (f64, f64)| v != r && !(v.is_nan() && r.is_nan());
        if pairs().any(|p| differs(p) && !(p.0.is_finite() && p.1.is_finite())) {
            self.nonfinite += 1;
            self.first_nonfinite.get_or_insert(row);
            return;
        }
        let mut failed = false;
        let mut row_ulp = 0.0f64;
        for (v, r) in pairs() {
            if !differs((v, r)) {
                // Equal (infinities and NaNs among them): no error, no signed share.
                if tolerance.ulp > 0.0 || tolerance.abs > 0.0 {
                    self.signed_count += 1;
                }
                continue;
            }
            let (spacing, per_spacing) = ulp_f32_and_inverse(r);
            let abs = (v - r).abs();
            // The spacing is a power of two: multiplying by its inverse is exact.
            let ulp = abs * per_spacing;
            let bound = (tolerance.ulp * spacing).max(tolerance.abs);
            if bound > 0.0 {
                self.signed_share_sum += ((v - r) / bound).clamp(-1.0, 1.0);
                self.signed_count += 1;
            }
            if r != 0.0 {
                self.max_rel = self.max_rel.max(abs / r.abs());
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
        self.row_ulps.add(row_ulp as f32);
        self.failures += failed as usize;
    }
}

impl Stats {
    /// Takes in the rows of `other` (rows other than this one's): the result is what adding
    /// every row to one `Stats` gives, the worst row and the first non-finite row the same
    /// whatever the order of the rows between the two, ties going to the lower row.
    pub fn merge(&mut self, other: &Stats) {
        let earlier = |a: Option<usize>, b: Option<usize>| match (a, b) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        // The worst row is that of the largest error beyond the absolute bound, or (with none
        // beyond it) of the largest error.
        let key = |s: &Stats| (s.max_ulp_beyond_abs, s.max_ulp);
        let (mine, theirs) = (key(self), key(other));
        let take = other.worst_row.is_some()
            && (self.worst_row.is_none()
                || theirs > mine
                || (theirs == mine && other.worst_row < self.worst_row));
        if take {
            self.worst_row = other.worst_row;
        }
        self.count += other.count;
        self.max_abs = self.max_abs.max(other.max_abs);
        self.max_rel = self.max_rel.max(other.max_rel);
        self.max_ulp = self.max_ulp.max(other.max_ulp);
        self.max_ulp_beyond_abs = self.max_ulp_beyond_abs.max(other.max_ulp_beyond_abs);
        self.failures += other.failures;
        self.nonfinite += other.nonfinite;
        self.first_nonfinite = earlier(self.first_nonfinite, other.first_nonfinite);
        self.row_ulps.merge(&other.row_ulps);
        self.signed_share_sum += other.signed_share_sum;
        self.signed_count += other.signed_count;
    }
}

/// Counts of non-negative `f32` values in bins of their 11 leading significant bits: the
/// quantiles of any number of rows in 2 MiB, each exact to 1 part in 2048 (rounded down).
/// The bins are allocated at the first value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UlpHistogram {
    bins: Vec<u64>,
    total: u64,
}

impl UlpHistogram {
    /// Bits of an `f32` below those a bin keeps (23 mantissa bits less 10).
    const DROPPED: u32 = 13;

    /// Counts `value` (taken as 0 when negative or NaN, as `f32::MAX` when infinite).
    pub fn add(&mut self, value: f32) {
        if self.bins.is_empty() {
            self.bins = vec![0; 1 << (31 - Self::DROPPED)];
        }
        let v = if value >= 0.0 {
            value.min(f32::MAX)
        } else {
            0.0
        };
        self.bins[(v.to_bits() >> Self::DROPPED) as usize] += 1;
        self.total += 1;
    }

    /// Takes in `other`'s counts.
    pub fn merge(&mut self, other: &UlpHistogram) {
        if other.total == 0 {
            return;
        }
        if self.bins.is_empty() {
            self.bins = vec![0; other.bins.len()];
        }
        for (a, b) in self.bins.iter_mut().zip(&other.bins) {
            *a += b;
        }
        self.total += other.total;
    }

    /// Values counted.
    pub fn len(&self) -> u64 {
        self.total
    }

    /// True when nothing was counted.
    pub fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// The `p`-quantile (0 to 1) by the nearest rank, as the lower edge of its bin; 0 when
    /// empty.
    pub fn quantile(&self, p: f64) -> f64 {
        if self.total == 0 {
            return 0.0;
        }
        let rank = ((p * self.total as f64).ceil() as u64).clamp(1, self.total);
        let mut seen = 0;
        for (bin, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= rank {
                return f64::from(f32::from_bits((bin as u32) << Self::DROPPED));
            }
        }
        unreachable!("the bins hold every value counted")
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
        // Just below a power of two the spacing is that of the binade below, which a
        // rounded log2 misses.
        let below = 2f64.powi(100) * (1.0 - f64::EPSILON / 2.0);
        assert_eq!(ulp_f32(below), 2f64.powi(99 - 23));
        for x in [0.0, 1e-45, 1e-39, 1.0, 0.75, -3.0, below, 3e38, 1e300] {
            let (u, inverse) = ulp_f32_and_inverse(x);
            assert_eq!((u, u * inverse), (ulp_f32(x), 1.0), "{x}");
        }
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
    fn merged_stats_are_the_stats_of_all_the_rows() {
        let tol = Tolerance::new(4.0, 1e-9);
        let eps = f32::EPSILON as f64;
        // Errors that rise and fall, two rows of each size (ties), one beyond the bound,
        // one NaN, and components near zero that the absolute bound admits.
        let row = |k: usize| -> ([f64; 2], [f64; 2]) {
            let e = ((k * 7919) % 13) as f64;
            let v = match k {
                40 => f64::NAN,
                55 | 77 => 1.0 + 30.0 * eps,
                _ => 1.0 + e * eps,
            };
            ([v, 1e-10 * (k % 3) as f64], [1.0, 0.0])
        };
        let mut whole = Stats::default();
        for k in 0..100 {
            let (v, r) = row(k);
            whole.add(k, &v, &r, &tol);
        }
        for split in [0, 1, 39, 41, 55, 56, 99, 100] {
            let (mut a, mut b) = (Stats::default(), Stats::default());
            for k in 0..100 {
                let (v, r) = row(k);
                if k < split {
                    a.add(k, &v, &r, &tol)
                } else {
                    b.add(k, &v, &r, &tol)
                }
            }
            let mut ab = a.clone();
            ab.merge(&b);
            let mut ba = b.clone();
            ba.merge(&a);
            for merged in [ab, ba] {
                assert_eq!(merged.worst_row, whole.worst_row, "split at {split}");
                assert_eq!(merged.first_nonfinite, whole.first_nonfinite);
                assert_eq!(
                    merged.percentiles([0.5, 0.99]),
                    whole.percentiles([0.5, 0.99])
                );
                assert_eq!(
                    (
                        merged.count,
                        merged.failures,
                        merged.nonfinite,
                        merged.signed_count
                    ),
                    (
                        whole.count,
                        whole.failures,
                        whole.nonfinite,
                        whole.signed_count
                    )
                );
                assert_eq!(
                    (
                        merged.max_ulp,
                        merged.max_ulp_beyond_abs,
                        merged.max_abs,
                        merged.max_rel
                    ),
                    (
                        whole.max_ulp,
                        whole.max_ulp_beyond_abs,
                        whole.max_abs,
                        whole.max_rel
                    )
                );
                assert!((merged.signed_share_sum - whole.signed_share_sum).abs() < 1e-12);
            }
        }
        assert_eq!(
            (whole.worst_row, whole.first_nonfinite),
            (Some(55), Some(40))
        );
    }

    #[test]
    fn histogram_quantiles_round_down_to_one_part_in_2048() {
        let mut h = UlpHistogram::default();
        assert_eq!((h.quantile(0.5), h.len()), (0.0, 0));
        for v in [0.25f32, 1.0, 4097.0, 1e30, f32::INFINITY, -1.0, f32::NAN] {
            h.add(v);
        }
        assert_eq!(h.len(), 7);
        // -1 and NaN count as 0; 4097 lies in the bin of 4096; infinity as f32::MAX.
        assert_eq!(h.quantile(2.0 / 7.0), 0.0);
        assert_eq!(h.quantile(3.0 / 7.0), 0.25);
        assert_eq!(h.quantile(5.0 / 7.0), 4096.0);
        let top = h.quantile(1.0);
        assert!((f32::MAX as f64 * (1.0 - 1.0 / 2048.0)..=f32::MAX as f64).contains(&top));
        let big = h.quantile(6.0 / 7.0);
        assert!((1e30 * (1.0 - 1.0 / 2048.0)..=1e30).contains(&big));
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
