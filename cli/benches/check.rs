//! Benchmark of `refshade check` as a user runs it: `cargo bench -p refshade-cli --bench check`.
//!
//! Runs the release binary as a child process and reports each run's wall time and peak
//! resident memory (the child's own, from `wait4`): the whole catalogue at 10⁶ rows a
//! function, then d_ggx at 10⁶, 10⁷ and 10⁸ rows, whose memory should not grow with the count.
//! Needs an adapter (lavapipe will do); without one, `check` checks the CPU column alone and
//! the figures say so.

use std::process::{Command, Stdio};
use std::time::Instant;

/// Wall seconds and peak resident MB of one `refshade check` run.
#[cfg(unix)]
// The child is reaped by wait4, which also gives its resource usage.
#[allow(clippy::zombie_processes)]
fn run(args: &[&str]) -> (f64, f64, String) {
    let start = Instant::now();
    let child = Command::new(env!("CARGO_BIN_EXE_refshade"))
        .arg("check")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("refshade runs");
    let pid = child.id() as libc::pid_t;
    let output = {
        use std::io::Read;
        let mut s = String::new();
        child
            .stdout
            .expect("piped")
            .read_to_string(&mut s)
            .expect("utf-8 output");
        s
    };
    let mut status = 0;
    // SAFETY: `usage` is a plain C struct that wait4 fills; `pid` is our child, not yet
    // waited for.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4 on the child");
    let wall = start.elapsed().as_secs_f64();
    let adapter = output
        .lines()
        .next()
        .unwrap_or("")
        .trim_start_matches("adapter: ")
        .to_string();
    // ru_maxrss is in KiB on Linux.
    (wall, usage.ru_maxrss as f64 / 1024.0, adapter)
}

#[cfg(unix)]
fn main() {
    let runs: [(&str, Vec<&str>); 4] = [
        ("whole catalogue, 10^6 rows a function", vec![]),
        ("d_ggx, 10^6 rows", vec!["--only", "d_ggx"]),
        (
            "d_ggx, 10^7 rows",
            vec!["--only", "d_ggx", "--count", "10000000"],
        ),
        (
            "d_ggx, 10^8 rows",
            vec!["--only", "d_ggx", "--count", "100000000"],
        ),
    ];
    let mut adapter_shown = false;
    for (what, args) in runs {
        let (wall, rss, adapter) = run(&args);
        if !adapter_shown {
            println!("adapter: {adapter}");
            println!("{:<40} {:>8} {:>12}", "run", "wall s", "peak RSS MB");
            adapter_shown = true;
        }
        println!("{what:<40} {wall:>8.2} {rss:>12.0}");
    }
}

#[cfg(not(unix))]
fn main() {
    println!("no benchmark: the peak-memory figure needs wait4 (Unix)");
}
