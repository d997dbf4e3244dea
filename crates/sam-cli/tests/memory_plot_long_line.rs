//! `sam plot` of a file whose "line" never ends: a 200 MB sparse file of NUL bytes, as a
//! crash or a full disk can leave at a table's tail (and as `sam plot /dev/zero` reads).
//! Before the line cap the CSV reader buffered the whole line: 8.4 GB resident on
//! /dev/zero, and an abort with a backtrace under `ulimit -v`. It must be refused at the
//! cap ([`sam::table_read::MAX_TABLE_LINE_BYTES`]) naming line 1, in bounded memory. The
//! child's peak RSS is read with getrusage of children; this binary holds this one test.

mod common;

#[test]
fn err_plot_of_an_endless_line_refused_at_the_cap_in_bounded_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    let zeros = std::fs::File::create(dir.path().join("zeros.csv")).expect("create");
    zeros.set_len(200_000_000).expect("a sparse file");
    let out = common::sam_fails(&["plot", "zeros.csv", "-o", "z.svg"], dir.path());
    let err = common::text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!(
            "zeros.csv, line 1: the line is longer than {} bytes: not a sam table",
            sam::table_read::MAX_TABLE_LINE_BYTES
        )),
        "{err}"
    );
    assert!(!dir.path().join("z.svg").exists());
    let peak_kb = common::children_peak_rss_kb();
    assert!(peak_kb < 60 * 1024, "peak RSS {peak_kb} kB");
}
