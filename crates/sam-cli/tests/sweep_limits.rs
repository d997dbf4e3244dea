//! `sam sweep`'s bounds, checked before any case runs: the work estimate (rows and
//! stability-forced steps per case and in all, the number of cases) refused with its
//! numbers unless `--force`, the hard limit on the number of cases (before anything the
//! size of the case list is allocated), and a bad t_end or dt blamed on the sweep file.

mod common;

use common::{copy_example, sam, sam_ok, text};
use std::path::Path;

/// A folder holding the paper's example as `system.toml` and `sweep` as `sweep.toml`.
fn setup(sweep: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("tempdir");
    copy_example("nutation_damper.toml", dir.path(), "system.toml");
    std::fs::write(dir.path().join("sweep.toml"), sweep).expect("sweep file");
    dir
}

/// Runs `sam sweep sweep.toml -o out.csv EXTRA` expecting a refusal; returns stderr, and
/// checks that nothing was written.
fn refused(d: &Path, extra: &[&str]) -> String {
    let mut args = vec!["sweep", "sweep.toml", "-o", "out.csv"];
    args.extend(extra);
    let out = sam(&args, d);
    let err = text(&out.stderr);
    assert!(!out.status.success(), "accepted: {args:?}");
    assert!(!err.contains("panicked"), "{err}");
    for f in ["out.csv", "out.csv.partial", "out.csv.sweep"] {
        assert!(!d.join(f).exists(), "{f} written");
    }
    err
}

#[test]
fn err_a_sweep_of_absurd_cases_is_refused_with_its_numbers_unless_forced() {
    // One case of 10⁸ rows (it reached 7.9 GB when its rows were held).
    let dir = setup("system = \"system.toml\"\nt_end = 1.0\ndt = 1e-8\n[vary]\nmu = [50.0]\n");
    let err = refused(dir.path(), &[]);
    assert!(
        err.contains("sweep.toml: each case would integrate 100000001 rows (t_end / dt)")
            && err.contains("needs --force"),
        "{err}"
    );
    // A stiff spring under DOP853: the steps, with the case and the time scale that forces
    // them ("auto" takes Kvaerno5 for that case, which no mode limits: sam::work).
    let dir = setup("system = \"system.toml\"\nt_end = 2000.0\n[vary]\nsigma = [50.0, 5e16]\n");
    let err = refused(dir.path(), &["--method", "dop853"]);
    assert!(
        err.contains("sweep.toml: case 1 would take at least")
            && err.contains("DOP853 is stable only for steps below")
            && err.contains("--force"),
        "{err}"
    );
    // Too many cases for one table.
    let dir = setup(
        "system = \"system.toml\"\nt_end = 10.0\n[vary]\nmu = { from = 1.0, to = 2.0, n = 1001 }\n\
         sigma = { from = 1.0, to = 2.0, n = 1000 }\n",
    );
    let err = refused(dir.path(), &[]);
    assert!(
        err.contains("the sweep has 1001000 cases, more than 1000000")
            && err.contains("--shard K/N"),
        "{err}"
    );
    // So many rows in all.
    let dir = setup(
        "system = \"system.toml\"\nt_end = 2000.0\ndt = 0.001\n[vary]\nmu = { from = 1.0, to = \
         2.0, n = 6000 }\n",
    );
    let err = refused(dir.path(), &[]);
    assert!(
        err.contains("the sweep would integrate 1.20e10 rows"),
        "{err}"
    );
}

#[test]
fn regress_force_is_an_option_of_sweep_and_an_ordinary_sweep_states_its_work() {
    let dir = setup("system = \"system.toml\"\nt_end = 20.0\n[vary]\nmu = [50.0, 100.0]\n");
    let d = dir.path();
    let out = sam_ok(&["sweep", "sweep.toml", "-o", "out.csv", "--force"], d);
    // The work line is folded at 80 columns under its field.
    assert!(out.lines().all(|l| l.chars().count() <= 80), "{out}");
    let out = out.replace(&format!("\n{}", " ".repeat(17)), " ");
    assert!(
        out.contains("work             21 rows a case, at least")
            && out.contains("(stiffest of 2 sampled: case")
            && out.contains("42 rows in all"),
        "{out}"
    );
    assert!(d.join("out.csv").exists());
}

#[test]
fn err_more_cases_than_a_sweep_may_have_are_refused_before_allocating() {
    // 10⁹ cases (it reached 627 MB before anything ran): refused at once, even forced.
    let dir = setup(
        "system = \"system.toml\"\n[vary]\nmu = { from = 1.0, to = 2.0, n = 31623 }\nsigma = { \
         from = 1.0, to = 2.0, n = 31623 }\n",
    );
    let err = refused(dir.path(), &["--force"]);
    assert!(
        err.contains("sweep.toml: field `vary`: gives more cases than a sweep may have (10000000"),
        "{err}"
    );
    let dir =
        setup("system = \"system.toml\"\n[vary]\nmu = { from = 1.0, to = 2.0, n = 1000000000 }\n");
    let err = refused(dir.path(), &["--force"]);
    assert!(
        err.contains("field `vary.mu`: n = 1000000000 is more points than a sweep may have"),
        "{err}"
    );
    let dir = setup(
        "system = \"system.toml\"\ncases = 1000000000\nseed = 1\n[vary]\nmu = { normal = [1.0, 0.1] }\n",
    );
    let err = refused(dir.path(), &["--force"]);
    assert!(
        err.contains("field `cases`: = 1000000000 is more cases"),
        "{err}"
    );
}

#[test]
fn err_a_bad_t_end_or_dt_of_the_sweep_is_blamed_on_the_sweep_file() {
    for (body, expected) in [
        (
            "dt = 5.0\nt_end = 2.0\n",
            "sweep.toml: field `dt`: dt = 5 s is longer than t_end = 2 s",
        ),
        (
            // The system file's dt is 1 s.
            "t_end = 0.5\n",
            "sweep.toml: field `t_end`: dt = 1 s is longer than t_end = 0.5 s",
        ),
        (
            "dt = 1e-300\n",
            "sweep.toml: field `dt`: t_end = 2000 s with dt = 1e-300 s gives 2.0e303 output \
             rows (t_end / dt), more than 10¹², beyond what double precision resolves on the \
             grid t = k·dt; lengthen dt (or shorten t_end) (t_end and dt are the sweep's",
        ),
    ] {
        let dir = setup(&format!(
            "system = \"system.toml\"\n{body}[vary]\nmu = [50.0]\n"
        ));
        let err = refused(dir.path(), &["--force"]);
        assert!(err.contains(expected), "{body}\n---\n{err}");
        assert!(
            !err.contains("system.toml"),
            "blames the system file: {err}"
        );
    }
}

/// A subnormal t_end or dt of the sweep file is said as the CLI says `--dt 1e-310`, after
/// the field it is in: it was "field `dt`: t_end must be at least ..." (the field named
/// dt for t_end's fault, and the key repeated), and a t_end of 1e-300 shorter than the
/// system file's dt was shown with 300 zeros.
#[test]
fn err_a_subnormal_t_end_or_dt_of_the_sweep_is_said_as_the_cli_says_it() {
    let why = "must be at least 2.2e-308 s (the smallest normal double), found 1e-310 s: a \
               subnormal number carries fewer digits than a double";
    for (body, expected) in [
        ("dt = 1e-310\n", format!("sweep.toml: field `dt`: {why}")),
        (
            "t_end = 1e-310\n",
            format!("sweep.toml: field `t_end`: {why}"),
        ),
        (
            "t_end = 1e-310\ndt = 1e-310\n",
            format!("sweep.toml: field `t_end`: {why}"),
        ),
        (
            "t_end = 1e-300\n",
            "sweep.toml: field `t_end`: dt = 1 s is longer than t_end = 1e-300 s".to_string(),
        ),
    ] {
        let dir = setup(&format!(
            "system = \"system.toml\"\n{body}[vary]\nmu = [50.0]\n"
        ));
        let err = refused(dir.path(), &[]);
        assert!(err.contains(&expected), "{body}\n---\n{err}");
        assert!(!err.contains("000000"), "{err}");
    }
}

#[test]
fn err_a_sweep_whose_system_is_a_sweep_file_says_so() {
    // It said "this looks like a sweep file: run it with `sam sweep FILE`" of the file
    // given to `sam sweep`.
    let dir = setup("system = \"inner.toml\"\n[vary]\nmu = [50.0]\n");
    std::fs::write(
        dir.path().join("inner.toml"),
        "system = \"system.toml\"\n[vary]\nmu = [50.0]\n",
    )
    .expect("inner sweep");
    let err = refused(dir.path(), &[]);
    let inner = dir.path().join("inner.toml");
    assert!(
        err.starts_with(&format!(
            "error: sweep.toml: field `system`: names {}, which is a sweep file (it has \
             `system` and [vary]), not a system file",
            inner.strip_prefix(dir.path()).unwrap_or(&inner).display()
        )),
        "{err}"
    );
    assert!(!err.contains("run it with"), "{err}");
}

#[test]
fn err_a_whole_number_out_of_range_names_the_range() {
    // It said "must be a whole number, found the whole number 99999999999999999999999".
    let dir = setup(
        "system = \"system.toml\"\ncases = 99999999999999999999999\nseed = 1\n[vary]\n\
         mu = { uniform = [50.0, 60.0] }\n",
    );
    let err = refused(dir.path(), &[]);
    assert!(
        err.starts_with(
            "error: sweep.toml: field `cases`: the whole number 99999999999999999999999 is \
             out of range: this field takes a whole number from 1 to 10000000"
        ),
        "{err}"
    );
}

#[test]
fn err_sweep_values_are_echoed_as_written_and_ranges_are_the_fields_own() {
    // Reviewer's R9 and the same class: a count of float round-off digits, a seed told the
    // range of i64 (negative seeds included), "must be two numbers" of two numbers, and
    // serde's wrapper of a spanned value in the field's path.
    let draw = "cases = 2\nseed = 1\n";
    for (body, expected) in [
        (
            "[vary]\nmu = { from = 1, to = 2, n = 10000000 }\nsigma = { from = 1, to = 2, n = \
             10000000 }\na = { from = 1, to = 2, n = 10000000 }\nm_P = { from = 1, to = 2, n = \
             10000000 }\nL1 = { from = 1, to = 2, n = 10000000 }\n",
            "field `vary`: gives more cases than a sweep may have (10000000 at most; this one \
             gives 1e35:",
        ),
        (
            "cases = 2\nseed = 18446744073709551615\n[vary]\nmu = { uniform = [1, 2] }\n",
            "field `seed`: the whole number 18446744073709551615 is out of range: this field \
             takes a whole number from 0 to 9223372036854775807",
        ),
        (
            "cases = 2\nseed = -1\n[vary]\nmu = { uniform = [1, 2] }\n",
            "field `seed`: must be a whole number from 0 to 9223372036854775807, found -1",
        ),
        (
            "[vary]\nmu = { uniform = [0, inf] }\n",
            "field `vary.mu`: `uniform` must be two finite numbers [LO, HI], found [0, inf]",
        ),
        (
            "[vary]\nmu = { normal = [1.0] }\n",
            "field `vary.mu`: `normal` must be two numbers [MEAN, SD], found a list of 1 number",
        ),
        (
            "[vary]\nmu = { from = 1e300, to = 1e200, n = 3 }\n",
            "field `vary.mu`: empty range: from (1e300) must be less than to (1e200)",
        ),
        (
            "[vary]\nmu = [50.0, \"2*a\"]\n",
            "field `vary.mu`: a list must hold finite numbers only; item 2 is the text \"2*a\"",
        ),
        (
            "[vary]\nmu = { from = 1, to = 2, n = 3.0 }\n",
            "field `vary.mu`: `n` must be a whole number (the number of points), found the \
             number 3.0",
        ),
        (
            "[vary]\nmu = { from = 1, to = 2, n = 99999999999999999999999 }\n",
            "field `vary.mu.n`: the whole number 99999999999999999999999 is out of range: this \
             field takes a whole number from 2 to 10000000",
        ),
        (
            "[vary]\nmu = [1, 99999999999999999999999]\n",
            "field `vary.mu[2]`: the whole number 99999999999999999999999 is beyond the whole \
             numbers a TOML file holds",
        ),
        (
            "[vary]\n\"m\\u001bP\" = [1.0]\n",
            "field `vary.m<U+001B>P`: system.toml: `m<U+001B>P` is neither a parameter",
        ),
    ] {
        let body = if body.starts_with("cases") {
            body.to_string()
        } else if body.contains("uniform") || body.contains("normal") {
            format!("{draw}{body}")
        } else {
            body.to_string()
        };
        let dir = setup(&format!("system = \"system.toml\"\nt_end = 20.0\n{body}"));
        let err = refused(dir.path(), &[]);
        assert!(
            err.starts_with(&format!("error: sweep.toml: {expected}")),
            "{body}\n---\n{err}"
        );
        assert!(
            !err.contains("serde") && !err.contains('\u{1b}'),
            "{body}\n---\n{err}"
        );
    }
}
