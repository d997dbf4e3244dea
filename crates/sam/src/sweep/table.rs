//! The sweep table: one CSV line per case, formatted the same way wherever it is run
//! (threads, shards, machines, Python workers), and read back for summaries and plots.
//!
//! Columns, in order: `case`, each variable's name, `status` (`ok` or `failed`),
//! `alpha_final_deg`, `alpha_max_deg`, `t_cross_s` (with `alpha_threshold_deg`),
//! `max_abs_NAME` per coordinate, `h_drift`, `eps_drift`, then with the exact model
//! (`exact` or `both`) `dissipated_j`, `energy_drift`, with `both` `max_dalpha_deg`, with
//! `stability = true` `stability`, `e_fold_s`, and last `error`. Numbers are written in
//! the shortest form that reads back to the same f64 (scientific
//! for tiny and huge magnitudes, e.g. `2.5e-7`); an empty cell is a figure that does not exist (no
//! crossing, a failed case).

use super::metrics::CaseRow;
use super::{ModelChoice, SweepPlan};

/// The metric columns of `plan`, in order (those after `status`, before `error`).
pub fn metric_columns(plan: &SweepPlan) -> Vec<String> {
    let mut h = vec!["alpha_final_deg".to_string(), "alpha_max_deg".to_string()];
    if plan.alpha_threshold_deg.is_some() {
        h.push("t_cross_s".into());
    }
    h.extend(plan.coordinates.iter().map(|c| format!("max_abs_{c}")));
    h.push("h_drift".into());
    h.push("eps_drift".into());
    if plan.model != ModelChoice::Linear {
        h.push("dissipated_j".into());
        h.push("energy_drift".into());
    }
    if plan.model == ModelChoice::Both {
        h.push("max_dalpha_deg".into());
    }
    if plan.stability {
        h.push("stability".into());
        h.push("e_fold_s".into());
    }
    h
}

/// The header of the table of `plan`.
pub fn header(plan: &SweepPlan) -> Vec<String> {
    let mut h = vec!["case".to_string()];
    h.extend(plan.vars.iter().map(|v| v.name.clone()));
    h.push("status".into());
    h.extend(metric_columns(plan));
    h.push("error".into());
    h
}

fn line_of(fields: &[String]) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail; an empty line would be refused when read back.
    let _ = w.write_record(fields);
    w.into_inner().unwrap_or_default()
}

/// The header as one CSV line, ending in `\n`.
pub fn header_line(plan: &SweepPlan) -> Vec<u8> {
    line_of(&header(plan))
}

/// Shortest round-trip form, scientific for tiny and huge magnitudes (`2.5e-7`).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

/// The fields of one row, as written.
pub fn fields(plan: &SweepPlan, row: &CaseRow) -> Vec<String> {
    let mut f = vec![row.index.to_string()];
    f.extend(row.values.iter().map(|&v| num(v)));
    let metric_count = metric_columns(plan).len();
    match &row.outcome {
        Ok(m) => {
            f.push("ok".into());
            f.push(num(m.alpha_final_deg));
            f.push(num(m.alpha_max_deg));
            if plan.alpha_threshold_deg.is_some() {
                f.push(opt(m.t_cross_s));
            }
            f.extend(m.q_max_abs.iter().map(|&q| num(q)));
            f.push(num(m.h_drift));
            f.push(num(m.eps_drift));
            if plan.model != ModelChoice::Linear {
                f.push(opt(m.dissipated_j));
                f.push(opt(m.energy_drift));
            }
            if plan.model == ModelChoice::Both {
                f.push(opt(m.max_dalpha_deg));
            }
            if plan.stability {
                let (verdict, e_fold) = m.stability.clone().unwrap_or_default();
                f.push(verdict);
                f.push(opt(e_fold));
            }
            f.push(String::new());
        }
        Err(e) => {
            f.push("failed".into());
            f.extend(std::iter::repeat_n(String::new(), metric_count));
            f.push(e.clone());
        }
    }
    f
}

/// One row as one CSV line, ending in `\n` (no line break inside: errors are one line).
pub fn row_line(plan: &SweepPlan, row: &CaseRow) -> Vec<u8> {
    line_of(&fields(plan, row))
}

/// The whole table: the header, then the lines sorted by case index. `lines` are
/// (index, line) pairs as [`row_line`] wrote them, in any order.
pub fn assemble(header_line: &[u8], mut lines: Vec<(usize, Vec<u8>)>) -> Vec<u8> {
    lines.sort_by_key(|(i, _)| *i);
    let mut out = header_line.to_vec();
    for (_, l) in lines {
        out.extend_from_slice(&l);
    }
    out
}

/// A sweep table read back: its header and cells.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// Column names.
    pub header: Vec<String>,
    /// Cells, row by row.
    pub rows: Vec<Vec<String>>,
}

impl SweepTable {
    /// Reads table text (as written by `sam sweep`).
    pub fn parse(bytes: &[u8]) -> Result<SweepTable, String> {
        let mut r = csv::Reader::from_reader(bytes);
        let header = r
            .headers()
            .map_err(|e| e.to_string())?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.map_err(|e| e.to_string())?;
            rows.push(rec.iter().map(str::to_string).collect());
        }
        Ok(SweepTable { header, rows })
    }

    /// The column `name` as numbers (NaN for an empty or non-numeric cell), if it exists.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.header.iter().position(|h| h == name)?;
        Some(
            self.rows
                .iter()
                .map(|r| r.get(k).and_then(|c| c.parse().ok()).unwrap_or(f64::NAN))
                .collect(),
        )
    }
}

/// The p-th percentile (0..=100) of the finite values, interpolated linearly between order
/// statistics (NumPy's default `linear` method); `None` if there are none.
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let pos = (p / 100.0).clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    Some(v[lo] + (v[hi] - v[lo]) * (pos - lo as f64))
}

/// The terminal summary of a finished table: the number of cases, then for every numeric
/// metric its minimum, P50, P99 and maximum over the cases that succeeded.
pub fn summary(plan: &SweepPlan, table: &SweepTable) -> String {
    let failed = table
        .column("status")
        .map(|_| {
            let k = table.header.iter().position(|h| h == "status").unwrap_or(0);
            table
                .rows
                .iter()
                .filter(|r| r.get(k).is_some_and(|s| s == "failed"))
                .count()
        })
        .unwrap_or(0);
    let mut out = format!("{:<17}{} ({failed} failed)\n", "cases", table.rows.len());
    for m in metric_columns(plan).iter().filter(|m| *m != "stability") {
        let Some(v) = table.column(m) else { continue };
        // 5 significant digits keep the line within 80 columns (docs/output.md).
        let p = |q: f64| percentile(&v, q).map_or("-".to_string(), |x| crate::units::num(x, 5));
        out.push_str(&format!(
            "{m:<16} min {}  P50 {}  P99 {}  max {}\n",
            p(0.0),
            p(50.0),
            p(99.0),
            p(100.0)
        ));
    }
    if plan.stability {
        if let Some(k) = table.header.iter().position(|h| h == "stability") {
            let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
            for r in &table.rows {
                if let Some(v) = r.get(k).filter(|v| !v.is_empty()) {
                    *counts.entry(v.as_str()).or_default() += 1;
                }
            }
            let text: Vec<String> = counts.iter().map(|(v, n)| format!("{n} {v}")).collect();
            out.push_str(&format!("{:<17}{}\n", "stability", text.join(", ")));
        }
    }
    out
}
