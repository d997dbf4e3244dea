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

/// `lines` with the cells of `columns` (0-based) of every row replaced by `cell`.
fn with_cells(lines: &[String], columns: &[usize], cell: &str) -> Vec<String> {
    let mut out = vec![lines[0].clone()];
    for line in &lines[1..] {
        let mut cells: Vec<&str> = line.split(',').collect();
        for &c in columns {
            cells[c] = cell;
        }
        out.push(cells.join(","));
    }
    out
}

#[test]
fn err_plot_of_a_table_without_a_finite_value_is_refused() {
    // Every t, alpha and omega NaN: the figure would be empty axes, and sam said nothing.
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    let nan = with_cells(&lines, &[1, 3, 4, 5], "NaN");
    let err = plot_error(dir.path(), &nan);
    assert_eq!(
        err.trim(),
        "error: bad.csv: nothing to draw: t or alpha_deg is NaN or infinite in every row (11 \
         rows); no plot was written",
        "{err}"
    );
}

#[test]
fn val_plot_warns_of_values_beyond_the_axes_and_values_not_drawn() {
    // alpha beyond f64::MAX / 4 is drawn at the edge of its axis: said, not silent. The
    // omega values NaN are not drawn: said too. The plot is written.
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    let odd = with_cells(&with_cells(&lines, &[1], "1e308"), &[4], "nan");
    std::fs::write(dir.path().join("odd.csv"), odd.join("\n") + "\n").expect("write");
    let out = sam(&["plot", "odd.csv", "-o", "odd.svg"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(dir.path().join("odd.svg").exists());
    assert_eq!(
        text(&out.stderr),
        "warning: odd.csv: 11 values beyond ±4.5e307 (a quarter of the largest number, the \
         most an axis spans) are drawn at the edge of the axes, not to scale\n\
         warning: odd.csv: 11 values of t, alpha_deg, omega or q are NaN or infinite and not \
         drawn\n"
    );
    // A table of ordinary values: no warning.
    let out = sam(&["plot", "t.csv", "-o", "t.svg"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stderr), "");
}

/// A row longer than the line cap (2 MB of digits after a good header) is refused at
/// the cap, naming its line.
#[test]
fn err_plot_of_a_row_over_the_line_cap_names_its_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    let long = format!("{}\n{}{}\n", lines[0], lines[1], "7".repeat(2_000_000));
    std::fs::write(dir.path().join("long.csv"), long).expect("write");
    let out = sam_fails(&["plot", "long.csv", "-o", "x.png"], dir.path());
    let err = text(&out.stderr);
    assert!(
        err.contains("long.csv, line 2: the line is longer than 1048576 bytes"),
        "{err}"
    );
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn err_plot_shows_control_characters_of_a_table_escaped() {
    // A header naming a column with an escape sequence or a carriage return is no table of
    // sam's (its names are letters, digits and _): refused with the name escaped. A cell
    // holding one is named escaped too, and a --title holding one is drawn escaped: no raw
    // control character reaches the terminal or the SVG (where it breaks the XML).
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    for (name, shown) in [("x\u{1b}[31m", "x<U+001B>[31m"), ("\"x\r\"", "x<U+000D>")] {
        let mut header: Vec<String> = lines[0].split(',').map(str::to_string).collect();
        header[11] = name.to_string();
        header[12] = format!("{name}_dot");
        let mut bad = lines.clone();
        bad[0] = header.join(",");
        let err = plot_error(dir.path(), &bad);
        assert_eq!(
            err.trim(),
            format!(
                "error: bad.csv, line 1: not a sam table: the name of column 12, `{shown}`, \
                 holds a control character (sam names its columns with letters, digits and _ \
                 only)"
            ),
            "{err:?}"
        );
    }
    let bad = with_cells(&lines, &[3], "1\u{1b}[2J\u{7}");
    let err = plot_error(dir.path(), &bad);
    assert!(
        err.contains("bad.csv, line 2: column omega1: `1<U+001B>[2J<U+0007>` is not a number"),
        "{err:?}"
    );
    assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "{err:?}");
    let out = sam(
        &[
            "plot",
            "t.csv",
            "-o",
            "t.svg",
            "--title",
            "a\u{1b}[31mb\u{7}",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let svg = std::fs::read_to_string(dir.path().join("t.svg")).expect("svg");
    assert!(!svg.contains('\u{1b}') && !svg.contains('\u{7}'));
    assert!(
        svg.contains("a&lt;U+001B&gt;[31mb&lt;U+0007&gt;"),
        "title not drawn escaped"
    );
}

#[test]
fn err_plot_with_the_system_file_of_another_system_warns() {
    // Reviewer's R12: a table of the paper's example (coordinate x) plotted with the hinged
    // panel's file (coordinate theta) was drawn without a word, its q_r axis in SI terms.
    let dir = tempfile::tempdir().expect("tempdir");
    table(dir.path());
    let panel = example("hinged_panel.toml");
    let panel = panel.to_str().expect("utf-8 path");
    let out = sam(
        &["plot", "t.csv", "-o", "t.svg", "--system", panel],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(dir.path().join("t.svg").exists());
    assert_eq!(
        text(&out.stderr),
        format!(
            "warning: t.csv is not a table of {panel}: {panel} has no coordinate for its \
             columns x, x_dot (its coordinates: theta); its q_r are labelled in SI terms (m \
             or rad), not in {panel}'s units\n"
        )
    );
    // With its own system's file: no warning, and q_r in the file's units.
    let own = example("nutation_damper.toml");
    let own = own.to_str().expect("utf-8 path");
    let out = sam(
        &["plot", "t.csv", "-o", "t.svg", "--system", own],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stderr), "");
    let svg = std::fs::read_to_string(dir.path().join("t.svg")).expect("svg");
    assert!(svg.contains("q_r (m)"), "q_r not in the file's units");
}

/// The texts of an SVG drawn at the font size (in px) `size`, as plotters writes them (the
/// size over 1.24, the text on the line after its tag).
fn svg_texts(svg: &str, size: f64) -> Vec<String> {
    let tag = format!("font-size=\"{}\"", size / 1.24);
    let lines: Vec<&str> = svg.lines().collect();
    lines
        .windows(2)
        .filter(|w| w[0].starts_with("<text") && w[0].contains(&tag))
        .map(|w| w[1].to_string())
        .collect()
}

#[test]
fn regress_plot_of_many_tables_caps_its_legends_and_shortens_its_title() {
    // Reviewer's S21: `sam plot` of 14 tables drew a title of 14 names joined by "vs"
    // (cut off on both sides of the figure), legends of up to 56 entries (running off the
    // bottom of their panels) and legend entries wider than their column.
    let dir = tempfile::tempdir().expect("tempdir");
    let lines = table(dir.path());
    let mut args = vec!["plot".to_string()];
    for k in 1..=14 {
        let name = format!("a_rather_long_table_name_number_{k:02}.csv");
        std::fs::write(dir.path().join(&name), lines.join("\n") + "\n").expect("write");
        args.push(name);
    }
    args.extend(["-o", "many.svg", "-q"].map(String::from));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    sam_ok(&args, dir.path());
    let svg = std::fs::read_to_string(dir.path().join("many.svg")).expect("svg");
    let title = svg_texts(&svg, 28.0);
    assert_eq!(title.len(), 1, "{title:?}");
    assert!(
        title[0].starts_with("a_rather_long_table_name_number_01 vs ")
            && title[0].ends_with('…')
            && title[0].chars().count() < 110,
        "{title:?}"
    );
    // The legends' entries (the tick labels share their font size).
    let legend: Vec<String> = svg_texts(&svg, 13.0)
        .into_iter()
        .filter(|t| t.starts_with("a_rathe") || t.starts_with('…'))
        .collect();
    // q_r: 14 tables of one coordinate; ω: 14 × 3 entries, drift 14 × 2 (the α legend's 14
    // fit): each legend as many as its panel holds, then how many more.
    let more: Vec<&String> = legend.iter().filter(|t| t.starts_with("… and ")).collect();
    assert_eq!(more.len(), 2, "{more:?}");
    for m in &more {
        assert!(m.ends_with(" more"), "{m}");
    }
    let entries = legend.len() - more.len();
    assert!(entries < 14 * 7 - 20, "{entries} entries: {legend:?}");
    for t in &legend {
        assert!(
            t.chars().count() <= 45,
            "wider than the legend's column: {t}"
        );
    }
    // Cut in their middle, the entries still tell the tables and quantities apart.
    assert!(
        ["number_14: alpha", "number_14: x", "_01: omega3"]
            .iter()
            .all(|end| legend.iter().any(|t| t.ends_with(end))),
        "{legend:?}"
    );
}
