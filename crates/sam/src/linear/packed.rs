//! Symmetric dense matrices stored by their upper triangle, for the one coupling of a
//! beam that is dense by nature: modal-ratio damping, C = M Φ diag(2ζω) Φᵀ M
//! ([`crate::appendage`]). A product reads each stored entry once and uses it twice
//! (y_i += c_ij x_j and y_j += c_ij x_i), so it moves half the bytes of a full
//! matrix-vector product: n(n + 1)/2 entries, 1 MB at n = 500.

use crate::scalar::Real;
use nalgebra::DMatrix;

/// A symmetric n × n matrix, its upper triangle packed row by row: row i holds
/// a_{i,i..n} (n − i entries).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SymPacked {
    n: usize,
    a: Vec<f64>,
}

impl SymPacked {
    /// The upper triangle of `m` scaled by `scale` (`m` symmetric; its lower triangle is
    /// not read).
    pub(crate) fn from_upper(m: &DMatrix<f64>, scale: f64) -> Self {
        let n = m.nrows();
        let mut a = Vec::with_capacity(n * (n + 1) / 2);
        for i in 0..n {
            a.extend((i..n).map(|j| m[(i, j)] * scale));
        }
        SymPacked { n, a }
    }

    /// Entries stored, n(n + 1)/2.
    pub(crate) fn stored(&self) -> usize {
        self.a.len()
    }

    /// y += A x, over `f64` or a dual number: one pass over the stored entries, nothing
    /// allocated.
    pub(crate) fn mul_add<T: Real>(&self, x: &[T], y: &mut [T]) {
        let n = self.n;
        let (x, y) = (&x[..n], &mut y[..n]);
        let mut start = 0;
        for i in 0..n {
            let row = &self.a[start..start + n - i];
            start += n - i;
            let xi = x[i];
            let (ys, xs) = (&mut y[i + 1..], &x[i + 1..]);
            // Four partial sums of row i's dot product (independent chains), while the
            // same entries scatter x_i into the rows below.
            let mut s = [T::from(0.0); 4];
            let (head, tail) = (&row[1..], (n - i - 1) % 4);
            let body = head.len() - tail;
            for ((yc, xc), ac) in ys[..body]
                .chunks_exact_mut(4)
                .zip(xs[..body].chunks_exact(4))
                .zip(head[..body].chunks_exact(4))
            {
                for k in 0..4 {
                    s[k] += xc[k] * ac[k];
                    yc[k] += xi * ac[k];
                }
            }
            for ((yj, xj), aj) in ys[body..].iter_mut().zip(&xs[body..]).zip(&head[body..]) {
                s[0] += *xj * *aj;
                *yj += xi * *aj;
            }
            y[i] += xi * row[0] + ((s[0] + s[1]) + (s[2] + s[3]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn val_packed_product_equals_the_full_product() {
        for n in [1usize, 2, 5, 9, 31] {
            let m = DMatrix::from_fn(n, n, |i, j| {
                let (a, b) = (i.min(j) as f64, i.max(j) as f64);
                (0.3 * a + 1.1).sin() + 0.05 * b
            });
            let x: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).cos()).collect();
            let p = SymPacked::from_upper(&m, -2.0);
            assert_eq!(p.stored(), n * (n + 1) / 2);
            let mut y = vec![1.0; n];
            p.mul_add(&x, &mut y);
            let full = &m * nalgebra::DVector::from_vec(x.clone());
            for i in 0..n {
                let want = 1.0 - 2.0 * full[i];
                assert!((y[i] - want).abs() < 1e-13 * (1.0 + want.abs()), "n = {n}");
            }
            // Over duals: the value and the derivative parts are the same product.
            let xd: Vec<Dual64> = x.iter().map(|&v| Dual64::new(v, 2.0 * v)).collect();
            let mut yd = vec![Dual64::from(0.0); n];
            p.mul_add(&xd, &mut yd);
            for i in 0..n {
                assert!((yd[i].re - (y[i] - 1.0)).abs() < 1e-13 * (1.0 + y[i].abs()));
                assert!((yd[i].eps - 2.0 * (y[i] - 1.0)).abs() < 1e-12 * (1.0 + y[i].abs()));
            }
        }
    }
}
