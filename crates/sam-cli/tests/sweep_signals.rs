//! `sam sweep` interrupted by SIGINT or SIGTERM really sent to the child process midway:
//! it stops (the running case at a whole row, not recorded), keeps the finished cases in
//! `OUT.csv.partial`, says so and how to resume, exits with 130 or 143; rerun, it resumes
//! from the partial table and writes the same table as an uninterrupted sweep.

mod common;

use common::{copy_example, sam_ok, send, spawn_sam, wait_until};
use std::path::Path;
use std::time::Duration;

/// 40 cases long enough (t_end = 2000 s) that a signal lands midway.
const SWEEP: &str = r#"
system = "system.toml"
t_end = 2000.0
[vary]
mu = { from = 20.0, to = 400.0, n = 40, log = true }
"#;

/// Rows in `path` (its lines but the header; 0 if absent).
fn rows(path: &Path) -> usize {
    std::fs::read(path).map_or(0, |b| {
        b.iter().filter(|&&c| c == b'\n').count().saturating_sub(1)
    })
}

fn interrupted(signal: libc::c_int, name: &str, code: i32) {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    copy_example("nutation_damper.toml", d, "system.toml");
    std::fs::write(d.join("sweep.toml"), SWEEP).expect("sweep file");
    let args = ["sweep", "sweep.toml", "-o", "out.csv", "--threads", "1"];
    let child = spawn_sam(&args, d);
    let partial = d.join("out.csv.partial");
    wait_until(
        "no rows appeared",
        Duration::from_secs(300),
        Duration::from_millis(10),
        || rows(&partial) >= 3,
    );
    send(&child, signal);
    let out = child.wait_with_output().expect("sam ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(
        !d.join("out.csv").exists(),
        "the sweep finished before the signal"
    );
    let bytes = std::fs::read(&partial).expect("partial table kept");
    assert_eq!(bytes.last(), Some(&b'\n'), "a half row was left");
    let done = rows(&partial);
    assert!((3..40).contains(&done), "{done}");
    assert!(
        err.contains(&format!(
            "interrupted by {name}: {done} of 40 cases are done and kept in out.csv.partial"
        )) && err.contains("out.csv was not written")
            && err.contains(&format!(
                "To resume, run the same command again: sam {}",
                args.join(" ")
            )),
        "{err}"
    );
    // Resumed, it runs the rest and writes the table of an uninterrupted sweep.
    let again = sam_ok(&args, d);
    assert!(
        again.contains(&format!(
            "resumed          {done} cases already in out.csv.partial"
        )),
        "{again}"
    );
    assert!(
        again.contains(&format!("ran              {} cases", 40 - done)),
        "{again}"
    );
    sam_ok(&["sweep", "sweep.toml", "-o", "whole.csv"], d);
    let read = |name: &str| std::fs::read(d.join(name)).expect("table");
    assert!(
        read("whole.csv") == read("out.csv"),
        "resumed table differs"
    );
    assert!(!partial.exists());
}

#[test]
fn regress_sigint_stops_a_sweep_keeps_its_cases_resumes_exits_130() {
    interrupted(libc::SIGINT, "SIGINT", 130);
}

#[test]
fn regress_sigterm_stops_a_sweep_keeps_its_cases_resumes_exits_143() {
    interrupted(libc::SIGTERM, "SIGTERM", 143);
}
