//! The wording of messages a person reads: `sam check -q`, counts of one in the singular,
//! and long messages folded at 80 columns on a terminal (and left a sentence a line when
//! piped).

mod common;

use common::{example, sam, sam_fails, text};
use std::path::Path;
use std::process::Command;

#[test]
fn val_check_quiet_prints_the_verdict_alone() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    for flag in ["-q", "--quiet"] {
        let out = sam(&["check", f.to_str().unwrap(), flag], dir.path());
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert_eq!(
            text(&out.stdout),
            "check            OK: ready to integrate\n"
        );
    }
    // A bad file is still an error with its message and exit code 1.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "title = 3\n").unwrap();
    let out = sam_fails(&["check", "bad.toml", "-q"], dir.path());
    assert!(
        text(&out.stderr).starts_with("error: bad.toml: field `title`"),
        "{}",
        text(&out.stderr)
    );
}

/// The paper's example with V = −σx⁴ and x(0) = 0.5: the exact model's x runs off to
/// infinity near t = 2.6 s, where the integrator gives up.
fn runaway(dir: &Path) -> String {
    let text = sam::problems::NUTATION_DAMPER
        .replace("potential = \"sigma*x^2/2\"", "potential = \"-sigma*x^4\"")
        .replace("initial = 0.0", "initial = 0.5");
    std::fs::write(dir.join("runaway.toml"), text).unwrap();
    "runaway.toml".into()
}

#[test]
fn err_one_row_kept_is_said_in_the_singular() {
    let dir = tempfile::tempdir().unwrap();
    let f = runaway(dir.path());
    // With dt = 5 s only the row at t = 0 is written before the run stops.
    let out = sam_fails(
        &["run", &f, "--model", "exact", "--dt", "5", "-o", "r.csv"],
        dir.path(),
    );
    let err = text(&out.stderr);
    assert!(
        err.contains("runaway.toml: integration stopped at t = 2.")
            && err.contains("\nThe 1 row computed is kept in r.csv.partial"),
        "{err}"
    );
    let out = sam_fails(&["run", &f, "--model", "exact", "-o", "s.csv"], dir.path());
    let err = text(&out.stderr);
    assert!(
        err.contains("\nThe 3 rows computed are kept in s.csv.partial"),
        "{err}"
    );
}

/// A variant of the paper's example with σ = 5e16: refused before work, with the
/// stiffness of the spring in a long message.
fn stiff(dir: &Path) {
    let text = sam::problems::NUTATION_DAMPER.replace("sigma = 52.748 ", "sigma = 5e16 ");
    std::fs::write(dir.join("stiff.toml"), text).unwrap();
}

#[test]
fn regress_long_messages_fold_at_80_columns_on_a_terminal_only() {
    let dir = tempfile::tempdir().unwrap();
    stiff(dir.path());
    // DOP853's refusal (a long message); "auto" takes Kvaerno5 there and runs it.
    let piped = text(
        &sam_fails(
            &["run", "stiff.toml", "-q", "--method", "dop853"],
            dir.path(),
        )
        .stderr,
    );
    assert!(
        piped.starts_with("error: stiff.toml: the run would take at least")
            && piped.lines().count() == 1
            && piped.len() > 300,
        "{piped}"
    );
    if !Path::new("/usr/bin/script").exists() {
        eprintln!("no `script` here: skipping the terminal half");
        return;
    }
    let cmd = format!(
        "stty cols 80 rows 24; {} run stiff.toml -q --method dop853",
        env!("CARGO_BIN_EXE_sam")
    );
    let out = Command::new("/usr/bin/script")
        .args(["-qec", &cmd, "/dev/null"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    // (script merges stderr into its stdout, and ends lines with \r\n.)
    let shown = text(&out.stdout).replace('\r', "");
    let message = &shown[shown.find("error: ").expect("the error is shown")..];
    assert!(message.lines().count() > 4, "{message}");
    for line in message.lines() {
        assert!(line.chars().count() <= 80, "wider than 80 columns: {line}");
    }
    assert!(
        message.lines().skip(1).all(|l| l.starts_with("       ")),
        "{message}"
    );
    let words = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert_eq!(words(message), words(&piped));
}

#[test]
fn regress_run_counts_agree_with_their_nouns() {
    // BDF on the paper's example over one second forms one Jacobian (seen 2026-12-15;
    // whatever it forms, each count must take its noun in the right number).
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    for method in ["bdf", "esdirk34", "dop853"] {
        let out = common::sam_ok(
            &[
                "run",
                f.to_str().unwrap(),
                "-q",
                "--method",
                method,
                "--t-end",
                "1",
                "--dt",
                "1",
                "-o",
                "n.csv",
            ],
            dir.path(),
        );
        let start = out.find("\nsteps ").expect("a steps line");
        let end = out.find("\ntable ").expect("a table line") + 1;
        let words: Vec<&str> = out[start..end].split([' ', ',', '\n']).collect();
        for pair in words.windows(2) {
            if pair[0] == "1" {
                assert!(
                    !pair[1].ends_with('s'),
                    "{method}: `1 {}` in {out}",
                    pair[1]
                );
            }
        }
        assert!(
            out[end..].starts_with("table            n.csv (2 rows)"),
            "{out}"
        );
    }
}

#[test]
fn val_quiet_run_prints_the_summary_alone() {
    // With -q, `sam run` (piped) printed the title line before the summary.
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    let loud = sam(&["run", f, "--t-end", "2", "-o", "a.csv"], dir.path());
    assert!(loud.status.success(), "{}", text(&loud.stderr));
    let title = "Spacecraft with passive nutation damper\n";
    assert!(text(&loud.stdout).starts_with(title));
    let quiet = sam(&["run", f, "--t-end", "2", "-o", "b.csv", "-q"], dir.path());
    assert!(quiet.status.success(), "{}", text(&quiet.stderr));
    assert_eq!(
        text(&quiet.stdout).replace("b.csv", "a.csv"),
        text(&loud.stdout)[title.len()..]
    );
}

#[test]
fn err_initial_values_beyond_reach_are_refused_before_a_run_starts() {
    // The reviewer's R1 and R2: `sam check` said "OK: ready to integrate" and `sam run`
    // wrote a row with H_mag = inf, or blamed stiffness after one row.
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "omega.toml",
            "omega = [1.0, 0.1, 0.0]",
            "omega = [1e200, 0.1, 0.0]",
            "field `initial.omega`: ω(0) = [1e200, 0.1, 0] rad/s is too large to compute with",
        ),
        (
            "x0.toml",
            "initial = 0.0",
            "initial = 1e10",
            "field `coordinates[1] (x).initial`: x(0) = 1e10 is beyond the linear model",
        ),
    ];
    for (name, from, to, expected) in cases {
        let toml = sam::problems::NUTATION_DAMPER.replace(from, to);
        std::fs::write(dir.path().join(name), toml).unwrap();
        for args in [vec!["check", name], vec!["run", name, "-o", "t.csv"]] {
            let cmd = args[0];
            let out = sam_fails(&args, dir.path());
            let err = text(&out.stderr);
            assert!(
                err.starts_with(&format!("error: {name}: {expected}")),
                "{cmd}: {err}"
            );
            assert!(!text(&out.stdout).contains("ready to integrate"), "{cmd}");
        }
        assert!(!dir.path().join("t.csv").exists() && !dir.path().join("t.csv.partial").exists());
    }
}

/// Control characters of the input never reach the terminal or a file raw (docs/input.md):
/// a terminal escape in the title, a body's name, an expression, a method's name or an
/// appendage's field is refused
/// with the character shown escaped, by `sam check` and by `sam run --plot`, and no byte
/// below 0x20 but `\n` and `\t` is written to stdout, stderr or an output file.
#[test]
fn err_control_characters_of_the_input_are_shown_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let base = sam::problems::NUTATION_DAMPER;
    let boom = sam::problems::boom(4, "lumped", "damping_ratio = 0.01", 1.0, 0.1);
    let cases = [
        (
            "expression.toml",
            base.replace("mass = \"m_P\"", "mass = \"m_P\\u001b[2J\""),
            "`m_P<U+001B>[2J`: unexpected character `<U+001B>`",
        ),
        (
            "method.toml",
            base.replace(
                "[integration]\n",
                "[integration]\nmethod = \"bdf\\u0007\\r\"\n",
            ),
            "bdf<U+0007><U+000D>",
        ),
        (
            "title.toml",
            base.replace(
                "title = \"",
                "title = \"a\\u001b[31mRED\\u0007\\r\\noverwrite ",
            ),
            "<U+001B>",
        ),
        (
            "body.toml",
            base.replace("name = \"P\"", "name = \"P\\u001b[2J\""),
            "<U+001B>",
        ),
        (
            "mass.toml",
            boom.replace("mass = \"lumped\"", "mass = \"lumped\\u001b[31m\""),
            "lumped<U+001B>[31m",
        ),
    ];
    let clean = |what: &str, bytes: &[u8]| {
        let raw = bytes
            .iter()
            .find(|&&b| b < 0x20 && b != b'\n' && b != b'\t');
        assert!(raw.is_none(), "{what}: raw byte {raw:?} in {}", text(bytes));
    };
    for (name, body, shown) in &cases {
        assert!(body.contains("\\u00"), "{name}: the case was not made");
        std::fs::write(dir.path().join(name), body).unwrap();
        for args in [
            vec!["check", name],
            vec!["run", name, "-o", "x.csv", "--plot", "x.svg"],
        ] {
            let out = sam_fails(&args, dir.path());
            clean(name, &out.stdout);
            clean(name, &out.stderr);
            assert!(text(&out.stderr).contains(shown), "{}", text(&out.stderr));
        }
        for output in ["x.csv", "x.svg", "x.csv.partial"] {
            if let Ok(bytes) = std::fs::read(dir.path().join(output)) {
                clean(output, &bytes);
            }
        }
    }
}

#[test]
fn val_quiet_is_taken_by_plot_and_stability_too() {
    // Reviewer's R28: `sam plot -q` and `sam stability -q` were refused ("unexpected
    // argument '-q'") while run, compare, report, sweep and check take it. Quiet, plot prints
    // nothing on stdout (the plot is written), stability its analysis without the title
    // (as `run -q` its summary); errors are still printed with exit code 1.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    let run = sam(&["run", f, "--t-end", "2", "-o", "t.csv", "-q"], d);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let title = "Spacecraft with passive nutation damper\n";
    for flag in ["-q", "--quiet"] {
        let out = sam(&["plot", "t.csv", "-o", "t.svg", flag], d);
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert_eq!(text(&out.stdout), "");
        assert!(d.join("t.svg").exists());
        std::fs::remove_file(d.join("t.svg")).unwrap();

        let loud = sam(&["stability", f, "--axis", "1"], d);
        let quiet = sam(&["stability", f, "--axis", "1", flag], d);
        assert!(quiet.status.success(), "{}", text(&quiet.stderr));
        assert!(text(&loud.stdout).starts_with(title));
        assert_eq!(text(&quiet.stdout), text(&loud.stdout)[title.len()..]);

        let chart = ["stability", f, "--vary", "sigma=1..10:2", "-o", "c.csv"];
        let loud = sam(&chart, d);
        let quiet = sam(&[&chart[..], &[flag]].concat(), d);
        assert!(quiet.status.success(), "{}", text(&quiet.stderr));
        assert!(text(&loud.stdout).starts_with(title));
        assert_eq!(text(&quiet.stdout), text(&loud.stdout)[title.len()..]);
    }
    let out = sam_fails(&["plot", "missing.csv", "-o", "m.svg", "-q"], d);
    assert!(
        text(&out.stderr).starts_with("error: missing.csv"),
        "{}",
        text(&out.stderr)
    );
    let out = sam_fails(&["stability", "missing.toml", "-q"], d);
    assert!(
        text(&out.stderr).starts_with("error: missing.toml"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn err_q0_beyond_the_linear_model_is_refused_for_it_but_runs_in_the_exact_model() {
    // The reach of q(0) is the linear model's (docs/input.md, "Limits"): `sam run --model
    // exact` was refused with it too. x(0) = 30 m on the paper's damper now runs there
    // (the exact inertia stays positive definite), while check, a linear run and compare
    // still refuse it, pointing to the exact model.
    let dir = tempfile::tempdir().unwrap();
    let toml = sam::problems::NUTATION_DAMPER.replace("initial = 0.0", "initial = 30.0");
    std::fs::write(dir.path().join("x30.toml"), toml).unwrap();
    for args in [
        vec!["check", "x30.toml"],
        vec!["run", "x30.toml", "-o", "l.csv"],
        vec!["compare", "x30.toml", "-o", "c.csv"],
    ] {
        let err = text(&sam_fails(&args, dir.path()).stderr);
        assert!(
            err.contains("x(0) = 30 is beyond the linear model"),
            "{args:?}: {err}"
        );
        assert!(
            err.contains("`sam run --model exact` runs it"),
            "{args:?}: {err}"
        );
    }
    let out = sam(
        &[
            "run", "x30.toml", "--model", "exact", "--t-end", "20", "-o", "e.csv",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = std::fs::read_to_string(dir.path().join("e.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 21, "header and rows t = 0..20 s");
    // Still refused when the exact mass properties at q(0) overflow, naming the field.
    let toml = sam::problems::NUTATION_DAMPER.replace("initial = 0.0", "initial = 1e200");
    std::fs::write(dir.path().join("huge.toml"), toml).unwrap();
    let args = ["run", "huge.toml", "--model", "exact", "-o", "h.csv"];
    let err = text(&sam_fails(&args, dir.path()).stderr);
    assert!(
        err.starts_with(
            "error: huge.toml: field `coordinates[1] (x).initial`: q(0) = 1e200 is too large \
             to compute with: the inertia of S at q(0) overflows"
        ),
        "{err}"
    );
}

/// The reviewer's S23: a potential finite at q = 0 but not where x goes (sqrt(0.25 − x²)
/// beyond |x| = 0.5) stopped the exact model with "the step size fell below round-off";
/// it says the motion became non-finite, which quantity, the state and the coordinates.
#[test]
fn err_motion_that_becomes_non_finite_is_told_so() {
    let dir = tempfile::tempdir().unwrap();
    let text_in = sam::problems::NUTATION_DAMPER
        .replace(
            "potential = \"sigma*x^2/2\"",
            "potential = \"sigma*x^2/2 + 0.01*sqrt(0.25 - x^2)\"",
        )
        .replace("initial_rate = 0.0", "initial_rate = 3.0");
    std::fs::write(dir.path().join("singular.toml"), text_in).unwrap();
    let out = sam_fails(
        &["run", "singular.toml", "--model", "exact", "-o", "o.csv"],
        dir.path(),
    );
    let err = text(&out.stderr);
    for part in [
        "singular.toml: integration stopped at t = 0.2",
        "the motion became non-finite: evaluating the equations of motion at a finite state \
         gave the acceleration q̈_1 = NaN",
        "singular where the motion went",
        "At that evaluation q = (0.5)",
        "The coordinates: q_1 = x",
    ] {
        assert!(err.contains(part), "`{part}` missing from {err}");
    }
    assert!(!err.contains("DOP853 is stable"), "{err}");
}
