//! The work a run will take, estimated before it starts: rows (and the table's size on
//! disk) from t_end and dt, and the fewest DOP853 steps from the model's fastest time
//! scale ([`crate::time_scales`]). An absurd run is refused with the numbers unless the
//! user insists (`--force`).
//!
//! Policy (docs/output.md): a run is refused before any work when it would write more
//! than [`MAX_ROWS`] rows, or when stability alone would force DOP853 into more than
//! [`MAX_STEPS`] steps (the step budget, [`crate::integrate::DEFAULT_MAX_STEPS`]). With
//! `--force` both limits and the step budget are lifted. The
//! settings' own hard limit, [`crate::integrate::MAX_GRID_ROWS`], holds even then.

use crate::integrate::{Integration, DEFAULT_MAX_STEPS};
use crate::model::System;
use crate::time_scales::TimeScales;

/// Most rows written without `--force` (about 5 GB of table for a few coordinates).
pub const MAX_ROWS: u64 = 20_000_000;

/// Most stability-forced DOP853 steps accepted without `--force`: the step budget.
pub const MAX_STEPS: u64 = DEFAULT_MAX_STEPS;

/// Bytes per number in a table, about (shortest round-trip form and a comma).
const BYTES_PER_NUMBER: f64 = 20.0;

/// What a run is expected to cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Rows of the table.
    pub rows: u64,
    /// Size of the table, bytes (about).
    pub table_bytes: f64,
    /// Fewest DOP853 steps its stability allows: t_end / (3.5 / λ_fast).
    pub min_steps: f64,
    /// The model's time scales.
    pub scales: TimeScales,
}

/// Why a run is refused before it starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorkError {
    /// Too many rows.
    #[error(
        "the run would write {rows} rows (t_end / dt), a table of about {gb:.1} GB; more than \
         {MAX_ROWS} rows needs --force (or lengthen dt, shorten t_end)",
        gb = table_bytes / 1e9
    )]
    TooManyRows {
        /// Rows.
        rows: u64,
        /// Table size, bytes.
        table_bytes: f64,
    },
    /// Too many steps.
    #[error(
        "the run would take at least {min_steps:.2e} integrator steps, more than the budget of \
         {budget:.0e}: {reason}. A larger dt does not help; soften the model or shorten t_end, \
         or insist with --force",
        budget = MAX_STEPS as f64
    )]
    TooManySteps {
        /// Fewest steps.
        min_steps: f64,
        /// The time scale that forces them.
        reason: String,
    },
}

impl Estimate {
    /// The estimate for `system` integrated with `settings`.
    pub fn of(system: &System, settings: &Integration) -> Estimate {
        let scales = TimeScales::of(system);
        let columns = 11 + 2 * system.coordinates().len();
        let rows = settings.rows();
        let min_steps = settings.t_end_s / scales.explicit_step_limit_s();
        Estimate {
            rows,
            table_bytes: rows as f64 * columns as f64 * BYTES_PER_NUMBER,
            min_steps: if min_steps.is_finite() {
                min_steps
            } else {
                0.0
            },
            scales,
        }
    }

    /// Refuses the run (unless `force`) if it is absurd; see the module's policy.
    pub fn check(&self, settings: &Integration, force: bool) -> Result<(), WorkError> {
        if force {
            return Ok(());
        }
        if self.rows > MAX_ROWS {
            return Err(WorkError::TooManyRows {
                rows: self.rows,
                table_bytes: self.table_bytes,
            });
        }
        if self.min_steps > MAX_STEPS as f64 {
            return Err(WorkError::TooManySteps {
                min_steps: self.min_steps,
                reason: self.scales.reason(settings.dt_s),
            });
        }
        Ok(())
    }

    /// The step budget of a run: [`DEFAULT_MAX_STEPS`], or none if `force`.
    pub fn max_steps(force: bool) -> u64 {
        if force {
            u64::MAX
        } else {
            DEFAULT_MAX_STEPS
        }
    }
}
