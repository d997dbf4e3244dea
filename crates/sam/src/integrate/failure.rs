//! Why an integration stopped: the typed reasons of [`crate::SamError::Integration`],
//! each saying what made the steps small and what to do.

use std::fmt;

/// Why the integrator stopped. Each message says what made the steps small and what to
/// do; [`crate::SamError::Integration`]'s `advice` may add the model's time scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegrationFailure {
    /// The step budget ran out.
    StepBudgetSpent {
        /// Steps taken (accepted and rejected).
        steps: u64,
        /// Their mean length, s.
        mean_step_s: f64,
        /// The output interval, s.
        dt_s: f64,
    },
    /// At the pace so far the run would need more steps than its budget.
    StepsTooSmall {
        /// Mean step so far, s.
        mean_step_s: f64,
        /// The output interval, s.
        dt_s: f64,
        /// Steps the whole run would take at that pace.
        projected_steps: f64,
        /// The budget.
        budget: u64,
    },
    /// The step size fell below round-off.
    StepSizeUnderflow,
    /// DOP853's stiffness test fired: the steps are limited by stability, not accuracy.
    Stiff {
        /// Mean step so far, s.
        mean_step_s: f64,
        /// The output interval, s.
        dt_s: f64,
    },
    /// The state is no longer finite: the motion diverged (or overflowed).
    NotFinite,
    /// An evaluation of the equations gave a value that is not finite (NaN or infinite)
    /// in the last accepted step: a function of q singular where the motion went, though
    /// finite at q = 0. Reported instead of the step-size underflow that follows (the
    /// error estimate of such a step is NaN, so every step is rejected).
    NotFiniteMotion {
        /// The quantity that first was not finite.
        quantity: Quantity,
        /// Whether it was NaN (else infinite).
        nan: bool,
    },
    /// The implicit method's (BDF's, ESDIRK34's or Kvaerno5's) Newton iterations kept
    /// failing to converge, even at small steps.
    NewtonFailed,
    /// The implicit method's local error test kept failing within one step.
    ErrorTestFailed,
    /// The implicit solver failed otherwise (its message follows as advice).
    ImplicitSolver,
}

/// A component of the state y = (ε1..ε4, q, q̇, W) or of its derivative f(y), as a
/// message names it (the coordinates q_1…q_n by index; the run names them after).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// ε_i of the state (1-based).
    Eps(usize),
    /// q_r of the state (1-based).
    Q(usize),
    /// q̇_r of the state (1-based).
    QDot(usize),
    /// dε_i/dt of an evaluation at a finite state (1-based): ω was not finite.
    EpsRate(usize),
    /// q̈_r of an evaluation at a finite state (1-based).
    QDdot(usize),
    /// Another component (the exact model's dissipated work W, or its power).
    Other,
}

impl Quantity {
    /// The quantity of component `i` of a state of `n` coordinates (`derivative`: of f(y)
    /// at a finite y, else of y).
    pub fn of(i: usize, n: usize, derivative: bool) -> Quantity {
        match (i, derivative) {
            (0..=3, false) => Quantity::Eps(i + 1),
            (0..=3, true) => Quantity::EpsRate(i + 1),
            _ if i < 4 + n && !derivative => Quantity::Q(i - 3),
            _ if i < 4 + n => Quantity::QDot(i - 3),
            _ if i < 4 + 2 * n && !derivative => Quantity::QDot(i - 3 - n),
            _ if i < 4 + 2 * n => Quantity::QDdot(i - 3 - n),
            _ => Quantity::Other,
        }
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Quantity::Eps(i) => write!(f, "the Euler parameter ε{i}"),
            Quantity::Q(r) => write!(f, "the coordinate q_{r}"),
            Quantity::QDot(r) => write!(f, "the rate q̇_{r}"),
            Quantity::EpsRate(i) => write!(f, "dε{i}/dt (the angular velocity ω)"),
            Quantity::QDdot(r) => write!(f, "the acceleration q̈_{r}"),
            Quantity::Other => write!(f, "the dissipated work"),
        }
    }
}

impl fmt::Display for IntegrationFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrationFailure::StepBudgetSpent {
                steps,
                mean_step_s,
                dt_s,
            } => write!(
                f,
                "the step budget of {steps} steps is spent; the steps average {mean_step_s:.3e} s \
                 against an output interval of {dt_s} s; a larger dt does not help (the steps \
                 are set by the model and the tolerances, not by dt).\nShorten t_end, loosen \
                 rtol, change the method or the model as said below, or insist with --force"
            ),
            IntegrationFailure::StepsTooSmall {
                mean_step_s,
                dt_s,
                projected_steps,
                budget,
            } => write!(
                f,
                "at its pace so far (mean step {mean_step_s:.3e} s, output interval {dt_s} s) \
                 the run would need about {projected_steps:.3e} steps to reach t_end, more than \
                 the budget of {budget:.3e}; a larger dt does not help (the steps are set by \
                 the model and the tolerances, not by dt).\nShorten t_end, loosen rtol, change \
                 the method or the model as said below, or insist with --force",
                budget = *budget as f64
            ),
            IntegrationFailure::StepSizeUnderflow => write!(
                f,
                "the step size fell below round-off; the motion may be singular (e.g. Ĩ + A_r q_r \
                 no longer invertible) or the tolerances too tight"
            ),
            IntegrationFailure::Stiff { mean_step_s, dt_s } => write!(
                f,
                "the equations are stiff: DOP853's steps (mean {mean_step_s:.3e} s, output \
                 interval {dt_s} s) are limited by stability, not accuracy, so it would need far \
                 more steps than the motion's accuracy requires; a larger dt does not help. \
                 Soften the stiffest spring or damper, give the lightest body more mass, or \
                 insist with --force"
            ),
            IntegrationFailure::NotFinite => write!(
                f,
                "the state is no longer finite: the motion diverged (an unstable spring, e.g. \
                 a negative stiffness, grows without bound) or overflowed; the last row written \
                 is the last finite one"
            ),
            IntegrationFailure::NotFiniteMotion { quantity, nan } => {
                let value = if *nan { "NaN" } else { "infinite" };
                let derivative = matches!(quantity, Quantity::EpsRate(_) | Quantity::QDdot(_));
                if derivative {
                    write!(
                        f,
                        "the motion became non-finite: evaluating the equations of motion at a \
                         finite state gave {quantity} = {value}"
                    )?;
                } else {
                    write!(f, "the motion became non-finite: {quantity} became {value}")?;
                }
                write!(
                    f,
                    " (the step size then fell below round-off, every step being rejected); \
                     the last row written is the last finite one.\nCheck the functions of q \
                     (positions, orientations, potential, dissipation) for one that is finite \
                     at q = 0 but singular where the motion went (1/(1 - x), sqrt(1 - x), \
                     ln(x), …), a mass matrix that becomes singular there, or a value many \
                     orders of magnitude off"
                )
            }
            IntegrationFailure::NewtonFailed => write!(
                f,
                "the implicit method's Newton iterations kept failing to converge, even at \
                 small steps; the motion may be singular (e.g. Ĩ + A_r q_r no longer \
                 invertible) or change too fast for its Jacobian"
            ),
            IntegrationFailure::ErrorTestFailed => write!(
                f,
                "the implicit method's error test kept failing within one step; the motion may \
                 be singular or the tolerances too tight for a method of order 5 at most: \
                 loosen rtol"
            ),
            IntegrationFailure::ImplicitSolver => write!(f, "the implicit solver failed"),
        }
    }
}
