//! Symmetric dense matrices stored by their upper triangle, for the one coupling of a
//! beam that is dense by nature: modal-ratio damping, C = M Φ diag(2ζω) Φᵀ M
//! ([`crate::appendage`]). A product reads each stored entry once and uses it twice
//! (y_i += c_ij x_j and y_j += c_ij x_i), so it moves half the bytes of a full
//! matrix-vector product: n(n + 1)/2 entries, 1 MB at n = 500. The two bending planes
//! of a beam whose damping is the same in both share one triangle, applied to both planes'
//! vectors in the same pass ([`SymPacked::mul_add_pair`]): half the bytes again.

//!
//! Over dual numbers (the Jacobian's columns, [`crate::jacobian`]) a product is taken by
//! parts: the value part's product is remembered for the last value vector (every column
//! of one Jacobian has the same value part, the state, so the O(n²) product is done once
//! per Jacobian, not once per column), and the derivative part's product skips zero
//! entries (a column's direction e_j has one), O(n) per non-zero entry.

use crate::scalar::Real;
use nalgebra::DMatrix;
use std::sync::Mutex;

/// A symmetric n × n matrix, its upper triangle packed row by row: row i holds
/// a_{i,i..n} (n − i entries).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SymPacked {
    n: usize,
    a: Vec<f64>,
    /// The last value vectors multiplied over dual numbers, and their products.
    memo: Memo,
}

/// The value vectors (concatenated) of the last product over dual numbers and A times
/// each; derived from the matrix and its inputs, so any two compare equal and a clone
/// starts empty.
#[derive(Debug, Default)]
struct Memo(Mutex<Option<(Vec<f64>, Vec<f64>)>>);

impl Clone for Memo {
    fn clone(&self) -> Self {
        Memo::default()
    }
}

impl PartialEq for Memo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
        SymPacked {
            n,
            a,
            memo: Memo::default(),
        }
    }

    /// Entries stored, n(n + 1)/2.
    pub(crate) fn stored(&self) -> usize {
        self.a.len()
    }

    /// y += A x, over `f64` (one pass over the stored entries, nothing allocated) or a
    /// dual number (by parts, module doc).
    pub(crate) fn mul_add<T: Real>(&self, x: &[T], y: &mut [T]) {
        if T::from(0.0).derivative().is_some() {
            self.by_parts(&[x], &mut [y]);
        } else {
            self.mul_add_direct(x, y);
        }
    }

    /// y += A x and v += A u, over `f64` in one pass over the stored entries (each entry
    /// read once for both), each sum in the order of [`SymPacked::mul_add`], so bit for bit
    /// its results; over a dual number by parts (module doc).
    pub(crate) fn mul_add_pair<T: Real>(&self, x: &[T], y: &mut [T], u: &[T], v: &mut [T]) {
        if T::from(0.0).derivative().is_some() {
            self.by_parts(&[x, u], &mut [y, v]);
        } else {
            self.mul_add_pair_direct(x, y, u, v);
        }
    }

    /// y_k += A x_k over dual numbers: the value parts' products from the memo (or formed
    /// and remembered), the derivative parts' by [`SymPacked::mul_add_sparse`].
    fn by_parts<T: Real>(&self, x: &[&[T]], y: &mut [&mut [T]]) {
        let n = self.n;
        let key: Vec<f64> = x.iter().flat_map(|v| v[..n].iter().map(T::value)).collect();
        let values = self.values_of(&key);
        let mut d = vec![0.0; n];
        for (k, (xv, yv)) in x.iter().zip(y.iter_mut()).enumerate() {
            let eps: Vec<f64> = xv[..n]
                .iter()
                .map(|a| a.derivative().unwrap_or(0.0))
                .collect();
            d.fill(0.0);
            self.mul_add_sparse(&eps, &mut d);
            for ((yi, vi), di) in yv[..n].iter_mut().zip(&values[k * n..]).zip(&d) {
                let eps_i = yi.derivative().unwrap_or(0.0) + di;
                *yi = T::with_parts(yi.value() + vi, eps_i);
            }
        }
    }

    /// A x_k for the value vectors x_k concatenated in `key`, concatenated: remembered
    /// from the last call with the same `key`, else formed (and remembered).
    fn values_of(&self, key: &[f64]) -> Vec<f64> {
        if let Ok(memo) = self.memo.0.lock() {
            if let Some((k, v)) = memo.as_ref() {
                if k.as_slice() == key {
                    return v.clone();
                }
            }
        }
        let n = self.n;
        let mut out = vec![0.0; key.len()];
        if n > 0 && key.len() == 2 * n {
            let ((x, u), (y, v)) = (key.split_at(n), out.split_at_mut(n));
            self.mul_add_pair_direct(x, y, u, v);
        } else if n > 0 {
            for (x, y) in key.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
                self.mul_add_direct(x, y);
            }
        }
        if let Ok(mut memo) = self.memo.0.lock() {
            *memo = Some((key.to_vec(), out.clone()));
        }
        out
    }

    /// y += A x over `f64`, by columns of A where x has few non-zero entries (O(n) each:
    /// a Jacobian column's direction has one), else as [`SymPacked::mul_add`].
    fn mul_add_sparse(&self, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        let nonzero = x[..n].iter().filter(|v| **v != 0.0).count();
        if nonzero == 0 {
            return;
        }
        if nonzero * 8 > n {
            self.mul_add_direct(x, y);
            return;
        }
        for (j, &xj) in x[..n].iter().enumerate().filter(|(_, v)| **v != 0.0) {
            // Column j above the diagonal: a_ij (i < j) at row i's start + j − i.
            let mut start = 0;
            for (i, yi) in y[..j].iter_mut().enumerate() {
                *yi += self.a[start + j - i] * xj;
                start += n - i;
            }
            // Row j: a_jk, k ≥ j.
            let row = &self.a[start..start + n - j];
            y[j..n]
                .iter_mut()
                .zip(row)
                .for_each(|(yk, a)| *yk += a * xj);
        }
    }

    /// y += A x, one pass over the stored entries, nothing allocated.
    fn mul_add_direct<T: Real>(&self, x: &[T], y: &mut [T]) {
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

    /// y += A x and v += A u in one pass over the stored entries.
    fn mul_add_pair_direct<T: Real>(&self, x: &[T], y: &mut [T], u: &[T], v: &mut [T]) {
        let n = self.n;
        let (x, y, u, v) = (&x[..n], &mut y[..n], &u[..n], &mut v[..n]);
        let mut start = 0;
        for i in 0..n {
            let row = &self.a[start..start + n - i];
            start += n - i;
            let (xi, ui) = (x[i], u[i]);
            let (ys, xs) = (&mut y[i + 1..], &x[i + 1..]);
            let (vs, us) = (&mut v[i + 1..], &u[i + 1..]);
            let mut s = [T::from(0.0); 4];
            let mut t = [T::from(0.0); 4];
            let (head, tail) = (&row[1..], (n - i - 1) % 4);
            let body = head.len() - tail;
            for (((yc, xc), (vc, uc)), ac) in ys[..body]
                .chunks_exact_mut(4)
                .zip(xs[..body].chunks_exact(4))
                .zip(
                    vs[..body]
                        .chunks_exact_mut(4)
                        .zip(us[..body].chunks_exact(4)),
                )
                .zip(head[..body].chunks_exact(4))
            {
                for k in 0..4 {
                    s[k] += xc[k] * ac[k];
                    yc[k] += xi * ac[k];
                    t[k] += uc[k] * ac[k];
                    vc[k] += ui * ac[k];
                }
            }
            for (((yj, xj), (vj, uj)), aj) in ys[body..]
                .iter_mut()
                .zip(&xs[body..])
                .zip(vs[body..].iter_mut().zip(&us[body..]))
                .zip(&head[body..])
            {
                s[0] += *xj * *aj;
                *yj += xi * *aj;
                t[0] += *uj * *aj;
                *vj += ui * *aj;
            }
            y[i] += xi * row[0] + ((s[0] + s[1]) + (s[2] + s[3]));
            v[i] += ui * row[0] + ((t[0] + t[1]) + (t[2] + t[3]));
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
            // By parts over duals with a one-entry direction (a Jacobian column), twice
            // with the same value part (the second from the memo): A v̇ = column j of A.
            for j in [0, n / 2, n - 1] {
                for _ in 0..2 {
                    let xs: Vec<Dual64> = x
                        .iter()
                        .enumerate()
                        .map(|(i, &v)| Dual64::new(v, if i == j { 1.0 } else { 0.0 }))
                        .collect();
                    let mut ys = vec![Dual64::from(0.0); n];
                    p.mul_add(&xs, &mut ys);
                    for i in 0..n {
                        assert!((ys[i].re - (y[i] - 1.0)).abs() < 1e-13 * (1.0 + y[i].abs()));
                        let want = -2.0 * m[(i, j)];
                        assert!((ys[i].eps - want).abs() < 1e-13 * (1.0 + want.abs()));
                    }
                }
            }
            // Two vectors in one pass: each the single product, bit for bit.
            let x2: Vec<f64> = x.iter().map(|v| 1.0 - 3.0 * v).collect();
            let (mut y1, mut y2, mut z2) = (vec![1.0; n], vec![0.5; n], vec![0.5; n]);
            p.mul_add_pair(&x, &mut y1, &x2, &mut y2);
            p.mul_add(&x2, &mut z2);
            assert_eq!(y1, y, "n = {n}");
            assert_eq!(y2, z2, "n = {n}");
        }
    }
}
