//! Every way a run can go when the number model cannot decide a comparison: an interval
//! that straddles the other operand may be on either side on some conformant GPU, so the
//! run is repeated once for each sequence of answers (depth first, `true` before `false`),
//! and the caller joins what every path returned.
//!
//! The answers are handed to the model through a per-thread script, installed only while
//! [`every_path`] runs a path: outside it (the `exact` model, or a plain call) an undecided
//! comparison stays an error.

use std::cell::RefCell;

use super::number::Undecided;

/// The answers of one path: those forced by the path's prefix, then `true` for each new
/// comparison, recorded so that the next path can flip the last of them.
struct Script {
    answers: Vec<bool>,
    next: usize,
}

thread_local! {
    static SCRIPT: RefCell<Option<Script>> = const { RefCell::new(None) };
}

/// The answer to an undecided comparison on the path being run, or the error where no path
/// is being run.
pub(crate) fn decide(what: &'static str) -> Result<bool, Undecided> {
    SCRIPT.with(|s| match s.borrow_mut().as_mut() {
        None => Err(Undecided(what)),
        Some(script) => {
            if script.next == script.answers.len() {
                script.answers.push(true);
            }
            script.next += 1;
            Ok(script.answers[script.next - 1])
        }
    })
}

/// The run had more paths than the cap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooManyPaths(pub usize);

/// Uninstalls the script when a path ends, by return or by unwinding.
struct Installed;

impl Drop for Installed {
    fn drop(&mut self) {
        SCRIPT.with(|s| s.borrow_mut().take());
    }
}

/// `run` once for every sequence of answers its undecided comparisons can take, at most
/// `max` times: what each path returned, in order.
pub(crate) fn every_path<R>(
    max: usize,
    mut run: impl FnMut() -> R,
) -> Result<Vec<R>, TooManyPaths> {
    let mut prefix = Vec::new();
    let mut out = Vec::new();
    loop {
        if out.len() == max {
            return Err(TooManyPaths(max));
        }
        SCRIPT.with(|s| {
            *s.borrow_mut() = Some(Script {
                answers: std::mem::take(&mut prefix),
                next: 0,
            })
        });
        let guard = Installed;
        out.push(run());
        let script = SCRIPT
            .with(|s| s.borrow_mut().take())
            .expect("the script of this path");
        drop(guard);
        let mut answers = script.answers;
        answers.truncate(script.next);
        while answers.last() == Some(&false) {
            answers.pop();
        }
        match answers.last_mut() {
            None => return Ok(out),
            Some(last) => *last = false,
        }
        prefix = answers;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sequence_of_answers_is_run_once() {
        let mut seen = Vec::new();
        let paths = every_path(16, || {
            let a = decide("a").unwrap();
            // The second comparison is made on one branch only.
            let b = if a { Some(decide("b").unwrap()) } else { None };
            seen.push((a, b));
        })
        .unwrap();
        assert_eq!(paths.len(), 3);
        assert_eq!(
            seen,
            vec![(true, Some(true)), (true, Some(false)), (false, None)]
        );
        // Outside a run, nothing decides.
        assert_eq!(decide("c"), Err(Undecided("c")));
    }

    #[test]
    fn the_cap_stops_an_explosion() {
        let r = every_path(8, || {
            for _ in 0..10 {
                decide("x").unwrap();
            }
        });
        assert_eq!(r, Err(TooManyPaths(8)));
        assert_eq!(decide("after"), Err(Undecided("after")));
    }
}
