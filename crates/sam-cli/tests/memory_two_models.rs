//! Peak memory of `sam compare`, `sam report` and a one-case `sam sweep` of both models
//! over 10⁶ rows per model (tables of about 250 and 340 MB): all stream their tables and
//! accumulate their figures row by row, so they must stay under 100 MB resident, measured
//! as the children's peak RSS (getrusage of children: the largest of the three commands;
//! this binary holds this one test only, so no other child is counted). Before
//! streaming, compare held 842 MB for 10⁶ rows per model.

mod common;

use common::{example, sam_ok as sam};
use std::path::Path;

/// Lines of a file (its header and rows).
fn lines(path: &Path) -> usize {
    let bytes = std::fs::read(path).expect("table");
    bytes.iter().filter(|&&b| b == b'\n').count()
}

#[test]
fn regress_compare_report_and_sweep_of_a_million_rows_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let f = file.to_str().expect("utf-8 path");
    let span = ["--t-end", "100", "--dt", "1e-4", "-q"];
    let mut compare = vec!["compare", f, "-o", "cmp", "--plot", "c.png"];
    compare.extend(span);
    let stdout = sam(&compare, dir.path());
    assert!(
        stdout.contains("verdict: the linearized model is trustworthy"),
        "{stdout}"
    );
    let mut report = vec!["report", f, "-o", "rep"];
    report.extend(span);
    sam(&report, dir.path());
    std::fs::copy(&file, dir.path().join("system.toml")).expect("copy");
    std::fs::write(
        dir.path().join("sweep.toml"),
        "system = \"system.toml\"\nmodel = \"both\"\nt_end = 100.0\ndt = 1e-4\n[vary]\nmu = [50.0]\n",
    )
    .expect("sweep file");
    let sweep = [
        "sweep",
        "sweep.toml",
        "-o",
        "sweep.csv",
        "--tables",
        "cases",
        "-q",
    ];
    let stdout = sam(&sweep, dir.path());
    assert!(stdout.contains("1000001 rows a case and model"), "{stdout}");
    let peak_kb = common::children_peak_rss_kb();
    assert!(peak_kb < 100 * 1024, "peak RSS {peak_kb} kB");
    // Every table is whole: 10⁶ + 1 rows and the header.
    for table in [
        "cmp/linear.csv",
        "cmp/exact.csv",
        "rep/linear.csv",
        "rep/exact.csv",
        "cases/case_0_linear.csv",
        "cases/case_0_exact.csv",
    ] {
        assert_eq!(lines(&dir.path().join(table)), 1_000_002, "{table}");
    }
    assert!(dir.path().join("c.png").exists() && dir.path().join("rep/report.html").exists());
}
