//! The model's fastest time scale at q = 0, the rate its motion must be followed at, and
//! whether the gap between the two makes the problem stiff for an explicit method.
//!
//! About q = q̇ = 0 the internal equations are U q̈ + C q̇ + K q = (spin terms), with U of
//! (49), K = Ṽ_{,rs} and C = −D̃_{r,ṡ} ([`crate::model::Tilde`]). Their fastest rates are
//!
//! - the highest natural frequency ω_max: the largest √|λ| of the generalized eigenproblem
//!   K v = λ U v (a negative λ is a static instability growing at √|λ|);
//! - the fastest damping rate σ_max: the largest |σ| of C v = σ U v (an overdamped mode
//!   decays at up to this rate);
//! - the spin rate |ω(0)|, which shifts every frequency seen in the body frame by up to
//!   itself (gyroscopic coupling).
//!
//! The fastest rate is λ_fast = max(ω_max + |ω(0)|, σ_max). An explicit method is stable
//! only while h·λ_fast stays inside its stability domain; for DOP853 that domain reaches
//! about [`DOP853_STABILITY_RADIUS`] = 3.5 along the imaginary axis (undamped oscillation)
//! and somewhat further along the negative real axis (Hairer & Wanner, "Solving ODEs II",
//! IV.2, the stability domains of the Dormand–Prince pairs). So DOP853 cannot step longer
//! than h_stab = 3.5 / λ_fast, whatever accuracy is asked for.
//!
//! The motion itself needs following at the *follow rate* ω_f: the spin |ω(0)|, which every
//! torque-free body turns at, and, if the coordinates start deflected or moving, the
//! frequency of that initial shape (its Rayleigh quotient √(qᵀKq / qᵀUq) for q(0) and for
//! q̇(0): a mode started at t = 0 is followed until it decays). A fast mode that nothing
//! but the spin excites stays far below the tolerances and need not be followed. DOP853's
//! accuracy alone asks for steps of about h_acc = [`DOP853_ACCURACY_STEP`] · rtol^(1/8) / ω_f
//! (an order-8 method: the error per step grows like h⁸; at most t_end), the constant
//! measured on `examples/nutation_damper.toml` (rtol 1e-9, atol 1e-11, ω_f = 1.005 rad/s:
//! 125,000 steps over 20,000 s, h = 0.160 s).
//!
//! The model is stiff when stability forces DOP853 into more than [`STIFF_RATIO`] = 100 times
//! the steps accuracy needs (h_acc / h_stab > 100): the steps are spent keeping a mode stable
//! that the motion does not even show, and an implicit method, whose step is limited by
//! accuracy only, is the better choice: `integration.method = "auto"` then picks Kvaerno5.
//! Below that, DOP853 is the faster: a Kvaerno5 step costs tens of DOP853 steps (its
//! Newton iterations, Jacobians and LU), and on the paper's example Kvaerno5 takes about 4
//! times DOP853's steps at the same rtol (measured: 496,000 against 125,000 over 20,000 s).
//! The rule looks at the model, the tolerances and t_end, never at the output interval dt:
//! the dense output places rows anywhere inside a step, so dt changes no step.
//!
//! ω_max and σ_max come from a Cholesky factor U = L Lᵀ and the symmetric matrices
//! L⁻¹ K L⁻ᵀ, L⁻¹ C L⁻ᵀ, never formed: their extreme eigenvalues are found by Lanczos
//! iteration with full reorthogonalization over at most [`LANCZOS_STEPS`] steps (exact when
//! n ≤ that number; for larger n the extreme Ritz values, which converge first, to about
//! three digits).

use crate::integrate::Integration;
use crate::model::System;
use nalgebra::{Cholesky, DMatrix, DVector, Dyn, SymmetricEigen};
use std::f64::consts::PI;

/// |h λ| up to which DOP853 is stable for an undamped oscillation (about 3.5).
pub const DOP853_STABILITY_RADIUS: f64 = 3.5;

/// DOP853's accuracy-limited step is about this times rtol^(1/8) / ω_f (measured on the
/// paper's example: 0.160 s at rtol 1e-9, ω_f = 1.005 rad/s).
pub const DOP853_ACCURACY_STEP: f64 = 2.14;

/// Kvaerno5's accuracy-limited step is about this times (rtol/100)^(1/5) / ω_f: its
/// tolerances are tightened a hundred times (`integrate::bdf`), and its error per step
/// grows like h⁵. The largest of the constants measured (the paper's example at rtol 1e-9:
/// 496,000 steps over 20,000 s, 6.4, and 52,747 over 2000 s, 6.0; with a spring of 5e16 N/m,
/// 45,521 steps over 200 s, of which about 37,500 in the first millisecond, then 4.0;
/// `examples/large_boom.toml`, 1,492 steps over 100 s at rtol 1e-6: 1.3), so that the
/// estimate is about the fewest steps.
pub const KVAERNO5_ACCURACY_STEP: f64 = 6.4;

/// Stability forcing DOP853 into more than this many times the steps accuracy needs makes a
/// model stiff.
pub const STIFF_RATIO: f64 = 100.0;

/// Most Lanczos steps taken for the extreme eigenvalues.
pub const LANCZOS_STEPS: usize = 60;

/// The fastest rates of a system at q = 0, and the rate its motion is followed at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeScales {
    /// Highest natural frequency of K v = ω² U v, rad/s (0 for a rigid system).
    pub fastest_mode_rad_s: f64,
    /// Fastest damping rate of C v = σ U v, 1/s.
    pub fastest_damping_1_s: f64,
    /// |ω(0)|, rad/s.
    pub spin_rad_s: f64,
    /// The frequency of the initial internal motion: the larger of the Rayleigh quotients
    /// √|qᵀKq / qᵀUq| of q(0) and of q̇(0), rad/s (0 when the coordinates start at rest at
    /// q = 0).
    pub initial_motion_rad_s: f64,
}

impl TimeScales {
    /// The time scales of `system` from its U, Ṽ_{,rs} and D̃_{r,ṡ} at q = 0, ω(0) and the
    /// initial q, q̇.
    pub fn of(system: &System) -> TimeScales {
        let t = system.tilde();
        let spin_rad_s = system.omega0_rad_s().norm();
        let k = symmetric_part(&t.forces.v_rs);
        let initial_motion_rad_s = [system.q0(), system.q0_dot()]
            .iter()
            .map(|q| rayleigh_rate(&k, &t.u, q))
            .fold(0.0, f64::max);
        let Some(chol) = t.u.clone().cholesky() else {
            // U is checked positive definite at load; without a factor there is no internal
            // time scale to report.
            return TimeScales {
                fastest_mode_rad_s: 0.0,
                fastest_damping_1_s: 0.0,
                spin_rad_s,
                initial_motion_rad_s,
            };
        };
        let c = -symmetric_part(&t.forces.d_rsdot);
        TimeScales {
            fastest_mode_rad_s: extreme_generalized(&k, &chol).sqrt(),
            fastest_damping_1_s: extreme_generalized(&c, &chol),
            spin_rad_s,
            initial_motion_rad_s,
        }
    }

    /// Which of the internal rates is not a finite number (overflows double precision),
    /// if any: "damping" (C v = σ U v) or "mode" (K v = ω² U v).
    pub fn overflow(&self) -> Option<&'static str> {
        if !self.fastest_damping_1_s.is_finite() {
            Some("damping")
        } else if !self.fastest_mode_rad_s.is_finite() {
            Some("mode")
        } else {
            None
        }
    }

    /// λ_fast = max(ω_max + |ω(0)|, σ_max), 1/s.
    pub fn fastest_rate_1_s(&self) -> f64 {
        (self.fastest_mode_rad_s + self.spin_rad_s).max(self.fastest_damping_1_s)
    }

    /// The period of the fastest rate, 2π / λ_fast, s (infinite for a rigid, still body).
    pub fn fastest_period_s(&self) -> f64 {
        2.0 * PI / self.fastest_rate_1_s()
    }

    /// The longest step DOP853 can take stably, 3.5 / λ_fast, s.
    pub fn explicit_step_limit_s(&self) -> f64 {
        DOP853_STABILITY_RADIUS / self.fastest_rate_1_s()
    }

    /// DOP853 steps that stability alone forces into one output interval of `dt_s`.
    pub fn explicit_steps_per_output(&self, dt_s: f64) -> f64 {
        dt_s / self.explicit_step_limit_s()
    }

    /// The follow rate ω_f: the larger of the spin and the initial internal motion, rad/s.
    pub fn follow_rate_rad_s(&self) -> f64 {
        self.spin_rad_s.max(self.initial_motion_rad_s)
    }

    /// The step DOP853's accuracy alone asks for at `settings`' rtol, about
    /// [`DOP853_ACCURACY_STEP`] · rtol^(1/8) / ω_f, at most t_end, s.
    pub fn explicit_accuracy_step_s(&self, settings: &Integration) -> f64 {
        accuracy_step(
            DOP853_ACCURACY_STEP * settings.rtol.powf(1.0 / 8.0),
            self.follow_rate_rad_s(),
            settings.t_end_s,
        )
    }

    /// The step Kvaerno5's accuracy asks for at `settings`' rtol, about
    /// [`KVAERNO5_ACCURACY_STEP`] · (rtol/100)^(1/5) / ω_f, at most t_end, s.
    pub fn implicit_accuracy_step_s(&self, settings: &Integration) -> f64 {
        accuracy_step(
            KVAERNO5_ACCURACY_STEP * (settings.rtol * 1e-2).powf(0.2),
            self.follow_rate_rad_s(),
            settings.t_end_s,
        )
    }

    /// How many times the steps accuracy needs stability forces on DOP853: h_acc / h_stab
    /// (0 when nothing turns or moves at t = 0: the motion stays at rest, and no method
    /// takes more than a few steps).
    pub fn stiffness_ratio(&self, settings: &Integration) -> f64 {
        if self.follow_rate_rad_s() == 0.0 {
            return 0.0;
        }
        let r = self.explicit_accuracy_step_s(settings) / self.explicit_step_limit_s();
        if r.is_finite() {
            r
        } else {
            0.0
        }
    }

    /// Whether the model is stiff at `settings`' tolerances and t_end (stability forcing
    /// DOP853 into more than [`STIFF_RATIO`] times the steps accuracy needs).
    pub fn is_stiff(&self, settings: &Integration) -> bool {
        self.stiffness_ratio(settings) > STIFF_RATIO
    }

    /// About how many steps DOP853 takes to t_end: stability's or accuracy's, whichever
    /// asks for more.
    pub fn explicit_steps(&self, settings: &Integration) -> f64 {
        let h = self
            .explicit_step_limit_s()
            .min(self.explicit_accuracy_step_s(settings));
        finite_or_zero(settings.t_end_s / h)
    }

    /// About the fewest steps an L-stable method (Kvaerno5; ESDIRK34 takes more) takes to
    /// t_end: accuracy's, which no mode bounds.
    pub fn implicit_steps(&self, settings: &Integration) -> f64 {
        finite_or_zero(settings.t_end_s / self.implicit_accuracy_step_s(settings))
    }

    /// One line saying the fastest time scale and what it costs DOP853 against what the
    /// motion needs, e.g. "fastest rate 2.07 1/s (damping, 2π/rate = 3.04 s): DOP853 is
    /// stable only for steps below 1.69 s (0.591 per 1 s output interval); accuracy at rtol
    /// 1e-9 asks for steps of about 0.155 s (following 1.02 rad/s, the initial motion): 0.0914
    /// times as many (stiff above 100)".
    pub fn reason(&self, settings: &Integration) -> String {
        let rate = self.fastest_rate_1_s();
        if !(rate.is_finite() && rate > 0.0) {
            return self.rate_text();
        }
        format!(
            "{}; {}",
            self.stability_text(settings),
            self.accuracy_text(settings)
        )
    }

    /// [`TimeScales::reason`] for a run of `method`: DOP853's (and "auto"'s) as there; for
    /// BDF the fastest rate and the step it allows BDF (about DOP853's stability limit: a
    /// lightly damped fast mode bounds both), for an L-stable method the fastest rate and
    /// the step Kvaerno5's accuracy asks for, which no mode limits.
    pub fn reason_for(&self, method: crate::integrate::Method, settings: &Integration) -> String {
        use crate::integrate::Method;
        let rate = self.fastest_rate_1_s();
        if !(rate.is_finite() && rate > 0.0) {
            return self.rate_text();
        }
        match method {
            Method::Auto | Method::Dop853 => self.reason(settings),
            Method::Bdf => format!(
                "{}: BDF, stable for a lightly damped mode only within 52°–86° of the negative \
                 real axis (orders 5–3), takes steps of at most about {} s, as an explicit \
                 method would ({} per {} s output interval)",
                self.rate_text(),
                sig3(self.explicit_step_limit_s()),
                sig3(self.explicit_steps_per_output(settings.dt_s)),
                crate::units::written(settings.dt_s),
            ),
            m => format!(
                "{}: {m} is L-stable, no mode limits its steps; accuracy at rtol {} asks for \
                 steps of about {} s ({})",
                self.rate_text(),
                crate::units::num(settings.rtol, 3),
                sig3(self.implicit_accuracy_step_s(settings)),
                self.follow_text()
            ),
        }
    }

    /// The first half of [`TimeScales::reason`]: the fastest rate and DOP853's stability
    /// limit, e.g. "fastest rate 2.07 1/s (…): DOP853 is stable only for steps below 1.69 s
    /// (0.591 per 1 s output interval)".
    pub fn stability_text(&self, settings: &Integration) -> String {
        let dt_s = settings.dt_s;
        format!(
            "{}: DOP853 is stable only for steps below {} s ({} per {} s output interval)",
            self.rate_text(),
            sig3(self.explicit_step_limit_s()),
            sig3(self.explicit_steps_per_output(dt_s)),
            crate::units::written(dt_s),
        )
    }

    /// The second half of [`TimeScales::reason`]: the steps accuracy asks for and the
    /// stiffness ratio, e.g. "accuracy at rtol 1e-9 asks for steps of about 0.160 s
    /// (following the spin 1.00 rad/s): stability forces 0.0944 times as many (stiff above
    /// 100)".
    pub fn accuracy_text(&self, settings: &Integration) -> String {
        if self.follow_rate_rad_s() == 0.0 {
            // At rest: no stiffness ratio to state ("stability forces 0 times as many").
            return format!(
                "accuracy at rtol {} asks for steps of about {} s (nothing turns or moves at \
                 t = 0: the motion stays at rest, and no method takes more than a few steps)",
                crate::units::num(settings.rtol, 3),
                sig3(self.explicit_accuracy_step_s(settings)),
            );
        }
        format!(
            "accuracy at rtol {} asks for steps of about {} s ({}): stability forces {} times \
             as many (stiff above {})",
            crate::units::num(settings.rtol, 3),
            sig3(self.explicit_accuracy_step_s(settings)),
            self.follow_text(),
            sig3(self.stiffness_ratio(settings)),
            STIFF_RATIO
        )
    }

    /// What the follow rate comes from, e.g. "following the spin 1.00 rad/s".
    pub fn follow_text(&self) -> String {
        let rate = self.follow_rate_rad_s();
        if rate == 0.0 {
            "nothing turns or moves at t = 0: the whole run".to_string()
        } else if self.initial_motion_rad_s > self.spin_rad_s {
            format!("following the initial motion of q at {} rad/s", sig3(rate))
        } else {
            format!("following the spin {} rad/s", sig3(rate))
        }
    }

    /// The fastest rate, what it comes from and its period, e.g. "fastest rate 846 rad/s
    /// (mode 845 rad/s + spin 1.00 rad/s, 2π/rate = 0.00742 s)", with no method's bound.
    pub fn rate_text(&self) -> String {
        let rate = self.fastest_rate_1_s();
        if !(rate.is_finite() && rate > 0.0) {
            return "no internal or spin time scale (rigid and at rest)".to_string();
        }
        let what = if self.fastest_damping_1_s > self.fastest_mode_rad_s + self.spin_rad_s {
            format!("fastest rate {} 1/s (damping", sig3(rate))
        } else if self.fastest_mode_rad_s > 0.0 {
            format!(
                "fastest rate {} rad/s (mode {} rad/s + spin {} rad/s",
                sig3(rate),
                sig3(self.fastest_mode_rad_s),
                sig3(self.spin_rad_s)
            )
        } else {
            format!("fastest rate {} rad/s (spin", sig3(rate))
        };
        format!("{what}, 2π/rate = {} s)", sig3(self.fastest_period_s()))
    }
}

/// `constant / rate_rad_s`, at most `t_end_s` (the whole run when nothing moves).
fn accuracy_step(constant: f64, rate_rad_s: f64, t_end_s: f64) -> f64 {
    let h = constant / rate_rad_s;
    if h.is_finite() {
        h.min(t_end_s)
    } else {
        t_end_s
    }
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// √|qᵀKq / qᵀUq|, rad/s, 0 for q = 0 (or a quotient that is not finite).
fn rayleigh_rate(k: &DMatrix<f64>, u: &DMatrix<f64>, q: &[f64]) -> f64 {
    if q.len() != k.nrows() || q.len() != u.nrows() || q.iter().all(|&x| x == 0.0) {
        return 0.0;
    }
    let q = DVector::from_column_slice(q);
    let rate = ((k * &q).dot(&q) / (u * &q).dot(&q)).abs().sqrt();
    finite_or_zero(rate)
}

/// A number with three significant digits, in plain or scientific notation.
pub(crate) fn sig3(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        let digits = if x == 0.0 {
            0
        } else {
            (2 - x.abs().log10().floor() as i32).max(0) as usize
        };
        format!("{x:.digits$}")
    } else {
        format!("{x:.2e}")
    }
}

/// (M + Mᵀ)/2, halved first: M + Mᵀ of a damper of 1e308 N s/m overflows.
fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    m * 0.5 + m.transpose() * 0.5
}

/// The largest |λ| of A v = λ U v for symmetric A, with U = L Lᵀ: Lanczos on L⁻¹ A L⁻ᵀ.
fn extreme_generalized(a: &DMatrix<f64>, chol: &Cholesky<f64, Dyn>) -> f64 {
    let n = a.nrows();
    if n == 0 || a.iter().all(|&x| x == 0.0) {
        return 0.0;
    }
    // Scaled to entries of at most 1: Lanczos squares the operator's values (norms, dot
    // products), so a damper of 1e308 N s/m overflowed there to a NaN rate that every
    // comparison then passed. The rate itself may still overflow (then it is infinite,
    // and the work estimate refuses it, [`TimeScales::overflow`]).
    let scale = a.amax();
    if !scale.is_finite() {
        return f64::NAN;
    }
    let l = chol.l();
    let apply = |v: &DVector<f64>| -> DVector<f64> {
        let w = l.tr_solve_upper_triangular(v).unwrap_or_else(|| v.clone()); // L⁻ᵀ v
        let aw = (a * w) / scale;
        l.solve_lower_triangular(&aw).unwrap_or(aw) // L⁻¹ A L⁻ᵀ v / scale
    };
    lanczos_extreme(n, apply) * scale
}

/// The largest |Ritz value| of a symmetric operator of size n after at most
/// [`LANCZOS_STEPS`] Lanczos steps with full reorthogonalization.
fn lanczos_extreme(n: usize, apply: impl Fn(&DVector<f64>) -> DVector<f64>) -> f64 {
    let m = n.min(LANCZOS_STEPS);
    // A fixed start vector with components of every sign and size (deterministic runs).
    let mut v = DVector::from_fn(n, |i, _| (1.0 + 2.3 * i as f64).sin() + 0.5);
    v /= v.norm();
    let mut basis: Vec<DVector<f64>> = Vec::with_capacity(m);
    let mut alpha = Vec::with_capacity(m);
    let mut beta: Vec<f64> = Vec::with_capacity(m);
    for _ in 0..m {
        let mut w = apply(&v);
        let a = v.dot(&w);
        w.axpy(-a, &v, 1.0);
        if let (Some(prev), Some(&b)) = (basis.last(), beta.last()) {
            w.axpy(-b, prev, 1.0);
        }
        basis.push(v.clone());
        for q in &basis {
            let p = q.dot(&w);
            w.axpy(-p, q, 1.0);
        }
        alpha.push(a);
        let b = w.norm();
        let scale = alpha.iter().fold(0.0f64, |s, x| s.max(x.abs())).max(1e-300);
        if basis.len() == m || b <= 1e-12 * scale {
            break;
        }
        beta.push(b);
        v = w / b;
    }
    let k = alpha.len();
    let t = DMatrix::from_fn(k, k, |i, j| {
        if i == j {
            alpha[i]
        } else if i + 1 == j {
            beta[i]
        } else if j + 1 == i {
            beta[j]
        } else {
            0.0
        }
    });
    // NaN propagates (f64::max would drop it, and a NaN rate would pass as none).
    SymmetricEigen::new(t)
        .eigenvalues
        .iter()
        .fold(
            0.0f64,
            |s, x| if x.is_nan() { f64::NAN } else { s.max(x.abs()) },
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn val_lanczos_finds_the_largest_eigenvalue_of_a_chain() {
        // Fixed-fixed chain of 200 unit masses and unit springs: λ_k = 4 sin²(kπ / 402),
        // largest 4 sin²(200π/402).
        let n = 200;
        let k = DMatrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0,
            1 => -1.0,
            _ => 0.0,
        });
        let u = DMatrix::<f64>::identity(n, n);
        let chol = u.cholesky().expect("identity is positive definite");
        let exact = 4.0 * (200.0 * PI / 402.0).sin().powi(2);
        let got = extreme_generalized(&k, &chol);
        assert!((got - exact).abs() < 1e-3 * exact, "{got} vs {exact}");
    }

    #[test]
    fn val_small_problem_is_exact() {
        // K = diag(1, 4, 9), U = diag(1, 1, 4): λ = 1, 4, 9/4.
        let k = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 4.0, 9.0]));
        let u = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 1.0, 4.0]));
        let chol = u.cholesky().expect("positive definite");
        assert!((extreme_generalized(&k, &chol) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn sig3_reads_well() {
        assert_eq!(sig3(0.1234), "0.123");
        assert_eq!(sig3(12.345), "12.3");
        assert_eq!(sig3(812345.0), "8.12e5");
    }
}
