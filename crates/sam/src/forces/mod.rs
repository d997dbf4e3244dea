//! Internal forces: F_r = −V_{,r} + D_r(q, q̇), with D_r(q, 0) = 0 (Roth & Kane (2), (3)).
//!
//! The functions form gives V(q) and each D_r(q, q̇) as expressions over the coordinates
//! and their rates (`x`, `x_dot`); the constants form gives the tilde derivatives the
//! linear model needs (Ṽ_{,r}, Ṽ_{,rs}, D̃_{r,s}, D̃_{r,ṡ}). The submodule `check` reads and checks
//! them from the input.

pub(crate) mod check;

use crate::expr::Expr;
use crate::scalar::Real;
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual, HyperDual64};

/// The tilde derivatives of V and D_r, at q = q̇ = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTildes {
    /// Ṽ_{,r}.
    pub v_r: DVector<f64>,
    /// Ṽ_{,rs}.
    pub v_rs: DMatrix<f64>,
    /// D̃_{r,s} = ∂D_r/∂q_s, row r.
    pub d_rs: DMatrix<f64>,
    /// D̃_{r,ṡ} = ∂D_r/∂q̇_s, row r.
    pub d_rsdot: DMatrix<f64>,
}

/// A potential ½ xᵀ K x and a dissipation D = −C ẋ over a block of coordinates
/// x = q[offset..offset + K.nrows()] (an appendage's structural stiffness and damping).
#[derive(Debug, Clone, PartialEq)]
pub struct Quadratic {
    /// Index of the block's first coordinate in q.
    pub offset: usize,
    /// K, symmetric.
    pub stiffness: DMatrix<f64>,
    /// C: D = −C ẋ.
    pub damping: DMatrix<f64>,
}

impl Quadratic {
    fn block<'a, T>(&self, x: &'a [T]) -> &'a [T] {
        &x[self.offset..self.offset + self.stiffness.nrows()]
    }

    /// ½ xᵀ K x, J.
    pub fn potential_j(&self, q: &[f64]) -> f64 {
        let x = nalgebra::DVectorView::from_slice(self.block(q), self.stiffness.nrows());
        0.5 * x.dot(&(&self.stiffness * x))
    }

    /// Adds V_{,u} = (K x)_u to `v_u` and D_u = −(C ẋ)_u to `d_u` (both indexed like q),
    /// over `f64` or a dual number.
    pub fn add_generalized<T: Real>(&self, q: &[T], q_dot: &[T], v_u: &mut [T], d_u: &mut [T]) {
        let (x, xd) = (self.block(q), self.block(q_dot));
        for (a, (v, d)) in v_u[self.offset..]
            .iter_mut()
            .zip(&mut d_u[self.offset..])
            .take(x.len())
            .enumerate()
        {
            // K is symmetric: its column a (contiguous) is its row a.
            for (b, (&xb, &xdb)) in x.iter().zip(xd).enumerate() {
                *v += xb * self.stiffness[(b, a)];
                *d -= xdb * self.damping[(a, b)];
            }
        }
    }
}

/// V and D as the file gives them.
#[derive(Debug, Clone, PartialEq)]
pub enum Forces {
    /// Expressions over the 2n slots (q_1..q_n, q̇_1..q̇_n).
    Functions {
        /// V(q), J.
        potential: Expr,
        /// D_r(q, q̇), N (or N m for an angle).
        dissipation: Vec<Expr>,
        /// Quadratic-form potentials and linear dissipations (appendages), added to both.
        quadratic: Vec<Quadratic>,
    },
    /// Tilde derivatives given directly.
    Constants(ForceTildes),
}

impl Forces {
    /// The tilde derivatives at q = q̇ = 0 (by automatic differentiation for functions).
    pub fn tildes(&self, n: usize) -> ForceTildes {
        self.tildes_with(n, true)
    }

    /// The tilde derivatives without the appendages' quadratic blocks ([`Quadratic`]), which
    /// the structured linear engine applies through their beams' band forms instead.
    pub fn tildes_without_quadratic(&self, n: usize) -> ForceTildes {
        self.tildes_with(n, false)
    }

    fn tildes_with(&self, n: usize, with_quadratic: bool) -> ForceTildes {
        match self {
            Forces::Constants(t) => t.clone(),
            Forces::Functions {
                potential,
                dissipation,
                quadratic,
            } => {
                let zero = vec![0.0; 2 * n];
                let v_rs = hessian(potential, &zero, n);
                let v_r = DVector::from_vec(gradient(potential, &zero, n, 0));
                let mut d_rs = DMatrix::zeros(n, n);
                let mut d_rsdot = DMatrix::zeros(n, n);
                for (r, d) in dissipation.iter().enumerate() {
                    let g_q = gradient(d, &zero, n, 0);
                    let g_qd = gradient(d, &zero, n, n);
                    for s in 0..n {
                        d_rs[(r, s)] = g_q[s];
                        d_rsdot[(r, s)] = g_qd[s];
                    }
                }
                let mut v_rs = v_rs;
                for block in quadratic.iter().filter(|_| with_quadratic) {
                    let (o, m) = (block.offset, block.stiffness.nrows());
                    let mut v = v_rs.view_mut((o, o), (m, m));
                    v += &block.stiffness;
                    let mut d = d_rsdot.view_mut((o, o), (m, m));
                    d -= &block.damping;
                }
                ForceTildes {
                    v_r,
                    v_rs,
                    d_rs,
                    d_rsdot,
                }
            }
        }
    }
}

impl Forces {
    /// V(q), J (functions form; 0 for the constants form, which has no V).
    pub fn potential_j(&self, q: &[f64], q_dot: &[f64]) -> f64 {
        match self {
            Forces::Functions {
                potential,
                quadratic,
                ..
            } => {
                potential.eval(&[q, q_dot].concat())
                    + quadratic.iter().map(|b| b.potential_j(q)).sum::<f64>()
            }
            Forces::Constants(_) => 0.0,
        }
    }

    /// V_{,u}(q) and D_u(q, q̇) (functions form; zeros for the constants form), over `f64`
    /// or a dual number.
    pub fn generalized<T: Real>(&self, q: &[T], q_dot: &[T]) -> (Vec<T>, Vec<T>) {
        let n = q.len();
        let mut scratch = self.scratch(n);
        let (mut v_u, mut d_u) = (vec![T::from(0.0); n], vec![T::from(0.0); n]);
        self.generalized_into(q, q_dot, &mut scratch, &mut v_u, &mut d_u);
        (v_u, d_u)
    }

    /// Buffers for [`Forces::generalized_into`] over n coordinates.
    pub fn scratch<T: Real>(&self, n: usize) -> ForceScratch<T> {
        let used = match self {
            Forces::Functions { potential, .. } => potential
                .vars_used()
                .into_iter()
                .filter(|&s| s < n)
                .collect(),
            Forces::Constants(_) => Vec::new(),
        };
        ForceScratch {
            x: vec![T::from(0.0); 2 * n],
            xd: vec![Dual::from_re(T::from(0.0)); 2 * n],
            used,
        }
    }

    /// [`Forces::generalized`] into `v_u` and `d_u` (length n, overwritten), allocating
    /// nothing: `scratch` is [`Forces::scratch`]'s, made for the same n.
    pub fn generalized_into<T: Real>(
        &self,
        q: &[T],
        q_dot: &[T],
        scratch: &mut ForceScratch<T>,
        v_u: &mut [T],
        d_u: &mut [T],
    ) {
        let n = q.len();
        v_u.fill(T::from(0.0));
        d_u.fill(T::from(0.0));
        let Forces::Functions {
            potential,
            dissipation,
            quadratic,
        } = self
        else {
            return;
        };
        let ForceScratch { x, xd, used } = scratch;
        x[..n].copy_from_slice(q);
        x[n..].copy_from_slice(q_dot);
        for (d, e) in d_u.iter_mut().zip(dissipation) {
            *d = e.eval(x);
        }
        for (xd, &v) in xd.iter_mut().zip(x.iter()) {
            *xd = Dual::from_re(v);
        }
        for &s in used.iter() {
            xd[s].eps = T::from(1.0);
            v_u[s] = potential.eval(xd).eps;
            xd[s].eps = T::from(0.0);
        }
        for b in quadratic {
            b.add_generalized(q, q_dot, v_u, d_u);
        }
    }
}

/// Reused buffers of [`Forces::generalized_into`]: the 2n slots (q, q̇) as values and as
/// dual numbers, and the coordinates V uses.
#[derive(Debug, Clone)]
pub struct ForceScratch<T> {
    x: Vec<T>,
    xd: Vec<Dual<T>>,
    used: Vec<usize>,
}

/// ∂e/∂x_{offset+s}, s = 0..n, at `x`, by forward dual numbers (skipping unused slots).
/// Over a dual `T`, the dual numbers nest and the gradient carries `x`'s derivative.
pub fn gradient<T: Real>(e: &Expr, x: &[T], n: usize, offset: usize) -> Vec<T> {
    let used = e.vars_used();
    let mut xd: Vec<Dual<T>> = x.iter().map(|&v| Dual::from_re(v)).collect();
    (0..n)
        .map(|s| {
            if !used.contains(&(offset + s)) {
                return T::from(0.0);
            }
            xd[offset + s].eps = T::from(1.0);
            let v = e.eval(&xd).eps;
            xd[offset + s].eps = T::from(0.0);
            v
        })
        .collect()
}

/// ∂²e/∂q_r∂q_s over the first n slots, at `x`, by hyper-dual numbers.
pub fn hessian(e: &Expr, x: &[f64], n: usize) -> DMatrix<f64> {
    let used: Vec<usize> = e.vars_used().into_iter().filter(|&i| i < n).collect();
    let mut xd: Vec<HyperDual64> = x.iter().map(|&v| HyperDual64::from(v)).collect();
    let mut h = DMatrix::zeros(n, n);
    for (ia, &a) in used.iter().enumerate() {
        for &b in &used[ia..] {
            xd[a].eps1 = 1.0;
            xd[b].eps2 = 1.0;
            let v = e.eval(&xd).eps1eps2;
            xd[a].eps1 = 0.0;
            xd[b].eps2 = 0.0;
            h[(a, b)] = v;
            h[(b, a)] = v;
        }
    }
    h
}
