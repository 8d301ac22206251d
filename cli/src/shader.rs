//! `refshade check --shader FILE --against TERM`: a user's WGSL or GLSL function against a
//! catalogue term, with every verdict reported apart.

use std::process::ExitCode;

use crate::check::CheckArgs;
use crate::CliError;

use refshade::limits::MAX_SHADER_BYTES;

/// `--tolerance ULP[,ABS]`.
fn tolerance(word: &str) -> Result<refshade::catalogue::Tolerance, CliError> {
    let bad = || {
        CliError::Usage(format!(
            "--tolerance: expected ULP or ULP,ABS (non-negative numbers), got '{word}'"
        ))
    };
    let mut parts = word.split(',');
    let number = |p: Option<&str>| -> Result<Option<f64>, CliError> {
        p.map(|p| {
            p.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(bad)
        })
        .transpose()
    };
    let ulp = number(parts.next())?.ok_or_else(bad)?;
    let abs = number(parts.next())?.unwrap_or(0.0);
    if parts.next().is_some() {
        return Err(bad());
    }
    Ok(refshade::catalogue::Tolerance::new(ulp, abs))
}

/// `--domain ARG=LO..HI`.
fn narrowing(word: &str) -> Result<(String, f64, f64), CliError> {
    let bad = || {
        CliError::Usage(format!(
            "--domain: expected ARG=LO..HI (alpha=0.002..1), got '{word}'"
        ))
    };
    let (arg, range) = word.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once("..").ok_or_else(bad)?;
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    Ok((arg.trim().to_string(), lo, hi))
}

/// The file at `path`, at most [`MAX_SHADER_BYTES`], as bytes.
pub fn read_shader_bytes(path: &std::path::Path) -> Result<Vec<u8>, CliError> {
    use std::io::Read;
    let shown = path.display();
    let file = std::fs::File::open(path)
        .map_err(|e| CliError::Usage(format!("cannot read {shown}: {e}")))?;
    if !file.metadata().is_ok_and(|m| m.is_file()) {
        return Err(CliError::Usage(format!("{shown} is not a regular file")));
    }
    let mut bytes = Vec::new();
    file.take(MAX_SHADER_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| CliError::Usage(format!("cannot read {shown}: {e}")))?;
    if bytes.len() as u64 > MAX_SHADER_BYTES {
        return Err(CliError::Usage(format!(
            "{shown} is larger than {} MiB",
            MAX_SHADER_BYTES >> 20
        )));
    }
    Ok(bytes)
}

/// The text file at `path`, at most [`MAX_SHADER_BYTES`].
pub fn read_shader(path: &std::path::Path) -> Result<String, CliError> {
    String::from_utf8(read_shader_bytes(path)?)
        .map_err(|e| CliError::Usage(format!("cannot read {}: {e}", path.display())))
}

pub fn run(args: &CheckArgs) -> Result<ExitCode, CliError> {
    use crate::foreign::Foreign;
    use naga::ShaderStage;
    use refshade::catalogue;
    use refshade::intake::{Custom, Language};
    let (Some(path), Some(term)) = (&args.shader, &args.against) else {
        return Err(CliError::Usage(
            "--shader FILE and --against TERM go together (TERM: a name of `refshade list`)".into(),
        ));
    };
    let entry = catalogue::find(term)?;
    let backends = args.backends()?;
    let plan = args.plan(false)?;
    let shown = path.display().to_string();
    let extension = shown.rsplit_once('.').map_or("", |(_, e)| e);
    let foreign = match args.lang.as_deref() {
        Some(word) => Foreign::of_word(word),
        None => Foreign::of_word(extension),
    };
    let language = match (args.lang.as_deref(), foreign) {
        (_, Some(_)) => Language::Wgsl,
        (Some("wgsl"), _) => Language::Wgsl,
        (Some("glsl"), _) => match Language::of_path(&shown) {
            Some(l @ Language::Glsl(_)) => l,
            _ => Language::Glsl(ShaderStage::Fragment),
        },
        (Some(other), _) => {
            return Err(CliError::Usage(format!(
                "--lang: expected wgsl, glsl, hlsl or spirv, got '{other}'"
            )))
        }
        (None, None) => Language::of_path(&shown).ok_or_else(|| {
            CliError::Usage(format!(
                "{shown}: cannot tell the language from the extension; name it with --lang wgsl, glsl, hlsl or spirv"
            ))
        })?,
    };
    if foreign.is_some() && args.call.is_some() {
        return Err(CliError::Usage(
            "--call is written in WGSL or GLSL; for --lang hlsl or spirv name the function with --function (its parameters in the term's order)".into(),
        ));
    }
    let tolerance = args.tolerance.as_deref().map(tolerance).transpose()?;
    let narrowed = args
        .domain
        .iter()
        .map(|w| narrowing(w))
        .collect::<Result<Vec<_>, _>>()?;
    let source = match foreign {
        Some(f) => crate::foreign::wgsl_of(
            path,
            f,
            entry,
            args.function.as_deref().unwrap_or(entry.name),
        )?,
        None => read_shader(path)?,
    };
    let mut against = Custom::against(entry, &source).language(language);
    if let Some(f) = &args.function {
        against = against.function(f);
    }
    if let Some(c) = &args.call {
        against = against.call(c);
    }
    if let Some(t) = tolerance {
        against = against.tolerance(t);
    }
    for (arg, lo, hi) in &narrowed {
        against = against.narrow(arg, *lo, *hi);
    }
    let custom = against.build().map_err(|e| {
        let hint = match (&e, foreign) {
            (refshade::intake::ShaderError::NoFunction { .. }, Some(_)) => {
                format!("; {}", crate::foreign::INLINED_HINT)
            }
            _ => String::new(),
        };
        CliError::Usage(format!("{shown}: {e}{hint}"))
    })?;
    refshade::eval::check::preflight(
        &custom,
        &plan,
        refshade::limits::PREFLIGHT_ROWS,
        refshade::limits::PREFLIGHT_LOOP_BUDGET,
    )
    .map_err(|e| CliError::Usage(format!("{shown}: {e}; refshade does not run it further")))?;
    let started = std::time::Instant::now();
    let in_model = |model: refshade::eval::check::Model| -> Result<_, CliError> {
        let report = refshade::eval::check::check_custom(
            &custom,
            &plan,
            refshade::limits::EVAL_LOOP_BUDGET,
            model,
        )
        .map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
        Ok((report, Ran::Model(model.name())))
    };
    let (report, ran) = match args.model {
        Some(crate::check::Model::Eval(model)) => {
            args.no_gpu_flags(model)?;
            in_model(model)?
        }
        Some(crate::check::Model::Gpu) => on_gpu(&custom, &plan, backends)?,
        // No --model: the adapter where there is one, else every conformant GPU's verdict.
        None => match on_gpu(&custom, &plan, backends) {
            // Unless --require-gpu or --backend asked for one.
            Err(CliError::NoAdapter(why))
                if args
                    .no_gpu_flags(refshade::eval::check::Model::Conformant)
                    .is_ok() =>
            {
                eprintln!("refshade: {why}; checking in the conformant model instead");
                in_model(refshade::eval::check::Model::Conformant)?
            }
            other => other?,
        },
    };
    let elapsed = started.elapsed().as_secs_f64();
    let call = args.call.clone().unwrap_or_else(|| {
        let names: Vec<&str> = entry.args.iter().map(|a| a.name).collect();
        format!(
            "{}({})",
            args.function.as_deref().unwrap_or(entry.name),
            names.join(", ")
        )
    });
    if args.json {
        let mut v = crate::check::report_json(&report);
        match &ran {
            Ran::Adapter(a) => {
                v["adapter"] =
                    serde_json::json!({"name": a.name, "backend": a.backend, "driver": a.driver});
                v["model"] = serde_json::json!("gpu");
            }
            Ran::Model(m) => {
                v["adapter"] = serde_json::Value::Null;
                v["model"] = serde_json::json!(m);
            }
        }
        v["shader"] = serde_json::json!(shown);
        v["call"] = serde_json::json!(call);
        v["seed"] = serde_json::json!(args.seed);
        v["seconds"] = serde_json::json!(elapsed);
        println!("{v}");
    } else {
        print_verdicts(&ran, &shown, &call, args.seed, &report, elapsed);
    }
    Ok(if report.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// An error in ULPs, in a column: fixed below a million, then in exponent form.
fn ulps(x: f64) -> String {
    if x < 1e6 {
        format!("{x:.2}")
    } else {
        format!("{x:.2e}")
    }
}

/// An input row (its reals, then its integers) as `name = value` pairs of `args`, a vector
/// as its components in parentheses; the bare list where the row does not fit them.
fn labelled(args: &[refshade::catalogue::Arg], row: &[f64]) -> String {
    use refshade::catalogue::Shape;
    let width = |s: Shape| match s {
        Shape::Scalar | Shape::Uint => 1,
        Shape::Vec2 => 2,
        Shape::Vec3 => 3,
    };
    let reals = args.iter().filter(|a| a.shape != Shape::Uint);
    let uints = args.iter().filter(|a| a.shape == Shape::Uint);
    let mut values = row.iter();
    let mut parts = Vec::new();
    for a in reals.chain(uints) {
        let v: Vec<String> = values
            .by_ref()
            .take(width(a.shape))
            .map(|x| {
                let a = x.abs();
                if a != 0.0 && !(1e-4..1e6).contains(&a) {
                    format!("{x:e}")
                } else {
                    format!("{x}")
                }
            })
            .collect();
        if v.len() < width(a.shape) {
            return format!("{row:?}");
        }
        parts.push(match v.as_slice() {
            [one] => format!("{} = {one}", a.name),
            many => format!("{} = ({})", a.name, many.join(", ")),
        });
    }
    if values.next().is_some() {
        return format!("{row:?}");
    }
    parts.join(", ")
}

/// What ran the user's function.
enum Ran {
    /// A GPU adapter.
    #[cfg_attr(not(feature = "gpu"), allow(dead_code))]
    Adapter(refshade::report::AdapterReport),
    /// A number model of the naga IR evaluator.
    Model(&'static str),
}

/// The check of `custom` on the GPU adapter of `backends`.
#[cfg(feature = "gpu")]
fn on_gpu(
    custom: &refshade::intake::Custom<'_>,
    plan: &refshade::inputs::Plan,
    backends: Option<crate::device::Backends>,
) -> Result<(refshade::report::FunctionReport, Ran), CliError> {
    let gpu = refshade::gpu::Gpu::new(backends).map_err(|e| CliError::NoAdapter(e.to_string()))?;
    let report = gpu
        .check_custom(custom, plan)
        .map_err(|e| CliError::Gpu(e.to_string()))?;
    Ok((report, Ran::Adapter(gpu.adapter().clone())))
}

#[cfg(not(feature = "gpu"))]
fn on_gpu(
    _: &refshade::intake::Custom<'_>,
    _: &refshade::inputs::Plan,
    _: Option<crate::device::Backends>,
) -> Result<(refshade::report::FunctionReport, Ran), CliError> {
    Err(CliError::NoAdapter(
        "--shader needs a GPU or --model exact|conformant: this refshade was built without its `gpu` feature"
            .into(),
    ))
}

fn print_verdicts(
    ran: &Ran,
    shown: &str,
    call: &str,
    seed: u64,
    r: &refshade::report::FunctionReport,
    elapsed: f64,
) {
    use refshade::report::{ErrorReport, Verdict};
    let args = refshade::catalogue::find(&r.name).map_or(&[][..], |e| e.args);
    match ran {
        Ran::Adapter(a) => println!("adapter: {} ({}, {})", a.name, a.backend, a.driver),
        Ran::Model(m) => println!(
            "model: {m} (the naga IR evaluator, no GPU; the literal and fragment paths are not run)"
        ),
    }
    println!("shader: {shown}, checked against {} as {call}", r.name);
    println!(
        "tolerance: {} ulp or {:e} absolute; seed: {seed}",
        r.tolerance.ulp, r.tolerance.abs
    );
    println!(
        "{:<10} {:>8} {:>10} {:>8} {:>8} {:>8} {:>10} {:>8} {:>10}  {:<6} worst input",
        "verdict",
        "rows",
        "max ulp",
        "p50",
        "p99",
        "p99.9",
        "max rel",
        "outside",
        "non-finite",
        "pass"
    );
    let row = |name: &str, e: &ErrorReport, pass: bool, counts: bool| {
        let word = match (pass, counts) {
            (true, _) => "yes",
            (false, true) => "NO",
            (false, false) => "no*",
        };
        let worst = if !e.worst_input.is_empty() {
            labelled(args, &e.worst_input)
        } else {
            "-".into()
        };
        println!(
            "{name:<10} {:>8} {:>10} {:>8} {:>8} {:>8} {:>10.2e} {:>8} {:>10}  {word:<6} {worst}",
            e.count,
            ulps(e.max_ulp),
            ulps(e.p50_ulp),
            ulps(e.p99_ulp),
            ulps(e.p999_ulp),
            e.max_rel,
            e.failures,
            e.nonfinite
        );
        if e.nonfinite > 0 {
            println!(
                "{:<10} first non-finite result at {}",
                "",
                labelled(args, &e.nonfinite_input)
            );
        }
    };
    for (verdict, pass, counts) in r.verdicts() {
        let e = match verdict {
            Verdict::Accuracy | Verdict::Finite | Verdict::Bias => r.gpu.as_ref(),
            Verdict::Edges => r.edges.as_ref(),
            Verdict::Literal => r.literal.as_ref(),
            Verdict::Fragment => r.fragment.as_ref(),
            Verdict::Hostile => r.hostile.as_ref().map(|h| &h.errors),
            Verdict::CpuF32 => r.cpu_f32.as_ref(),
            Verdict::Conformant => r.conformant.as_ref().map(|c| &c.errors),
        };
        let Some(e) = e else { continue };
        match verdict {
            Verdict::Bias => println!(
                "{:<10} {:>8} {:>10} {:>8} {:>8} {:>8} {:>10} {:>8} {:>10}  {:<6} mean signed error as a share of the tolerance, within ±{:.3}",
                "bias",
                e.count,
                format!("{:+.3}", e.bias),
                "-",
                "-",
                "-",
                "-",
                "-",
                "-",
                if pass { "yes" } else { "NO" },
                r.tolerance.bias()
            ),
            Verdict::Finite => println!(
                "{:<10} {:>8} {:>10} {:>8} {:>8} {:>8} {:>10} {:>8} {:>10}  {:<6}",
                "finite",
                e.count + r.edges.as_ref().map_or(0, |x| x.count),
                "-",
                "-",
                "-",
                "-",
                "-",
                "-",
                e.nonfinite + r.edges.as_ref().map_or(0, |x| x.nonfinite),
                if pass { "yes" } else { "NO" }
            ),
            _ => row(verdict.name(), e, pass, counts),
        }
    }
    if let Some(c) = &r.conformant {
        println!("conformant: {}", crate::check::conformant_line(c));
    }
    if let Some(h) = &r.hostile {
        println!(
            "hostile: not compared, {} rows with a NaN or infinite input (WGSL owes them no result); {} ill-conditioned in f32 whatever the code, held to a finite result alone: {} non-finite{}",
            h.exempt,
            h.exempt_ill_conditioned,
            h.ill_conditioned_nonfinite,
            if h.counts { "" } else { "; no* = fails, not counted (--hostile=fail counts it)" }
        );
        if h.ill_conditioned_nonfinite > 0 {
            println!(
                "{:<10} first non-finite ill-conditioned result at {}",
                "",
                labelled(args, &h.ill_conditioned_nonfinite_input)
            );
        }
    }
    for d in &r.defects {
        println!("known defect {}: {} rows left out", d.name, d.rows);
    }
    println!(
        "{}: {} in {elapsed:.1} s (shader build {:.2} s, GPU {:.2} s, reference {:.2} s)",
        r.name,
        if r.pass { "pass" } else { "FAIL" },
        r.timing.build_s,
        r.timing.run_s,
        r.timing.reference_s
    );
}
