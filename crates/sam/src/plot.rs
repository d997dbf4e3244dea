//! Plots of a motion: the paper's Fig. 2 view (α against t), q_r(t), ω(t) and the drift of
//! the invariants, as PNG or SVG, drawn with plotters.
//!
//! Text is drawn with DejaVu Sans, compiled into the program (`assets/DejaVuSans.ttf`, its
//! licence beside it), so plots render on a machine with no font packages at all. Figures
//! are written atomically like tables.

use crate::compare::Comparison;
use crate::engine::Row;
use crate::error::{Result, SamError};
use crate::output::{persist, temp_beside, write_atomic, Table};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// Size of a figure in pixels (PNG) or user units (SVG).
pub const FIGURE_SIZE: (u32, u32) = (1400, 1000);

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (t, value) points.
    pub points: Vec<(f64, f64)>,
}

/// One set of axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the axes.
    pub caption: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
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
            _ => Err(SamError::Write {
                path: path.to_path_buf(),
                io: std::io::Error::other("a plot file must end in .png or .svg"),
            }),
        }
    }
}

fn column(rows: &[Row], f: impl Fn(&Row) -> f64) -> Vec<(f64, f64)> {
    rows.iter().map(|r| (r.t_s, f(r))).collect()
}

fn series(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
    Series {
        label: label.into(),
        points,
    }
}

/// Relative drift of |H| and the ε-norm error of a run.
fn drift_series(rows: &[Row], prefix: &str) -> Vec<Series> {
    let h0 = rows.first().map_or(1.0, |r| r.h_mag);
    vec![
        series(
            format!("{prefix}|H|/|H(0)| - 1"),
            column(rows, |r| r.h_mag / h0 - 1.0),
        ),
        series(
            format!("{prefix}eps norm - 1"),
            column(rows, |r| r.eps_sq() - 1.0),
        ),
    ]
}

/// At most this many coordinates are drawn in a q_r panel (the largest), to keep it legible.
pub const MAX_COORDINATES_DRAWN: usize = 4;

fn q_panel(groups: &[(&str, &[Row])], names: &[String]) -> Panel {
    let peak = |k: usize| {
        groups
            .iter()
            .flat_map(|(_, rows)| rows.iter().map(move |r| r.q[k].abs()))
            .fold(0.0, f64::max)
    };
    let mut shown: Vec<usize> = (0..names.len()).collect();
    shown.sort_by(|&a, &b| peak(b).total_cmp(&peak(a)));
    shown.truncate(MAX_COORDINATES_DRAWN);
    shown.sort_unstable();
    let mut s = Vec::new();
    for (prefix, rows) in groups {
        for &k in &shown {
            s.push(series(
                format!("{prefix}{}", names[k]),
                column(rows, |r| r.q[k]),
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
    Panel {
        caption,
        y_label: "q_r (m or rad)".into(),
        series: s,
    }
}

fn omega_panel(rows: &[Row]) -> Panel {
    Panel {
        caption: "Angular velocity of B in N (b-components)".into(),
        y_label: "omega_i (rad/s)".into(),
        series: (0..3)
            .map(|i| series(format!("omega{}", i + 1), column(rows, |r| r.omega[i])))
            .collect(),
    }
}

fn heading(title: &str, date: Option<&str>) -> String {
    match date {
        Some(d) => format!("{title} ({d})"),
        None => title.to_string(),
    }
}

/// The figure of one run: α (with the locked system's α, the paper's "rigid body motion"
/// line, when given), q_r, ω and the drift of the invariants.
pub fn run_figure(
    title: &str,
    date: Option<&str>,
    rows: &[Row],
    names: &[String],
    model: &str,
    rigid: Option<&[Row]>,
) -> Figure {
    let mut alpha = vec![series(
        format!("with internal motion ({model} model)"),
        column(rows, |r| r.alpha_deg),
    )];
    if let Some(rigid) = rigid {
        alpha.push(series(
            "rigid body (coordinates locked)",
            column(rigid, |r| r.alpha_deg),
        ));
    }
    let mut panels = vec![Panel {
        caption: "Angle alpha between b1 and the angular momentum".into(),
        y_label: "alpha (deg)".into(),
        series: alpha,
    }];
    if !names.is_empty() {
        panels.push(q_panel(&[("", rows)], names));
    }
    panels.push(omega_panel(rows));
    panels.push(Panel {
        caption: "Drift of the invariants".into(),
        y_label: "relative drift".into(),
        series: drift_series(rows, ""),
    });
    Figure {
        title: heading(title, date),
        panels,
    }
}

/// The figure of `sam compare`: α of both models overlaid, their difference, q_r of both,
/// and the drift of the invariants of both.
pub fn compare_figure(title: &str, date: Option<&str>, c: &Comparison, names: &[String]) -> Figure {
    let (lin, ex) = (&c.linear.rows, &c.exact.rows);
    let dalpha: Vec<(f64, f64)> = lin
        .iter()
        .zip(ex)
        .map(|(a, b)| (a.t_s, a.alpha_deg - b.alpha_deg))
        .collect();
    let mut drift = drift_series(lin, "linear: ");
    drift.extend(drift_series(ex, "exact: "));
    let mut panels = vec![
        Panel {
            caption: "Angle alpha between b1 and the angular momentum".into(),
            y_label: "alpha (deg)".into(),
            series: vec![
                series("linear model (SAM)", column(lin, |r| r.alpha_deg)),
                series("exact equations", column(ex, |r| r.alpha_deg)),
            ],
        },
        Panel {
            caption: format!("Linear minus exact (threshold {} deg)", c.threshold_deg),
            y_label: "delta alpha (deg)".into(),
            series: vec![series("alpha_linear - alpha_exact", dalpha)],
        },
    ];
    if !names.is_empty() {
        panels.push(q_panel(&[("linear ", lin), ("exact ", ex)], names));
    }
    panels.push(Panel {
        caption: "Drift of the invariants".into(),
        y_label: "relative drift".into(),
        series: drift,
    });
    Figure {
        title: heading(title, date),
        panels,
    }
}

/// The figure of `sam plot`: tables read back from CSV, overlaid, labelled by `labels`.
pub fn tables_figure(title: &str, tables: &[(String, Table)]) -> Figure {
    let prefix = |label: &str| {
        if tables.len() > 1 {
            format!("{label}: ")
        } else {
            String::new()
        }
    };
    let mut alpha = Vec::new();
    let mut q = Vec::new();
    let mut q_caption = String::new();
    let mut omega = Vec::new();
    let mut drift = Vec::new();
    for (label, t) in tables {
        let p = prefix(label);
        alpha.push(series(
            format!("{p}alpha"),
            t.rows.iter().map(|r| (r.t_s, r.alpha_deg)).collect(),
        ));
        if !t.coordinates.is_empty() {
            let panel = q_panel(&[(p.as_str(), &t.rows)], &t.coordinates);
            q_caption = panel.caption;
            q.extend(panel.series);
        }
        for i in 0..3 {
            omega.push(series(
                format!("{p}omega{}", i + 1),
                column(&t.rows, |r| r.omega[i]),
            ));
        }
        drift.extend(drift_series(&t.rows, &p));
    }
    let mut panels = vec![Panel {
        caption: "Angle alpha between b1 and the angular momentum".into(),
        y_label: "alpha (deg)".into(),
        series: alpha,
    }];
    if !q.is_empty() {
        panels.push(Panel {
            caption: q_caption,
            y_label: "q_r (m or rad)".into(),
            series: q,
        });
    }
    panels.push(Panel {
        caption: "Angular velocity of B in N (b-components)".into(),
        y_label: "omega_i (rad/s)".into(),
        series: omega,
    });
    panels.push(Panel {
        caption: "Drift of the invariants".into(),
        y_label: "relative drift".into(),
        series: drift,
    });
    Figure {
        title: title.to_string(),
        panels,
    }
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05)
        .max(1e-12 * lo.abs().max(hi.abs()))
        .max(1e-15);
    (lo - pad, hi + pad)
}

/// Tick labels with as many decimals as the axis range needs (scientific when tiny or
/// huge), and no "-0".
fn tick_format(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let span = (hi - lo).abs();
    let scientific = span < 1e-2 || lo.abs().max(hi.abs()) >= 1e5;
    let decimals = ((-span.log10()).ceil() as i64 + 1).clamp(0, 6) as usize;
    move |v: &f64| {
        let v = if v.abs() < 1e-9 * span { 0.0 } else { *v };
        let text = if scientific {
            format!("{v:.2e}")
        } else {
            format!("{v:.decimals$}")
        };
        match text.strip_prefix('-') {
            Some(rest) if text.parse::<f64>() == Ok(0.0) => rest.to_string(),
            _ => text,
        }
    }
}

fn draw_err<E: std::error::Error + Send + Sync>(path: &Path, e: E) -> SamError {
    SamError::Write {
        path: path.to_path_buf(),
        io: std::io::Error::other(format!("drawing the plot: {e}")),
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure, path: &Path) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |err| draw_err(path, err);
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(&fig.title, (FONT, 28)).map_err(e)?;
    let rows = fig.panels.len().div_ceil(2).max(1);
    let areas = body.split_evenly((rows, 2));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        let (x0, x1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        );
        let (y0, y1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.caption, (FONT, 18))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        let y_format = tick_format(y0, y1);
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(&panel.y_label)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .y_label_formatter(&y_format)
            .x_label_formatter(&|v| format!("{v}"))
            .draw()
            .map_err(e)?;
        for (k, s) in panel.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied().filter(|p| p.1.is_finite()),
                    color.stroke_width(2),
                ))
                .map_err(e)?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is a valid TrueType file (checked by the tests); should it ever
        // fail to load, plots lose their text but are still drawn.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// The figure as SVG text.
pub fn to_svg(fig: &Figure) -> Result<String> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        draw(root, fig, Path::new("figure.svg"))?;
    }
    Ok(svg)
}

/// Writes the figure to `path` (PNG or SVG, by extension), atomically.
pub fn write_figure(fig: &Figure, path: &Path) -> Result<()> {
    match Format::of(path)? {
        Format::Svg => write_atomic(path, to_svg(fig)?.as_bytes()),
        Format::Png => {
            register_font();
            let tmp = temp_beside(path, ".png")?;
            {
                let root = BitMapBackend::new(tmp.path(), FIGURE_SIZE).into_drawing_area();
                draw(root, fig, path)?;
            }
            persist(tmp, path)
        }
    }
}
