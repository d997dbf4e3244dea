//! The implicit drivers, both of the `diffsol` crate with Newton iterations on their
//! implicit stage equations:
//!
//! - BDF: variable-order (1–5), variable-step backward differentiation formulas (Byrne &
//!   Hindmarsh's quasi-constant-step form, as in CVODE and SciPy's BDF);
//! - ESDIRK34: a four-stage singly diagonally implicit Runge–Kutta method (explicit first
//!   stage) of order 3 with an embedded order-4 error estimate, A- and L-stable;
//! - Kvaerno5: Kværnø's seven-stage ESDIRK of order 5 with an embedded order-4 solution,
//!   A- and L-stable, stiffly accurate ([`super::kvaerno5`]), in diffsol's SDIRK driver.
//!
//! An explicit method such as DOP853 must keep h·λ_fast inside its small stability domain
//! ([`crate::time_scales`]), so a stiff boom forces it into steps far shorter than the
//! output can show; the implicit methods take the steps that accuracy needs, BDF as long
//! as the fast modes are damped well enough to lie in its stability sector (orders 3–5 are
//! not A-stable), ESDIRK34 whatever their damping ([`super::method`]). The price is a
//! linear solve per Newton iteration with the iteration matrix I − hγJ, refactored only
//! when the step changes enough or Newton converges slowly.
//!
//! - Jacobian: J = ∂f/∂y by dual numbers through sam's own right-hand side
//!   ([`Engine::jacobian_times`], forward-mode AD, exact to round-off): diffsol assembles
//!   the dense J from `dim` such products, as seldom as its update heuristics allow.
//! - Linear algebra: dense faer matrices; the iteration matrix reduced to the n + 4 (exact
//!   model: n + 5) unknowns left when q' = q̇ is eliminated, and factored by partial-pivoting LU
//!   ([`super::newton`]).
//! - Error control: the same rtol and atol as DOP853 on every component (tightened by a
//!   factor per method, [`tolerances`]), weighted RMS norm of the method's local error
//!   estimate; for the ESDIRKs diffsol filters the estimate through the Newton matrix,
//!   (I − hγJ)⁻¹·err, so that stiff, barely excited modes do not shrink the steps.
//! - Output: each step's interpolating polynomial gives the state at the grid times
//!   t_k = k·dt inside the step; the run stops exactly on the last row
//!   (`set_stop_time`), so the last row is a step end, not an extrapolation.
//!
//! The run honours [`Control`]: progress after every step; `stop` polled after every step
//! and inside each one, by every right-hand side, Jacobian product, factorization and linear
//! solve (a stopped run's evaluations fail at once, and the step with them, so a signal acts
//! within one evaluation, not after a whole step with its Jacobian and LU); and the step budget `max_steps` (accepted + rejected steps, rejected = error-test and
//! Newton failures), with DOP853's projection ([`IntegrationFailure::StepsTooSmall`]) made
//! from the pace after the start, from 200,000 steps on ([`projection_min_steps`]: a stiff
//! start is a transient for an implicit method).

use super::newton::SecondOrderLu;
use super::{Control, Flow, Integration, OnGrid, Stats};
use crate::engine::Engine;
use crate::error::{IntegrationFailure, Result, SamError};
use diffsol::error::{DiffsolError, OdeSolverError};
use diffsol::{
    Bdf, FaerMat, FaerVec, OdeBuilder, OdeEquations, OdeSolverMethod, OdeSolverStopReason, Op,
    Sdirk, Tableau, Vector,
};
use std::cell::Cell;

/// The dense matrix type of the BDF iteration.
type Mat = FaerMat<f64>;

/// The tolerances diffsol is given for the rtol and atol asked for: both times the
/// method's factor ([`Implicit::tolerance_factor`]), rtol no lower than
/// [`super::RTOL_MIN`].
///
/// All three methods control the local error of each step against rtol and atol, but not
/// equally tightly: DOP853's estimate is conservative (its grid values on the paper's
/// example over 2000 s are off by 3·10⁻³ rtol·max α), BDF's is not, and the implicit
/// methods' lower orders accumulate phase error over many periods (BDF: off by 800
/// rtol·max α at the same rtol). With the tolerances a thousand times tighter BDF is off by
/// about 2 rtol·max α there (at rtol 1e-6; 4.5 at 1e-8); ESDIRK34, of order 3, was off by
/// 17 rtol·max α at a thousand times (rtol 1e-7) and needs ten thousand. Kvaerno5, of
/// order 5, needs a hundred: on the 50-element boom of `examples/large_boom.toml` over 100 s
/// at rtol 1e-6, atol 1e-8, α is within 3.9·10⁻⁸° of DOP853 at rtol 1e-12 with the factor
/// 1e-3 (2,367 steps), 3.2·10⁻⁷° with 1e-2 (1,492 steps) and 5.4·10⁻⁷° with 1e-1 (885); the
/// paper's example meets the contract below with 1e-2 and 1e-1. Then all meet the same
/// contract in practice: the values on the grid meet the tolerance asked for to within a
/// small factor (`val_bdf`).
fn tolerances(settings: &Integration, method: Implicit) -> (f64, f64) {
    let factor = method.tolerance_factor();
    (
        (settings.rtol * factor).max(super::RTOL_MIN),
        settings.atol * factor,
    )
}

/// Most steps between Jacobian evaluations (diffsol's default is 50). sam's J changes
/// slowly: the linear model's q̈ is linear in q and q̇ with coefficients that follow the
/// attitude, so a Jacobian serves many steps, and Newton's convergence test asks for a new
/// one when it does not (measured on a 50-element boom over 2 s: 20 Jacobians at 50
/// steps, 1 at 1000, with 6% more right-hand-side evaluations and the same steps).
const JACOBIAN_AFTER_STEPS: usize = 1000;

/// Most steps between LU factorizations of the iteration matrix while h changes by less
/// than diffsol's threshold (30%; diffsol's default is 20 steps): on the same boom 54 LU
/// factorizations at 20 steps, 9 at 200.
const LU_AFTER_STEPS: usize = 200;

/// Which implicit method [`drive`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Implicit {
    /// diffsol's BDF.
    Bdf,
    /// diffsol's ESDIRK34.
    Esdirk34,
    /// Kværnø's ESDIRK 5(4) ([`super::kvaerno5`]) in diffsol's SDIRK driver.
    Kvaerno5,
}

impl Implicit {
    /// How much tighter than asked diffsol's tolerances are ([`tolerances`]).
    fn tolerance_factor(self) -> f64 {
        match self {
            Implicit::Bdf => 1e-3,
            Implicit::Esdirk34 => 1e-4,
            Implicit::Kvaerno5 => 1e-2,
        }
    }
}

/// The implicit driver (see [`super::drive`] for the contract).
pub(crate) fn drive<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
    on_grid: &mut OnGrid<'_>,
    method: Implicit,
) -> Result<Stats> {
    drive_with(engine, settings, control, on_grid, method, false)
}

/// [`drive`], with the Newton matrix always factored by the dense LU when `dense_only`
/// (the structured factor otherwise decides, [`super::structured_lu`]).
pub(crate) fn drive_with<E: Engine + ?Sized>(
    engine: &E,
    settings: &Integration,
    control: &mut Control<'_>,
    on_grid: &mut OnGrid<'_>,
    method: Implicit,
    dense_only: bool,
) -> Result<Stats> {
    let last = super::dop853::last_row(settings);
    let y0 = engine.initial_state();
    let dim = y0.len();
    let evaluations = Cell::new(0_u64);
    // Polled by every right-hand side, Jacobian product, factorization and solve, so that a
    // stop acts within one of them, not after a whole step (seconds on a large model).
    let stop = control.stop;
    // Row 0 is the initial state itself.
    let stats = Stats {
        rows: 1,
        ..Stats::default()
    };
    if on_grid(0, 0.0, &y0)? == Flow::Stop || last == 0 {
        return Ok(stats);
    }

    let (rtol, atol) = tolerances(settings, method);
    let problem = OdeBuilder::<Mat>::new()
        .rtol(rtol)
        .atol([atol])
        .rhs_implicit(
            |y: &[f64], _p: &[f64], _t: f64, dy: &mut [f64]| {
                if stop() {
                    // A failed evaluation: the Newton iteration fails at once.
                    dy.fill(f64::NAN);
                    return;
                }
                evaluations.set(evaluations.get() + 1);
                engine.rhs(y, dy);
            },
            |y: &[f64], _p: &[f64], _t: f64, v: &[f64], jv: &mut [f64]| {
                if stop() {
                    jv.fill(f64::NAN);
                    return;
                }
                engine.jacobian_times(y, v, jv);
            },
        )
        .init(
            |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&y0),
            dim,
        )
        .build()
        .map_err(|e| failure(0.0, &e))?;
    let mut problem = problem;
    problem.ode_options.update_rhs_jacobian_after_steps = JACOBIAN_AFTER_STEPS;
    problem.ode_options.update_jacobian_after_steps = LU_AFTER_STEPS;
    let jacobians = || problem.eqn.rhs().statistics().number_of_matrix_evals as u64;
    let count = Counters {
        evaluations: &evaluations,
        jacobians: &jacobians,
    };
    let solver = || SecondOrderLu::stopped_by(stop).dense_only(dense_only);
    match method {
        Implicit::Esdirk34 | Implicit::Kvaerno5 => {
            let tableau = if method == Implicit::Kvaerno5 {
                super::kvaerno5::tableau()
            } else {
                Tableau::esdirk34()
            };
            let state = problem.rk_state(&tableau).map_err(|e| failure(0.0, &e))?;
            let mut solver: Sdirk<'_, _, SecondOrderLu<'_>> =
                Sdirk::new(&problem, state, tableau, solver()).map_err(|e| failure(0.0, &e))?;
            // sam's own budget (Control::max_steps) bounds the run, not diffsol's.
            solver.config_mut().maximum_number_timesteps = usize::MAX;
            step_through(solver, settings, control, on_grid, &count, stats)
        }
        Implicit::Bdf => {
            let state = problem
                .bdf_state::<SecondOrderLu>()
                .map_err(|e| failure(0.0, &e))?;
            let mut solver: Bdf<'_, _, SecondOrderLu<'_>> =
                Bdf::new(&problem, state, solver()).map_err(|e| failure(0.0, &e))?;
            // sam's own budget (Control::max_steps) bounds the run, not diffsol's default of 5000.
            solver.config_mut().maximum_number_timesteps = usize::MAX;
            step_through(solver, settings, control, on_grid, &count, stats)
        }
    }
}

/// Where a run's evaluations are counted: right-hand sides by sam, Jacobians by diffsol.
struct Counters<'c> {
    evaluations: &'c Cell<u64>,
    jacobians: &'c dyn Fn() -> u64,
}

/// Steps `solver` to the last grid row, handing on every row (see [`drive`]).
fn step_through<'a, Eqn, S>(
    mut solver: S,
    settings: &Integration,
    control: &mut Control<'_>,
    on_grid: &mut OnGrid<'_>,
    count: &Counters<'_>,
    mut stats: Stats,
) -> Result<Stats>
where
    Eqn: OdeEquations<T = f64, V = FaerVec<f64>, M = Mat, C = diffsol::FaerContext> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let dt = settings.dt_s;
    let last = super::dop853::last_row(settings);
    let t_last = last as f64 * dt;
    solver.set_stop_time(t_last).map_err(|e| failure(0.0, &e))?;
    let dim = solver.state().y.len();
    let mut y_k = FaerVec::zeros(dim, Default::default());
    let mut buffer = vec![0.0; dim];
    let mut k = 1_usize;
    let mut pace = super::Pace::default();
    let counts = |solver: &S, stats: &mut Stats| {
        let s = solver.get_statistics();
        stats.accepted_steps = s.number_of_steps as u64;
        stats.rejected_steps =
            (s.number_of_error_test_failures + s.number_of_nonlinear_solver_fails) as u64;
        stats.evaluations = count.evaluations.get();
        stats.jacobian_evaluations = (count.jacobians)();
        stats.lu_factorizations = s.number_of_linear_solver_setups as u64;
        stats.newton_iterations = s.number_of_nonlinear_solver_iterations as u64;
    };
    loop {
        let t_before = solver.state().t;
        let reason = match solver.step() {
            Ok(reason) => reason,
            // The step failed because the stop flag refused its evaluations and solves.
            Err(_) if (control.stop)() => {
                stats.stopped_at_s = Some((k - 1) as f64 * dt);
                return Ok(stats);
            }
            Err(e) => return Err(failure(t_before, &e)),
        };
        counts(&solver, &mut stats);
        let t = solver.state().t;
        // Every grid time reached by this step, from its interpolating polynomial.
        while k <= last
            && (k as f64 * dt <= t || matches!(reason, OdeSolverStopReason::TstopReached))
        {
            let t_k = k as f64 * dt;
            solver
                .interpolate_inplace(t_k.min(t), &mut y_k)
                .map_err(|e| failure(t, &e))?;
            for (i, b) in buffer.iter_mut().enumerate() {
                *b = y_k[i];
            }
            if !buffer.iter().all(|x| x.is_finite()) {
                return Err(plain(t_k, IntegrationFailure::NotFinite));
            }
            stats.rows += 1;
            if on_grid(k, t_k, &buffer)? == Flow::Stop {
                return Ok(stats);
            }
            k += 1;
        }
        if k > last {
            return Ok(stats);
        }
        (control.progress)(t);
        if (control.stop)() {
            stats.stopped_at_s = Some((k - 1) as f64 * dt);
            return Ok(stats);
        }
        let steps = stats.accepted_steps + stats.rejected_steps;
        if steps >= control.max_steps {
            return Err(plain(
                t,
                IntegrationFailure::StepBudgetSpent {
                    steps,
                    dt_s: dt,
                    mean_step_s: t / steps as f64,
                },
            ));
        }
        let min_steps = projection_min_steps(control.max_steps);
        if let Some(f) =
            super::dop853::too_small(steps, t, settings, control.max_steps, min_steps, &mut pace)
        {
            return Err(plain(t, f));
        }
    }
}

/// Steps an implicit run takes before its pace is projected to t_end
/// ([`IntegrationFailure::StepsTooSmall`]): [`super::IMPLICIT_PROJECTION_MIN_STEPS`] (a
/// smaller budget, a five-hundredth of it), not DOP853's
/// [`super::dop853::PROJECTION_MIN_STEPS`]. An explicit method's pace is set by the fastest
/// mode from the first step to the last; an implicit one's is not: while a stiff mode
/// excited at t = 0 decays, its steps resolve it, and then grow by orders of magnitude. On
/// the paper's example with a spring of 5e16 N/m (3.1e7 rad/s) Kvaerno5 takes 37,500 steps
/// in the first millisecond and then about 30 a second (measured). The projection takes the
/// pace over the later half of the time reached ([`super::Pace`]), so such a start counts
/// only while it lasts.
fn projection_min_steps(budget: u64) -> u64 {
    (budget / 500).clamp(
        super::dop853::PROJECTION_MIN_STEPS,
        super::IMPLICIT_PROJECTION_MIN_STEPS,
    )
}

/// A failure of an implicit solver at `t_s`, in sam's terms where there are some.
fn failure(t_s: f64, e: &DiffsolError) -> SamError {
    match e {
        DiffsolError::OdeSolverError(OdeSolverError::StepSizeTooSmall { time }) => {
            plain(*time, IntegrationFailure::StepSizeUnderflow)
        }
        DiffsolError::OdeSolverError(OdeSolverError::TooManyNonlinearSolverFailures {
            time,
            ..
        }) => plain(*time, IntegrationFailure::NewtonFailed),
        DiffsolError::OdeSolverError(OdeSolverError::TooManyErrorTestFailures { time, .. }) => {
            plain(*time, IntegrationFailure::ErrorTestFailed)
        }
        other => plain(t_s, IntegrationFailure::ImplicitSolver).with_advice(&other.to_string()),
    }
}

fn plain(t_s: f64, reason: IntegrationFailure) -> SamError {
    SamError::Integration {
        t_s: t_s.max(0.0),
        reason,
        context: Box::default(),
    }
}
