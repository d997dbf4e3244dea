//! What both engines (linear and exact) offer the integrator and the output.
//!
//! The state is y = (ε1..ε4, q_1..q_n, q̇_1..q̇_n, extra…) in that order; an engine may
//! append states of its own (the exact engine integrates the dissipated work).

use crate::jet::Vec3;
use crate::time_scales::TimeScales;
use std::fmt;

/// Which equations of motion an engine integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// SAM's equations, linearized in q ([`crate::linear`]).
    Linear,
    /// The exact equations, nonlinear in q ([`crate::exact`]).
    Exact,
}

impl Model {
    /// "linear" or "exact", as in tables and messages.
    pub fn name(self) -> &'static str {
        match self {
            Model::Linear => "linear",
            Model::Exact => "exact",
        }
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One output row: the paper's list, plus the invariants sam monitors.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// t, s.
    pub t_s: f64,
    /// α: angle between b1 and the angular momentum (H_lin for the linear model), deg.
    pub alpha_deg: f64,
    /// |H| (|H_lin| for the linear model), kg m²/s.
    pub h_mag: f64,
    /// H in N-components, kg m²/s (constant in exact motion).
    pub h_n: Vec3,
    /// ω, b-components, rad/s.
    pub omega: Vec3,
    /// ε1..ε4.
    pub eps: [f64; 4],
    /// q_r.
    pub q: Vec<f64>,
    /// q̇_r.
    pub q_dot: Vec<f64>,
    /// T + V − (work done by D up to t), J: constant in exact motion. None for the linear model.
    pub energy_balance_j: Option<f64>,
    /// T + V, J (exact model only).
    pub energy_j: Option<f64>,
}

impl Row {
    /// ε1²+ε2²+ε3²+ε4².
    pub fn eps_sq(&self) -> f64 {
        self.eps.iter().map(|e| e * e).sum()
    }
}

/// A set of first-order equations y' = f(y) with an output map.
pub trait Engine {
    /// Length of the state vector.
    fn dim(&self) -> usize;
    /// y(0).
    fn initial_state(&self) -> Vec<f64>;
    /// f(y) into `dy` (both of length [`Engine::dim`]).
    fn rhs(&self, y: &[f64], dy: &mut [f64]);
    /// J(y)·v = (∂f/∂y)(y) v into `jv`: the derivative of [`Engine::rhs`] at `y` in the
    /// direction `v`, by dual numbers through the same equations ([`crate::jacobian`]).
    fn jacobian_times(&self, y: &[f64], v: &[f64], jv: &mut [f64]);
    /// The model's fastest rates at q = 0 ([`crate::time_scales`]), for the choice of
    /// integration method.
    fn time_scales(&self) -> TimeScales;
    /// The output row at (t, y).
    fn observe(&self, t_s: f64, y: &[f64]) -> Row;
    /// Which equations these are.
    fn model(&self) -> Model;
}

/// ε from the state.
pub fn eps_of(y: &[f64]) -> [f64; 4] {
    [y[0], y[1], y[2], y[3]]
}
