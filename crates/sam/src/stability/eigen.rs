//! The eigenvalues and eigenvectors of a reduced Jacobian, by shift-invert through faer's
//! dense eigendecomposition, and the tolerance each real part is judged with.
//!
//! A nodal boom's Jacobian spans many decades: at 500 lumped elements its fastest modes
//! are near 5e5 rad/s (|J| ≈ 4e12 through q̈ = −M⁻¹K q) while the nutation decays at
//! Re λ ≈ −5e-6 1/s. A backward-stable eigensolver applied to J itself finds each λ to an
//! absolute error near ε_mach |J| κ (κ the eigenvalue's condition): 1e-7 there, 2 % of
//! the nutation's real part. Applied to (J − σI)⁻¹ instead, the same solver finds
//! μ = 1/(λ − σ) to ε_mach |(J − σI)⁻¹| κ, so λ = σ + 1/μ has the error
//!
//! ```text
//! δλ ≈ |λ − σ|² δμ ≈ ε_mach κ |λ − σ|² |(J − σI)⁻¹|                              (E1)
//! ```
//!
//! small exactly for the slow modes near the imaginary axis that decide a verdict (the
//! shift-invert idea of Arnoldi methods, here with every eigenvalue taken densely). The
//! matrix is balanced first (diagonal similarity by powers of two, Parlett & Reinsch 1969;
//! exact, eigenvalues unchanged). σ = 0 unless J has an eigenvalue within [`AT_SHIFT`] Ω
//! of it (a neutral mode makes J singular), then σ = [`FALLBACK_SHIFT`] Ω.
//!
//! Cost: one LU, one inverse and one dense eigendecomposition of order 2n + 2, O(n³) time
//! and about 30 (2n + 2)² bytes; see [`super::MAX_N`].

use faer::linalg::solvers::DenseSolveCore;
use nalgebra::{Complex, DMatrix};

/// The real shifts tried after σ = 0 when J has an eigenvalue within [`AT_SHIFT`] Ω of the
/// shift (a neutral mode makes J singular), as fractions of Ω.
pub const FALLBACK_SHIFT: [f64; 2] = [0.012_345_678_9, -0.037_139_428_5];

/// An eigenvalue closer than this (times Ω) to the shift makes J − σI too nearly singular
/// for its inverse to be trusted: the next shift is tried.
pub const AT_SHIFT: f64 = 1e-6;

/// A real part counts as zero when it is within (E1)'s error with κ taken as
/// [`CONDITION_ALLOWANCE`]: |Re λ| ≤ [`CONDITION_ALLOWANCE`] ε_mach |λ − σ|² |(J − σI)⁻¹|_F.
///
/// The bound is what limits the accuracy of λ through the inverse; it is never below
/// [`CONDITION_ALLOWANCE`] ε_mach |λ − σ| (|(J − σI)⁻¹| ≥ 1/min|λ − σ|). sam once also
/// took every |Re λ| ≤ 1e-9 max(|λ|, Ω) as zero, a damping ratio of 1e-9: at a fast spin
/// |λ| is the gyroscopic frequency, and Re λ = 0.19 1/s of the paper's damper at
/// Ω = 1e10 rad/s, computed to 9 digits, was called zero (reviewer's R5).
///
/// The bound also says when the spectrum is beyond double precision: when the fastest
/// mode's bound exceeds [`UNRESOLVED`] |λ − σ| (the modes' sizes span more than about
/// 3e11), [`eigenpairs`]'s caller refuses the spin.
pub const UNRESOLVED: f64 = 1e-3;

/// κ allowed for in (E1). Measured on a 200-element lumped boom (|λ| up to 8.8e4 rad/s),
/// the fastest modes' shift-invert eigenvalues differ from the balanced unshifted ones
/// (accurate there to ε_mach |J_bal| ≈ 4e-10 1/s) by 6e-5 1/s, 1000 times less than (E1)
/// with κ = 1 and the Frobenius norm; 16 keeps a margin over that bound still.
pub const CONDITION_ALLOWANCE: f64 = 16.0;

/// The eigenpairs of J, by decreasing real part (then increasing imaginary part).
pub(super) struct Eigenpairs {
    /// λ_i, 1/s.
    pub values: Vec<Complex<f64>>,
    /// Column i: the right eigenvector of λ_i in J's own coordinates (None if not asked).
    pub vectors: Option<DMatrix<Complex<f64>>>,
    /// Below this |Re λ_i| (1/s) the real part of λ_i counts as zero.
    pub tolerances: Vec<f64>,
    /// The largest relative error bound, max_i (E1)_i / |λ_i − σ|, with the λ_i of that
    /// mode and the λ nearest the shift: above [`UNRESOLVED`] the fast modes carry few
    /// digits.
    pub resolution: Resolution,
}

/// How well the shift-invert resolves the spectrum: the largest relative error bound and
/// the two eigenvalues that make it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Resolution {
    /// max_i (E1)_i / |λ_i − σ|.
    pub relative_bound: f64,
    /// |λ| of the mode farthest from the shift, 1/s.
    pub fastest_per_s: f64,
    /// |λ| of the mode nearest the shift, 1/s.
    pub slowest_per_s: f64,
}

/// Why no eigenvalues were found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct NoConvergence;

/// The eigenpairs of `j` (spin rate `omega_rad_s` sets the scale of the shift);
/// eigenvectors only if `vectors`.
pub(super) fn eigenpairs(
    j: &DMatrix<f64>,
    omega_rad_s: f64,
    vectors: bool,
) -> Result<Eigenpairs, NoConvergence> {
    let dim = j.nrows();
    if dim == 0 {
        return Ok(Eigenpairs {
            values: Vec::new(),
            vectors: vectors.then(|| DMatrix::zeros(0, 0)),
            tolerances: Vec::new(),
            resolution: Resolution {
                relative_bound: 0.0,
                fastest_per_s: 0.0,
                slowest_per_s: 0.0,
            },
        });
    }
    let (balanced, d) = balance(j);
    let shifts = [0.0, FALLBACK_SHIFT[0], FALLBACK_SHIFT[1]];
    for (attempt, sigma) in shifts.iter().map(|f| f * omega_rad_s).enumerate() {
        let last = attempt + 1 == shifts.len();
        let a = faer::Mat::<f64>::from_fn(dim, dim, |r, c| {
            balanced[(r, c)] - if r == c { sigma } else { 0.0 }
        });
        let inverse = a.partial_piv_lu().inverse();
        let finite = (0..dim).all(|c| (0..dim).all(|r| inverse[(r, c)].is_finite()));
        if !finite {
            continue;
        }
        let norm_inv = inverse.norm_l2();
        let (mu, u) = if vectors {
            let e = inverse.eigen().map_err(|_| NoConvergence)?;
            let mu: Vec<Complex<f64>> = e.S().column_vector().iter().copied().collect();
            let u = e.U();
            // Back from balanced coordinates: x = D x_b.
            let v = DMatrix::from_fn(dim, dim, |r, c| u[(r, c)] * d[r]);
            (mu, Some(v))
        } else {
            (inverse.eigenvalues().map_err(|_| NoConvergence)?, None)
        };
        if mu.iter().any(|m| m.norm() == 0.0 || !m.re.is_finite()) {
            continue;
        }
        let nearest = mu.iter().map(|m| m.norm()).fold(0.0, f64::max);
        if nearest * omega_rad_s * AT_SHIFT > 1.0 && !last {
            continue;
        }
        let lambda: Vec<Complex<f64>> = mu
            .iter()
            .map(|m| Complex::new(sigma, 0.0) + m.inv())
            .collect();
        let mut order: Vec<usize> = (0..dim).collect();
        order.sort_by(|&a, &b| {
            let (a, b) = (lambda[a], lambda[b]);
            b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im))
        });
        let shift = Complex::new(sigma, 0.0);
        let tolerance = |l: Complex<f64>| {
            CONDITION_ALLOWANCE * f64::EPSILON * (l - shift).norm_sqr() * norm_inv
            // (E1)
        };
        let by_distance =
            |a: &Complex<f64>, b: &Complex<f64>| (a - shift).norm().total_cmp(&(b - shift).norm());
        let far = lambda.iter().copied().max_by(by_distance);
        let near = lambda.iter().copied().min_by(by_distance);
        let resolution = Resolution {
            // (E1) / |λ − σ| grows with |λ − σ|: the farthest mode has the largest.
            relative_bound: far.map_or(0.0, |l| tolerance(l) / (l - shift).norm()),
            fastest_per_s: far.map_or(0.0, |l| l.norm()),
            slowest_per_s: near.map_or(0.0, |l| l.norm()),
        };
        return Ok(Eigenpairs {
            values: order.iter().map(|&i| lambda[i]).collect(),
            tolerances: order.iter().map(|&i| tolerance(lambda[i])).collect(),
            resolution,
            vectors: u.map(|v| DMatrix::from_fn(dim, dim, |r, c| v[(r, order[c])])),
        });
    }
    Err(NoConvergence)
}

/// D⁻¹ J D with D diagonal (powers of two) so that each row and column have similar
/// norms off the diagonal (Parlett & Reinsch 1969, as LAPACK's dgebal); and D.
fn balance(j: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    const SWEEPS: usize = 64;
    let dim = j.nrows();
    let mut a = j.clone();
    let mut d = vec![1.0; dim];
    for _ in 0..SWEEPS {
        let mut converged = true;
        for i in 0..dim {
            let col: f64 = (0..dim).filter(|&k| k != i).map(|k| a[(k, i)].abs()).sum();
            let row: f64 = (0..dim).filter(|&k| k != i).map(|k| a[(i, k)].abs()).sum();
            if col == 0.0 || row == 0.0 {
                continue;
            }
            let (mut c, mut r, mut f) = (col, row, 1.0);
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if c + r < 0.95 * (col + row) {
                converged = false;
                d[i] *= f;
                for k in 0..dim {
                    a[(i, k)] /= f;
                    a[(k, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    (a, d)
}
