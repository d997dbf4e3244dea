//! Options as a user types them: negative numbers reach sam's own checks (not clap's "use
//! '-- -1'" tip), and --rtol/--atol reach the integrator of every command that integrates
//! (run, compare, report, sweep; stability computes eigenvalues and integrates nothing).

mod common;
use common::{copy_example, example, sam, sam_fails, text};

/// Runs each command line expecting failure with its message (and no clap tip), in a
/// folder that stays empty.
fn refused(cases: &[(Vec<&str>, &str)]) {
    let dir = tempfile::tempdir().unwrap();
    for (args, expected) in cases {
        let err = text(&sam_fails(args, dir.path()).stderr);
        assert!(!err.contains("tip:"), "{err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        let written = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(written, 0, "{args:?} wrote");
    }
}

#[test]
fn err_negative_option_values_are_checked_not_taken_for_flags() {
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    refused(&[
        (
            vec!["run", f, "--dt", "-1"],
            "--dt must be a positive number, found -1",
        ),
        (
            vec!["run", f, "--t-end", "-5"],
            "--t-end must be a positive number, found -5",
        ),
        (
            vec!["compare", f, "--dt", "-0.5"],
            "--dt must be a positive number, found -0.5",
        ),
        (
            vec!["compare", f, "--threshold", "-1"],
            "--threshold must be a positive number of degrees, found -1",
        ),
        (
            vec!["report", f, "--threshold", "-1"],
            "--threshold must be a positive number of degrees, found -1",
        ),
        // Reviewer's S22: α is an angle in [0°, 180°], so |Δα| never exceeds 180.
        (
            vec!["compare", f, "--threshold", "180"],
            "--threshold must be below 180 (degrees), found 180: alpha is an angle from 0 to \
             180 degrees",
        ),
        (
            vec!["report", f, "--threshold", "1e3"],
            "--threshold must be below 180 (degrees), found 1000:",
        ),
        (
            vec!["run", f, "--rtol", "-1e-8"],
            "--rtol must be a positive number, found -1e-8",
        ),
        (
            vec!["stability", f, "--spin", "-1"],
            "the spin rate must be a positive number of rad/s, found -1",
        ),
    ]);
}

#[test]
fn err_thread_counts_below_one_are_named_not_taken_for_flags() {
    let dir = tempfile::tempdir().unwrap();
    for (n, expected) in [
        ("-1", "must be at least 1, found -1"),
        ("0", "must be at least 1, found 0"),
        ("two", "must be a whole number of at least 1, found \"two\""),
    ] {
        // clap reads the option before the sweep file is opened (exit code 2, usage).
        let out = sam(&["sweep", "sweep.toml", "--threads", n], dir.path());
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("'--threads <N>'") && err.contains(expected),
            "{err}"
        );
        assert!(!err.contains("tip:"), "{err}");
    }
}

#[test]
fn err_bad_tolerances_name_the_option_on_every_integrating_command() {
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    refused(&[
        (
            vec!["run", f, "--rtol", "1e-20"],
            "nutation_damper.toml: --rtol must lie between 1e-14 and 1e-2, found 1e-20",
        ),
        (
            vec!["compare", f, "--atol", "0"],
            "nutation_damper.toml: --atol must be a positive number, found 0",
        ),
        (
            vec!["report", f, "--rtol", "0.5"],
            "nutation_damper.toml: --rtol must lie between 1e-14 and 1e-2, found 0.5",
        ),
        (
            vec!["run", f, "--atol", "-1e-9"],
            "nutation_damper.toml: --atol must be a positive number, found -1e-9",
        ),
        (
            vec!["compare", f, "--threshold", "-0.25"],
            "--threshold must be a positive number of degrees, found -0.25",
        ),
        (
            // The reviewer's S3: no lower bound, and 1e-300 stopped at t = 0 blaming round-off.
            vec!["run", f, "--atol", "1e-300"],
            "nutation_damper.toml: --atol must be at least 1e-30, found 1e-300",
        ),
        (
            vec!["run", f, "--atol", "nan"],
            "--atol must be a finite positive number, found NaN",
        ),
    ]);
}

/// The steps line of `sam run`: accepted steps.
fn accepted_steps(stdout: &str) -> u64 {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("steps"))
        .expect("a steps line");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn val_tolerance_flags_reach_the_integrator() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    let run = |rtol: &str, out: &str| {
        let o = sam(
            &[
                "run", f, "-q", "--t-end", "50", "--rtol", rtol, "--atol", "1e-12", "-o", out,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        accepted_steps(&text(&o.stdout))
    };
    // DOP853's step count grows like rtol^(-1/8): a 1e8 tighter tolerance takes more steps.
    let (loose, tight) = (run("1e-4", "loose.csv"), run("1e-12", "tight.csv"));
    assert!(
        tight > 2 * loose,
        "rtol 1e-12: {tight} steps, 1e-4: {loose}"
    );
    // compare and report: the tables follow the tolerance asked for.
    let tables = |cmd: &str, rtol: &str, out: &str| {
        let o = sam(
            &[cmd, f, "-q", "--t-end", "20", "--rtol", rtol, "-o", out],
            dir.path(),
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        ["linear.csv", "exact.csv"]
            .map(|t| std::fs::read_to_string(dir.path().join(out).join(t)).unwrap())
    };
    for cmd in ["compare", "report"] {
        let a = tables(cmd, "1e-4", &format!("{cmd}_loose"));
        let b = tables(cmd, "1e-12", &format!("{cmd}_tight"));
        assert_ne!(a[0], b[0], "{cmd}: --rtol did not change the linear table");
        assert_ne!(a[1], b[1], "{cmd}: --rtol did not change the exact table");
        assert_eq!(a[0].lines().count(), b[0].lines().count());
    }
}

#[test]
fn val_help_documents_the_tolerance_flags() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in ["run", "compare", "report", "sweep"] {
        let out = sam(&[cmd, "--help"], dir.path());
        let help = text(&out.stdout)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            help.contains("--rtol <RTOL>") && help.contains("--atol <ATOL>"),
            "{cmd}: {help}"
        );
        assert!(help.contains("between 1e-14 and 1e-2"), "{cmd}: {help}");
    }
}

#[test]
fn val_sweep_tolerances_reach_every_case_and_guard_resume() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    copy_example("nutation_damper.toml", p, "sys.toml");
    std::fs::write(
        p.join("sw.toml"),
        "system = \"sys.toml\"\nt_end = 20.0\n[vary]\nmu = [50.0, 100.0]\n",
    )
    .unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", "sw.toml", "-q", "--threads", "1"];
        args.extend(extra);
        sam(&args, p)
    };
    for (rtol, out) in [("1e-4", "loose.csv"), ("1e-12", "tight.csv")] {
        let o = sweep(&["--rtol", rtol, "-o", out]);
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    let read = |f: &str| std::fs::read_to_string(p.join(f)).unwrap();
    let (loose, tight) = (read("loose.csv"), read("tight.csv"));
    assert_eq!(loose.lines().count(), tight.lines().count());
    assert_ne!(loose, tight, "--rtol did not change the cases' figures");
    // A table started under one tolerance is not resumed under another.
    let o = sweep(&["--rtol", "1e-12", "-o", "loose.csv"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("was started with other integrator options"),
        "{}",
        text(&o.stderr)
    );
    // Bad values name the option and the system file.
    let o = sweep(&["--atol", "-1", "-o", "bad.csv"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("sys.toml: --atol must be a positive number, found -1"),
        "{}",
        text(&o.stderr)
    );
    assert!(!p.join("bad.csv").exists());
    let o = sam(
        &[
            "sweep",
            "--merge",
            "loose.csv",
            "-o",
            "m.csv",
            "--rtol",
            "1e-8",
        ],
        p,
    );
    assert!(text(&o.stderr).contains("--rtol does not apply to --merge"));
}
