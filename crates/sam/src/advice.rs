//! What to tell after a failed integration, for the method that failed: what made its
//! steps small (the model's fastest time scale, [`crate::time_scales`], against the bound
//! it puts on that method's steps, or accuracy where no mode bounds them) and what to do.
//!
//! The methods differ in what a fast mode does to their steps ([`crate::integrate::Method`]):
//! - DOP853 (explicit) is stable only for steps below 3.5 / λ_fast, whatever the tolerance;
//! - BDF of orders 3–5 is not A-stable: while a lightly damped mode is excited its steps
//!   stay near 1 / λ_fast, as an explicit method's do;
//! - ESDIRK34 and Kvaerno5 are L-stable: no mode bounds their steps, only accuracy does
//!   (a fast mode excited at t = 0 is followed until it decays, a divergence or a nearly
//!   singular mass matrix shrinks the steps without end, tight tolerances).
//!
//! Steps held within a factor [`HELD_BY_MODE`] of the bound are taken as set by the mode;
//! shorter ones as set by accuracy. Each sentence goes on a line of its own, after the
//! integrator's reason ([`crate::error::IntegrationFailure`]).

use crate::error::{IntegrationFailure, SamError};
use crate::integrate::{choose, Integration, Method};
use crate::time_scales::{sig3, TimeScales};

/// Steps whose mean is at least this fraction of the bound a mode puts on them were held
/// there by the mode (DOP853's stiff steps hover about its stability limit).
pub const HELD_BY_MODE: f64 = 0.3;

/// `e` with the advice for the method `settings` runs on a model of time scales `scales`
/// added after its reason, if it is an integration failure; other errors unchanged.
pub fn explained(e: SamError, scales: &TimeScales, settings: &Integration) -> SamError {
    let advice = match &e {
        // Not a matter of steps: the reason says what to check.
        SamError::Integration {
            reason: IntegrationFailure::NotFiniteMotion { .. },
            ..
        } => return e,
        SamError::Integration { reason, .. } => after(reason, scales, settings),
        _ => return e,
    };
    e.with_advice(&advice)
}

/// The advice after `failure` of the method `settings` runs on a model of time scales
/// `scales`, a sentence a line (no final full stop: the caller's text follows).
pub fn after(failure: &IntegrationFailure, scales: &TimeScales, settings: &Integration) -> String {
    let method = choose(settings, scales).method;
    let rate = scales.fastest_rate_1_s();
    if !(rate.is_finite() && rate > 0.0) {
        return format!("The model's {}", scales.reason(settings));
    }
    let mean_step_s = match *failure {
        IntegrationFailure::StepBudgetSpent { mean_step_s, .. }
        | IntegrationFailure::StepsTooSmall { mean_step_s, .. }
        | IntegrationFailure::Stiff { mean_step_s, .. } => Some(mean_step_s),
        _ => None,
    };
    let mut lines = Vec::new();
    match method {
        Method::Dop853 | Method::Auto => {
            lines.push(format!("The model's {}", scales.stability_text(settings)));
            lines.push(format!("Its {}", scales.accuracy_text(settings)));
            let mut held = false;
            if let Some(m) = mean_step_s {
                held = m >= HELD_BY_MODE * scales.explicit_step_limit_s();
                lines.push(if held {
                    format!(
                        "Its steps (mean {} s) were held near that limit by the fastest mode, \
                         not by accuracy",
                        sig3(m)
                    )
                } else {
                    format!(
                        "Its steps (mean {} s) were far below that limit, so accuracy made them \
                         small: an excited fast mode, a divergence, a nearly singular mass \
                         matrix, or tight rtol and atol",
                        sig3(m)
                    )
                });
            }
            if held || scales.is_stiff(settings) {
                lines.push(
                    "The method kvaerno5 (--method kvaerno5), which no mode limits, takes only \
                     the steps accuracy needs"
                        .to_string(),
                );
            }
        }
        Method::Bdf => {
            lines.push(format!("The model's {}", scales.rate_text()));
            lines.push(format!(
                "The method bdf is not A-stable at orders 3 to 5: while a lightly damped mode is \
                 excited its steps stay near 1/rate = {} s, as an explicit method's do",
                sig3(1.0 / rate)
            ));
            match mean_step_s {
                Some(m) if m < HELD_BY_MODE / rate => lines.push(format!(
                    "Its steps (mean {} s) were far below even that, so accuracy made them \
                     small: the motion changes that fast or rtol and atol are tight",
                    sig3(m)
                )),
                Some(_) => lines.push(
                    "Such a mode held its steps: --method kvaerno5, which no mode limits, takes \
                     the steps accuracy needs"
                        .to_string(),
                ),
                None => {}
            }
        }
        Method::Esdirk34 | Method::Kvaerno5 => {
            lines.push(format!("The model's {}", scales.rate_text()));
            let about_steps = mean_step_s.is_some()
                || matches!(
                    failure,
                    IntegrationFailure::StepSizeUnderflow | IntegrationFailure::ErrorTestFailed
                );
            if !about_steps {
                // A divergence or a Newton failure: the reason says what to do.
                lines.push(format!(
                    "The method {method} is L-stable, so no mode limits its steps"
                ));
                if matches!(failure, IntegrationFailure::NewtonFailed) {
                    lines.push(explicit_alternative(scales, settings));
                }
                return lines.join(".\n");
            }
            let mean = mean_step_s.map_or(String::new(), |m| format!(" (mean {} s)", sig3(m)));
            lines.push(format!(
                "The method {method} is L-stable, so no mode limits its steps: accuracy made \
                 them small{mean}"
            ));
            lines.push(
                "Either the motion changes that fast (a fast mode excited at t = 0, followed \
                 until it decays; a divergence; a nearly singular mass matrix) or rtol and atol \
                 are tight"
                    .to_string(),
            );
            lines.push(if scales.is_stiff(settings) {
                "Start the fast coordinates nearer rest, loosen rtol and atol, or soften the \
                 model"
                    .to_string()
            } else {
                explicit_alternative(scales, settings)
            });
        }
    }
    lines.join(".\n")
}

/// Whether DOP853 is a way out for an implicit run that failed: "--method dop853 suits it
/// better" when the model is not stiff and DOP853's steps to t_end fit the budget; when they
/// do not, that DOP853 is no way out either (with its steps), never an absurd alternative.
fn explicit_alternative(scales: &TimeScales, settings: &Integration) -> String {
    let dop853_steps = scales.explicit_steps(settings);
    if dop853_steps > crate::work::MAX_STEPS as f64 {
        format!(
            "DOP853 is no way out: it would take about {} steps to t_end (stable only below {} \
             s), more than the budget of {:.0e}; check the model's masses and stiffnesses for a \
             value many orders of magnitude off, or shorten t_end",
            sig3(dop853_steps),
            sig3(scales.explicit_step_limit_s()),
            crate::work::MAX_STEPS as f64
        )
    } else if scales.is_stiff(settings) {
        format!(
            "The method dop853 (--method dop853) would take about {} steps to t_end",
            sig3(dop853_steps)
        )
    } else {
        format!(
            "The model is not stiff (stability asks DOP853 for {} times the steps its accuracy \
             needs, stiff above {}): --method dop853 suits it better",
            sig3(scales.stiffness_ratio(settings)),
            crate::time_scales::STIFF_RATIO
        )
    }
}
