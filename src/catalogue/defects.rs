//! Known defects of GPU drivers that make a catalogue function's results wrong on some
//! inputs: each with its explanation, the rows it affects, and the smallest shader that shows
//! it. The harness leaves the affected rows out of every verdict and reports them by the
//! defect's name; `cli/tests/defects.rs` runs each reproducer and fails when the defect is gone.
//! A defect that refshade's own WGSL works around affects no catalogue function, and is kept
//! for users' shaders and for that test.

use crate::ibl::DFG_SUM_BLOCK;

/// An adapter as wgpu names it: what a known defect is matched against.
#[derive(Clone, Copy, Debug)]
pub struct AdapterId<'a> {
    /// The adapter's name (`llvmpipe (LLVM 15.0.6, 256 bits)`).
    pub name: &'a str,
    /// wgpu's backend, as `Debug` prints it (`Vulkan`, `Gl`).
    pub backend: &'a str,
    /// The driver and its version (`4.5 (Core Profile) Mesa 22.3.6`).
    pub driver: &'a str,
}

/// Which adapters a defect shows on: all three must match; an empty part matches any.
#[derive(Clone, Copy, Debug)]
pub struct Drivers {
    /// A part of the adapter's name (`llvmpipe`: Mesa's CPU rasteriser, Vulkan or GL).
    pub name: &'static str,
    /// The backend exactly (`Gl`), or empty.
    pub backend: &'static str,
    /// A part of the driver string (`Mesa`).
    pub driver: &'static str,
}

impl Drivers {
    /// Whether `adapter` is one of these.
    pub fn contain(&self, adapter: AdapterId<'_>) -> bool {
        adapter.name.contains(self.name)
            && (self.backend.is_empty() || adapter.backend == self.backend)
            && adapter.driver.contains(self.driver)
    }
}

/// A driver defect that the harness knows about.
#[derive(Clone, Copy, Debug)]
pub struct KnownDefect {
    /// Its name in reports.
    pub name: &'static str,
    /// The adapters it shows on.
    pub drivers: Drivers,
    /// The catalogue functions whose rows it affects (none where refshade's WGSL avoids it).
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
pub static KNOWN_DEFECTS: &[KnownDefect] = &[
    KnownDefect {
        name: "llvmpipe-loop-limit",
        drivers: Drivers {
            name: "llvmpipe",
            backend: "",
            driver: "",
        },
        functions: &["dfg", "sheen_albedo"],
        explanation: "Mesa's llvmpipe (lavapipe, and llvmpipe through GL) ends every loop of \
            an invocation once the invocation has run 65,535 loop iterations in all \
            (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS, a guard against endless loops shared by \
            every loop of the shader), so a dfg or sheen_albedo call of 65,280 samples or more \
            sums only the first ones. Neither naga nor refshade's WGSL is at fault: the SPIR-V \
            loops are plain, and the same call is right on other Vulkan drivers.",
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
    },
    KnownDefect {
        name: "mesa-glsl-pow-scalar-exponent",
        drivers: Drivers {
            name: "",
            backend: "Gl",
            driver: "Mesa",
        },
        functions: &[],
        explanation: "Mesa's GLSL compiler (its GLSL IR algebraic pass) rewrites \
            exp2(y * log2(x)) into pow(x, y) without splatting a scalar y to x's vector type, \
            and its constant folding of that pow then takes y's components 1 to 3, which a \
            scalar lacks, as 0: with constant arguments, exp2(2.0 * log2(vec3(0.2, 0.5, 0.7))) \
            returns (0.04, 1, 1). naga's GLSL is plain (the same expression), naga's own \
            constant evaluation and the run-time path give (0.04, 0.25, 0.49), and Vulkan \
            through the same Mesa is right. refshade's volume_attenuation splats its exponent \
            (vec3(y) * log2(x)), which the rewrite leaves correct; a shader of yours that \
            writes a scalar times a vector log2 inside exp2 meets it on Mesa's GL drivers \
            whenever the compiler sees constant arguments.",
        affects: |_, _| false,
        reproducer: "@group(0) @binding(0) var<storage, read_write> out: array<f32>;
fn square(c: vec3<f32>) -> vec3<f32> {
    // A scalar exponent times a vector log2: the form Mesa's GLSL compiler folds wrongly.
    return exp2(2.0 * log2(c));
}
@compute @workgroup_size(1)
fn main() {
    let s = square(vec3<f32>(0.2, 0.5, 0.7));
    // 1 when every component is within 1e-5 of its square (0.04, 0.25, 0.49), else 0.
    out[0] = select(0.0, 1.0, all(abs(s - vec3<f32>(0.04, 0.25, 0.49)) < vec3<f32>(1e-5)));
    out[1] = 1.0;
}
",
    },
];

/// The known defects of an adapter for a function.
pub fn defects_for(adapter: AdapterId<'_>, function: &str) -> Vec<&'static KnownDefect> {
    KNOWN_DEFECTS
        .iter()
        .filter(|d| d.functions.contains(&function) && d.drivers.contain(adapter))
        .collect()
}
