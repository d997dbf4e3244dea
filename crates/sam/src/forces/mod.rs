//! Internal forces: F_r = −V_{,r} + D_r(q, q̇), with D_r(q, 0) = 0 (Roth & Kane (2), (3)).
//!
//! The functions form gives V(q) and each D_r(q, q̇) as expressions over the coordinates
//! and their rates (`x`, `x_dot`); the constants form gives the tilde derivatives the
//! linear model needs (Ṽ_{,r}, Ṽ_{,rs}, D̃_{r,s}, D̃_{r,ṡ}). The submodule `check` reads and checks
//! them from the input.

pub(crate) mod check;

use crate::expr::Expr;
use crate::scalar::Real;
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual, HyperDual64};

/// The tilde derivatives of V and D_r, at q = q̇ = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTildes {
    /// Ṽ_{,r}.
    pub v_r: DVector<f64>,
    /// Ṽ_{,rs}.
    pub v_rs: DMatrix<f64>,
    /// D̃_{r,s} = ∂D_r/∂q_s, row r.
    pub d_rs: DMatrix<f64>,
    /// D̃_{r,ṡ} = ∂D_r/∂q̇_s, row r.
    pub d_rsdot: DMatrix<f64>,
}

/// V and D as the file gives them.
#[derive(Debug, Clone, PartialEq)]
pub enum Forces {
    /// Expressions over the 2n slots (q_1..q_n, q̇_1..q̇_n).
    Functions {
        /// V(q), J.
        potential: Expr,
        /// D_r(q, q̇), N (or N m for an angle).
        dissipation: Vec<Expr>,
    },
    /// Tilde derivatives given directly.
    Constants(ForceTildes),
}

impl Forces {
    /// The tilde derivatives at q = q̇ = 0 (by automatic differentiation for functions).
    pub fn tildes(&self, n: usize) -> ForceTildes {
        match self {
            Forces::Constants(t) => t.clone(),
            Forces::Functions {
                potential,
                dissipation,
            } => {
                let zero = vec![0.0; 2 * n];
                let v_rs = hessian(potential, &zero, n);
                let v_r = DVector::from_vec(gradient(potential, &zero, n, 0));
                let mut d_rs = DMatrix::zeros(n, n);
                let mut d_rsdot = DMatrix::zeros(n, n);
                for (r, d) in dissipation.iter().enumerate() {
                    let g_q = gradient(d, &zero, n, 0);
                    let g_qd = gradient(d, &zero, n, n);
                    for s in 0..n {
                        d_rs[(r, s)] = g_q[s];
                        d_rsdot[(r, s)] = g_qd[s];
                    }
                }
                ForceTildes {
                    v_r,
                    v_rs,
                    d_rs,
                    d_rsdot,
                }
            }
        }
    }
}

/// ∂e/∂x_{offset+s}, s = 0..n, at `x`, by forward dual numbers (skipping unused slots).
/// Over a dual `T`, the dual numbers nest and the gradient carries `x`'s derivative.
pub fn gradient<T: Real>(e: &Expr, x: &[T], n: usize, offset: usize) -> Vec<T> {
    let used = e.vars_used();
    let mut xd: Vec<Dual<T>> = x.iter().map(|&v| Dual::from_re(v)).collect();
    (0..n)
        .map(|s| {
            if !used.contains(&(offset + s)) {
                return T::from(0.0);
            }
            xd[offset + s].eps = T::from(1.0);
            let v = e.eval(&xd).eps;
            xd[offset + s].eps = T::from(0.0);
            v
        })
        .collect()
}

/// ∂²e/∂q_r∂q_s over the first n slots, at `x`, by hyper-dual numbers.
pub fn hessian(e: &Expr, x: &[f64], n: usize) -> DMatrix<f64> {
    let used: Vec<usize> = e.vars_used().into_iter().filter(|&i| i < n).collect();
    let mut xd: Vec<HyperDual64> = x.iter().map(|&v| HyperDual64::from(v)).collect();
    let mut h = DMatrix::zeros(n, n);
    for (ia, &a) in used.iter().enumerate() {
        for &b in &used[ia..] {
            xd[a].eps1 = 1.0;
            xd[b].eps2 = 1.0;
            let v = e.eval(&xd).eps1eps2;
            xd[a].eps1 = 0.0;
            xd[b].eps2 = 0.0;
            h[(a, b)] = v;
            h[(b, a)] = v;
        }
    }
    h
}
