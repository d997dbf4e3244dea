//! Every run is bounded or explained: the runaway inputs (a spring of 5e16 N/m, a
//! near-zero mass, t_end = 1e12 s with a coarse dt, 10⁸ rows) are refused before any work
//! with the numbers that make them absurd and the way to insist (`--force`); a negative
//! spring (V with no minimum at q = 0) is refused with the direction and the rate of its
//! divergence when t_end holds more than 20 e-foldings, and runs with a warning otherwise.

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
    // DOP853's steps are bounded by the mode; "auto" would take Kvaerno5, which no mode
    // bounds (sam::work).
    let err = refused(dir.path(), "stiff.toml", &["--method", "dop853"]);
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
    let err = refused(dir.path(), "light.toml", &["--method", "dop853"]);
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
    let err = refused(dir.path(), "p.toml", &["--dt", "1e6", "--method", "dop853"]);
    assert!(
        err.contains("the run would take at least 6.26e12 integrator steps")
            && err.contains("per 1000000 s output interval")
            && err.contains("shorten t_end"),
        "{err}"
    );
    // The paper's example is not stiff at any dt: "auto" takes DOP853 too (it took Kvaerno5,
    // "stiff at that interval"), refused for the steps its accuracy needs.
    let auto = refused(dir.path(), "p.toml", &["--dt", "1e6"]);
    assert_eq!(auto, err);
}

#[test]
fn err_hundred_million_rows_are_refused_with_the_table_size() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "p.toml", "t_end = 2000.0 ", "t_end = 1.0 ");
    let err = refused(dir.path(), "p.toml", &["--dt", "1e-8"]);
    assert!(
        err.contains("the run would write 100000001 rows (t_end / dt), a table of about 26 GB;")
            && err.contains("more than 20000000 rows needs --force"),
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

/// The paper's example with σ = -10⁴ N/m: V has a maximum at q = 0 along x.
const NEGATIVE: (&str, &str) = ("sigma = 52.748 ", "sigma = -10000 ");

#[test]
fn err_negative_spring_is_refused_before_work_naming_v_the_direction_and_the_rate() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "neg.toml", NEGATIVE.0, NEGATIVE.1);
    // λ = σ / U = -10000 / 50.98907 (U of sam check) = -196.1 1/s², rate √|λ| = 14.0 1/s.
    let err = refused(dir.path(), "neg.toml", &[]);
    for part in [
        "error: neg.toml: the potential V has no minimum at q = 0: its stiffness Ṽ_,rs has \
         the negative eigenvalue λ = -196.1 1/s² (of Ṽ_,rs v = λ U v, U of (49)) along x \
         (where Ṽ_,rs = -10000 N/m), so q diverges as exp(t / 0.07141 s) (rate 14 1/s), \
         28009 e-foldings over t_end = 2000 s.\n",
        "\nBeyond 20 e-foldings",
        "\nCheck the signs in `potential`",
        "keep t_end below 1.43 s (20 e-foldings), or insist with --force",
    ] {
        assert!(err.contains(part), "{part}: {err}");
    }
    assert!(!err.contains("integration stopped"), "{err}");
    for cmd in ["compare", "report"] {
        let out = sam(&[cmd, "neg.toml", "-q", "-o", "both"], dir.path());
        let err = text(&out.stderr);
        assert!(
            out.status.code() == Some(1)
                && err.contains("neg.toml: the potential V has no minimum"),
            "{cmd}: {err}"
        );
        assert!(!dir.path().join("both").exists(), "{cmd} wrote nothing");
    }
}

#[test]
fn regress_a_short_divergence_runs_with_a_warning() {
    // 14 e-foldings over 1 s: a user may want to watch it; it runs, and says what it is.
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "neg.toml", NEGATIVE.0, NEGATIVE.1);
    let out = sam(
        &["run", "neg.toml", "-q", "--t-end", "1", "-o", "out.csv"],
        dir.path(),
    );
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.starts_with("warning: neg.toml: the potential V has no minimum at q = 0")
            && err.contains("14 e-foldings over t_end = 1 s"),
        "{err}"
    );
    assert!(dir.path().join("out.csv").is_file());
}

#[test]
fn err_check_warns_of_a_negative_spring_and_says_whether_run_refuses_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "neg.toml", NEGATIVE.0, NEGATIVE.1);
    let out = sam(&["check", "neg.toml"], dir.path());
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    // Not ready: `sam check f && sam run f` must stop at check, as run refuses the file.
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stdout.contains("OK: ready"), "{stdout}");
    assert!(
        stdout.contains("check            NOT READY: q diverges from q = 0 (see the warning)"),
        "{stdout}"
    );
    assert!(
        stderr.starts_with("warning: neg.toml: the potential V has no minimum at q = 0"),
        "{stderr}"
    );
    common::fits_80_columns(&stderr);
    // Over 1 s (14 e-foldings) run would go ahead: check says so, still warning.
    variant(dir.path(), "short.toml", "t_end = 2000.0 ", "t_end = 1.0 ");
    let text_of = std::fs::read_to_string(dir.path().join("short.toml")).expect("short");
    std::fs::write(
        dir.path().join("short.toml"),
        text_of.replace(NEGATIVE.0, NEGATIVE.1),
    )
    .expect("write");
    let out = sam(&["check", "short.toml"], dir.path());
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "run would go ahead: {stdout}");
    assert!(
        stdout.contains("check            ready to integrate, but q diverges from q = 0"),
        "{stdout}"
    );
    assert!(text(&out.stderr).contains("14 e-foldings"));
    // -q prints the verdict alone and keeps the exit code.
    let out = sam(&["check", "-q", "neg.toml"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stdout).starts_with("check            NOT READY"));
}

#[test]
fn err_check_is_not_ready_when_the_work_estimate_refuses_the_run() {
    // `sam check`'s exit code says whether `sam run` would go ahead with the file's own
    // settings: 2·10⁸ rows, or a spring of 5e16 N/m under DOP853, are refused by run's work
    // estimate, so check says NOT READY with run's numbers and exits 1.
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "rows.toml", "dt = 1.0 ", "dt = 1e-5 ");
    let out = sam(&["check", "-q", "rows.toml"], dir.path());
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.starts_with("check            NOT READY: run, compare and report refuse it:")
            && stdout.contains("200000000 rows"),
        "{stdout}"
    );
    let run = sam(&["run", "rows.toml", "-q", "-o", "out.csv"], dir.path());
    assert_eq!(run.status.code(), Some(1), "run refuses it too");
    let source = std::fs::read_to_string(example("nutation_damper.toml")).expect("example");
    let stiff = source
        .replace("sigma = 52.748 ", "sigma = 5e16 ")
        .replace("dt = 1.0 ", "dt = 1.0\nmethod = \"dop853\" ");
    std::fs::write(dir.path().join("stiff.toml"), stiff).expect("write");
    let out = sam(&["check", "stiff.toml"], dir.path());
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("NOT READY") && stdout.contains("1.79e10 integrator steps"),
        "{stdout}"
    );
    common::fits_80_columns(&stdout);
}

#[test]
fn regress_the_stiff_spring_stays_refused_by_the_step_estimate_not_the_divergence() {
    // σ = 5e16 N/m is a minimum of V (absurdly stiff, not unstable): the step estimate
    // refuses it for DOP853 (err_stiff_spring_… above), and check has no divergence warning.
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "stiff.toml", "sigma = 52.748 ", "sigma = 5e16 ");
    let out = sam(&["check", "stiff.toml"], dir.path());
    assert!(
        out.status.success(),
        "auto takes Kvaerno5, which the estimate lets run"
    );
    assert!(text(&out.stdout).contains("check            OK: ready to integrate"));
    assert!(!text(&out.stderr).contains("no minimum"));
}

#[test]
fn regress_stiff_spring_runs_with_the_l_stable_method_auto_takes() {
    // #8 item 5: the estimate is that of the method the run uses. "auto" takes Kvaerno5 for
    // σ = 5e16 N/m, which no mode limits: not refused with DOP853's 1.79e10 stability-forced
    // steps, and the run (its stiff first millisecond included) ends within the budget.
    let dir = tempfile::tempdir().expect("tempdir");
    variant(dir.path(), "stiff.toml", "sigma = 52.748 ", "sigma = 5e16 ");
    let out = sam(
        &["run", "stiff.toml", "--t-end", "20", "-o", "out.csv"],
        dir.path(),
    );
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(stdout.contains("kvaerno5 (auto, stiff"), "{stdout}");
    let table = std::fs::read_to_string(dir.path().join("out.csv")).expect("table");
    assert_eq!(table.lines().count(), 22, "header and rows t = 0..20 s");
}

/// The reviewer's D3: a potential with a slope at q = 0 that no spring resists
/// (`sigma*x`) and a "damper" that adds energy (`+mu*x_dot`) were "OK: ready"; run then
/// ground for 116 s and 3.4 s and blamed "a stiff spring, a light body, a strong damper".
/// check is NOT READY and run refuses before any work, naming the field and the value.
#[test]
fn err_a_runaway_that_is_no_negative_spring_is_refused_by_check_and_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(
        dir.path(),
        "slope.toml",
        "potential = \"sigma*x^2/2\"",
        "potential = \"sigma*x\"",
    );
    variant(
        dir.path(),
        "anti.toml",
        "dissipation = \"-mu*x_dot\"",
        "dissipation = \"+mu*x_dot\"",
    );
    let cases: [(&str, &[&str]); 2] = [
        (
            "slope.toml",
            &[
                "the potential V (forces.potential) has no equilibrium at q = 0",
                "Ṽ_,x(0) = 52.75 N, but nothing holds x (Ṽ_,xx = 0 N/m)",
                "x about 2.07e6 m by t_end = 2000 s",
                "or insist with --force",
            ],
        ),
        (
            "anti.toml",
            &[
                "the dissipation of `x` (coordinates[1] (x).dissipation) adds energy",
                "eigenvalue σ = -2.069 1/s < 0",
                "(−D̃_x,x_dot = -105.5 N s/m)",
                "exp(t / 0.4833 s)",
                "D_r = -c·q_dot with c > 0",
            ],
        ),
    ];
    for (name, parts) in cases {
        let out = sam(&["check", "-q", name], dir.path());
        let stdout = text(&out.stdout);
        assert_eq!(out.status.code(), Some(1), "{name}: {stdout}");
        assert!(stdout.starts_with("check            NOT READY"), "{stdout}");
        let err = refused(dir.path(), name, &[]);
        for part in parts {
            assert!(err.contains(part), "{name}: {part}: {err}");
        }
        assert!(
            !err.contains("integration stopped") && !err.contains("a stiff spring"),
            "{err}"
        );
        // --force insists.
        let out = sam(
            &[
                "run",
                name,
                "-q",
                "--force",
                "--t-end",
                "1",
                "-o",
                "forced.csv",
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{name}: {}", text(&out.stderr));
    }
}

/// The reviewer's D8: masses of 1e-300 kg make the fastest period 1.3e-302 s; check said
/// OK, then Kvaerno5 failed at t = 0 and the advice sent the user to DOP853 (1e305 steps).
/// check and run now refuse it before any work, saying that no method follows that period.
#[test]
fn err_absurdly_light_masses_are_refused_before_work() {
    let dir = tempfile::tempdir().expect("tempdir");
    let source = std::fs::read_to_string(example("nutation_damper.toml")).expect("example");
    let tiny = source
        .replace("m_W = 5274.824 ", "m_W = 1e-300 ")
        .replace("m_P = 52.748 ", "m_P = 1e-300 ");
    std::fs::write(dir.path().join("tiny.toml"), tiny).expect("write");
    let out = sam(&["check", "-q", "tiny.toml"], dir.path());
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    let err = refused(dir.path(), "tiny.toml", &[]);
    for part in [
        "2π/rate = 1.34e-302 s",
        "shorter than double precision resolves the time over t_end = 2000 s",
        "a near-zero mass?",
    ] {
        assert!(err.contains(part), "{part}: {err}");
    }
    assert!(!err.contains("--method dop853"), "{err}");
}

/// The reviewer's D8: `--atol 1e300` ran until the state overflowed and was blamed on "an
/// unstable spring"; it is refused naming the tolerance.
#[test]
fn err_a_huge_atol_is_refused_naming_the_tolerance() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let file = file.to_str().expect("utf-8 path");
    let out = sam(
        &["run", file, "-q", "--atol", "1e300", "-o", "o.csv"],
        dir.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--atol must be at most 1e-2, found 1e300") && !err.contains("spring"),
        "{err}"
    );
}

/// The reviewer's D8: ω(0) = 0 and q at rest: H = 0 throughout, and the summary said
/// "|H_lin| drifted by 100.00 %" (0/0). The drift is absolute then, and no warning.
#[test]
fn regress_a_body_at_rest_reports_an_absolute_h_drift() {
    let dir = tempfile::tempdir().expect("tempdir");
    variant(
        dir.path(),
        "still.toml",
        "omega = [1.0, 0.1, 0.0]",
        "omega = [0, 0, 0]",
    );
    let out = sam(&["run", "still.toml", "-o", "still.csv"], dir.path());
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(out.status.success(), "{stderr}");
    assert!(
        stdout.contains("drift |H_lin|    0 N m s (absolute: H_lin(0) = 0"),
        "{stdout}"
    );
    assert!(!stderr.contains("drifted"), "{stderr}");
    assert!(
        stdout.contains("method           dop853 (auto, not stiff"),
        "{stdout}"
    );
}
