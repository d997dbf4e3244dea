//! A signal acts within seconds on a slow model: SIGTERM really sent to a child
//! `sam run examples/large_boom.toml` (n = 1000, Kvaerno5) soon after its table appears,
//! while it sets up and takes its first steps (a Jacobian of 2n + 4 dual products and an
//! LU each time the Newton matrix is refreshed). It exits with 143 and keeps the partial
//! table. Measured: 0.35 s from SIGTERM to exit when sent 3 s after the table appeared,
//! 2.3 s when sent after 0.3 s, during the set-up before the first step, which does not
//! poll the flag. That the implicit methods poll it inside each step (every right-hand side,
//! Jacobian product, factorization and solve) is proven by counting evaluations:
//! `integrate_bounds::regress_the_implicit_methods_poll_the_stop_flag_in_every_evaluation`.

mod common;

use common::example;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Most time from SIGTERM to exit: a few evaluations (a right-hand side at n = 1000 takes
/// about a millisecond) and the table's rename, with a wide margin for a loaded machine.
const MOST_S: f64 = 5.0;

#[test]
fn regress_sigterm_stops_the_large_boom_within_seconds() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("large_boom.toml");
    let child = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args([
            "run",
            file.to_str().expect("utf-8 path"),
            "-q",
            "-o",
            "b.csv",
        ])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sam starts");
    // The partial table appears when the integration starts (its header and row 0).
    let partial = dir.path().join("b.csv.partial");
    let start = Instant::now();
    while std::fs::metadata(&partial).map_or(0, |m| m.len()) == 0 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the integration never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let pid = libc::pid_t::try_from(child.id()).expect("pid fits");
    let sent = Instant::now();
    // SAFETY: kill(2) with the pid of our own child and a valid signal number.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGTERM) }, 0, "kill failed");
    let out = child.wait_with_output().expect("sam ends");
    let took_s = sent.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(143), "{err}");
    assert!(err.contains("kept in b.csv.partial"), "{err}");
    assert!(
        took_s < MOST_S,
        "SIGTERM took {took_s:.2} s to act (at most {MOST_S} s)"
    );
    assert!(!dir.path().join("b.csv").exists());
}
