//! Figures drawn from tables on disk as they stream past, holding one row of each table
//! and the thinned curves ([`super::curves`]), never the table: `sam plot` of a table of
//! any length, and the figures of `run --plot`, `compare --plot` and `sam report`, drawn
//! from the tables those commands have just written.
//!
//! Which coordinates a q_r panel draws depends on every row (the largest peaks), so a
//! table is read twice when its peaks are not known ([`scan`], then [`thin`]); a command
//! that has just written the table knows them from its summary ([`TableStats`]) and reads
//! it once.

use super::curves::{drawn_coordinates, Envelope, Quantity, Thinned, Thinner};
use super::{compare_figure_of, run_figure_of, Delta, Figure};
use crate::engine::Model;
use crate::error::Result;
use crate::jet::Vec3;
use crate::table_read::TableReader;
use crate::units::Unit;
use std::path::Path;

/// What thinning a table needs to know beforehand: its rows and the peak |q_k| of each
/// coordinate (a run's [`crate::summary::Summary::q_max_abs`]; for two models, the larger
/// of each).
#[derive(Debug, Clone, PartialEq)]
pub struct TableStats {
    /// Rows in the table.
    pub rows: u64,
    /// Largest |q_k| per coordinate.
    pub peaks: Vec<f64>,
}

/// A first pass over a table.
pub(super) struct Scanned {
    /// The coordinates' names.
    pub coordinates: Vec<String>,
    /// Whether it is an exact model's table.
    pub exact: bool,
    /// Its rows and peaks.
    pub stats: TableStats,
    /// ω of its first row, rad/s.
    pub omega0: Vec3,
    /// What of its values a figure cannot show as they are.
    pub oddities: Oddities,
}

/// Values of a table (t, α, ω, q) that a figure cannot draw as they are.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct Oddities {
    /// Finite values beyond ±[`super::draw::AXIS_LIMIT`]: drawn at the axis' edge.
    pub beyond_axis: u64,
    /// NaN or infinite values: not drawn.
    pub not_finite: u64,
    /// Rows with a finite t and α: the points of the α panel.
    pub drawable_rows: u64,
}

impl Oddities {
    fn count(&mut self, values: impl Iterator<Item = f64>) {
        for v in values {
            if !v.is_finite() {
                self.not_finite += 1;
            } else if v.abs() > super::draw::AXIS_LIMIT {
                self.beyond_axis += 1;
            }
        }
    }
}

/// Reads the table at `path` once for its rows and peaks.
pub(super) fn scan(path: &Path) -> Result<Scanned> {
    let mut reader = TableReader::open(path)?;
    let mut row = reader.blank_row();
    let mut peaks = vec![0.0_f64; reader.coordinates().len()];
    let mut omega0 = None;
    let mut oddities = Oddities::default();
    while reader.next_into(&mut row)? {
        omega0.get_or_insert(row.omega);
        let fixed = [
            row.t_s,
            row.alpha_deg,
            row.omega[0],
            row.omega[1],
            row.omega[2],
        ];
        oddities.count(fixed.into_iter().chain(row.q.iter().copied()));
        if row.t_s.is_finite() && row.alpha_deg.is_finite() {
            oddities.drawable_rows += 1;
        }
        for (p, q) in peaks.iter_mut().zip(&row.q) {
            *p = p.max(q.abs());
        }
    }
    Ok(Scanned {
        coordinates: reader.coordinates().to_vec(),
        exact: reader.exact(),
        stats: TableStats {
            rows: reader.rows(),
            peaks,
        },
        omega0: omega0.unwrap_or_else(Vec3::zeros),
        oddities,
    })
}

/// Reads the table at `path` (of `stats`) and keeps the curves of a figure drawing the
/// coordinates `shown`.
pub(super) fn thin(path: &Path, stats: &TableStats, shown: &[usize]) -> Result<Thinned> {
    thin_reader(TableReader::open(path)?, stats, shown)
}

fn thin_reader(mut reader: TableReader, stats: &TableStats, shown: &[usize]) -> Result<Thinned> {
    let mut thinner = Thinner::new(stats.rows, &Quantity::of_figure(shown));
    let mut row = reader.blank_row();
    while reader.next_into(&mut row)? {
        thinner.push(&row);
    }
    Ok(thinner.finish(stats.peaks.clone()))
}

fn shown(n: usize, stats: &TableStats) -> Vec<usize> {
    drawn_coordinates(n, |k| stats.peaks.get(k).copied().unwrap_or(0.0))
}

/// [`super::run_figure`] of the table at `table` (of `stats`), read once: α (with the
/// rigid body's α points `rigid`, if given), q_r in `units`, ω and the drifts.
pub fn run_figure_of_table(
    title: &str,
    date: Option<&str>,
    table: &Path,
    stats: &TableStats,
    units: &[Unit],
    model: Model,
    rigid: Option<Vec<(f64, f64)>>,
) -> Result<Figure> {
    let reader = TableReader::open(table)?;
    let names = reader.coordinates().to_vec();
    let thinned = thin_reader(reader, stats, &shown(names.len(), stats))?;
    Ok(run_figure_of(
        title, date, &thinned, &names, units, model, rigid,
    ))
}

/// [`super::compare_figure`] of the linear and exact models' tables `tables` (of `stats`,
/// peaks the larger of the two), read once side by side, judged by `threshold_deg`, q_r
/// in `units`.
pub fn compare_figure_of_tables(
    title: &str,
    date: Option<&str>,
    tables: [&Path; 2],
    stats: &TableStats,
    threshold_deg: f64,
    units: &[Unit],
) -> Result<Figure> {
    let mut readers = [TableReader::open(tables[0])?, TableReader::open(tables[1])?];
    let names = readers[0].coordinates().to_vec();
    let quantities = Quantity::of_figure(&shown(names.len(), stats));
    let mut thinners = [
        Thinner::new(stats.rows, &quantities),
        Thinner::new(stats.rows, &quantities),
    ];
    let mut delta = Envelope::new(stats.rows);
    let mut rows = [readers[0].blank_row(), readers[1].blank_row()];
    let mut span: Option<(f64, f64)> = None;
    let mut initial_deg = None;
    loop {
        let [a, b] = &mut rows;
        // The tables were written in lockstep, row for row; a shorter one ends the pairs.
        if !readers[0].next_into(a)? || !readers[1].next_into(b)? {
            break;
        }
        thinners[0].push(a);
        thinners[1].push(b);
        delta.push(a.t_s, a.alpha_deg - b.alpha_deg);
        initial_deg.get_or_insert(a.alpha_deg - b.alpha_deg);
        span = Some((span.map_or(a.t_s, |s| s.0), a.t_s));
    }
    let [lin, ex] = thinners.map(|t| t.finish(stats.peaks.clone()));
    let delta = Delta {
        points: delta.finish(),
        span_s: span.unwrap_or((0.0, 1.0)),
        threshold_deg,
        initial_deg: initial_deg.unwrap_or(0.0),
    };
    Ok(compare_figure_of(
        title,
        date,
        [&lin, &ex],
        delta,
        &names,
        units,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::integrate;
    use crate::model::System;
    use crate::output::write_table;

    #[test]
    fn regress_a_short_tables_streamed_figures_equal_those_of_its_rows() {
        // Under PLOT_BUCKETS rows nothing is thinned: the figures drawn from the tables
        // equal, curve for curve, those drawn from the rows in memory.
        let text = include_str!("../../../../examples/two_dampers_and_panel.toml");
        let system = System::from_toml_str(text, "two_dampers_and_panel.toml").unwrap();
        let mut settings = *system.integration();
        settings.t_end_s = 5.0;
        let lin = integrate(
            &crate::linear::LinearModel::new(&system),
            &settings,
            &mut |_| {},
        )
        .unwrap();
        let exact = crate::exact::ExactModel::new(&system).unwrap();
        let ex = integrate(&exact, &settings, &mut |_| {}).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let names = system.coordinates();
        let units = crate::units::coordinate_units(&system);
        let (lp, ep) = (dir.path().join("l.csv"), dir.path().join("e.csv"));
        write_table(&lp, &lin.rows, names).unwrap();
        write_table(&ep, &ex.rows, names).unwrap();
        let scanned = [scan(&lp).unwrap(), scan(&ep).unwrap()];
        let rigid = vec![(0.0, 1.0), (5.0, 2.0)];
        let streamed = run_figure_of_table(
            "t",
            None,
            &lp,
            &scanned[0].stats,
            &units,
            Model::Linear,
            Some(rigid.clone()),
        )
        .unwrap();
        let mut in_memory =
            super::super::run_figure("t", None, &lin.rows, names, &units, Model::Linear, None);
        in_memory.panels[0].series.push(super::super::Series {
            label: "rigid body (coordinates locked)".into(),
            points: rigid,
            colour: 1,
            dashed: true,
        });
        assert_eq!(streamed, in_memory);
        let stats = TableStats {
            rows: scanned[0].stats.rows,
            peaks: (scanned[0].stats.peaks.iter().zip(&scanned[1].stats.peaks))
                .map(|(a, b)| a.max(*b))
                .collect(),
        };
        let streamed =
            compare_figure_of_tables("t", None, [&lp, &ep], &stats, 0.2, &units).unwrap();
        let c = crate::compare::Comparison::of(lin, ex, 0.2);
        let in_memory = super::super::compare_figure("t", None, &c, names, &units);
        assert_eq!(streamed, in_memory);
    }
}
