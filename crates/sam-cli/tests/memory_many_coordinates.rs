//! Peak memory of refusing a model with too many coordinates (docs/input.md, "Limits"):
//! the total n is counted at the input boundary, before anything n²-sized is formed.
//! Before the cap, 6000 empty `[[coordinates]]` took `sam check` 17 s and 5.1 GB to say the
//! first moves no mass; four consistent 500-element booms (n = 8000) ended, under
//! `ulimit -v 3000000`, in a failed allocation and SIGABRT; `sam stability` on one such
//! boom (n = 2000) spent 14 s and 780 MB before its own limit. Measured as the children's
//! peak RSS (getrusage of children; this binary holds this one test only).

mod common;

use common::{example, sam_fails, text};

/// A boom of 500 consistent-mass elements (n = 2000), as an `[[appendages]]` entry.
fn boom(name: &str, axis: usize) -> String {
    let mut direction = [0; 3];
    direction[axis] = 1;
    format!(
        "[[appendages]]\nname = \"{name}\"\nkind = \"beam\"\nroot = [0, 0, 0]\n\
         direction = {direction:?}\nlength = 5.0\nmass_per_length = 2.0\n\
         EI = [2000.0, 2000.0]\nelements = 500\ndamping_ratio = 0.01\n\n"
    )
}

#[test]
fn regress_too_many_coordinates_refused_small() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = std::fs::read_to_string(example("nutation_damper.toml")).expect("example");
    let mut extra = String::new();
    for k in 0..6000 {
        extra.push_str(&format!("[[coordinates]]\nname = \"q{k}\"\n\n"));
    }
    let many = base.replacen("[[bodies]]\n", &format!("{extra}[[bodies]]\n"), 1);
    std::fs::write(dir.path().join("many.toml"), many).expect("written");
    let hub = "title = \"booms\"\nform = \"functions\"\n\n[[bodies]]\nname = \"hub\"\n\
               mass = 1500\ninertia = [1400.0, 700.0, 1100.0]\nposition = [0, 0, 0]\n\n";
    let tail = "[initial]\nomega = [1.0, 0.0, 0.05]\n\n[integration]\nt_end = 1.0\ndt = 0.1\n";
    let one = format!("{hub}{}{tail}", boom("a", 1));
    std::fs::write(dir.path().join("boom1.toml"), one).expect("written");
    let four = format!(
        "{hub}{}{}{}{}{tail}",
        boom("a", 0),
        boom("b", 1),
        boom("c", 2),
        boom("d", 1).replace("root = [0, 0, 0]", "root = [0, 0.5, 0]")
    );
    std::fs::write(dir.path().join("boom4.toml"), four).expect("written");

    let cases: [(&[&str], &str); 4] = [
        (
            &["check", "many.toml"],
            "error: many.toml: field `coordinates`: 6001 [[coordinates]] entries: n = 6001 \
             coordinates in all; sam takes at most n = 1000",
        ),
        (
            &["check", "boom4.toml"],
            "error: boom4.toml: field `appendages[1] (a).elements`: appendage `a` (500 \
             consistent elements: 2000 coordinates): n = 2000 coordinates in all; sam \
             takes at most n = 1000",
        ),
        (
            &["run", "boom4.toml", "-o", "b.csv"],
            "error: boom4.toml: field `appendages[1] (a).elements`",
        ),
        (
            &["stability", "boom1.toml"],
            "error: boom1.toml: field `appendages[1] (a).elements`",
        ),
    ];
    for (args, start) in cases {
        let out = sam_fails(args, dir.path());
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.starts_with(start), "{args:?}: {err}");
    }
    let peak_kb = common::children_peak_rss_kb();
    // Refused by counting: nothing grows with n (the file itself is 100 kB).
    assert!(peak_kb < 60 * 1024, "peak RSS {peak_kb} kB");
}
