//! Inputs for measuring a catalogue function: a dense grid over its domain, the edge cases
//! inside it, seeded random points, and the hostile table of out-of-domain values.
//!
//! Every real is exactly representable in `f32`, so that the `f32` evaluation and the `f64`
//! reference see the same number and the measured error is the function's alone. What a
//! check runs of them (its plan, and its rows streamed a chunk at a time) is in `plan`.

use crate::catalogue::{Arg, Domain, Shape};

/// A batch of calls of one function, flattened row by row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    /// `len × real_slots` reals.
    pub reals: Vec<f64>,
    /// `len × uint_slots` integers.
    pub uints: Vec<u32>,
    /// Reals per row.
    pub real_slots: usize,
    /// Integers per row.
    pub uint_slots: usize,
}

impl Batch {
    /// An empty batch for a function of these arguments.
    pub fn new(args: &[Arg]) -> Batch {
        Batch {
            reals: Vec::new(),
            uints: Vec::new(),
            real_slots: crate::catalogue::real_slots(args),
            uint_slots: crate::catalogue::uint_slots(args),
        }
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.reals
            .len()
            .checked_div(self.real_slots)
            .unwrap_or_else(|| self.uints.len() / self.uint_slots.max(1))
    }

    /// True when the batch has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i`: its reals and its integers.
    pub fn row(&self, i: usize) -> (&[f64], &[u32]) {
        (
            &self.reals[i * self.real_slots..(i + 1) * self.real_slots],
            &self.uints[i * self.uint_slots..(i + 1) * self.uint_slots],
        )
    }

    /// Appends one row of slot values (`f64`s, integers among them as whole numbers);
    /// reals are rounded to `f32`, integers saturate to the `u32` range.
    fn push_slots(&mut self, args: &[Arg], slots: &[f64]) {
        let mut slot = slots.iter();
        for arg in args {
            for _ in 0..arg.shape.len() {
                let v = *slot.next().expect("one value per slot");
                if arg.shape == Shape::Uint {
                    self.uints.push(if v.is_nan() {
                        0
                    } else {
                        v.clamp(0.0, u32::MAX as f64) as u32
                    });
                } else {
                    self.reals.push(v as f32 as f64);
                }
            }
        }
    }

    /// Appends all rows of `other` (a batch of the same arguments).
    pub fn extend(&mut self, other: &Batch) {
        self.reals.extend_from_slice(&other.reals);
        self.uints.extend_from_slice(&other.uints);
    }
}

/// SplitMix64 [Steele et al. 2014]: a small, seedable generator whose stream is fixed
/// across platforms and versions, so that a printed seed reproduces a run.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator for `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform value in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform index in `[0, n)`; requires n > 0.
    pub fn below(&mut self, n: usize) -> usize {
        (((self.next_u64() >> 32) * n as u64) >> 32) as usize
    }
}

/// The argument of each slot (a vector's components share theirs).
fn slot_args(args: &[Arg]) -> Vec<&Arg> {
    args.iter()
        .flat_map(|a| std::iter::repeat_n(a, a.shape.len()))
        .collect()
}

/// The sample counts of the grid and the random rows: cheap ones, powers of two and not.
/// The costly counts (the default, 4,096 and 100,000) are edge cases, a few rows each.
const SAMPLE_COUNTS: [u32; 7] = [1, 2, 3, 5, 8, 13, 16];

/// The sample counts of `arg` inside its range, the cheap ones of [`SAMPLE_COUNTS`].
fn sample_counts(arg: &Arg) -> Vec<f64> {
    let (lo, hi) = arg.range();
    let v: Vec<f64> = SAMPLE_COUNTS
        .iter()
        .map(|n| f64::from(*n))
        .filter(|n| (lo..=hi).contains(n))
        .collect();
    if v.is_empty() {
        vec![lo]
    } else {
        v
    }
}

/// The values a grid takes along one slot, `k` of them where the domain is continuous.
fn grid_axis(arg: &Arg, k: usize) -> Vec<f64> {
    let (lo, hi) = arg.range();
    match arg.domain {
        Domain::Choice(names) => (0..names.len()).map(|i| i as f64).collect(),
        Domain::SampleCount => sample_counts(arg),
        Domain::Radiance if lo == 0.0 => {
            // 0, then log-spaced from 1e-4 to the top of the range.
            let mut v = vec![0.0];
            v.extend(
                (0..k - 1).map(|i| 1e-4 * (hi / 1e-4f64).powf(i as f64 / (k - 2).max(1) as f64)),
            );
            v
        }
        Domain::SampleIndex => (0..k)
            .map(|i| (lo + (hi - lo) * i as f64 / (k - 1) as f64).round())
            .collect(),
        _ => (0..k)
            .map(|i| lo + (hi - lo) * i as f64 / (k - 1) as f64)
            .collect(),
    }
}

/// Every combination of one value per slot, in row-major order.
fn cartesian(axes: &[Vec<f64>], mut emit: impl FnMut(&[f64])) {
    let mut index = vec![0usize; axes.len()];
    let mut row: Vec<f64> = axes.iter().map(|a| a[0]).collect();
    loop {
        emit(&row);
        let mut d = axes.len();
        loop {
            if d == 0 {
                return;
            }
            d -= 1;
            index[d] += 1;
            if index[d] < axes[d].len() {
                row[d] = axes[d][index[d]];
                break;
            }
            index[d] = 0;
            row[d] = axes[d][0];
        }
    }
}

/// A dense grid over the domain of every slot, of about `budget` points: the continuous
/// slots share the budget evenly (at least 2 values each), choices take every value, and a
/// sample count with a default keeps it.
pub fn grid(args: &[Arg], budget: usize) -> Batch {
    let grid = Grid::new(args, budget);
    grid.rows(args, 0, grid.len())
}

/// The axes of [`grid`], whose rows are made a range at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    axes: Vec<Vec<f64>>,
}

impl Grid {
    /// The grid of about `budget` points over `args`' domains.
    pub fn new(args: &[Arg], budget: usize) -> Grid {
        let slots = slot_args(args);
        let fixed = |a: &Arg| matches!(a.domain, Domain::Choice(_) | Domain::SampleCount);
        let fixed_points: usize = slots
            .iter()
            .filter(|a| fixed(a))
            .map(|a| grid_axis(a, 2).len())
            .product();
        let free = slots.iter().filter(|a| !fixed(a)).count() as i32;
        let k = if free == 0 {
            1
        } else {
            ((budget / fixed_points.max(1)) as f64)
                .powf(1.0 / free as f64)
                .floor()
                .max(2.0) as usize
        };
        // With more continuous slots than the budget affords two values each, the first
        // log2(budget) of them take two values and the rest sit at their range's midpoint.
        let per_point = (budget / fixed_points.max(1)).max(1);
        let varied = if k == 2 {
            (usize::BITS - 1 - per_point.leading_zeros()) as usize
        } else {
            usize::MAX
        };
        let mut free_seen = 0;
        let axes = slots
            .iter()
            .map(|a| {
                if fixed(a) {
                    return grid_axis(a, k);
                }
                free_seen += 1;
                if free_seen > varied {
                    let (lo, hi) = a.range();
                    vec![(lo + hi) / 2.0]
                } else {
                    grid_axis(a, k)
                }
            })
            .collect();
        Grid { axes }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(Vec::len).product()
    }

    /// True when the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Points `first..first + count` (row-major, the last slot fastest) as rows of `args`.
    pub fn rows(&self, args: &[Arg], first: usize, count: usize) -> Batch {
        let mut batch = Batch::new(args);
        let count = count.min(self.len().saturating_sub(first));
        if count == 0 {
            return batch;
        }
        // The mixed-radix digits of `first`, then an odometer.
        let mut index = vec![0usize; self.axes.len()];
        let mut rest = first;
        for (d, axis) in self.axes.iter().enumerate().rev() {
            index[d] = rest % axis.len();
            rest /= axis.len();
        }
        let mut row: Vec<f64> = self.axes.iter().zip(&index).map(|(a, i)| a[*i]).collect();
        for _ in 0..count {
            batch.push_slots(args, &row);
            for d in (0..self.axes.len()).rev() {
                index[d] += 1;
                if index[d] < self.axes[d].len() {
                    row[d] = self.axes[d][index[d]];
                    break;
                }
                index[d] = 0;
                row[d] = self.axes[d][0];
            }
        }
        batch
    }
}

/// Every combination of the arguments' in-domain edge cases (docs/SPEC.md's table, within the
/// domain); a vector argument takes each edge value in all its components.
pub fn edges(args: &[Arg]) -> Batch {
    let per_arg: Vec<Vec<f64>> = args.iter().map(Arg::edges).collect();
    let mut batch = Batch::new(args);
    let mut push = |values: &[f64]| {
        let slots: Vec<f64> = args
            .iter()
            .zip(values)
            .flat_map(|(a, v)| std::iter::repeat_n(*v, a.shape.len()))
            .collect();
        batch.push_slots(args, &slots);
    };
    let combinations: usize = per_arg.iter().map(Vec::len).product();
    if combinations <= MAX_EDGE_COMBINATIONS {
        cartesian(&per_arg, push);
    } else {
        // Too many arguments for every combination: each argument takes each of its edges
        // while the others sit at their first, middle and last edges.
        for pick in [0.0, 0.5, 1.0] {
            let base: Vec<f64> = per_arg
                .iter()
                .map(|e| e[((e.len() - 1) as f64 * pick) as usize])
                .collect();
            for (k, values) in per_arg.iter().enumerate() {
                for v in values {
                    let mut row = base.clone();
                    row[k] = *v;
                    push(&row);
                }
            }
        }
    }
    batch
}

/// The most edge-case combinations [`edges`] enumerates in full.
const MAX_EDGE_COMBINATIONS: usize = 1 << 16;

fn random_in(arg: &Arg, rng: &mut SplitMix64) -> f64 {
    let (lo, hi) = arg.range();
    match arg.domain {
        Domain::Choice(names) => rng.below(names.len()) as f64,
        Domain::SampleCount => {
            let counts = sample_counts(arg);
            counts[rng.below(counts.len())]
        }
        // Indices range over 2²⁴ unless narrowed, for reverseBits' high bits.
        Domain::SampleIndex if arg.narrowed.is_none() => rng.below(1 << 24) as f64,
        Domain::SampleIndex => lo + rng.below((hi - lo) as usize + 1) as f64,
        // Half uniform, half log-uniform down to 1e-6, so that both the toe and the
        // shoulder are covered.
        Domain::Radiance if lo == 0.0 && rng.below(2) == 0 => {
            1e-6 * (hi / 1e-6f64).powf(rng.next_f64())
        }
        _ => lo + (hi - lo) * rng.next_f64(),
    }
}

/// `count` seeded random points inside the range of every slot.
pub fn random(args: &[Arg], seed: u64, count: usize) -> Batch {
    RandomRows::new(seed).rows(args, count)
}

/// The stream of [`random`]'s points, made a batch at a time: `rows(n)` then `rows(m)` are
/// the first `n + m` rows of `random(seed, n + m)`.
#[derive(Clone, Debug)]
pub struct RandomRows {
    rng: SplitMix64,
}

impl RandomRows {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> RandomRows {
        RandomRows {
            rng: SplitMix64::new(seed),
        }
    }

    /// The next `count` rows.
    pub fn rows(&mut self, args: &[Arg], count: usize) -> Batch {
        let slots = slot_args(args);
        let mut batch = Batch::new(args);
        batch.reals.reserve(count * batch.real_slots);
        batch.uints.reserve(count * batch.uint_slots);
        let mut row = vec![0.0; slots.len()];
        for _ in 0..count {
            for (value, a) in row.iter_mut().zip(&slots) {
                *value = random_in(a, &mut self.rng);
            }
            batch.push_slots(args, &row);
        }
        batch
    }
}

/// The hostile table: each slot in turn takes every hostile value of its domain while the
/// others sit at in-domain edges, then `count` seeded rows drawn from the hostile values of
/// every slot at once. Sample counts stay at most 4096 so that a row stays cheap; 0 is among
/// them.
pub fn hostile(args: &[Arg], seed: u64, count: usize) -> Batch {
    let slots = slot_args(args);
    let pool = |a: &Arg| -> Vec<f64> {
        let mut v: Vec<f64> = a
            .domain
            .hostile()
            .iter()
            .copied()
            .chain(a.edges())
            .collect();
        if a.domain == Domain::SampleCount {
            v.retain(|x| *x <= 4096.0);
        }
        v
    };
    let mut batch = Batch::new(args);
    // The others sit at the lowest edge, at a generic interior point (five eighths of the
    // way along the range: not a degenerate value such as 0 or the α floor, at which a
    // wrong clamp of the varied slot may not show) and at the highest edge.
    let bases: Vec<Vec<f64>> = (0..3)
        .map(|b| {
            slots
                .iter()
                .map(|a| {
                    let e = a.edges();
                    let (lo, hi) = a.range();
                    match b {
                        1 if a.shape != Shape::Uint => lo + 0.625 * (hi - lo),
                        _ => e[(b * (e.len() - 1)) / 2].min(4096.0),
                    }
                })
                .collect()
        })
        .collect();
    for base in &bases {
        for (s, a) in slots.iter().enumerate() {
            for v in pool(a) {
                let mut row = base.clone();
                row[s] = v;
                batch.push_slots(args, &row);
            }
        }
    }
    let mut rng = SplitMix64::new(seed);
    for _ in 0..count {
        let row: Vec<f64> = slots
            .iter()
            .map(|a| {
                let p = pool(a);
                p[rng.below(p.len())]
            })
            .collect();
        batch.push_slots(args, &row);
    }
    batch
}

/// What a row of inputs is owed by an `f32` implementation of a function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owed {
    /// A result within the function's tolerance of the `f64` reference.
    Tolerance,
    /// A finite result (where the reference is finite), of any accuracy: the row is
    /// ill-conditioned in `f32` whatever the code. A vector argument whose squared length
    /// passes `f32::MAX` (components past about 1.8e19) or falls below the smallest normal
    /// `f32` without being 0 (a length under about 1.1e-19), which the `f64` reference
    /// normalises and no `f32` code can; or a point of the unit square past its measured range
    /// (ξ ≥ 0.999, clamped to 1), where GGX's visible-normal half vector is the direction of
    /// a vanishing vector.
    Finite,
    /// Nothing: an input is NaN or infinite in `f32`, which WGSL lets an implementation
    /// assume never happens (WGSL §15.7.2).
    Nothing,
}

/// What the row `reals` (the real slots of `args`, in order) is owed.
pub fn owed(args: &[Arg], reals: &[f64]) -> Owed {
    if !reals.iter().all(|x| (*x as f32).is_finite()) {
        return Owed::Nothing;
    }
    let mut at = 0;
    for a in args.iter().filter(|a| a.shape != Shape::Uint) {
        let v = &reals[at..at + a.shape.len()];
        at += v.len();
        let squared: f64 = v.iter().map(|x| x * x).sum();
        let past_unit_square =
            a.domain == Domain::UnitInterval && v.iter().any(|x| *x > a.domain.range().1);
        let squared_leaves_f32 = squared > f64::from(f32::MAX)
            || (squared > 0.0 && squared < f64::from(f32::MIN_POSITIVE));
        if (v.len() > 1 && squared_leaves_f32) || past_unit_square {
            return Owed::Finite;
        }
    }
    Owed::Tolerance
}

mod plan;
pub use plan::*;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue::find;

    /// The grid's rows, a range at a time, are the rows of every combination of its axes.
    #[test]
    fn grid_ranges_are_the_cartesian_product_in_order() {
        for name in [
            "d_ggx",
            "sh9_irradiance",
            "dfg",
            "hammersley",
            "perturb_normal",
        ] {
            let args = find(name).unwrap().args;
            let grid = Grid::new(args, 5000);
            let mut whole = Batch::new(args);
            cartesian(&grid.axes, |row| whole.push_slots(args, row));
            assert_eq!(grid.len(), whole.len(), "{name}");
            let mut pieces = Batch::new(args);
            let mut first = 0;
            for n in [1, 7, 333, 1024, usize::MAX] {
                let part = grid.rows(args, first, n);
                first += part.len();
                pieces.extend(&part);
            }
            assert_eq!(pieces, whole, "{name}");
        }
    }
}
