//! `sam stability` stopped by a real SIGINT or SIGTERM sent to a child: a design chart
//! (`--vary`) and a single analysis of a large model must end within seconds with 130 or
//! 143 and say so. The chart keeps the points finished, in the chart's order, in
//! `CHART.csv.partial` (the header, then whole rows) and writes no `CHART.csv` and no plot;
//! the single analysis leaves nothing in the folder (nothing hidden either).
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

/// The chart of the stopped tests: 200 × 200 points of the paper's damper, some seconds
/// of work (a bounded run if a signal were missed).
const SIGMA: &str = "sigma=1..10:200";
const MU: &str = "mu=1..10:200";

/// Checks `c.csv.partial` in `dir`: the header, then whole rows, each the chart's next
/// point in order (the grid's first points, the last range fastest). Returns the rows.
fn chart_prefix(dir: &Path) -> usize {
    use sam::stability::chart::Range;
    let text = std::fs::read_to_string(dir.join("c.csv.partial")).expect("the partial chart");
    assert!(text.ends_with('\n'), "a torn last row");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("sigma,mu,max_re,efold_s,verdict"));
    let sigma = Range::parse(SIGMA).expect("range").values();
    let mu = Range::parse(MU).expect("range").values();
    let grid = sigma.iter().flat_map(|s| mu.iter().map(move |m| (*s, *m)));
    let mut rows = 0;
    for (k, (line, (s, m))) in lines.zip(grid).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 5, "row {k} is whole: {line}");
        let value = |c: &str| -> f64 { c.parse().unwrap_or_else(|_| panic!("row {k}: {line}")) };
        assert_eq!(
            (value(cells[0]), value(cells[1])),
            (s, m),
            "row {k} out of order"
        );
        assert!(value(cells[2]).is_finite(), "row {k}: {line}");
        assert_eq!(cells[4], "unstable", "row {k}: {line}");
        rows += 1;
    }
    assert_eq!(rows, text.lines().count() - 1, "more rows than points");
    rows
}

/// A chart stopped midway keeps the points finished, in order, in `c.csv.partial`,
/// says how many of the 40 000 are kept, and writes neither `c.csv` nor the plot.
fn chart_stopped(signal: libc::c_int, name: &str, code: i32) {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let child = start(
        &[
            file.to_str().expect("utf-8 path"),
            "--vary",
            SIGMA,
            "--vary",
            MU,
            "-o",
            "c.csv",
            "--plot",
            "c.png",
        ],
        dir.path(),
    );
    // Stopped once rows have reached the file (at least every half second).
    let partial = dir.path().join("c.csv.partial");
    common::wait_until(
        "the chart's table never grew",
        Duration::from_secs(60),
        Duration::from_millis(10),
        || common::file_len(&partial) > 2000,
    );
    let (rc, stdout, stderr, took) = stop(child, signal, Duration::ZERO);
    assert_eq!(
        rc,
        Some(code),
        "the chart was not stopped: {stderr}{stdout}"
    );
    assert!(stdout.is_empty(), "{stdout}");
    assert!(took < Duration::from_secs(20), "took {took:?}");
    assert_eq!(names_in(dir.path()), ["c.csv.partial"], "no c.csv, no plot");
    let rows = chart_prefix(dir.path());
    assert!(rows < 40_000, "{rows}");
    assert!(
        stderr.contains(&format!(
            "interrupted by {name}: the chart was stopped; the {rows} of 40000 points finished \
             are kept in c.csv.partial; c.csv was not written, nor the plot"
        )),
        "{stderr}"
    );
}

#[test]
fn err_sigint_stops_a_design_chart_keeping_the_points_finished_in_order() {
    chart_stopped(libc::SIGINT, "SIGINT", 130);
}

#[test]
fn err_sigterm_stops_a_design_chart_keeping_the_points_finished_in_order() {
    chart_stopped(libc::SIGTERM, "SIGTERM", 143);
}

/// SIGKILL, which sam cannot see: the partial chart still holds the header and whole rows
/// of the first points, in order (each row reaches the file in one write).
#[test]
fn regress_sigkill_leaves_a_design_chart_of_whole_rows() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let child = start(
        &[
            file.to_str().expect("utf-8 path"),
            "--vary",
            SIGMA,
            "--vary",
            MU,
            "-o",
            "c.csv",
        ],
        dir.path(),
    );
    let partial = dir.path().join("c.csv.partial");
    common::wait_until(
        "the chart's table never grew",
        Duration::from_secs(60),
        Duration::from_millis(10),
        || common::file_len(&partial) > 2000,
    );
    let (rc, _, _, _) = stop(child, libc::SIGKILL, Duration::ZERO);
    assert_eq!(rc, None, "killed");
    assert_eq!(names_in(dir.path()), ["c.csv.partial"]);
    assert!(chart_prefix(dir.path()) > 10);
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
