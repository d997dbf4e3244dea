//! The exact equations of motion, nonlinear in q: the reference SAM is checked against.
//!
//! Roth & Kane 1976, (14), (16) and (19); EQUATIONS.md, "Exact equations of motion". At
//! every evaluation I(q), h_u(q), M_ur(q) and the contractions of their derivatives that
//! the equations need are formed at the current q from each body's jet (automatic
//! differentiation of the user's functions, [`crate::jet`]), body by body into reused
//! buffers ([`terms`]); V and D_r are used exactly as written.
//!
//! State: y = (ε1..ε4, q, q̇, W), where W = ∫ D_r q̇_r dt is the work done by the
//! dissipative forces. As in the linear model, ω is not integrated: H is constant in N (the
//! system is torque-free), fixed by the initial state as H = I(q0) ω0 + h_r(q0) q̇0_r, (16)
//! at t = 0 when N and B coincide. Each evaluation takes η = Cᵀ(ε) H (47), the
//! b-components of H, and solves (16) exactly, I(q) ω = η − h_r(q) q̇_r. The time
//! derivative of (16) with η̇ = η × ω gives I ω̇ = η × ω − İ ω − ḣ_r q̇_r − h_r q̈_r, and
//! (19) becomes
//!
//! ```text
//! (M_ur − h_u·I⁻¹h_r) q̈_r = −(M_ur,s − ½M_rs,u) q̇_r q̇_s − ω·(h_u,r − h_r,u) q̇_r
//!     − h_u·I⁻¹(η × ω − İ ω − ḣ_r q̇_r) + ½ ω·I_,u ω − V_,u + D_u
//! ```
//!
//! H is then conserved by construction, up to the drift of ε1²+ε2²+ε3²+ε4² from 1 (C(ε) is
//! a rotation only on the unit sphere), which is left free and reported. What checks these
//! equations is the energy balance T + V − W = const (T from (12)), which no step of the
//! construction enforces, and the comparisons with independent solutions in the tests.

pub(crate) mod terms;

use crate::attitude::{angle_from_b1_deg, direction_cosines, euler_parameter_rates};
use crate::engine::{eps_of, Engine, Model, Row};
use crate::error::{Result, SamError, Unsupported};
use crate::forces::{ForceScratch, Forces};
use crate::jet::{Mat3, Vec3};
use crate::model::{Geometry, System};
use crate::scalar::Real;
use crate::time_scales::TimeScales;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use num_dual::Dual64;
use std::sync::{Mutex, MutexGuard};
use terms::{ldl_solve, Body, Terms};

/// The exact engine of a functions-form system.
#[derive(Debug)]
pub struct ExactModel {
    system: System,
    /// Each body's mass, inertia and geometry (functions of q, or an appendage's
    /// polynomial mass point).
    bodies: Vec<Body>,
    /// Σ m_R, kg.
    total_kg: f64,
    /// V(q) and D_r(q, q̇).
    forces: Forces,
    /// H in N-components, kg m²/s: constant.
    h_n: Vec3,
    /// Buffers of the `f64` evaluations (the integrator's); a mutex, so that the engine
    /// can be shared with another thread (uncontended: one lock per evaluation).
    scratch: Mutex<Workspace<f64>>,
    /// Buffers of the dual evaluations (Jacobian-vector products).
    scratch_dual: Mutex<Workspace<Dual64>>,
}

/// Everything one evaluation forms, over `f64` or a dual number, kept for the next one.
#[derive(Debug, Clone)]
pub(crate) struct Workspace<T> {
    terms: Terms<T>,
    forces: ForceScratch<T>,
    v_u: Vec<T>,
    d_u: Vec<T>,
    /// I⁻¹ h_u.
    ih: Vec<Vector3<T>>,
    /// M_ur − h_u·I⁻¹h_r, then its L D Lᵀ factors.
    u: DMatrix<T>,
    /// ω, b-components, rad/s.
    pub(crate) omega: Vector3<T>,
    /// q̈.
    pub(crate) q_ddot: Vec<T>,
    /// D_r q̇_r, W.
    pub(crate) power_w: T,
}

impl<T: Real> Workspace<T> {
    fn new(bodies: &[Body], rotation: Option<&Mat3>, forces: &Forces, n: usize) -> Self {
        let zero = T::from(0.0);
        Workspace {
            terms: Terms::new(bodies, rotation, n),
            forces: forces.scratch(n),
            v_u: vec![zero; n],
            d_u: vec![zero; n],
            ih: vec![Vector3::from_element(zero); n],
            u: DMatrix::from_element(n, n, zero),
            omega: Vector3::from_element(zero),
            q_ddot: vec![zero; n],
            power_w: zero,
        }
    }
}

impl Clone for ExactModel {
    fn clone(&self) -> Self {
        ExactModel {
            system: self.system.clone(),
            bodies: self.bodies.clone(),
            total_kg: self.total_kg,
            forces: self.forces.clone(),
            h_n: self.h_n,
            scratch: Mutex::new(self.workspace().clone()),
            scratch_dual: Mutex::new(self.dual_workspace().clone()),
        }
    }
}

/// At most this many foreshortening entries in the exact model, counted per appendage as
/// (moving mass points) × k², k its coordinates: the exact jets hold each point's
/// foreshortening form densely over its beam's coordinates (8 bytes an entry, and
/// g_{,rs} beside it). A lumped nodal beam of N elements counts about N·(2N)², a consistent
/// one N·(4N)², a modal one N·K²: 100 lumped or consistent elements pass (4·10⁶, 1.6·10⁷),
/// 500 lumped elements (5·10⁸: gigabytes, seconds per evaluation) do not. The linear model
/// has no such limit.
pub const MAX_JET_ENTRIES: usize = 20_000_000;

/// Refuses appendages whose exact jets would exceed [`MAX_JET_ENTRIES`], before any
/// allocation (also what `sam check` asks before it says the exact model is available).
pub fn check_jet_size(system: &System) -> Result<()> {
    for a in system.appendages() {
        let k = a.coordinates.len();
        let moving = a
            .points
            .iter()
            .filter(|(_, g)| !g.linear.is_empty())
            .count();
        let entries = moving.saturating_mul(k.saturating_mul(k));
        if entries > MAX_JET_ENTRIES {
            return Err(SamError::Unsupported {
                file: system.source().to_string(),
                reason: Unsupported::ExactTooLarge {
                    appendage: a.spec.name.clone(),
                    elements: a.spec.elements,
                    coordinates: k,
                    entries,
                    limit: MAX_JET_ENTRIES,
                },
            });
        }
    }
    Ok(())
}

impl ExactModel {
    /// Builds the exact engine; the system must give its geometry as functions of q, and
    /// its appendages must be within [`MAX_JET_ENTRIES`] (a typed error otherwise).
    pub fn new(system: &System) -> Result<Self> {
        check_jet_size(system)?;
        let forces = match system.forces() {
            forces @ Forces::Functions { .. } if system.has_functions() => forces.clone(),
            _ => {
                return Err(SamError::Unsupported {
                    file: system.source().to_string(),
                    reason: Unsupported::ExactNeedsFunctions,
                })
            }
        };
        let bodies: Vec<Body> = system
            .bodies()
            .iter()
            .filter(|b| !matches!(b.geometry, Geometry::Constants(_)))
            .map(|b| Body {
                mass_kg: b.mass_kg,
                inertia_kgm2: b.inertia_kgm2,
                rotational: b.inertia_kgm2.iter().any(|x| *x != 0.0),
                geometry: b.geometry.clone(),
            })
            .collect();
        let n = system.n();
        let rotation = system.b_rotation();
        let mut model = ExactModel {
            system: system.clone(),
            total_kg: bodies.iter().map(|b| b.mass_kg).sum(),
            scratch: Mutex::new(Workspace::new(&bodies, rotation, &forces, n)),
            scratch_dual: Mutex::new(Workspace::new(&bodies, rotation, &forces, n)),
            bodies,
            forces,
            h_n: Vec3::zeros(),
        };
        let (q0, qd0) = (system.q0(), system.q0_dot());
        model.h_n = {
            let mut ws = model.workspace();
            let t = &mut ws.terms;
            t.mass_terms(&model.bodies, rotation, model.total_kg, q0, qd0);
            let mut h = t.inertia * system.omega0_rad_s(); // (16) at t = 0, C = identity
            for (h_r, qd) in t.h.iter().zip(qd0) {
                h += h_r * *qd;
            }
            h
        };
        Ok(model)
    }

    fn n(&self) -> usize {
        self.system.n()
    }

    /// H in N-components, kg m²/s (constant; from the initial state through (16)).
    pub fn angular_momentum_n(&self) -> Vec3 {
        self.h_n
    }

    /// The buffers of dual evaluations ([`crate::jacobian`], [`crate::stability`]).
    pub(crate) fn dual_workspace(&self) -> MutexGuard<'_, Workspace<Dual64>> {
        // A panic elsewhere cannot leave the buffers inconsistent: each use overwrites them.
        self.scratch_dual.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn workspace(&self) -> MutexGuard<'_, Workspace<f64>> {
        self.scratch.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// ω, q̈ and D_r q̇_r into `ws` at (q, q̇) and η (the b-components of H), over `f64` or
    /// a dual number (for Jacobians). ε does not enter but through η.
    pub(crate) fn evaluate<T: Real>(
        &self,
        ws: &mut Workspace<T>,
        q: &[T],
        qd: &[T],
        eta: &Vector3<T>,
    ) {
        let n = self.n();
        let zero = T::from(0.0);
        let Workspace {
            terms: t,
            forces,
            v_u,
            d_u,
            ih,
            u,
            omega,
            q_ddot,
            power_w,
        } = ws;
        t.mass_terms(&self.bodies, self.system.b_rotation(), self.total_kg, q, qd);
        let i_inv = T::inverse3(&t.inertia).unwrap_or_else(|| Matrix3::from_element(zero));
        let mut hq = Vector3::from_element(zero);
        for (h_r, &qd_r) in t.h.iter().zip(qd) {
            hq += h_r * qd_r;
        }
        let w = i_inv * (eta - hq); // (16): I ω = η − h_r q̇_r
        *omega = w;
        t.velocity_terms(&self.bodies, &w, self.total_kg);
        let free = eta.cross(&w) - t.i_dot_w - t.hdot_qd; // (16) differentiated: I ω̇ + h_r q̈_r = free
        self.forces.generalized_into(q, qd, forces, v_u, d_u);
        for (ih_u, h_u) in ih.iter_mut().zip(&t.h) {
            *ih_u = i_inv * h_u;
        }
        for r in 0..n {
            for s in 0..n {
                u[(s, r)] = t.m[(s, r)] - ih[s].dot(&t.h[r]); // (49) at q: M_ur − h_u·I⁻¹h_r
            }
        }
        for (x, uu) in q_ddot.iter_mut().zip(0..n) {
            // (19), with ω̇ eliminated through (16)
            *x = -ih[uu].dot(&free) + t.spin_terms[uu] - v_u[uu] + d_u[uu] - t.kappa[uu];
        }
        if n > 0 && !ldl_solve(u, q_ddot) {
            // Not positive definite (only a degenerate system): LU, allocating.
            let a = DMatrix::from_fn(n, n, |s, r| t.m[(s, r)] - ih[s].dot(&t.h[r]));
            let b = DVector::from_fn(n, |uu, _| {
                -ih[uu].dot(&free) + t.spin_terms[uu] - v_u[uu] + d_u[uu] - t.kappa[uu]
            });
            match T::solve(a, b) {
                Some(x) => q_ddot.copy_from_slice(x.as_slice()),
                None => q_ddot.fill(T::from(f64::NAN)),
            }
        }
        let mut p = zero;
        for (d, &v) in d_u.iter().zip(qd) {
            p += *d * v;
        }
        *power_w = p;
    }

    /// η = Cᵀ(ε) H, (47).
    fn eta<T: Real>(&self, eps: &[T; 4]) -> Vector3<T> {
        direction_cosines(eps).transpose() * self.h_n.map(T::from)
    }

    /// T + V at the state `ws` was last evaluated at, J; T from (12).
    fn energy(&self, ws: &Workspace<f64>, q: &[f64], qd: &[f64]) -> f64 {
        let (t, w) = (&ws.terms, ws.omega);
        let mut e = 0.5 * w.dot(&(t.inertia * w));
        for r in 0..qd.len() {
            e += w.dot(&t.h[r]) * qd[r];
            for s in 0..qd.len() {
                e += 0.5 * t.m[(r, s)] * qd[r] * qd[s];
            }
        }
        e + self.forces.potential_j(q, qd)
    }
}

impl Engine for ExactModel {
    fn dim(&self) -> usize {
        4 + 2 * self.n() + 1
    }

    fn initial_state(&self) -> Vec<f64> {
        let n = self.n();
        let mut y = vec![0.0; self.dim()];
        y[3] = 1.0;
        y[4..4 + n].copy_from_slice(self.system.q0());
        y[4 + n..4 + 2 * n].copy_from_slice(self.system.q0_dot());
        y
    }

    fn rhs(&self, y: &[f64], dy: &mut [f64]) {
        let n = self.n();
        let eps = eps_of(y);
        let eta = self.eta(&eps);
        let mut ws = self.workspace();
        self.evaluate(&mut ws, &y[4..4 + n], &y[4 + n..4 + 2 * n], &eta); // (16), (19)
        dy[..4].copy_from_slice(&euler_parameter_rates(&eps, &ws.omega)); // (48)
        dy[4..4 + n].copy_from_slice(&y[4 + n..4 + 2 * n]);
        dy[4 + n..4 + 2 * n].copy_from_slice(&ws.q_ddot);
        dy[4 + 2 * n] = ws.power_w;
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
        let eta = self.eta(&eps);
        let mut ws = self.workspace();
        self.evaluate(&mut ws, &q, &qd, &eta);
        // H from the state: C (I ω + h_r q̇_r), (14); equal to C Cᵀ H.
        let mut h_b = ws.terms.inertia * ws.omega;
        for (h_r, v) in ws.terms.h.iter().zip(&qd) {
            h_b += h_r * *v;
        }
        let h_n = direction_cosines(&eps) * h_b;
        let energy = self.energy(&ws, &q, &qd);
        let work = y[4 + 2 * n];
        Row {
            t_s,
            alpha_deg: angle_from_b1_deg(&eta),
            h_mag: crate::attitude::magnitude(&h_n),
            h_n,
            omega: ws.omega,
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

/// The body list of a system as [`Terms`] takes it (for tests comparing the contracted
/// terms with the materialized ones of [`crate::mass`]).
#[cfg(test)]
pub(crate) fn bodies_of(model: &ExactModel) -> (&[Body], Option<&Mat3>, f64) {
    (&model.bodies, model.system.b_rotation(), model.total_kg)
}

#[cfg(test)]
mod tests;
