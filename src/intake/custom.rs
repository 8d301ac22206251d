//! A user's shader checked against a catalogue term: the check ([`Custom`]) and its builder
//! from a catalogue entry ([`Against`]). Reading the source is `source`'s job, the errors are
//! `shader_error`'s.
//!
//! Whatever the language, the harness appends one probe function,
//! `refshade_harness_call(<the term's arguments>) -> <the term's result>`, whose body is the
//! call (`--call`, or the function called with the term's arguments in catalogue order). GLSL
//! is translated to WGSL by naga with the probe already in it, so the wrappers of
//! [`crate::wrapper`] serve both languages unchanged.

use std::borrow::Cow;

use super::shader_error::ShaderError;
use super::source::{
    default_call, free_group, module_syntax, parse_glsl, parse_wgsl, prepare_glsl, probe,
    probe_failure, reserved, result_failure, validate, Language,
};
use crate::catalogue::{Entry, Tolerance};
use crate::wrapper::Signature;

/// A reference implementation: one row's flattened reals and integers in, the result's
/// components out. It may borrow what it reads (a LUT loaded at run time, say).
pub type Reference<'a> = dyn Fn(&[f64], &[u32]) -> Vec<f64> + 'a;

/// The probe function the harness appends and calls.
pub const PROBE: &str = "refshade_harness_call";

/// A user's WGSL function and the reference it is checked against.
pub struct Custom<'a> {
    /// WGSL source that defines the function (and whatever it calls).
    pub source: Cow<'a, str>,
    /// The function's name, arguments (with domains), result type and harness group.
    pub signature: Signature,
    /// The reference: flattened reals and integers of one row in, exactly the result's
    /// components out (a check fails with a reference-length error otherwise).
    pub reference: Box<Reference<'a>>,
    /// The bound on the GPU's error against the reference.
    pub tolerance: Tolerance,
    /// The catalogue term checked against, whose known driver defects apply; `None` for a
    /// reference of your own.
    pub term: Option<&'static str>,
}

/// A user's shader to check against a catalogue entry; [`Against::build`] makes the
/// [`Custom`].
#[derive(Clone, Debug)]
pub struct Against<'a> {
    entry: &'static Entry,
    source: &'a str,
    language: Language,
    function: Option<String>,
    call: Option<String>,
    tolerance: Option<Tolerance>,
    narrowed: Vec<(String, f64, f64)>,
}

impl<'a> Custom<'a> {
    /// A check of `source` against `entry`: the reference, the domains and the tolerance (the
    /// GPU bound) come from the entry. By default the WGSL function named like the entry is
    /// called with the entry's arguments in catalogue order.
    pub fn against(entry: &'static Entry, source: &'a str) -> Against<'a> {
        Against {
            entry,
            source,
            language: Language::Wgsl,
            function: None,
            call: None,
            tolerance: None,
            narrowed: Vec::new(),
        }
    }
}

impl<'a> Against<'a> {
    /// The source's language (WGSL unless set).
    pub fn language(mut self, language: Language) -> Self {
        self.language = language;
        self
    }

    /// The function to call with the entry's arguments, in catalogue order.
    pub fn function(mut self, name: &str) -> Self {
        self.function = Some(name.to_string());
        self
    }

    /// The call, an expression in the shader's language over the entry's argument names
    /// (`D_GGX(alpha, n_dot_h)`), of the entry's result type.
    pub fn call(mut self, expression: &str) -> Self {
        self.call = Some(expression.to_string());
        self
    }

    /// A bound other than the entry's.
    pub fn tolerance(mut self, tolerance: Tolerance) -> Self {
        self.tolerance = Some(tolerance);
        self
    }

    /// Draws the argument `arg` from `[lo, hi]` only (what your renderer guarantees).
    pub fn narrow(mut self, arg: &str, lo: f64, hi: f64) -> Self {
        self.narrowed.push((arg.to_string(), lo, hi));
        self
    }

    /// Reads the source, checks the function or the call against the entry, and makes the
    /// check.
    pub fn build(self) -> Result<Custom<'static>, ShaderError> {
        let entry = self.entry;
        let mut args = entry.args.to_vec();
        for (name, lo, hi) in &self.narrowed {
            let arg = args.iter_mut().find(|a| a.name == name).ok_or_else(|| {
                ShaderError::UnknownArg {
                    arg: name.clone(),
                    term: entry.name,
                    args: entry.args.iter().map(|a| a.name).collect(),
                }
            })?;
            *arg = arg.narrow(*lo, *hi).map_err(ShaderError::Narrow)?;
        }
        let lang = self.language;
        module_syntax(self.source, lang)?;
        // The source as naga's front end reads it, and its module without the probe.
        let (prepared, module) = match lang {
            Language::Wgsl => (self.source.to_string(), parse_wgsl(self.source)?),
            Language::Glsl(stage) => {
                let prepared = prepare_glsl(self.source, stage);
                let module = parse_glsl(&prepared, stage, self.source)?;
                (prepared, module)
            }
        };
        reserved(&module)?;
        let group = free_group(&module)?;
        let call = match &self.call {
            Some(c) => c.clone(),
            None => {
                let name = self.function.as_deref().unwrap_or(entry.name);
                default_call(&module, name, entry, lang)?
            }
        };
        let probed_text = format!("{prepared}\n{}", probe(entry, lang, &call));
        let source = match lang {
            Language::Wgsl => {
                let probed = parse_wgsl(&probed_text).map_err(|e| probe_failure(&call, e))?;
                validate(&probed, &probed_text)
                    .map_err(|e| result_failure(&call, entry, lang, e))?;
                probed_text
            }
            Language::Glsl(stage) => {
                let probed = parse_glsl(&probed_text, stage, self.source)
                    .map_err(|e| probe_failure(&call, e))?;
                let info =
                    validate(&probed, "").map_err(|e| result_failure(&call, entry, lang, e))?;
                naga::back::wgsl::write_string(
                    &probed,
                    &info,
                    naga::back::wgsl::WriterFlags::empty(),
                )
                .map_err(|e| ShaderError::Parse {
                    language: "GLSL",
                    line: None,
                    message: format!("naga cannot write it as WGSL: {e}"),
                })?
            }
        };
        let mut signature = Signature::new(PROBE, args, entry.output);
        signature.group = group;
        Ok(Custom {
            source: Cow::Owned(source),
            signature,
            reference: Box::new(move |r, u| {
                entry
                    .eval_slices::<f64>(r, u)
                    .map_or_else(|_| Vec::new(), |v| v[..entry.output.len()].to_vec())
            }),
            tolerance: self.tolerance.unwrap_or(entry.gpu_bound()),
            term: Some(entry.name),
        })
    }
}
