//! A run streamed to its table: rows go to `OUT.csv.partial` as they are produced and the
//! summary is computed row by row, so memory does not grow with the number of rows (a
//! 10⁷-row run stays under 100 MB, see `regress_ten_million_rows_in_bounded_memory`). A
//! plot of the run is drawn from the table once it is written
//! ([`crate::plot::run_figure_of_table`]), so it holds no rows either.
//!
//! When the run completes the table is renamed to `OUT.csv`, and its lock kept while the
//! [`Streamed`] lives ([`Streamed::hold`]), so that no other sam replaces it under the
//! plot. When [`Control::stop`] ends
//! it (an interrupt) or the integrator gives up, the rows computed so far stay in
//! `OUT.csv.partial` (only whole rows) and `OUT.csv` is not written.

use crate::engine::Engine;
use crate::error::Result;
use crate::integrate::{stream, Control, Flow, Integration, Stats};
use crate::model::System;
use crate::plot::Envelope;
use crate::summary::{Accumulator, Summary};
use crate::table_file::{Hold, TableFile};
use std::path::{Path, PathBuf};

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
    /// The lock of the complete table, kept while this lives (or a clone of it), so a
    /// plot drawn from `OUT.csv` is drawn from these rows: another sam writing the same
    /// output is refused meanwhile ([`TableFile::finish_held`]).
    pub hold: Hold,
}

/// Integrates `engine` (the equations of `system`, with `settings`) into the table `out`
/// of coordinates `names`.
///
/// An integration failure keeps `OUT.csv.partial` and says so in the error.
pub fn to_table(
    engine: &dyn Engine,
    system: &System,
    settings: &Integration,
    out: &Path,
    control: &mut Control<'_>,
) -> Result<Streamed> {
    let exact = engine.model() == crate::engine::Model::Exact;
    let mut table = TableFile::create(out, system.coordinates(), exact)?;
    let mut summary = Accumulator::new(engine.model());
    let result = stream(engine, settings, control, &mut |row| {
        table.write_row(&row)?;
        summary.push(&row);
        Ok(Flow::Continue)
    });
    let stats = match result {
        Ok(stats) => stats,
        Err(e) => {
            // A failed write (a full disk) has been cut back to the last whole row.
            let (partial, rows) = table.keep_whole_rows();
            let e = crate::advice::explained(e, &engine.time_scales(), settings);
            let e = name_coordinates(e, system);
            return Err(e
                .with_advice(&format!(
                    "The {} computed {} kept in {}",
                    crate::units::count(rows, "row", "rows"),
                    crate::units::is_are(rows),
                    partial.display()
                ))
                .in_file(system.source()));
        }
    };
    let complete = stats.stopped_at_s.is_none();
    let (table, hold) = if complete {
        table.finish_held()?
    } else {
        (table.keep_partial()?, Hold::none())
    };
    Ok(Streamed {
        summary: summary.finish(),
        stats,
        table,
        complete,
        hold,
    })
}

/// A run that became non-finite ([`crate::error::IntegrationFailure::NotFiniteMotion`])
/// names its coordinates after the state it tells (q_1 … q_n by index there).
fn name_coordinates(e: crate::SamError, system: &System) -> crate::SamError {
    let names = system.coordinates();
    match &e {
        crate::SamError::Integration {
            reason: crate::error::IntegrationFailure::NotFiniteMotion { .. },
            ..
        } if !names.is_empty() => {
            let mut shown: Vec<String> = names
                .iter()
                .take(8)
                .enumerate()
                .map(|(r, name)| {
                    let name = crate::error::escape_controls(&crate::expr::one_line(name, 40));
                    format!("q_{} = {name}", r + 1)
                })
                .collect();
            if names.len() > 8 {
                shown.push("…".to_string());
            }
            e.with_advice(&format!("The coordinates: {}", shown.join(", ")))
        }
        _ => e,
    }
}

/// α (t, deg) of the rigid-body motion of `system` (coordinates locked, see
/// [`crate::compare::rigid_body`]), thinned for a plot ([`Envelope`]).
pub fn rigid_body_alpha(system: &System, control: &mut Control<'_>) -> Result<Vec<(f64, f64)>> {
    let locked = system.locked();
    let settings = locked.integration();
    let mut alpha = Envelope::new(settings.rows());
    stream(
        &crate::linear::LinearModel::new(&locked),
        settings,
        control,
        &mut |row| {
            alpha.push(row.t_s, row.alpha_deg);
            Ok(Flow::Continue)
        },
    )?;
    Ok(alpha.finish())
}
