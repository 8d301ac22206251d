//! Benchmark of `refshade check` as a user runs it: `cargo bench -p refshade-cli --bench check`.
//!
//! Runs the release binary as a child process and reports each run's wall time and peak
//! resident memory (the child's own, from `wait4`): the whole catalogue at 10⁶ rows a
//! function, then d_ggx at 10⁶, 10⁷ and 10⁸ rows, whose memory should not grow with the count.
//! Needs an adapter (lavapipe will do); without one, `check` checks the CPU column alone and
//! the first line says so.

#[cfg(unix)]
#[path = "../tests/support/peak.rs"]
mod peak;

#[cfg(unix)]
fn main() {
    let runs: [(&str, Vec<&str>); 4] = [
        ("whole catalogue, 10^6 rows a function", vec!["check"]),
        ("d_ggx, 10^6 rows", vec!["check", "--only", "d_ggx"]),
        (
            "d_ggx, 10^7 rows",
            vec!["check", "--only", "d_ggx", "--count", "10000000"],
        ),
        (
            "d_ggx, 10^8 rows",
            vec!["check", "--only", "d_ggx", "--count", "100000000"],
        ),
    ];
    for (k, (what, args)) in runs.into_iter().enumerate() {
        let run = peak::run(&args);
        if k == 0 {
            println!("{}", run.stdout.lines().next().unwrap_or(""));
            println!("{:<40} {:>8} {:>12}", "run", "wall s", "peak RSS MB");
        }
        println!("{what:<40} {:>8.2} {:>12.0}", run.wall_s, run.peak_mb);
    }
}

#[cfg(not(unix))]
fn main() {
    println!("no benchmark: the peak-memory figure needs wait4 (Unix)");
}
