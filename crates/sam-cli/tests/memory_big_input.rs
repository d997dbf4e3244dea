//! Peak memory of input files larger than sam reads (docs/input.md, "Limits"): a sparse
//! 2 GB system file is refused by its size before a byte is read, and an endless stream
//! (`/dev/zero`, as `/dev/urandom` would be) after the cap of 20 MB; both in little
//! memory (a 2 GB file took 40 s and 2.1 GB, /dev/urandom 5 GB in 9 s, before the cap).
//! Measured as the children's peak RSS (getrusage of children; this binary holds this one
//! test only, so no other child is counted).

mod common;

use common::{sam_fails, text};

#[test]
fn regress_oversized_inputs_refused_in_little_memory() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A sparse file: 2 GB long, no block on disk.
    let big = dir.path().join("big.toml");
    std::fs::File::create(&big)
        .and_then(|f| f.set_len(2 << 30))
        .expect("sparse file");
    let started = std::time::Instant::now();
    let out = sam_fails(&["check", "big.toml"], dir.path());
    assert_eq!(
        text(&out.stderr),
        "error: big.toml: cannot read the file: it is 2147483648 bytes long; sam reads input \
         files of at most 20000000 bytes (docs/input.md, \"Limits\")\n"
    );
    // Not a timing test: the refusal reads nothing, a slow machine has seconds to spare.
    assert!(started.elapsed().as_secs() < 20);
    // A stream without end, read through the cap; the same for a sweep file and for
    // `sam plot --system`.
    for args in [
        &["check", "/dev/zero"][..],
        &["sweep", "/dev/zero", "-o", "s.csv"][..],
        &["plot", "t.csv", "--system", "/dev/zero", "-o", "p.png"][..],
    ] {
        let out = sam_fails(args, dir.path());
        let err = text(&out.stderr);
        assert!(
            err.contains(
                "/dev/zero: cannot read the file: it gives more than 20000000 bytes (it is \
                 not a regular file but a device, a pipe or another stream); sam reads input \
                 files of at most 20000000 bytes"
            ),
            "{args:?}: {err}"
        );
    }
    let peak_kb = common::children_peak_rss_kb();
    // 20 MB read (its buffer grows to 32 MB), nothing parsed.
    assert!(peak_kb < 80 * 1024, "peak RSS {peak_kb} kB");
}
