//! The figure of `sam plot`: tables read back from CSV, overlaid, and the check that they
//! belong together.

use super::{column, drift_panel, omega_panel, panel, q_label, q_panel, series, Figure, Group};
use super::{ALPHA_CAPTION, MAX_COORDINATES_DRAWN};
use crate::output::Table;
use crate::units::Unit;

/// The figure of `sam plot`: tables read back from CSV, overlaid, labelled by `labels`.
/// The first two tables' curves of one quantity pair up (solid, dashed; the usual pair is
/// `linear.csv` and `exact.csv`); further tables take further colours. Tables do not
/// record units, so q_r is labelled in SI terms; see [`tables_figure_in_units`].
pub fn tables_figure(title: &str, tables: &[(String, Table)]) -> Figure {
    tables_figure_in_units(title, tables, &[], &[])
}

/// [`tables_figure`] with the units of the system the tables came from: each table
/// coordinate named in `names` is labelled with its unit from `units` (a table whose
/// coordinates are not all in `names` keeps the SI label).
pub fn tables_figure_in_units(
    title: &str,
    tables: &[(String, Table)],
    names: &[String],
    units: &[Unit],
) -> Figure {
    let units_of = |t: &Table| -> Option<Vec<Unit>> {
        t.coordinates
            .iter()
            .map(|c| {
                names
                    .iter()
                    .position(|n| n == c)
                    .and_then(|k| units.get(k).copied())
            })
            .collect()
    };
    let many = tables.len() > 1;
    let groups: Vec<Group<'_>> = tables
        .iter()
        .enumerate()
        .map(|(i, (label, t))| Group {
            prefix: if many {
                format!("{label}: ")
            } else {
                String::new()
            },
            rows: &t.rows,
            dashed: i % 2 == 1,
            colour_offset: (i / 2) * (MAX_COORDINATES_DRAWN + 1),
            linear: !t.exact,
        })
        .collect();
    let alpha = groups
        .iter()
        .map(|g| {
            series(
                format!("{}alpha", g.prefix),
                column(g.rows, |r| r.alpha_deg),
                g.colour_offset,
                g.dashed,
            )
        })
        .collect();
    let mut panels = vec![panel(ALPHA_CAPTION, "alpha (deg)", alpha)];
    // Coordinates overlay by name: the union of the tables' coordinates, each table
    // drawing those it has.
    let mut q = Vec::new();
    let mut q_caption = String::new();
    let mut labels: Vec<String> = Vec::new();
    for (g, (_, t)) in groups.iter().zip(tables) {
        if !t.coordinates.is_empty() {
            let units = units_of(t);
            let p = q_panel(std::slice::from_ref(g), &t.coordinates, units.as_deref());
            q_caption = p.caption;
            q.extend(p.series);
            if !labels.contains(&p.y_label) {
                labels.push(p.y_label);
            }
        }
    }
    if !q.is_empty() {
        // One label if the tables agree on units (the usual case), else the SI label.
        let label = match labels.as_slice() {
            [one] => one.clone(),
            _ => q_label(&[], None),
        };
        panels.push(panel(q_caption, label, q));
    }
    panels.push(omega_panel(&groups));
    panels.push(drift_panel(&groups));
    Figure {
        title: title.to_string(),
        panels,
    }
}

/// Relative difference of ω at t = 0 beyond which two tables start from different motions.
const START_TOLERANCE: f64 = 1e-3;

/// A warning for `sam plot` when the tables overlaid do not describe the same system
/// (different coordinates, or different motions at t = 0), naming the tables; None when
/// they agree.
pub fn unrelated_tables(tables: &[(String, Table)]) -> Option<String> {
    let (first_label, first) = tables.first()?;
    // ω(0) comes from the file; the linear model's ω(0), from (46), differs from it at
    // second order in q(0), q̇(0) (4e-8 relative on the boom example), so the two models'
    // tables agree to far better than the tolerance below, and unrelated runs do not.
    let start = |t: &Table| t.rows.first().map(|r| r.omega);
    for (label, t) in &tables[1..] {
        if t.coordinates != first.coordinates {
            return Some(format!(
                "{label} and {first_label} are tables of different systems (coordinates {} \
                 vs {}): their curves are overlaid but do not compare",
                names_or_none(&t.coordinates),
                names_or_none(&first.coordinates)
            ));
        }
        if let (Some(w), Some(w0)) = (start(t), start(first)) {
            if (w - w0).norm() > START_TOLERANCE * w0.norm().max(f64::MIN_POSITIVE) {
                return Some(format!(
                    "{label} and {first_label} start from different motions (omega at t = 0 \
                     differs): their curves are overlaid but do not compare"
                ));
            }
        }
    }
    None
}

fn names_or_none(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// `sam plot`: reads the tables at `paths` (labelled by their file names), draws them into
/// one figure at `output` (PNG or SVG by its extension), with the coordinates' units of
/// the system file `system` if given, and the title `title` (default: the labels joined
/// by "vs"). Returns the [`unrelated_tables`] warning, if any, for the caller to show.
pub fn plot_tables(
    paths: &[std::path::PathBuf],
    output: &std::path::Path,
    system: Option<&std::path::Path>,
    title: Option<&str>,
) -> crate::Result<Option<String>> {
    super::Format::of(output)?;
    let system = system.map(crate::model::System::from_file).transpose()?;
    let mut read = Vec::with_capacity(paths.len());
    for path in paths {
        let label = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().to_string(),
        );
        read.push((label, crate::output::read_table(path)?));
    }
    let title = title.map_or_else(
        || {
            read.iter()
                .map(|(l, _)| l.as_str())
                .collect::<Vec<_>>()
                .join(" vs ")
        },
        str::to_string,
    );
    let fig = match &system {
        Some(s) => tables_figure_in_units(
            &title,
            &read,
            s.coordinates(),
            &crate::units::coordinate_units(s),
        ),
        None => tables_figure(&title, &read),
    };
    super::write_figure(&fig, output)?;
    Ok(unrelated_tables(&read))
}
