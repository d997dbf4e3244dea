//! Every run is bounded or explained: the runaway inputs (a spring of 5e16 N/m, a
//! near-zero mass, t_end = 1e12 s with a coarse dt, 10⁸ rows) are refused before any work
//! with the numbers that make them absurd and the way to insist (`--force`); a negative
//! spring, which the estimate cannot see, stops in bounded time with the rows it computed.

mod common;

use common::{example, sam, text};
use std::path::Path;

/// The paper's example with `from` replaced by `to`, written to `dir/name`.
fn variant(dir: &Path, name: &str, from: &str, to: &str) {
    let source = std::fs::read_to_string(example("nutation_damper.toml")).expect("example");
    assert!(source.contains(from), "{from}");
    std::fs::write(dir.join(name), source.replace(from, to)).expect("write");
}

/// Runs `sam run name args…` and returns stderr, checking it failed and wrote nothing.
fn refused(dir: &Path, name: &str, args: &[&str]) -> String {
    let before = std::fs::read_dir(dir).expect("dir").count();
    let mut all = vec!["run", name, "-q", "-o", "out.csv"];
    all.extend_from_slice(args);
    let out = sam(&all, dir);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(
        std::fs::read_dir(dir).expect("dir").count(),
        before,
        "nothing written"
    );
    err
}

#[test]
fn err_stiff_spring_is_refused_with_its_mode_period_against_dt() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "stiff.toml", "sigma = 52.748 ", "sigma = 5e16 ");
    let err = refused(dir.path(), "stiff.toml", &[]);
    for part in [
        "stiff.toml: the run would take at least 1.79e10 integrator steps",
        "more than the budget of 1e8",
        "mode 3.13e7 rad/s",
        "2π/rate = 2.01e-7 s",
        "per 1 s output interval",
        "A larger dt does not help",
        "--force",
    ] {
        assert!(err.contains(part), "{part}: {err}");
    }
}

#[test]
fn err_near_zero_mass_is_refused_with_its_time_scale() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "light.toml", "m_P = 52.748 ", "m_P = 1e-12 ");
    let err = refused(dir.path(), "light.toml", &[]);
    assert!(
        err.contains("the run would take at least") && err.contains("2π/rate = 5.96e-14 s"),
        "{err}"
    );
    assert!(err.contains("--force"), "{err}");
}

#[test]
fn err_very_long_run_with_coarse_dt_is_refused_with_its_step_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "p.toml", "t_end = 2000.0 ", "t_end = 1e12 ");
    let err = refused(dir.path(), "p.toml", &["--dt", "1e6"]);
    assert!(
        err.contains("the run would take at least 5.91e11 integrator steps")
            && err.contains("per 1000000 s output interval")
            && err.contains("shorten t_end"),
        "{err}"
    );
}

#[test]
fn err_hundred_million_rows_are_refused_with_the_table_size() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "p.toml", "t_end = 2000.0 ", "t_end = 1.0 ");
    let err = refused(dir.path(), "p.toml", &["--dt", "1e-8"]);
    assert!(
        err.contains("the run would write 100000001 rows (t_end / dt), a table of about")
            && err.contains("GB; more than 20000000 rows needs --force"),
        "{err}"
    );
    // compare and report check the same estimate before any work.
    for cmd in ["compare", "report"] {
        let out = sam(&[cmd, "p.toml", "-q", "--dt", "1e-8"], dir.path());
        let err = text(&out.stderr);
        assert!(
            !out.status.success() && err.contains("needs --force"),
            "{cmd}: {err}"
        );
    }
}

#[test]
fn regress_negative_spring_stops_in_bounded_time_keeping_its_rows() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "neg.toml", "sigma = 52.748 ", "sigma = -10000 ");
    let out = sam(&["run", "neg.toml", "-q", "-o", "out.csv"], dir.path());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("integration stopped at t = ")
            && err.contains("would need about")
            && err.contains("more than the budget")
            && err.contains("rows computed are kept in out.csv.partial"),
        "{err}"
    );
    assert!(!dir.path().join("out.csv").exists());
    let table = std::fs::read_to_string(dir.path().join("out.csv.partial")).expect("partial");
    assert!(table.lines().count() >= 2, "header and the row at t = 0");
}
