//! Known defects of GPU drivers that make a catalogue function's results wrong on some
//! inputs: each with its explanation, the rows it affects, and the smallest shader that shows
//! it. The harness leaves the affected rows out of every verdict and reports them by the
//! defect's name; `cli/tests/defects.rs` runs each reproducer and fails when the defect is gone.

use crate::ibl::DFG_SUM_BLOCK;

/// A driver defect that the harness knows about.
#[derive(Clone, Copy, Debug)]
pub struct KnownDefect {
    /// Its name in reports.
    pub name: &'static str,
    /// A part of the adapter's name that identifies the driver (`llvmpipe`: lavapipe).
    pub adapter: &'static str,
    /// The catalogue functions whose rows it affects.
    pub functions: &'static [&'static str],
    /// What goes wrong, and where.
    pub explanation: &'static str,
    /// Whether the defect affects the call of `function` on this row (reals, integers).
    pub affects: fn(&[f64], &[u32]) -> bool,
    /// The smallest shader that shows it: a compute entry point `main` writing
    /// `out[0]` (what the driver computes) and `out[1]` (what WGSL says), with
    /// `@group(0) @binding(0) var<storage, read_write> out: array<f32>`.
    pub reproducer: &'static str,
}

/// The loop iterations of one `dfg` or `sheen_albedo` call (its sample count is its last
/// integer argument): one per sample, one per block of the summation.
fn sampling_loop_iterations(_reals: &[f64], uints: &[u32]) -> u64 {
    let n = u64::from(uints.last().copied().unwrap_or(1).max(1));
    n + n.div_ceil(u64::from(DFG_SUM_BLOCK)) + 1
}

/// lavapipe's limit on loop iterations per invocation.
pub const LLVMPIPE_LOOP_LIMIT: u64 = 65_535;

/// Every known defect.
pub static KNOWN_DEFECTS: &[KnownDefect] = &[KnownDefect {
    name: "llvmpipe-loop-limit",
    adapter: "llvmpipe",
    functions: &["dfg", "sheen_albedo"],
    explanation: "Mesa's llvmpipe (lavapipe) ends every loop of an invocation once the \
        invocation has run 65,535 loop iterations in all (gallivm's \
        LP_MAX_TGSI_LOOP_ITERATIONS, a guard against endless loops shared by every loop of \
        the shader), so a dfg or sheen_albedo call of 65,280 samples or more sums only the \
        first ones. Neither naga nor refshade's WGSL is at fault: the SPIR-V loops are plain, and \
        the same call is right on other Vulkan drivers.",
    affects: |reals, uints| sampling_loop_iterations(reals, uints) > LLVMPIPE_LOOP_LIMIT,
    reproducer: "@group(0) @binding(0) var<storage, read_write> out: array<f32>;
@compute @workgroup_size(1)
fn main() {
    // Two loops of 40,000 iterations each: 80,000 in all, past the limit of 65,535.
    var first = 0.0;
    for (var i = 0u; i < 40000u; i++) { first += 1.0; }
    var second = 0.0;
    for (var i = 0u; i < 40000u; i++) { second += 1.0; }
    out[0] = first + second;
    out[1] = 80000.0;
}
",
}];

/// The known defects of an adapter (by its name) for a function.
pub fn defects_for(adapter: &str, function: &str) -> Vec<&'static KnownDefect> {
    KNOWN_DEFECTS
        .iter()
        .filter(|d| d.functions.contains(&function) && adapter.contains(d.adapter))
        .collect()
}
