//! Integration on a fixed output grid: the settings, and the driver interface every
//! method implements.
//!
//! A driver calls `on_grid(k, t_k_s, y)` for k = 0, 1, 2, … in order, with t_k = k·dt
//! as [`Grid`] writes it (the double nearest the decimal k·dt: 2.4, not
//! 2.4000000000000004), up to t_end, and stops early when `on_grid` says [`Flow::Stop`] or
//! [`Control::stop`] becomes true (after a whole row). Its memory does not grow with the
//! number of rows. Three methods implement it ([`Method`]): DOP853 ([`dop853`], explicit,
//! order 8; its grid values meet the requested tolerance, `val_dense_output_meets_tolerance`)
//! and three implicit methods in diffsol's drivers for stiff models ([`bdf`]): BDF (orders
//! 1–5), ESDIRK34 (order 3, L-stable) and Kvaerno5 (order 5, L-stable, [`kvaerno5`]); all
//! agree with DOP853 to the tolerance asked for (`val_bdf`). `integration.method = "auto"`
//! picks DOP853 or Kvaerno5 from the model's
//! fastest time scale ([`crate::time_scales`], [`choose`]).
//!
//! Entry points: [`integrate`] collects every row into a [`Trajectory`] (memory grows
//! with the rows: for summaries, comparisons and fits of short runs); [`stream`] hands
//! each [`Row`] on as it is known; [`drive`] hands on the raw state.
//!
//! Every run is bounded by [`Control::max_steps`]: a run that spends it, or whose steps
//! are so small that it would, stops with an [`IntegrationFailure`] that says so. The
//! projection ([`Pace`]) takes the pace over the later half of the time reached so far, so
//! that a burst of short steps at the start (a stiff mode excited at t = 0, which an
//! L-stable method resolves and then steps over) counts only while it lasts; DOP853 is
//! judged from 20,000 steps on, the implicit methods from [`IMPLICIT_PROJECTION_MIN_STEPS`].

mod band_lu;
mod bdf;
pub mod dop853;
pub mod failure;
mod grid;
mod kvaerno5;
mod method;
mod newton;
mod structured_lu;

use crate::engine::{Engine, Model, Row};
#[cfg(doc)]
use crate::error::IntegrationFailure;
use crate::error::Result;
pub use grid::Grid;
pub use method::{choose, Choice, Method};

/// Default relative tolerance of the integrator.
pub const DEFAULT_RTOL: f64 = 1e-10;
/// Default absolute tolerance of the integrator.
pub const DEFAULT_ATOL: f64 = 1e-12;

/// End time, output interval and tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integration {
    /// t_end, s.
    pub t_end_s: f64,
    /// Output interval, s.
    pub dt_s: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The integration method (`"auto"` unless the file or the command line says).
    pub method: Method,
}

/// One of the four integration settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// End time t_end.
    TEnd,
    /// Output interval dt.
    Dt,
    /// Relative tolerance.
    Rtol,
    /// Absolute tolerance.
    Atol,
}

impl Setting {
    /// The key in the file's `[integration]` table.
    pub fn key(self) -> &'static str {
        match self {
            Setting::TEnd => "t_end",
            Setting::Dt => "dt",
            Setting::Rtol => "rtol",
            Setting::Atol => "atol",
        }
    }
}

/// Why integration settings cannot be used. The message reads after the setting's name.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// A setting is zero, negative or not finite.
    #[error(
        "must be a {}positive number, found {}",
        if value.is_finite() { "" } else { "finite " },
        crate::units::written(*value)
    )]
    NotPositive {
        /// Which setting.
        setting: Setting,
        /// Its value.
        value: f64,
    },
    /// t_end or dt is a subnormal number (below 2.2e-308 s): it carries fewer digits than a
    /// double, and the integrator's step fractions of it (h/2, c_i h) round to other
    /// numbers or to zero (`--t-end 5e-324 --dt 5e-324` ran one step and then failed,
    /// blaming a singular motion).
    #[error(
        "must be at least {} s (the smallest normal double), found {} s: a subnormal number \
         carries fewer digits than a double, and the integrator's fractions of a step of \
         that size round away",
        crate::units::num(f64::MIN_POSITIVE, 2),
        crate::units::written(*value)
    )]
    Subnormal {
        /// t_end or dt.
        setting: Setting,
        /// Its value, s.
        value: f64,
    },
    /// The relative tolerance is outside what DOP853 in double precision can honour.
    #[error(
        "must lie between {RTOL_MIN:.0e} and {RTOL_MAX:.0e}, found {} (below, round-off \
         makes the steps shrink without end; above, the motion is not worth reading)",
        crate::units::written(*value)
    )]
    RtolOutOfRange {
        /// The value given.
        value: f64,
    },
    /// The absolute tolerance is so large that it controls no error.
    #[error(
        "must be at most {ATOL_MAX:.0e}, found {} (the Euler parameters are at most 1 and the \
         rates and coordinates of a small motion smaller still: an absolute tolerance that \
         large controls no error, and the steps grow until the motion blows up)",
        crate::units::written(*value)
    )]
    AtolTooLarge {
        /// The value given.
        value: f64,
    },
    /// The absolute tolerance is so small that the error control is purely relative where
    /// a component crosses zero, and the steps shrink there without end.
    #[error(
        "must be at least {ATOL_MIN:.0e}, found {} (below, the error control is purely \
         relative where q, q̇ or an Euler parameter is near zero, and asks there for an error \
         far below the component's round-off: the steps shrink until the run crawls or stops)",
        crate::units::written(*value)
    )]
    AtolTooSmall {
        /// The value given.
        value: f64,
    },
    /// The output interval is longer than the run.
    #[error(
        "is longer than t_end ({} s > {} s)",
        crate::units::written(*dt_s),
        crate::units::written(*t_end_s)
    )]
    DtLongerThanEnd {
        /// dt, s.
        dt_s: f64,
        /// t_end, s.
        t_end_s: f64,
    },
    /// The table would have more rows than sam will write.
    #[error(
        "t_end = {} s with dt = {} s gives {:.1e} output rows (t_end / dt), more than 10¹², \
         beyond what double precision resolves on the grid t = k·dt; {}",
        crate::units::num(*t_end_s, 7),
        crate::units::num(*dt_s, 7),
        t_end_s / dt_s,
        if *t_end_s * *dt_s > 1.0 {
            "shorten t_end (or lengthen dt)"
        } else {
            "lengthen dt (or shorten t_end)"
        }
    )]
    TooManyRows {
        /// t_end, s (the rows are t_end / dt).
        t_end_s: f64,
        /// dt, s.
        dt_s: f64,
    },
}

impl SettingsError {
    /// The setting at fault.
    pub fn setting(&self) -> Setting {
        match self {
            SettingsError::NotPositive { setting, .. }
            | SettingsError::Subnormal { setting, .. } => *setting,
            SettingsError::RtolOutOfRange { .. } => Setting::Rtol,
            SettingsError::AtolTooLarge { .. } | SettingsError::AtolTooSmall { .. } => {
                Setting::Atol
            }
            SettingsError::DtLongerThanEnd { .. } => Setting::Dt,
            // The one further from 1 s on a log scale: t_end = 1e13 s with dt = 1 s is a
            // long run, t_end = 2000 s with dt = 1e-10 s a fine grid.
            SettingsError::TooManyRows { t_end_s, dt_s, .. } if t_end_s * dt_s > 1.0 => {
                Setting::TEnd
            }
            SettingsError::TooManyRows { .. } => Setting::Dt,
        }
    }
}

/// The smallest relative tolerance accepted (a few hundred times the unit round-off).
pub const RTOL_MIN: f64 = 1e-14;
/// The largest relative tolerance accepted.
pub const RTOL_MAX: f64 = 1e-2;
/// The largest absolute tolerance accepted (as [`RTOL_MAX`]: beyond, the motion is not
/// worth reading).
pub const ATOL_MAX: f64 = 1e-2;
/// The smallest absolute tolerance accepted (docs/integration.md, "Tolerances"): every
/// state component is an SI quantity of a spacecraft (m, rad, m/s, rad/s) or an Euler
/// parameter, for which 1e-30 is far below any error that matters, and below it the steps
/// near a zero crossing shrink with atol (atol 1e-300 crawls).
pub const ATOL_MIN: f64 = 1e-30;

/// The most output rows a grid may have (t_end / dt), even with `--force`: beyond, k·dt
/// is no longer resolved in double precision. The work estimate ([`crate::work`]) refuses
/// far fewer rows unless the user insists.
pub const MAX_GRID_ROWS: f64 = 1e12;

impl Integration {
    /// Rows of the output grid t = 0, dt, …, up to t_end.
    pub fn rows(&self) -> u64 {
        dop853::last_row(self) as u64 + 1
    }

    /// Checks the settings (also after command-line overrides).
    pub fn validate(&self) -> std::result::Result<(), SettingsError> {
        for (setting, value) in [
            (Setting::TEnd, self.t_end_s),
            (Setting::Dt, self.dt_s),
            (Setting::Rtol, self.rtol),
            (Setting::Atol, self.atol),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SettingsError::NotPositive { setting, value });
            }
        }
        for (setting, value) in [(Setting::TEnd, self.t_end_s), (Setting::Dt, self.dt_s)] {
            if value < f64::MIN_POSITIVE {
                return Err(SettingsError::Subnormal { setting, value });
            }
        }
        if !(RTOL_MIN..=RTOL_MAX).contains(&self.rtol) {
            return Err(SettingsError::RtolOutOfRange { value: self.rtol });
        }
        if self.atol > ATOL_MAX {
            return Err(SettingsError::AtolTooLarge { value: self.atol });
        }
        if self.atol < ATOL_MIN {
            return Err(SettingsError::AtolTooSmall { value: self.atol });
        }
        if self.dt_s > self.t_end_s {
            return Err(SettingsError::DtLongerThanEnd {
                dt_s: self.dt_s,
                t_end_s: self.t_end_s,
            });
        }
        let rows = self.t_end_s / self.dt_s;
        if rows > MAX_GRID_ROWS {
            return Err(SettingsError::TooManyRows {
                t_end_s: self.t_end_s,
                dt_s: self.dt_s,
            });
        }
        Ok(())
    }
}

/// The motion on the output grid, and what the integrator did.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// Which equations produced it.
    pub model: Model,
    /// Rows on the grid t = 0, dt, 2dt, …, t_end.
    pub rows: Vec<Row>,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Jacobian evaluations (implicit methods; 0 for DOP853).
    pub jacobian_evaluations: u64,
    /// LU factorizations of the Newton iteration matrix (implicit methods; 0 for DOP853).
    pub lu_factorizations: u64,
}

/// Whether the driver goes on after a grid row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on to the next row.
    Continue,
    /// End the run after this row.
    Stop,
}

/// Steps a run may take unless its caller sets another budget: far more than any shipped
/// example needs (the paper's example takes about 10⁴), few enough that a run which
/// cannot finish stops within minutes instead of spinning for ever.
pub const DEFAULT_MAX_STEPS: u64 = 100_000_000;

/// Steps an implicit run takes before its pace is projected to t_end: the stiff start of
/// the paper's example with a spring of 5e16 N/m takes Kvaerno5 about 37,500 steps in its
/// first millisecond, then about 30 a second; beyond 200,000 steps a run at the default
/// budget has spent a five-hundredth of it (about 20 s of a small model's Kvaerno5 steps).
pub const IMPLICIT_PROJECTION_MIN_STEPS: u64 = 200_000;

/// Steps between two samples of a run's pace.
const PACE_SAMPLE_STEPS: u64 = 1000;

/// A run's pace, sampled every [`PACE_SAMPLE_STEPS`] steps as it goes (at most
/// budget / 1000 samples: 1.6 MB at the default budget; none without a budget).
#[derive(Debug, Default)]
pub(crate) struct Pace {
    /// (time reached, steps taken) at each sample.
    samples: Vec<(f64, u64)>,
}

impl Pace {
    /// Records the time `t_s` reached after `steps` steps (kept every
    /// [`PACE_SAMPLE_STEPS`] steps).
    pub(crate) fn record(&mut self, t_s: f64, steps: u64) {
        if self
            .samples
            .last()
            .is_none_or(|&(_, s)| steps >= s + PACE_SAMPLE_STEPS)
        {
            self.samples.push((t_s, steps));
        }
    }

    /// The steps the run would take to `t_end_s`: `steps` so far plus the rest at the pace
    /// over the later half of the time reached (from the last sample at or before t/2).
    pub(crate) fn projected(&self, t_s: f64, steps: u64, t_end_s: f64) -> f64 {
        let i = self.samples.partition_point(|&(t, _)| t <= 0.5 * t_s);
        let (t_a, steps_a) = if i == 0 {
            (0.0, 0)
        } else {
            self.samples[i - 1]
        };
        let pace = steps.saturating_sub(steps_a) as f64 / (t_s - t_a).max(f64::MIN_POSITIVE);
        steps as f64 + pace * (t_end_s - t_s).max(0.0)
    }
}

/// Never asked to stop.
fn never() -> bool {
    false
}

/// Limits and controls of one run.
pub struct Control<'a> {
    /// Most integrator steps (accepted + rejected) before the run fails with a clear
    /// message; `u64::MAX` is no limit.
    pub max_steps: u64,
    /// Polled after every step, and by the implicit methods inside each step too (by every
    /// right-hand side, Jacobian product, factorization and solve: [`bdf`]); `true` stops
    /// the run after the last whole row.
    pub stop: &'a (dyn Fn() -> bool + Sync),
    /// Told the time reached after each step (progress bars).
    pub progress: &'a mut dyn FnMut(f64),
}

impl<'a> Control<'a> {
    /// The default budget ([`DEFAULT_MAX_STEPS`]), never stopped, progress to `progress`.
    pub fn new(progress: &'a mut dyn FnMut(f64)) -> Control<'a> {
        Control {
            max_steps: DEFAULT_MAX_STEPS,
            stop: &never,
            progress,
        }
    }
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Rows handed on.
    pub rows: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Jacobian evaluations (implicit methods; 0 for DOP853).
    pub jacobian_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// LU factorizations of the Newton iteration matrix (implicit methods; 0 for DOP853).
    pub lu_factorizations: u64,
    /// Newton iterations over all implicit stages (implicit methods; 0 for DOP853).
    pub newton_iterations: u64,
    /// Set if [`Control::stop`] ended the run: time of the last row handed on, s.
    pub stopped_at_s: Option<f64>,
}

/// What a driver calls for every grid row: `on_grid(k, t_k_s, y)` (the row index, its time
/// k·dt in s, the state there) returns whether to go on.
pub type OnGrid<'a> = dyn FnMut(usize, f64, &[f64]) -> Result<Flow> + 'a;

/// Integrates `engine` from t = 0 to `settings.t_end_s` with the driver of the settings'
/// method, calling `on_grid(k, t_k_s, y)` for every grid row in order (see the module
/// documentation for the contract).
pub fn drive<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
    on_grid: &mut OnGrid<'_>,
) -> Result<Stats> {
    // The drivers step to k·dt; the rows carry the grid's own t_k (within an ulp of it).
    let grid = Grid::new(settings.dt_s, dop853::last_row(settings));
    let mut last_k = None;
    let mut stats = {
        let on_grid = &mut |k: usize, _t_s: f64, y: &[f64]| {
            last_k = Some(k);
            on_grid(k, grid.t_s(k), y)
        };
        match choose(settings, &engine.time_scales()).method {
            Method::Bdf => bdf::drive(engine, settings, control, on_grid, bdf::Implicit::Bdf),
            Method::Esdirk34 => {
                bdf::drive(engine, settings, control, on_grid, bdf::Implicit::Esdirk34)
            }
            Method::Kvaerno5 => {
                bdf::drive(engine, settings, control, on_grid, bdf::Implicit::Kvaerno5)
            }
            Method::Dop853 | Method::Auto => dop853::drive(engine, settings, control, on_grid),
        }?
    };
    // A stop is reported at the last row handed on, in the rows' times.
    if let (Some(_), Some(k)) = (stats.stopped_at_s, last_k) {
        stats.stopped_at_s = Some(grid.t_s(k));
    }
    Ok(stats)
}

/// Integrates `engine` and hands each output [`Row`] to `on_row` as soon as it is known:
/// memory stays bounded whatever the number of rows.
pub fn stream<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
    on_row: &mut dyn FnMut(Row) -> Result<Flow>,
) -> Result<Stats> {
    drive(engine, settings, control, &mut |_, t_s, y| {
        on_row(engine.observe(t_s, y))
    })
}

/// Integrates `engine` from t = 0 to `settings.t_end_s` within the default step budget,
/// reporting the time reached after each step to `progress`, and returns every row.
pub fn integrate<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory> {
    integrate_with(engine, settings, &mut Control::new(progress))
}

/// [`integrate`] under `control` (a step budget of the caller's, a stop flag): every row
/// handed on before a stop is in the trajectory.
pub fn integrate_with<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
) -> Result<Trajectory> {
    let mut rows = Vec::with_capacity(dop853::last_row(settings).saturating_add(1).min(1 << 20));
    let stats = stream(engine, settings, control, &mut |row| {
        rows.push(row);
        Ok(Flow::Continue)
    })?;
    Ok(Trajectory {
        model: engine.model(),
        rows,
        evaluations: stats.evaluations,
        accepted_steps: stats.accepted_steps,
        rejected_steps: stats.rejected_steps,
        jacobian_evaluations: stats.jacobian_evaluations,
        lu_factorizations: stats.lu_factorizations,
    })
}
