//! A signal while `run --plot` or `compare --plot` draws its plot from the finished tables
//! (reading them back, the rigid-body run, drawing: seconds for a long table) ends sam at
//! once with 130 or 143: the tables are kept whole under their final names, no plot and no
//! `.partial` of it are left, and stderr says so. Real child processes, signalled while
//! they read their finished table back (seen in /proc: a second open file on it beside the
//! lock that holds it).

mod common;

use common::{example, names_in, send, spawn_sam, text, wait_until};
use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

/// How many of `child`'s open files are `table` (/proc/PID/fd).
fn opened(child: &Child, table: &Path) -> usize {
    let Ok(fds) = std::fs::read_dir(format!("/proc/{}/fd", child.id())) else {
        return 0;
    };
    fds.filter_map(|fd| std::fs::read_link(fd.ok()?.path()).ok())
        .filter(|target| target == table)
        .count()
}

/// Waits until `child` reads `table` back to draw its plot: the table is complete (renamed
/// into place) and open twice (the lock holding it, and the reader).
fn wait_drawing(child: &Child, table: &Path) {
    let table = table.to_path_buf();
    wait_until(
        "sam never read its table back to draw the plot",
        Duration::from_secs(120),
        Duration::from_millis(1),
        || table.exists() && opened(child, &table) >= 2,
    );
}

/// Rows of data in the table at `path`.
fn rows(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .expect("the table is kept")
        .lines()
        .count()
        - 1
}

/// Sends `signal` to `child`, which is drawing, and checks that it ends promptly with
/// `code`, saying `kept` and that the plot was not drawn.
fn stopped_drawing(child: Child, signal: libc::c_int, name: &str, code: i32, kept: &str) {
    send(&child, signal);
    let sent = Instant::now();
    let out = child.wait_with_output().expect("sam ends");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(
        err.contains(&format!(
            "interrupted by {name}: {kept}; the plot was not drawn"
        )),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        sent.elapsed() < Duration::from_secs(20),
        "sam took {:?} to end",
        sent.elapsed()
    );
}

fn run_stopped_while_drawing(signal: libc::c_int, name: &str, code: i32) {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let file = file.to_str().expect("utf-8 path");
    // 500,001 rows: about a second to read back and draw.
    let args = [
        "run", file, "-q", "-o", "s.csv", "--plot", "s.png", "--t-end", "2000", "--dt", "0.004",
    ];
    let child = spawn_sam(&args, dir.path());
    let table = dir.path().join("s.csv");
    wait_drawing(&child, &table);
    stopped_drawing(child, signal, name, code, "the table s.csv is complete");
    assert_eq!(names_in(dir.path()), ["s.csv"], "no plot, nothing hidden");
    assert_eq!(rows(&table), 500_001);
}

#[test]
fn regress_sigint_while_run_draws_its_plot_ends_sam_keeping_the_table() {
    run_stopped_while_drawing(libc::SIGINT, "SIGINT", 130);
}

#[test]
fn regress_sigterm_while_run_draws_its_plot_ends_sam_keeping_the_table() {
    run_stopped_while_drawing(libc::SIGTERM, "SIGTERM", 143);
}

#[test]
fn regress_sigint_while_compare_draws_its_plot_ends_sam_keeping_both_tables() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let file = file.to_str().expect("utf-8 path");
    let args = [
        "compare", file, "-q", "-o", "c", "--plot", "c.svg", "--t-end", "2000", "--dt", "0.01",
    ];
    let child = spawn_sam(&args, dir.path());
    let c = dir.path().join("c");
    wait_drawing(&child, &c.join("exact.csv"));
    stopped_drawing(
        child,
        libc::SIGINT,
        "SIGINT",
        130,
        "the tables c/linear.csv and c/exact.csv are complete",
    );
    assert_eq!(names_in(dir.path()), ["c"], "no plot, nothing hidden");
    assert_eq!(names_in(&c), ["exact.csv", "linear.csv"]);
    for table in ["linear.csv", "exact.csv"] {
        assert_eq!(rows(&c.join(table)), 200_001);
    }
}

#[test]
fn regress_sigint_while_sam_plot_draws_ends_it_leaving_no_plot_and_no_partial() {
    // `sam plot` had no signal handling: SIGINT killed it by default, and one during the
    // write left s.png.partial behind.
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let file = file.to_str().expect("utf-8 path");
    let args = [
        "run", file, "-q", "-o", "s.csv", "--t-end", "2000", "--dt", "0.004",
    ];
    let made = common::sam(&args, dir.path());
    assert!(made.status.success(), "{}", text(&made.stderr));
    let table = dir.path().join("s.csv");
    let child = spawn_sam(&["plot", "s.csv", "-o", "s.png"], dir.path());
    wait_until(
        "sam plot never opened its table",
        Duration::from_secs(120),
        Duration::from_millis(1),
        || opened(&child, &table) >= 1,
    );
    send(&child, libc::SIGINT);
    let out = child.wait_with_output().expect("sam ends");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted by SIGINT: the plot was not drawn"),
        "{err}"
    );
    assert_eq!(names_in(dir.path()), ["s.csv"], "no plot, nothing hidden");
    assert_eq!(rows(&table), 500_001);
}
