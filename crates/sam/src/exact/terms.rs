//! The exact model's mass terms at one configuration, contracted body by body into
//! reused buffers: nothing is allocated per evaluation.
//!
//! Roth & Kane 1976, (16) and (19), with I, h_u and M_ur as EQUATIONS.md's sums over the
//! bodies (mass.rs's module doc: each body about O, less a particle of mass m = Σ m_R at
//! S*). The equations need few of the derivative tensors themselves, only their
//! contractions with q̇ and ω; each is formed body by body over the k coordinates the
//! body depends on, never as an n×n×3 tensor. With ġ = Σ_a g_{,a} q̇_a,
//! A = Σ_{a,b} g_{,ab} q̇_a q̇_b, Ω = Σ_a ω_{,a} q̇_a, W_a = Σ_c ω_{,ac} q̇_c,
//! W'_a = Σ_b ω_{,ba} q̇_b, B = Σ_a W_a q̇_a, J = β I^R βᵀ, J_{,a} = X_a + X_aᵀ with
//! X_a = β_{,a} I^R βᵀ and J̇ = Σ_a J_{,a} q̇_a, one body of mass m contributes
//!
//! ```text
//! I                         m (g·g U − g gᵀ) + J                                  (10)
//! h_a                       m g × g_{,a} + J ω_{,a}                                (61)
//! M_ab                      m g_{,a}·g_{,b} + ω_{,a}·J ω_{,b}                      (55)
//! Σ_rs h_{r,s} q̇_r q̇_s      m g × A + J̇ Ω + J B
//! κ_a                       m g_{,a}·A + (W_a − W'_a)·J Ω + ω_{,a}·J̇ Ω + ω_{,a}·J B − ½ Ω·J_{,a} Ω
//! İ ω                       m (2 (g·ġ) ω − ġ (g·ω) − g (ġ·ω)) + J̇ ω
//! ½ ω·I_{,a} ω              m ((g·g_{,a}) ω·ω − (ω·g_{,a}) (ω·g)) + ω·X_a ω
//! ω·Σ_r (h_{a,r} − h_{r,a}) q̇_r   2m ω·(ġ × g_{,a}) + ω·(J̇ ω_{,a} − J_{,a} Ω + J (W_a − W'_a))
//! ```
//!
//! where κ_u = Σ_{r,s} (M_{ur,s} − ½ M_{rs,u}) q̇_r q̇_s. The particle at S* (mass −m,
//! g* = G/m with G = Σ m_R g^R, and m g*_{,u} = Σ m_R g^R_{,u}) adds the same translational
//! terms; its g*_{,rs} enters only through m A* = Σ m_R A^R. A body costs O(k²), S* O(n),
//! and M_ur, the only n×n quantity, O(n²).

use crate::jet::{BodyJet, Mat3};
use crate::model::Geometry;
use crate::scalar::Real;
use nalgebra::{DMatrix, Matrix3, Vector3};
use num_dual::HyperDual;

/// One body of a functions-form system, as the exact model evaluates it.
#[derive(Debug, Clone)]
pub(crate) struct Body {
    /// m_R, kg.
    pub(crate) mass_kg: f64,
    /// I^R in the body's own axes, kg m² (zero for a particle).
    pub(crate) inertia_kgm2: Mat3,
    /// Whether I^R is not zero.
    pub(crate) rotational: bool,
    /// g^R(q) and β^R(q).
    pub(crate) geometry: Geometry,
}

/// One body's jet and the contractions of it both passes use.
#[derive(Debug, Clone)]
struct BodyWork<T> {
    /// Index of the body in the model's list.
    body: usize,
    jet: BodyJet<T>,
    /// ġ.
    g_dot: Vector3<T>,
    /// J = β I^R βᵀ.
    j: Matrix3<T>,
    /// X_a = β_{,a} I^R βᵀ (J_{,a} = X_a + X_aᵀ).
    x: Vec<Matrix3<T>>,
    /// J̇.
    j_dot: Matrix3<T>,
    /// Ω, the angular velocity of the body in B.
    spin: Vector3<T>,
    /// W_a − W'_a.
    w_diff: Vec<Vector3<T>>,
}

/// Everything one evaluation forms, kept between evaluations so that none allocates.
#[derive(Debug, Clone)]
pub(crate) struct Terms<T> {
    /// The bodies that move with q (the others' jets are constant).
    bodies: Vec<BodyWork<T>>,
    /// Σ over the bodies that do not move with q of m (g·g U − g gᵀ) + J, and of m g.
    fixed_inertia: Matrix3<T>,
    fixed_g: Vector3<T>,
    /// q as hyper-dual numbers with zero derivative parts (each body seeds its own).
    hyper: Vec<HyperDual<T>>,
    /// I, kg m².
    pub(crate) inertia: Matrix3<T>,
    /// h_u.
    pub(crate) h: Vec<Vector3<T>>,
    /// M_ur.
    pub(crate) m: DMatrix<T>,
    /// κ_u = Σ_{r,s} (M_{ur,s} − ½ M_{rs,u}) q̇_r q̇_s.
    pub(crate) kappa: Vec<T>,
    /// Σ_{r,s} h_{r,s} q̇_r q̇_s.
    pub(crate) hdot_qd: Vector3<T>,
    /// İ ω (after [`Terms::velocity_terms`]).
    pub(crate) i_dot_w: Vector3<T>,
    /// ½ ω·I_{,u} ω − ω·Σ_r (h_{u,r} − h_{r,u}) q̇_r (after [`Terms::velocity_terms`]).
    pub(crate) spin_terms: Vec<T>,
    /// Σ m_R g^R_{,u} (m g*_{,u}).
    weighted_g_u: Vec<Vector3<T>>,
    /// G = Σ m_R g^R, Ġ and Σ m_R A^R.
    weighted_g: Vector3<T>,
    weighted_g_dot: Vector3<T>,
    weighted_a: Vector3<T>,
}

impl<T: Real> Terms<T> {
    /// Buffers for `bodies` over n coordinates; the bodies that depend on no coordinate are
    /// summed here once (in B rotated by `rotation`, if given).
    pub(crate) fn new(bodies: &[Body], rotation: Option<&Mat3>, n: usize) -> Self {
        let zero = T::from(0.0);
        let v0 = Vector3::from_element(zero);
        let m0 = Matrix3::from_element(zero);
        let q0 = vec![zero; n];
        let mut hyper = vec![HyperDual::from_re(zero); n];
        let mut work = Vec::new();
        let (mut fixed_inertia, mut fixed_g) = (m0, v0);
        for (index, b) in bodies.iter().enumerate() {
            let deps = match &b.geometry {
                Geometry::Functions(f) => f.deps.clone(),
                Geometry::Polynomial(p) => p.jet(&q0).deps,
                Geometry::Constants(j) => j.deps.clone(),
            };
            let k = if b.rotational { deps.len() } else { 0 };
            let mut w = BodyWork {
                body: index,
                jet: BodyJet::zero(deps),
                g_dot: v0,
                j: m0,
                x: vec![m0; k],
                j_dot: m0,
                spin: v0,
                w_diff: vec![v0; k],
            };
            if !w.jet.deps.is_empty() {
                work.push(w);
                continue;
            }
            w.jet_at(b, rotation, &q0, &mut hyper);
            let (g, m) = (w.jet.g, T::from(b.mass_kg));
            fixed_inertia += (Matrix3::identity() * g.dot(&g) - g * g.transpose()) * m; // (10)
            fixed_g += g * m;
            if b.rotational {
                let ib: Matrix3<T> = b.inertia_kgm2.map(T::from);
                fixed_inertia += w.jet.beta * ib * w.jet.beta.transpose(); // (10), J
            }
        }
        Terms {
            bodies: work,
            fixed_inertia,
            fixed_g,
            hyper,
            inertia: m0,
            h: vec![v0; n],
            m: DMatrix::from_element(n, n, zero),
            kappa: vec![zero; n],
            hdot_qd: v0,
            i_dot_w: v0,
            spin_terms: vec![zero; n],
            weighted_g_u: vec![v0; n],
            weighted_g: v0,
            weighted_g_dot: v0,
            weighted_a: v0,
        }
    }

    /// Every body's jet at q (in B rotated by `rotation`, if given), then I, h_u, M_ur, κ_u
    /// and Σ h_{r,s} q̇_r q̇_s: the terms that do not depend on ω.
    pub(crate) fn mass_terms(
        &mut self,
        bodies: &[Body],
        rotation: Option<&Mat3>,
        total_kg: f64,
        q: &[T],
        qd: &[T],
    ) {
        let zero = T::from(0.0);
        let v0 = Vector3::from_element(zero);
        let eye = Matrix3::<T>::identity();
        for (h, &x) in self.hyper.iter_mut().zip(q) {
            *h = HyperDual::from_re(x);
        }
        self.inertia = self.fixed_inertia;
        self.h.fill(v0);
        self.m.fill(zero);
        self.kappa.fill(zero);
        self.weighted_g_u.fill(v0);
        self.hdot_qd = v0;
        self.weighted_g = self.fixed_g;
        self.weighted_g_dot = v0;
        self.weighted_a = v0;
        for w in self.bodies.iter_mut() {
            let body = &bodies[w.body];
            w.jet_at(body, rotation, q, &mut self.hyper);
            let j = &w.jet;
            let d = &j.deps;
            let k = d.len();
            let m = T::from(body.mass_kg);
            let g = j.g;
            let mut g_dot = v0;
            let mut a_acc = v0;
            for a in 0..k {
                g_dot += j.g_r[a] * qd[d[a]];
                for b in 0..k {
                    a_acc += j.g_rs[a][b] * (qd[d[a]] * qd[d[b]]);
                }
            }
            w.g_dot = g_dot;
            self.inertia += (eye * g.dot(&g) - g * g.transpose()) * m; // (10)
            self.hdot_qd += g.cross(&a_acc) * m;
            self.weighted_g += g * m;
            self.weighted_g_dot += g_dot * m;
            self.weighted_a += a_acc * m;
            for a in 0..k {
                let ga = j.g_r[a];
                self.h[d[a]] += g.cross(&ga) * m; // (61)
                self.kappa[d[a]] += ga.dot(&a_acc) * m;
                self.weighted_g_u[d[a]] += ga * m;
                for b in 0..k {
                    self.m[(d[a], d[b])] += ga.dot(&j.g_r[b]) * m; // (55)
                }
            }
            if !body.rotational {
                continue;
            }
            let ib: Matrix3<T> = body.inertia_kgm2.map(T::from);
            let bt = j.beta.transpose();
            let jm = j.beta * ib * bt;
            w.j = jm;
            self.inertia += jm; // (10), rotational part
            let mut spin = v0;
            let mut j_dot = Matrix3::from_element(zero);
            let mut bb = v0;
            for a in 0..k {
                let xa = j.beta_r[a] * ib * bt;
                w.x[a] = xa;
                let qa = qd[d[a]];
                spin += j.omega_r[a] * qa;
                j_dot += (xa + xa.transpose()) * qa;
                let mut diff = v0;
                for c in 0..k {
                    let qc = qd[d[c]];
                    diff += (j.omega_rs[a][c] - j.omega_rs[c][a]) * qc;
                    bb += j.omega_rs[a][c] * (qc * qa); // B = Σ_a W_a q̇_a
                }
                w.w_diff[a] = diff;
            }
            w.spin = spin;
            w.j_dot = j_dot;
            let j_spin = jm * spin;
            let jd_spin = j_dot * spin;
            let j_b = jm * bb;
            self.hdot_qd += jd_spin + j_b;
            for a in 0..k {
                let wa = j.omega_r[a];
                let jwa = jm * wa;
                self.h[d[a]] += jwa; // (61)
                for b in 0..k {
                    self.m[(d[a], d[b])] += j.omega_r[b].dot(&jwa); // (55)
                }
                self.kappa[d[a]] += w.w_diff[a].dot(&j_spin) + wa.dot(&jd_spin) + wa.dot(&j_b)
                    - spin.dot(&(w.x[a] * spin)); // ½ Ω·J_{,a} Ω = Ω·X_a Ω
            }
        }
        if total_kg <= 0.0 {
            return;
        }
        // The particle of mass −m at S*.
        let (gw, aw) = (self.weighted_g, self.weighted_a);
        let inv_m = T::from(1.0 / total_kg);
        self.inertia -= (eye * gw.dot(&gw) - gw * gw.transpose()) * inv_m; // (10)
        self.hdot_qd -= gw.cross(&aw) * inv_m;
        let g_star = gw * inv_m;
        let n = self.h.len();
        for u in 0..n {
            let gu = self.weighted_g_u[u];
            self.h[u] -= g_star.cross(&gu); // (61)
            self.kappa[u] -= gu.dot(&aw) * inv_m;
            for r in 0..n {
                self.m[(u, r)] -= gu.dot(&self.weighted_g_u[r]) * inv_m; // (55)
            }
        }
    }

    /// İ ω and ½ ω·I_{,u} ω − ω·Σ_r (h_{u,r} − h_{r,u}) q̇_r at ω, after
    /// [`Terms::mass_terms`] at the same (q, q̇).
    pub(crate) fn velocity_terms(&mut self, bodies: &[Body], omega: &Vector3<T>, total_kg: f64) {
        let w = *omega;
        let zero = T::from(0.0);
        let ww = w.dot(&w);
        let mut i_dot_w = Vector3::from_element(zero);
        self.spin_terms.fill(zero);
        for b in &self.bodies {
            let body = &bodies[b.body];
            let j = &b.jet;
            let d = &j.deps;
            let m = T::from(body.mass_kg);
            let (g, gd) = (j.g, b.g_dot);
            let gw = g.dot(&w);
            i_dot_w += (w * (g.dot(&gd) * 2.0) - gd * gw - g * gd.dot(&w)) * m;
            for (a, &u) in d.iter().enumerate() {
                let ga = j.g_r[a];
                self.spin_terms[u] +=
                    (g.dot(&ga) * ww - w.dot(&ga) * gw) * m - w.dot(&gd.cross(&ga)) * (m * 2.0);
            }
            if !body.rotational {
                continue;
            }
            i_dot_w += b.j_dot * w;
            let j_dot_w = b.j_dot.transpose() * w; // J̇ symmetric: ω·J̇ v = (J̇ ω)·v
            for (a, &u) in d.iter().enumerate() {
                let xa = b.x[a];
                let ja_spin = (xa + xa.transpose()) * b.spin;
                self.spin_terms[u] += w.dot(&(xa * w))
                    - (j_dot_w.dot(&j.omega_r[a]) - w.dot(&ja_spin) + w.dot(&(b.j * b.w_diff[a])));
            }
        }
        if total_kg > 0.0 {
            let inv_m = T::from(1.0 / total_kg);
            let g_star = self.weighted_g * inv_m;
            let gd_star = self.weighted_g_dot * inv_m;
            let gw = g_star.dot(&w);
            i_dot_w -= (w * (g_star.dot(&gd_star) * 2.0) - gd_star * gw - g_star * gd_star.dot(&w))
                * T::from(total_kg);
            for (u, gu) in self.weighted_g_u.iter().enumerate() {
                self.spin_terms[u] -=
                    g_star.dot(gu) * ww - w.dot(gu) * gw - w.dot(&gd_star.cross(gu)) * 2.0;
            }
        }
        self.i_dot_w = i_dot_w;
    }
}

impl<T: Real> BodyWork<T> {
    /// The body's jet at q, in B rotated by `rotation` if given.
    fn jet_at(
        &mut self,
        body: &Body,
        rotation: Option<&Mat3>,
        q: &[T],
        hyper: &mut [HyperDual<T>],
    ) {
        match &body.geometry {
            Geometry::Functions(f) => f.jet_into(q, hyper, &mut self.jet),
            // An appendage's point forms its jet on demand (allocating; appendage/mod.rs).
            Geometry::Polynomial(p) => self.jet = p.jet(q),
            Geometry::Constants(j) => {
                self.jet.g = j.g.map(T::from);
                self.jet.beta = j.beta.map(T::from);
            }
        }
        if let Some(r) = rotation {
            self.jet.rotate(r);
        }
    }
}

/// Solves a x = b for symmetric positive-definite `a` by an L D Lᵀ factorization over
/// `T` (no square roots), in place: `a`'s strict lower triangle becomes L, its diagonal D,
/// and `x` (b on entry) the solution. False, with `a` and `x` spoilt, if a pivot is not
/// positive.
pub(crate) fn ldl_solve<T: Real>(a: &mut DMatrix<T>, x: &mut [T]) -> bool {
    let n = x.len();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)] * a[(k, k)];
        }
        if !(d.re() > 0.0 && d.re().is_finite()) {
            return false;
        }
        a[(j, j)] = d;
        let d_inv = d.recip();
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)] * a[(k, k)];
            }
            a[(i, j)] = s * d_inv;
        }
    }
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= a[(i, k)] * x[k];
        }
        x[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = x[i] / a[(i, i)];
        for k in i + 1..n {
            s -= a[(k, i)] * x[k];
        }
        x[i] = s;
    }
    true
}
