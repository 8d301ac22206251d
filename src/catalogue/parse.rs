//! Reading a call from words, as `refshade eval` and a library caller give it: positional
//! values in argument order, options as (name, value) pairs.

use core::fmt;

use super::{names, Arg, Domain, Entry, Inputs, Shape};
use crate::real::Real;

impl Entry {
    /// Parses command-line words: `positional` in order, and `options` as (name, value)
    /// pairs for the arguments that are options (the others keep their defaults).
    pub fn parse<T: Real>(
        &self,
        positional: &[&str],
        options: &[(&str, &str)],
    ) -> Result<Inputs<T>, InputError> {
        let expected = self.positional().count();
        if positional.len() != expected {
            return Err(InputError::Arity {
                function: self.name,
                usage: self.usage(),
                expected,
                got: positional.len(),
            });
        }
        for (name, _) in options {
            if !self.options().any(|a| a.name == *name) {
                let valid: Vec<String> = self.options().map(|a| format!("--{}", a.name)).collect();
                return Err(InputError::UnknownOption {
                    function: self.name,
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
        for arg in self.args {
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
                (Shape::Uint, Some(w)) => inputs.uints.push(parse_uint(self.name, arg, w)?),
                (shape, Some(w)) => {
                    inputs
                        .reals
                        .extend(parse_reals::<T>(self.name, arg, shape.len(), w)?)
                }
                // Real arguments are positional, and their count was checked above.
                (_, None) => {
                    return Err(InputError::Arity {
                        function: self.name,
                        usage: self.usage(),
                        expected,
                        got: positional.len(),
                    })
                }
            }
        }
        Ok(inputs)
    }
}

pub(super) fn option_values(arg: &Arg) -> String {
    match arg.domain {
        Domain::Choice(names) => names.join("|"),
        _ => "N".to_string(),
    }
}

fn parse_uint(function: &'static str, arg: &Arg, word: &str) -> Result<u32, InputError> {
    let (lo, hi) = arg.domain.accepted();
    let value = match arg.domain {
        Domain::Choice(names) => names.iter().position(|n| *n == word).map(|i| i as u32),
        _ => word.parse::<u32>().ok(),
    };
    match value {
        Some(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(InputError::BadValue {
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
) -> Result<Vec<T>, InputError> {
    let parts: Vec<&str> = word.split(',').collect();
    let values: Option<Vec<T>> = if parts.len() == dims {
        parts.iter().map(|p| p.trim().parse::<T>().ok()).collect()
    } else {
        None
    };
    values.ok_or_else(|| InputError::BadValue {
        function,
        arg: arg.name,
        got: word.to_string(),
        expected: match dims {
            1 => "a number".to_string(),
            2 => "2 numbers as x,y".to_string(),
            _ => "3 numbers as x,y,z".to_string(),
        },
    })
}

/// Why a call could not be made. Each message is one line that says what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InputError {
    /// No catalogue function has this name.
    UnknownFunction {
        /// The name given.
        name: String,
    },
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
    /// Flattened slices of the wrong length (a library caller's error).
    Slots {
        /// The function.
        function: &'static str,
        /// (expected, given) reals.
        reals: (usize, usize),
        /// (expected, given) integers.
        uints: (usize, usize),
    },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::UnknownFunction { name } => {
                write!(
                    f,
                    "unknown function '{name}'; expected one of: {} (see `refshade list`)",
                    names().join(", ")
                )
            }
            InputError::Arity {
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
            InputError::UnknownOption {
                function,
                option,
                valid,
            } => {
                write!(
                    f,
                    "{function} has no option --{option}; its options: {valid}"
                )
            }
            InputError::BadValue {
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
            InputError::Slots {
                function,
                reals,
                uints,
            } => write!(
                f,
                "{function} takes {} reals and {} integers, got {} and {}",
                reals.0, uints.0, reals.1, uints.1
            ),
        }
    }
}

impl std::error::Error for InputError {}
