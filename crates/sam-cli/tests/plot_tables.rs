//! `sam plot` of damaged tables: a torn row, a cell that is no number, a header without
//! rows and an empty file are each refused in plain words naming the file, the line and
//! what is wrong (none of the csv crate's own text), and no plot is left behind.

mod common;
use common::{example, sam, sam_fails, sam_ok, text};

/// A table of the paper's example, 11 rows, as `t.csv` in `dir`; returns its lines.
fn table(dir: &std::path::Path) -> Vec<String> {
    let f = example("nutation_damper.toml");
    let f = f.to_str().expect("utf-8 path");
    sam_ok(&["run", f, "-q", "-o", "t.csv", "--t-end", "10"], dir);
    let csv = std::fs::read_to_string(dir.join("t.csv")).expect("the table");
    csv.lines().map(str::to_string).collect()
}

/// `sam plot bad.csv`'s message, after checking it failed cleanly and drew nothing.
fn plot_error(dir: &std::path::Path, lines: &[String]) -> String {
    std::fs::write(dir.join("bad.csv"), lines.join("\n") + "\n").expect("write");
    let out = sam_fails(&["plot", "bad.csv", "-o", "x.png"], dir);
    let err = text(&out.stderr);
    assert!(!dir.join("x.png").exists(), "{err}");
    for leak in ["CSV error", "record", "byte", "field `"] {
        assert!(!err.contains(leak), "`{leak}` in {err}");
    }
    err
}

#[test]
fn err_plot_of_a_torn_row_names_file_line_and_the_cells() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut lines = table(dir.path());
    let columns = lines[0].split(',').count();
    assert_eq!(columns, 13, "the example has one coordinate: {}", lines[0]);
    // Line 6 (the fifth row) cut after its third cell, as a torn write would leave it.
    let cut: Vec<&str> = lines[5].split(',').take(3).collect();
    lines[5] = cut.join(",");
    let err = plot_error(dir.path(), &lines);
    assert_eq!(
        err.trim(),
        "error: bad.csv, line 6: the row has 3 cells where the header has 13: it is cut \
         short or damaged",
        "{err}"
    );
}

#[test]
fn err_plot_of_a_cell_that_is_no_number_names_its_column() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut lines = table(dir.path());
    let mut cells: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    cells[3] = "abc".into();
    lines[2] = cells.join(",");
    let err = plot_error(dir.path(), &lines);
    assert!(
        err.contains("bad.csv, line 3: column omega1: `abc` is not a number"),
        "{err}"
    );
}

#[test]
fn err_plot_of_a_header_alone_or_an_empty_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    let err = plot_error(dir.path(), &lines[..1]);
    assert!(
        err.contains("bad.csv, line 2: the table has a header but no rows"),
        "{err}"
    );
    std::fs::write(dir.path().join("empty.csv"), "").expect("write");
    let out = sam_fails(&["plot", "empty.csv", "-o", "x.png"], dir.path());
    let err = text(&out.stderr);
    assert!(err.contains("empty.csv: the file is empty"), "{err}");
}

#[test]
fn regress_plot_of_a_table_with_a_single_row() {
    // One row (t_end 0) is a table too: plotted, one point a curve.
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    std::fs::write(dir.path().join("one.csv"), lines[..2].join("\n") + "\n").expect("write");
    let out = sam(&["plot", "one.csv", "-o", "one.svg"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(dir.path().join("one.svg").exists());
}
