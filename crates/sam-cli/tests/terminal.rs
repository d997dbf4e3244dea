//! What a terminal shows: piped output is the summary alone, a terminal gets a progress
//! bar, and help and summaries fit 80 columns with a unit on every figure.

mod common;
use common::{example, fits_80_columns, no_unreadable_numbers, sam, strip_escapes, text};
use std::path::Path;
use std::process::Command;

#[test]
fn regress_piped_output_is_the_summary_alone_and_a_terminal_gets_a_progress_bar() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("spinning_booms_modal.toml");
    let f = file.to_str().unwrap();
    let out = sam(
        &["run", f, "--model", "exact", "--t-end", "5", "-o", "a.csv"],
        dir.path(),
    );
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        !s.contains("integration      t_end") && !s.contains("eta"),
        "{s}"
    );
    assert!(s
        .lines()
        .next()
        .unwrap()
        .starts_with("Spinning hub with two flexible booms (modal"));
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));
    // On a terminal (a pseudo-terminal made by `script`): the echo and a progress bar.
    if !Path::new("/usr/bin/script").exists() {
        eprintln!("no `script` here: skipping the terminal half");
        return;
    }
    // (A short relative path, so that the echo's `file` line is short too.)
    std::fs::copy(&file, dir.path().join("boom.toml")).unwrap();
    let cmd = format!(
        "stty cols 80 rows 24; {} run boom.toml --model exact --t-end 10 -o b.csv",
        env!("CARGO_BIN_EXE_sam")
    );
    let out = Command::new("/usr/bin/script")
        .args(["-qec", &cmd, "/dev/null"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        s.contains("integration      t_end"),
        "no echo on a terminal: {s}"
    );
    assert!(
        s.contains("eta") && s.contains("s/s"),
        "no progress bar on a terminal: {s}"
    );
    // Everything drawn, progress bar included, fits the 80-column terminal: each stretch of
    // text between carriage returns and newlines, escape sequences removed.
    for drawn in strip_escapes(&s).split(['\r', '\n']) {
        assert!(
            drawn.chars().count() <= 80,
            "wider than 80 columns ({}): {drawn}",
            drawn.chars().count()
        );
    }
}

#[test]
fn regress_help_says_what_sam_does_and_fits_80_columns() {
    let dir = tempfile::tempdir().unwrap();
    let out = sam(&["--help"], dir.path());
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        s.starts_with("Attitude motions of torque-free, deformable spacecraft"),
        "{s}"
    );
    assert!(!s.contains("command-line program"), "{s}");
    // The one-line description fits a line of its own.
    assert!(
        s.lines().next().unwrap().ends_with("(Roth & Kane's SAM)."),
        "{s}"
    );
    for args in [
        &["--help"][..],
        &["-h"],
        &["run", "--help"],
        &["compare", "--help"],
        &["check", "--help"],
        &["plot", "--help"],
        &["report", "--help"],
        &["sweep", "--help"],
        &["stability", "--help"],
    ] {
        let out = sam(args, dir.path());
        assert!(out.status.success(), "{args:?}");
        fits_80_columns(&text(&out.stdout));
    }
}

#[test]
fn regress_summary_gives_every_figure_its_unit_in_plain_decimals_within_80_columns() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("nutation_damper.toml");
    let out = sam(
        &["run", file.to_str().unwrap(), "--plot", "fig.png"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    // The paper's figure, to the digits sam prints (the paper: "|x| < 0.31 m").
    assert!(
        s.contains("max |x|          0.3049244 m at t = 236 s"),
        "{s}"
    );
    for part in [
        "alpha            13.856",
        " deg at t = 0 s, 83.",
        " deg at t = 2000 s",
        "drift |H_lin|    1.02e-4 (relative to |H_lin(0)|)",
        "plot             fig.png",
        "table            nutation_damper.csv (2001 rows)",
    ] {
        assert!(s.contains(part), "`{part}` missing: {s}");
    }
    assert!(dir.path().join("fig.png").exists());
    fits_80_columns(&s);
    no_unreadable_numbers(&s);
    // The exact model's summary and `compare`'s, with units on the differences.
    let file = example("two_dampers_and_panel.toml");
    let out = sam(
        &["compare", file.to_str().unwrap(), "--t-end", "200", "-q"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    for part in [
        "max |theta|      0.16",
        " rad at t = ",
        "max |x1|         0.3",
        "dissipated       ",
        " J\n",
        "max |delta alpha|    0.3",
        "max |delta theta_dot| 0.01",
        "max |delta x1|       0.07",
        " m/s\n",
        " rad/s\n",
        "|delta alpha| > 0.2 deg first at t = 1",
    ] {
        assert!(s.contains(part), "`{part}` missing: {s}");
    }
    fits_80_columns(&s);
    no_unreadable_numbers(&s);
    assert!(
        s.contains("\nverdict: the linearized model is NOT trustworthy"),
        "{s}"
    );
}
