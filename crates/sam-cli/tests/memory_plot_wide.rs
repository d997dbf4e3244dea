//! Peak memory of a plot of a large-n table: 300 coordinates, 20000 rows (611 columns,
//! about 70 MB of CSV, holding its rows takes about 100 MB). Thinning keeps per-bucket
//! envelopes of the curves drawn only (α, ω, the drifts and 4 of the 300 coordinates),
//! never whole rows, so the plot stays in a few tens of MB whatever n. `sam plot` thins
//! with the same code as `run --plot`, `compare --plot` and `sam report`. The child's peak
//! RSS is read with getrusage of children; this binary holds this one test only.

mod common;

use std::io::Write;

#[test]
fn regress_plot_of_a_wide_table_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (n, rows) = (300, 20_000);
    let file = std::fs::File::create(dir.path().join("wide.csv")).expect("create");
    let mut w = std::io::BufWriter::new(file);
    let mut header =
        "t,alpha_deg,H_mag,omega1,omega2,omega3,eps1,eps2,eps3,eps4,eps_sq".to_string();
    for k in 0..n {
        header.push_str(&format!(",q{k},q{k}_dot"));
    }
    writeln!(w, "{header}").expect("write");
    for i in 0..rows {
        let s = (i as f64 * 0.7).sin();
        write!(w, "{},10,1,1,0,0,1,0,0,0,1", i as f64 * 1e-2).expect("write");
        for k in 0..n {
            // q_k's amplitude grows with k: the panel draws q296..q299.
            write!(w, ",{:.4},0", s * (k + 1) as f64 * 1e-3).expect("write");
        }
        writeln!(w).expect("write");
    }
    w.flush().expect("flush");
    drop(w);
    let out = common::sam(&["plot", "wide.csv", "-o", "wide.svg"], dir.path());
    assert!(out.status.success(), "{}", common::text(&out.stderr));
    let peak_kb = common::children_peak_rss_kb();
    assert!(peak_kb < 40 * 1024, "peak RSS {peak_kb} kB");
    let svg = std::fs::read_to_string(dir.path().join("wide.svg")).expect("svg");
    assert!(svg.contains("4 largest of 300"), "caption");
    let labels: Vec<&str> = svg.lines().map(str::trim).collect();
    for k in 296..300 {
        assert!(
            labels.contains(&format!("q{k}").as_str()),
            "q{k} not in the legend"
        );
    }
    assert!(!labels.contains(&"q295"));
}
