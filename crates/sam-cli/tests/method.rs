//! `--method` and `integration.method` on the command line: the choice and its reason in
//! `sam check` and the run summary, the flag reaching the integrator, bad values refused.

mod common;
use common::{example, sam, text};

#[test]
fn val_check_and_run_say_which_method_and_why() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = example("nutation_damper.toml");
    let file = file.to_str().expect("utf-8 path");
    let out = sam(&["check", file], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("method           dop853 (auto, not stiff: fastest rate 2.07 1/s"),
        "{stdout}"
    );
    let out = sam(&["run", file, "--t-end", "50", "-q"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("method           dop853 (auto, not stiff"),
        "{stdout}"
    );
    assert!(stdout.contains(" 0 Jacobians"), "{stdout}");
    let out = sam(
        &["run", file, "--t-end", "50", "-q", "--method", "bdf"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("method           bdf (asked for; fastest rate"),
        "{stdout}"
    );
    assert!(!stdout.contains(" 0 Jacobians"), "{stdout}");
}

#[test]
fn err_bad_method_is_refused_naming_the_choices() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = example("nutation_damper.toml");
    let file = file.to_str().expect("utf-8 path");
    for cmd in ["run", "compare", "report"] {
        let out = sam(&[cmd, file, "--method", "rk4"], dir.path());
        assert!(!out.status.success());
        let stderr = text(&out.stderr);
        assert!(
            stderr.contains("rk4") && stderr.contains("auto, dop853, bdf"),
            "{cmd}: {stderr}"
        );
    }
}

/// The reviewer's S11: `--method bdf` refused by the work estimate explained BDF's steps by
/// DOP853's stability and accuracy ("DOP853 is stable only for steps below …").
#[test]
fn err_bdf_refusal_speaks_of_bdf_not_dop853() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = example("spinning_booms.toml");
    let file = file.to_str().expect("utf-8 path");
    let out = sam(
        &[
            "run", file, "--method", "bdf", "--t-end", "1e6", "--dt", "100", "-o", "o.csv",
        ],
        dir.path(),
    );
    assert!(!out.status.success());
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("BDF, stable for a lightly damped mode only within")
            && stderr.contains("take --method kvaerno5 or esdirk34")
            && !stderr.contains("DOP853"),
        "{stderr}"
    );
}
