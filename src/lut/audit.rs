//! The audit of a third-party DFG LUT: its layout found, its model fitted, and its error
//! measured against the converged split-sum integral.
//!
//! A LUT's layout is [`Layout`]'s choices (in `lut::layout`, re-exported here). Every
//! discrete layout and both models are tried on a grid of interior probe texels with
//! [`DETECT_ORDER`] quadrature; the offsets of the best are then fitted per axis, for both
//! samplings. The report compares every texel with [`dfg_quadrature`] at [`AUDIT_ORDER`],
//! above the baker's order, so that refshade's own LUT shows its own error (about 1e-7)
//! rather than zero.

use crate::ibl::DfgModel;

use super::dfg_quadrature;

/// The quadrature order of the layout search: within 1e-5 of the integral, far below what
/// separates layouts.
pub const DETECT_ORDER: usize = 3;

/// The quadrature order of the report: three points per panel above the baker's.
pub const AUDIT_ORDER: usize = 8;

pub use super::layout::{
    AuditError, Direction, Encoding, Layout, NdotVAxis, RoughnessParameter, Sampling, Table,
};
pub use crate::limits::{AUDIT_MAX_SIDE, AUDIT_MIN_SIDE};

/// Probe texels along each axis of the layout search.
const PROBES: usize = 10;

/// Max, mean and 99th percentile of absolute errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorStats {
    /// The largest.
    pub max: f64,
    /// The mean.
    pub mean: f64,
    /// The 99th percentile.
    pub p99: f64,
}

impl ErrorStats {
    fn of(errors: &mut [f64]) -> ErrorStats {
        errors.sort_by(f64::total_cmp);
        let n = errors.len();
        ErrorStats {
            max: errors[n - 1],
            mean: errors.iter().sum::<f64>() / n as f64,
            p99: errors[((n as f64 * 0.99).ceil() as usize).clamp(1, n) - 1],
        }
    }
}

/// The texel farthest from the integral.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Worst {
    /// Its column.
    pub x: usize,
    /// Its row.
    pub y: usize,
    /// Its n·v by the layout.
    pub n_dot_v: f64,
    /// Its perceptual roughness by the layout.
    pub roughness: f64,
    /// (scale, bias) as the table holds them.
    pub got: [f64; 2],
    /// (scale, bias) of the integral.
    pub want: [f64; 2],
}

/// What the audit found.
#[derive(Clone, Debug, PartialEq)]
pub struct Audit {
    /// The layout that fits best.
    pub layout: Layout,
    /// The model the table follows, `None` for neither.
    pub model: Option<DfgModel>,
    /// The model the errors below are measured against: the fitted one, or the nearer.
    pub compared_with: DfgModel,
    /// The mean absolute error over the search's probes against each model, in
    /// [`DfgModel::ALL`]'s order.
    pub probe_error: Vec<(DfgModel, f64)>,
    /// Errors of scale.
    pub scale: ErrorStats,
    /// Errors of bias.
    pub bias: ErrorStats,
    /// The worst texel (by the larger of its two errors).
    pub worst: Worst,
    /// Per texel, the larger absolute error of its scale and bias, row by row as the table.
    pub errors: Vec<f64>,
}

/// A table follows a model when its mean error over the probes is at most this, above its
/// quantisation's: one Monte Carlo LUT of a few thousand samples per texel passes, the other
/// model (about 1e-2 away) and Karis's analytic fit (about 2e-2) do not.
const FIT_ERROR: f64 = 3e-3;

/// The texel indices of the search's probes along an axis of `n`: interior texels, evenly
/// spread, two from each end (an offset table's edge texels clamp).
fn probe_indices(n: usize) -> Vec<usize> {
    let (lo, hi) = (2, n - 3);
    let count = PROBES.min(hi - lo + 1);
    (0..count)
        .map(|k| lo + (k * (hi - lo)) / (count - 1).max(1))
        .collect()
}

/// Audits `table`: its layout, its model and its error against the integral. `progress` is
/// called with the rows of the report finished so far.
pub fn audit(table: &Table, progress: &(dyn Fn(usize) + Sync)) -> Audit {
    let probes: Vec<(usize, usize)> = probe_indices(table.height)
        .into_iter()
        .flat_map(|y| probe_indices(table.width).into_iter().map(move |x| (x, y)))
        .collect();
    let search = Search { table, probes };
    let (mut layout, model) = search.discrete();
    layout = search.offsets(layout, model);
    let probe_error: Vec<(DfgModel, f64)> = DfgModel::ALL
        .iter()
        .map(|&m| (m, search.error(&layout, m)))
        .collect();
    let (compared_with, best) = probe_error
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("two models");
    let tolerance = FIT_ERROR + table.step.unwrap_or(0.0);
    let model = (best <= tolerance).then_some(compared_with);
    report(table, layout, model, compared_with, probe_error, progress)
}

/// The layout search over the probes.
struct Search<'a> {
    table: &'a Table,
    probes: Vec<(usize, usize)>,
}

impl Search<'_> {
    /// The integral at the probes' coordinates under `layout`.
    fn reference(&self, layout: &Layout, model: DfgModel) -> Vec<[f64; 2]> {
        let (w, h) = (self.table.width, self.table.height);
        self.probes
            .iter()
            .map(|&(x, y)| {
                let (nv, r) = layout.coordinates(x, y, w, h);
                dfg_quadrature(nv, r, model, DETECT_ORDER)
            })
            .collect()
    }

    /// The mean absolute error of (scale, bias) over the probes, given their reference.
    fn error_against(&self, layout: &Layout, reference: &[[f64; 2]]) -> f64 {
        let sum: f64 = self
            .probes
            .iter()
            .zip(reference)
            .map(|(&(x, y), want)| {
                let got = layout.read(self.table, x, y);
                (got[0] - want[0]).abs() + (got[1] - want[1]).abs()
            })
            .sum();
        sum / (2 * self.probes.len()) as f64
    }

    fn error(&self, layout: &Layout, model: DfgModel) -> f64 {
        self.error_against(layout, &self.reference(layout, model))
    }

    /// The best discrete layout and model, offsets zero: every geometry (axis, directions,
    /// sampling, parameter) and model has its reference computed once, every reading of the
    /// channels compared with it.
    fn discrete(&self) -> (Layout, DfgModel) {
        let mut geometries = Vec::new();
        for &n_dot_v_axis in NdotVAxis::ALL {
            for &n_dot_v in Direction::ALL {
                for &roughness in Direction::ALL {
                    for &sampling in Sampling::ALL {
                        for &parameter in RoughnessParameter::ALL {
                            for &model in DfgModel::ALL {
                                let layout = Layout {
                                    n_dot_v_axis,
                                    n_dot_v,
                                    roughness,
                                    sampling,
                                    parameter,
                                    ..Layout::SPEC
                                };
                                geometries.push((layout, model));
                            }
                        }
                    }
                }
            }
        }
        let c = self.table.channels;
        let readings: Vec<(Encoding, [usize; 2])> = (0..c)
            .flat_map(|a| (0..c).filter(move |&b| b != a).map(move |b| [a, b]))
            .flat_map(|pair| Encoding::ALL.iter().map(move |&e| (e, pair)))
            .collect();
        let scored: Vec<(f64, Layout, DfgModel)> = parallel_map(&geometries, |&(layout, model)| {
            let reference = self.reference(&layout, model);
            readings
                .iter()
                .map(|&(encoding, channels)| {
                    let l = Layout {
                        encoding,
                        channels,
                        ..layout
                    };
                    (self.error_against(&l, &reference), l, model)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .expect("at least one reading")
        });
        let (_, layout, model) = scored
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("at least one geometry");
        (layout, model)
    }

    /// `layout` with its offsets fitted, for both samplings (an offset table's sampling is
    /// told apart only with its offset): per axis a scan over [−1.5, 1.5] texels by quarters,
    /// then golden-section refinement, twice round; an offset within 0.02 texel of zero, or
    /// one that does not halve the error, is zero.
    fn offsets(&self, layout: Layout, model: DfgModel) -> Layout {
        let candidates: Vec<Layout> = Sampling::ALL
            .iter()
            .map(|&sampling| Layout { sampling, ..layout })
            .collect();
        let fitted = parallel_map(&candidates, |&start| {
            let mut best = start;
            for _ in 0..2 {
                for axis in 0..2 {
                    let at = |d: f64| {
                        let mut l = best;
                        l.offset[axis] = d;
                        self.error(&l, model)
                    };
                    let scan = (-6..=6).map(|k| k as f64 * 0.25);
                    let coarse = scan
                        .map(|d| (at(d), d))
                        .min_by(|a, b| a.0.total_cmp(&b.0))
                        .expect("a scan")
                        .1;
                    let fine = golden_section(&at, coarse - 0.25, coarse + 0.25, 14);
                    // A true offset takes the error down by orders of magnitude; one that only
                    // halves it is a misfit's (a table of another formula) and is not taken.
                    let taken = fine.abs() >= 0.02 && at(fine) < 0.5 * at(0.0);
                    best.offset[axis] = if taken { fine } else { 0.0 };
                }
            }
            (self.error(&best, model), best)
        });
        fitted
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("two samplings")
            .1
    }
}

/// The minimum of `f` on [lo, hi] by `iterations` golden-section steps, rounded to 1/1000.
fn golden_section(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64, iterations: usize) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..iterations {
        if fa < fb {
            hi = b;
            (b, fb) = (a, fa);
            a = hi - g * (hi - lo);
            fa = f(a);
        } else {
            lo = a;
            (a, fa) = (b, fb);
            b = lo + g * (hi - lo);
            fb = f(b);
        }
    }
    ((lo + hi) / 2.0 * 1000.0).round() / 1000.0
}

/// `f` over `items` on every available core, in order.
fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(items.len().max(1));
    let chunk = items.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|part| {
                let f = &f;
                scope.spawn(move || part.iter().map(f).collect::<Vec<R>>())
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("an audit thread panicked"))
            .collect()
    })
}

/// Every texel of `table` against the integral of `compared_with` under `layout`.
fn report(
    table: &Table,
    layout: Layout,
    model: Option<DfgModel>,
    compared_with: DfgModel,
    probe_error: Vec<(DfgModel, f64)>,
    progress: &(dyn Fn(usize) + Sync),
) -> Audit {
    let (w, h) = (table.width, table.height);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let rows: Vec<usize> = (0..h).collect();
    let texels: Vec<Vec<([f64; 2], [f64; 2])>> = parallel_map(&rows, |&y| {
        let row = (0..w)
            .map(|x| {
                let (nv, r) = layout.coordinates(x, y, w, h);
                (
                    layout.read(table, x, y),
                    dfg_quadrature(nv, r, compared_with, AUDIT_ORDER),
                )
            })
            .collect();
        progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
        row
    });
    let texels: Vec<([f64; 2], [f64; 2])> = texels.into_iter().flatten().collect();
    let (mut scale, mut bias): (Vec<f64>, Vec<f64>) = texels
        .iter()
        .map(|(got, want)| ((got[0] - want[0]).abs(), (got[1] - want[1]).abs()))
        .unzip();
    let errors: Vec<f64> = scale.iter().zip(&bias).map(|(s, b)| s.max(*b)).collect();
    let k = errors
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(k, _)| k);
    let (x, y) = (k % w, k / w);
    let (n_dot_v, roughness) = layout.coordinates(x, y, w, h);
    let worst = Worst {
        x,
        y,
        n_dot_v,
        roughness,
        got: texels[k].0,
        want: texels[k].1,
    };
    Audit {
        layout,
        model,
        compared_with,
        probe_error,
        scale: ErrorStats::of(&mut scale),
        bias: ErrorStats::of(&mut bias),
        worst,
        errors,
    }
}
