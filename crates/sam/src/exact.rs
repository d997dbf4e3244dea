//! The exact equations of motion, nonlinear in q: the reference SAM is checked against.
//!
//! Roth & Kane 1976, (14), (16) and (19); EQUATIONS.md, "Exact equations of motion". At
//! every step I(q), h_u(q), M_ur(q) and their partial derivatives are evaluated at the
//! current q by automatic differentiation of the user's functions ([`crate::jet`],
//! [`crate::mass`]); V and D_r are used exactly as written.
//!
//! State: y = (ε1..ε4, q, q̇, ω1..ω3, W), where W = ∫ D_r q̇_r dt is the work done by the
//! dissipative forces. With η = I ω + h_r q̇_r (the b-components of H, (14)), the time
//! derivative of (16) gives I ω̇ = η × ω − İ ω − ḣ_r q̇_r − h_r q̈_r, and (19) becomes
//!
//! ```text
//! (M_ur − h_u·I⁻¹h_r) q̈_r = −(M_ur,s − ½M_rs,u) q̇_r q̇_s − ω·(h_u,r − h_r,u) q̇_r
//!     − h_u·I⁻¹(η × ω − İ ω − ḣ_r q̇_r) + ½ ω·I_,u ω − V_,u + D_u
//! ```
//!
//! Integrating ω (rather than recovering it from a fixed H) makes the constancy of H in N
//! a real check of these equations: `Summary::h_vector_drift` measures it, and the
//! energy balance T + V − W = const measures the internal equations.

use crate::attitude::{angle_from_b1_deg, direction_cosines, euler_parameter_rates};
use crate::engine::{eps_of, Engine, Model, Row};
use crate::error::{Result, SamError, Unsupported};
use crate::forces::Forces;
use crate::jet::{BodyJet, Mat3, Vec3};
use crate::mass::{convective, MassProperties, Needs};
use crate::model::{Geometry, System};
use crate::scalar::Real;
use crate::time_scales::TimeScales;
use nalgebra::{DVector, Matrix3, Vector3};

/// The exact engine of a functions-form system.
#[derive(Debug, Clone)]
pub struct ExactModel {
    system: System,
    /// Each body's mass (kg), central inertia in its axes (kg m²) and geometry (functions
    /// of q, or an appendage's polynomial mass point).
    geometry: Vec<(f64, Mat3, Geometry)>,
    /// V(q) and D_r(q, q̇).
    forces: Forces,
}

/// Everything the equations need at one state.
pub(crate) struct Point<T = f64> {
    mp: MassProperties<T>,
    pub(crate) omega: Vector3<T>,
    /// η = I ω + h_r q̇_r, the b-components of H, (14).
    pub(crate) eta: Vector3<T>,
    pub(crate) q_ddot: DVector<T>,
    pub(crate) omega_dot: Vector3<T>,
    pub(crate) power_w: T,
}

impl ExactModel {
    /// Builds the exact engine; the system must give its geometry as functions of q.
    pub fn new(system: &System) -> Result<Self> {
        match system.forces() {
            forces @ Forces::Functions { .. } if system.has_functions() => Ok(ExactModel {
                system: system.clone(),
                geometry: system
                    .bodies()
                    .iter()
                    .filter(|b| !matches!(b.geometry, Geometry::Constants(_)))
                    .map(|b| (b.mass_kg, b.inertia_kgm2, b.geometry.clone()))
                    .collect(),
                forces: forces.clone(),
            }),
            _ => Err(SamError::Unsupported {
                file: system.source().to_string(),
                reason: Unsupported::ExactNeedsFunctions,
            }),
        }
    }

    fn n(&self) -> usize {
        self.system.n()
    }

    /// Mass properties at configuration `q`, in the (possibly rotated) B, and the velocity
    /// terms κ_u = Σ_{r,s} (M_{ur,s} − ½ M_{rs,u}) q̇_r q̇_s ([`crate::mass::convective`]).
    fn mass_properties<T: Real>(&self, q: &[T], qd: &[T]) -> (MassProperties<T>, Vec<T>) {
        let rotation = self.system.b_rotation();
        let jets: Vec<(f64, Mat3, BodyJet<T>)> = self
            .geometry
            .iter()
            .filter_map(|(m, i, g)| {
                let jet = match g {
                    Geometry::Functions(f) => f.jet(q),
                    Geometry::Polynomial(p) => p.jet(q),
                    Geometry::Constants(_) => return None,
                };
                let jet = match rotation {
                    Some(r) => jet.rotated(r),
                    None => jet,
                };
                Some((*m, *i, jet))
            })
            .collect();
        let needs = Needs {
            inertia_rs: false,
            m_s: false,
        };
        let kappa = convective(self.n(), &jets, qd);
        (MassProperties::from_jets(self.n(), &jets, needs), kappa)
    }

    fn point(&self, y: &[f64]) -> Point {
        let n = self.n();
        let w = Vec3::new(y[4 + 2 * n], y[5 + 2 * n], y[6 + 2 * n]);
        self.point_at(&y[4..4 + n], &y[4 + n..4 + 2 * n], &w)
    }

    /// The equations at (q, q̇, ω), over `f64` or a dual number (for the variational
    /// equations of [`crate::stability`]). ε does not enter: it does not feed back.
    pub(crate) fn point_at<T: Real>(&self, q: &[T], qd: &[T], w: &Vector3<T>) -> Point<T> {
        let n = self.n();
        let w = *w;
        let zero = T::from(0.0);
        let (mp, kappa) = self.mass_properties(q, qd);
        let i_inv = T::inverse3(&mp.inertia).unwrap_or_else(|| Matrix3::from_element(zero));
        let mut hq = Vector3::from_element(zero);
        let mut i_dot = Matrix3::from_element(zero);
        for r in 0..n {
            hq += mp.h[r] * qd[r];
            i_dot += mp.inertia_r[r] * qd[r];
        }
        let eta = mp.inertia * w + hq; // (14)
                                       // ḣ_r q̇_r = h_{r,s} q̇_s q̇_r
        let mut hdot_qd = Vector3::from_element(zero);
        for r in 0..n {
            for s in 0..n {
                hdot_qd += mp.h_ur[r][s] * (qd[s] * qd[r]);
            }
        }
        let free = eta.cross(&w) - i_dot * w - hdot_qd; // (16) differentiated: I ω̇ + h_r q̈_r = free
        let (v_u, d_u) = self.forces(q, qd);
        let a = mp.u_matrix(&i_inv); // (49) at q: M_ur − h_u·I⁻¹h_r
        let mut b = DVector::from_element(n, zero);
        for u in 0..n {
            let ih_u = i_inv * mp.h[u];
            let mut rhs =
                -ih_u.dot(&free) + w.dot(&(mp.inertia_r[u] * w)) * 0.5 - v_u[u] + d_u[u] - kappa[u]; // −(M_ur,s − ½M_rs,u) q̇_r q̇_s
            for r in 0..n {
                rhs -= w.dot(&(mp.h_ur[u][r] - mp.h_ur[r][u])) * qd[r];
            }
            b[u] = rhs; // (19), with ω̇ eliminated through (16)
        }
        let q_ddot = if n == 0 {
            DVector::from_element(0, zero)
        } else {
            T::solve(a, b).unwrap_or_else(|| DVector::from_element(n, T::from(f64::NAN)))
        };
        let mut hqdd = Vector3::from_element(zero);
        for r in 0..n {
            hqdd += mp.h[r] * q_ddot[r];
        }
        let omega_dot = i_inv * (free - hqdd);
        let mut power_w = zero;
        for r in 0..n {
            power_w += d_u[r] * qd[r];
        }
        Point {
            mp,
            omega: w,
            eta,
            q_ddot,
            omega_dot,
            power_w,
        }
    }

    /// V_{,u}(q) and D_u(q, q̇).
    fn forces<T: Real>(&self, q: &[T], qd: &[T]) -> (Vec<T>, Vec<T>) {
        self.forces.generalized(q, qd)
    }

    /// T + V at a state, J; T from (12).
    fn energy(&self, p: &Point, q: &[f64], qd: &[f64]) -> f64 {
        let n = self.n();
        let w = p.omega;
        let mut t = 0.5 * w.dot(&(p.mp.inertia * w));
        for r in 0..n {
            t += w.dot(&p.mp.h[r]) * qd[r];
            for s in 0..n {
                t += 0.5 * p.mp.m[(r, s)] * qd[r] * qd[s];
            }
        }
        t + self.forces.potential_j(q, qd)
    }
}

impl Engine for ExactModel {
    fn dim(&self) -> usize {
        4 + 2 * self.n() + 3 + 1
    }

    fn initial_state(&self) -> Vec<f64> {
        let n = self.n();
        let mut y = vec![0.0; self.dim()];
        y[3] = 1.0;
        for r in 0..n {
            y[4 + r] = self.system.q0()[r];
            y[4 + n + r] = self.system.q0_dot()[r];
        }
        for i in 0..3 {
            y[4 + 2 * n + i] = self.system.omega0_rad_s()[i];
        }
        y
    }

    fn rhs(&self, y: &[f64], dy: &mut [f64]) {
        let n = self.n();
        let p = self.point(y);
        let e = euler_parameter_rates(&eps_of(y), &p.omega); // (48)
        dy[..4].copy_from_slice(&e);
        for r in 0..n {
            dy[4 + r] = y[4 + n + r];
            dy[4 + n + r] = p.q_ddot[r];
        }
        for i in 0..3 {
            dy[4 + 2 * n + i] = p.omega_dot[i];
        }
        dy[7 + 2 * n] = p.power_w;
    }

    fn jacobian_times(&self, y: &[f64], v: &[f64], jv: &mut [f64]) {
        crate::jacobian::exact_times(self, y, v, jv);
    }

    fn time_scales(&self) -> TimeScales {
        TimeScales::of(&self.system)
    }

    fn observe(&self, t_s: f64, y: &[f64]) -> Row {
        let n = self.n();
        let eps = eps_of(y);
        let q = y[4..4 + n].to_vec();
        let qd = y[4 + n..4 + 2 * n].to_vec();
        let p = self.point(y);
        let h_n = direction_cosines(&eps) * p.eta;
        let energy = self.energy(&p, &q, &qd);
        let work = y[7 + 2 * n];
        Row {
            t_s,
            alpha_deg: angle_from_b1_deg(&p.eta),
            h_mag: h_n.norm(),
            h_n,
            omega: p.omega,
            eps,
            q,
            q_dot: qd,
            energy_balance_j: Some(energy - work),
            energy_j: Some(energy),
        }
    }

    fn model(&self) -> Model {
        Model::Exact
    }
}
