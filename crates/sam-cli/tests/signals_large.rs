//! A signal acts within seconds on a slow model: SIGTERM really sent to a child
//! `sam run examples/large_boom.toml` (n = 1000, Kvaerno5) soon after its table appears,
//! while it sets up and takes its first steps (a Jacobian of 2n + 4 dual products and an
//! LU each time the Newton matrix is refreshed). It exits with 143 and keeps the partial
//! table. Measured: 0.35 s from SIGTERM to exit when sent 3 s after the table appeared,
//! 2.3 s when sent after 0.3 s, during the set-up before the first step, which does not
//! poll the flag. That the implicit methods poll it inside each step (every right-hand side,
//! Jacobian product, factorization and solve) is proven by counting evaluations:
//! `integrate_bounds::regress_the_implicit_methods_poll_the_stop_flag_in_every_evaluation`.
//!
//! Before the table exists (loading the file, building the engine and its time scales:
//! about 3 s of CPU at n = 1000) a signal ends sam at once with 143 and says nothing was
//! written (a watcher thread acts on it: the set-up polls no flag). Measured at load 10:
//! SIGTERM 0.3, 1 and 2 s after the handlers were installed took 0.02-0.06 s to act; sent
//! 0-1 s after the table appeared, 0.09-0.24 s. Before, the handlers were installed only
//! after the set-up, so a signal during it killed sam by the default action (no message,
//! no exit code 143).

mod common;

use common::{example, file_len, names_in, send, spawn_sam, wait_until};
use std::time::{Duration, Instant};

/// Most time from SIGTERM to exit: a few evaluations (a right-hand side at n = 1000 takes
/// about a millisecond) and the table's rename, with a wide margin for a loaded machine.
const MOST_S: f64 = 5.0;

#[test]
fn regress_sigterm_stops_the_large_boom_within_seconds() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("large_boom.toml");
    let f = file.to_str().expect("utf-8 path");
    let child = spawn_sam(&["run", f, "-q", "-o", "b.csv"], dir.path());
    // The partial table appears when the integration starts (its header and row 0).
    let partial = dir.path().join("b.csv.partial");
    wait_until(
        "the integration never started",
        Duration::from_secs(120),
        Duration::from_millis(20),
        || file_len(&partial) > 0,
    );
    std::thread::sleep(Duration::from_millis(300));
    let sent = Instant::now();
    send(&child, libc::SIGTERM);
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

/// Whether `pid` catches SIGTERM (bit 15 of `SigCgt` in /proc/PID/status): its handlers are
/// installed, so a SIGTERM sent now tests sam's reaction, not the default action.
fn catches_sigterm(pid: u32) -> bool {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigCgt:"))
        .and_then(|mask| u64::from_str_radix(mask.trim(), 16).ok())
        .is_some_and(|mask| mask & (1 << (libc::SIGTERM - 1)) != 0)
}

/// SIGTERM during the set-up (0.3 s after sam installed its handlers, well before the
/// table appears) ends sam with 143 at once, saying nothing was written, and leaves no
/// file. The bound is loose for a loaded machine; before, the set-up did not react at all.
#[test]
fn regress_sigterm_during_the_large_boom_set_up_acts_at_once() {
    const SETUP_MOST_S: f64 = 1.5;
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("large_boom.toml");
    let f = file.to_str().expect("utf-8 path");
    let mut child = spawn_sam(&["run", f, "-q", "-o", "b.csv"], dir.path());
    let start = Instant::now();
    while !catches_sigterm(child.id()) {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("sam ended before installing its handlers: {status}");
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "sam never installed its signal handlers"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(300));
    let partial = dir.path().join("b.csv.partial");
    let sent = Instant::now();
    let table_before = partial.exists();
    send(&child, libc::SIGTERM);
    let out = child.wait_with_output().expect("sam ends");
    let took_s = sent.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !table_before,
        "the set-up took under 0.3 s: the signal came during the integration"
    );
    assert_eq!(out.status.code(), Some(143), "{err}");
    assert!(
        err.contains("interrupted by SIGTERM: the run was being set up; nothing was computed")
            && err.contains("b.csv was not written"),
        "{err}"
    );
    assert!(
        took_s < SETUP_MOST_S,
        "SIGTERM during the set-up took {took_s:.2} s to act (at most {SETUP_MOST_S} s)"
    );
    let left = names_in(dir.path());
    assert!(left.is_empty(), "files left: {left:?}");
}
