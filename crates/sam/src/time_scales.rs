//! The model's fastest time scale at q = 0, and whether it makes the problem stiff for an
//! explicit method at the output interval asked for.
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
//! than h_max = 3.5 / λ_fast, whatever accuracy is asked for. When that forces more than
//! [`STIFF_STEPS_PER_OUTPUT`] = 100 steps into every output interval dt, the steps are
//! spent keeping a mode stable that the output cannot even show (its period is shorter
//! than dt/18), and an implicit method, whose step is limited by accuracy only, is the
//! better choice: `integration.method = "auto"` then picks Kvaerno5.
//!
//! ω_max and σ_max come from a Cholesky factor U = L Lᵀ and the symmetric matrices
//! L⁻¹ K L⁻ᵀ, L⁻¹ C L⁻ᵀ, never formed: their extreme eigenvalues are found by Lanczos
//! iteration with full reorthogonalization over at most [`LANCZOS_STEPS`] steps (exact when
//! n ≤ that number; for larger n the extreme Ritz values, which converge first, to about
//! three digits).

use crate::model::System;
use nalgebra::{Cholesky, DMatrix, DVector, Dyn, SymmetricEigen};
use std::f64::consts::PI;

/// |h λ| up to which DOP853 is stable for an undamped oscillation (about 3.5).
pub const DOP853_STABILITY_RADIUS: f64 = 3.5;

/// More stability-forced DOP853 steps than this per output interval make a model stiff.
pub const STIFF_STEPS_PER_OUTPUT: f64 = 100.0;

/// Most Lanczos steps taken for the extreme eigenvalues.
pub const LANCZOS_STEPS: usize = 60;

/// The fastest rates of a system at q = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeScales {
    /// Highest natural frequency of K v = ω² U v, rad/s (0 for a rigid system).
    pub fastest_mode_rad_s: f64,
    /// Fastest damping rate of C v = σ U v, 1/s.
    pub fastest_damping_1_s: f64,
    /// |ω(0)|, rad/s.
    pub spin_rad_s: f64,
}

impl TimeScales {
    /// The time scales of `system` from its U, Ṽ_{,rs} and D̃_{r,ṡ} at q = 0 and ω(0).
    pub fn of(system: &System) -> TimeScales {
        let t = system.tilde();
        let spin_rad_s = system.omega0_rad_s().norm();
        let Some(chol) = t.u.clone().cholesky() else {
            // U is checked positive definite at load; without a factor there is no internal
            // time scale to report.
            return TimeScales {
                fastest_mode_rad_s: 0.0,
                fastest_damping_1_s: 0.0,
                spin_rad_s,
            };
        };
        let k = symmetric_part(&t.forces.v_rs);
        let c = -symmetric_part(&t.forces.d_rsdot);
        TimeScales {
            fastest_mode_rad_s: extreme_generalized(&k, &chol).sqrt(),
            fastest_damping_1_s: extreme_generalized(&c, &chol),
            spin_rad_s,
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

    /// Whether the model is stiff at output interval `dt_s` (more than
    /// [`STIFF_STEPS_PER_OUTPUT`] stability-forced DOP853 steps per interval).
    pub fn is_stiff(&self, dt_s: f64) -> bool {
        self.explicit_steps_per_output(dt_s) > STIFF_STEPS_PER_OUTPUT
    }

    /// One line saying the fastest time scale and what it costs DOP853 at `dt_s`, e.g.
    /// "fastest rate 846 rad/s (mode 845 rad/s + spin 1.00 rad/s, 2π/rate = 0.00742 s): DOP853
    /// is stable only for steps below 0.00414 s, 24.2 per 0.1 s output interval (stiff above
    /// 100)".
    pub fn reason(&self, dt_s: f64) -> String {
        let rate = self.fastest_rate_1_s();
        if !(rate.is_finite() && rate > 0.0) {
            return self.rate_text();
        }
        format!(
            "{}: DOP853 is stable only for steps below {} s, {} per {} s output interval \
             (stiff above {})",
            self.rate_text(),
            sig3(self.explicit_step_limit_s()),
            sig3(self.explicit_steps_per_output(dt_s)),
            dt_s,
            STIFF_STEPS_PER_OUTPUT
        )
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

fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// The largest |λ| of A v = λ U v for symmetric A, with U = L Lᵀ: Lanczos on L⁻¹ A L⁻ᵀ.
fn extreme_generalized(a: &DMatrix<f64>, chol: &Cholesky<f64, Dyn>) -> f64 {
    let n = a.nrows();
    if n == 0 || a.iter().all(|&x| x == 0.0) {
        return 0.0;
    }
    let l = chol.l();
    let apply = |v: &DVector<f64>| -> DVector<f64> {
        let w = l.tr_solve_upper_triangular(v).unwrap_or_else(|| v.clone()); // L⁻ᵀ v
        let aw = a * w;
        l.solve_lower_triangular(&aw).unwrap_or(aw) // L⁻¹ A L⁻ᵀ v
    };
    lanczos_extreme(n, apply)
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
    SymmetricEigen::new(t)
        .eigenvalues
        .iter()
        .fold(0.0f64, |s, x| s.max(x.abs()))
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
