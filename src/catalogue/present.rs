//! The catalogue as text: `refshade list` and its Markdown table.

use super::{Arg, Domain, Shape, Tolerance, CATALOGUE};

fn describe_arg(a: &Arg) -> String {
    match (a.default, a.domain) {
        (Some(d), Domain::Choice(names)) => format!(
            "--{} {} (default {})",
            a.name,
            names.join("|"),
            names[d as usize]
        ),
        (Some(d), _) => format!("--{} N (default {d})", a.name),
        (None, _) if a.shape == Shape::Scalar => format!("{}: {}", a.name, a.domain.word()),
        (None, _) => format!("{}: {} {}", a.name, a.shape.word(), a.domain.word()),
    }
}

/// The text of `refshade list`: each function with its arguments, result, formula and source.
pub fn listing() -> String {
    let mut out = String::new();
    for e in CATALOGUE {
        let args: Vec<String> = e.args.iter().map(describe_arg).collect();
        out.push_str(&format!(
            "{}({}) -> {}   [{}]\n",
            e.name,
            args.join(", "),
            e.output.word(),
            e.module.name()
        ));
        out.push_str(&format!("    = {}\n    source: {}\n", e.formula, e.source));
    }
    out
}

/// The catalogue as a Markdown table (`refshade list --markdown`).
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| function | module | arguments | result | formula | source | f32 bound | GPU bound |\n|---|---|---|---|---|---|---|---|\n",
    );
    for e in CATALOGUE {
        let args: Vec<String> = e.args.iter().map(describe_arg).collect();
        let describe = |t: Tolerance| {
            if t.abs > 0.0 {
                format!("{} ulp or {:e} abs", t.ulp, t.abs)
            } else {
                format!("{} ulp", t.ulp)
            }
        };
        let bound = describe(e.tolerance);
        let gpu_bound = e.gpu_tolerance.map_or_else(|| "same".to_string(), describe);
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
            e.name,
            e.module.name(),
            // Escaped so that Markdown renderers (rustdoc among them) do not read [0,1] as a
            // link.
            args.join(", ")
                .replace('|', "\\|")
                .replace('[', "\\[")
                .replace(']', "\\]"),
            e.output.word(),
            e.formula.replace('|', "\\|"),
            e.source,
            bound,
            gpu_bound
        ));
    }
    out
}
