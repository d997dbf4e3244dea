//! Plots of a motion: the paper's Fig. 2 view (α against t), q_r(t), ω(t) and the drift of
//! the invariants, as PNG or SVG, drawn with plotters.
//!
//! Text is drawn with DejaVu Sans, compiled into the program (`assets/DejaVuSans.ttf`, its
//! licence beside it), so plots render on a machine with no font packages at all. Figures
//! are written atomically like tables.

use crate::compare::Comparison;
use crate::engine::{Model, Row};
use crate::error::{Result, SamError};
use crate::output::write_atomic;
use crate::units::{num, Unit};
use std::path::Path;

mod curves;
pub(crate) mod draw;
mod stream;
mod tables;

pub use curves::{drawn_coordinates, Curves, Envelope, Quantity, Thinned, Thinner, PLOT_BUCKETS};
pub use stream::{compare_figure_of_tables, run_figure_of_table, TableStats};
pub use tables::{
    plot_tables, render_tables, tables_figure, tables_figure_in_units, unrelated_tables,
};

/// Size of a figure in pixels (PNG) or user units (SVG).
pub const FIGURE_SIZE: (u32, u32) = (1400, 1000);

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text (empty: no legend entry, e.g. the second of a pair of threshold lines).
    pub label: String,
    /// (t, value) points.
    pub points: Vec<(f64, f64)>,
    /// Colour, an index into the palette: the curves of one quantity from two models (or
    /// two tables) share it and differ by [`Series::dashed`].
    pub colour: usize,
    /// Drawn dashed: the exact model's curve beside the linear one's, a threshold line.
    pub dashed: bool,
}

/// One set of axes, its legend beside it (outside the data).
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the axes.
    pub caption: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// A log-scale y axis (values ≤ 0 are not drawn): for drifts spanning decades.
    pub log_y: bool,
}

/// A titled grid of panels (two columns).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
}

/// Image formats, chosen by the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Portable Network Graphics.
    Png,
    /// Scalable Vector Graphics.
    Svg,
}

impl Format {
    /// The format of `path` from its extension (`.png` or `.svg`).
    pub fn of(path: &Path) -> Result<Format> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(SamError::PlotFormat {
                path: path.to_path_buf(),
            }),
        }
    }
}

fn series(
    label: impl Into<String>,
    points: Vec<(f64, f64)>,
    colour: usize,
    dashed: bool,
) -> Series {
    Series {
        label: label.into(),
        points,
        colour,
        dashed,
    }
}

fn panel(caption: impl Into<String>, y_label: impl Into<String>, series: Vec<Series>) -> Panel {
    Panel {
        caption: caption.into(),
        y_label: y_label.into(),
        series,
        log_y: false,
    }
}

/// One run's curves in a figure: a legend prefix, the curves, whether they are dashed,
/// and whether they are the linear model's (its H is H_lin).
struct Group<'a> {
    prefix: String,
    curves: &'a dyn Curves,
    dashed: bool,
    colour_offset: usize,
    linear: bool,
}

/// |(|H|/|H(0)| − 1)| and |ε1²+ε2²+ε3²+ε4² − 1| of each group, for a log axis: colour 0
/// for H, 1 for ε, so the two models' curves of one invariant pair up.
fn drift_panel(groups: &[Group<'_>]) -> Panel {
    let mut s = Vec::new();
    for g in groups {
        let h = if g.linear { "H_lin" } else { "H" };
        s.push(series(
            format!("{}|{h}| / |{h}(0)| - 1", g.prefix),
            g.curves.points(Quantity::HDrift),
            g.colour_offset,
            g.dashed,
        ));
        s.push(series(
            format!("{}eps norm - 1", g.prefix),
            g.curves.points(Quantity::EpsDrift),
            g.colour_offset + 1,
            g.dashed,
        ));
    }
    Panel {
        log_y: true,
        ..panel("Drift of the invariants", "|drift| (log scale)", s)
    }
}

/// At most this many coordinates are drawn in a q_r panel (the largest), to keep it legible.
pub const MAX_COORDINATES_DRAWN: usize = 4;

/// The y-axis label of a q_r panel: the units of the coordinates drawn, or, for tables read
/// back (which do not record units), the SI unit of each coordinate in general terms.
fn q_label(shown: &[usize], units: Option<&[Unit]>) -> String {
    let Some(units) = units else {
        return "q_r (SI: m or rad, by coordinate)".into();
    };
    let mut symbols: Vec<&str> = Vec::new();
    for &k in shown {
        let s = units.get(k).map_or("", |u| u.symbol());
        if !symbols.contains(&s) {
            symbols.push(s);
        }
    }
    format!("q_r ({})", symbols.join(", "))
}

/// Largest |q_k| over the groups.
fn peak_of(groups: &[Group<'_>], k: usize) -> f64 {
    groups.iter().map(|g| g.curves.peak(k)).fold(0.0, f64::max)
}

fn q_panel(groups: &[Group<'_>], names: &[String], units: Option<&[Unit]>) -> Panel {
    let shown = drawn_coordinates(names.len(), |k| peak_of(groups, k));
    let mut s = Vec::new();
    for g in groups {
        for (c, &k) in shown.iter().enumerate() {
            let unit = units
                .and_then(|u| u.get(k))
                .map_or(String::new(), |u| format!(" ({})", u.symbol()));
            s.push(series(
                format!("{}{}{unit}", g.prefix, names[k]),
                g.curves.points(Quantity::Q(k)),
                g.colour_offset + c,
                g.dashed,
            ));
        }
    }
    let caption = if shown.len() < names.len() {
        format!(
            "Internal coordinates q_r ({} largest of {})",
            shown.len(),
            names.len()
        )
    } else {
        "Internal coordinates q_r".to_string()
    };
    panel(caption, q_label(&shown, units), s)
}

fn omega_panel(groups: &[Group<'_>]) -> Panel {
    let mut s = Vec::new();
    for g in groups {
        for i in 0..3 {
            s.push(series(
                format!("{}omega{}", g.prefix, i + 1),
                g.curves.points(Quantity::Omega(i)),
                g.colour_offset + i,
                g.dashed,
            ));
        }
    }
    panel(
        "Angular velocity of B in N (b-components)",
        "omega_i (rad/s)",
        s,
    )
}

const ALPHA_CAPTION: &str = "Angle alpha between b1 and the angular momentum";

fn heading(title: &str, date: Option<&str>) -> String {
    match date {
        Some(d) => format!("{title} ({d})"),
        None => title.to_string(),
    }
}

/// The figure of one run: α (with the locked system's α, the paper's "rigid body motion"
/// line, when given), q_r with each coordinate's unit, ω and the drift of the invariants.
pub fn run_figure(
    title: &str,
    date: Option<&str>,
    rows: &[Row],
    names: &[String],
    units: &[Unit],
    model: Model,
    rigid: Option<&[Row]>,
) -> Figure {
    let rigid = rigid.map(|r| r.points(Quantity::Alpha));
    run_figure_of(title, date, &rows, names, units, model, rigid)
}

/// [`run_figure`] of `curves` (rows, or a table thinned as it streamed), with the rigid
/// body's α points if given.
fn run_figure_of(
    title: &str,
    date: Option<&str>,
    curves: &dyn Curves,
    names: &[String],
    units: &[Unit],
    model: Model,
    rigid: Option<Vec<(f64, f64)>>,
) -> Figure {
    let mut alpha = vec![series(
        format!("with internal motion ({model} model)"),
        curves.points(Quantity::Alpha),
        0,
        false,
    )];
    if let Some(rigid) = rigid {
        alpha.push(series("rigid body (coordinates locked)", rigid, 1, true));
    }
    let group = [Group {
        prefix: String::new(),
        curves,
        dashed: false,
        colour_offset: 0,
        linear: model == Model::Linear,
    }];
    let mut panels = vec![panel(ALPHA_CAPTION, "alpha (deg)", alpha)];
    if !names.is_empty() {
        panels.push(q_panel(&group, names, Some(units)));
    }
    panels.push(omega_panel(&group));
    panels.push(drift_panel(&group));
    Figure {
        title: heading(title, date),
        panels,
    }
}

/// The rows a comparison's figure draws: the two models' rows at the same times (all of
/// them, or the pairs a streamed comparison kept) and the threshold on |Δα|, deg.
#[derive(Debug, Clone, Copy)]
pub struct Overlay<'a> {
    /// The linear model's rows.
    pub linear: &'a [Row],
    /// The exact model's rows, at the same times.
    pub exact: &'a [Row],
    /// The threshold on |Δα|, deg.
    pub threshold_deg: f64,
}

impl<'a> From<&'a Comparison> for Overlay<'a> {
    fn from(c: &'a Comparison) -> Self {
        Overlay {
            linear: &c.linear.rows,
            exact: &c.exact.rows,
            threshold_deg: c.threshold_deg,
        }
    }
}

/// The figure of `sam compare`: α of both models overlaid, their difference with the
/// threshold it is judged by, q_r of both, and the drift of the invariants of both. A
/// quantity's linear and exact curves share a colour: solid linear, dashed exact.
pub fn compare_figure<'a>(
    title: &str,
    date: Option<&str>,
    c: impl Into<Overlay<'a>>,
    names: &[String],
    units: &[Unit],
) -> Figure {
    let c = c.into();
    let (lin, ex) = (c.linear, c.exact);
    let dalpha: Vec<(f64, f64)> = lin
        .iter()
        .zip(ex)
        .map(|(a, b)| (a.t_s, a.alpha_deg - b.alpha_deg))
        .collect();
    let span = (
        lin.first().map_or(0.0, |r| r.t_s),
        lin.last().map_or(1.0, |r| r.t_s),
    );
    let delta = Delta {
        initial_deg: dalpha.first().map_or(0.0, |p| p.1),
        points: dalpha,
        span_s: span,
        threshold_deg: c.threshold_deg,
    };
    compare_figure_of(title, date, [&lin, &ex], delta, names, units)
}

/// The Δα panel's curve, the time span of its threshold lines, s, the threshold, deg, and
/// Δα at the first pair of rows (t = 0), deg.
struct Delta {
    points: Vec<(f64, f64)>,
    span_s: (f64, f64),
    threshold_deg: f64,
    initial_deg: f64,
}

impl Delta {
    /// The |Δα| beyond which the verdict counts the motion as not followed, deg: the
    /// threshold beyond |Δα(0)| ([`crate::compare::Differences::excess_deg`]), with the
    /// caption and legend entry that say so. An offset the terminal does not mention
    /// ([`crate::compare::Differences::initial_offset_shown`]) is left out.
    fn band(&self) -> (f64, String, String) {
        let thr = self.threshold_deg;
        let mut judged = crate::compare::Differences::new(thr, 0);
        judged.initial_dalpha_deg = self.initial_deg;
        if !judged.initial_offset_shown() {
            return (
                thr,
                format!("Linear minus exact (threshold {} deg)", num(thr, 7)),
                format!("threshold ±{} deg", num(thr, 7)),
            );
        }
        let offset = self.initial_deg.abs();
        (
            offset + thr,
            format!(
                "Linear minus exact (threshold {} deg beyond |delta alpha(0)| = {} deg)",
                num(thr, 7),
                num(offset, 7)
            ),
            format!("threshold ±({} + {}) deg", num(offset, 7), num(thr, 7)),
        )
    }
}

/// [`compare_figure`] of the curves of the linear and exact models and their Δα.
fn compare_figure_of(
    title: &str,
    date: Option<&str>,
    [lin, ex]: [&dyn Curves; 2],
    delta: Delta,
    names: &[String],
    units: &[Unit],
) -> Figure {
    let (t0, t1) = delta.span_s;
    let (band, caption, label) = delta.band();
    let groups = [
        Group {
            prefix: "linear ".into(),
            curves: lin,
            dashed: false,
            colour_offset: 0,
            linear: true,
        },
        Group {
            prefix: "exact ".into(),
            curves: ex,
            dashed: true,
            colour_offset: 0,
            linear: false,
        },
    ];
    let mut panels = vec![
        panel(
            ALPHA_CAPTION,
            "alpha (deg)",
            vec![
                series("linear model (SAM)", lin.points(Quantity::Alpha), 0, false),
                series("exact equations", ex.points(Quantity::Alpha), 0, true),
            ],
        ),
        panel(
            caption,
            "delta alpha (deg)",
            vec![
                series("alpha_linear - alpha_exact", delta.points, 0, false),
                series(label, vec![(t0, band), (t1, band)], 1, true),
                series("", vec![(t0, -band), (t1, -band)], 1, true),
            ],
        ),
    ];
    if !names.is_empty() {
        panels.push(q_panel(&groups, names, Some(units)));
    }
    panels.push(drift_panel(&groups));
    Figure {
        title: heading(title, date),
        panels,
    }
}

/// The figure as SVG text.
pub fn to_svg(fig: &Figure) -> Result<String> {
    draw::svg(fig, FIGURE_SIZE)
}

/// The figure drawn as the bytes of the file `path` (PNG or SVG, by extension), nothing
/// written yet: a command can let a signal end it while it draws, and write the bytes
/// whole once drawn ([`write_figure`] does both).
pub fn render_figure(fig: &Figure, path: &Path) -> Result<Vec<u8>> {
    match Format::of(path)? {
        Format::Svg => Ok(to_svg(fig)?.into_bytes()),
        Format::Png => draw::png(fig, FIGURE_SIZE, path),
    }
}

/// Writes the figure to `path` (PNG or SVG, by extension), atomically.
pub fn write_figure(fig: &Figure, path: &Path) -> Result<()> {
    write_atomic(path, &render_figure(fig, path)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::integrate;
    use crate::model::System;

    /// The values of the panel's dashed lines (the threshold band), in order.
    fn dashed_values(panel: &Panel) -> Vec<f64> {
        panel
            .series
            .iter()
            .filter(|s| s.dashed)
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .collect()
    }

    fn comparison() -> (System, Comparison) {
        let text = include_str!("../../../examples/two_dampers_and_panel.toml");
        comparison_of(text, "two_dampers_and_panel.toml")
    }

    /// Both models of the file `text` over 0..5 s, compared at the 0.2° threshold.
    fn comparison_of(text: &str, name: &str) -> (System, Comparison) {
        let system = System::from_toml_str(text, name).unwrap();
        let mut settings = *system.integration();
        settings.t_end_s = 5.0;
        let lin = integrate(
            &crate::linear::LinearModel::new(&system),
            &settings,
            &mut |_| {},
        );
        let exact = crate::exact::ExactModel::new(&system).unwrap();
        let ex = integrate(&exact, &settings, &mut |_| {});
        let c = Comparison::of(lin.unwrap(), ex.unwrap(), 0.2);
        (system, c)
    }

    #[test]
    fn compare_pairs_each_quantitys_linear_and_exact_curves_by_colour() {
        let (system, c) = comparison();
        let units = crate::units::coordinate_units(&system);
        let fig = compare_figure("t", None, &c, system.coordinates(), &units);
        let mut pairs = 0;
        for panel in &fig.panels[1..] {
            for lin in panel
                .series
                .iter()
                .filter(|s| s.label.starts_with("linear "))
            {
                let partner = lin
                    .label
                    .replacen("linear ", "exact ", 1)
                    .replace("H_lin", "H");
                let ex = panel
                    .series
                    .iter()
                    .find(|s| s.label == partner)
                    .unwrap_or_else(|| panic!("no `{partner}` beside `{}`", lin.label));
                assert_eq!(lin.colour, ex.colour, "{}", lin.label);
                assert!(!lin.dashed && ex.dashed, "{}", lin.label);
                pairs += 1;
            }
            // Within a panel, different quantities of one model have different colours.
            let mut linear: Vec<usize> = panel
                .series
                .iter()
                .filter(|s| s.label.starts_with("linear "))
                .map(|s| s.colour)
                .collect();
            let n = linear.len();
            linear.dedup();
            assert_eq!(linear.len(), n, "{}", panel.caption);
        }
        assert_eq!(pairs, 3 + 2, "x1, x2, theta; |H| and the eps norm");
        let alpha = &fig.panels[0].series;
        assert_eq!(alpha[0].colour, alpha[1].colour);
        let drift = fig.panels.last().unwrap();
        assert!(
            drift.log_y
                && drift
                    .series
                    .iter()
                    .all(|s| s.points.iter().all(|p| p.1 >= 0.0))
        );
    }

    #[test]
    fn the_delta_alpha_panel_draws_the_threshold_it_names() {
        let (system, c) = comparison();
        let units = crate::units::coordinate_units(&system);
        let fig = compare_figure("t", None, &c, system.coordinates(), &units);
        let panel = &fig.panels[1];
        assert!(panel.caption.contains("threshold 0.2 deg"));
        let lines = dashed_values(panel);
        assert_eq!(lines, [0.2, 0.2, -0.2, -0.2]);
    }

    #[test]
    fn regress_the_delta_alpha_band_is_where_the_verdict_judges() {
        // The paper's damper started at x(0) = 0.8 m: Δα(0) = -0.207°, and the verdict
        // judges |Δα| beyond it; the band was drawn at ±0.2° around 0, which the curve
        // started outside of.
        let text = include_str!("../../../examples/nutation_damper.toml")
            .replace("initial = 0.0", "initial = 0.8");
        let (system, c) = comparison_of(&text, "nutation_damper.toml");
        let d0 = c.differences.initial_dalpha_deg;
        assert!((d0 + 0.207).abs() < 1e-3, "{d0}");
        let units = crate::units::coordinate_units(&system);
        let fig = compare_figure("t", None, &c, system.coordinates(), &units);
        let panel = &fig.panels[1];
        assert!(
            panel
                .caption
                .contains("threshold 0.2 deg beyond |delta alpha(0)| = 0.2067"),
            "{}",
            panel.caption
        );
        let band = d0.abs() + 0.2;
        let lines = dashed_values(panel);
        assert_eq!(lines, [band, band, -band, -band]);
        assert!(panel.series[1].label.starts_with("threshold ±(0.2067"));
        // Where the curve leaves the band is where the verdict says it is not followed.
        let first_out = panel.series[0]
            .points
            .iter()
            .find(|p| p.1.abs() - d0.abs() > 0.2)
            .map(|p| p.0);
        assert_eq!(first_out, c.differences.first_exceed_s);
    }
}
