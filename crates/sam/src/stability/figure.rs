//! The picture of a design chart: max Re λ against one parameter (a line), or a heat map
//! of max Re λ over two with the stability boundary max Re λ = 0 drawn through it.

use super::chart::{Chart, Range};
use super::Verdict;
use crate::error::Result;
use crate::output::write_atomic;
use crate::plot::draw::{draw_err, register_font, FONT};
use crate::plot::Format;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Size of a chart in pixels (PNG) or user units (SVG).
pub const CHART_SIZE: (u32, u32) = (1100, 850);

/// Writes the chart's picture to `path` (.png or .svg), atomically.
pub fn write_chart_figure(chart: &Chart, path: &Path) -> Result<()> {
    match Format::of(path)? {
        Format::Svg => {
            register_font();
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, CHART_SIZE).into_drawing_area();
                draw(root, chart, path)?;
            }
            write_atomic(path, svg.as_bytes())
        }
        Format::Png => {
            register_font();
            let png = crate::output::png_bytes(CHART_SIZE, |rgb| {
                let root = BitMapBackend::with_buffer(rgb, CHART_SIZE).into_drawing_area();
                draw(root, chart, path)
            })
            .map_err(|e| e.at(path))?;
            write_atomic(path, &png)
        }
    }
}

/// The plotted coordinate of a value: log10 for a log range.
fn coord(r: &Range, v: f64) -> f64 {
    if r.log {
        v.log10()
    } else {
        v
    }
}

fn label(r: &Range) -> String {
    if r.name == super::chart::SPIN {
        "spin rate Ω (rad/s)".to_string()
    } else {
        r.name.clone()
    }
}

fn tick(r: &Range) -> impl Fn(&f64) -> String + '_ {
    move |u: &f64| {
        let v = if r.log { 10f64.powf(*u) } else { *u };
        // 4 significant digits (`{v:.3}` wrote 1e300 with 300 digits, 1e-300 as 0.000).
        crate::units::num(v, 4)
    }
}

fn verdict_color(v: Option<Verdict>) -> RGBColor {
    match v {
        Some(Verdict::Unstable) => RGBColor(200, 30, 30),
        Some(Verdict::AsymptoticallyStable) => RGBColor(30, 80, 200),
        Some(Verdict::Critical) => RGBColor(230, 140, 0),
        Some(Verdict::Marginal) => RGBColor(110, 110, 110),
        None => RGBColor(0, 0, 0),
    }
}

/// Red for max Re > 0, blue for < 0, white at 0; `t` is max Re / max |max Re|.
fn heat(t: f64) -> RGBColor {
    if !t.is_finite() {
        return RGBColor(200, 200, 200);
    }
    let s = t.abs().clamp(0.0, 1.0).sqrt();
    let fade = (255.0 * (1.0 - s)) as u8;
    if t > 0.0 {
        RGBColor(255, fade, fade)
    } else {
        RGBColor(fade, fade, 255)
    }
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        (-1.0, 1.0)
    } else if hi - lo <= 1e-12 * lo.abs().max(1e-300) {
        let d = lo.abs().max(1e-12) * 0.1;
        (lo - d, hi + d)
    } else {
        let d = 0.05 * (hi - lo);
        (lo - d, hi + d)
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &Chart, path: &Path) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |err| draw_err(path, err);
    root.fill(&WHITE).map_err(e)?;
    let title = format!("{}: spin about b{}", chart.title, chart.axis + 1);
    let body = root.titled(&title, (FONT, 24)).map_err(e)?;
    match chart.ranges.as_slice() {
        [r] => line(&body, chart, r, path),
        [a, b] => heat_map(&body, chart, a, b, path),
        _ => Ok(()),
    }?;
    root.present().map_err(e)?;
    Ok(())
}

fn line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    r: &Range,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |err| draw_err(path, err);
    let pts: Vec<(f64, f64, Option<Verdict>)> = chart
        .points
        .iter()
        .map(|p| (coord(r, p.values[0]), p.max_re_per_s, p.verdict))
        .collect();
    let (x0, x1) = span(pts.iter().map(|p| p.0));
    let (y0, y1) = span(pts.iter().map(|p| p.1).chain([0.0]));
    let mut c = ChartBuilder::on(area)
        .caption(
            "max Re λ; red unstable, blue asymptotically stable, orange critical, grey marginal",
            (FONT, 16),
        )
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(100)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let fx = tick(r);
    c.configure_mesh()
        .x_desc(label(r))
        .y_desc("max Re λ (1/s)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .x_label_formatter(&fx)
        .y_label_formatter(&|v| format!("{v:.2e}"))
        .draw()
        .map_err(e)?;
    c.draw_series(LineSeries::new(
        [(x0, 0.0), (x1, 0.0)],
        BLACK.stroke_width(1),
    ))
    .map_err(e)?;
    c.draw_series(LineSeries::new(
        pts.iter().filter(|p| p.1.is_finite()).map(|p| (p.0, p.1)),
        RGBColor(60, 60, 60).stroke_width(2),
    ))
    .map_err(e)?;
    c.draw_series(
        pts.iter()
            .filter(|p| p.1.is_finite())
            .map(|p| Circle::new((p.0, p.1), 4, verdict_color(p.2).filled())),
    )
    .map_err(e)?;
    Ok(())
}

/// Cell edges around grid coordinates: midway between neighbours, half a step beyond ends.
fn edges(u: &[f64]) -> Vec<f64> {
    let n = u.len();
    if n == 1 {
        let d = u[0].abs().max(1.0) * 0.05;
        return vec![u[0] - d, u[0] + d];
    }
    let mut out = Vec::with_capacity(n + 1);
    out.push(u[0] - 0.5 * (u[1] - u[0]));
    for i in 0..n - 1 {
        out.push(0.5 * (u[i] + u[i + 1]));
    }
    out.push(u[n - 1] + 0.5 * (u[n - 1] - u[n - 2]));
    out
}

fn heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    a: &Range,
    b: &Range,
    path: &Path,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |err| draw_err(path, err);
    let ua: Vec<f64> = a.values().iter().map(|&v| coord(a, v)).collect();
    let ub: Vec<f64> = b.values().iter().map(|&v| coord(b, v)).collect();
    let (ea, eb) = (edges(&ua), edges(&ub));
    let nb = ub.len();
    let f = |i: usize, j: usize| chart.points[i * nb + j].max_re_per_s;
    let scale = chart
        .points
        .iter()
        .map(|p| p.max_re_per_s.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        .max(1e-300);
    let mut c = ChartBuilder::on(area)
        .caption(
            format!(
                "max Re λ (red > 0 unstable, blue < 0, white 0; largest |max Re| {scale:.3e} 1/s); \
                 black: stability boundary max Re λ = 0"
            ),
            (FONT, 15),
        )
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(ea[0]..ea[ea.len() - 1], eb[0]..eb[eb.len() - 1])
        .map_err(e)?;
    let (fx, fy) = (tick(a), tick(b));
    c.configure_mesh()
        .disable_mesh()
        .x_desc(label(a))
        .y_desc(label(b))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(e)?;
    let cells = (0..ua.len()).flat_map(|i| (0..nb).map(move |j| (i, j)));
    c.draw_series(cells.map(|(i, j)| {
        Rectangle::new(
            [(ea[i], eb[j]), (ea[i + 1], eb[j + 1])],
            heat(f(i, j) / scale).filled(),
        )
    }))
    .map_err(e)?;
    for seg in boundary(&ua, &ub, &f) {
        c.draw_series(LineSeries::new(seg, BLACK.stroke_width(3)))
            .map_err(e)?;
    }
    Ok(())
}

/// Segments of the zero contour of f over the grid (marching squares; f > 0 is one side).
fn boundary(u: &[f64], v: &[f64], f: &dyn Fn(usize, usize) -> f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    if u.len() < 2 || v.len() < 2 {
        return out;
    }
    let cross = |p: (f64, f64), q: (f64, f64), fp: f64, fq: f64| {
        let t = if fp == fq {
            0.5
        } else {
            (fp / (fp - fq)).clamp(0.0, 1.0)
        };
        (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1))
    };
    for i in 0..u.len() - 1 {
        for j in 0..v.len() - 1 {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let vals: Vec<f64> = corners.iter().map(|&(a, b)| f(a, b)).collect();
            if vals.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let pos: Vec<(f64, f64)> = corners.iter().map(|&(a, b)| (u[a], v[b])).collect();
            let mut points = Vec::new();
            for k in 0..4 {
                let l = (k + 1) % 4;
                if (vals[k] > 0.0) != (vals[l] > 0.0) {
                    points.push(cross(pos[k], pos[l], vals[k], vals[l]));
                }
            }
            for pair in points.chunks(2) {
                if let [p, q] = pair {
                    out.push([*p, *q]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{tick, Range};

    #[test]
    fn regress_ticks_of_huge_and_tiny_ranges_are_short() {
        // Reviewer's S10: `{v:.3}` wrote a tick at 1e300 with 300 digits, and 1e-300 as 0.000.
        let range = |log| Range {
            name: "k".into(),
            lo: 1e-300,
            hi: 1e300,
            points: 3,
            log,
        };
        let linear = range(false);
        assert_eq!(tick(&linear)(&1e300), "1e300");
        assert_eq!(tick(&linear)(&1e-300), "1e-300");
        assert_eq!(tick(&linear)(&12.5), "12.5");
        assert_eq!(tick(&range(true))(&-300.0), "1e-300");
    }
}
