//! `refshade vectors`: golden vectors (inputs, the `f64` reference, what each row is owed and
//! the tolerance) for a catalogue function, as CSV or JSON, so that a project in any language
//! can assert against refshade in its own tests without wgpu.

use std::path::PathBuf;

use refshade::catalogue::{self, Arg, Domain, Entry, Shape, Tolerance, CATALOGUE};
use refshade::inputs::{owed, plan_inputs, Batch, HostilePolicy, Owed, Plan};
use serde_json::{json, Value};

use crate::error::CliError;

use refshade::limits::MAX_VECTOR_COUNT as MAX_COUNT;

#[derive(clap::Args)]
pub struct VectorsArgs {
    /// A catalogue function (`refshade list`), or `all`.
    term: String,
    /// Domain rows per function (a grid and seeded random points); the edge cases and the
    /// hostile table come on top.
    #[arg(long, default_value_t = 1000)]
    count: usize,
    /// Seed of the random rows and of the hostile table's mixed rows.
    #[arg(long, default_value_t = 24301)]
    seed: u64,
    /// `csv` (one function per file) or `json`.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    /// Where to write: a file for one function, a folder (one `NAME.csv` each) for `all` in
    /// CSV, a file for `all` in JSON; standard output when left out (one function, or JSON).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Csv,
    Json,
}

/// One function's vectors: column names, then rows of (kind, owed, values).
struct Vectors {
    entry: &'static Entry,
    columns: Vec<String>,
    /// Whether each value column is a `u32` argument (written as an integer).
    integer: Vec<bool>,
    rows: Vec<(&'static str, Owed, Vec<f64>)>,
    seed: u64,
    count: usize,
}

/// Column names of a shape: `name`, or `name.x`, `name.y` (and `name.z`).
fn columns(name: &str, shape: Shape) -> Vec<String> {
    match shape {
        Shape::Scalar | Shape::Uint => vec![name.to_string()],
        Shape::Vec2 => ["x", "y"].map(|c| format!("{name}.{c}")).to_vec(),
        Shape::Vec3 => ["x", "y", "z"].map(|c| format!("{name}.{c}")).to_vec(),
    }
}

fn owed_word(o: Owed) -> &'static str {
    match o {
        Owed::Tolerance => "tolerance",
        Owed::Finite => "finite",
        Owed::Nothing => "nothing",
    }
}

/// A value as the shortest decimal that reads back to the same `f64` (inputs are `f32`
/// values, exact in it), with `NaN`, `inf` and `-inf` as Python, C's `strtod` and most
/// parsers read them.
fn number(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

fn vectors(entry: &'static Entry, count: usize, seed: u64) -> Vectors {
    let plan = Plan {
        count,
        seed,
        fragment: false,
        hostile: HostilePolicy::Report,
    };
    let planned = plan_inputs(entry.args, &plan);
    let mut cols: Vec<String> = entry
        .args
        .iter()
        .flat_map(|a| columns(a.name, a.shape))
        .collect();
    let mut integer: Vec<bool> = entry
        .args
        .iter()
        .flat_map(|a| std::iter::repeat_n(a.shape == Shape::Uint, a.shape.len()))
        .collect();
    integer.resize(integer.len() + entry.output.len(), false);
    cols.extend(columns("result", entry.output));
    let os = entry.output.len();
    let mut rows = Vec::new();
    for (kind, batch) in [
        ("domain", &planned.domain),
        ("edge", &planned.edges),
        ("hostile", &planned.hostile),
    ] {
        rows.extend((0..batch.len()).map(|i| row(entry, batch, i, kind, os)));
    }
    Vectors {
        entry,
        columns: cols,
        integer,
        rows,
        seed,
        count,
    }
}

/// Row `i` of `batch` in argument order (each argument's components, a `u32` as a number),
/// then the reference.
fn row(
    entry: &Entry,
    batch: &Batch,
    i: usize,
    kind: &'static str,
    os: usize,
) -> (&'static str, Owed, Vec<f64>) {
    let (reals, uints) = batch.row(i);
    let (mut r, mut u) = (reals.iter(), uints.iter());
    let mut values: Vec<f64> = Vec::new();
    for a in entry.args {
        if a.shape == Shape::Uint {
            values.push(f64::from(*u.next().expect("a u32 slot per argument")));
        } else {
            values.extend(r.by_ref().take(a.shape.len()));
        }
    }
    let reference = entry
        .eval_slices::<f64>(reals, uints)
        .expect("planned rows fit their entry");
    values.extend_from_slice(&reference[..os]);
    (kind, owed(entry.args, reals), values)
}

fn tolerance_text(t: Tolerance) -> String {
    if t.abs == 0.0 {
        format!("{} ulp", t.ulp)
    } else {
        format!("{} ulp or {:e} absolute", t.ulp, t.abs)
    }
}

fn choices(args: &[Arg]) -> Vec<String> {
    args.iter()
        .filter_map(|a| match a.domain {
            Domain::Choice(names) => Some(format!(
                "{}: {}",
                a.name,
                names
                    .iter()
                    .enumerate()
                    .map(|(k, n)| format!("{k} = {n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            _ => None,
        })
        .collect()
}

fn csv(v: &Vectors) -> String {
    let e = v.entry;
    let mut out = format!(
        "# refshade {} golden vectors: {}\n# formula: {}\n# source: {}\n",
        env!("CARGO_PKG_VERSION"),
        e.name,
        e.formula,
        e.source
    );
    out.push_str(&format!(
        "# tolerance: {} (f32 on a CPU); {} (a GPU, which may also flush subnormals to zero)\n",
        tolerance_text(e.tolerance),
        tolerance_text(e.gpu_bound())
    ));
    out.push_str("# a result passes when |result - reference| <= max(ulp * ULP(reference), abs), ULP(x) = 2^(floor(log2 |x|) - 23), 2^-149 under 2^-126\n");
    out.push_str("# owed: tolerance = within the tolerance; finite = any finite result (ill-conditioned in f32); nothing = a NaN or infinite input\n");
    for c in choices(e.args) {
        out.push_str(&format!("# choice {c}\n"));
    }
    out.push_str(&format!("# seed {}, count {}\n", v.seed, v.count));
    out.push_str("kind,owed,");
    out.push_str(&v.columns.join(","));
    out.push('\n');
    for (kind, o, values) in &v.rows {
        out.push_str(kind);
        out.push(',');
        out.push_str(owed_word(*o));
        for (x, int) in values.iter().zip(&v.integer) {
            out.push(',');
            if *int {
                out.push_str(&(*x as u32).to_string());
            } else {
                out.push_str(&number(*x));
            }
        }
        out.push('\n');
    }
    out
}

fn json_value(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        json!(number(x))
    }
}

fn json_of(v: &Vectors) -> Value {
    let e = v.entry;
    let t = |t: Tolerance| json!({"ulp": t.ulp, "abs": t.abs});
    let mut columns = vec!["kind".to_string(), "owed".to_string()];
    columns.extend(v.columns.iter().cloned());
    json!({
        "function": e.name,
        "formula": e.formula,
        "source": e.source,
        "tolerance": t(e.tolerance),
        "gpu_tolerance": t(e.gpu_bound()),
        "choices": choices(e.args),
        "seed": v.seed,
        "count": v.count,
        "columns": columns,
        "rows": v.rows.iter().map(|(kind, o, values)| {
            let mut r = vec![json!(kind), json!(owed_word(*o))];
            r.extend(values.iter().zip(&v.integer).map(|(x, int)| if *int { json!(*x as u32) } else { json_value(*x) }));
            Value::Array(r)
        }).collect::<Vec<_>>(),
    })
}

/// `text` to standard output; a reader that stops early (`| head`) is not an error.
fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::Usage(format!(
            "cannot write to standard output: {e}"
        ))),
        _ => Ok(()),
    }
}

fn write(path: &PathBuf, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text)
        .map_err(|e| CliError::Usage(format!("cannot write {}: {e}", path.display())))
}

pub fn run(args: VectorsArgs) -> Result<(), CliError> {
    if !(1..=MAX_COUNT).contains(&args.count) {
        return Err(CliError::Usage(format!(
            "--count must be 1 to {MAX_COUNT}, not {}",
            args.count
        )));
    }
    let entries: Vec<&'static Entry> = if args.term == "all" {
        CATALOGUE.iter().collect()
    } else {
        vec![catalogue::find(&args.term)?]
    };
    let all = args.term == "all";
    match (args.format, &args.out) {
        (Format::Csv, None) if all => Err(CliError::Usage(
            "vectors all --format csv writes one file per function: give --out FOLDER".into(),
        )),
        (Format::Csv, Some(dir)) if all => {
            std::fs::create_dir_all(dir)
                .map_err(|e| CliError::Usage(format!("cannot create {}: {e}", dir.display())))?;
            for e in entries {
                write(
                    &dir.join(format!("{}.csv", e.name)),
                    &csv(&vectors(e, args.count, args.seed)),
                )?;
            }
            Ok(())
        }
        (Format::Csv, out) => {
            let text = csv(&vectors(entries[0], args.count, args.seed));
            match out {
                Some(path) => write(path, &text),
                None => emit(&text),
            }
        }
        (Format::Json, out) => {
            let functions: Vec<Value> = entries
                .iter()
                .map(|e| json_of(&vectors(e, args.count, args.seed)))
                .collect();
            let value = if all {
                json!({"refshade": env!("CARGO_PKG_VERSION"), "functions": functions})
            } else {
                let mut f = functions.into_iter().next().expect("one function");
                f["refshade"] = json!(env!("CARGO_PKG_VERSION"));
                f
            };
            let text = format!("{value}\n");
            match out {
                Some(path) => write(path, &text),
                None => emit(&text),
            }
        }
    }
}
