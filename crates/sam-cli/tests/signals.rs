//! Interrupted runs: SIGINT, SIGTERM and SIGKILL really sent to a child `sam run` midway
//! (and SIGINT/SIGTERM to `sam compare` and `sam report`, which keep both partial tables).
//! The partial table `OUT.csv.partial` must hold the header and whole rows only (every
//! field a number, t on the grid and increasing), `OUT.csv` must not exist, nothing hidden
//! may be left, and the exit code must be 130 (SIGINT), 143 (SIGTERM) or death by SIGKILL.

mod common;

use common::{example, file_len, names_in, send, spawn_sam, wait_until};
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::Child;
use std::time::Duration;

/// A long run (10⁷ rows) of the paper's example writing `s.csv` in `dir`.
fn long_run(dir: &Path, extra: &[&str]) -> Child {
    let file = example("nutation_damper.toml");
    let mut args = vec![
        "run",
        file.to_str().expect("utf-8 path"),
        "-q",
        "-o",
        "s.csv",
    ];
    args.extend(["--t-end", "1000", "--dt", "1e-4"]);
    args.extend(extra);
    spawn_sam(&args, dir)
}

/// Waits until `path` holds more than `bytes` bytes (or 60 s pass).
fn wait_for(path: &Path, bytes: u64) {
    wait_until(
        &format!("{} never grew", path.display()),
        Duration::from_secs(60),
        Duration::from_millis(20),
        || file_len(path) > bytes,
    );
}

/// Checks the partial table: header, then whole rows of numbers with t = k·1e-4 s. Returns
/// the number of rows.
fn check_partial(dir: &Path) -> usize {
    assert!(!dir.join("s.csv").exists(), "s.csv must not be written");
    assert_eq!(
        names_in(dir),
        ["s.csv.partial"],
        "only the partial table, nothing hidden"
    );
    let mut text = std::fs::read_to_string(dir.join("s.csv.partial")).expect("partial table");
    if !text.ends_with('\n') {
        // sam writes whole rows, about a page per write(2); a SIGKILL landing while the
        // kernel copies such a write can cut it, but only where a page of the file ends
        // (Linux checks for a fatal signal between pages). Then, and only then, the last
        // line is incomplete: the file's length is a multiple of the page size.
        assert_eq!(
            text.len() % 4096,
            0,
            "a partial last row not at a page boundary"
        );
        let whole = text.rfind('\n').expect("the header is whole") + 1;
        text.truncate(whole);
    }
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header[..2], ["t", "alpha_deg"]);
    let mut rows = 0;
    for (k, line) in lines.enumerate() {
        let fields: Vec<f64> = line
            .split(',')
            .map(|c| {
                c.parse()
                    .unwrap_or_else(|_| panic!("row {k}: {c:?} is not a number"))
            })
            .collect();
        assert_eq!(fields.len(), header.len(), "row {k} is whole");
        assert!(
            (fields[0] - k as f64 * 1e-4).abs() < 1e-9,
            "row {k}: t = {}",
            fields[0]
        );
        rows += 1;
    }
    rows
}

fn interrupted(signal: libc::c_int, name: &str, code: i32) {
    let dir = tempfile::tempdir().expect("tempdir");
    let child = long_run(dir.path(), &[]);
    wait_for(&dir.path().join("s.csv.partial"), 200_000);
    send(&child, signal);
    let out = child.wait_with_output().expect("sam ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{err}");
    let rows = check_partial(dir.path());
    assert!(rows > 100, "{rows} rows");
    assert!(
        err.contains(&format!("interrupted by {name}"))
            && err.contains(&format!(
                "the {rows} rows computed are kept in s.csv.partial"
            ))
            && err.contains("s.csv was not written"),
        "{err}"
    );
    // The time reads as a person would write it (no 0.06291456000000001).
    let t = err
        .split("at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .unwrap_or("");
    assert!(t.parse::<f64>().is_ok() && t.len() <= 12, "{err}");
}

#[test]
fn regress_sigint_stops_at_a_whole_row_keeps_the_partial_table_exits_130() {
    interrupted(libc::SIGINT, "SIGINT", 130);
}

#[test]
fn regress_sigterm_stops_at_a_whole_row_keeps_the_partial_table_exits_143() {
    interrupted(libc::SIGTERM, "SIGTERM", 143);
}

#[test]
fn regress_sigkill_leaves_whole_rows_only() {
    for wait in [300_000, 3_000_000] {
        let dir = tempfile::tempdir().expect("tempdir");
        let child = long_run(dir.path(), &[]);
        wait_for(&dir.path().join("s.csv.partial"), wait);
        send(&child, libc::SIGKILL);
        let out = child.wait_with_output().expect("sam ends");
        assert_eq!(out.status.signal(), Some(libc::SIGKILL));
        assert!(check_partial(dir.path()) > 100);
    }
}

#[test]
fn regress_forced_stiff_run_is_interruptible() {
    // A spring of 5e16 N/m: DOP853 is refused without --force; with it the run crawls
    // (steps of 1e-7 s) until SIGINT stops it at its last whole row.
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(example("nutation_damper.toml"))
        .expect("example")
        .replace("sigma = 52.748 ", "sigma = 5e16 ");
    std::fs::write(dir.path().join("stiff.toml"), text).expect("write");
    let child = spawn_sam(
        &[
            "run",
            "stiff.toml",
            "-q",
            "-o",
            "s.csv",
            "--force",
            "--method",
            "dop853",
        ],
        dir.path(),
    );
    wait_for(&dir.path().join("s.csv.partial"), 0);
    std::thread::sleep(Duration::from_millis(500));
    send(&child, libc::SIGINT);
    let out = child.wait_with_output().expect("sam ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("kept in s.csv.partial"), "{err}");
    assert!(!dir.path().join("s.csv").exists());
}

/// `sam compare` or `sam report` (`command`) of the paper's example over a long span,
/// writing into the folder `out` of `dir`.
fn long_two_model_run(dir: &Path, command: &str) -> Child {
    let file = example("nutation_damper.toml");
    let f = file.to_str().expect("utf-8 path");
    spawn_sam(
        &[
            command, f, "-q", "-o", "out", "--t-end", "1000000", "--dt", "1", "--force",
        ],
        dir,
    )
}

/// Sends `signal` to a long `sam compare` or `sam report` midway: it must exit with `code`,
/// say what happened, and keep both models' partial tables (the same whole rows in each)
/// and nothing else: no complete table, plot or page, nothing hidden.
fn two_model_run_interrupted(command: &str, signal: libc::c_int, name: &str, code: i32) {
    let dir = tempfile::tempdir().expect("tempdir");
    let child = long_two_model_run(dir.path(), command);
    let out_dir = dir.path().join("out");
    wait_for(&out_dir.join("exact.csv.partial"), 100_000);
    send(&child, signal);
    let out = child.wait_with_output().expect("sam ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert_eq!(names_in(dir.path()), ["out"], "{command}");
    assert_eq!(
        names_in(&out_dir),
        ["exact.csv.partial", "linear.csv.partial"],
        "{command} keeps the partial tables only"
    );
    let rows: Vec<usize> = ["linear.csv.partial", "exact.csv.partial"]
        .iter()
        .map(|name| {
            let text = std::fs::read_to_string(out_dir.join(name)).expect("table");
            assert!(text.ends_with('\n'), "{name} ends in a whole row");
            let mut lines = text.lines();
            let width = lines.next().expect("header").split(',').count();
            for (k, line) in lines.clone().enumerate() {
                let fields: Vec<f64> = line
                    .split(',')
                    .map(|c| c.parse().expect("number"))
                    .collect();
                assert_eq!(fields.len(), width, "{name} row {k} is whole");
                assert_eq!(fields[0], k as f64, "{name} row {k}: t on the grid");
            }
            lines.count()
        })
        .collect();
    assert_eq!(rows[0], rows[1], "both tables hold the same rows");
    assert!(rows[0] > 10, "{rows:?}");
    assert!(
        err.contains(&format!("interrupted by {name} at t = "))
            && err.contains(&format!(
                "the {} rows computed of each model are kept in out/linear.csv.partial and \
                 out/exact.csv.partial",
                rows[0]
            )),
        "{err}"
    );
}

#[test]
fn regress_sigint_stops_compare_keeps_partial_tables_exits_130() {
    two_model_run_interrupted("compare", libc::SIGINT, "SIGINT", 130);
}

#[test]
fn regress_sigterm_stops_compare_keeps_partial_tables_exits_143() {
    two_model_run_interrupted("compare", libc::SIGTERM, "SIGTERM", 143);
}

#[test]
fn regress_sigint_stops_report_keeps_partial_tables_exits_130() {
    two_model_run_interrupted("report", libc::SIGINT, "SIGINT", 130);
}

#[test]
fn regress_sigterm_stops_report_keeps_partial_tables_exits_143() {
    two_model_run_interrupted("report", libc::SIGTERM, "SIGTERM", 143);
}

/// Reviewer's S21: SIGHUP (a closed terminal, a dropped ssh connection) killed sam with
/// the default disposition, leaving the partial table unnamed in any message and torn at
/// whatever write it reached; it is now taken as SIGTERM is, exiting with 129.
#[test]
fn regress_sighup_stops_at_a_whole_row_keeps_the_partial_table_exits_129() {
    interrupted(libc::SIGHUP, "SIGHUP", 129);
}

#[test]
fn regress_sighup_stops_compare_keeps_partial_tables_exits_129() {
    two_model_run_interrupted("compare", libc::SIGHUP, "SIGHUP", 129);
}

#[test]
fn regress_an_interrupted_rerun_says_the_table_there_is_an_earlier_runs() {
    // Reviewer's D5: a finished s.csv survives an interrupted rerun into the same name (the
    // new table is only renamed over it when complete), and sam said "s.csv was not
    // written", so the old s.csv could be read as this run's.
    let dir = tempfile::tempdir().expect("tempdir");
    let earlier = "t,alpha_deg\n0,1\n";
    std::fs::write(dir.path().join("s.csv"), earlier).expect("earlier table");
    let child = long_run(dir.path(), &[]);
    wait_for(&dir.path().join("s.csv.partial"), 200_000);
    send(&child, libc::SIGINT);
    let out = child.wait_with_output().expect("sam ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("s.csv was not written (the s.csv there is an earlier run's, left as it was)"),
        "{err}"
    );
    let kept = std::fs::read_to_string(dir.path().join("s.csv")).expect("s.csv");
    assert_eq!(kept, earlier);
}
