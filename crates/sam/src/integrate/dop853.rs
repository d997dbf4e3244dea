//! The DOP853 driver: Dormand–Prince 8(5,3) (Hairer, Nørsett & Wanner, "Solving Ordinary
//! Differential Equations I", 2nd ed., II.10) of the `ode_solvers` crate, with error
//! control on every component and its 7th-order dense output placing values on the grid
//! t_k = k·dt.
//!
//! `ode_solvers` keeps every output row of a run in memory and shows nothing between steps
//! but its `solout` callback. So the run is integrated in *windows* of at most
//! [`window_rows`] rows, each a fresh solver started from the state of the previous
//! window's last row (memory stays bounded whatever the number of rows), and each window in
//! *chunks* of [`CHUNK_STEPS`] steps: a chunk ends with the solver's own step limit, after
//! which the solver continues exactly where it stopped (its state, step size and
//! controller are kept), and the rows it produced are handed on at once. Windows and chunks
//! are fixed by the row index and the step count only, so a run is deterministic.
//!
//! The run is bounded: [`super::Control::max_steps`] caps the steps, a run whose steps are
//! so small that it would need more than that is stopped early
//! ([`IntegrationFailure::StepsTooSmall`], projected from the steps taken so far), and a
//! state that is no longer finite ends the run ([`IntegrationFailure::NotFinite`]). DOP853's
//! own stiffness test is off: a stability-limited run that is cheap enough is not stopped.

use super::{Control, Flow, Integration, OnGrid, Stats};
use crate::engine::Engine;
use crate::error::{IntegrationFailure, Quantity, Result, SamError};
use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, OVector, SVector};
use ode_solvers::dop853::Dop853;
use ode_solvers::dop_shared::{IntegrationError, OutputType};
use ode_solvers::System as OdeSystem;
use std::cell::{Cell, RefCell};

/// Steps (accepted and rejected) in one chunk, after which the rows produced so far are
/// handed on and the budget is checked.
pub const CHUNK_STEPS: u32 = 1000;

/// Most output rows one window holds (see [`window_rows`]).
pub const WINDOW_ROWS: usize = 65_536;

/// Steps taken before a run's step size is projected to the end ([`StepsTooSmall`]).
///
/// [`StepsTooSmall`]: IntegrationFailure::StepsTooSmall
pub const PROJECTION_MIN_STEPS: u64 = 20_000;

/// Rows per window for a state of `dim` components: about 8 MB of solver output, between
/// 1000 and [`WINDOW_ROWS`] rows.
pub fn window_rows(dim: usize) -> usize {
    (8_000_000 / (8 * (dim + 1))).clamp(1000, WINDOW_ROWS)
}

struct Adapter<'a, 'c, E: Engine + ?Sized> {
    engine: &'a E,
    control: &'a mut Control<'c>,
    stopped: &'a Cell<bool>,
    /// Right-hand-side evaluations of the whole run.
    evaluations: &'a Cell<u64>,
    /// Accepted steps of the whole run (one `solout` call each).
    accepted: &'a Cell<u64>,
    /// The first evaluation not finite since the last accepted step ([`NonFinite`]).
    non_finite: &'a RefCell<Option<NonFinite>>,
}

/// An evaluation of f(y) whose state or result was not finite: which component, and the
/// state, kept to tell a singular function from a step-size underflow.
#[derive(Debug, Clone)]
struct NonFinite {
    /// Accepted steps before it (it belongs to the step after the last accepted one).
    accepted: u64,
    /// The first component not finite, of y or (at a finite y) of f(y).
    quantity: IntegrationFailure,
    /// The state evaluated.
    state: Vec<f64>,
}

impl NonFinite {
    /// The failure to report for it, and the state as the advice tells it.
    fn failure(&self, t_s: f64, coordinates: usize) -> SamError {
        let n = coordinates;
        let shown = |x: &[f64]| {
            let mut v: Vec<String> = x.iter().take(8).map(|&v| crate::units::num(v, 4)).collect();
            if x.len() > 8 {
                v.push("…".to_string());
            }
            v.join(", ")
        };
        let state = &self.state;
        failure(t_s, self.quantity).with_advice(&format!(
            "At that evaluation q = ({}), q̇ = ({}), ε = ({})",
            shown(state.get(4..4 + n).unwrap_or(&[])),
            shown(state.get(4 + n..4 + 2 * n).unwrap_or(&[])),
            shown(state.get(..4).unwrap_or(&[])),
        ))
    }
}

impl<E: Engine + ?Sized, D: Dim> OdeSystem<f64, OVector<f64, D>> for Adapter<'_, '_, E>
where
    DefaultAllocator: Allocator<D>,
{
    fn system(&self, _t: f64, y: &OVector<f64, D>, dy: &mut OVector<f64, D>) {
        self.evaluations.set(self.evaluations.get() + 1);
        self.engine.rhs(y.as_slice(), dy.as_mut_slice());
        let y = y.as_slice();
        let dy = dy.as_slice();
        let bad_y = y.iter().position(|x| !x.is_finite());
        let bad = bad_y.map(|i| (i, y[i], false)).or_else(|| {
            dy.iter()
                .position(|x| !x.is_finite())
                .map(|i| (i, dy[i], true))
        });
        // The first of the current step: later ones evaluate the NaN it spread.
        let known = self
            .non_finite
            .borrow()
            .as_ref()
            .is_some_and(|b| b.accepted == self.accepted.get());
        if let (Some((i, value, derivative)), false) = (bad, known) {
            let n = coordinates(self.engine);
            *self.non_finite.borrow_mut() = Some(NonFinite {
                accepted: self.accepted.get(),
                quantity: IntegrationFailure::NotFiniteMotion {
                    quantity: Quantity::of(i, n, derivative),
                    nan: value.is_nan(),
                },
                state: y.to_vec(),
            });
        }
    }

    fn solout(&mut self, t: f64, _y: &OVector<f64, D>, _dy: &OVector<f64, D>) -> bool {
        self.accepted.set(self.accepted.get() + 1);
        (self.control.progress)(t);
        if (self.control.stop)() {
            self.stopped.set(true);
            return true;
        }
        false
    }
}

/// The DOP853 driver (see [`super::drive`] for the contract).
pub(crate) fn drive<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
    on_grid: &mut OnGrid<'_>,
) -> Result<Stats> {
    let y0 = engine.initial_state();
    // Small states live on the stack (no allocation in the solver's stages); the method and
    // its results are the same either way.
    macro_rules! by_size {
        ($($dim:literal)*) => {
            match y0.len() {
                $($dim => drive_state(engine, settings, control, on_grid, SVector::<f64, $dim>::from_column_slice(&y0)),)*
                _ => drive_state(engine, settings, control, on_grid, DVector::from_vec(y0)),
            }
        };
    }
    by_size!(4 5 6 7 8 9 10 11 12 13 14 15 16)
}

/// The coordinates n of `engine`'s state (ε1..ε4, q, q̇, and W for the exact model).
fn coordinates<E: Engine + ?Sized>(engine: &E) -> usize {
    let extra = usize::from(engine.model() == crate::engine::Model::Exact);
    engine.dim().saturating_sub(4 + extra) / 2
}

/// Index of the last grid row: t = last·dt ≤ t_end.
pub(crate) fn last_row(settings: &Integration) -> usize {
    (settings.t_end_s / settings.dt_s + 1e-9).floor() as usize
}

/// The run's counts: evaluations and accepted steps counted by the adapter, rejected
/// steps by the windows.
struct Counts {
    evaluations: Cell<u64>,
    accepted: Cell<u64>,
    /// Rejected steps of finished windows.
    rejected: u64,
}

impl Counts {
    /// The statistics of a run that handed on `rows` rows, with `rejected_now` rejected
    /// steps in the current window.
    fn stats(&self, rows: u64, rejected_now: u64) -> Stats {
        Stats {
            rows,
            evaluations: self.evaluations.get(),
            jacobian_evaluations: 0,
            accepted_steps: self.accepted.get(),
            rejected_steps: self.rejected + rejected_now,
            lu_factorizations: 0,
            newton_iterations: 0,
            stopped_at_s: None,
        }
    }
}

fn drive_state<E: Engine + ?Sized, D: Dim>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
    on_grid: &mut OnGrid<'_>,
    y0: OVector<f64, D>,
) -> Result<Stats>
where
    DefaultAllocator: Allocator<D>,
    OVector<f64, D>: std::ops::Mul<f64, Output = OVector<f64, D>>,
{
    let dt = settings.dt_s;
    let last = last_row(settings);
    let window = window_rows(y0.len());
    let budget = control.max_steps;
    // DOP853's own stiffness test is off: it stops any run whose steps are limited by
    // stability rather than accuracy, however cheap the whole run (the exact model of
    // examples/spinning_booms.toml, 24 stability-limited steps per output interval, was
    // stopped at t = 6.4 s of 100 s). What bounds a run is the work estimate before it
    // starts (`crate::work`, from the fastest time scale) and the projected step count
    // against the budget while it runs ([`too_small`]).
    let n_stiff = u32::MAX;
    let counts = Counts {
        evaluations: Cell::new(0),
        accepted: Cell::new(0),
        rejected: 0,
    };
    let mut counts = counts;
    let stopped = Cell::new(false);
    let non_finite = RefCell::new(None::<NonFinite>);
    // A step-size underflow right after an evaluation that was not finite is that
    // evaluation's fault (a NaN error estimate rejects every step).
    let underflow = |t_s: f64| -> SamError {
        match non_finite.borrow().as_ref() {
            Some(bad) if bad.accepted == counts.accepted.get() => {
                bad.failure(t_s, coordinates(engine))
            }
            _ => failure(t_s, IntegrationFailure::StepSizeUnderflow),
        }
    };
    let mut rows = 0_u64;
    let mut y = y0;
    let mut h0 = 0.0; // first step of a window; 0 lets the solver choose
    let mut k0 = 0; // row index at the start of the window
    let mut pace = super::Pace::default();
    loop {
        let k1 = (k0 + window).min(last);
        let t0 = k0 as f64 * dt;
        // ode_solvers 0.6.2 returns a wrong value (error ~1e-6 relative, measured on the
        // paper's example) for a grid point that falls exactly on x_end; integrating half an
        // interval past the window's last row puts every grid point strictly inside a step,
        // where the dense output is accurate (`val_dense_output_meets_tolerance` checks the
        // last row too).
        let x_end = (k1 as f64 + 0.5) * dt;
        let accepted_before = counts.accepted.get();
        let adapter = Adapter {
            engine,
            control: &mut *control,
            stopped: &stopped,
            evaluations: &counts.evaluations,
            accepted: &counts.accepted,
            non_finite: &non_finite,
        };
        let mut solver = Dop853::from_param(
            adapter,
            t0,
            x_end,
            dt,
            y,
            settings.rtol,
            settings.atol,
            0.9,
            0.0,
            0.333,
            6.0,
            x_end - t0,
            h0,
            CHUNK_STEPS,
            n_stiff,
            OutputType::Dense,
        );
        // Rows of this window already handed on (row k0 was, by the previous window).
        let mut seen = usize::from(k0 > 0);
        // Steps of this window's finished chunks.
        let mut window_steps = 0_u64;
        let rejected_now = |window_steps: u64, counts: &Counts| {
            window_steps.saturating_sub(counts.accepted.get() - accepted_before)
        };
        loop {
            let result = solver.integrate();
            if let Err(IntegrationError::MaxNumStepReached { n_step, .. }) = result {
                window_steps += u64::from(n_step);
            }
            // Hand on the rows produced (all whole: the solver pushes a row once it is known).
            let produced = solver.x_out().len().min(k1 - k0 + 1);
            for j in seen..produced {
                let state = solver.y_out()[j].as_slice();
                let t_s = (k0 + j) as f64 * dt;
                if !state.iter().all(|x| x.is_finite()) {
                    return Err(failure(t_s - dt, IntegrationFailure::NotFinite));
                }
                rows += 1;
                if on_grid(k0 + j, t_s, state)? == Flow::Stop {
                    return Ok(counts.stats(rows, rejected_now(window_steps, &counts)));
                }
            }
            seen = seen.max(produced);
            let steps =
                counts.accepted.get() + counts.rejected + rejected_now(window_steps, &counts);
            match result {
                Ok(s) if stopped.get() => {
                    let mut stats = counts.stats(rows, u64::from(s.rejected_steps));
                    stats.stopped_at_s = Some(rows.saturating_sub(1) as f64 * dt);
                    return Ok(stats);
                }
                Ok(s) => {
                    counts.rejected += u64::from(s.rejected_steps);
                    break;
                }
                Err(IntegrationError::MaxNumStepReached { x, .. }) => {
                    if steps >= budget {
                        return Err(failure(
                            x,
                            IntegrationFailure::StepBudgetSpent {
                                steps,
                                dt_s: dt,
                                mean_step_s: x / steps as f64,
                            },
                        ));
                    }
                    if let Some(f) =
                        too_small(steps, x, settings, budget, PROJECTION_MIN_STEPS, &mut pace)
                    {
                        return Err(failure(x, f));
                    }
                }
                Err(IntegrationError::StepSizeUnderflow { x }) => {
                    return Err(underflow(x));
                }
                Err(IntegrationError::StiffnessDetected { x }) => {
                    return Err(failure(
                        x,
                        IntegrationFailure::Stiff {
                            mean_step_s: x / steps.max(1) as f64,
                            dt_s: dt,
                        },
                    ));
                }
            }
        }
        if k1 == last {
            return Ok(counts.stats(rows, 0));
        }
        if seen != k1 - k0 + 1 {
            // The solver ended before its window did: only round-off can do that.
            return Err(underflow((k0 + seen) as f64 * dt));
        }
        // The next window starts from this one's last row, with the mean step so far.
        let accepted_here = (counts.accepted.get() - accepted_before).max(1);
        h0 = (k1 - k0) as f64 * dt / accepted_here as f64;
        y = solver.y_out()[k1 - k0].clone();
        k0 = k1;
    }
}

/// A run that, at its recent pace ([`super::Pace`], which this records), would need more
/// than `budget` steps to reach t_end; not judged before `min_steps` steps
/// ([`PROJECTION_MIN_STEPS`] for DOP853).
pub(super) fn too_small(
    steps: u64,
    t_s: f64,
    settings: &Integration,
    budget: u64,
    min_steps: u64,
    pace: &mut super::Pace,
) -> Option<IntegrationFailure> {
    if budget == u64::MAX {
        return None;
    }
    pace.record(t_s, steps);
    if steps < min_steps {
        return None;
    }
    let projected = pace.projected(t_s, steps, settings.t_end_s);
    (projected > budget as f64).then(|| IntegrationFailure::StepsTooSmall {
        mean_step_s: t_s / steps as f64,
        dt_s: settings.dt_s,
        projected_steps: projected,
        budget,
    })
}

fn failure(t_s: f64, reason: IntegrationFailure) -> SamError {
    SamError::Integration {
        t_s: t_s.max(0.0),
        reason,
        context: Box::default(),
    }
}
