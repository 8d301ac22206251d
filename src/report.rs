//! What the parity harness reports of one function: the error of each path against the `f64`
//! reference, built on [`crate::measure`]'s statistics, and the CPU column, which needs no
//! adapter.

use crate::catalogue::{Entry, Tolerance};
use crate::inputs::Batch;
use crate::inputs::{stream_inputs, Plan};
use crate::measure::{evaluate, Stats};

/// Largest error between two sets of results, in the terms of [`crate::measure`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorReport {
    /// Largest absolute error.
    pub max_abs: f64,
    /// Largest relative error over components with a nonzero reference.
    pub max_rel: f64,
    /// Largest error in ULPs of `f32`, over finite components the absolute bound does not
    /// admit.
    pub max_ulp: f64,
    /// Median of the rows' ULP errors (finite rows).
    pub p50_ulp: f64,
    /// 99th percentile of the rows' ULP errors.
    pub p99_ulp: f64,
    /// 99.9th percentile of the rows' ULP errors.
    pub p999_ulp: f64,
    /// Mean signed error as a share of the bound, each component clipped to ±1
    /// ([`crate::measure::Stats::bias`]).
    pub bias: f64,
    /// Share of results bit-identical to the CPU `f32` evaluation, when there is one.
    pub bit_identical: Option<f64>,
    /// The input row (reals, then integers) of the largest finite error.
    pub worst_input: Vec<f64>,
    /// Rows with a finite result outside the tolerance.
    pub failures: usize,
    /// Rows whose result is non-finite where the reference is finite (or the reverse).
    pub nonfinite: usize,
    /// The input row of the first of them.
    pub nonfinite_input: Vec<f64>,
    /// Rows compared.
    pub count: usize,
}

impl ErrorReport {
    /// Whether every row was finite where the reference is, and within the tolerance.
    pub fn pass(&self) -> bool {
        self.failures == 0 && self.nonfinite == 0
    }
}

/// An [`ErrorReport`] built a chunk of rows at a time: its memory does not grow with the rows.
/// A large chunk is tallied on every core, each keeping its own share, merged at the end.
#[derive(Clone, Debug)]
pub(crate) struct Tally {
    parts: Vec<Part>,
}

/// One core's share of a [`Tally`].
#[derive(Clone, Debug)]
struct Part {
    stats: Stats,
    components: usize,
    tolerance: Tolerance,
    widened: Vec<f64>,
    worst_input: Vec<f64>,
    nonfinite_input: Vec<f64>,
    identical: Option<usize>,
}

/// Rows below which a chunk is tallied on one core.
const PARALLEL_ROWS: usize = 1 << 14;

impl Tally {
    /// An empty tally of results of `components` components against `tolerance`.
    pub(crate) fn new(components: usize, tolerance: Tolerance) -> Tally {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let part = Part {
            stats: Stats::default(),
            components,
            tolerance,
            widened: vec![0.0; components],
            worst_input: Vec::new(),
            nonfinite_input: Vec::new(),
            identical: None,
        };
        Tally {
            parts: vec![part; threads.max(1)],
        }
    }

    /// Adds the rows `rows` of `batch` (whose row 0 is row `first` of the whole run):
    /// `values` holds their results, one row per entry of `rows`; `reference` and `cpu_f32`
    /// hold every row of `batch`.
    pub(crate) fn add(
        &mut self,
        batch: &Batch,
        first: usize,
        rows: &[usize],
        values: &[f32],
        reference: &[f64],
        cpu_f32: Option<&[f32]>,
    ) {
        let chunk = Chunk {
            batch,
            first,
            rows,
            values,
            reference,
            cpu_f32,
        };
        if rows.len() < PARALLEL_ROWS || self.parts.len() == 1 {
            self.parts[0].add(&chunk);
            return;
        }
        let os = self.parts[0].components;
        let share = rows.len().div_ceil(self.parts.len());
        std::thread::scope(|scope| {
            for (k, part) in self.parts.iter_mut().enumerate() {
                let (lo, hi) = (
                    (k * share).min(rows.len()),
                    ((k + 1) * share).min(rows.len()),
                );
                let slice = Chunk {
                    rows: &rows[lo..hi],
                    values: &values[lo * os..hi * os],
                    ..chunk
                };
                scope.spawn(move || part.add(&slice));
            }
        });
    }

    /// Rows added so far.
    pub(crate) fn count(&self) -> usize {
        self.parts.iter().map(|p| p.stats.count).sum()
    }

    /// The report of every row added.
    pub(crate) fn finish(self) -> ErrorReport {
        let mut parts = self.parts.into_iter();
        let mut whole = parts.next().expect("a tally has a part");
        for part in parts {
            whole.merge(part);
        }
        whole.finish()
    }
}

/// Rows of a chunk to tally ([`Tally::add`]'s arguments).
#[derive(Clone, Copy)]
struct Chunk<'a> {
    batch: &'a Batch,
    first: usize,
    rows: &'a [usize],
    values: &'a [f32],
    reference: &'a [f64],
    cpu_f32: Option<&'a [f32]>,
}

impl Part {
    fn add(&mut self, chunk: &Chunk<'_>) {
        let Chunk {
            batch,
            first,
            rows,
            values,
            reference,
            cpu_f32,
        } = *chunk;
        let os = self.components;
        let (worst, nonfinite) = (self.stats.worst_row, self.stats.first_nonfinite);
        for (k, &row) in rows.iter().enumerate() {
            let got = &values[k * os..(k + 1) * os];
            for (w, v) in self.widened.iter_mut().zip(got) {
                *w = f64::from(*v);
            }
            let want = &reference[row * os..(row + 1) * os];
            self.stats
                .add(first + row, &self.widened, want, &self.tolerance);
            if let Some(cpu) = cpu_f32 {
                let cpu = &cpu[row * os..(row + 1) * os];
                let same = cpu.iter().zip(got).all(|(a, b)| a.to_bits() == b.to_bits());
                *self.identical.get_or_insert(0) += same as usize;
            }
        }
        let input = |row: usize| -> Vec<f64> {
            let (reals, uints) = batch.row(row - first);
            reals
                .iter()
                .copied()
                .chain(uints.iter().map(|u| f64::from(*u)))
                .collect()
        };
        if self.stats.worst_row != worst {
            self.worst_input = self.stats.worst_row.map_or_else(Vec::new, input);
        }
        if self.stats.first_nonfinite != nonfinite {
            self.nonfinite_input = self.stats.first_nonfinite.map_or_else(Vec::new, input);
        }
    }

    /// Takes in `other`'s rows, keeping the inputs of the merged worst and first non-finite
    /// rows.
    fn merge(&mut self, other: Part) {
        let (worst, nonfinite) = (self.stats.worst_row, self.stats.first_nonfinite);
        self.stats.merge(&other.stats);
        if self.stats.worst_row != worst {
            self.worst_input = other.worst_input;
        }
        if self.stats.first_nonfinite != nonfinite {
            self.nonfinite_input = other.nonfinite_input;
        }
        if let Some(n) = other.identical {
            *self.identical.get_or_insert(0) += n;
        }
    }

    fn finish(self) -> ErrorReport {
        let stats = self.stats;
        let [p50_ulp, p99_ulp, p999_ulp] = stats.percentiles([0.5, 0.99, 0.999]);
        ErrorReport {
            max_abs: stats.max_abs,
            max_rel: stats.max_rel,
            max_ulp: stats.max_ulp_beyond_abs,
            p50_ulp,
            p99_ulp,
            p999_ulp,
            bias: stats.bias(),
            bit_identical: self
                .identical
                .filter(|_| stats.count > 0)
                .map(|n| n as f64 / stats.count as f64),
            worst_input: self.worst_input,
            failures: stats.failures,
            nonfinite: stats.nonfinite,
            nonfinite_input: self.nonfinite_input,
            count: stats.count,
        }
    }
}

/// How long the GPU took for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timing {
    /// Shader compilation and pipeline creation, seconds.
    pub build_s: f64,
    /// Upload, dispatch and read-back of every row, seconds.
    pub run_s: f64,
    /// The `f64` reference (and the CPU `f32` column, for a catalogue entry), seconds.
    pub reference_s: f64,
}

/// One verdict of a check: which inputs or path, and whether it passed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The compute path's finite results in the domain, within the tolerance.
    Accuracy,
    /// The mean signed error over the domain, as a share of the tolerance, within
    /// [`Tolerance::bias`]: no systematic shift hides inside the bound.
    Bias,
    /// No non-finite result in the domain (or at its edges) where the reference is finite.
    Finite,
    /// The edge cases, within the tolerance.
    Edges,
    /// The same inputs spelled as WGSL literals (constant evaluation), within the tolerance.
    Literal,
    /// The fragment-stage path, within the tolerance.
    Fragment,
    /// The hostile table's finite inputs against the reference, which clamps them.
    Hostile,
    /// The CPU `f32` evaluation (a catalogue entry without an adapter).
    CpuF32,
    /// Every row's conformant interval (whatever a conformant implementation may return)
    /// within the tolerance, in the `conformant` model.
    Conformant,
}

impl Verdict {
    /// The verdict's name in the table and the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Accuracy => "accuracy",
            Verdict::Bias => "bias",
            Verdict::Finite => "finite",
            Verdict::Edges => "edges",
            Verdict::Literal => "literal",
            Verdict::Fragment => "fragment",
            Verdict::Hostile => "hostile",
            Verdict::CpuF32 => "cpu_f32",
            Verdict::Conformant => "conformant",
        }
    }
}

/// What the `conformant` model says of a function over the domain rows and edges: each
/// row's interval (what any conformant implementation may return) against the tolerance.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConformantReport {
    /// Each row's value farthest from the reference in its interval, against the tolerance
    /// (a row that may be anything counts as non-finite): `max_ulp` is the widest reach of a
    /// conformant implementation over the rows, the bound this function could be derived.
    pub errors: ErrorReport,
    /// Rows whose whole interval is within the tolerance: they pass on every conformant GPU.
    pub every: usize,
    /// Rows whose exact result passes but whose interval crosses the tolerance: some
    /// conformant GPU may fail them.
    pub may_fail: usize,
    /// Rows whose exact result is already out of the tolerance: they fail on an ideal `f32`
    /// machine.
    pub fails: usize,
    /// Rows whose exact result lies outside its conformant interval: a fault of the
    /// evaluator, never expected.
    pub exact_outside: usize,
    /// Rows whose paths ran past [`crate::limits::CONFORMANT_LOOP_BUDGET`], left out of the
    /// classes.
    pub past_budget: usize,
    /// The worst row's interval, each component's lowest and highest value.
    pub worst_bounds: Vec<(f32, f32)>,
    /// The operation whose allowance decides the worst row (or that made it anything).
    pub worst_blame: Option<String>,
    /// The operations deciding the rows that may fail, with their rows, most first.
    pub blamed: Vec<(String, usize)>,
}

/// The hostile table against the reference.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HostileReport {
    /// The rows with finite inputs, against the `f64` reference (whose clamps define the
    /// result of an out-of-domain input).
    pub errors: ErrorReport,
    /// Rows not compared: owed nothing ([`crate::inputs::Owed::Nothing`], a NaN or infinite
    /// input).
    pub exempt: usize,
    /// Rows whose accuracy is not compared: owed a finite result alone
    /// ([`crate::inputs::Owed::Finite`], ill-conditioned in `f32` whatever the code).
    pub exempt_ill_conditioned: usize,
    /// Of those, the rows whose result is NaN or infinite where the reference is finite:
    /// accuracy is not owed there, a finite result is.
    pub ill_conditioned_nonfinite: usize,
    /// The input row of the first of them.
    pub ill_conditioned_nonfinite_input: Vec<f64>,
    /// Whether the verdict counts towards the overall pass ([`HostilePolicy::Fail`]).
    ///
    /// [`HostilePolicy::Fail`]: crate::inputs::HostilePolicy::Fail
    pub counts: bool,
}

/// Rows a known defect of the adapter makes wrong, left out of every verdict.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DefectRows {
    /// The defect's name (see [`crate::catalogue::KNOWN_DEFECTS`]).
    pub name: &'static str,
    /// Rows left out.
    pub rows: usize,
}

/// The harness's results for one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FunctionReport {
    /// The function.
    pub name: String,
    /// Input rows measured (domain and edges; the hostile table comes on top).
    pub count: usize,
    /// The bound the GPU paths are held to (the CPU `f32` column is held to the catalogue's
    /// `tolerance`).
    pub tolerance: Tolerance,
    /// Every verdict that counts passed ([`FunctionReport::verdicts`]).
    pub pass: bool,
    /// The compute path against the `f64` reference over the domain rows; `None` without
    /// an adapter.
    pub gpu: Option<ErrorReport>,
    /// The compute path over the edge cases.
    pub edges: Option<ErrorReport>,
    /// Arguments as WGSL literals against the reference; `None` without an adapter.
    pub literal: Option<ErrorReport>,
    /// The fragment-stage path against the reference, where it was run.
    pub fragment: Option<ErrorReport>,
    /// The CPU `f32` evaluation against the reference (domain and edges); `None` for a
    /// user's function.
    pub cpu_f32: Option<ErrorReport>,
    /// The hostile table, where it was run on an adapter.
    pub hostile: Option<HostileReport>,
    /// Rows left out because of a known defect of this adapter.
    pub defects: Vec<DefectRows>,
    /// The `conformant` model's intervals over the domain and edges, where it was run.
    pub conformant: Option<ConformantReport>,
    /// GPU and reference time.
    pub timing: Timing,
}

impl FunctionReport {
    /// Every verdict that was measured: whether it passed, and whether it counts towards
    /// [`FunctionReport::pass`] (all do but a hostile verdict under the `report` policy).
    pub fn verdicts(&self) -> Vec<(Verdict, bool, bool)> {
        let mut v = Vec::new();
        if let Some(g) = &self.gpu {
            v.push((Verdict::Accuracy, g.failures == 0, true));
            let bias = g.bias.abs() <= self.tolerance.bias();
            v.push((Verdict::Bias, bias, true));
            let edges_nonfinite = self.edges.as_ref().map_or(0, |e| e.nonfinite);
            v.push((Verdict::Finite, g.nonfinite + edges_nonfinite == 0, true));
        }
        if let Some(e) = &self.edges {
            v.push((Verdict::Edges, e.failures == 0, true));
        }
        for (kind, path) in [
            (Verdict::Literal, &self.literal),
            (Verdict::Fragment, &self.fragment),
        ] {
            if let Some(p) = path {
                v.push((kind, p.pass(), true));
            }
        }
        if let Some(c) = &self.conformant {
            v.push((Verdict::Conformant, c.may_fail == 0 && c.fails == 0, true));
        }
        if let Some(h) = &self.hostile {
            let pass = h.errors.pass() && h.ill_conditioned_nonfinite == 0;
            v.push((Verdict::Hostile, pass, h.counts));
        }
        if self.gpu.is_none() {
            if let Some(c) = &self.cpu_f32 {
                v.push((Verdict::CpuF32, c.pass(), true));
            }
        }
        v
    }

    /// Sets [`FunctionReport::pass`] from the verdicts.
    pub fn settle(&mut self) {
        self.pass = self
            .verdicts()
            .iter()
            .all(|(_, pass, counts)| *pass || !counts);
    }
}

/// A report with the CPU column alone (what `refshade check` shows without an adapter).
pub fn cpu_report(entry: &Entry, batch: &Batch, reference: &[f64], cpu: &[f32]) -> FunctionReport {
    let all: Vec<usize> = (0..batch.len()).collect();
    let mut tally = Tally::new(entry.output.len(), entry.tolerance);
    tally.add(batch, 0, &all, cpu, reference, None);
    cpu_column(entry, tally)
}

/// [`cpu_report`] over a plan's domain rows and edge cases, made and measured a chunk of
/// [`check_chunk_rows`] rows at a time, so that memory does not grow with `plan.count`.
pub fn cpu_check(entry: &Entry, plan: &Plan) -> FunctionReport {
    let mut streamed = stream_inputs(entry.args, plan);
    let mut tally = Tally::new(entry.output.len(), entry.tolerance);
    let chunk_rows = check_chunk_rows(entry.real_slots(), entry.uint_slots(), entry.output.len());
    let mut add = |first: usize, batch: &Batch| {
        let (reference, cpu) = evaluate(entry, batch);
        let all: Vec<usize> = (0..batch.len()).collect();
        tally.add(batch, first, &all, &cpu, &reference, None);
    };
    while let Some((first, chunk)) = streamed.domain.next_chunk(chunk_rows) {
        add(first, &chunk);
    }
    add(streamed.domain.len(), &streamed.edges);
    cpu_column(entry, tally)
}

pub use crate::limits::CHECK_CHUNK_VALUES as CHUNK_VALUES;

/// Rows in a chunk of a streamed check of a function with these slots and components: at
/// most [`CHUNK_VALUES`] values, and at most 2¹⁸ rows (a GPU dispatch's).
pub fn check_chunk_rows(real_slots: usize, uint_slots: usize, components: usize) -> usize {
    let per_row = real_slots + uint_slots + 3 * components;
    (CHUNK_VALUES / per_row.max(1)).clamp(1, 1 << 18)
}

fn cpu_column(entry: &Entry, tally: Tally) -> FunctionReport {
    let mut report = FunctionReport {
        name: entry.name.to_string(),
        count: tally.count(),
        tolerance: entry.tolerance,
        cpu_f32: Some(tally.finish()),
        ..FunctionReport::default()
    };
    report.settle();
    report
}

/// What the adapter says of itself.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct AdapterReport {
    /// The adapter's name (lavapipe: `llvmpipe (LLVM …)`).
    pub name: String,
    /// `Vulkan`, `Gl`, `Metal` or `Dx12`.
    pub backend: String,
    /// The driver and its version.
    pub driver: String,
}

impl AdapterReport {
    /// The adapter as known defects are matched against it.
    pub fn id(&self) -> crate::catalogue::AdapterId<'_> {
        crate::catalogue::AdapterId {
            name: &self.name,
            backend: &self.backend,
            driver: &self.driver,
        }
    }
}
