//! The Jacobians of both models about a simple spin, by dual numbers through their own
//! right-hand sides; the reduction that removes the |H| mode; mode labels.

use super::Linearization;
use crate::exact::ExactModel;
use crate::linear::LinearModel;
use crate::model::System;
use nalgebra::{Complex, DMatrix, DVector, Vector3};
use num_dual::Dual64;

/// A dual vector seeded in direction `dir` (value `x`, derivative e_dir).
fn seeded(x: &[f64], dir: usize) -> Vec<Dual64> {
    x.iter()
        .enumerate()
        .map(|(i, &v)| Dual64::new(v, if i == dir { 1.0 } else { 0.0 }))
        .collect()
}

fn residual(j: &DMatrix<f64>, c: &DVector<f64>) -> f64 {
    let scale = j.norm() * c.norm();
    if scale == 0.0 {
        0.0
    } else {
        (j.transpose() * c).norm() / scale
    }
}

/// SAM's model in x = (η, q, q̇) about η = Ĩ_k Ω b_k, q = q̇ = 0: f = (η × ω, q̇, q̈), with
/// ω from (46) and q̈ from (54) ([`LinearModel::reduced_rhs`]).
pub(super) fn linear(model: &LinearModel, system: &System, k: usize, omega: f64) -> Linearization {
    let n = system.n();
    let dim = 3 + 2 * n;
    let mut x = vec![0.0; dim];
    x[k] = system.tilde().mass.inertia[(k, k)] * omega;
    let mut j = DMatrix::zeros(dim, dim);
    for col in 0..dim {
        let xd = seeded(&x, col);
        let eta = Vector3::new(xd[0], xd[1], xd[2]);
        let (q, qd) = (&xd[3..3 + n], &xd[3 + n..3 + 2 * n]);
        let mut qdd = vec![Dual64::from(0.0); n];
        let w = model.reduced_rhs(&eta, q, qd, &mut qdd);
        let f: Vec<Dual64> = eta
            .cross(&w)
            .iter()
            .copied()
            .chain(qd.iter().copied())
            .chain(qdd)
            .collect();
        for (row, v) in f.iter().enumerate() {
            j[(row, col)] = v.eps;
        }
    }
    // ½|η|²: its gradient is η itself.
    let mut c = DVector::zeros(dim);
    c[k] = x[k];
    Linearization {
        residual: residual(&j, &c),
        j,
        c,
        spin_index: k,
    }
}

/// The exact model in x = (η, q, q̇) about η = Ĩ_k Ω b_k, q = q̇ = 0, as the linear one:
/// f = (η × ω, q̇, q̈), with ω from (16) and q̈ from (19) ([`ExactModel`]'s own evaluation).
pub(super) fn exact(model: &ExactModel, system: &System, k: usize, omega: f64) -> Linearization {
    let n = system.n();
    let dim = 3 + 2 * n;
    let mut x = vec![0.0; dim];
    x[k] = system.tilde().mass.inertia[(k, k)] * omega;
    let mut j = DMatrix::zeros(dim, dim);
    let mut ws = model.dual_workspace();
    for col in 0..dim {
        let xd = seeded(&x, col);
        let eta = Vector3::new(xd[0], xd[1], xd[2]);
        model.evaluate(&mut ws, &xd[3..3 + n], &xd[3 + n..3 + 2 * n], &eta);
        let eta_dot = eta.cross(&ws.omega);
        let f = eta_dot
            .iter()
            .chain(&xd[3 + n..3 + 2 * n])
            .chain(&ws.q_ddot);
        for (row, v) in f.enumerate() {
            j[(row, col)] = v.eps;
        }
    }
    // ½|η|²: its gradient is η itself.
    let mut c = DVector::zeros(dim);
    c[k] = x[k];
    Linearization {
        residual: residual(&j, &c),
        j,
        c,
        spin_index: k,
    }
}

/// J restricted to the invariant hyperplane cᵀδx = 0, in the coordinates other than the
/// spin component p: J_red = (J B) without row p, B's columns e_i − (c_i / c_p) e_p, so
/// J_red[r, col] = J[keep_r, keep_col] − J[keep_r, p] c[keep_col] / c_p (O(dim²)).
pub(super) fn reduce(lin: &Linearization) -> DMatrix<f64> {
    let dim = lin.j.nrows();
    let p = lin.spin_index;
    let cp = lin.c[p];
    let keep: Vec<usize> = (0..dim).filter(|&i| i != p).collect();
    DMatrix::from_fn(dim - 1, dim - 1, |r, col| {
        let (i, j) = (keep[r], keep[col]);
        lin.j[(i, j)] - lin.j[(i, p)] * lin.c[j] / cp
    })
}

/// One label per eigenvector (column of `vectors`) of the reduced linear Jacobian
/// (coordinates: the two η components across the spin, q, q̇): the part of the
/// eigenvector with the most energy, nutation Σ|δη_i|²/Ĩ_i against
/// U_rr|δq̇_r|² + |K_rr||δq_r|² for each coordinate r, with K = −U ∂q̈/∂q.
pub(super) fn labels(
    j_red: &DMatrix<f64>,
    vectors: &DMatrix<Complex<f64>>,
    system: &System,
    k: usize,
) -> Vec<String> {
    let n = system.n();
    let others: Vec<usize> = (0..3).filter(|&i| i != k).collect();
    let inertia = system.tilde().mass.inertia.diagonal();
    let u = &system.tilde().u;
    let stiffness: Vec<f64> = (0..n)
        .map(|r| {
            let s: f64 = (0..n).map(|s| u[(r, s)] * j_red[(2 + n + s, 2 + r)]).sum();
            s.abs()
        })
        .collect();
    vectors
        .column_iter()
        .map(|v| {
            let nutation: f64 = (0..2).map(|a| v[a].norm_sqr() / inertia[others[a]]).sum();
            let best = (0..n)
                .map(|r| {
                    (
                        r,
                        u[(r, r)] * v[2 + n + r].norm_sqr() + stiffness[r] * v[2 + r].norm_sqr(),
                    )
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((r, e)) if e > nutation => system.coordinates()[r].clone(),
                _ => "nutation".to_string(),
            }
        })
        .collect()
}
