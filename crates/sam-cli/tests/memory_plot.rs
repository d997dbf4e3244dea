//! Peak memory of `sam plot` on a long table: 10⁶ rows (about 150 MB of CSV, written by
//! the test) must be plotted in well under 60 MB resident, where holding the table's rows
//! takes about 400 MB (main before the streaming reader: 401 MB). The child's peak RSS is
//! read with getrusage of children; this binary holds this one test only.

mod common;

use std::io::Write;

/// Writes a table of `rows` rows with coordinates x and y: α, ω and q oscillate so that
/// thinning has peaks to keep; q_x peaks at 0.5 at row `rows / 3`.
pub fn write_table(path: &std::path::Path, rows: usize) {
    let file = std::fs::File::create(path).expect("create");
    let mut w = std::io::BufWriter::new(file);
    writeln!(
        w,
        "t,alpha_deg,H_mag,omega1,omega2,omega3,eps1,eps2,eps3,eps4,eps_sq,x,x_dot,y,y_dot"
    )
    .expect("write");
    for k in 0..rows {
        let t = k as f64 * 1e-3;
        let s = (k as f64 * 0.9).sin();
        let x = if k == rows / 3 { 0.5 } else { 0.1 * s };
        writeln!(
            w,
            "{t},{:.6},1.0,{:.6},{:.6},0,1,0,0,0,1,{x:.6},0,{:.6},0",
            10.0 + s,
            1.0 + 0.01 * s,
            0.1 * s,
            0.05 * s
        )
        .expect("write");
    }
    w.flush().expect("flush");
}

#[test]
fn regress_plot_of_a_million_row_table_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rows = 1_000_000;
    write_table(&dir.path().join("long.csv"), rows);
    let bytes = std::fs::metadata(dir.path().join("long.csv"))
        .expect("table")
        .len();
    assert!(bytes > 60_000_000, "{bytes} bytes");
    let out = common::sam(&["plot", "long.csv", "-o", "long.svg"], dir.path());
    assert!(out.status.success(), "{}", common::text(&out.stderr));
    let peak_kb = common::children_peak_rss_kb();
    assert!(peak_kb < 60 * 1024, "peak RSS {peak_kb} kB");
    // The drawing is of the thinned curves: the lone peak of x (0.5 at one row of 10⁶)
    // sets the q axis, so the axis reaches past 0.5 although the rest stays within 0.1.
    let svg = std::fs::read_to_string(dir.path().join("long.svg")).expect("svg");
    let ticks: Vec<&str> = svg.lines().map(str::trim).collect();
    assert!(
        ticks.contains(&"0.50") || ticks.contains(&"0.5"),
        "the q axis misses the peak"
    );
    assert!(svg.len() < 20_000_000, "svg of {} bytes", svg.len());
}
