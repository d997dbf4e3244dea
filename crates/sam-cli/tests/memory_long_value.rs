//! Peak memory and the message of a 50 MB value: an expression that long is refused by
//! the line cap (docs/input.md, "Limits") before the TOML parser or the expression parser
//! sees it, so `sam check` stays near the size of the file itself (it took 1.7-3.2 GB and
//! seconds before the cap). Measured as the child's peak RSS (getrusage of children; this
//! binary holds this one test only, so no other child is counted).

mod common;

use common::{example, sam_fails, text};
use std::io::Write;

#[test]
fn regress_fifty_megabyte_expression_refused_small() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = std::fs::read_to_string(example("nutation_damper.toml")).expect("example");
    // Written in pieces, so that this process stays small: a child counts the parent's
    // resident pages until it execs.
    let (head, tail) = base
        .split_once("\"sigma*x^2/2\"")
        .expect("the example's potential");
    let mut f = std::io::BufWriter::new(
        std::fs::File::create(dir.path().join("huge.toml")).expect("created"),
    );
    let piece = "x+".repeat(500_000);
    f.write_all(head.as_bytes()).expect("written");
    f.write_all(b"\"").expect("written");
    for _ in 0..50 {
        f.write_all(piece.as_bytes()).expect("written");
    }
    f.write_all(b"x\"").expect("written");
    f.write_all(tail.as_bytes()).expect("written");
    f.flush().expect("written");
    drop(f);
    let out = sam_fails(&["check", "huge.toml"], dir.path());
    let err = text(&out.stderr);
    assert!(
        err.starts_with(
            "error: huge.toml: field `forces.potential`: line 45 is 50000028 characters long; \
             sam reads lines of at most 1000000 characters"
        ),
        "{err}"
    );
    assert!(err.len() < 400, "{err}");
    let peak_kb = common::children_peak_rss_kb();
    // The file is read whole (50 MB); nothing else may grow with it.
    assert!(peak_kb < 120 * 1024, "peak RSS {peak_kb} kB");
}
