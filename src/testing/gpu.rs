//! The furnace, reciprocity and values checks on a user's WGSL BRDF, evaluated on a GPU
//! through the parity harness and integrated on the host (features `testing` and `gpu`).
//!
//! The BRDF is a call such as `my_brdf(n_dot_v, n_dot_l, n_dot_h, v_dot_h, 0.5, vec3(0.04))`
//! ([`BrdfCall`]): the host computes every quantity of each configuration in `f64` and
//! passes it rounded to `f32`, so a NaN is the shader's own, not the harness's. The function
//! returns `f32` (splatted) or `vec3<f32>`.

use std::fmt;

use glam::DVec3;

use super::energy::weighted_sum;
use super::{
    BrdfCall, CallError, Check, Furnace, FurnaceReport, Geometry, Quantity, Reciprocity,
    ReciprocityReport, ValuesReport,
};
use crate::catalogue::{Arg, Domain, Shape};
use crate::gpu::{Gpu, GpuError, ShaderError, PROBE};
use crate::inputs::Batch;
use crate::intake::source::{
    free_group, module_syntax, parse_wgsl, probe_failure, reserved, validate,
};
use crate::report::Timing;
use crate::wrapper::Signature;

pub use super::GPU_RECIPROCITY_TOLERANCE;

/// A user's WGSL BRDF, ready to run: the source with a probe that makes the call.
#[derive(Clone, Debug)]
pub struct WgslBrdf {
    source: String,
    signature: Signature,
    call: BrdfCall,
    /// The call's quantities, the probe's parameters in order.
    quantities: Vec<Quantity>,
}

/// Why a WGSL BRDF cannot be proven as given.
#[derive(Clone, Debug, PartialEq)]
pub enum ProveError {
    /// The call is not one the prover can make.
    Call(CallError),
    /// The source or the call does not compile.
    Shader(ShaderError),
}

impl fmt::Display for ProveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProveError::Call(e) => e.fmt(f),
            ProveError::Shader(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ProveError {}

impl WgslBrdf {
    /// Reads `source` and makes `call` against it (see [`BrdfCall::parse`]); the source's
    /// own bindings are left alone (the harness takes the first free group of 0 to 3).
    pub fn new(source: &str, call: &str) -> Result<WgslBrdf, ProveError> {
        let call = BrdfCall::parse(call).map_err(ProveError::Call)?;
        let shader = ProveError::Shader;
        module_syntax(source, crate::gpu::Language::Wgsl).map_err(shader)?;
        let module = parse_wgsl(source).map_err(shader)?;
        reserved(&module).map_err(shader)?;
        let group = free_group(&module).map_err(shader)?;
        if !module
            .functions
            .iter()
            .any(|(_, f)| f.name.as_deref() == Some(call.function.as_str()))
        {
            return Err(shader(ShaderError::NoFunction {
                function: call.function.clone(),
                found: module
                    .functions
                    .iter()
                    .filter_map(|(_, f)| f.name.clone())
                    .collect(),
            }));
        }
        let quantities = call.quantities();
        let args: Vec<Arg> = quantities
            .iter()
            .map(|q| Arg::positional(q.name(), q.shape(), Domain::SignedCosine))
            .collect();
        let params: Vec<String> = args
            .iter()
            .map(|a| format!("{}: {}", a.name, a.shape.wgsl()))
            .collect();
        let text = call.wgsl();
        let probed = format!(
            "{source}\nfn {PROBE}({}) -> vec3<f32> {{\n    return vec3<f32>({text});\n}}\n",
            params.join(", ")
        );
        let module = parse_wgsl(&probed).map_err(|e| shader(probe_failure(&text, e)))?;
        validate(&module, &probed).map_err(|e| shader(probe_failure(&text, e)))?;
        let mut signature = Signature::new(PROBE, args, Shape::Vec3);
        signature.group = group;
        Ok(WgslBrdf {
            source: probed,
            signature,
            call,
            quantities,
        })
    }

    /// One row of reals for the configuration (v, l) in the local frame.
    fn row(&self, v: DVec3, l: DVec3, reals: &mut Vec<f64>) {
        let g = Geometry::local(v, l);
        for q in &self.quantities {
            reals.extend(q.value(&g));
        }
    }

    /// A batch of the configurations `pairs`.
    fn batch(&self, pairs: impl Iterator<Item = (DVec3, DVec3)>) -> Batch {
        let mut batch = Batch::new(&self.signature.args);
        for (v, l) in pairs {
            self.row(v, l, &mut batch.reals);
        }
        batch
    }
}

/// What [`Gpu::prove`] runs: the furnace and reciprocity settings (the values check has none).
#[derive(Clone, Debug, PartialEq)]
pub struct Prove {
    /// The furnace.
    pub furnace: Furnace,
    /// The reciprocity check, at [`GPU_RECIPROCITY_TOLERANCE`] by default.
    pub reciprocity: Reciprocity,
}

impl Default for Prove {
    fn default() -> Prove {
        Prove {
            furnace: Furnace::new(),
            reciprocity: Reciprocity::new().tolerance(GPU_RECIPROCITY_TOLERANCE),
        }
    }
}

/// The three checks of a WGSL BRDF on one adapter.
#[derive(Clone, Debug)]
pub struct ProveReport {
    /// The BRDF's call.
    pub call: String,
    /// Directional albedo from the GPU's values.
    pub furnace: FurnaceReport,
    /// f(v, l) against f(l, v), both from the GPU.
    pub reciprocity: ReciprocityReport,
    /// Finiteness everywhere and non-negativity above the horizon, of the GPU's values.
    pub values: ValuesReport,
    /// Pipeline build and run time, all checks together.
    pub timing: Timing,
}

impl Check for ProveReport {
    fn pass(&self) -> bool {
        self.furnace.pass() && self.reciprocity.pass() && self.values.pass()
    }
}

impl fmt::Display for ProveReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.call)?;
        writeln!(f, "  {}", self.furnace)?;
        writeln!(f, "  {}", self.reciprocity)?;
        write!(f, "  {}", self.values)
    }
}

fn rgb(out: &[f32]) -> impl Iterator<Item = DVec3> + '_ {
    out.chunks_exact(3)
        .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
}

impl Gpu {
    /// Runs the furnace, reciprocity and values checks of `brdf` on this adapter: the GPU
    /// evaluates, the host integrates and compares in `f64`.
    pub fn prove(&self, brdf: &WgslBrdf, prove: &Prove) -> Result<ProveReport, GpuError> {
        let views = prove.furnace.views();
        let mut albedo = vec![(0.0, DVec3::ZERO); views.len()];
        let mut nonfinite = 0;
        let pairs = prove.reciprocity.pairs();
        let configurations = super::default_configurations();
        let (mut forward, mut backward, mut values) = (Vec::new(), Vec::new(), Vec::new());
        // Batches 0..views: the furnace's nodes per view, which go with the batch to its
        // results; then f(v, l), f(l, v) and the values.
        let timing = self.run_compute_each(
            &brdf.source,
            &brdf.signature,
            views.len() + 3,
            |i| match i.checked_sub(views.len()) {
                None => {
                    let nodes = prove.furnace.nodes(views[i]);
                    let batch = brdf.batch(nodes.iter().map(|n| (views[i], n.direction)));
                    (batch, nodes)
                }
                Some(0) => (brdf.batch(pairs.iter().copied()), Vec::new()),
                Some(1) => (brdf.batch(pairs.iter().map(|&(v, l)| (l, v))), Vec::new()),
                Some(_) => (
                    brdf.batch(configurations.iter().map(|c| (c.v, c.l))),
                    Vec::new(),
                ),
            },
            |i, nodes, out| match i.checked_sub(views.len()) {
                None => {
                    let (sum, bad) = weighted_sum(nodes.iter().map(|n| n.weight).zip(rgb(&out)));
                    albedo[i] = (views[i].z, sum);
                    nonfinite += bad;
                }
                Some(0) => forward = rgb(&out).collect(),
                Some(1) => backward = rgb(&out).collect(),
                Some(_) => values = rgb(&out).collect(),
            },
        )?;
        Ok(ProveReport {
            call: brdf.call.wgsl(),
            furnace: prove.furnace.report(albedo, nonfinite),
            reciprocity: ReciprocityReport::from_values(
                &pairs,
                &forward,
                &backward,
                prove.reciprocity.tolerance,
            ),
            values: ValuesReport::from_values(&configurations, &values),
            timing,
        })
    }
}
