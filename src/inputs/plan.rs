//! What a check runs: its plan (how many inputs, from which seed, the hostile table's
//! policy), the inputs it makes by verdict, and the domain rows streamed a chunk at a time.

use super::{edges, hostile, Batch, Grid, RandomRows};
use crate::catalogue::Arg;

/// What to do with the hostile table's verdict.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HostilePolicy {
    /// Do not run it.
    Skip,
    /// Run it and report its verdict, which does not count towards the overall pass.
    #[default]
    Report,
    /// Run it, and fail the check when its verdict fails.
    Fail,
}

impl HostilePolicy {
    /// Every policy, as the command line names them.
    pub const NAMES: [&'static str; 3] = ["skip", "report", "fail"];

    /// The policy of a `--hostile` word.
    pub fn from_name(name: &str) -> Option<HostilePolicy> {
        match name {
            "skip" => Some(HostilePolicy::Skip),
            "report" => Some(HostilePolicy::Report),
            "fail" => Some(HostilePolicy::Fail),
            _ => None,
        }
    }
}

/// What to run: how many inputs, from which seed, on which stages.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Input rows per function (grid, edges and random; the hostile table comes on top).
    pub count: usize,
    /// Seed of the random inputs.
    pub seed: u64,
    /// Also run the fragment-stage path.
    pub fragment: bool,
    /// Whether the hostile table runs, and whether its verdict counts.
    pub hostile: HostilePolicy,
}

impl Default for Plan {
    fn default() -> Self {
        Plan {
            count: 1_000_000,
            seed: 0x5EED,
            fragment: false,
            hostile: HostilePolicy::Report,
        }
    }
}

/// The inputs of a plan, by verdict.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Planned {
    /// A grid over a quarter of the rows and seeded random rows for the rest, all inside the
    /// arguments' ranges: the accuracy verdict's inputs.
    pub domain: Batch,
    /// Every combination of the in-range edge cases (or a cover of them when there are
    /// too many).
    pub edges: Batch,
    /// The hostile table: out-of-domain and non-finite values, and the limits of `f32`.
    pub hostile: Batch,
}

impl Planned {
    /// The domain rows, then the edge cases, in one batch.
    pub fn domain_and_edges(&self) -> Batch {
        let mut b = self.domain.clone();
        b.extend(&self.edges);
        b
    }
}

/// The inputs of a plan: a grid over a quarter of the rows, seeded random rows for the rest
/// of `count` after the edge cases, the edge cases, and the hostile table. It holds every
/// row; [`stream_inputs`] makes the domain rows a chunk at a time.
pub fn plan_inputs(args: &[Arg], plan: &Plan) -> Planned {
    let mut streamed = stream_inputs(args, plan);
    let mut domain = Batch::new(args);
    while let Some((_, chunk)) = streamed.domain.next_chunk(CHUNK_ROWS) {
        domain.extend(&chunk);
    }
    Planned {
        domain,
        edges: streamed.edges,
        hostile: streamed.hostile,
    }
}

/// Rows [`plan_inputs`] makes at a time.
const CHUNK_ROWS: usize = 1 << 16;

/// The inputs of a plan with the domain rows to come a chunk at a time, so that memory does
/// not grow with the count: the same rows as [`plan_inputs`], in the same order.
#[derive(Clone, Debug)]
pub struct Streamed<'a> {
    /// The domain rows, to come.
    pub domain: DomainRows<'a>,
    /// Every combination of the in-range edge cases (as [`Planned::edges`]).
    pub edges: Batch,
    /// The hostile table (as [`Planned::hostile`]; empty under [`HostilePolicy::Skip`]).
    pub hostile: Batch,
}

/// The domain rows of a plan: the grid's points, then the seeded random rows.
#[derive(Clone, Debug)]
pub struct DomainRows<'a> {
    args: &'a [Arg],
    grid: Grid,
    random: RandomRows,
    len: usize,
    at: usize,
}

impl DomainRows<'_> {
    /// Rows in all, made and to come.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the plan has no domain rows.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The next chunk of at most `max_rows` rows (at least one), with the index of its first
    /// row; `None` after the last.
    pub fn next_chunk(&mut self, max_rows: usize) -> Option<(usize, Batch)> {
        let first = self.at;
        let n = max_rows.max(1).min(self.len - first);
        if n == 0 {
            return None;
        }
        let on_grid = n.min(self.grid.len().saturating_sub(first));
        let mut chunk = self.grid.rows(self.args, first, on_grid);
        if on_grid < n {
            chunk.extend(&self.random.rows(self.args, n - on_grid));
        }
        self.at += n;
        Some((first, chunk))
    }
}

/// The inputs of a plan, the domain rows to come ([`Streamed`]).
pub fn stream_inputs<'a>(args: &'a [Arg], plan: &Plan) -> Streamed<'a> {
    let edges = edges(args);
    let grid = Grid::new(args, plan.count / 4);
    let rest = plan.count.saturating_sub(grid.len() + edges.len());
    let hostile = if plan.hostile == HostilePolicy::Skip {
        Batch::new(args)
    } else {
        hostile(args, plan.seed ^ 0xBAD, 2000)
    };
    Streamed {
        domain: DomainRows {
            args,
            len: grid.len() + rest,
            grid,
            random: RandomRows::new(plan.seed),
            at: 0,
        },
        edges,
        hostile,
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use crate::catalogue::find;

    /// Chunks of the domain, of any size, are the rows a plan holds whole, in order.
    #[test]
    fn streamed_chunks_are_the_planned_domain() {
        let plan = Plan {
            count: 30_000,
            ..Plan::default()
        };
        for name in ["d_ggx", "sh9_irradiance", "hammersley"] {
            let args = find(name).unwrap().args;
            let grid = Grid::new(args, plan.count / 4);
            let edges = edges(args);
            let mut whole = grid.rows(args, 0, grid.len());
            whole.extend(&random(
                args,
                plan.seed,
                plan.count - grid.len() - edges.len(),
            ));
            for max_rows in [1000, 4097, 1 << 20] {
                let mut s = stream_inputs(args, &plan);
                assert_eq!(s.domain.len(), whole.len());
                let mut got = Batch::new(args);
                while let Some((first, chunk)) = s.domain.next_chunk(max_rows) {
                    assert_eq!(first, got.len());
                    assert!(chunk.len() <= max_rows);
                    got.extend(&chunk);
                }
                assert_eq!(got, whole, "{name} in chunks of {max_rows}");
                assert_eq!(s.edges, edges);
            }
        }
    }
}
