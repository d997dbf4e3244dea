//! Drawing a [`Figure`] with plotters: a grid of panels, each with its legend in a column
//! to the right of the axes (never on the data), linear or log-scale y axes, solid and
//! dashed lines in paired colours, text in the bundled DejaVu Sans.

use super::{Figure, Panel, Series};
use crate::error::{Result, SamError};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

pub(crate) const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Width of the legend column to the right of each panel's axes, px.
const LEGEND_WIDTH_PX: u32 = 250;

/// Tableau-like colours; [`Series::colour`] indexes them (modulo their number).
pub(super) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn colour(s: &Series) -> RGBColor {
    PALETTE[s.colour % PALETTE.len()]
}

/// Largest |value| an axis spans: a quarter of the largest double, so that the axis'
/// width, its padding and the tick arithmetic stay finite (values near ±1.8e308 would
/// overflow them and leave the tick search without end). Values beyond sit on the edge.
pub(crate) const AXIS_LIMIT: f64 = f64::MAX / 4.0;

/// The finite points of `s`, on a log axis raised to its floor `log_floor` (so that a
/// drift of exactly 0, as at t = 0, or below the axis sits on the axis, inside the panel),
/// within ±[`AXIS_LIMIT`].
fn drawable(s: &Series, log_floor: Option<f64>) -> impl Iterator<Item = (f64, f64)> + Clone + '_ {
    s.points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(move |(t, v)| {
            let v = log_floor.map_or(v, |f| v.max(f));
            (
                t.clamp(-AXIS_LIMIT, AXIS_LIMIT),
                v.clamp(-AXIS_LIMIT, AXIS_LIMIT),
            )
        })
}

/// The finite values' range within ±[`AXIS_LIMIT`], padded by 5 % ((-1, 1) if there are
/// none).
pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let (lo, hi) = (
        lo.clamp(-AXIS_LIMIT, AXIS_LIMIT),
        hi.clamp(-AXIS_LIMIT, AXIS_LIMIT),
    );
    let pad = ((hi - lo) * 0.05)
        .max(1e-12 * lo.abs().max(hi.abs()))
        .max(1e-15);
    (lo - pad, hi + pad)
}

/// Decades a log axis spans at most below its largest value: rounding noise far below the
/// figures that matter is not worth the room.
const LOG_DECADES: f64 = 12.0;

/// A log axis range covering positive `values`: whole decades, at least two, at most
/// [`LOG_DECADES`] below the largest value.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (1e-16, 1.0);
    }
    let hi = 10f64.powf(hi.log10().ceil()).min(1e307);
    let lo = 10f64
        .powf(lo.log10().floor())
        .max(hi / 10f64.powf(LOG_DECADES))
        .min(hi / 100.0);
    (lo, hi)
}

/// Tick labels with as many decimals as the axis range needs (scientific when tiny or
/// huge), and no "-0".
pub(crate) fn tick_format(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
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

/// A decade tick on a log axis: `1e-9`.
fn decade(v: &f64) -> String {
    let e = v.log10().round();
    if (v.log10() - e).abs() < 1e-6 {
        format!("1e{e}")
    } else {
        format!("{v:.0e}")
    }
}

pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(path: &Path, e: E) -> SamError {
    SamError::Write {
        path: path.to_path_buf(),
        io: std::io::Error::other(format!("drawing the plot: {e}")),
    }
}

/// Draws `fig` onto `root`; `path` names the output in errors.
pub(super) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |err| draw_err(path, err);
    root.fill(&WHITE).map_err(e)?;
    let title_style = (FONT, 28).into_font().into_text_style(&root);
    let title = fit(
        &root,
        &fig.title,
        &title_style,
        root.dim_in_pixel().0 - 40,
        Cut::End,
    );
    let body = root.titled(&title, title_style).map_err(e)?;
    let rows = fig.panels.len().div_ceil(2).max(1);
    let areas = body.split_evenly((rows, 2));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        let width = area.dim_in_pixel().0;
        let (plot_area, legend_area) =
            area.split_horizontally(width.saturating_sub(LEGEND_WIDTH_PX) as i32);
        if panel.log_y {
            draw_log_panel(&plot_area, panel).map_err(e)?;
        } else {
            draw_linear_panel(&plot_area, panel).map_err(e)?;
        }
        draw_legend(&legend_area, panel).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn x_range(panel: &Panel) -> (f64, f64) {
    range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
    )
}

fn y_values(panel: &Panel) -> impl Iterator<Item = f64> + '_ {
    panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
}

fn draw_linear_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> DrawResult<DB> {
    let (y0, y1) = range(y_values(panel));
    draw_axes_and_curves(area, panel, y0..y1, &tick_format(y0, y1), None, 2)
}

fn draw_log_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> DrawResult<DB> {
    let (y0, y1) = log_range(y_values(panel));
    // Thin lines: a drift through zero dips by decades on a log axis, often.
    draw_axes_and_curves(area, panel, (y0..y1).log_scale(), &decade, Some(y0), 1)
}

/// The panel's axes over `y` (linear or log), ticks by `y_format`, and its curves, raised
/// to `floor` if given (see [`drawable`]).
fn draw_axes_and_curves<DB, Y>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    y: Y,
    y_format: &dyn Fn(&f64) -> String,
    floor: Option<f64>,
    stroke_px: u32,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let (x0, x1) = x_range(panel);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, (FONT, 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(&panel.y_label)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .y_label_formatter(y_format)
        .x_label_formatter(&|v| format!("{v}"))
        .draw()?;
    for s in &panel.series {
        let style = colour(s).stroke_width(stroke_px);
        if s.dashed {
            chart.draw_series(DashedLineSeries::new(drawable(s, floor), 8, 5, style))?;
        } else {
            chart.draw_series(LineSeries::new(drawable(s, floor), style))?;
        }
    }
    Ok(())
}

/// Most characters of a text [`fit`] measures: more never fit a figure's width.
const MEASURED_CHARS: usize = 400;

/// Where [`fit`] cuts a text that does not fit.
#[derive(Clone, Copy)]
enum Cut {
    /// Its end: a title.
    End,
    /// Its middle, keeping a third of what fits from its start and the rest from its end:
    /// a legend entry, whose ends tell entries apart ("a_rather_long_ta…number_12:
    /// alpha").
    Middle,
}

/// `text` as drawn in `style` on `area` within `max_px`: whole if it fits, else cut (at
/// `cut`) to the most characters that fit with an ellipsis in their place (`sam plot` of
/// many tables titled "a vs b vs c …" ran off both sides of the figure, and a long table
/// name's legend entry into the next panel). Widths are the font's, as the backend
/// measures them (about 0.6 of the font size per character if it cannot).
fn fit<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle<'_>,
    max_px: u32,
    cut: Cut,
) -> String {
    let width = |t: &str| {
        area.estimate_text_size(t, style).map_or_else(
            |_| (t.chars().count() as f64 * style.font.get_size() * 0.6) as u32,
            |(w, _)| w,
        )
    };
    let chars: Vec<char> = text.chars().collect();
    if chars.len() <= MEASURED_CHARS && width(text) <= max_px {
        return text.to_string();
    }
    let kept = |n: usize| {
        let head = match cut {
            Cut::End => n,
            Cut::Middle => n / 3,
        };
        let start: String = chars[..head].iter().collect();
        let end: String = chars[chars.len() - (n - head)..].iter().collect();
        format!("{}…{}", start.trim_end(), end.trim_start())
    };
    // The most characters that fit: `fits` do, `over` do not.
    let (mut fits, mut over) = (0, chars.len().min(MEASURED_CHARS));
    while fits + 1 < over {
        let mid = (fits + over) / 2;
        if width(&kept(mid)) <= max_px {
            fits = mid;
        } else {
            over = mid;
        }
    }
    kept(fits)
}

/// The legend: one entry per labelled series, a line sample (dashed if the series is) and
/// its label (cut to the column's width in its middle, [`fit`]), top to bottom, in the column beside the
/// axes; as many as the column's height holds, the last line then saying how many more
/// there are ("… and 37 more": `sam plot` of many tables ran off the bottom of the panel).
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> DrawResult<DB> {
    let top = 44; // below the caption, level with the top of the axes
    let step = 19;
    let (width, height) = area.dim_in_pixel();
    let text = (FONT, 13).into_font().color(&BLACK);
    let label_px = width.saturating_sub(32);
    let labelled: Vec<&Series> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .collect();
    // Lines whose text (13 px, drawn from y − 7) ends within the column.
    let room = usize::try_from((i64::from(height) - top - 6) / step + 1).unwrap_or(0);
    let room = room.max(1);
    let shown = if labelled.len() > room {
        room - 1
    } else {
        labelled.len()
    };
    let mut y = top as i32;
    for s in &labelled[..shown] {
        let style = colour(s).stroke_width(2);
        if s.dashed {
            for x in [2, 14] {
                area.draw(&PathElement::new(vec![(x, y), (x + 8, y)], style))?;
            }
        } else {
            area.draw(&PathElement::new(vec![(2, y), (24, y)], style))?;
        }
        area.draw(&Text::new(
            fit(area, &s.label, &text, label_px, Cut::Middle),
            (30, y - 7),
            text.clone(),
        ))?;
        y += step as i32;
    }
    if shown < labelled.len() {
        let more = format!("… and {} more", labelled.len() - shown);
        area.draw(&Text::new(more, (2, y - 7), text))?;
    }
    Ok(())
}

pub(crate) fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is a valid TrueType file (checked by the tests); should it ever
        // fail to load, plots lose their text but are still drawn.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// The figure as SVG text.
pub(super) fn svg(fig: &Figure, size: (u32, u32)) -> Result<String> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(root, fig, Path::new("figure.svg"))?;
    }
    Ok(svg)
}

/// The figure as PNG bytes; `path` names the output in errors.
pub(super) fn png(fig: &Figure, size: (u32, u32), path: &Path) -> Result<Vec<u8>> {
    register_font();
    crate::output::png_bytes(size, |rgb| {
        let root = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
        draw(root, fig, path)
    })
    .map_err(|e| e.at(path))
}
