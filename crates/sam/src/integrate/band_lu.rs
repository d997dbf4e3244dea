//! A banded LU factorization with partial pivoting (row interchanges), as LAPACK's dgbtrf
//! and dgbtrs do it (Anderson et al., LAPACK Users' Guide, 3rd ed., SIAM 1999, §2.4 and
//! §5.1.3): for the band B of the structured Newton solve ([`super::structured_lu`]), and
//! for its small dense Woodbury matrix S as a full band.

/// A banded LU with partial pivoting (row interchanges, as LAPACK's dgbtrf): the band of an
/// m-square matrix with kl sub- and ku super-diagonals; U gets kl + ku super-diagonals.
pub(super) struct BandLu {
    m: usize,
    /// Sub-diagonals (the band's half-width).
    pub(super) kl: usize,
    /// Entries per stored row, 2kl + ku + 1.
    width: usize,
    /// Row i holds columns i − kl ..= i + kl + ku.
    ab: Vec<f64>,
    /// The row interchanged with row k at step k.
    pub(super) pivot: Vec<usize>,
    /// L's multipliers of step k (rows k + 1 ..= k + kl, zero past the last row) at
    /// k·kl .. (k + 1)·kl: the same numbers as L's column in `ab`, stored contiguously so
    /// that the forward substitution reads them in order.
    lower: Vec<f64>,
}

/// Σ a_i b_i over two slices of one length, in four interleaved partial sums (so the
/// compiler may keep them in vector registers).
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    for (x, y) in ar.iter().zip(br) {
        s[0] += x * y;
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

/// y ← y − a x over two slices of one length.
#[inline]
pub(super) fn sub_scaled(y: &mut [f64], a: f64, x: &[f64]) {
    y.iter_mut().zip(x).for_each(|(yi, xi)| *yi -= a * xi);
}

impl BandLu {
    /// Factors the m-square matrix with entries `entry(r, s)` for |r − s| ≤ `b` (zero
    /// elsewhere); `None` if a pivot is zero or not finite.
    pub(super) fn new(m: usize, b: usize, entry: impl Fn(usize, usize) -> f64) -> Option<BandLu> {
        let (kl, ku) = (b, b);
        let width = 2 * kl + ku + 1;
        let mut lu = BandLu {
            m,
            kl,
            width,
            ab: vec![0.0; m * width],
            pivot: vec![0; m],
            lower: vec![0.0; m * kl],
        };
        for r in 0..m {
            for s in r.saturating_sub(b)..=(r + b).min(m - 1) {
                let at = lu.at(r, s);
                lu.ab[at] = entry(r, s);
            }
        }
        for k in 0..m {
            let last = (k + kl).min(m - 1);
            let mut p = k;
            let mut best = lu.ab[lu.at(k, k)].abs();
            for i in k + 1..=last {
                let v = lu.ab[lu.at(i, k)].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            lu.pivot[k] = p;
            let end = (k + kl + ku).min(m - 1);
            if p != k {
                for j in k..=end {
                    let (a, b) = (lu.at(k, j), lu.at(p, j));
                    lu.ab.swap(a, b);
                }
            }
            let d = lu.ab[lu.at(k, k)];
            for i in k + 1..=last {
                let at = lu.at(i, k);
                let l = lu.ab[at] / d;
                lu.ab[at] = l;
                lu.lower[k * kl + (i - k - 1)] = l;
                if l != 0.0 {
                    // Row i's columns k + 1 ..= end less l times row k's (rows i > k lie
                    // after row k in `ab`).
                    let (ki, ii) = (lu.at(k, k + 1), lu.at(i, k + 1));
                    let (head, tail) = lu.ab.split_at_mut(ii);
                    sub_scaled(&mut tail[..end - k], l, &head[ki..ki + end - k]);
                }
            }
        }
        Some(lu)
    }

    /// Where entry (i, j) is stored (i − kl ≤ j ≤ i + kl + ku).
    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        i * self.width + j + self.kl - i
    }

    /// x ← A⁻¹ x.
    pub(super) fn solve(&self, x: &mut [f64]) {
        let (m, kl, up) = (self.m, self.kl, self.width - 1 - self.kl);
        for k in 0..m {
            x.swap(k, self.pivot[k]);
            let xk = x[k];
            if xk != 0.0 {
                let last = (k + kl).min(m - 1);
                let l = &self.lower[k * kl..k * kl + (last - k)];
                sub_scaled(&mut x[k + 1..=last], xk, l);
            }
        }
        for i in (0..m).rev() {
            let end = (i + up).min(m - 1);
            let row = &self.ab[self.at(i, i)..self.at(i, i) + 1 + (end - i)];
            let s = dot(&row[1..], &x[i + 1..=end]);
            x[i] = (x[i] - s) / row[0];
        }
    }

    /// x ← A⁻ᵀ x: A = M⁻¹U with M = L_{m−1}⁻¹P_{m−1}…L_0⁻¹P_0, so Aᵀx = b is Uᵀz = b, then
    /// x = P_0 L_0⁻ᵀ … P_{m−1} L_{m−1}⁻ᵀ z.
    pub(super) fn solve_transpose(&self, x: &mut [f64]) {
        let (m, kl, up) = (self.m, self.kl, self.width - 1 - self.kl);
        for i in 0..m {
            let s: f64 = (i.saturating_sub(up)..i)
                .map(|j| self.ab[self.at(j, i)] * x[j])
                .sum();
            x[i] = (x[i] - s) / self.ab[self.at(i, i)];
        }
        for k in (0..m).rev() {
            let s: f64 = (k + 1..=(k + kl).min(m - 1))
                .map(|i| self.ab[self.at(i, k)] * x[i])
                .sum();
            x[k] -= s;
            x.swap(k, self.pivot[k]);
        }
    }
}
