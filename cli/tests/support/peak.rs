//! One run of the refshade binary with its peak memory: the child's own maximum resident set
//! (from `wait4`), which `cli/tests/cli.rs` and `cli/benches/check.rs` share.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::Instant;

/// What one run gave: its exit code, its standard output, its wall seconds and its peak
/// resident memory in MB.
// Each user reads the fields it needs.
#[allow(dead_code)]
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub wall_s: f64,
    pub peak_mb: f64,
}

/// Runs `refshade args` and waits for it with `wait4`, which reaps it and gives its usage.
#[allow(clippy::zombie_processes)]
pub fn run(args: &[&str]) -> Run {
    let start = Instant::now();
    let child = Command::new(env!("CARGO_BIN_EXE_refshade"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("refshade runs");
    let pid = child.id() as libc::pid_t;
    let mut stdout = String::new();
    child
        .stdout
        .expect("piped")
        .read_to_string(&mut stdout)
        .expect("utf-8 output");
    let mut status = 0;
    // SAFETY: `usage` is a plain C struct that wait4 fills; `pid` is this process's child,
    // not yet waited for.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4 on the child");
    Run {
        code: if libc::WIFEXITED(status) {
            libc::WEXITSTATUS(status)
        } else {
            -1
        },
        stdout,
        wall_s: start.elapsed().as_secs_f64(),
        // ru_maxrss is in KiB on Linux.
        peak_mb: usage.ru_maxrss as f64 / 1024.0,
    }
}
