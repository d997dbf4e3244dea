//! Plots of a sweep table, PNG or SVG by extension:
//!
//! - a 1-D grid (one grid variable, no draws): every metric against the variable;
//! - a 2-D grid (two grid variables, no draws): a heat map of one metric;
//! - anything else (Monte Carlo, or more grid variables): a histogram of every metric, with
//!   its P50 and P99 marked.
//!
//! A grid variable with a single value is not an axis: it is named in the title, and the
//! plot is that of the other variables (a 3 × 1 grid is a line plot over the three values,
//! a 1 × 1 grid one point per metric). Failed cases (empty cells) are left out; a table with
//! no finished case, or no finite value to draw, is refused ([`SweepError::NoPlot`]) rather
//! than drawn as empty axes. Axis ticks are chosen here (at most [`MAX_TICKS`], labelled
//! with as many digits as keep them apart), so no label repeats. Text uses the font bundled
//! with [`crate::plot`].

use super::table::{metric_columns, percentile, SweepTable};
use super::{SweepError, SweepPlan, VarKind};
use crate::plot::draw::{register_font, FONT};
use crate::plot::FIGURE_SIZE;
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// What a plot of the plan shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// Metrics against the only grid variable (whose values are log-spaced if `log`).
    Line {
        /// The variable.
        var: String,
        /// Whether its axis is drawn as log10.
        log: bool,
    },
    /// A heat map of `metric` over the two grid variables.
    Heat {
        /// x-axis variable and its values.
        x: (String, Vec<f64>),
        /// y-axis variable and its values.
        y: (String, Vec<f64>),
    },
    /// Histograms of the metrics.
    Histograms,
}

/// The grid variables of `plan` and their values.
fn grids(plan: &SweepPlan) -> Vec<(String, Vec<f64>)> {
    plan.vars
        .iter()
        .filter_map(|v| match &v.kind {
            VarKind::Grid(values) => Some((v.name.clone(), values.clone())),
            VarKind::Draw(_) => None,
        })
        .collect()
}

/// The plot `plan`'s shape calls for. Grid variables with a single value are not axes;
/// a grid of single values only is a line plot of one point.
pub fn kind(plan: &SweepPlan) -> Kind {
    let grids = grids(plan);
    let varying: Vec<&(String, Vec<f64>)> = grids.iter().filter(|g| g.1.len() > 1).collect();
    match (plan.has_draws(), varying.as_slice(), grids.first()) {
        (false, [(name, values)], _) => Kind::Line {
            var: name.clone(),
            log: is_geometric(values),
        },
        (false, [x, y], _) => Kind::Heat {
            x: (*x).clone(),
            y: (*y).clone(),
        },
        (false, [], Some((name, _))) => Kind::Line {
            var: name.clone(),
            log: false,
        },
        _ => Kind::Histograms,
    }
}

/// `1 case`, `N cases`.
fn cases(n: usize) -> String {
    format!("{n} case{}", if n == 1 { "" } else { "s" })
}

/// The figure's title: the file, the cases, and the grid variables held at one value
/// (those that are not an axis).
fn title(plan: &SweepPlan, table: &SweepTable) -> String {
    let shown = match kind(plan) {
        Kind::Line { var, .. } => vec![var],
        Kind::Heat { x, y } => vec![x.0, y.0],
        Kind::Histograms => Vec::new(),
    };
    let fixed: Vec<String> = grids(plan)
        .into_iter()
        .filter(|(name, values)| values.len() == 1 && !shown.contains(name))
        .map(|(name, values)| format!("{name} = {}", grid_labels(&values)[0]))
        .collect();
    let mut t = format!("{}: {}", plan.file, cases(table.rows.len()));
    if !fixed.is_empty() {
        t.push_str(&format!(" ({})", fixed.join(", ")));
    }
    t
}

/// Why nothing can be drawn from `table`, if so: no case finished, or none of the
/// `metrics` drawn has a finite value.
fn nothing_to_draw(table: &SweepTable, metrics: &[String]) -> Option<String> {
    let status = table.header.iter().position(|h| h == "status");
    let ok = table
        .rows
        .iter()
        .filter(|r| status.and_then(|k| r.get(k)).is_some_and(|s| s == "ok"))
        .count();
    if ok == 0 {
        let n = table.rows.len();
        return Some(match n {
            0 => "the table has no case".to_string(),
            1 => "its only case failed (the reason is in the `error` column)".to_string(),
            _ => format!(
                "no case finished: all {n} failed (their reasons are in the `error` column)"
            ),
        });
    }
    let finite = metrics.iter().any(|m| {
        table
            .column(m)
            .is_some_and(|c| c.iter().any(|v| v.is_finite()))
    });
    (!finite).then(|| {
        format!(
            "no finished case gives a finite value of {}",
            metrics
                .iter()
                .map(|m| format!("`{m}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

/// A linear axis `lo..hi` whose ticks are given ([`ticks`], or the one value it shows).
#[derive(Clone)]
struct Axis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

fn axis(lo: f64, hi: f64, ticks: Vec<f64>) -> Axis {
    Axis {
        inner: (lo..hi).into(),
        ticks,
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

impl ValueFormatter<f64> for Axis {
    fn format(value: &f64) -> String {
        format!("{value:e}")
    }
}

/// Most ticks on an axis.
pub const MAX_TICKS: usize = 8;

/// An axis range around the finite `values`, padded by 5 % of their span; a single value
/// (or values equal to nine digits) by 5 % of its size (1 about zero). `None` without a
/// finite value.
fn axis_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    const LIMIT: f64 = 1e300;
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .map(|v| v.clamp(-LIMIT, LIMIT))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return None;
    }
    let size = lo.abs().max(hi.abs());
    let span = hi - lo;
    let pad = if span > 1e-9 * size {
        0.05 * span
    } else if size > 0.0 {
        0.05 * size
    } else {
        1.0
    };
    Some((lo - pad, hi + pad))
}

/// Ticks of `lo..hi`: the multiples in it of the smallest step 1, 2 or 5 × 10^k that
/// gives at most [`MAX_TICKS`].
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return vec![lo];
    }
    let decade = 10f64.powf((span / MAX_TICKS as f64).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0, 20.0]
        .iter()
        .map(|m| m * decade)
        .find(|s| (span / s).floor() + 1.0 <= MAX_TICKS as f64)
        .unwrap_or(50.0 * decade);
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Labels of `values`, one each, with the fewest digits (fixed, or powers of ten for very
/// large or small values) that keep distinct values apart.
fn labels(values: &[f64]) -> Vec<String> {
    let size = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scientific = size >= 1e5 || (size > 0.0 && size < 1e-3);
    let distinct =
        |l: &[String]| (0..l.len()).all(|i| (0..i).all(|j| l[i] != l[j] || values[i] == values[j]));
    for digits in 0..=16 {
        let l: Vec<String> = values
            .iter()
            .map(|&v| {
                let v = if v.abs() < 1e-12 * size { 0.0 } else { v };
                if scientific {
                    format!("{v:.digits$e}")
                } else {
                    format!("{v:.digits$}")
                }
            })
            .collect();
        if distinct(&l) {
            return l;
        }
    }
    values.iter().map(|v| format!("{v:e}")).collect()
}

/// `v` to four significant digits: `17.88`, `0.001467`, `1.599e-9`.
fn value_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor();
    if (-3.0..5.0).contains(&e) {
        let decimals = (3.0 - e) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        format!("{v:.3e}")
    }
}

/// Labels of grid values (distinct, as the values are): four significant digits, or in
/// full where those would make two alike.
fn grid_labels(values: &[f64]) -> Vec<String> {
    let short: Vec<String> = values.iter().map(|&v| value_label(v)).collect();
    let alike = (0..short.len()).any(|i| (0..i).any(|j| short[i] == short[j]));
    if alike {
        values.iter().map(|v| format!("{v}")).collect()
    } else {
        short
    }
}

/// A formatter showing `ticks` with [`labels`], a single tick to four digits (other
/// values, none drawn, in full).
fn tick_labeller(ticks: &[f64]) -> impl Fn(&f64) -> String {
    let names = match ticks {
        [one] => vec![value_label(*one)],
        _ => labels(ticks),
    };
    let ticks = ticks.to_vec();
    move |v: &f64| {
        ticks
            .iter()
            .position(|t| t == v)
            .map_or_else(|| format!("{v:e}"), |k| names[k].clone())
    }
}

/// Whether values are positive and log-spaced (so a log axis shows them evenly).
fn is_geometric(values: &[f64]) -> bool {
    values.len() >= 3
        && values.iter().all(|&v| v > 0.0)
        && values.windows(3).all(|w| {
            let (a, b) = ((w[1] / w[0]).ln(), (w[2] / w[1]).ln());
            (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) && a.abs() > 1e-12
        })
}

/// The numeric metrics of the plan (the verdict column is text).
pub fn numeric_metrics(plan: &SweepPlan) -> Vec<String> {
    metric_columns(plan)
        .into_iter()
        .filter(|m| m != "stability")
        .collect()
}

/// Draws the table of `plan` to `path`; `metric` is the heat map's.
pub fn write(
    plan: &SweepPlan,
    table: &SweepTable,
    metric: &str,
    path: &Path,
) -> Result<(), SweepError> {
    let fail = |reason: String| {
        SweepError::Sam(crate::SamError::Write {
            path: path.to_path_buf(),
            io: std::io::Error::other(format!("drawing the plot: {reason}")),
        })
    };
    let drawn = match kind(plan) {
        Kind::Heat { .. } => vec![metric.to_string()],
        _ => numeric_metrics(plan),
    };
    if let Some(reason) = nothing_to_draw(table, &drawn) {
        return Err(SweepError::NoPlot {
            file: path.display().to_string(),
            reason,
        });
    }
    let title = title(plan, table);
    register_font();
    match crate::plot::Format::of(path)? {
        crate::plot::Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
                draw(root, plan, table, metric, &title).map_err(fail)?;
            }
            crate::output::write_atomic(path, svg.as_bytes()).map_err(SweepError::Sam)
        }
        crate::plot::Format::Png => {
            let png = crate::output::png_bytes(FIGURE_SIZE, |rgb| {
                let root = BitMapBackend::with_buffer(rgb, FIGURE_SIZE).into_drawing_area();
                draw(root, plan, table, metric, &title).map_err(|reason| {
                    crate::plot::draw::draw_err(path, std::io::Error::other(reason))
                })
            })
            .map_err(|e| SweepError::Sam(e.at(path)))?;
            crate::output::write_atomic(path, &png).map_err(SweepError::Sam)
        }
    }
}

type Draw = Result<(), String>;

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    plan: &SweepPlan,
    table: &SweepTable,
    metric: &str,
    title: &str,
) -> Draw
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(title, (FONT, 26)).map_err(e)?;
    let metrics = numeric_metrics(plan);
    match kind(plan) {
        Kind::Line { var, log } => {
            let x = table.column(&var).unwrap_or_default();
            let areas = body.split_evenly((metrics.len().div_ceil(2).max(1), 2));
            for (m, area) in metrics.iter().zip(areas.iter()) {
                let y = table.column(m).unwrap_or_default();
                line_panel(area, &var, log, &x, m, &y)?;
            }
        }
        Kind::Heat { x, y } => heat_map(&body, table, &x, &y, metric)?,
        Kind::Histograms => {
            let areas = body.split_evenly((metrics.len().div_ceil(2).max(1), 2));
            for (m, area) in metrics.iter().zip(areas.iter()) {
                histogram(area, m, &table.column(m).unwrap_or_default())?;
            }
        }
    }
    root.present().map_err(e)?;
    Ok(())
}

fn line_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    var: &str,
    log: bool,
    x: &[f64],
    metric: &str,
    y: &[f64],
) -> Draw
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let mut points: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .map(|(&a, &b)| (if log { a.log10() } else { a }, b))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (Some((x0, x1)), Some((y0, y1))) = (
        axis_range(points.iter().map(|p| p.0)),
        axis_range(points.iter().map(|p| p.1)),
    ) else {
        return empty_panel(area, metric);
    };
    let (x_ticks, y_ticks) = (
        axis_ticks(&points, x0, x1, |p| p.0),
        axis_ticks(&points, y0, y1, |p| p.1),
    );
    let (x_format, y_format) = (tick_labeller(&x_ticks), tick_labeller(&y_ticks));
    let mut chart = ChartBuilder::on(area)
        .caption(metric, (FONT, 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(axis(x0, x1, x_ticks), axis(y0, y1, y_ticks))
        .map_err(e)?;
    let x_desc = if log {
        format!("log10({var})")
    } else {
        var.to_string()
    };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(metric)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .draw()
        .map_err(e)?;
    let color = RGBColor(31, 119, 180);
    chart
        .draw_series(LineSeries::new(
            points.iter().copied(),
            color.stroke_width(2),
        ))
        .map_err(e)?;
    chart
        .draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))
        .map_err(e)?;
    Ok(())
}

/// Viridis, by linear interpolation between five of its colours; `f` in 0..=1.
fn viridis(f: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = f.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let t = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * t).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The ticks of an axis `lo..hi` over `points`: the one value if they all share it
/// (to the digits of [`axis_range`]), else [`ticks`].
fn axis_ticks(
    points: &[(f64, f64)],
    lo: f64,
    hi: f64,
    of: impl Fn(&(f64, f64)) -> f64,
) -> Vec<f64> {
    match points.first() {
        Some(p) if axis_range(std::iter::once(of(p))) == Some((lo, hi)) => vec![of(p)],
        _ => ticks(lo, hi),
    }
}

/// A panel of `metric` with no finite value: its caption and a note, no invented axes.
fn empty_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, metric: &str) -> Draw
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        format!("{metric}: no finite value"),
        (w as i32 / 2, h as i32 / 2),
        (FONT, 16)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center)),
    ))
    .map_err(e)
}

fn heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    table: &SweepTable,
    (x_name, xs): &(String, Vec<f64>),
    (y_name, ys): &(String, Vec<f64>),
    metric: &str,
) -> Draw
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let (xcol, ycol) = (table.column(x_name), table.column(y_name));
    let zcol = table.column(metric);
    let (Some(xcol), Some(ycol), Some(zcol)) = (xcol, ycol, zcol) else {
        return Err(format!(
            "the table has no column `{metric}`, `{x_name}` or `{y_name}`"
        ));
    };
    let at = |values: &[f64], v: f64| values.iter().position(|&w| w == v);
    let cells: Vec<(usize, usize, f64)> = (0..zcol.len())
        .filter_map(|r| Some((at(xs, xcol[r])?, at(ys, ycol[r])?, zcol[r])))
        .collect();
    let (lo, hi) = cells
        .iter()
        .map(|c| c.2)
        .filter(|z| z.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
            (a.min(z), b.max(z))
        });
    // Where a value sits on the colour scale (the middle when all are equal).
    let shade = |z: f64| {
        if hi > lo {
            (z - lo) / (hi - lo)
        } else {
            0.5
        }
    };
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 160);
    let (nx, ny) = (xs.len(), ys.len());
    // Cell (i, j) is the square i..i + 1, j..j + 1; its value's tick sits at its centre.
    let centres = |n: usize| (0..n).map(|i| i as f64 + 0.5).collect::<Vec<f64>>();
    let mut chart = ChartBuilder::on(&map_area)
        .caption(format!("{metric} over {x_name} and {y_name}"), (FONT, 20))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(
            axis(0.0, nx as f64, centres(nx)),
            axis(0.0, ny as f64, centres(ny)),
        )
        .map_err(e)?;
    let (x_names, y_names) = (grid_labels(xs), grid_labels(ys));
    let label = |names: &[String], v: &f64| names.get(*v as usize).cloned().unwrap_or_default();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_name.as_str())
        .y_desc(y_name.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .x_label_formatter(&|v| label(&x_names, v))
        .y_label_formatter(&|v| label(&y_names, v))
        .draw()
        .map_err(e)?;
    chart
        .draw_series(cells.iter().map(|&(i, j, z)| {
            let color = if z.is_finite() {
                viridis(shade(z))
            } else {
                RGBColor(200, 200, 200)
            };
            let (i, j) = (i as f64, j as f64);
            Rectangle::new([(i, j), (i + 1.0, j + 1.0)], color.filled())
        }))
        .map_err(e)?;
    if cells.len() <= 100 {
        chart
            .draw_series(cells.iter().map(|&(i, j, z)| {
                let text = if z.is_finite() {
                    format!("{z:.3}")
                } else {
                    "failed".into()
                };
                let dark = z.is_finite() && shade(z) > 0.6;
                let color = if dark { BLACK } else { WHITE };
                Text::new(
                    text,
                    (i as f64 + 0.5, j as f64 + 0.5),
                    (FONT, 13)
                        .into_font()
                        .color(&color)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                )
            }))
            .map_err(e)?;
    }
    // The colour bar (one colour, padded, when all values are equal).
    let Some((b0, b1)) = axis_range([lo, hi].into_iter()) else {
        return Err("no finite value to draw".into());
    };
    let bar_ticks = if hi > lo { ticks(b0, b1) } else { vec![lo] };
    let format = tick_labeller(&bar_ticks);
    let mut bar = ChartBuilder::on(&bar_area)
        .margin_top(60)
        .margin_bottom(66)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, axis(b0, b1, bar_ticks))
        .map_err(e)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FONT, 13))
        .y_label_formatter(&format)
        .draw()
        .map_err(e)?;
    let steps = 100;
    bar.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        let (za, zb) = (b0 + a * (b1 - b0), b0 + b * (b1 - b0));
        let colour = if hi > lo {
            viridis(shade((za + zb) / 2.0))
        } else {
            viridis(0.5)
        };
        Rectangle::new([(0.0, za), (1.0, zb)], colour.filled())
    }))
    .map_err(e)?;
    Ok(())
}

fn histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    metric: &str,
    values: &[f64],
) -> Draw
where
    DB::ErrorType: 'static,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let Some((x0, x1)) = axis_range(v.iter().copied()) else {
        return empty_panel(area, metric);
    };
    let bins = ((v.len() as f64).sqrt().ceil() as usize).clamp(5, 40);
    let width = (x1 - x0) / bins as f64;
    let mut counts = vec![0usize; bins];
    for x in &v {
        let k = (((x - x0) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
    let (p50, p99) = (percentile(&v, 50.0), percentile(&v, 99.0));
    let caption = match (p50, p99) {
        (Some(a), Some(b)) => format!("{metric}: P50 {a:.4e}, P99 {b:.4e}"),
        _ => format!("{metric}: no values"),
    };
    let x_ticks = ticks(x0, x1);
    let x_format = tick_labeller(&x_ticks);
    let count_ticks: Vec<f64> = ticks(0.0, top)
        .into_iter()
        .filter(|c| c.fract() == 0.0)
        .collect();
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 16))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(axis(x0, x1, x_ticks), axis(0.0, top, count_ticks))
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(metric)
        .y_desc("cases")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .x_label_formatter(&x_format)
        .y_label_formatter(&|c| format!("{c:.0}"))
        .draw()
        .map_err(e)?;
    let blue = RGBColor(31, 119, 180);
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let a = x0 + k as f64 * width;
            Rectangle::new([(a, 0.0), (a + width, c as f64)], blue.mix(0.8).filled())
        }))
        .map_err(e)?;
    for (p, label, color) in [
        (p50, "P50", RGBColor(214, 39, 40)),
        (p99, "P99", RGBColor(44, 160, 44)),
    ] {
        if let Some(x) = p {
            chart
                .draw_series(LineSeries::new([(x, 0.0), (x, top)], color.stroke_width(2)))
                .map_err(e)?
                .label(label)
                .legend(move |(a, b)| {
                    PathElement::new(vec![(a, b), (a + 22, b)], color.stroke_width(2))
                });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No axis shows two equal labels, whatever its range: a span of 1e-8 about 15 once
    /// gave nine labels "1.52e1" (reviewer's R31).
    #[test]
    fn regress_tick_labels_never_repeat() {
        for (lo, hi) in [
            (0.0, 1.0),
            (15.2, 15.200_000_01),
            (-3e-12, 7e-12),
            (1e5, 1.000_01e5),
            (4.75, 5.25),
            (0.0, 1.1),
            (-1e300, 1e300),
        ] {
            let t = ticks(lo, hi);
            assert!(!t.is_empty() && t.len() <= MAX_TICKS, "{lo}..{hi}: {t:?}");
            assert!(t.iter().all(|v| (lo..=hi).contains(v)), "{lo}..{hi}: {t:?}");
            let l = labels(&t);
            for i in 0..l.len() {
                for j in 0..i {
                    assert_ne!(l[i], l[j], "{lo}..{hi}: {l:?}");
                }
            }
        }
    }

    /// A single value gets a real range around it (not 1e-12 of it) and its own label.
    #[test]
    fn regress_a_single_value_is_padded_and_labelled_once() {
        assert_eq!(axis_range([5.0].into_iter()), Some((4.75, 5.25)));
        assert_eq!(axis_range([0.0, 0.0].into_iter()), Some((-1.0, 1.0)));
        assert_eq!(axis_range([f64::NAN].into_iter()), None);
        let show = tick_labeller(&[17.879_118]);
        assert_eq!(show(&17.879_118), "17.88");
        assert_eq!(value_label(0.001_467_3), "0.001467");
        assert_eq!(value_label(1.598_98e-9), "1.599e-9");
        assert_eq!(grid_labels(&[5.0, 50.0, 500.0]), ["5", "50", "500"]);
        assert_eq!(grid_labels(&[1.0, 1.000_01]), ["1", "1.00001"]);
    }
}
