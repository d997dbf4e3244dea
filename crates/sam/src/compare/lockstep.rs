//! The two models run side by side over the output grid, so that a comparison needs no
//! rows in memory: [`lockstep`] integrates the first engine on a second thread and hands
//! its rows through a bounded channel ([`CHANNEL_ROWS`]) to the integration of the second
//! on the caller's thread, pairing the rows of equal time. [`to_tables`] streams both
//! tables to disk (`DIR/linear.csv.partial`, renamed when complete, as `sam run` does),
//! accumulating both summaries and the [`Differences`] pair by pair, so memory stays
//! bounded whatever the number of rows. A plot is drawn from the two tables once they are
//! written ([`crate::plot::compare_figure_of_tables`], given [`PairRun::table_stats`]).
//!
//! Each model's integration is exactly the one it would get alone (the drivers are
//! deterministic), so the figures equal those of two runs one after the other.

use super::Differences;
use crate::engine::{Engine, Model, Row};
use crate::error::Result;
use crate::integrate::{stream, Control, Flow, Integration, Stats};
use crate::model::System;
use crate::summary::{Accumulator, Summary};
use crate::table_file::{Hold, TableFile};
use std::path::{Path, PathBuf};

/// Rows the first model may run ahead of the second (the channel between them).
pub const CHANNEL_ROWS: usize = 256;

/// What [`lockstep`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lockstep {
    /// Pairs of rows handed on.
    pub pairs: u64,
    /// Each model's integrator statistics (first, second).
    pub stats: [Stats; 2],
}

/// Integrates `first` (on a thread of its own) and `second` (on this one) with the same
/// `settings`, calling `on_pair(row_first, row_second)` for every grid row in order.
///
/// Both runs poll `control.stop` and get `control.max_steps` each; `control.progress` is
/// told the second's time. The pairing ends at the first row either run does not produce
/// (a stop, or `on_pair` saying [`Flow::Stop`]): compare [`Lockstep::pairs`] with
/// [`Integration::rows`] to see whether the run is complete. An integration failure of
/// either model is returned (the second's first, as it is the one on this thread).
pub fn lockstep(
    first: &(dyn Engine + Sync),
    second: &dyn Engine,
    settings: &Integration,
    control: &mut Control<'_>,
    on_pair: &mut dyn FnMut(Row, Row) -> Result<Flow>,
) -> Result<Lockstep> {
    let (stop, max_steps) = (control.stop, control.max_steps);
    std::thread::scope(|scope| {
        let (tx, rx) = std::sync::mpsc::sync_channel::<Row>(CHANNEL_ROWS);
        let producer = scope.spawn(move || {
            let mut quiet = |_: f64| {};
            let mut own = Control {
                max_steps,
                stop,
                progress: &mut quiet,
            };
            // A closed channel (the second run ended) ends this run too.
            stream(first, settings, &mut own, &mut |row| {
                Ok(match tx.send(row) {
                    Ok(()) => Flow::Continue,
                    Err(_) => Flow::Stop,
                })
            })
        });
        let mut pairs = 0_u64;
        let second_stats = stream(second, settings, control, &mut |row| match rx.recv() {
            Ok(a) => {
                pairs += 1;
                on_pair(a, row)
            }
            Err(_) => Ok(Flow::Stop),
        });
        drop(rx);
        let first_stats = match producer.join() {
            Ok(s) => s,
            Err(panic) => std::panic::resume_unwind(panic),
        };
        Ok(Lockstep {
            pairs,
            stats: [first_stats?, second_stats?],
        })
    })
}

/// What [`to_tables`] did.
#[derive(Debug, Clone)]
pub struct PairRun {
    /// The summaries of the rows written (linear, exact).
    pub summaries: [Summary; 2],
    /// The differences over the rows written.
    pub differences: Differences,
    /// Each model's integrator statistics (linear, exact).
    pub stats: [Stats; 2],
    /// Rows in each table.
    pub rows: u64,
    /// The tables: as asked for if complete, else their `.partial` files.
    pub tables: [PathBuf; 2],
    /// Whether both runs reached t_end (and the tables were renamed into place).
    pub complete: bool,
    /// The locks of the complete tables, kept while this lives (or a clone of it), so a
    /// plot or page drawn from them is drawn from these rows: another sam writing the same
    /// tables is refused meanwhile ([`crate::table_file::TableFile::finish_held`]).
    pub hold: [Hold; 2],
}

impl PairRun {
    /// What a figure of the two tables needs to know beforehand: their rows and the
    /// larger peak |q_k| of the two models ([`crate::plot::compare_figure_of_tables`]).
    pub fn table_stats(&self) -> crate::plot::TableStats {
        let [l, e] = &self.summaries;
        crate::plot::TableStats {
            rows: self.rows,
            peaks: l
                .q_max_abs
                .iter()
                .zip(&e.q_max_abs)
                .map(|(a, b)| a.max(*b))
                .collect(),
        }
    }
}

/// Integrates the linear model of `system` and the exact model `exact` in lockstep with
/// `settings`, streaming their tables to `tables` (linear, exact) through `.partial`
/// files, judged by `threshold_deg`.
///
/// A stop ([`Control::stop`]) keeps both partial tables (`complete` false); an
/// integration failure keeps them too and says so in the error.
pub fn to_tables(
    system: &System,
    exact: &(dyn Engine + Sync),
    settings: &Integration,
    tables: [&Path; 2],
    threshold_deg: f64,
    control: &mut Control<'_>,
) -> Result<PairRun> {
    let linear = crate::linear::LinearModel::new(system);
    let names = system.coordinates();
    let n = names.len();
    let mut files = [
        TableFile::create(tables[0], names, false)?,
        TableFile::create(tables[1], names, true)?,
    ];
    let mut summaries = [
        Accumulator::new(Model::Linear),
        Accumulator::new(Model::Exact),
    ];
    let mut differences = Differences::new(threshold_deg, n);
    let result = lockstep(&linear, exact, settings, control, &mut |a, b| {
        files[0].write_row(&a)?;
        files[1].write_row(&b)?;
        summaries[0].push(&a);
        summaries[1].push(&b);
        differences.push(&a, &b);
        Ok(Flow::Continue)
    });
    let [linear_file, exact_file] = files;
    let rows = linear_file.rows();
    let step = match result {
        Ok(step) => step,
        Err(e) => {
            // After a failed write (a full disk) the two tables may hold different rows:
            // both are cut to the rows they both hold whole.
            let (kept, rows) = TableFile::keep_same_rows([linear_file, exact_file]);
            let e = crate::advice::explained(e, &linear.time_scales(), settings);
            return Err(e
                .with_advice(&format!(
                    "The {} computed of each model {} kept in {} and {}",
                    crate::units::count(rows, "row", "rows"),
                    crate::units::is_are(rows),
                    kept[0].display(),
                    kept[1].display()
                ))
                .in_file(system.source()));
        }
    };
    let complete = step.pairs == settings.rows();
    let (tables, hold) = if complete {
        let (l, hl) = linear_file.finish_held()?;
        let (e, he) = exact_file.finish_held()?;
        ([l, e], [hl, he])
    } else {
        (
            [linear_file.keep_partial()?, exact_file.keep_partial()?],
            [Hold::none(), Hold::none()],
        )
    };
    let [l, e] = summaries;
    Ok(PairRun {
        summaries: [l.finish(), e.finish()],
        differences,
        stats: step.stats,
        rows,
        tables,
        complete,
        hold,
    })
}
