//! The figure of `sam plot`: tables read back from CSV, overlaid, and the check that they
//! belong together. [`plot_tables`] streams each table twice (its peaks, then its thinned
//! curves, [`super::stream`]), so its memory does not grow with the tables' length.

use super::curves::{drawn_coordinates, Curves, Quantity};
use super::stream::{scan, thin};
use super::{drift_panel, omega_panel, panel, q_label, q_panel, series, Figure, Group};
use super::{ALPHA_CAPTION, MAX_COORDINATES_DRAWN};
use crate::jet::Vec3;
use crate::output::Table;
use crate::units::Unit;

/// One table in the figure of `sam plot`: its label, coordinates, model and curves.
struct Drawn<'a> {
    label: &'a str,
    coordinates: &'a [String],
    exact: bool,
    curves: &'a dyn Curves,
}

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
    let rows: Vec<&[crate::engine::Row]> = tables.iter().map(|(_, t)| t.rows.as_slice()).collect();
    let drawn: Vec<Drawn<'_>> = tables
        .iter()
        .zip(&rows)
        .map(|((label, t), rows)| Drawn {
            label,
            coordinates: &t.coordinates,
            exact: t.exact,
            curves: rows,
        })
        .collect();
    figure_of(title, &drawn, names, units)
}

/// The figure of `sam plot` of the tables `tables`, in the `units` of the coordinates
/// `names` (see [`tables_figure_in_units`]).
fn figure_of(title: &str, tables: &[Drawn<'_>], names: &[String], units: &[Unit]) -> Figure {
    let units_of = |t: &Drawn<'_>| -> Option<Vec<Unit>> {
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
        .map(|(i, t)| Group {
            prefix: if many {
                format!("{}: ", t.label)
            } else {
                String::new()
            },
            curves: t.curves,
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
                g.curves.points(Quantity::Alpha),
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
    for (g, t) in groups.iter().zip(tables) {
        if !t.coordinates.is_empty() {
            let units = units_of(t);
            let p = q_panel(std::slice::from_ref(g), t.coordinates, units.as_deref());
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
    let starts: Vec<Start<'_>> = tables
        .iter()
        .map(|(label, t)| Start {
            label,
            coordinates: &t.coordinates,
            omega0: t.rows.first().map(|r| r.omega),
        })
        .collect();
    unrelated(&starts)
}

/// What [`unrelated_tables`] compares of a table: its label, coordinates and ω at t = 0.
struct Start<'a> {
    label: &'a str,
    coordinates: &'a [String],
    omega0: Option<Vec3>,
}

fn unrelated(tables: &[Start<'_>]) -> Option<String> {
    let first = tables.first()?;
    let first_label = first.label;
    // ω(0) comes from the file; the linear model's ω(0), from (46), differs from it at
    // second order in q(0), q̇(0) (4e-8 relative on the boom example), so the two models'
    // tables agree to far better than the tolerance below, and unrelated runs do not.
    for t in &tables[1..] {
        let label = t.label;
        if t.coordinates != first.coordinates {
            return Some(format!(
                "{label} and {first_label} are tables of different systems (coordinates {} \
                 vs {}): their curves are overlaid but do not compare",
                few(t.coordinates),
                few(first.coordinates)
            ));
        }
        if let (Some(w), Some(w0)) = (t.omega0, first.omega0) {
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
/// by "vs"). Returns the warnings, one a line, if any, for the caller to show: the
/// [`unrelated_tables`] warning, and for each table the values drawn at an axis' edge
/// (beyond ±4.5e307, a quarter of the largest double) or not drawn (NaN, infinite).
/// A table with no row of finite t and α is refused ([`TableProblem::NothingToDraw`]):
/// its figure would be empty axes.
///
/// [`TableProblem::NothingToDraw`]: crate::table_read::TableProblem::NothingToDraw
///
/// Each table is read twice, a row at a time (its peaks, then its thinned curves), so
/// memory does not grow with the tables' length.
pub fn plot_tables(
    paths: &[std::path::PathBuf],
    output: &std::path::Path,
    system: Option<&std::path::Path>,
    title: Option<&str>,
) -> crate::Result<Option<String>> {
    let (bytes, warnings) = render_tables(paths, output, system, title)?;
    crate::output::write_atomic(output, &bytes)?;
    Ok(warnings)
}

/// [`plot_tables`] without the write: the figure's bytes (PNG or SVG, by `output`'s
/// extension) and the warnings. The caller writes the bytes; `sam plot` does so once a
/// signal can no longer end it halfway through the write.
pub fn render_tables(
    paths: &[std::path::PathBuf],
    output: &std::path::Path,
    system: Option<&std::path::Path>,
    title: Option<&str>,
) -> crate::Result<(Vec<u8>, Option<String>)> {
    super::Format::of(output)?;
    let system_file = system;
    let system = system.map(crate::model::System::from_file).transpose()?;
    let mut read = Vec::with_capacity(paths.len());
    for path in paths {
        let label = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().to_string(),
        );
        let scanned = scan(path)?;
        if scanned.oddities.drawable_rows == 0 {
            return Err(crate::SamError::Table {
                file: path.display().to_string(),
                line: None,
                problem: crate::table_read::TableProblem::NothingToDraw {
                    rows: scanned.stats.rows,
                },
            });
        }
        let n = scanned.coordinates.len();
        let shown = drawn_coordinates(n, |k| scanned.stats.peaks[k]);
        let thinned = thin(path, &scanned.stats, &shown)?;
        read.push((label, scanned, thinned));
    }
    let title = title.map_or_else(
        || {
            read.iter()
                .map(|(l, _, _)| l.as_str())
                .collect::<Vec<_>>()
                .join(" vs ")
        },
        // A title given by the caller is drawn as text: its control characters are shown
        // escaped, never written raw into an SVG (where they break the XML) or a PNG.
        crate::error::escape_controls,
    );
    let drawn: Vec<Drawn<'_>> = read
        .iter()
        .map(|(label, s, thinned)| Drawn {
            label,
            coordinates: &s.coordinates,
            exact: s.exact,
            curves: thinned,
        })
        .collect();
    let fig = match &system {
        Some(s) => figure_of(
            &title,
            &drawn,
            s.coordinates(),
            &crate::units::coordinate_units(s),
        ),
        None => figure_of(&title, &drawn, &[], &[]),
    };
    let bytes = super::render_figure(&fig, output)?;
    let starts: Vec<Start<'_>> = read
        .iter()
        .map(|(label, s, _)| Start {
            label,
            coordinates: &s.coordinates,
            omega0: Some(s.omega0),
        })
        .collect();
    let mut warnings: Vec<String> = unrelated(&starts).into_iter().collect();
    if let (Some(system), Some(file)) = (&system, system_file) {
        for (path, (_, s, _)) in paths.iter().zip(&read) {
            warnings.extend(not_of_system(
                &path.display().to_string(),
                &s.coordinates,
                &file.display().to_string(),
                system.coordinates(),
            ));
        }
    }
    for (path, (_, s, _)) in paths.iter().zip(&read) {
        warnings.extend(odd_values(&path.display().to_string(), &s.oddities));
    }
    Ok((bytes, (!warnings.is_empty()).then(|| warnings.join("\n"))))
}

/// A warning for `sam plot --system FILE` when the table at `file` is not a table of that
/// system: its coordinates (from its `NAME, NAME_dot` columns) are not the system's. Its q_r
/// are then labelled in SI terms, not in the system's units (reviewer's R12: nothing was
/// said). Like the warning for tables of different systems, the plot is still drawn.
fn not_of_system(
    file: &str,
    table: &[String],
    system_file: &str,
    system: &[String],
) -> Option<String> {
    let foreign: Vec<String> = table
        .iter()
        .filter(|c| !system.contains(c))
        .flat_map(|c| [c.clone(), format!("{c}_dot")])
        .collect();
    if foreign.is_empty() {
        // Each coordinate has its unit; a table of some of them is still another system's.
        return (table.len() < system.len()).then(|| {
            format!(
                "{file} is not a table of {system_file}: its coordinates ({}) are only some of \
                 {system_file}'s ({})",
                few(table),
                few(system)
            )
        });
    }
    Some(format!(
        "{file} is not a table of {system_file}: {system_file} has no coordinate for its {} \
         {} (its coordinates: {}); its q_r are labelled in SI terms (m or rad), not in \
         {system_file}'s units",
        if foreign.len() == 1 {
            "column"
        } else {
            "columns"
        },
        few(&foreign),
        few(system)
    ))
}

/// Names for a warning: all of them up to 8, else the first 8 and how many there are.
fn few(names: &[String]) -> String {
    const SHOWN: usize = 8;
    if names.len() <= SHOWN {
        return names_or_none(names);
    }
    format!("{}, … ({} in all)", names[..SHOWN].join(", "), names.len())
}

/// The warnings of a table's [`Oddities`], one per kind.
fn odd_values(file: &str, odd: &super::stream::Oddities) -> Vec<String> {
    let values = |n: u64| crate::units::count(n, "value", "values");
    let mut w = Vec::new();
    if odd.beyond_axis > 0 {
        w.push(format!(
            "{file}: {} beyond ±{:.1e} (a quarter of the largest number, the most an axis \
             spans) {} drawn at the edge of the axes, not to scale",
            values(odd.beyond_axis),
            super::draw::AXIS_LIMIT,
            if odd.beyond_axis == 1 { "is" } else { "are" }
        ));
    }
    if odd.not_finite > 0 {
        w.push(format!(
            "{file}: {} of t, alpha_deg, omega or q {} NaN or infinite and not drawn",
            values(odd.not_finite),
            if odd.not_finite == 1 { "is" } else { "are" }
        ));
    }
    w
}
