//! A structured approximate factorization of the reduced Newton matrix Ã ([`super::newton`])
//! of large nodal models: a banded LU times a low-rank correction, so that each solve costs
//! O(m·(b + k)) instead of the dense LU's O(m²) (m = n + 4 unknowns, b the bandwidth, k the
//! rank), and reads a few MB less than the dense LU's 8 MB at n = 1000.
//!
//! Ã = I + cU⁻¹(C + G) + c²U⁻¹K + … of a nodal boom is banded plus low rank to a good
//! approximation: the condensed beam stiffness falls off geometrically away from the
//! diagonal (the inverse of a banded matrix: by about 0.27 a node on large_boom), the
//! gyroscopic terms stay within a node, modal damping (C = MΦ diag(2ζω) ΦᵀM, dense) is
//! largest near the diagonal and smooth away from it, and the rest is the rigid-body
//! coupling (U is M̃ less a rank-3 term, the A_u Ĩ⁻¹ A_r terms are rank 3) and the four
//! attitude unknowns' rows and columns. With B the band of Ã (|r − s| ≤ b, [`bandwidth`])
//! and E = B⁻¹(Ã − B),
//!
//! ```text
//! Ã = B (I + E),   E ≈ Q W  (Q orthonormal m × k, W = QᵀE),   P = B (I + Q W)
//! P⁻¹ = (I − Q S⁻¹ W) B⁻¹,   S = I_k + W Q   (Woodbury)
//! ```
//!
//! Q comes from an adaptive randomized range finder on E (Halko, Martinsson & Tropp, "Finding
//! structure with randomness", SIAM Review 53 (2011) 217–288, Algorithms 4.2 and 4.3, with
//! the a-posteriori bound (4.3): ‖(I − QQᵀ)E‖ ≤ 10·√(2/π)·maxᵢ ‖(I − QQᵀ)Eωᵢ‖ with
//! probability 1 − 10⁻ʳ for r Gaussian probes ωᵢ), until that bound is below
//! [`CONTRACTION`], a round no longer halves it, or k reaches m/8. Then
//! P⁻¹Ã − I = (I + QW)⁻¹(E − QW) is small: it is the contraction Newton's iteration gets
//! from the approximation. The iteration's residual is the exact F, so the converged answer
//! is not changed, only (in principle) the iteration count; the contraction ρ(I − P⁻¹A) is
//! measured on the whole A by the power method ([`contraction`], in [`super::newton`]) and
//! the dense LU used instead above [`ACCEPTED`]. (Taking modal damping out of B, since it is
//! at most ζ of Ã per mode, was tried and is worse: ρ ≈ ζ = 0.01 against about 10⁻⁵ with
//! the damping's band kept in B.)
//!
//! The coupling A_KE of the eliminated q rows (m × n) is compressed the same way, without
//! preconditioning: its columns are −c ∂f/∂q, the stiffness (banded about the q̇ of the
//! same coordinate) plus the rank-3 rigid terms and the attitude rows.
//!
//! The path is tried only where it can pay ([`StructuredLu::try_new`] returns `None`
//! otherwise and the dense LU is used): m of at least [`MIN_SIZE`], a band found of at
//! most [`MAX_BAND`] (and m/4), ranks of at most m/8.

use super::band_lu::{dot, sub_scaled, BandLu};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// Smallest reduced size tried: below it the dense LU is cheap.
const MIN_SIZE: usize = 200;
/// Widest band tried.
const MAX_BAND: usize = 64;
/// The band ends where its geometric tail is below this ([`bandwidth`]).
const BAND_TAIL: f64 = 1e-4;
/// Offsets per window of the band's profile ([`bandwidth`]).
const BAND_WINDOW: usize = 4;
/// The fall per window below which the profile counts as the band's geometric tail.
const DECAY: f64 = 0.3;
/// The bound on ‖E − QQᵀE‖ at which the range finder stops.
const CONTRACTION: f64 = 1e-3;
/// The largest contraction ρ(I − P⁻¹A) accepted ([`contraction`]): above it the dense LU
/// is used. A reused factorization's stale c (diffsol refactors when h has changed by
/// 30 %) contracts by up to 0.3 already.
pub(super) const ACCEPTED: f64 = 5e-2;
/// The bound on ‖R − QQᵀR‖ of the coupling's remainder R the range finder aims at (in the
/// unit of A's identity, as [`BAND_TAIL`]; it stops earlier when a round no longer halves
/// the bound).
const COUPLING_TOL: f64 = 1e-6;
/// The largest such bound accepted for the coupling. An error δ of A_KE adds about ‖Ã⁻¹δ‖
/// ≤ ‖δ‖ to Newton's contraction; Halko's bound overstates a flat remainder's norm several
/// times, and the contraction measured on the whole A decides.
const COUPLING_ACCEPTED: f64 = 0.5;
/// Power-method steps of the contraction's measurement.
const POWER_STEPS: usize = 8;
/// Probe vectors per round of the range finder.
const BLOCK: usize = 8;

/// SplitMix64 (Steele, Lea & Flood 2014), for reproducible Gaussian probes.
struct Probes(u64);

impl Probes {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        // In (0, 1]: 53 random bits.
        ((z >> 11) as f64 + 1.0) / (1_u64 << 53) as f64
    }

    /// A standard normal deviate (Box–Muller).
    fn gaussian(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// An orthonormal basis Q (as columns) of the range of `x` with ‖(I − QQᵀ)x‖₂ below `tol`
/// by the bound of Halko et al. (4.3) (module documentation), or at most `k_max` columns,
/// or (if `stall`) once a round of [`BLOCK`] columns no longer halves the bound; and that
/// bound for the Q returned.
fn range(
    x: MatRef<'_, f64>,
    tol: f64,
    k_max: usize,
    stall: bool,
    probes: &mut Probes,
) -> (Mat<f64>, f64) {
    let (m, n) = (x.nrows(), x.ncols());
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut y = Mat::<f64>::zeros(m, BLOCK);
    let mut bound = f64::INFINITY;
    loop {
        let previous = bound;
        let omega = Mat::from_fn(n, BLOCK, |_, _| probes.gaussian());
        matmul(y.as_mut(), Accum::Replace, x, omega.as_ref(), 1.0, Par::Seq);
        let mut block: Vec<Vec<f64>> = (0..BLOCK)
            .map(|j| (0..m).map(|i| y[(i, j)]).collect())
            .collect();
        for v in &mut block {
            project_out(&basis, v);
        }
        let largest = block.iter().map(|v| norm(v)).fold(0.0, f64::max);
        bound = 10.0 * (2.0 / std::f64::consts::PI).sqrt() * largest;
        let stalled = stall && bound > 0.5 * previous;
        if bound <= tol || stalled || basis.len() + BLOCK > k_max {
            break;
        }
        for mut v in block {
            let before = norm(&v);
            project_out(&basis, &mut v);
            let after = norm(&v);
            if after > 1e-10 * before && after > 0.0 {
                v.iter_mut().for_each(|x| *x /= after);
                basis.push(v);
            }
        }
    }
    (Mat::from_fn(m, basis.len(), |i, j| basis[j][i]), bound)
}

/// v ← (I − QQᵀ)v, twice (classical Gram–Schmidt with reorthogonalization).
fn project_out(basis: &[Vec<f64>], v: &mut [f64]) {
    for _ in 0..2 {
        for u in basis {
            let d: f64 = u.iter().zip(v.iter()).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(u).for_each(|(x, a)| *x -= d * a);
        }
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The band half-width b of `a`, if one of at most `max_band` (module documentation).
///
/// The entries of a nodal model's Ã fall off geometrically with the offset |r − s| (a
/// condensed beam stiffness is the inverse of a banded matrix: by about 0.27 a node for
/// large_boom's), until they reach the plateau of the low-rank terms, which the range
/// finder takes. Over windows of [`BAND_WINDOW`] offsets, p_w = the largest |Ã_rs| in the
/// window: while p_w falls by at least [`DECAY`] a window the geometric part dominates;
/// from the last such window the band is extended at the slowest rate seen until that
/// part is below [`BAND_TAIL`] (in the unit of A's identity).
///
/// Column s's diagonal is at row `center(s)` (s for Ã; partner[e] for A_KE).
fn bandwidth(
    a: MatRef<'_, f64>,
    center: &dyn Fn(usize) -> usize,
    max_band: usize,
) -> Option<usize> {
    let m = a.nrows();
    let windows = (max_band / BAND_WINDOW).min((m - 1) / BAND_WINDOW);
    let mut p_w = vec![0.0_f64; windows];
    for c in 0..a.ncols() {
        let (col, s) = (a.col(c), center(c));
        for (w, p) in p_w.iter_mut().enumerate() {
            for o in w * BAND_WINDOW + 1..=(w + 1) * BAND_WINDOW {
                for r in [s.checked_sub(o), Some(s + o).filter(|&r| r < m)]
                    .into_iter()
                    .flatten()
                {
                    *p = p.max(col[r].abs());
                }
            }
        }
    }
    if p_w.iter().any(|p| !p.is_finite()) {
        return None;
    }
    // The last window of the geometric fall, and the slowest rate of that fall (the
    // first ratio only when there is no other: it holds the near-diagonal stencil).
    let mut last = 0;
    let mut ratios = Vec::new();
    while last + 1 < windows && p_w[last] >= BAND_TAIL {
        let ratio = p_w[last + 1] / p_w[last];
        if ratio > DECAY {
            break;
        }
        ratios.push(ratio);
        last += 1;
    }
    if p_w.get(last).is_some_and(|&p| p < BAND_TAIL) {
        return Some(last * BAND_WINDOW);
    }
    let rate = ratios
        .iter()
        .skip(usize::from(ratios.len() > 1))
        .fold(0.0_f64, |a, &b| a.max(b));
    if rate <= 0.0 {
        return None;
    }
    // Windows more until p_w[last]·rateᵏ < BAND_TAIL.
    let more = ((BAND_TAIL / p_w[last]).ln() / rate.ln()).ceil().max(0.0) as usize;
    let b = (last + 1 + more) * BAND_WINDOW;
    (b <= max_band).then_some(b)
}

/// The coupling A_KE, exactly or as a band about each column's partner plus a low rank.
enum Coupling {
    /// A_KE itself.
    Dense(Mat<f64>),
    /// Entries (partner[e] + d − b, e) for d in 0..2b+1, column by column, and Q, W with
    /// the remainder = QW.
    Compressed {
        b: usize,
        partner: Vec<usize>,
        band: Vec<f64>,
        q: Mat<f64>,
        w: Mat<f64>,
    },
}

impl Coupling {
    fn new(a: MatRef<'_, f64>, partner: &[usize], probes: &mut Probes) -> Coupling {
        let (m, n) = (a.nrows(), a.ncols());
        let Some(b) = bandwidth(a, &|e| partner[e], MAX_BAND.min(m / 4)) else {
            return Coupling::Dense(a.to_owned());
        };
        let width = 2 * b + 1;
        let mut band = vec![0.0; n * width];
        let mut rest = a.to_owned();
        for (e, &p) in partner.iter().enumerate() {
            for r in p.saturating_sub(b)..=(p + b).min(m - 1) {
                band[e * width + r + b - p] = rest[(r, e)];
                rest[(r, e)] = 0.0;
            }
        }
        match range(rest.as_ref(), COUPLING_TOL, m / 8, true, probes) {
            (q, bound) if bound <= COUPLING_ACCEPTED => {
                let mut w = Mat::zeros(q.ncols(), n);
                matmul(
                    w.as_mut(),
                    Accum::Replace,
                    q.transpose(),
                    rest.as_ref(),
                    1.0,
                    Par::Seq,
                );
                Coupling::Compressed {
                    b,
                    partner: partner.to_vec(),
                    band,
                    q,
                    w,
                }
            }
            _ => Coupling::Dense(a.to_owned()),
        }
    }

    /// t ← t − A_KE x.
    fn subtract(&self, x: &[f64], t: &mut [f64]) {
        match self {
            Coupling::Dense(a) => subtract_times(a.as_ref(), x, t),
            Coupling::Compressed {
                b,
                partner,
                band,
                q,
                w,
            } => {
                let width = 2 * b + 1;
                let m = t.len();
                for (e, (&p, &xe)) in partner.iter().zip(x).enumerate() {
                    // Rows lo ..= hi of column e, stored from offset lo + b − p.
                    let (lo, hi) = (p.saturating_sub(*b), (p + b).min(m - 1));
                    let start = e * width + lo + b - p;
                    sub_scaled(&mut t[lo..=hi], xe, &band[start..start + hi + 1 - lo]);
                }
                let z = times(w.as_ref(), x);
                subtract_times(q.as_ref(), &z, t);
            }
        }
    }

    /// A_KEᵀ y.
    fn transpose_times(&self, y: &[f64]) -> Vec<f64> {
        match self {
            Coupling::Dense(a) => transpose_times(a.as_ref(), y),
            Coupling::Compressed {
                b,
                partner,
                band,
                q,
                w,
            } => {
                let width = 2 * b + 1;
                let m = y.len();
                let z = transpose_times(q.as_ref(), y);
                let mut out = transpose_times(w.as_ref(), &z);
                for (e, &p) in partner.iter().enumerate() {
                    let (lo, hi) = (p.saturating_sub(*b), (p + b).min(m - 1));
                    let start = e * width + lo + b - p;
                    out[e] += dot(&band[start..start + hi + 1 - lo], &y[lo..=hi]);
                }
                out
            }
        }
    }
}

/// Column j of `a` (column-major, as every matrix here is) as a slice.
fn column(a: MatRef<'_, f64>, j: usize) -> &[f64] {
    a.col(j)
        .try_as_col_major()
        .map(|c| c.as_slice())
        .expect("column-major matrix")
}

/// a x (a column-major).
fn times(a: MatRef<'_, f64>, x: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        sub_scaled(&mut out, -xj, column(a, j));
    }
    out
}

/// t ← t − a x.
fn subtract_times(a: MatRef<'_, f64>, x: &[f64], t: &mut [f64]) {
    for (j, &xj) in x.iter().enumerate() {
        if xj != 0.0 {
            sub_scaled(t, xj, column(a, j));
        }
    }
}

/// aᵀ y.
fn transpose_times(a: MatRef<'_, f64>, y: &[f64]) -> Vec<f64> {
    (0..a.ncols()).map(|j| dot(column(a, j), y)).collect()
}

/// P = B(I + QW) ≈ Ã and the coupling (module documentation).
pub(super) struct StructuredLu {
    band: BandLu,
    /// Q (m × k).
    q: Mat<f64>,
    /// W = QᵀB⁻¹(Ã − B) (k × m).
    w: Mat<f64>,
    /// S = I + WQ, factored (k × k, dense as a full band).
    small: Option<BandLu>,
    coupling: Coupling,
}

/// ρ(I − M A): the contraction that Newton's iteration on A gets from an approximate
/// inverse M (`solve`: x ← Mx), by [`POWER_STEPS`] steps of the power method from a
/// Gaussian start. The structured factor is used only where this is at most [`ACCEPTED`].
pub(super) fn contraction(a: MatRef<'_, f64>, solve: &dyn Fn(&mut [f64])) -> f64 {
    let mut probes = Probes(0x2026_1215);
    let mut x: Vec<f64> = (0..a.nrows()).map(|_| probes.gaussian()).collect();
    let mut ratio = 0.0;
    for _ in 0..POWER_STEPS {
        let size = norm(&x);
        if size == 0.0 || !size.is_finite() {
            return if size == 0.0 { 0.0 } else { f64::INFINITY };
        }
        x.iter_mut().for_each(|v| *v /= size);
        let mut y = times(a, &x);
        solve(&mut y);
        y.iter_mut().zip(&x).for_each(|(a, b)| *a = b - *a);
        ratio = norm(&y);
        x = y;
    }
    ratio
}

impl StructuredLu {
    /// The structured factor of `reduced` (Ã) and `coupling` (A_KE, whose column e is
    /// banded about row `partner[e]`), or `None` where the dense LU is the better choice.
    pub(super) fn try_new(
        reduced: MatRef<'_, f64>,
        coupling: MatRef<'_, f64>,
        partner: &[usize],
    ) -> Option<StructuredLu> {
        let m = reduced.nrows();
        if m < MIN_SIZE {
            return None;
        }
        let b = bandwidth(reduced, &|s| s, MAX_BAND.min(m / 4))?;
        let band = BandLu::new(m, b, |r, s| reduced[(r, s)])?;
        // E = B⁻¹(Ã − B), column by column: Ã's entries off the band.
        let mut e = Mat::<f64>::zeros(m, m);
        let mut column = vec![0.0; m];
        for s in 0..m {
            let col = reduced.col(s);
            for (r, x) in column.iter_mut().enumerate() {
                *x = if r.abs_diff(s) > b { col[r] } else { 0.0 };
            }
            band.solve(&mut column);
            e.col_mut(s)
                .iter_mut()
                .zip(&column)
                .for_each(|(x, y)| *x = *y);
        }
        let mut probes = Probes(0x5a4d_2026);
        let (q, _) = range(e.as_ref(), CONTRACTION, m / 8, true, &mut probes);
        let k = q.ncols();
        let mut w = Mat::zeros(k, m);
        matmul(
            w.as_mut(),
            Accum::Replace,
            q.transpose(),
            e.as_ref(),
            1.0,
            Par::Seq,
        );
        drop(e);
        let small = if k == 0 {
            None
        } else {
            let mut s = Mat::<f64>::identity(k, k);
            matmul(
                s.as_mut(),
                Accum::Add,
                w.as_ref(),
                q.as_ref(),
                1.0,
                Par::Seq,
            );
            Some(BandLu::new(k, k - 1, |i, j| s[(i, j)])?)
        };
        let coupling = Coupling::new(coupling, partner, &mut probes);
        Some(StructuredLu {
            band,
            q,
            w,
            small,
            coupling,
        })
    }

    /// t ← t − A_KE x.
    pub(super) fn subtract_coupling(&self, x: &[f64], t: &mut [f64]) {
        self.coupling.subtract(x, t);
    }

    /// A_KEᵀ y.
    pub(super) fn coupling_transpose(&self, y: &[f64]) -> Vec<f64> {
        self.coupling.transpose_times(y)
    }

    /// t ← P⁻¹ t, or P⁻ᵀ t.
    pub(super) fn solve(&self, t: &mut [f64], transpose: bool) {
        let Some(small) = &self.small else {
            if transpose {
                self.band.solve_transpose(t);
            } else {
                self.band.solve(t);
            }
            return;
        };
        if transpose {
            // P⁻ᵀ = B⁻ᵀ(I − Wᵀ S⁻ᵀ Qᵀ).
            let mut z = transpose_times(self.q.as_ref(), t);
            small.solve_transpose(&mut z);
            let wz = transpose_times(self.w.as_ref(), &z);
            t.iter_mut().zip(&wz).for_each(|(x, y)| *x -= y);
            self.band.solve_transpose(t);
        } else {
            // P⁻¹ = (I − Q S⁻¹ W) B⁻¹.
            self.band.solve(t);
            let mut z = times(self.w.as_ref(), t);
            small.solve(&mut z);
            subtract_times(self.q.as_ref(), &z, t);
        }
    }

    #[cfg(test)]
    /// The band half-width and the ranks of Ã's and the coupling's corrections (None:
    /// the coupling is kept dense).
    pub(super) fn shape(&self) -> (usize, usize, Option<usize>) {
        let coupling = match &self.coupling {
            Coupling::Dense(_) => None,
            Coupling::Compressed { q, .. } => Some(q.ncols()),
        };
        (self.band.kl, self.q.ncols(), coupling)
    }
}

#[cfg(test)]
mod tests;
