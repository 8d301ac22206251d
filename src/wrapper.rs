//! The WGSL wrappers of the parity harness, as plain text: from a function's signature
//! alone, a compute shader that calls it once per input row read from storage buffers, a
//! literal wrapper that spells rows as WGSL literals (so that the compiler's constant
//! evaluation meets the run-time path), and a fragment shader over a full-screen triangle.
//!
//! Nothing here needs an adapter, so the wrappers are tested (validated by naga) without one;
//! [`crate::gpu`] runs them. The wrappers bind bindings 0 to 3 of [`Signature::group`] (0 for
//! the catalogue; for a user's shader, the first group its source leaves free) and name their
//! own items with the reserved prefix [`HARNESS_PREFIX`]: a shader under test must use
//! neither.

use crate::catalogue::{Arg, Entry, Shape};
use crate::inputs::Batch;

/// The prefix of every name the harness adds to a shader; a shader under test must not
/// declare a name that starts with it.
pub const HARNESS_PREFIX: &str = "refshade_harness_";

/// The signature of a WGSL function under test.
#[derive(Clone, Debug, PartialEq)]
pub struct Signature {
    /// The function's name in the WGSL source.
    pub name: String,
    /// Its arguments, in order, with their domains (inputs are drawn from them).
    pub args: Vec<Arg>,
    /// Its result type.
    pub output: Shape,
    /// The bind group of the harness's own bindings (0 to 3), one the source does not use.
    pub group: u32,
}

impl Signature {
    /// A signature whose harness bindings are in group 0.
    pub fn new(name: impl Into<String>, args: Vec<Arg>, output: Shape) -> Signature {
        Signature {
            name: name.into(),
            args,
            output,
            group: 0,
        }
    }

    /// The signature of a catalogue entry.
    pub fn of(entry: &Entry) -> Signature {
        Signature::new(entry.name, entry.args.to_vec(), entry.output)
    }

    /// Reals per row.
    pub fn real_slots(&self) -> usize {
        crate::catalogue::real_slots(&self.args)
    }

    /// `u32`s per row.
    pub fn uint_slots(&self) -> usize {
        crate::catalogue::uint_slots(&self.args)
    }

    /// The call `name(args…)` reading row `r` (reals) and `u` (integers) through `real(k)`
    /// and `uint(k)`, which render the k-th slot of the row.
    fn call(&self, real: impl Fn(usize) -> String, uint: impl Fn(usize) -> String) -> String {
        let (mut r, mut u) = (0, 0);
        let mut args = Vec::new();
        for a in &self.args {
            let mut next_real = || {
                r += 1;
                real(r - 1)
            };
            args.push(match a.shape {
                Shape::Scalar => next_real(),
                Shape::Vec2 => format!("vec2<f32>({}, {})", next_real(), next_real()),
                Shape::Vec3 => format!(
                    "vec3<f32>({}, {}, {})",
                    next_real(),
                    next_real(),
                    next_real()
                ),
                Shape::Uint => {
                    u += 1;
                    uint(u - 1)
                }
            });
        }
        format!("{}({})", self.name, args.join(", "))
    }

    /// The result's components as WGSL expressions of `result`.
    fn components(&self) -> Vec<&'static str> {
        match self.output {
            Shape::Scalar => vec!["result"],
            Shape::Uint => vec!["f32(result)"],
            Shape::Vec2 => vec!["result.x", "result.y"],
            Shape::Vec3 => vec!["result.x", "result.y", "result.z"],
        }
    }
}

/// What the compute and fragment wrappers share: the library, the parameters and input
/// bindings, and (as `body`) the row's indices and the call into `result`.
fn wrapper_parts(library: &str, sig: &Signature, kind: &str) -> (String, String) {
    let (rs, us, os) = (sig.real_slots(), sig.uint_slots(), sig.output.len());
    let g = sig.group;
    let mut head = format!(
        "{library}\n// ---- refshade harness: {kind} wrapper for {} ----\n",
        sig.name
    );
    head.push_str(
        "struct refshade_harness_Params { count: u32, width: u32, pad0: u32, pad1: u32 }\n",
    );
    head.push_str(&format!(
        "@group({g}) @binding(0) var<uniform> refshade_harness_params: refshade_harness_Params;\n"
    ));
    if rs > 0 {
        head.push_str(&format!(
            "@group({g}) @binding(1) var<storage, read> refshade_harness_reals: array<f32>;\n"
        ));
    }
    if us > 0 {
        head.push_str(&format!(
            "@group({g}) @binding(2) var<storage, read> refshade_harness_uints: array<u32>;\n"
        ));
    }
    let call = sig.call(
        |k| format!("refshade_harness_reals[r + {k}u]"),
        |k| format!("refshade_harness_uints[u + {k}u]"),
    );
    let body = format!("    let r = i * {rs}u;\n    let u = i * {us}u;\n    let o = i * {os}u;\n    let result = {call};\n");
    (head, body)
}

/// The compute wrapper: one invocation per row, inputs from storage buffers.
pub fn compute_wrapper(library: &str, sig: &Signature) -> String {
    let (mut s, body) = wrapper_parts(library, sig, "compute");
    s.push_str(&output_binding(sig));
    s.push_str("@compute @workgroup_size(64)\nfn refshade_harness_main(@builtin(global_invocation_id) gid: vec3<u32>) {\n");
    s.push_str("    let i = gid.x;\n    if i >= refshade_harness_params.count { return; }\n");
    s.push_str(&body);
    for (k, c) in sig.components().iter().enumerate() {
        s.push_str(&format!("    refshade_harness_out[o + {k}u] = {c};\n"));
    }
    s.push_str("}\n");
    s
}

/// The result buffer, binding 3 of the harness's group.
fn output_binding(sig: &Signature) -> String {
    format!(
        "@group({}) @binding(3) var<storage, read_write> refshade_harness_out: array<f32>;\n",
        sig.group
    )
}

/// The vertex stage of a full-screen triangle, `refshade_harness_vs`.
pub const FULL_SCREEN_VERTEX: &str = "@vertex
fn refshade_harness_vs(@builtin(vertex_index) v: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((v << 1u) & 2u), f32(v & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}
";

/// The fragment wrapper: a full-screen triangle whose fragment (x, y) evaluates row
/// y · width + x and writes the result's `f32` bits into an `Rgba32Uint` target (renderable
/// on every backend, and exact: see `gpu::run`).
pub fn fragment_wrapper(library: &str, sig: &Signature) -> String {
    let (mut s, body) = wrapper_parts(library, sig, "fragment");
    s.push_str(FULL_SCREEN_VERTEX);
    s.push_str("@fragment\nfn refshade_harness_fs(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<u32> {\n");
    s.push_str("    let i = u32(frag.y) * refshade_harness_params.width + u32(frag.x);\n");
    s.push_str("    if i >= refshade_harness_params.count { return vec4<u32>(0u); }\n");
    s.push_str(&body);
    let mut c: Vec<String> = sig.components().iter().map(|c| c.to_string()).collect();
    c.resize(4, "0.0".to_string());
    s.push_str(&format!(
        "    return bitcast<vec4<u32>>(vec4<f32>({}));\n}}\n",
        c.join(", ")
    ));
    s
}

/// A WGSL `f32` literal that parses back to exactly `x`; `None` for NaN and ±∞, which WGSL
/// cannot spell.
fn f32_literal(x: f32) -> Option<String> {
    x.is_finite().then(|| format!("{x:e}f"))
}

/// The literal wrapper: one invocation per row (workgroup `k` runs row `k`), each calling the
/// function with its arguments spelled as WGSL literals. One invocation per row, because a
/// driver may bound the work of one invocation (see `llvmpipe-loop-limit` in
/// [`crate::catalogue::KNOWN_DEFECTS`]): 64 rows in one invocation of a loop-heavy function
/// would meet that bound where no single call does. Returns the shader and the rows it kept
/// (those with finite reals); dispatch one workgroup per kept row.
pub fn literal_wrapper(library: &str, sig: &Signature, batch: &Batch) -> (String, Vec<usize>) {
    let os = sig.output.len();
    let mut s = format!(
        "{library}\n// ---- refshade harness: literal wrapper for {} ----\n",
        sig.name
    );
    s.push_str(&output_binding(sig));
    s.push_str("@compute @workgroup_size(1)\nfn refshade_harness_main(@builtin(workgroup_id) wid: vec3<u32>) {\n    switch wid.x {\n");
    let mut kept = Vec::new();
    for i in 0..batch.len() {
        let (reals, uints) = batch.row(i);
        let literals: Option<Vec<String>> = reals.iter().map(|x| f32_literal(*x as f32)).collect();
        let Some(literals) = literals else { continue };
        let call = sig.call(|k| literals[k].clone(), |k| format!("{}u", uints[k]));
        let o = kept.len() * os;
        s.push_str(&format!(
            "        case {}u: {{\n            let result = {call};\n",
            kept.len()
        ));
        for (k, c) in sig.components().iter().enumerate() {
            s.push_str(&format!(
                "            refshade_harness_out[{}u] = {c};\n",
                o + k
            ));
        }
        s.push_str("        }\n");
        kept.push(i);
    }
    s.push_str("        default: {}\n    }\n}\n");
    (s, kept)
}
