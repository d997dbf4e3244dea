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
    /// W, n × 6, column-major.
    w: DMatrix<f64>,
    /// Y = M̄⁻¹W, n × 6.
    y: DMatrix<f64>,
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
        Some(Woodbury {
            m_bar: chol,
            w,
            y,
            g,
        })
    }

    /// x ← U⁻¹ x, over `f64` or a dual number.
    pub(super) fn solve_in_place<T: Real>(&self, x: &mut [T]) {
        self.m_bar.solve_in_place(x);
        let mut t = [T::from(0.0); 6];
        for (k, tk) in t.iter_mut().enumerate() {
            for (xi, &wi) in x.iter().zip(self.w.column(k).iter()) {
                *tk += *xi * wi;
            }
        }
        for k in 0..6 {
            let mut s = T::from(0.0);
            for l in 0..6 {
                s += t[l] * self.g[(k, l)];
            }
            for (xi, &yi) in x.iter_mut().zip(self.y.column(k).iter()) {
                *xi += s * yi;
            }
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
        let (n, b, w) = (self.n, self.b, 2 * self.b + 1);
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            let j1 = (i + b).min(n - 1);
            let row = &self.a[i * w..(i + 1) * w];
            let mut s = T::from(0.0);
            for j in j0..=j1 {
                s += x[j] * row[j + b - i];
            }
            y[i] += s;
        }
    }
}
