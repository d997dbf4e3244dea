//! The scalar type the right-hand sides are written over: `f64` for integration, a dual
//! number for their Jacobian by automatic differentiation ([`crate::stability`]).
//!
//! The linear and exact right-hand sides ([`crate::linear`], [`crate::exact`]) are generic
//! over [`Real`]. Their `f64` instances are the engines the integrator calls; their
//! [`Dual64`] instances carry one directional derivative through exactly the same code,
//! so the variational equations about a steady spin are those of sam's own equations of
//! motion, not a finite-difference or hand-derived copy of them. The few operations that
//! need a numerical-linear-algebra kernel (a 3×3 inverse, an n×n solve, a matrix-vector
//! product with precomputed `f64` tensors) are methods of the trait: for `f64` they call
//! nalgebra as before, for duals a small generic routine.

use nalgebra::{DMatrix, DVector, DVectorView, DVectorViewMut, Matrix3};
use num_dual::{Dual64, DualNum};

/// A scalar the equations of motion can be evaluated in: `f64` or [`Dual64`].
pub trait Real: DualNum<Primitive = f64> + Copy + nalgebra::Scalar {
    /// `out = m v`, or `out += m v` if `accumulate`; `m` is a fixed `f64` matrix.
    fn gemv(out: &mut [Self], m: &DMatrix<f64>, v: &[Self], accumulate: bool);
    /// The inverse of a 3×3 matrix (None if it is singular).
    fn inverse3(m: &Matrix3<Self>) -> Option<Matrix3<Self>>;
    /// The solution x of a x = b (None if a is singular).
    fn solve(a: DMatrix<Self>, b: DVector<Self>) -> Option<DVector<Self>>;
    /// The value (real part), f64.
    fn value(&self) -> f64 {
        self.re()
    }
    /// The derivative part of a dual number; `None` for `f64`, which has none.
    fn derivative(&self) -> Option<f64>;
    /// The scalar of value `re` and (for a dual number) derivative part `eps`.
    fn with_parts(re: f64, eps: f64) -> Self;
}

impl Real for f64 {
    fn gemv(out: &mut [f64], m: &DMatrix<f64>, v: &[f64], accumulate: bool) {
        let n = out.len();
        let mut out = DVectorViewMut::from_slice(out, n);
        let v = DVectorView::from_slice(v, v.len());
        out.gemv(1.0, m, &v, if accumulate { 1.0 } else { 0.0 });
    }

    fn inverse3(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
        m.try_inverse()
    }

    fn solve(a: DMatrix<f64>, b: DVector<f64>) -> Option<DVector<f64>> {
        a.lu().solve(&b)
    }

    fn derivative(&self) -> Option<f64> {
        None
    }

    fn with_parts(re: f64, _eps: f64) -> f64 {
        re
    }
}

impl Real for Dual64 {
    /// The value and derivative parts separately, each an `f64` matrix-vector product
    /// (`m` is constant): the same sums as the dual arithmetic, at BLAS-like speed.
    fn gemv(out: &mut [Dual64], m: &DMatrix<f64>, v: &[Dual64], accumulate: bool) {
        let re: Vec<f64> = v.iter().map(|x| x.re).collect();
        let eps: Vec<f64> = v.iter().map(|x| x.eps).collect();
        let mut out_re: Vec<f64> = out.iter().map(|x| x.re).collect();
        let mut out_eps: Vec<f64> = out.iter().map(|x| x.eps).collect();
        f64::gemv(&mut out_re, m, &re, accumulate);
        f64::gemv(&mut out_eps, m, &eps, accumulate);
        for ((o, r), e) in out.iter_mut().zip(out_re).zip(out_eps) {
            *o = Dual64::new(r, e);
        }
    }

    fn inverse3(m: &Matrix3<Dual64>) -> Option<Matrix3<Dual64>> {
        inverse3_generic(m)
    }

    /// (A₀ + εA₁)(x₀ + εx₁) = b₀ + εb₁: x₀ = A₀⁻¹b₀, x₁ = A₀⁻¹(b₁ − A₁x₀), with one `f64`
    /// LU factorization of A₀.
    fn solve(a: DMatrix<Dual64>, b: DVector<Dual64>) -> Option<DVector<Dual64>> {
        let a0 = a.map(|x| x.re);
        let a1 = a.map(|x| x.eps);
        let lu = a0.lu();
        let x0 = lu.solve(&b.map(|x| x.re))?;
        let x1 = lu.solve(&(b.map(|x| x.eps) - a1 * &x0))?;
        Some(x0.zip_map(&x1, Dual64::new))
    }

    fn derivative(&self) -> Option<f64> {
        Some(self.eps)
    }

    fn with_parts(re: f64, eps: f64) -> Dual64 {
        Dual64::new(re, eps)
    }
}

/// 3×3 inverse by the adjugate, over any dual type.
fn inverse3_generic<T: DualNum<Primitive = f64> + Copy + nalgebra::Scalar>(
    m: &Matrix3<T>,
) -> Option<Matrix3<T>> {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        m[(i1, j1)] * m[(i2, j2)] - m[(i1, j2)] * m[(i2, j1)]
    };
    let det = m[(0, 0)] * c(0, 0) + m[(0, 1)] * c(0, 1) + m[(0, 2)] * c(0, 2);
    if det.re() == 0.0 || !det.re().is_finite() {
        return None;
    }
    // inverse_ij = cofactor_ji / det
    Some(Matrix3::from_fn(|i, j| c(j, i) / det))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_kernels_match_f64_and_differentiate() {
        // a(t) = a0 + t a1: d/dt of a⁻¹ b is −a⁻¹ a1 a⁻¹ b.
        let a0 = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let a1 = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        let b = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let ad = DMatrix::from_fn(3, 3, |i, j| Dual64::new(a0[(i, j)], a1[(i, j)]));
        let bd = b.map(Dual64::from);
        let x = Dual64::solve(ad.clone(), bd).unwrap();
        let x0 = f64::solve(a0.clone(), b.clone()).unwrap();
        let inv = a0.clone().try_inverse().unwrap();
        let dx = -(&inv * &a1 * &x0);
        for i in 0..3 {
            assert!((x[i].re - x0[i]).abs() < 1e-14);
            assert!((x[i].eps - dx[i]).abs() < 1e-14);
        }
        // m v and its derivative m v̇ for constant m.
        let vd: Vec<Dual64> = (0..3).map(|i| Dual64::new(b[i], a1[(i, 0)])).collect();
        let mut mv = vec![Dual64::from(1.0); 3];
        Dual64::gemv(&mut mv, &a0, &vd, true);
        let (m_re, m_eps) = (&a0 * &b, &a0 * a1.column(0));
        for i in 0..3 {
            assert!((mv[i].re - 1.0 - m_re[i]).abs() < 1e-14);
            assert!((mv[i].eps - m_eps[i]).abs() < 1e-14);
        }
        let m3 = Matrix3::from_fn(|i, j| ad[(i, j)]);
        let i3 = Dual64::inverse3(&m3).unwrap();
        let di = -(&inv * &a1 * &inv);
        for i in 0..3 {
            for j in 0..3 {
                assert!((i3[(i, j)].re - inv[(i, j)]).abs() < 1e-14);
                assert!((i3[(i, j)].eps - di[(i, j)]).abs() < 1e-14);
            }
        }
    }
}
