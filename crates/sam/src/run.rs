//! A run streamed to its table: rows go to `OUT.csv.partial` as they are produced, the
//! summary is computed row by row, and only a thinned set of rows is kept for plots, so
//! memory does not grow with the number of rows (a 10⁷-row run stays under 100 MB, see
//! `regress_ten_million_rows_in_bounded_memory`).
//!
//! When the run completes the table is renamed to `OUT.csv`. When [`Control::stop`] ends
//! it (an interrupt) or the integrator gives up, the rows computed so far stay in
//! `OUT.csv.partial` (only whole rows) and `OUT.csv` is not written.

use crate::engine::{Engine, Row};
use crate::error::Result;
use crate::integrate::{stream, Control, Flow, Integration, Stats};
use crate::model::System;
use crate::summary::{Accumulator, Summary};
use crate::table_file::TableFile;
use std::path::{Path, PathBuf};

/// Buckets of rows kept for a plot: each keeps its first row and the rows where α and
/// each q_r are smallest and largest, so a plot of the kept rows shows the envelope of
/// oscillations faster than a bucket.
pub const PLOT_BUCKETS: u64 = 2000;

/// What a streamed run did.
#[derive(Debug, Clone)]
pub struct Streamed {
    /// The summary of the rows written.
    pub summary: Summary,
    /// The integrator's statistics (with `stopped_at_s` if it was stopped).
    pub stats: Stats,
    /// The table: `OUT.csv` if complete, else `OUT.csv.partial`.
    pub table: PathBuf,
    /// Whether the run reached t_end (and the table was renamed to `OUT.csv`).
    pub complete: bool,
    /// Rows kept for plots ([`Thinning`]); empty unless asked for.
    pub kept: Vec<Row>,
}

/// Integrates `engine` (the equations of `system`, with `settings`) into the table `out`
/// of coordinates `names`, keeping rows for a plot if `keep` (see [`PLOT_BUCKETS`]).
///
/// An integration failure keeps `OUT.csv.partial` and says so in the error.
pub fn to_table(
    engine: &dyn Engine,
    system: &System,
    settings: &Integration,
    out: &Path,
    control: &mut Control<'_>,
    keep: bool,
) -> Result<Streamed> {
    let exact = engine.model() == crate::engine::Model::Exact;
    let mut table = TableFile::create(out, system.coordinates(), exact)?;
    let mut summary = Accumulator::new(engine.model());
    let mut thinning = Thinning::new(settings.rows(), system.coordinates().len(), keep);
    let result = stream(engine, settings, control, &mut |row| {
        table.write_row(&row)?;
        summary.push(&row);
        thinning.push(row);
        Ok(Flow::Continue)
    });
    let stats = match result {
        Ok(stats) => stats,
        Err(e) => {
            let rows = table.rows();
            let partial = table.keep_partial()?;
            let advice = crate::time_scales::TimeScales::of(system).reason(settings.dt_s);
            return Err(e
                .with_advice(&format!(
                    "The model's {advice}.\nThe {} computed {} kept in {}",
                    crate::units::count(rows, "row", "rows"),
                    crate::units::is_are(rows),
                    partial.display()
                ))
                .in_file(system.source()));
        }
    };
    let complete = stats.stopped_at_s.is_none();
    let table = if complete {
        table.finish()?
    } else {
        table.keep_partial()?
    };
    Ok(Streamed {
        summary: summary.finish(),
        stats,
        table,
        complete,
        kept: thinning.finish(),
    })
}

/// The rigid-body motion of `system` (coordinates locked, see
/// [`crate::compare::rigid_body`]) thinned like a run's kept rows.
pub fn rigid_body_kept(system: &System, control: &mut Control<'_>) -> Result<Vec<Row>> {
    let locked = system.locked();
    let settings = locked.integration();
    let mut thinning = Thinning::new(settings.rows(), 0, true);
    stream(
        &crate::linear::LinearModel::new(&locked),
        settings,
        control,
        &mut |row| {
            thinning.push(row);
            Ok(Flow::Continue)
        },
    )?;
    Ok(thinning.finish())
}

/// Items kept for a plot out of a run of `rows` rows (rows, or pairs of rows of two
/// models): all of them up to [`PLOT_BUCKETS`] rows, else per bucket of consecutive items
/// its first and those of smallest and largest value of each tracked quantity (in time
/// order, each once), and the last item.
#[derive(Debug, Clone)]
pub struct Thinning<T = Row> {
    on: bool,
    stride: u64,
    n: u64,
    /// Candidates of the current bucket: first, then the smallest and largest of each value.
    bucket: Vec<Option<(u64, f64, T)>>,
    kept: Vec<T>,
    /// Index of the last item kept.
    last_kept: Option<u64>,
    last: Option<(u64, T)>,
}

impl Thinning<Row> {
    /// Thinning of a run of `rows` rows with `coordinates` q_r (tracking α and each q_r);
    /// keeps nothing unless `on`.
    pub fn new(rows: u64, coordinates: usize, on: bool) -> Self {
        Thinning::tracking(rows, 1 + coordinates, on)
    }

    /// Takes the next row.
    pub fn push(&mut self, row: Row) {
        self.push_with(row, |row, i| match i {
            0 => row.alpha_deg,
            i => row.q.get(i - 1).copied().unwrap_or(0.0),
        });
    }
}

impl<T: Clone> Thinning<T> {
    /// Thinning of a run of `rows` items tracking `values` quantities of each; keeps
    /// nothing unless `on`.
    pub fn tracking(rows: u64, values: usize, on: bool) -> Self {
        Thinning {
            on,
            stride: rows.div_ceil(PLOT_BUCKETS).max(1),
            n: 0,
            bucket: vec![None; 1 + 2 * values],
            kept: Vec::new(),
            last_kept: None,
            last: None,
        }
    }

    /// Takes the next item; `value(item, i)` is its tracked quantity i.
    pub fn push_with(&mut self, item: T, value: impl Fn(&T, usize) -> f64) {
        if !self.on {
            return;
        }
        let k = self.n;
        self.n += 1;
        if self.stride == 1 {
            self.kept.push(item);
            return;
        }
        for (slot, entry) in self.bucket.iter_mut().enumerate() {
            // Slot 0 keeps the first item; slot 2i+1 (2i+2) the smallest (largest) value i.
            let v = if slot == 0 {
                0.0
            } else {
                value(&item, (slot - 1) / 2)
            };
            let better = match (slot, entry.as_ref()) {
                (_, None) => true,
                (0, Some(_)) => false,
                (s, Some((_, old, _))) if s % 2 == 0 => v > *old,
                (_, Some((_, old, _))) => v < *old,
            };
            if better {
                *entry = Some((k, v, item.clone()));
            }
        }
        self.last = Some((k, item));
        if self.n.is_multiple_of(self.stride) {
            self.close_bucket();
        }
    }

    fn close_bucket(&mut self) {
        let mut items: Vec<(u64, T)> = self
            .bucket
            .iter_mut()
            .filter_map(Option::take)
            .map(|(k, _, r)| (k, r))
            .collect();
        items.sort_by_key(|(k, _)| *k);
        items.dedup_by_key(|(k, _)| *k);
        if let Some((k, _)) = items.last() {
            self.last_kept = Some(*k);
        }
        self.kept.extend(items.into_iter().map(|(_, r)| r));
    }

    /// The items kept, in time order.
    pub fn finish(mut self) -> Vec<T> {
        if self.stride > 1 {
            let last = self.last.take();
            self.close_bucket();
            if let Some((k, item)) = last {
                if self.last_kept.is_none_or(|j| j < k) {
                    self.kept.push(item);
                }
            }
        }
        self.kept
    }
}
