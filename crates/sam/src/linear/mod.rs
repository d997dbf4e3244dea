//! SAM's model: equations of motion linearized in q, q̇ and exact in attitude.
//!
//! Roth & Kane 1976, (46), (48), (49)–(54); EQUATIONS.md, "Linearized equations". With
//! Ĩ = diag(I_1, I_2, I_3), A_r = Ĩ_{,r}, A_ur = Ĩ_{,ur}, η = Cᵀ H and ω⁰ = Ĩ⁻¹ η:
//!
//! ```text
//! ω  = ω⁰ − Ĩ⁻¹ (A_r ω⁰ q_r + h̃_r q̇_r)                                        (46)
//! U q̈ = X q̇ + Y q + Z                                                           (54)
//! X_ur = ω⁰·(h̃_r,u − h̃_u,r) + h̃_u·Ĩ⁻¹A_r ω⁰ − ω⁰·A_u Ĩ⁻¹ h̃_r + D̃_u,ṙ            (50)
//! Y_ur = Ĩ⁻¹η̇·(A_r Ĩ⁻¹ h̃_u − h̃_u,r) + ω⁰·(½A_ur − A_u Ĩ⁻¹ A_r) ω⁰ − Ṽ_,ur + D̃_u,r (51)
//! Z_u  = −Ĩ⁻¹η̇·h̃_u + ½ ω⁰·A_u ω⁰ − Ṽ_,u                                          (52)
//! ```
//!
//! Two engines evaluate (54) ([`EngineKind`]): [`dense`] premultiplies every coefficient
//! tensor by U⁻¹ once (O(n²) per evaluation, any coupling); [`structured`] contracts the
//! tensors through their rank-3 and sparse parts and solves U by Woodbury over a band
//! factor (O(n + nnz) per evaluation). [`LinearModel::new`] picks the cheaper
//! ([`EngineChoice`], which `sam check` prints); both give the same derivatives to
//! round-off, over `f64` and over dual numbers alike.
//!
//! # Limits
//! The model drops terms of second degree in q and q̇. It is trustworthy while the
//! internal motion stays small in the sense that |A_r q_r| ≪ |Ĩ| and |h̃_r q̇_r| ≪ |Ĩ ω|;
//! the drift of |H_lin| (which is constant in exact motion and drifts at second order here)
//! is the model's own diagnostic, and `sam compare` measures the error against the exact
//! equations directly. Attitude may be arbitrarily large: ε is integrated exactly.

use crate::attitude::{angle_from_b1_deg, direction_cosines, euler_parameter_rates, n_to_b};
use crate::engine::{eps_of, Engine, Model, Row};
use crate::jet::{Mat3, Vec3};
use crate::model::System;
use crate::scalar::Real;
use crate::time_scales::TimeScales;
use nalgebra::Vector3;

pub(crate) mod banded;
mod beams;
mod dense;
mod packed;
mod structured;

use dense::Dense;
use std::fmt;
use structured::Structured;
pub use structured::{dense_cost, Sparsity};

/// Which engine evaluates (54).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineKind {
    /// Every coefficient tensor premultiplied by U⁻¹ ([`dense`]).
    Dense,
    /// Rank-3 and sparse parts, U by Woodbury ([`structured`]).
    Structured,
}

/// Below this n the dense engine is always used (its unrolled loops win).
pub const STRUCTURED_MIN_N: usize = 17;

/// The engine [`LinearModel::new`] chose, and the figures it chose by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EngineChoice {
    /// The engine used.
    pub kind: EngineKind,
    /// n.
    pub n: usize,
    /// The sparsity found (None if n is too small to look, or U's band form is singular).
    pub sparsity: Option<Sparsity>,
}

impl fmt::Display for EngineChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.n;
        // One line of at most 63 characters (after `sam check`'s 17-column head).
        match (self.kind, self.sparsity) {
            (EngineKind::Structured, Some(s)) if s.dense_damping > 0 => write!(
                f,
                "structured, O(n + nnz): {} couplings, O(n²) damping {}",
                s.nnz, s.dense_damping
            ),
            (EngineKind::Structured, Some(s)) => write!(
                f,
                "structured, O(n + nnz): {} couplings of {} dense",
                s.nnz,
                14 * n * n
            ),
            (_, Some(s)) => write!(
                f,
                "dense, O(n²): too many couplings ({} of {} dense)",
                s.nnz + s.dense_damping,
                14 * n * n
            ),
            _ if n < STRUCTURED_MIN_N => write!(
                f,
                "dense, O(n²): n = {n} is small (structured from n = {STRUCTURED_MIN_N})"
            ),
            _ => write!(f, "dense, O(n²): M~ has no usable band factor"),
        }
    }
}

/// The engine of (54).
#[derive(Debug, Clone)]
enum Core {
    Dense(Dense),
    Structured(Box<Structured>),
}

/// The linearized engine of one system, with every coefficient tensor precomputed.
#[derive(Debug, Clone)]
pub struct LinearModel {
    n: usize,
    i_diag: Vec3,
    i_inv: Vec3,
    a_r: Vec<Mat3>,
    h_r: Vec<Vec3>,
    /// H in N-components (fixed), from the initial state through (39).
    h_n: Vec3,
    q0: Vec<f64>,
    q0_dot: Vec<f64>,
    /// The engine of (54).
    core: Core,
    choice: EngineChoice,
    /// The system's fastest rates at q = 0 (for the choice of integrator).
    time_scales: TimeScales,
}

impl LinearModel {
    /// Builds the engine from a checked system (its tilde quantities), choosing the dense
    /// or the structured engine by their cost ([`EngineChoice`]).
    pub fn new(system: &System) -> Self {
        let n = system.n();
        let structured = (n >= STRUCTURED_MIN_N)
            .then(|| Structured::new(system))
            .flatten();
        let (core, choice) = match structured {
            Some((e, s)) if s.structured_cost(n) * 2 < dense_cost(n) => (
                Core::Structured(Box::new(e)),
                EngineChoice {
                    kind: EngineKind::Structured,
                    n,
                    sparsity: Some(s),
                },
            ),
            other => (
                Core::Dense(Dense::new(system.tilde())),
                EngineChoice {
                    kind: EngineKind::Dense,
                    n,
                    sparsity: other.map(|x| x.1),
                },
            ),
        };
        Self::with_core(system, core, choice)
    }

    /// The engine of the given kind, whatever its cost; None if the structured engine cannot
    /// be built for this system (U's band form singular). For comparisons and benchmarks.
    pub fn with_engine(system: &System, kind: EngineKind) -> Option<Self> {
        let n = system.n();
        let (core, sparsity) = match kind {
            EngineKind::Dense => (Core::Dense(Dense::new(system.tilde())), None),
            EngineKind::Structured => {
                let (e, s) = Structured::new(system)?;
                (Core::Structured(Box::new(e)), Some(s))
            }
        };
        let choice = EngineChoice { kind, n, sparsity };
        Some(Self::with_core(system, core, choice))
    }

    fn with_core(system: &System, core: Core, choice: EngineChoice) -> Self {
        let t = system.tilde();
        let mp = &t.mass;
        let n = system.n();
        let i_diag = mp.inertia.diagonal();
        let i_inv = i_diag.map(|x| 1.0 / x);
        let q0 = system.q0().to_vec();
        let q0_dot = system.q0_dot().to_vec();
        let mut model = LinearModel {
            n,
            i_diag,
            i_inv,
            a_r: mp.inertia_r.clone(),
            h_r: mp.h.clone(),
            h_n: Vec3::zeros(),
            q0,
            q0_dot,
            core,
            choice,
            time_scales: TimeScales::of(system),
        };
        // (39) at t = 0, with C = identity: H = (Ĩ + A_r q_r) ω + h̃_r q̇_r.
        model.h_n = model.h_lin_b(&model.q0, &model.q0_dot, &system.omega0_rad_s());
        model
    }

    /// b-components of the linearized angular momentum, (39): (Ĩ + A_r q_r) ω + h̃_r q̇_r.
    fn h_lin_b(&self, q: &[f64], qd: &[f64], w: &Vec3) -> Vec3 {
        let mut i = Mat3::from_diagonal(&self.i_diag);
        let mut hq = Vec3::zeros();
        for r in 0..self.n {
            i += self.a_r[r] * q[r];
            hq += self.h_r[r] * qd[r];
        }
        i * w + hq
    }

    /// ω from (46), and η = CᵀH.
    fn omega(&self, eps: &[f64; 4], q: &[f64], qd: &[f64]) -> (Vec3, Vec3) {
        let c = direction_cosines(eps);
        let eta = c.transpose() * self.h_n;
        (self.omega_of_eta(&eta, q, qd), eta)
    }

    /// ω from (46) given η (over `f64` or a dual number).
    #[inline(always)]
    fn omega_of_eta<T: Real>(&self, eta: &Vector3<T>, q: &[T], qd: &[T]) -> Vector3<T> {
        let w0 = eta.zip_map(&self.i_inv, |e, i| e * i);
        // Σ_r (A_r ω⁰ q_r + h̃_r q̇_r), one 3-vector per coordinate (no 3×3 sum formed).
        let mut c = Vector3::from_element(T::from(0.0));
        for ((a, h), (&q_r, &qd_r)) in self.a_r.iter().zip(&self.h_r).zip(q.iter().zip(qd)) {
            for j in 0..3 {
                let a_w0 = w0[0] * a[(j, 0)] + w0[1] * a[(j, 1)] + w0[2] * a[(j, 2)];
                c[j] += a_w0 * q_r + qd_r * h[j];
            }
        }
        w0 - c.zip_map(&self.i_inv, |e, i| e * i) // (46)
    }

    /// SAM's equations in the variables (η, q, q̇), with η = CᵀH the b-components of the
    /// angular momentum: writes q̈ from (54) into `qdd` and returns ω from (46); then
    /// η̇ = η × ω. The attitude enters the linear model only through η. Over `f64` this is
    /// the integrated right-hand side; over a dual number, its derivative
    /// ([`crate::stability`]). Inlined, so that a caller who knows n at compile time
    /// ([`Engine::rhs`] for small n) gets every sum unrolled.
    #[inline(always)]
    pub(crate) fn reduced_rhs<T: Real>(
        &self,
        eta: &Vector3<T>,
        q: &[T],
        qd: &[T],
        qdd: &mut [T],
    ) -> Vector3<T> {
        let w = self.omega_of_eta(eta, q, qd);
        let eta_dot = eta.cross(&w);
        match &self.core {
            Core::Dense(d) => d.qdd(eta, &eta_dot, q, qd, qdd), // (54)
            Core::Structured(s) => s.qdd(eta, &eta_dot, q, qd, qdd), // (54)
        }
        w
    }

    /// The integrated right-hand side for n = `n` (inlined into each arm of
    /// [`Engine::rhs`]): ε̇ from (48), q̇, and q̈ from (54).
    #[inline(always)]
    fn rhs_n(&self, y: &[f64], dy: &mut [f64], n: usize) {
        let eps = eps_of(y);
        let eta = n_to_b(&eps, &self.h_n); // η = Cᵀ H
        let (q, qd) = (&y[4..4 + n], &y[4 + n..4 + 2 * n]);
        let (dy_eps, dy_rest) = dy.split_at_mut(4);
        let (dy_q, dy_qd) = dy_rest.split_at_mut(n);
        let w = self.reduced_rhs(&eta, q, qd, &mut dy_qd[..n]);
        dy_eps.copy_from_slice(&euler_parameter_rates(&eps, &w)); // (48)
        dy_q.copy_from_slice(qd);
    }

    /// Which engine evaluates (54), and why.
    pub fn engine_choice(&self) -> EngineChoice {
        self.choice
    }

    /// H in N-components, fixed by the initial state.
    pub fn angular_momentum_n(&self) -> Vec3 {
        self.h_n
    }
}

impl Engine for LinearModel {
    fn dim(&self) -> usize {
        4 + 2 * self.n
    }

    fn initial_state(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.dim()];
        y[3] = 1.0;
        for r in 0..self.n {
            y[4 + r] = self.q0[r];
            y[4 + self.n + r] = self.q0_dot[r];
        }
        y
    }

    fn rhs(&self, y: &[f64], dy: &mut [f64]) {
        // Small n, the paper's example among them, with n known at compile time: the sums
        // over coordinates unrolled and the slices' bounds checked once.
        match self.n {
            1 => self.rhs_n(y, dy, 1),
            2 => self.rhs_n(y, dy, 2),
            3 => self.rhs_n(y, dy, 3),
            4 => self.rhs_n(y, dy, 4),
            n => self.rhs_n(y, dy, n),
        }
    }

    fn jacobian_times(&self, y: &[f64], v: &[f64], jv: &mut [f64]) {
        crate::jacobian::linear_times(self, y, v, jv);
    }

    fn time_scales(&self) -> TimeScales {
        self.time_scales
    }

    fn observe(&self, t_s: f64, y: &[f64]) -> Row {
        let n = self.n;
        let eps = eps_of(y);
        let q = y[4..4 + n].to_vec();
        let qd = y[4 + n..4 + 2 * n].to_vec();
        let (w, _) = self.omega(&eps, &q, &qd);
        let h_b = self.h_lin_b(&q, &qd, &w);
        let h_n = direction_cosines(&eps) * h_b;
        Row {
            t_s,
            alpha_deg: angle_from_b1_deg(&h_b),
            h_mag: crate::attitude::magnitude(&h_n),
            h_n,
            omega: w,
            eps,
            q,
            q_dot: qd,
            energy_balance_j: None,
            energy_j: None,
        }
    }

    fn model(&self) -> Model {
        Model::Linear
    }
}
