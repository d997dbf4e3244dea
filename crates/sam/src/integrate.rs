//! Integration on a fixed output grid with an adaptive 8th-order method.
//!
//! sam uses the Dormand–Prince 8(5,3) method (DOP853, Hairer, Nørsett & Wanner, "Solving
//! Ordinary Differential Equations I", 2nd ed., II.10) of the `ode_solvers` crate, with
//! error control on every component and its 7th-order dense output to place values on the
//! grid t_k = k·dt. The test `val_dense_output_meets_tolerance` shows that the values on the
//! grid meet the requested tolerance.

use crate::engine::{Engine, Model, Row};
use crate::error::{IntegrationFailure, Result, SamError};
use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, OVector, SVector};
use ode_solvers::dop853::Dop853;
use ode_solvers::dop_shared::{IntegrationError, OutputType};
use ode_solvers::System as OdeSystem;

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
    #[error("must be a positive number, found {value}")]
    NotPositive {
        /// Which setting.
        setting: Setting,
        /// Its value.
        value: f64,
    },
    /// The relative tolerance is outside what DOP853 in double precision can honour.
    #[error(
        "must lie between {RTOL_MIN:.0e} and {RTOL_MAX:.0e}, found {value:e} (below, round-off \
         makes the steps shrink without end; above, the motion is not worth reading)"
    )]
    RtolOutOfRange {
        /// The value given.
        value: f64,
    },
    /// The output interval is longer than the run.
    #[error("is longer than t_end ({dt_s} s > {t_end_s} s)")]
    DtLongerThanEnd {
        /// dt, s.
        dt_s: f64,
        /// t_end, s.
        t_end_s: f64,
    },
    /// The table would have more rows than sam will write.
    #[error("gives more than 10⁸ output rows; use a longer interval")]
    TooManyRows {
        /// t_end / dt.
        rows: f64,
    },
}

impl SettingsError {
    /// The setting at fault.
    pub fn setting(&self) -> Setting {
        match self {
            SettingsError::NotPositive { setting, .. } => *setting,
            SettingsError::RtolOutOfRange { .. } => Setting::Rtol,
            SettingsError::DtLongerThanEnd { .. } | SettingsError::TooManyRows { .. } => {
                Setting::Dt
            }
        }
    }
}

/// The smallest relative tolerance accepted (a few hundred times the unit round-off).
pub const RTOL_MIN: f64 = 1e-14;
/// The largest relative tolerance accepted.
pub const RTOL_MAX: f64 = 1e-2;

/// The most output rows sam will write (t_end / dt).
pub const MAX_ROWS: f64 = 1e8;

impl Integration {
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
        if !(RTOL_MIN..=RTOL_MAX).contains(&self.rtol) {
            return Err(SettingsError::RtolOutOfRange { value: self.rtol });
        }
        if self.dt_s > self.t_end_s {
            return Err(SettingsError::DtLongerThanEnd {
                dt_s: self.dt_s,
                t_end_s: self.t_end_s,
            });
        }
        let rows = self.t_end_s / self.dt_s;
        if rows > MAX_ROWS {
            return Err(SettingsError::TooManyRows { rows });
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
}

struct Adapter<'a, E: Engine + ?Sized> {
    engine: &'a E,
    progress: &'a mut dyn FnMut(f64),
}

impl<E: Engine + ?Sized, D: Dim> OdeSystem<f64, OVector<f64, D>> for Adapter<'_, E>
where
    DefaultAllocator: Allocator<D>,
{
    fn system(&self, _t: f64, y: &OVector<f64, D>, dy: &mut OVector<f64, D>) {
        self.engine.rhs(y.as_slice(), dy.as_mut_slice());
    }

    fn solout(&mut self, t: f64, _y: &OVector<f64, D>, _dy: &OVector<f64, D>) -> bool {
        (self.progress)(t);
        false
    }
}

/// Integrates `engine` from t = 0 to `settings.t_end_s`, reporting the time reached after
/// each step to `progress`.
pub fn integrate<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory> {
    let y0 = engine.initial_state();
    // Small states live on the stack (no allocation in the solver's stages); the method and
    // its results are the same either way.
    macro_rules! by_size {
        ($($dim:literal)*) => {
            match y0.len() {
                $($dim => integrate_state(engine, settings, progress, SVector::<f64, $dim>::from_column_slice(&y0)),)*
                _ => integrate_state(engine, settings, progress, DVector::from_vec(y0)),
            }
        };
    }
    by_size!(4 5 6 7 8 9 10 11 12 13 14 15 16)
}

fn integrate_state<E: Engine + ?Sized, D: Dim>(
    engine: &E,
    settings: &Integration,
    progress: &mut dyn FnMut(f64),
    y0: OVector<f64, D>,
) -> Result<Trajectory>
where
    DefaultAllocator: Allocator<D>,
    OVector<f64, D>: std::ops::Mul<f64, Output = OVector<f64, D>>,
{
    let t_end = settings.t_end_s;
    let dt = settings.dt_s;
    let adapter = Adapter { engine, progress };
    // ode_solvers 0.6.2 returns a wrong value (error ~1e-6 relative, measured on the paper's
    // example) for a grid point that falls exactly on x_end; integrating half an interval
    // past t_end puts every grid point strictly inside a step, where the dense output is
    // accurate (`val_dense_output_meets_tolerance` checks the last row too).
    let x_end = t_end + 0.5 * dt;
    let mut solver = Dop853::from_param(
        adapter,
        0.0,
        x_end,
        dt,
        y0,
        settings.rtol,
        settings.atol,
        0.9,
        0.0,
        0.333,
        6.0,
        x_end,
        0.0,
        u32::MAX,
        u32::MAX, // stiffness test off: a stiff system is slow, not wrong
        OutputType::Dense,
    );
    let stats = solver.integrate().map_err(|e| {
        let (t_s, reason) = match e {
            IntegrationError::MaxNumStepReached { x, n_step } => {
                (x, IntegrationFailure::TooManySteps { steps: n_step })
            }
            IntegrationError::StepSizeUnderflow { x } => (x, IntegrationFailure::StepSizeUnderflow),
            IntegrationError::StiffnessDetected { x } => (x, IntegrationFailure::Stiff),
        };
        SamError::Integration { t_s, reason }
    })?;
    let n_rows = (t_end / dt + 1e-9).floor() as usize + 1;
    let mut rows = Vec::with_capacity(n_rows);
    for (k, (t, y)) in solver.x_out().iter().zip(solver.y_out()).enumerate() {
        if k >= n_rows {
            break;
        }
        // The solver accumulates t by repeated addition; report the exact grid time.
        let t_grid = k as f64 * dt;
        debug_assert!((t - t_grid).abs() < 1e-6 * dt.max(1.0));
        rows.push(engine.observe(t_grid, y.as_slice()));
    }
    Ok(Trajectory {
        model: engine.model(),
        rows,
        evaluations: u64::from(stats.num_eval),
        accepted_steps: u64::from(stats.accepted_steps),
        rejected_steps: u64::from(stats.rejected_steps),
    })
}
