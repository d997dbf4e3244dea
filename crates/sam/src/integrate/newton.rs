//! The linear solver of BDF's Newton iterations: the iteration matrix A = I − cJ (c = hγ)
//! of a second-order system reduced to half its size, then factored by partial-pivoting LU
//! (faer).
//!
//! sam's states hold q and q̇ side by side, and q' = q̇ exactly, so the rows of q in
//! A are e_i − c e_σ(i) (σ(i) the index of q̇_i): Newton's correction there is
//! x_i = b_i + c x_σ(i). Eliminating those unknowns leaves the Schur complement on the
//! other indices K (ε, q̇ and any extra states), in (K, E) block form with E the rows of q
//! (A_EE = I, A_EK = −c S):
//!
//! ```text
//! Ã = A_KK − A_KE A_EK,   i.e. Ã_{r,σ(i)} = A_{r,σ(i)} + c A_{r,i}
//! Ã x_K = b_K − A_KE b_E,   then x_E = b_E + c x_σ(E)
//! ```
//!
//! For n coordinates the factored matrix is n + 4 square instead of 2n + 4: an eighth of
//! the LU's work and a quarter of each solve's. The rows are found in the matrix itself
//! (exactly 1 on the diagonal and exactly −c in one other column, which dual-number
//! Jacobians give bit for bit); a matrix without such rows is factored whole. The
//! reduction is exact algebra, so the solution is the full system's to round-off
//! (`reduced_solves_match_the_full_system`).

use diffsol::LaError;
use diffsol::{FaerContext, FaerMat, FaerVec, LaLinearOp, Matrix, MatrixCommon, Vector};
use diffsol_la::linear_solver::LinearSolver;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::Perm;
use faer::{Conj, Mat, Par};

use super::structured_lu::{self, StructuredLu};

/// The factored, reduced iteration matrix.
struct Factor {
    /// c of the eliminated rows (A_{i,σ(i)} = −c).
    c: f64,
    /// (i, σ(i)) for each eliminated row i.
    eliminated: Vec<(usize, usize)>,
    /// The kept indices K, ascending.
    kept: Vec<usize>,
    /// Position of σ(i) in `kept`, for each eliminated row.
    partner: Vec<usize>,
    /// A_KE (|K| × |E|).
    coupling: Mat<f64>,
    /// LU of Ã, packed (L unit lower, U upper).
    lu: Mat<f64>,
    perm: Perm<usize>,
    /// The banded-plus-low-rank approximation of Ã and A_KE of a large nodal model, used
    /// instead of `lu` and `coupling` when present ([`super::structured_lu`]).
    structured: Option<StructuredLu>,
}

/// The implicit methods' linear solver for second-order systems (module documentation).
///
/// With a stop flag ([`SecondOrderLu::stopped_by`]) it neither assembles nor factors a
/// matrix, and refuses every solve, once the flag is up: the Newton iteration then fails at
/// once, and so does the step, within a few cheap attempts, instead of finishing a step that
/// may take seconds on a large model (a Jacobian of 2n products and an O(n³) LU).
pub(crate) struct SecondOrderLu<'s> {
    matrix: Option<FaerMat<f64>>,
    factor: Option<Factor>,
    /// The whole right-hand side and solution, reused by every solve.
    vector: std::cell::RefCell<Vec<f64>>,
    /// The right-hand side of the reduced system, reused by every solve.
    scratch: std::cell::RefCell<Mat<f64>>,
    /// Polled before each factorization and solve.
    stop: Option<&'s (dyn Fn() -> bool + Sync)>,
    /// Whether a large banded Ã may be factored approximately ([`super::structured_lu`]);
    /// `false`: always the dense LU.
    structured: bool,
}

/// The rows i of `a` equal to e_i − c e_σ(i) for one common c ≠ 0, with σ injective and
/// no σ(i) itself such a row; and c.
fn second_order_rows(a: faer::MatRef<'_, f64>) -> (Vec<(usize, usize)>, f64) {
    let n = a.nrows();
    // Per row: off-diagonal non-zeros seen, the last one's column and value, the diagonal.
    let mut count = vec![0_u32; n];
    let mut column = vec![0_usize; n];
    let mut value = vec![0.0; n];
    let mut diagonal = vec![0.0; n];
    for j in 0..a.ncols() {
        let col = a.col(j);
        for i in 0..n {
            let x = col[i];
            if i == j {
                diagonal[i] = x;
            } else if x != 0.0 {
                count[i] += 1;
                column[i] = j;
                value[i] = x;
            }
        }
    }
    let candidate = |i: usize| count[i] == 1 && diagonal[i] == 1.0 && value[i] != 0.0;
    let Some(first) = (0..n).find(|&i| candidate(i)) else {
        return (Vec::new(), 0.0);
    };
    let c = -value[first];
    let mut taken = vec![false; n];
    let mut rows = Vec::new();
    for i in 0..n {
        let j = column[i];
        if candidate(i) && value[i] == -c && !candidate(j) && !taken[j] {
            taken[j] = true;
            rows.push((i, j));
        }
    }
    (rows, c)
}

impl Factor {
    /// Reduces and factors `a`, by the structured factor where that pays and `structured`.
    fn new(a: faer::MatRef<'_, f64>, structured: bool) -> Factor {
        let n = a.nrows();
        let (eliminated, c) = second_order_rows(a);
        let mut is_eliminated = vec![false; n];
        for &(i, _) in &eliminated {
            is_eliminated[i] = true;
        }
        let kept: Vec<usize> = (0..n).filter(|&i| !is_eliminated[i]).collect();
        let mut position = vec![usize::MAX; n];
        for (k, &i) in kept.iter().enumerate() {
            position[i] = k;
        }
        let partner: Vec<usize> = eliminated.iter().map(|&(_, j)| position[j]).collect();
        let m = kept.len();
        let coupling = Mat::from_fn(m, eliminated.len(), |r, e| a[(kept[r], eliminated[e].0)]);
        // Ã_{r,s} = A_{r,s}, plus c A_{r,i} where s = σ(i).
        let mut reduced = Mat::from_fn(m, m, |r, s| a[(kept[r], kept[s])]);
        for (e, &s) in partner.iter().enumerate() {
            for r in 0..m {
                reduced[(r, s)] += c * coupling[(r, e)];
            }
        }
        let structured = structured
            .then(|| StructuredLu::try_new(reduced.as_ref(), coupling.as_ref(), &partner))
            .flatten();
        if let Some(s) = structured {
            let f = Factor {
                c,
                eliminated: eliminated.clone(),
                kept: kept.clone(),
                partner: partner.clone(),
                coupling: Mat::zeros(0, 0),
                lu: Mat::zeros(0, 0),
                perm: Perm::new_checked(Box::new([]), Box::new([]), 0),
                structured: Some(s),
            };
            // Newton's contraction from the approximation, on the whole A.
            let rho = structured_lu::contraction(a, &|x| f.solve(x, false, &mut Mat::zeros(0, 1)));
            if rho <= structured_lu::ACCEPTED {
                return f;
            }
        }
        let mut fwd = vec![0_usize; m];
        let mut bwd = vec![0_usize; m];
        let par = Par::Seq;
        factor::lu_in_place(
            reduced.as_mut(),
            &mut fwd,
            &mut bwd,
            par,
            MemStack::new(&mut MemBuffer::new(
                factor::lu_in_place_scratch::<usize, f64>(m, m, par, Default::default()),
            )),
            Default::default(),
        );
        Factor {
            c,
            eliminated,
            kept,
            partner,
            coupling,
            lu: reduced,
            perm: Perm::new_checked(fwd.into_boxed_slice(), bwd.into_boxed_slice(), m),
            structured: None,
        }
    }

    /// [`Factor::solve`] by the structured factor `s`: the same elimination, with A_KE and
    /// Ã⁻¹ applied in their compressed forms.
    fn solve_structured(&self, s: &StructuredLu, x: &mut [f64], transpose: bool) {
        let mut t: Vec<f64> = self.kept.iter().map(|&i| x[i]).collect();
        let b_e: Vec<f64> = self.eliminated.iter().map(|&(i, _)| x[i]).collect();
        if transpose {
            for (&p, &b) in self.partner.iter().zip(&b_e) {
                t[p] += self.c * b;
            }
        } else {
            s.subtract_coupling(&b_e, &mut t);
        }
        s.solve(&mut t, transpose);
        let ct = if transpose {
            s.coupling_transpose(&t)
        } else {
            Vec::new()
        };
        for (e, &(i, _)) in self.eliminated.iter().enumerate() {
            x[i] = if transpose {
                b_e[e] - ct[e]
            } else {
                b_e[e] + self.c * t[self.partner[e]]
            };
        }
        for (r, &i) in self.kept.iter().enumerate() {
            x[i] = t[r];
        }
    }

    /// x ← A⁻¹ x (or A⁻ᵀ x), with `t` as the reduced right-hand side's storage.
    fn solve(&self, x: &mut [f64], transpose: bool, t: &mut Mat<f64>) {
        if let Some(s) = &self.structured {
            self.solve_structured(s, x, transpose);
            return;
        }
        let m = self.kept.len();
        t.resize_with(m, 1, |r, _| x[self.kept[r]]);
        for (r, &i) in self.kept.iter().enumerate() {
            t[(r, 0)] = x[i];
        }
        if transpose {
            // Ãᵀ y_K = b_K − A_EKᵀ b_E, with (A_EK)_{i,σ(i)} = −c.
            for (&s, &(i, _)) in self.partner.iter().zip(&self.eliminated) {
                t[(s, 0)] += self.c * x[i];
            }
        } else {
            // Ã x_K = b_K − A_KE b_E: one dense column-major product.
            let b_e = Mat::from_fn(self.eliminated.len(), 1, |e, _| x[self.eliminated[e].0]);
            faer::linalg::matmul::matmul(
                t.as_mut(),
                faer::Accum::Add,
                self.coupling.as_ref(),
                b_e.as_ref(),
                -1.0,
                Par::Seq,
            );
        }
        let par = Par::Seq;
        let scratch = solve::solve_in_place_scratch::<usize, f64>(m, 1, par);
        let mut buffer = MemBuffer::new(scratch);
        let stack = MemStack::new(&mut buffer);
        if transpose {
            solve::solve_transpose_in_place_with_conj(
                self.lu.as_ref(),
                self.lu.as_ref(),
                self.perm.as_ref(),
                Conj::No,
                t.as_mut(),
                par,
                stack,
            );
        } else {
            solve::solve_in_place_with_conj(
                self.lu.as_ref(),
                self.lu.as_ref(),
                self.perm.as_ref(),
                Conj::No,
                t.as_mut(),
                par,
                stack,
            );
        }
        // x_E from b_E (still in x) before x_K is overwritten.
        for (e, &(i, j)) in self.eliminated.iter().enumerate() {
            x[i] += if transpose {
                // y_E = b_E − A_KEᵀ y_K.
                let col = self.coupling.col(e);
                -(0..m).map(|r| col[r] * t[(r, 0)]).sum::<f64>()
            } else {
                // x_E = b_E + c x_σ(E); σ(i) is kept, its new value is in t.
                self.c * t[(self.partner[e], 0)]
            };
            debug_assert_eq!(self.kept[self.partner[e]], j);
        }
        for (r, &i) in self.kept.iter().enumerate() {
            x[i] = t[(r, 0)];
        }
    }
}

/// Why a solve cannot be done.
fn not_factored() -> LaError {
    LaError::Other("BDF's linear solve was asked for before its matrix was factored".into())
}

impl Default for SecondOrderLu<'_> {
    fn default() -> Self {
        SecondOrderLu {
            matrix: None,
            factor: None,
            vector: std::cell::RefCell::default(),
            scratch: std::cell::RefCell::new(Mat::zeros(0, 1)),
            stop: None,
            structured: true,
        }
    }
}

/// Why a solve is refused after a stop.
fn stopped() -> LaError {
    LaError::Other("the run was asked to stop".into())
}

impl<'s> SecondOrderLu<'s> {
    /// A solver that gives up once `stop()` is true (see the type's documentation).
    pub(crate) fn stopped_by(stop: &'s (dyn Fn() -> bool + Sync)) -> SecondOrderLu<'s> {
        SecondOrderLu {
            stop: Some(stop),
            ..SecondOrderLu::default()
        }
    }

    /// The same solver, always by the dense LU when `dense` (for comparisons).
    pub(crate) fn dense_only(self, dense: bool) -> SecondOrderLu<'s> {
        SecondOrderLu {
            structured: !dense,
            ..self
        }
    }

    /// Whether the stop flag is up.
    fn is_stopped(&self) -> bool {
        self.stop.is_some_and(|stop| stop())
    }

    fn solve_impl(&self, x: &mut FaerVec<f64>, transpose: bool) -> Result<(), LaError> {
        if self.is_stopped() {
            return Err(stopped());
        }
        let f = self.factor.as_ref().ok_or_else(not_factored)?;
        let (mut v, mut t) = (self.vector.borrow_mut(), self.scratch.borrow_mut());
        v.clear();
        v.extend((0..x.len()).map(|i| x[i]));
        f.solve(&mut v, transpose, &mut t);
        for (i, &vi) in v.iter().enumerate() {
            x[i] = vi;
        }
        Ok(())
    }
}

impl LinearSolver<FaerMat<f64>> for SecondOrderLu<'_> {
    fn set_linearisation<
        C: LaLinearOp<T = f64, V = FaerVec<f64>, M = FaerMat<f64>, C = FaerContext>,
    >(
        &mut self,
        op: &C,
    ) {
        if self.is_stopped() {
            self.factor = None;
            return;
        }
        let matrix = self.matrix.get_or_insert_with(|| {
            FaerMat::new_from_sparsity(op.nrows(), op.ncols(), None, *op.context())
        });
        op.matrix_inplace(matrix);
        self.factor = Some(Factor::new(matrix.inner().as_ref(), self.structured));
    }

    fn set_sparsity<C: LaLinearOp<T = f64, V = FaerVec<f64>, M = FaerMat<f64>, C = FaerContext>>(
        &mut self,
        op: &C,
    ) {
        self.matrix = Some(FaerMat::new_from_sparsity(
            op.nrows(),
            op.ncols(),
            op.sparsity(),
            *op.context(),
        ));
        self.factor = None;
    }

    fn solve_in_place(&self, x: &mut FaerVec<f64>) -> Result<(), LaError> {
        self.solve_impl(x, false)
    }

    fn solve_transpose_in_place(&self, x: &mut FaerVec<f64>) -> Result<(), LaError> {
        self.solve_impl(x, true)
    }
}

#[cfg(test)]
mod tests {
    use super::Factor;
    use faer::Mat;

    /// A = I − cJ of a second-order system (ε-like head, q, q̇, an extra state), and the
    /// same matrix with no q rows: both solves (and transposed solves) agree with a dense
    /// solve of the whole matrix, and the q rows are found.
    #[test]
    fn reduced_solves_match_the_full_system() {
        let (n, c) = (5, 0.37);
        let dim = 4 + 2 * n + 1;
        let pseudo = |i: usize, j: usize| ((i * 7 + j * 13) as f64 * 0.731).sin();
        let a = Mat::from_fn(dim, dim, |i, j| {
            let q_row = (4..4 + n).contains(&i);
            if q_row {
                f64::from(u8::from(i == j)) - if j == i + n { c } else { 0.0 }
            } else {
                f64::from(u8::from(i == j)) * 3.0 - c * pseudo(i, j)
            }
        });
        let general = Mat::from_fn(dim, dim, |i, j| a[(i, j)] + 0.01 * pseudo(j, i));
        for (m, eliminated) in [(&a, n), (&general, 0)] {
            let f = Factor::new(m.as_ref(), false);
            assert_eq!(f.eliminated.len(), eliminated);
            let b: Vec<f64> = (0..dim).map(|i| (i as f64 * 0.3).cos()).collect();
            for transpose in [false, true] {
                let mut x = b.clone();
                f.solve(&mut x, transpose, &mut Mat::zeros(0, 1));
                let op = if transpose {
                    m.transpose().to_owned()
                } else {
                    m.clone()
                };
                for i in 0..dim {
                    let ax: f64 = (0..dim).map(|j| op[(i, j)] * x[j]).sum();
                    assert!((ax - b[i]).abs() < 1e-12, "row {i}: {ax} vs {}", b[i]);
                }
            }
        }
    }
}
