//! Terminal summaries of models with many coordinates stay short: `sam check`, `sam run`
//! and `sam compare` list the first coordinates and those of the largest figures, and say
//! how many more there are (all of them are in the tables); models of up to 16
//! coordinates keep one line per coordinate.

mod common;

use common::{example, sam_ok};

/// The lines of `out` starting with `prefix`.
fn count(out: &str, prefix: &str) -> usize {
    out.lines().filter(|l| l.starts_with(prefix)).count()
}

#[test]
fn regress_check_of_the_large_boom_lists_a_few_coordinates_and_h_tilde_rows() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("large_boom.toml");
    let out = sam_ok(&["check", f.to_str().unwrap()], dir.path());
    // 2038 lines before: one per coordinate and one h~ line per coordinate.
    assert!(
        out.lines().count() < 80,
        "{} lines:\n{out}",
        out.lines().count()
    );
    assert!(
        out.contains("   4 boom_w2      q(0) = 0 m            q_dot(0) = 0 m/s\n     … 996 more coordinates, all with q(0) = 0 and q_dot(0) = 0\n"),
        "{out}"
    );
    // The first four h~ rows, then the largest (the outer nodes), counted to 1000.
    assert_eq!(count(&out, "h~_"), 12, "{out}");
    assert!(
        out.contains("h~_boom_u1       [0, 0, -0.02825098] kg m"),
        "{out}"
    );
    assert!(
        out.contains("h~_boom_w499     [0.426651, 0, 0] kg m"),
        "{out}"
    );
    let left_out: usize = out
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("… "))
        .filter(|l| !l.contains("q(0)"))
        .map(|l| l.split(' ').next().unwrap().parse::<usize>().unwrap())
        .sum();
    assert_eq!(left_out + 12, 1000, "{out}");
    assert!(
        out.contains("… 986 more coordinates, of smaller |h~_r|\n"),
        "{out}"
    );
}

#[test]
fn regress_run_and_compare_of_forty_coordinates_list_the_first_and_the_largest() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("spinning_booms.toml");
    let f = f.to_str().unwrap();
    let out = sam_ok(
        &["run", f, "-q", "--t-end", "20", "-o", "b.csv"],
        dir.path(),
    );
    // The first four, then the outer nodes of both booms (the largest |q|); the gaps of
    // one are shown rather than counted.
    assert_eq!(count(&out, "max |boom_"), 4 + 7 + 8, "{out}");
    for shown in ["max |boom_a_u1| ", "max |boom_a_u10| ", "max |boom_b_w10| "] {
        assert!(out.contains(shown), "{shown}: {out}");
    }
    assert!(
        out.contains("                 … 8 more coordinates, smaller; all in the table\n"),
        "{out}"
    );
    assert!(
        out.contains("                 … 13 more coordinates\n"),
        "{out}"
    );
    // The table keeps every coordinate.
    let table = std::fs::read_to_string(dir.path().join("b.csv")).unwrap();
    let header = table.lines().next().unwrap();
    assert!(
        header.contains(",boom_a_u5,") && header.ends_with(",boom_b_w10,boom_b_w10_dot"),
        "{header}"
    );
    let out = sam_ok(
        &[
            "compare", f, "-q", "--t-end", "2", "--dt", "0.1", "-o", "cmp",
        ],
        dir.path(),
    );
    // Two summaries of 19 coordinates each, and the differences of at most 19.
    assert_eq!(count(&out, "max |boom_"), 2 * 19, "{out}");
    let deltas = count(&out, "max |delta boom_");
    assert!((2 * 12..=2 * 19).contains(&deltas), "{deltas}: {out}");
    assert!(out.contains("smaller; all in the tables\n"), "{out}");
}

#[test]
fn regress_small_models_list_every_coordinate() {
    let dir = tempfile::tempdir().unwrap();
    let f = example("spinning_booms_modal.toml");
    let f = f.to_str().unwrap();
    let out = sam_ok(&["run", f, "-q", "--t-end", "2", "-o", "m.csv"], dir.path());
    assert_eq!(count(&out, "max |boom_"), 8, "{out}");
    assert!(!out.contains(" more coordinate"), "{out}");
    let out = sam_ok(&["check", f], dir.path());
    assert_eq!(count(&out, "h~_boom_"), 8, "{out}");
    assert!(!out.contains(" more coordinate"), "{out}");
}
