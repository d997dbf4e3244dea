//! `sam stability`: the per-axis table and verdicts, design charts (CSV and plots), and the
//! errors found before any work.

mod common;

use common::{example, sam, text};

#[test]
fn val_stability_prints_each_axis_with_its_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let out = sam(&["stability", f.to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    for needle in [
        "axis b1 (minor axis",
        "axis b2 (intermediate axis",
        "axis b3 (major axis",
        "verdict: unstable: the spin about b1 diverges",
        "e-folding time of the growth 129.4241",
        "linear vs exact: largest eigenvalue difference",
        "nutation",
    ] {
        assert!(s.contains(needle), "missing `{needle}` in:\n{s}");
    }
    let one = sam(
        &[
            "stability",
            f.to_str().unwrap(),
            "--axis",
            "3",
            "--spin",
            "1.0",
        ],
        dir.path(),
    );
    let s = text(&one.stdout);
    assert!(s.contains("verdict: critical"), "{s}");
    // Folded at 80 columns: the fold may fall inside the phrase.
    let words = s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(words.contains("linear theory is inconclusive"), "{s}");
    assert!(!s.contains("axis b1"), "{s}");
}

#[test]
fn val_stability_chart_writes_a_table_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let out = sam(
        &[
            "stability",
            f.to_str().unwrap(),
            "--axis",
            "3",
            "--vary",
            "sigma=16.68..166.8:20:log",
            "--vary",
            "mu=33.36..333.6:20:log",
            "-o",
            "chart.csv",
            "--plot",
            "chart.png",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.path().join("chart.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "sigma,mu,max_re,efold_s,verdict");
    assert_eq!(lines.len(), 401);
    assert!(lines[1].ends_with(",unstable"));
    assert!(lines[400].ends_with(",inf,critical"));
    let png = std::fs::read(dir.path().join("chart.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(
        text(&out.stdout).contains("chart            spin about b3, 400 points: "),
        "{}",
        text(&out.stdout)
    );
    let one = sam(
        &[
            "stability",
            f.to_str().unwrap(),
            "--vary",
            "spin=1..1:1",
            "-o",
            "one.csv",
        ],
        dir.path(),
    );
    assert!(
        text(&one.stdout).contains("spin about b1, 1 point: 1 unstable"),
        "{}",
        text(&one.stdout)
    );
    let line = sam(
        &[
            "stability",
            f.to_str().unwrap(),
            "--vary",
            "spin=0.5..1.5:11",
            "-o",
            "spin.csv",
            "--plot",
            "spin.svg",
        ],
        dir.path(),
    );
    assert!(line.status.success(), "{}", text(&line.stderr));
    let svg = std::fs::read_to_string(dir.path().join("spin.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    let csv = std::fs::read_to_string(dir.path().join("spin.csv")).unwrap();
    assert!(csv.starts_with("spin,max_re,efold_s,verdict\n"));
    assert!(
        csv.lines().skip(1).all(|l| l.ends_with(",unstable")),
        "minor axis: {csv}"
    );
}

#[test]
fn err_stability_bad_requests_fail_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    let cases: [(&[&str], &str); 14] = [
        (
            &[
                "--vary",
                "mu=1..10:10000",
                "--vary",
                "sigma=1..10:10000",
                "-o",
                "c.csv",
            ],
            "--vary: a chart has at most 1000000 points, this one 10000 × 10000 = 100000000; \
             give fewer points",
        ),
        (&["--spin", "-1e-9"], "found -1e-9"),
        (
            &["--vary", "mu=1..10:0", "-o", "c.csv"],
            "N must be at least 1",
        ),
        (
            &["--vary", "mu=10..1:5", "-o", "c.csv"],
            "LO must be less than HI",
        ),
        (
            &["--vary", "mu=-1..10:5:log", "-o", "c.csv"],
            "a log range needs LO > 0",
        ),
        (
            &["--vary", "mu=1..x:5", "-o", "c.csv"],
            "HI `x` is not a number",
        ),
        (&["--vary", "mu1..10:5", "-o", "c.csv"], "no `=`"),
        (
            &["--vary", "nu=1..10:5", "-o", "c.csv"],
            "`nu` is neither a parameter",
        ),
        (&["--vary", "mu=1..10:5"], "needs -o CHART.csv"),
        (
            &["--vary", "mu=1..10:5", "-o", "c.csv", "--plot", "c.gif"],
            "c.gif",
        ),
        (
            &["--axis", "4"],
            "'--axis <1|2|3>': must be 1, 2 or 3, found \"4\"",
        ),
        (
            &["--axis", "x"],
            "'--axis <1|2|3>': must be 1, 2 or 3, found \"x\"",
        ),
        (
            &["--axis", "-1"],
            "'--axis <1|2|3>': must be 1, 2 or 3, found \"-1\"",
        ),
        (&["--spin", "0"], "the spin rate must be a positive number"),
    ];
    for (args, needle) in cases {
        let mut all = vec!["stability", f];
        all.extend_from_slice(args);
        let out = sam(&all, dir.path());
        let err = text(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
        assert!(!dir.path().join("c.csv").exists(), "{args:?} wrote a table");
    }
}

#[test]
fn err_chart_of_a_parameter_named_like_a_column_is_refused() {
    // A parameter `verdict` varied gave a table with two `verdict` columns.
    let dir = tempfile::tempdir().unwrap();
    let text_in =
        sam::problems::NUTATION_DAMPER.replace("[parameters]\n", "[parameters]\nverdict = 1.0\n");
    std::fs::write(dir.path().join("v.toml"), text_in).unwrap();
    let out = sam(
        &[
            "stability",
            "v.toml",
            "--vary",
            "verdict=1..2:2",
            "-o",
            "c.csv",
        ],
        dir.path(),
    );
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.starts_with(
            "error: --vary verdict: `verdict` is the name of a column of the chart's table \
             (max_re, efold_s, verdict)"
        ),
        "{err}"
    );
    assert!(!dir.path().join("c.csv").exists());
}

/// A chart whose interior point fails its checks (P's mass (m_P − 5)² is 0 at m_P = 5;
/// the corners 1 and 10 pass) keeps the points before it, in order, in the partial table,
/// and says so; no `c.csv`, no plot.
#[test]
fn err_a_failing_chart_point_keeps_the_points_before_it() {
    let dir = tempfile::tempdir().unwrap();
    let text_of = std::fs::read_to_string(example("nutation_damper.toml")).unwrap();
    let broken = text_of.replace("mass = \"m_P\"", "mass = \"(m_P - 5)^2\"");
    assert_ne!(broken, text_of);
    std::fs::write(dir.path().join("kink.toml"), broken).unwrap();
    let out = common::sam_fails(
        &[
            "stability",
            "kink.toml",
            "--vary",
            "m_P=1..10:10",
            "-o",
            "c.csv",
            "--plot",
            "c.png",
        ],
        dir.path(),
    );
    assert_eq!(
        text(&out.stderr),
        "error: kink.toml: field `bodies[2] (P).mass`: must be positive, found 0 (at the \
         chart's point m_P = 5)\nThe chart's first 4 of 10 points finished are kept in \
         c.csv.partial\n"
    );
    assert_eq!(common::names_in(dir.path()), ["c.csv.partial", "kink.toml"]);
    let kept = std::fs::read_to_string(dir.path().join("c.csv.partial")).unwrap();
    let lines: Vec<&str> = kept.lines().collect();
    assert_eq!(lines[0], "m_P,max_re,efold_s,verdict");
    let first: Vec<&str> = lines[1..].iter().map(|l| &l[..2]).collect();
    assert_eq!(first, ["1,", "2,", "3,", "4,"]);
    assert!(kept.ends_with("unstable\n"), "{kept}");
}

/// A chart refused at a corner, before any point is finished, leaves nothing.
#[test]
fn err_a_chart_failing_at_a_corner_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let out = common::sam_fails(
        &[
            "stability",
            f.to_str().unwrap(),
            "--vary",
            "m_P=-1..10:10",
            "-o",
            "c.csv",
        ],
        dir.path(),
    );
    assert!(
        text(&out.stderr).contains("(at the chart's point m_P = -1)"),
        "{}",
        text(&out.stderr)
    );
    assert!(common::names_in(dir.path()).is_empty());
}

#[test]
fn regress_chart_values_are_written_as_written() {
    // Reviewer's S10: a chart's value of 1e-300 was written as 300 digits, in the table
    // (`-0.000…0001`) and in the message naming the point that failed.
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    let out = sam(
        &["stability", f, "--vary", "mu=-1e-300..1:2", "-o", "c.csv"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.path().join("c.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(rows[0].starts_with("-1e-300,"), "{csv}");
    assert!(rows[1].starts_with("1,"), "{csv}");
    let out = sam(
        &[
            "stability",
            f,
            "--vary",
            "m_P=-1e-300..1:2",
            "-o",
            "m.csv",
            "--plot",
            "m.svg",
        ],
        dir.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("must be positive, found -1e-300 (at the chart's point m_P = -1e-300)"),
        "{err}"
    );
    assert!(err.len() < 400, "{err}");
}

#[test]
fn err_chart_threads_beyond_the_sweeps_cap_are_refused_before_work() {
    // Reviewer's S17: the chart ran on rayon's global pool, which started as many threads
    // as RAYON_NUM_THREADS said; it is now built as a sweep's pool is, with its cap.
    let dir = tempfile::tempdir().unwrap();
    let f = example("nutation_damper.toml");
    let f = f.to_str().unwrap();
    let args = ["stability", f, "--vary", "mu=50..150:6", "-o", "c.csv"];
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(args)
        .current_dir(dir.path())
        .env("RAYON_NUM_THREADS", "100000")
        .output()
        .unwrap();
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("RAYON_NUM_THREADS 100000: a design chart starts at most")
            && err.contains("threads here (8 for each of this machine's"),
        "{err}"
    );
    assert!(!dir.path().join("c.csv").exists());
    assert!(!dir.path().join("c.csv.partial").exists());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sam"))
        .args(args)
        .current_dir(dir.path())
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.path().join("c.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "{csv}");
}
