//! `sam::report::Report::write` under its caller's limits: the step budget of
//! [`sam::report::Options::max_steps`] (what `sam report --force` lifts) and the stop flag
//! (SIGINT/SIGTERM in the CLI), which ends the report at a whole row, keeps the partial
//! tables and writes no page; and the streamed report's figures and tables against the
//! comparison of two runs held in memory.

mod common;

use common::system;
use sam::compare::Comparison;
use sam::error::IntegrationFailure;
use sam::model::System;
use sam::problems::NUTATION_DAMPER;
use sam::report::{Options, Report};
use sam::SamError;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

fn options(max_steps: u64) -> Options {
    Options {
        threshold_deg: 0.2,
        command_line: "test".into(),
        input_name: "test.toml".into(),
        input_text: NUTATION_DAMPER.into(),
        max_steps,
    }
}

/// The whole report of `s` into `dir`: no step budget, never stopped.
fn whole_report(s: &System, dir: &Path) -> Report {
    Report::write(s, &options(u64::MAX), dir, &|| false, &mut |_, _| {})
        .expect("no budget, no stop: the whole report")
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    names
}

/// Lines of a table (header included), each whole.
fn lines(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).expect("table");
    assert!(
        text.ends_with('\n'),
        "{} ends in a whole row",
        path.display()
    );
    text.lines().count()
}

#[test]
fn regress_report_spends_no_more_steps_than_its_budget() {
    let s = system(NUTATION_DAMPER);
    let dir = tempfile::tempdir().expect("tempdir");
    // The linear run alone takes about 4000 steps.
    let err = Report::write(&s, &options(1000), dir.path(), &|| false, &mut |_, _| {})
        .expect_err("over budget");
    match &err {
        SamError::Integration {
            reason: IntegrationFailure::StepBudgetSpent { steps, .. },
            ..
        } => assert_eq!(*steps, 1000),
        other => panic!("{other}"),
    }
    assert!(err
        .to_string()
        .contains("computed of each model are kept in"));
    assert_eq!(
        listing(dir.path()),
        ["exact.csv.partial", "linear.csv.partial"]
    );
    let report = whole_report(&s, dir.path());
    assert!(report.page().is_ok() && report.differences.is_some());
    assert_eq!(
        listing(dir.path()),
        ["exact.csv", "linear.csv", "report.html"]
    );
}

#[test]
fn val_streamed_report_equals_the_comparison_of_runs_held_in_memory() {
    let s = system(NUTATION_DAMPER);
    let dir = tempfile::tempdir().expect("tempdir");
    let report = whole_report(&s, dir.path());
    let c = Comparison::run(&s, 0.2, &mut |_, _| {}).expect("comparison");
    assert_eq!(report.differences.as_ref(), Some(&c.differences));
    assert_eq!(report.verdict(), c.verdict());
    for (name, traj) in [("linear.csv", &c.linear), ("exact.csv", &c.exact)] {
        let written = std::fs::read(dir.path().join(name)).expect("table");
        let held = sam::output::to_csv(&traj.rows, s.coordinates()).expect("csv");
        assert!(
            written == held,
            "{name} differs from the run held in memory"
        );
    }
}

#[test]
fn regress_report_stops_on_request_at_a_whole_row() {
    let s = system(NUTATION_DAMPER);
    let polls = AtomicU64::new(0);
    let count = || polls.fetch_add(1, Ordering::Relaxed) == u64::MAX;
    let whole = tempfile::tempdir().expect("tempdir");
    Report::write(&s, &options(u64::MAX), whole.path(), &count, &mut |_, _| {})
        .expect("never stopped");
    let total = polls.load(Ordering::Relaxed);
    // Early: while both models run; 5 polls before the end: in the rigid-body run, last.
    for (polls_before_stop, tables_complete) in [(50, false), (total - 5, true)] {
        let dir = tempfile::tempdir().expect("tempdir");
        let polls = AtomicU64::new(0);
        let stop = || polls.fetch_add(1, Ordering::Relaxed) >= polls_before_stop;
        let report = Report::write(&s, &options(u64::MAX), dir.path(), &stop, &mut |_, _| {})
            .expect("stopped, not failed");
        assert!(
            matches!(report.page(), Err(SamError::Stopped { .. })),
            "no page after {polls_before_stop} of {total} polls"
        );
        assert_eq!(report.tables_complete, tables_complete);
        let names = if tables_complete {
            ["exact.csv", "linear.csv"]
        } else {
            ["exact.csv.partial", "linear.csv.partial"]
        };
        assert_eq!(listing(dir.path()), names);
        let rows: Vec<usize> = names.iter().map(|n| lines(&dir.path().join(n))).collect();
        assert_eq!(rows[0], rows[1], "both tables hold the same rows");
        assert_eq!(rows[0] as u64, report.rows + 1);
        let all = s.integration().rows();
        assert_eq!(report.rows == all, tables_complete, "{} rows", report.rows);
    }
}
