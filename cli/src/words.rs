//! `refshade eval`'s words: a catalogue call read from positional values in argument order
//! and options as (name, value) pairs, with one-line messages for what does not fit.

use core::fmt;

use refshade::catalogue::{Arg, Domain, Entry, Inputs, Shape};
use refshade::Real;

/// `name(arg, arg, ...)` with the positional arguments, and `[--option V]` for the others.
pub fn usage(entry: &Entry) -> String {
    let positional: Vec<&str> = entry.positional().map(|a| a.name).collect();
    let mut s = format!("{}({})", entry.name, positional.join(", "));
    for a in entry.options() {
        s.push_str(&format!(" [--{} {}]", a.name, option_values(a)));
    }
    s
}

/// Reads `refshade eval`'s words for `entry`: `positional` in order, and `options` as
/// (name, value) pairs for the arguments that are options (the others keep their defaults).
pub fn parse<T: Real>(
    entry: &Entry,
    positional: &[&str],
    options: &[(&str, &str)],
) -> Result<Inputs<T>, WordsError> {
    let expected = entry.positional().count();
    if positional.len() != expected {
        return Err(WordsError::Arity {
            function: entry.name,
            usage: usage(entry),
            expected,
            got: positional.len(),
        });
    }
    for (name, _) in options {
        if !entry.options().any(|a| a.name == *name) {
            let valid: Vec<String> = entry.options().map(|a| format!("--{}", a.name)).collect();
            return Err(WordsError::UnknownOption {
                function: entry.name,
                option: name.to_string(),
                valid: if valid.is_empty() {
                    "none".into()
                } else {
                    valid.join(", ")
                },
            });
        }
    }
    let mut inputs = Inputs {
        reals: Vec::new(),
        uints: Vec::new(),
    };
    let mut words = positional.iter();
    for arg in entry.args {
        let word = match arg.default {
            None => words.next().copied(),
            Some(_) => options
                .iter()
                .rev()
                .find(|(n, _)| *n == arg.name)
                .map(|(_, v)| *v),
        };
        match (arg.shape, word) {
            (Shape::Uint, None) => inputs.uints.push(arg.default.unwrap_or(0)),
            (Shape::Uint, Some(w)) => inputs.uints.push(parse_uint(entry.name, arg, w)?),
            (shape, Some(w)) => {
                inputs
                    .reals
                    .extend(parse_reals::<T>(entry.name, arg, shape.len(), w)?)
            }
            // Real arguments are positional, and their count was checked above.
            (_, None) => {
                return Err(WordsError::Arity {
                    function: entry.name,
                    usage: usage(entry),
                    expected,
                    got: positional.len(),
                })
            }
        }
    }
    // An index names one of `count` points: at or past the count it is no point of the set.
    let uint_of = |domain: Domain| {
        entry
            .args
            .iter()
            .filter(|a| a.shape == Shape::Uint)
            .position(|a| a.domain == domain)
            .map(|k| inputs.uints[k])
    };
    if let (Some(i), Some(n)) = (uint_of(Domain::SampleIndex), uint_of(Domain::SampleCount)) {
        if i >= n.max(1) {
            let arg = entry
                .args
                .iter()
                .find(|a| a.domain == Domain::SampleIndex)
                .map_or("i", |a| a.name);
            return Err(WordsError::BadValue {
                function: entry.name,
                arg,
                got: i.to_string(),
                expected: format!("an index below the count, {}", n.max(1)),
            });
        }
    }
    Ok(inputs)
}

fn option_values(arg: &Arg) -> String {
    match arg.domain {
        Domain::Choice(names) => names.join("|"),
        _ => "N".to_string(),
    }
}

fn parse_uint(function: &'static str, arg: &Arg, word: &str) -> Result<u32, WordsError> {
    let (lo, hi) = arg.domain.accepted();
    let value = match arg.domain {
        Domain::Choice(names) => names.iter().position(|n| *n == word).map(|i| i as u32),
        _ => word.parse::<u32>().ok(),
    };
    match value {
        Some(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(WordsError::BadValue {
            function,
            arg: arg.name,
            got: word.to_string(),
            expected: match arg.domain {
                Domain::Choice(names) => format!("one of {}", names.join(", ")),
                _ => format!("an integer in [{lo}, {hi}]"),
            },
        }),
    }
}

fn parse_reals<T: Real>(
    function: &'static str,
    arg: &Arg,
    dims: usize,
    word: &str,
) -> Result<Vec<T>, WordsError> {
    let parts: Vec<&str> = word.split(',').collect();
    let values: Option<Vec<T>> = if parts.len() == dims {
        parts.iter().map(|p| p.trim().parse::<T>().ok()).collect()
    } else {
        None
    };
    let bad = |expected: String| WordsError::BadValue {
        function,
        arg: arg.name,
        got: word.to_string(),
        expected,
    };
    let values = values.ok_or_else(|| {
        bad(match dims {
            1 => "a number".to_string(),
            2 => "2 numbers as x,y".to_string(),
            _ => "3 numbers as x,y,z".to_string(),
        })
    })?;
    // A finite number past the precision's range would read as infinity without a word.
    for (part, value) in parts.iter().zip(&values) {
        let spelled = part
            .trim()
            .trim_start_matches(['+', '-'])
            .to_ascii_lowercase();
        if !value.is_finite() && !value.is_nan() && spelled != "inf" && spelled != "infinity" {
            return Err(bad(format!(
                "a number within {} (write inf for infinity)",
                if core::mem::size_of::<T>() == 4 {
                    "f32's range, ±3.4028235e38"
                } else {
                    "f64's range, ±1.7976931348623157e308"
                }
            )));
        }
    }
    Ok(values)
}

/// Why `refshade eval`'s words do not make a call. Each message is one line that says what
/// was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum WordsError {
    /// The wrong number of positional arguments.
    Arity {
        /// The function.
        function: &'static str,
        /// Its usage line.
        usage: String,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// An option that this function does not take.
    UnknownOption {
        /// The function.
        function: &'static str,
        /// The option given.
        option: String,
        /// The options it takes.
        valid: String,
    },
    /// A word that is not a value of its argument.
    BadValue {
        /// The function.
        function: &'static str,
        /// The argument.
        arg: &'static str,
        /// The word given.
        got: String,
        /// What the argument takes.
        expected: String,
    },
}

impl fmt::Display for WordsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WordsError::Arity {
                function,
                usage,
                expected,
                got,
            } => {
                let plural = if *expected == 1 { "" } else { "s" };
                write!(
                    f,
                    "{function} takes {expected} argument{plural}, got {got}: expected {usage}"
                )
            }
            WordsError::UnknownOption {
                function,
                option,
                valid,
            } => {
                write!(
                    f,
                    "{function} has no option --{option}; its options: {valid}"
                )
            }
            WordsError::BadValue {
                function,
                arg,
                got,
                expected,
            } => {
                write!(
                    f,
                    "argument {arg} of {function}: expected {expected}, got '{got}'"
                )
            }
        }
    }
}

impl std::error::Error for WordsError {}
