//! Peak memory of a long run: 10⁷ rows of the paper's example (a 2.5 GB table) must stay
//! under 100 MB resident, measured as the child's peak RSS (getrusage of children; this
//! binary holds this one test only, so no other child is counted).

mod common;

use common::example;
use std::process::Command;

#[test]
fn regress_ten_million_rows_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = example("nutation_damper.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_sam"))
        .args([
            "run",
            file.to_str().expect("utf-8 path"),
            "-q",
            "-o",
            "m.csv",
        ])
        .args(["--t-end", "1000", "--dt", "1e-4", "--plot", "m.png"])
        .current_dir(dir.path())
        .output()
        .expect("sam runs");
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
