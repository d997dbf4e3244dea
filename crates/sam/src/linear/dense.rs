//! The dense linear engine: every coefficient tensor of (50)–(52) premultiplied by U⁻¹
//! once, so a right-hand side is one contraction, O(n²), for any coupling.
//!
//! X, Y and Z of (54) depend on the state only through η and η̇ = η × ω, linearly or
//! quadratically, so each is a fixed tensor contracted with η:
//!
//! ```text
//! U⁻¹X q̇ = Σ_j η_j U⁻¹X1_j q̇ + U⁻¹D̃_{u,ṙ} q̇                                        (50)
//! U⁻¹Y q  = Σ_j η̇_j U⁻¹Y1_j q + Σ_{j≤l} η_j η_l U⁻¹Y2_{jl} q + U⁻¹(−Ṽ_{,ur} + D̃_{u,r}) q (51)
//! U⁻¹Z    = Σ_j η̇_j U⁻¹Z1_j + Σ_{j≤l} η_j η_l U⁻¹Z2_{jl} − U⁻¹Ṽ_{,u}                   (52)
//! ```
//!
//! The blocks are stored row by row of q̈ (one contiguous column of [`Dense::p`] per u), so
//! a right-hand side takes, for each u, the dot product of that row with the coefficient
//! vector w = [c_z | c_x ⊗ q̇ | c_z ⊗ q] (14n + 10 numbers). For n ≤ 4 the loops have
//! lengths known at compile time (fully unrolled, nothing formed); beyond, w is formed once
//! (on the stack up to n = 16; beyond, one allocation against 14n² operations).

use crate::jet::Mat3;
use crate::model::Tilde;
use crate::scalar::Real;
use nalgebra::{DMatrix, Vector3};

/// Pairs (j, l), j ≤ l, for quadratic forms in η.
pub(super) const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// Coefficient vectors up to this length live on the stack (n ≤ 16: every n below
/// [`super::STRUCTURED_MIN_N`], where the dense engine is always used).
const STACK: usize = 10 + 14 * 16;

/// The dense engine's precomputed tensors.
#[derive(Debug, Clone)]
pub(super) struct Dense {
    n: usize,
    /// (10 + 14n) × n; column u is row u of [U⁻¹Z (10) | U⁻¹X blocks (4n) | U⁻¹Y blocks
    /// (10n)]: columns U⁻¹Z1_j (3), U⁻¹Z2_(jl) (6), U⁻¹Z0; [U⁻¹X1_1 | U⁻¹X1_2 | U⁻¹X1_3 |
    /// U⁻¹D̃_{u,ṙ}]; [U⁻¹Y1_j (3) | U⁻¹Y2_(jl) (6) | U⁻¹(−Ṽ_{,ur} + D̃_{u,r})].
    p: DMatrix<f64>,
}

impl Dense {
    /// Precomputes U⁻¹ times every coefficient tensor of (50)–(52) at q = 0.
    pub(super) fn new(t: &Tilde) -> Self {
        let mp = &t.mass;
        let n = mp.n;
        let i_inv = mp.inertia.diagonal().map(|x| 1.0 / x);
        let inv = Mat3::from_diagonal(&i_inv);
        let a = &mp.inertia_r;
        let h = &mp.h;
        let h_ur = &mp.h_ur;
        let zeros = || DMatrix::<f64>::zeros(n, n);
        let mut x1 = [zeros(), zeros(), zeros()];
        let mut y1 = [zeros(), zeros(), zeros()];
        let mut y2: [DMatrix<f64>; 6] = std::array::from_fn(|_| zeros());
        let mut z = DMatrix::<f64>::zeros(n, 10);
        for u in 0..n {
            for r in 0..n {
                // (50): vector whose j-th component, over I_j, multiplies η_j.
                let xv = (h_ur[r][u] - h_ur[u][r]) + a[r] * inv * h[u] - a[u] * inv * h[r];
                // (51), η̇ part.
                let yv = a[r] * inv * h[u] - h_ur[u][r];
                // (51), quadratic part.
                let ym = 0.5 * mp.inertia_rs[u][r] - a[u] * inv * a[r];
                for j in 0..3 {
                    x1[j][(u, r)] = xv[j] * i_inv[j];
                    y1[j][(u, r)] = yv[j] * i_inv[j];
                }
                for (k, &(j, l)) in PAIRS.iter().enumerate() {
                    let s = if j == l {
                        ym[(j, j)]
                    } else {
                        ym[(j, l)] + ym[(l, j)]
                    };
                    y2[k][(u, r)] = s * i_inv[j] * i_inv[l];
                }
            }
            for j in 0..3 {
                z[(u, j)] = -h[u][j] * i_inv[j]; // (52), η̇ part
            }
            for (k, &(j, l)) in PAIRS.iter().enumerate() {
                let s = if j == l {
                    a[u][(j, j)]
                } else {
                    2.0 * a[u][(j, l)]
                };
                z[(u, 3 + k)] = 0.5 * s * i_inv[j] * i_inv[l]; // (52), quadratic part
            }
            z[(u, 9)] = -t.forces.v_r[u]; // (52), −Ṽ_{,u}
        }
        let f = &t.forces;
        let y0 = -&f.v_rs + &f.d_rs;
        // U is symmetric positive definite (checked at load): factor it once.
        let chol = t.u.clone().cholesky();
        let solve = |m: &DMatrix<f64>| match &chol {
            Some(c) => c.solve(m),
            None => m.clone(),
        };
        let mut blocks = vec![solve(&z)];
        blocks.extend(x1.iter().map(solve));
        blocks.push(solve(&f.d_rsdot));
        blocks.extend(y1.iter().map(solve));
        blocks.extend(y2.iter().map(solve));
        blocks.push(solve(&y0));
        let p = hstack(&blocks).transpose();
        Dense { n, p }
    }

    /// q̈ from (54) given η, η̇, q and q̇, into `qdd`.
    #[inline(always)]
    pub(super) fn qdd<T: Real>(
        &self,
        eta: &Vector3<T>,
        eta_dot: &Vector3<T>,
        q: &[T],
        qd: &[T],
        qdd: &mut [T],
    ) {
        let len = 10 + 14 * self.n;
        // By q's length (= n), so that a caller who knows it at compile time gets the
        // unrolled arm alone.
        match q.len() {
            1 => return self.contract_fixed::<T, 1>(eta, eta_dot, q, qd, qdd),
            2 => return self.contract_fixed::<T, 2>(eta, eta_dot, q, qd, qdd),
            3 => return self.contract_fixed::<T, 3>(eta, eta_dot, q, qd, qdd),
            4 => return self.contract_fixed::<T, 4>(eta, eta_dot, q, qd, qdd),
            _ => {}
        }
        if len <= STACK {
            let mut w = [T::from(0.0); STACK];
            self.contract(eta, eta_dot, q, qd, qdd, &mut w[..len]);
        } else {
            let mut w = vec![T::from(0.0); len];
            self.contract(eta, eta_dot, q, qd, qdd, &mut w);
        }
    }

    /// (54) for a fixed, small n = `N`: the same sums as [`Dense::contract`], unrolled.
    #[inline(always)]
    fn contract_fixed<T: Real, const N: usize>(
        &self,
        eta: &Vector3<T>,
        eta_dot: &Vector3<T>,
        q: &[T],
        qd: &[T],
        qdd: &mut [T],
    ) {
        let len = 10 + 14 * N;
        let (q, qd) = (&q[..N], &qd[..N]);
        let (cz, cx) = coefficients(eta, eta_dot);
        let data = self.p.as_slice();
        for (u, out) in qdd[..N].iter_mut().enumerate() {
            let row = &data[u * len..u * len + len];
            let (pz, rest) = row.split_at(10);
            let (px, py) = rest.split_at(4 * N);
            let mut acc = T::from(0.0);
            for k in 0..10 {
                let mut s = T::from(pz[k]);
                for r in 0..N {
                    s += q[r] * py[k * N + r];
                }
                acc += cz[k] * s;
            }
            for k in 0..4 {
                let mut s = T::from(0.0);
                for r in 0..N {
                    s += qd[r] * px[k * N + r];
                }
                acc += cx[k] * s;
            }
            *out = acc; // (54)
        }
    }

    fn contract<T: Real>(
        &self,
        eta: &Vector3<T>,
        eta_dot: &Vector3<T>,
        q: &[T],
        qd: &[T],
        qdd: &mut [T],
        w: &mut [T],
    ) {
        let n = self.n;
        let (cz, rest) = w.split_at_mut(10);
        let (wx, wy) = rest.split_at_mut(4 * n);
        let (c10, cx) = coefficients(eta, eta_dot);
        cz.copy_from_slice(&c10);
        for (k, c) in cx.iter().enumerate() {
            for (o, &v) in wx[k * n..(k + 1) * n].iter_mut().zip(qd) {
                *o = *c * v;
            }
        }
        for (k, c) in cz.iter().enumerate() {
            for (o, &v) in wy[k * n..(k + 1) * n].iter_mut().zip(q) {
                *o = *c * v;
            }
        }
        let data = self.p.as_slice();
        let len = w.len();
        for (u, out) in qdd.iter_mut().enumerate() {
            let mut acc = T::from(0.0);
            for (&wi, &pi) in w.iter().zip(&data[u * len..(u + 1) * len]) {
                acc += wi * pi;
            }
            *out = acc; // (54)
        }
    }
}

/// The coefficients of (54)'s blocks (module doc): c_z = [η̇ (3), η_j η_l over
/// [`PAIRS`] (6), 1] and c_x = [η (3), 1].
fn coefficients<T: Real>(eta: &Vector3<T>, eta_dot: &Vector3<T>) -> ([T; 10], [T; 4]) {
    let mut cz = [T::from(0.0); 10];
    for j in 0..3 {
        cz[j] = eta_dot[j];
    }
    for (k, &(j, l)) in PAIRS.iter().enumerate() {
        cz[3 + k] = eta[j] * eta[l];
    }
    cz[9] = T::from(1.0);
    (cz, [eta[0], eta[1], eta[2], T::from(1.0)])
}

/// Blocks side by side (all with the same number of rows).
fn hstack(blocks: &[DMatrix<f64>]) -> DMatrix<f64> {
    let rows = blocks.first().map_or(0, |b| b.nrows());
    let cols: usize = blocks.iter().map(|b| b.ncols()).sum();
    let mut out = DMatrix::zeros(rows, cols);
    let mut c0 = 0;
    for b in blocks {
        out.columns_mut(c0, b.ncols()).copy_from(b);
        c0 += b.ncols();
    }
    out
}
