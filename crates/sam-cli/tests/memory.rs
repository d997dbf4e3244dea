//! Peak memory of a long run: 10⁷ rows of the paper's example (a 2.5 GB table) must stay
//! under 100 MB resident, measured as the child's peak RSS (getrusage of children; this
//! binary holds this one test only, so no other child is counted).

mod common;

use common::example;

#[test]
fn regress_ten_million_rows_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let f = file.to_str().expect("utf-8 path");
    let out = common::sam(
        &[
            "run", f, "-q", "-o", "m.csv", "--t-end", "1000", "--dt", "1e-4", "--plot", "m.png",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let peak_kb = common::children_peak_rss_kb();
    assert!(peak_kb < 100 * 1024, "peak RSS {peak_kb} kB");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("(10000001 rows)"), "{stdout}");
    // The table is whole: 10⁷ + 1 rows and the header.
    let table = std::fs::read(dir.path().join("m.csv")).expect("table");
    assert_eq!(table.iter().filter(|&&b| b == b'\n').count(), 10_000_002);
    assert!(dir.path().join("m.png").exists());
}
