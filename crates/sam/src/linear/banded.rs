//! Cholesky factors of symmetric positive definite band matrices, and U's Woodbury solve.
//!
//! The structured engine ([`super::structured`]) solves U q̈ = b with U = M̄ − W D Wᵀ
//! ((49), with M̃ = M̄ − m c cᵀ and the rank-3 term h̃ Ĩ⁻¹ h̃ᵀ): M̄ is banded (each
//! body couples the few coordinates it depends on), W = [c_1 c_2 c_3 h̃_1 h̃_2 h̃_3]
//! (n × 6) and D = diag(m, m, m, 1/I_1, 1/I_2, 1/I_3). By the Woodbury identity
//!
//! ```text
//! U⁻¹ = M̄⁻¹ + M̄⁻¹W (D⁻¹ − WᵀM̄⁻¹W)⁻¹ WᵀM̄⁻¹
//! ```
//!
//! so with Y = M̄⁻¹W and G = (D⁻¹ − WᵀY)⁻¹ formed once, a solve costs one banded
//! substitution and 24n more operations: O(n b) for band half-width b.

use crate::scalar::Real;
use nalgebra::{DMatrix, SMatrix};

/// L of M = L Lᵀ for a band matrix, row i holding L_{i, i−b..=i}.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BandCholesky {
    n: usize,
    b: usize,
    /// Row-major, n × (b + 1); entry (i, k) is L_{i, i − b + k}.
    l: Vec<f64>,
}

/// The half-bandwidth of a square matrix: the largest |i − j| with m_ij ≠ 0.
pub(super) fn half_bandwidth(m: &DMatrix<f64>) -> usize {
    let n = m.nrows();
    let mut b = 0;
    for j in 0..n {
        for i in 0..n {
            if m[(i, j)] != 0.0 {
                b = b.max(i.abs_diff(j));
            }
        }
    }
    b
}

impl BandCholesky {
    /// Factors the band of `m` (half-width `b`); None if it is not positive definite.
    pub(super) fn new(m: &DMatrix<f64>, b: usize) -> Option<Self> {
        Self::from_fn(m.nrows(), b, |i, j| m[(i, j)])
    }

    /// Factors the n × n symmetric band matrix whose entry (i, j), j ≤ i ≤ j + b, is
    /// `entry(i, j)` (nothing outside the band is asked for: O(n b) memory, O(n b²)
    /// operations); None if it is not positive definite.
    pub(crate) fn from_fn(n: usize, b: usize, entry: impl Fn(usize, usize) -> f64) -> Option<Self> {
        let w = b + 1;
        let mut l = vec![0.0; n * w];
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            for j in j0..=i {
                let mut s = entry(i, j);
                let k0 = j0.max(j.saturating_sub(b));
                for k in k0..j {
                    s -= l[i * w + (k + b - i)] * l[j * w + (k + b - j)];
                }
                if i == j {
                    if !(s > 0.0 && s.is_finite()) {
                        return None;
                    }
                    l[i * w + b] = s.sqrt();
                } else {
                    l[i * w + (j + b - i)] = s / l[j * w + b];
                }
            }
        }
        Some(BandCholesky { n, b, l })
    }

    /// x ← M⁻¹ x, over `f64` or a dual number.
    pub(crate) fn solve_in_place<T: Real>(&self, x: &mut [T]) {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        for i in 0..n {
            let mut s = x[i];
            for k in i.saturating_sub(b)..i {
                s -= x[k] * self.l[i * w + (k + b - i)];
            }
            x[i] = s / self.l[i * w + b];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in i + 1..n.min(i + b + 1) {
                s -= x[k] * self.l[k * w + (i + b - k)];
            }
            x[i] = s / self.l[i * w + b];
        }
    }
}

/// U⁻¹ by Woodbury: M̄'s band factor, Y = M̄⁻¹W and G = (D⁻¹ − WᵀY)⁻¹ (module doc).
#[derive(Debug, Clone)]
pub(super) struct Woodbury {
    m_bar: BandCholesky,
    /// W by rows, n × 6.
    w: Vec<[f64; 6]>,
    /// Y = M̄⁻¹W by rows, n × 6.
    y: Vec<[f64; 6]>,
    /// G, 6 × 6.
    g: SMatrix<f64, 6, 6>,
}

impl Woodbury {
    /// Factors U = M̄ − W diag(d) Wᵀ; None if M̄ or the capacitance matrix is singular.
    pub(super) fn new(
        m_bar: &DMatrix<f64>,
        b: usize,
        w: DMatrix<f64>,
        d: [f64; 6],
    ) -> Option<Self> {
        let chol = BandCholesky::new(m_bar, b)?;
        let mut y = w.clone();
        for k in 0..6 {
            let mut col: Vec<f64> = y.column(k).iter().copied().collect();
            chol.solve_in_place(&mut col);
            y.column_mut(k).copy_from_slice(&col);
        }
        let wty = w.transpose() * &y;
        let cap = SMatrix::<f64, 6, 6>::from_fn(|i, j| {
            let dinv = if i == j { 1.0 / d[i] } else { 0.0 };
            dinv - wty[(i, j)]
        });
        let g = cap.try_inverse()?;
        let rows = |m: &DMatrix<f64>| -> Vec<[f64; 6]> {
            (0..m.nrows())
                .map(|i| std::array::from_fn(|k| m[(i, k)]))
                .collect()
        };
        Some(Woodbury {
            m_bar: chol,
            w: rows(&w),
            y: rows(&y),
            g,
        })
    }

    /// x ← U⁻¹ x, over `f64` or a dual number: one band substitution, then t = Wᵀx and
    /// x += Y (G t) in one pass over the rows each.
    pub(super) fn solve_in_place<T: Real>(&self, x: &mut [T]) {
        self.m_bar.solve_in_place(x);
        let zero = T::from(0.0);
        let mut t = [zero; 6];
        for (xi, wi) in x.iter().zip(&self.w) {
            for k in 0..6 {
                t[k] += *xi * wi[k];
            }
        }
        let mut s = [zero; 6];
        for (k, sk) in s.iter_mut().enumerate() {
            for (l, tl) in t.iter().enumerate() {
                *sk += *tl * self.g[(k, l)];
            }
        }
        for (xi, yi) in x.iter_mut().zip(&self.y) {
            let mut v = zero;
            for k in 0..6 {
                v += s[k] * yi[k];
            }
            *xi += v;
        }
    }
}

/// A symmetric n × n band matrix of half-width b, stored by rows over the whole band
/// (entry (i, j), |i − j| ≤ b, at i (2b + 1) + (j + b − i)): O(n b) memory, products in
/// O(n b).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SymBand {
    n: usize,
    b: usize,
    a: Vec<f64>,
}

impl SymBand {
    /// The zero matrix.
    pub(crate) fn zeros(n: usize, b: usize) -> Self {
        SymBand {
            n,
            b,
            a: vec![0.0; n * (2 * b + 1)],
        }
    }

    /// Entry (i, j); zero outside the band.
    pub(crate) fn get(&self, i: usize, j: usize) -> f64 {
        if i.abs_diff(j) > self.b {
            0.0
        } else {
            self.a[i * (2 * self.b + 1) + (j + self.b - i)]
        }
    }

    /// Adds v to entry (i, j) only (the caller keeps the matrix symmetric). Panics outside
    /// the band (a programming error: every caller assembles element blocks that fit).
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) {
        assert!(i.abs_diff(j) <= self.b, "({i}, {j}) outside the band");
        self.a[i * (2 * self.b + 1) + (j + self.b - i)] += v;
    }

    /// y += A x, over `f64` or a dual number.
    pub(crate) fn mul_add<T: Real>(&self, x: &[T], y: &mut [T]) {
        mul_add_sum(&[(self, T::from(1.0))], x, y, (0..self.n).step_by(1));
    }
}

/// y_k += Σ_j c_j (A_j x)_i for the k-th row i of `rows`, the bands A_j of `terms` all of
/// one size and half-width, over `f64` or a dual number: one pass over x and the bands'
/// rows, nothing allocated; O(rows · b) per band.
pub(crate) fn mul_add_sum<T: Real>(
    terms: &[(&SymBand, T)],
    x: &[T],
    y: &mut [T],
    rows: std::iter::StepBy<std::ops::Range<usize>>,
) {
    let Some((first, _)) = terms.first() else {
        return;
    };
    let (n, b) = (first.n, first.b);
    assert!(
        terms.iter().all(|(a, _)| a.n == n && a.b == b),
        "bands of different shapes"
    );
    let w = 2 * b + 1;
    for (yk, i) in y.iter_mut().zip(rows) {
        let j0 = i.saturating_sub(b);
        let j1 = (i + b).min(n - 1);
        let (xs, start) = (&x[j0..=j1], i * w + (j0 + b - i));
        // Full rows of the beams' bands (b = 3), their length known: unrolled.
        *yk += match (b, <&[T; 7]>::try_from(xs)) {
            (3, Ok(x7)) => row_sum_7(terms, x7, start),
            _ => row_sum(terms, xs, start),
        };
    }
}

/// Σ_j c_j (row of A_j from `start`)·xs.
fn row_sum<T: Real>(terms: &[(&SymBand, T)], xs: &[T], start: usize) -> T {
    let mut acc = T::from(0.0);
    for (band, c) in terms {
        let row = &band.a[start..start + xs.len()];
        let mut s = T::from(0.0);
        for (xj, aj) in xs.iter().zip(row) {
            s += *xj * *aj;
        }
        acc += s * *c;
    }
    acc
}

/// [`row_sum`] for full rows of half-width 3: the same sums in the same order.
fn row_sum_7<T: Real>(terms: &[(&SymBand, T)], xs: &[T; 7], start: usize) -> T {
    let mut acc = T::from(0.0);
    for (band, c) in terms {
        let Ok(row) = <&[f64; 7]>::try_from(&band.a[start..start + 7]) else {
            return row_sum(terms, xs, start);
        };
        let mut s = T::from(0.0);
        for k in 0..7 {
            s += xs[k] * row[k];
        }
        acc += s * *c;
    }
    acc
}
