//! `sam stability` stopped by a real SIGINT or SIGTERM sent to a child: a design chart
//! (`--vary`) and a single analysis of a large model must end within seconds with 130 or
//! 143, say so, and leave nothing in the folder (no chart, no plot, nothing hidden).
//!
//! The children start with SIGINT ignored, as a shell starts a background job (`sam … &`):
//! that is how the reviewer saw the chart run to its end after Ctrl-C. A program that
//! never installs its own handler inherits the ignored disposition.

mod common;

use common::{example, names_in, sam_command, send};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

/// `sam stability ARGS` in `dir`, SIGINT ignored as in a background job.
fn start(args: &[&str], dir: &Path) -> Child {
    let mut command = sam_command(&[&["stability"], args].concat(), dir);
    // SAFETY: signal(2) is async-signal-safe; the closure touches nothing else.
    unsafe {
        command.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_IGN);
            Ok(())
        });
    }
    command.spawn().expect("sam starts")
}

/// Sends `signal` after `after`, then waits: the exit code, stdout, stderr and how long
/// sam took to end after the signal.
fn stop(
    child: Child,
    signal: libc::c_int,
    after: Duration,
) -> (Option<i32>, String, String, Duration) {
    std::thread::sleep(after);
    let sent = Instant::now();
    send(&child, signal);
    let out = child.wait_with_output().expect("sam ends");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
        sent.elapsed(),
    )
}

/// The largest chart allowed runs for minutes; a signal 1.5 s in must end it at once.
fn chart_stopped(signal: libc::c_int, name: &str, code: i32) {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let child = start(
        &[
            file.to_str().expect("utf-8 path"),
            "--vary",
            "sigma=1..10:1000",
            "--vary",
            "mu=1..10:1000",
            "-o",
            "c.csv",
            "--plot",
            "c.png",
        ],
        dir.path(),
    );
    let (rc, stdout, stderr, took) = stop(child, signal, Duration::from_millis(1500));
    assert_eq!(rc, Some(code), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "interrupted by {name}: the chart was stopped; c.csv was not written, nor the plot"
        )),
        "{stderr}"
    );
    assert!(stdout.is_empty(), "{stdout}");
    assert!(took < Duration::from_secs(20), "took {took:?}");
    assert!(
        names_in(dir.path()).is_empty(),
        "{:?}",
        names_in(dir.path())
    );
}

#[test]
fn err_sigint_stops_a_design_chart_and_writes_nothing() {
    chart_stopped(libc::SIGINT, "SIGINT", 130);
}

#[test]
fn err_sigterm_stops_a_design_chart_and_writes_nothing() {
    chart_stopped(libc::SIGTERM, "SIGTERM", 143);
}

/// A boom of 100 elements (n = 200) takes minutes to analyse (the exact model's
/// linearization); a SIGINT 2 s in must end it at once.
#[test]
fn err_sigint_stops_a_single_analysis_of_a_large_model() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = sam::problems::boom(100, "lumped", "damping_ratio = 0.01", 10.0, 0.1);
    let file = dir.path().join("b100.toml");
    std::fs::write(&file, text).expect("write the boom");
    let child = start(&["b100.toml"], dir.path());
    let (rc, stdout, stderr, took) = stop(child, libc::SIGINT, Duration::from_secs(2));
    assert_eq!(rc, Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted by SIGINT: the analysis was stopped; nothing was written"),
        "{stderr}"
    );
    assert!(
        stdout.is_empty(),
        "the analysis ended before the signal: {stdout}"
    );
    assert!(took < Duration::from_secs(20), "took {took:?}");
    assert_eq!(names_in(dir.path()), ["b100.toml"]);
}
