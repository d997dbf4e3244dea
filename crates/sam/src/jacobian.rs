//! Jacobian-vector products J(y)·v of the integrated right-hand sides, by dual numbers.
//!
//! An implicit integrator (BDF, [`crate::integrate`]) needs J = ∂f/∂y of y' = f(y). Each
//! engine's right-hand side is written once over [`Real`]; evaluated over [`Dual64`] with
//! the state seeded as y + ε v, its ε-part is exactly J(y)·v (forward-mode automatic
//! differentiation, no truncation error, no step to choose). One product costs one dual
//! evaluation, about two to three `f64` ones; the full Jacobian is `dim` products.
//!
//! The same equations as [`Engine::rhs`](crate::engine::Engine::rhs):
//!
//! - linear ([`LinearModel`]): η = Cᵀ(ε) H (47), ω from (46), q̈ from (54), ε̇ from (48);
//! - exact ([`ExactModel`]): η = Cᵀ(ε) H (47), ω from (16), q̈ from (19), ε̇ from (48),
//!   Ẇ = D_r q̇_r.

use crate::attitude::{direction_cosines, euler_parameter_rates};
use crate::exact::ExactModel;
use crate::linear::LinearModel;
use crate::scalar::Real;
use num_dual::Dual64;

/// The dual state y + ε v.
fn seeded(y: &[f64], v: &[f64]) -> Vec<Dual64> {
    y.iter().zip(v).map(|(&a, &b)| Dual64::new(a, b)).collect()
}

/// ε-parts of a dual slice into `out`.
fn derivatives(f: &[Dual64], out: &mut [f64]) {
    for (o, x) in out.iter_mut().zip(f) {
        *o = x.eps;
    }
}

/// ε from a state, over any scalar.
fn eps<T: Real>(y: &[T]) -> [T; 4] {
    [y[0], y[1], y[2], y[3]]
}

/// J(y)·v for SAM's linearized model, state (ε, q, q̇).
pub(crate) fn linear_times(model: &LinearModel, y: &[f64], v: &[f64], jv: &mut [f64]) {
    let n = (y.len() - 4) / 2;
    let yd = seeded(y, v);
    let e = eps(&yd);
    let h_n = model.angular_momentum_n().map(Dual64::from);
    let eta = direction_cosines(&e).transpose() * h_n; // η = Cᵀ H, (47)
    let (q, qd) = (&yd[4..4 + n], &yd[4 + n..4 + 2 * n]);
    let mut f = vec![Dual64::from(0.0); y.len()];
    let w = model.reduced_rhs(&eta, q, qd, &mut f[4 + n..4 + 2 * n]); // (46), (54)
    f[..4].copy_from_slice(&euler_parameter_rates(&e, &w)); // (48)
    f[4..4 + n].copy_from_slice(qd);
    derivatives(&f, jv);
}

/// J(y)·v for the exact model, state (ε, q, q̇, W).
pub(crate) fn exact_times(model: &ExactModel, y: &[f64], v: &[f64], jv: &mut [f64]) {
    let n = (y.len() - 5) / 2;
    let yd = seeded(y, v);
    let e = eps(&yd);
    let h_n = model.angular_momentum_n().map(Dual64::from);
    let eta = direction_cosines(&e).transpose() * h_n; // η = Cᵀ H, (47)
    let mut ws = model.dual_workspace();
    model.evaluate(&mut ws, &yd[4..4 + n], &yd[4 + n..4 + 2 * n], &eta); // (16), (19)
    let mut f = vec![Dual64::from(0.0); y.len()];
    f[..4].copy_from_slice(&euler_parameter_rates(&e, &ws.omega)); // (48)
    f[4..4 + n].copy_from_slice(&yd[4 + n..4 + 2 * n]);
    f[4 + n..4 + 2 * n].copy_from_slice(&ws.q_ddot);
    f[4 + 2 * n] = ws.power_w;
    derivatives(&f, jv);
}

#[cfg(test)]
mod tests {
    use crate::engine::Engine;
    use crate::exact::ExactModel;
    use crate::linear::LinearModel;
    use crate::model::System;

    /// J·v against a central difference of the `f64` right-hand side, at a state away from
    /// every symmetry (ε rotated, q and q̇ nonzero).
    fn check(engine: &dyn Engine, tol: f64) {
        let dim = engine.dim();
        let mut y = engine.initial_state();
        let (a, b) = (0.3f64, 0.2f64);
        y[0] = a.sin() * 0.6;
        y[1] = -a.sin() * 0.8;
        y[3] = a.cos();
        for (i, x) in y.iter_mut().enumerate().skip(4) {
            *x += 0.01 * ((i as f64) * b).sin();
        }
        let v: Vec<f64> = (0..dim).map(|i| (1.0 + 0.7 * i as f64).cos()).collect();
        let mut jv = vec![0.0; dim];
        engine.jacobian_times(&y, &v, &mut jv);
        let h = 1e-6;
        let shifted = |s: f64| {
            let ys: Vec<f64> = y.iter().zip(&v).map(|(a, b)| a + s * b).collect();
            let mut f = vec![0.0; dim];
            engine.rhs(&ys, &mut f);
            f
        };
        let (fp, fm) = (shifted(h), shifted(-h));
        let scale = jv.iter().fold(1e-12f64, |s, x| s.max(x.abs()));
        for i in 0..dim {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (fd - jv[i]).abs() <= tol * scale,
                "component {i}: AD {} vs FD {fd}",
                jv[i]
            );
        }
    }

    #[test]
    fn val_jacobian_times_matches_central_differences() {
        let system = System::from_toml_str(crate::problems::NUTATION_DAMPER, "nd.toml")
            .expect("shipped problem");
        check(&LinearModel::new(&system), 1e-7);
        check(&ExactModel::new(&system).expect("functions form"), 1e-7);
    }
}
