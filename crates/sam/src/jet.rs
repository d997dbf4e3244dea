//! A body's geometry and its first and second derivatives in q: the rows of Table 1.
//!
//! For each body R the paper's user supplied g̃^R, g̃^R_{,r}, g̃^R_{,rs}, β̃^R, β̃^R_{,r},
//! β̃^R_{,rs}, ω̃^R_{,r} and ω̃^R_{,rs} (Roth & Kane 1976, section "Computer program SAM").
//! A [`BodyJet`] holds exactly these numbers, evaluated at some configuration q (the tilde
//! values when q = 0). The constants form of the input gives them directly; the functions
//! form computes them here by automatic differentiation (hyper-dual numbers) of the
//! user's expressions, at any q, which is what the exact model needs at every step.
//!
//! A body usually depends on few coordinates; the jet stores derivatives only with respect
//! to those (`deps`), so a chain of n particles costs O(n), not O(n³), to describe.

use crate::expr::Expr;
use crate::scalar::Real;
use nalgebra::{Matrix3, Vector3};
use num_dual::{DualNum, HyperDual};

/// Vector of b-components.
pub type Vec3 = Vector3<f64>;
/// 3×3 matrix of b-components.
pub type Mat3 = Matrix3<f64>;

/// Geometry of one body at one configuration, with derivatives in the coordinates `deps`.
///
/// Local index `a` refers to the global coordinate `deps[a]`. Second derivatives are
/// stored as `[a][b]`; `omega_rs[a][b]` is `∂(ω_{,deps[a]})/∂q_{deps[b]}`. The scalar `T`
/// is `f64`, or a dual number when the jet itself is being differentiated in q
/// ([`crate::scalar`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyJet<T = f64> {
    /// Global indices of the coordinates the body depends on.
    pub deps: Vec<usize>,
    /// g^R: mass-centre position from O, m.
    pub g: Vector3<T>,
    /// g^R_{,r}.
    pub g_r: Vec<Vector3<T>>,
    /// g^R_{,rs}.
    pub g_rs: Vec<Vec<Vector3<T>>>,
    /// β^R, β_ij = b_i · r_j.
    pub beta: Matrix3<T>,
    /// β^R_{,r}.
    pub beta_r: Vec<Matrix3<T>>,
    /// β^R_{,rs}.
    pub beta_rs: Vec<Vec<Matrix3<T>>>,
    /// ω^R_{,r}: partial angular velocities of R in B, rad per unit of q_r.
    pub omega_r: Vec<Vector3<T>>,
    /// ω^R_{,rs} = ∂(ω^R_{,r})/∂q_s.
    pub omega_rs: Vec<Vec<Vector3<T>>>,
}

/// Orientation of a body relative to B, as the functions form gives it.
#[derive(Debug, Clone, PartialEq)]
pub enum Orientation {
    /// Body axes parallel to b_1, b_2, b_3 at all q.
    Fixed,
    /// Successive body-fixed rotations (axis 0, 1 or 2; angle in rad).
    Rotations(Vec<(usize, Expr)>),
    /// β_ij(q) given element by element.
    Matrix(Box<[[Expr; 3]; 3]>),
}

/// Position and orientation of a body as functions of q (functions form).
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionGeometry {
    /// g^R_i(q), expressions over the coordinates.
    pub position: [Expr; 3],
    /// β^R(q).
    pub orientation: Orientation,
    /// Coordinates any of the expressions use, sorted.
    pub deps: Vec<usize>,
}

type M3<T> = [[T; 3]; 3];

fn mat_mul<T: DualNum<Primitive = f64> + Copy>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    let mut c = [[T::from(0.0); 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, cij) in row.iter_mut().enumerate() {
            *cij = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// β of a rotation by `angle` about body axis `axis` (0-based): columns are the new axes.
fn axis_rotation<T: DualNum<Primitive = f64> + Copy>(axis: usize, angle: T) -> M3<T> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (T::from(0.0), T::from(1.0));
    match axis {
        0 => [[l, o, o], [o, c, -s], [o, s, c]],
        1 => [[c, o, s], [o, l, o], [-s, o, c]],
        _ => [[c, -s, o], [s, c, o], [o, o, l]],
    }
}

impl Orientation {
    /// β(q) over any dual-number type.
    pub fn eval<T: DualNum<Primitive = f64> + Copy>(&self, q: &[T]) -> M3<T> {
        let (o, l) = (T::from(0.0), T::from(1.0));
        let identity = [[l, o, o], [o, l, o], [o, o, l]];
        match self {
            Orientation::Fixed => identity,
            Orientation::Rotations(seq) => seq.iter().fold(identity, |beta, (axis, angle)| {
                mat_mul(&beta, &axis_rotation(*axis, angle.eval(q)))
            }),
            Orientation::Matrix(m) => {
                let mut out = identity;
                for i in 0..3 {
                    for j in 0..3 {
                        out[i][j] = m[i][j].eval(q);
                    }
                }
                out
            }
        }
    }
}

/// The vector ω of a skew matrix `[ω]×` (its skew part, to be robust to round-off).
pub fn unskew<T: Real>(s: &Matrix3<T>) -> Vector3<T> {
    Vector3::new(
        (s[(2, 1)] - s[(1, 2)]) * 0.5,
        (s[(0, 2)] - s[(2, 0)]) * 0.5,
        (s[(1, 0)] - s[(0, 1)]) * 0.5,
    )
}

impl FunctionGeometry {
    /// The jet at configuration `q` (global coordinates), by hyper-dual differentiation.
    ///
    /// Each pair (a, b), a ≤ b, of dependent coordinates costs one evaluation carrying
    /// ∂/∂q_a, ∂/∂q_b and ∂²/∂q_a∂q_b. With `T` a dual number (q itself carrying a
    /// derivative), the hyper-dual numbers nest over it: the jet's own derivative follows.
    pub fn jet<T: Real>(&self, q: &[T]) -> BodyJet<T> {
        let mut jet = BodyJet::zero(self.deps.clone());
        let mut hyper: Vec<HyperDual<T>> = q.iter().map(|&x| HyperDual::from_re(x)).collect();
        self.jet_into(q, &mut hyper, &mut jet);
        jet
    }

    /// [`FunctionGeometry::jet`] into `jet`, allocating nothing: `jet` must have been made
    /// for this geometry (`BodyJet::zero(self.deps.clone())`, or an earlier call), and
    /// `hyper` must hold q as hyper-dual numbers with zero derivative parts (each body sets
    /// and clears only its own seeds, so one `hyper` serves every body of an evaluation).
    pub fn jet_into<T: Real>(&self, q: &[T], hyper: &mut [HyperDual<T>], jet: &mut BodyJet<T>) {
        let k = self.deps.len();
        let rotates = !matches!(self.orientation, Orientation::Fixed);
        if k == 0 || !rotates {
            let beta = self.orientation.eval(q);
            jet.beta = Matrix3::from_fn(|i, j| beta[i][j]);
        }
        if k == 0 {
            for (i, e) in self.position.iter().enumerate() {
                jet.g[i] = e.eval(q);
            }
        }
        let (zero, one) = (T::from(0.0), T::from(1.0));
        for a in 0..k {
            for b in a..k {
                let (ga, gb) = (self.deps[a], self.deps[b]);
                hyper[ga].eps1 = one;
                hyper[gb].eps2 = one;
                let first = a == 0 && b == 0; // the values ride along the first evaluation
                for (i, e) in self.position.iter().enumerate() {
                    let v = e.eval(hyper);
                    if first {
                        jet.g[i] = v.re;
                    }
                    jet.g_r[a][i] = v.eps1;
                    jet.g_r[b][i] = v.eps2;
                    jet.g_rs[a][b][i] = v.eps1eps2;
                    jet.g_rs[b][a][i] = v.eps1eps2;
                }
                if rotates {
                    let m = self.orientation.eval(hyper);
                    for i in 0..3 {
                        for j in 0..3 {
                            if first {
                                jet.beta[(i, j)] = m[i][j].re;
                            }
                            jet.beta_r[a][(i, j)] = m[i][j].eps1;
                            jet.beta_r[b][(i, j)] = m[i][j].eps2;
                            jet.beta_rs[a][b][(i, j)] = m[i][j].eps1eps2;
                            jet.beta_rs[b][a][(i, j)] = m[i][j].eps1eps2;
                        }
                    }
                }
                hyper[ga].eps1 = zero;
                hyper[gb].eps2 = zero;
            }
        }
        // A body fixed in B keeps zero β_{,r}, β_{,rs}, ω_{,r}, ω_{,rs} (as made).
        if rotates && k > 0 {
            jet.derive_omega();
        }
    }
}

impl<T: Real> BodyJet<T> {
    /// A body at the origin, fixed in B, with derivatives over `deps` all zero.
    pub fn zero(deps: Vec<usize>) -> Self {
        let k = deps.len();
        let v0 = Vector3::from_element(T::from(0.0));
        let m0 = Matrix3::from_element(T::from(0.0));
        BodyJet {
            deps,
            g: v0,
            g_r: vec![v0; k],
            g_rs: vec![vec![v0; k]; k],
            beta: Matrix3::identity(),
            beta_r: vec![m0; k],
            beta_rs: vec![vec![m0; k]; k],
            omega_r: vec![v0; k],
            omega_rs: vec![vec![v0; k]; k],
        }
    }

    /// Sets ω_{,r} and ω_{,rs} from β: [ω_{,r}]× = β_{,r} βᵀ and
    /// [ω_{,rs}]× = β_{,rs} βᵀ + β_{,r} β_{,s}ᵀ (EQUATIONS.md, "System").
    pub fn derive_omega(&mut self) {
        let k = self.deps.len();
        let bt = self.beta.transpose();
        for a in 0..k {
            self.omega_r[a] = unskew(&(self.beta_r[a] * bt));
            for b in 0..k {
                let s = self.beta_rs[a][b] * bt + self.beta_r[a] * self.beta_r[b].transpose();
                self.omega_rs[a][b] = unskew(&s);
            }
        }
    }

    /// The same body described in a rotated frame B' whose axes are the columns of `r`
    /// (given in B): every vector v becomes rᵀv and β becomes rᵀβ.
    pub fn rotated(&self, r: &Mat3) -> Self {
        let mut jet = self.clone();
        jet.rotate(r);
        jet
    }

    /// [`BodyJet::rotated`] in place.
    pub fn rotate(&mut self, r: &Mat3) {
        let rt: Matrix3<T> = r.transpose().map(T::from);
        let vectors = std::iter::once(&mut self.g)
            .chain(self.g_r.iter_mut())
            .chain(self.g_rs.iter_mut().flatten())
            .chain(self.omega_r.iter_mut())
            .chain(self.omega_rs.iter_mut().flatten());
        for v in vectors {
            *v = rt * *v;
        }
        let matrices = std::iter::once(&mut self.beta)
            .chain(self.beta_r.iter_mut())
            .chain(self.beta_rs.iter_mut().flatten());
        for m in matrices {
            *m = rt * *m;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Scope;
    use std::collections::HashMap;

    fn e(text: &str, vars: &[String]) -> Expr {
        let params = HashMap::new();
        Expr::parse(
            text,
            &Scope {
                params: &params,
                vars,
            },
        )
        .unwrap()
    }

    #[test]
    fn hinge_partial_angular_velocity_is_its_axis() {
        // A panel hinged about b3 at (1, 0, 0), its centre 0.5 m out along its own r1.
        let vars = vec!["theta".to_string()];
        let geom = FunctionGeometry {
            position: [
                e("1 + 0.5*cos(theta)", &vars),
                e("0.5*sin(theta)", &vars),
                e("0", &vars),
            ],
            orientation: Orientation::Rotations(vec![(2, e("theta", &vars))]),
            deps: vec![0],
        };
        for &th in &[0.0, 0.4] {
            let jet = geom.jet(&[th]);
            assert!((jet.omega_r[0] - Vec3::new(0.0, 0.0, 1.0)).norm() < 1e-14);
            assert!(jet.omega_rs[0][0].norm() < 1e-14);
            assert!((jet.g_r[0] - Vec3::new(-0.5 * th.sin(), 0.5 * th.cos(), 0.0)).norm() < 1e-14);
            assert!(
                (jet.g_rs[0][0] - Vec3::new(-0.5 * th.cos(), -0.5 * th.sin(), 0.0)).norm() < 1e-14
            );
            let expected_beta_r = Mat3::new(
                -th.sin(),
                -th.cos(),
                0.0,
                th.cos(),
                -th.sin(),
                0.0,
                0.0,
                0.0,
                0.0,
            );
            assert!((jet.beta_r[0] - expected_beta_r).norm() < 1e-14);
        }
    }

    #[test]
    fn two_angle_partials_are_rotated_axes() {
        // β = R3(a) R1(b): ω = ȧ b3 + ḃ (R3(a) e1), so ω_{,b} depends on a: ω_{,b,a} = (−sin a, cos a, 0).
        let vars = vec!["a".to_string(), "b".to_string()];
        let geom = FunctionGeometry {
            position: [e("0", &vars), e("0", &vars), e("0", &vars)],
            orientation: Orientation::Rotations(vec![(2, e("a", &vars)), (0, e("b", &vars))]),
            deps: vec![0, 1],
        };
        let (a, b) = (0.3, -0.2);
        let jet = geom.jet(&[a, b]);
        assert!((jet.omega_r[0] - Vec3::new(0.0, 0.0, 1.0)).norm() < 1e-14);
        assert!((jet.omega_r[1] - Vec3::new(a.cos(), a.sin(), 0.0)).norm() < 1e-14);
        assert!((jet.omega_rs[1][0] - Vec3::new(-a.sin(), a.cos(), 0.0)).norm() < 1e-14);
        assert!(jet.omega_rs[0][1].norm() < 1e-14);
    }
}
