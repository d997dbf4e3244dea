//! Peak memory and the message of a 15 MB value: an expression that long (in a file under
//! the 20 MB file cap) is refused by the line cap (docs/input.md, "Limits") before the
//! TOML parser or the expression parser sees it, so `sam check` stays near the size of
//! the file itself (a 50 MB one took 1.7-3.2 GB and seconds before the caps). Measured as the child's peak RSS (getrusage of children; this
//! binary holds this one test only, so no other child is counted).

mod common;

use common::{example, sam_fails, text};
use std::io::Write;

#[test]
fn regress_fifteen_megabyte_expression_refused_small() {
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
    for _ in 0..15 {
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
            "error: huge.toml: field `forces.potential`: line 45 is 15000028 characters long; \
             sam reads lines of at most 1000000 characters"
        ),
        "{err}"
    );
    assert!(err.len() < 400, "{err}");
    let peak_kb = common::children_peak_rss_kb();
    // The file is read whole (15 MB); nothing else may grow with it.
    assert!(peak_kb < 60 * 1024, "peak RSS {peak_kb} kB");
}
