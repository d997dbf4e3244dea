//! Plots of a sweep table, PNG or SVG by extension:
//!
//! - a 1-D grid (one grid variable, no draws): every metric against the variable;
//! - a 2-D grid (two grid variables, no draws): a heat map of one metric;
//! - anything else (Monte Carlo, or more grid variables): a histogram of every metric, with
//!   its P50 and P99 marked.
//!
//! Failed cases (empty cells) are left out. Text uses the font bundled with [`crate::plot`].

use super::table::{metric_columns, percentile, SweepTable};
use super::{SweepError, SweepPlan, VarKind};
use crate::plot::draw::{range, register_font, tick_format, FONT};
use crate::plot::FIGURE_SIZE;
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

/// The plot `plan`'s shape calls for.
pub fn kind(plan: &SweepPlan) -> Kind {
    let grids: Vec<(String, Vec<f64>)> = plan
        .vars
        .iter()
        .filter_map(|v| match &v.kind {
            VarKind::Grid(values) => Some((v.name.clone(), values.clone())),
            VarKind::Draw(_) => None,
        })
        .collect();
    match (plan.has_draws(), grids.as_slice()) {
        (false, [(name, values)]) => Kind::Line {
            var: name.clone(),
            log: is_geometric(values),
        },
        (false, [x, y]) => Kind::Heat {
            x: x.clone(),
            y: y.clone(),
        },
        _ => Kind::Histograms,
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
    let title = format!("{}: {} cases", plan.file, table.rows.len());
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
    let (x0, x1) = range(points.iter().map(|p| p.0));
    let (y0, y1) = range(points.iter().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(metric, (FONT, 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let x_desc = if log {
        format!("log10({var})")
    } else {
        var.to_string()
    };
    let y_format = tick_format(y0, y1);
    let x_format = tick_format(x0, x1);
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

fn short(v: f64) -> String {
    format!("{v:.4}")
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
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
    let finite: Vec<f64> = cells
        .iter()
        .map(|c| c.2)
        .filter(|z| z.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo + 1e-300))
    } else {
        (0.0, 1.0)
    };
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 160);
    let (nx, ny) = (xs.len() as i32, ys.len() as i32);
    let mut chart = ChartBuilder::on(&map_area)
        .caption(format!("{metric} over {x_name} and {y_name}"), (FONT, 20))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d((0..nx - 1).into_segmented(), (0..ny - 1).into_segmented())
        .map_err(e)?;
    let label = |values: &[f64], v: &SegmentValue<i32>| match v {
        SegmentValue::CenterOf(i) => values
            .get(*i as usize)
            .map(|x| short(*x))
            .unwrap_or_default(),
        _ => String::new(),
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_name.as_str())
        .y_desc(y_name.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .x_labels(xs.len())
        .y_labels(ys.len())
        .x_label_formatter(&|v| label(xs, v))
        .y_label_formatter(&|v| label(ys, v))
        .draw()
        .map_err(e)?;
    let seg = |i: usize| SegmentValue::Exact(i as i32);
    chart
        .draw_series(cells.iter().map(|&(i, j, z)| {
            let color = if z.is_finite() {
                viridis((z - lo) / (hi - lo))
            } else {
                RGBColor(200, 200, 200)
            };
            Rectangle::new([(seg(i), seg(j)), (seg(i + 1), seg(j + 1))], color.filled())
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
                let dark = z.is_finite() && (z - lo) / (hi - lo) > 0.6;
                let color = if dark { BLACK } else { WHITE };
                Text::new(
                    text,
                    (
                        SegmentValue::CenterOf(i as i32),
                        SegmentValue::CenterOf(j as i32),
                    ),
                    (FONT, 13)
                        .into_font()
                        .color(&color)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                )
            }))
            .map_err(e)?;
    }
    // The colour bar.
    let mut bar = ChartBuilder::on(&bar_area)
        .margin_top(60)
        .margin_bottom(66)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(e)?;
    let format = tick_format(lo, hi);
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
        let (za, zb) = (lo + a * (hi - lo), lo + b * (hi - lo));
        Rectangle::new([(0.0, za), (1.0, zb)], viridis(a).filled())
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
    let (x0, x1) = range(v.iter().copied());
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
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 16))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, 0.0..top)
        .map_err(e)?;
    let x_format = tick_format(x0, x1);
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
