//! Mass properties of S for S*: I, h_u, M_ur and their derivatives in q.
//!
//! Roth & Kane 1976, (10), (11), (14), and their rigid-body forms (55), (61)–(67); restated
//! in EQUATIONS.md, "Mass quantities". Every quantity is a sum of body contributions taken
//! about the reference point O, minus the contribution of a fictitious particle of mass
//! m = Σ m_R at the moving mass centre S*:
//!
//! ```text
//! I    = Σ_R [J^R + m_R (g·g U − g gᵀ)]     − m (g*·g* U − g* g*ᵀ)
//! h_u  = Σ_R [J^R ω^R_{,u} + m_R g × g_{,u}] − m g* × g*_{,u}
//! M_ur = Σ_R [m_R g_{,u}·g_{,r} + ω^R_{,u}·J^R ω^R_{,r}] − m g*_{,u}·g*_{,r}
//! ```
//!
//! with g* = Σ m_R g^R / m and J^R = β I^{R/R*} βᵀ. These are exact identities (the terms
//! in Σ m_R p^R vanish), and they keep each body's sum over the few coordinates it depends
//! on. The derivatives follow by the product rule; the code below writes each one out.

use crate::appendage::Appendage;
use crate::jet::{BodyJet, Mat3, Vec3};
use crate::scalar::Real;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// How many derivatives to form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Needs {
    /// Form I_{,rs} (the linear model's A_ur).
    pub inertia_rs: bool,
    /// Form M_{ur,s} (the exact model's velocity terms).
    pub m_s: bool,
}

/// Mass properties of S for S* at one configuration q (over `f64`, or over a dual number
/// when they are themselves being differentiated: [`crate::scalar`]).
#[derive(Debug, Clone)]
pub struct MassProperties<T = f64> {
    /// Number of internal coordinates.
    pub n: usize,
    /// Total mass, kg.
    pub mass_kg: f64,
    /// g*, position of S* from O, m.
    pub mass_centre_m: Vector3<T>,
    /// I, the central inertia matrix of S, kg m².
    pub inertia: Matrix3<T>,
    /// I_{,r}.
    pub inertia_r: Vec<Matrix3<T>>,
    /// I_{,rs} (empty unless asked for).
    pub inertia_rs: Vec<Vec<Matrix3<T>>>,
    /// h_u.
    pub h: Vec<Vector3<T>>,
    /// h_{u,r}, indexed `[u][r]`.
    pub h_ur: Vec<Vec<Vector3<T>>>,
    /// M_ur.
    pub m: DMatrix<T>,
    /// M_{ur,s}, indexed `[s]` then (u, r) (empty unless asked for).
    pub m_s: Vec<DMatrix<T>>,
}

/// One contribution: a mass at a point with jet, and optionally a rotational inertia.
struct Term<'a, T> {
    mass: f64,
    jet: &'a BodyJet<T>,
    inertia_body: Option<&'a Mat3>,
}

impl<T: Real> MassProperties<T> {
    fn zero(n: usize, needs: Needs) -> Self {
        let m0 = Matrix3::from_element(T::from(0.0));
        let v0 = Vector3::from_element(T::from(0.0));
        MassProperties {
            n,
            mass_kg: 0.0,
            mass_centre_m: v0,
            inertia: m0,
            inertia_r: vec![m0; n],
            inertia_rs: if needs.inertia_rs {
                vec![vec![m0; n]; n]
            } else {
                Vec::new()
            },
            h: vec![v0; n],
            h_ur: vec![vec![v0; n]; n],
            m: DMatrix::from_element(n, n, T::from(0.0)),
            m_s: if needs.m_s {
                vec![DMatrix::from_element(n, n, T::from(0.0)); n]
            } else {
                Vec::new()
            },
        }
    }

    /// Sums the bodies' contributions. `bodies` pairs each body's mass (kg) and central
    /// inertia in its own axes (kg m²) with its jet at the configuration of interest.
    pub fn from_jets(n: usize, bodies: &[(f64, Mat3, BodyJet<T>)], needs: Needs) -> Self {
        let mut out = MassProperties::zero(n, needs);
        let mass: f64 = bodies.iter().map(|b| b.0).sum();
        out.mass_kg = mass;
        let centre = centroid_jet(n, bodies);
        out.mass_centre_m = centre.g;
        for (m, inertia, jet) in bodies {
            let has_inertia = inertia.iter().any(|x| *x != 0.0);
            out.add(&Term {
                mass: *m,
                jet,
                inertia_body: has_inertia.then_some(inertia),
            });
        }
        out.add(&Term {
            mass: -mass,
            jet: &centre,
            inertia_body: None,
        });
        out
    }

    /// U_ur = M_ur − h_u·I⁻¹h_r, the paper's (49) at q = 0 (with Ĩ⁻¹); at any q, the matrix
    /// of q̈ in the exact equations (19) once ω̇ is eliminated. `inertia_inv` is I⁻¹.
    pub fn u_matrix(&self, inertia_inv: &Matrix3<T>) -> DMatrix<T> {
        DMatrix::from_fn(self.n, self.n, |u, r| {
            self.m[(u, r)] - (inertia_inv * self.h[u]).dot(&self.h[r]) // (49)
        })
    }

    fn add(&mut self, t: &Term<'_, T>) {
        let j = t.jet;
        let d = &j.deps;
        let k = d.len();
        let m = T::from(t.mass);
        let g = j.g;
        let eye = Matrix3::<T>::identity();
        // Translational part, about O.
        self.inertia += (eye * g.dot(&g) - g * g.transpose()) * m; // (10), (65)
        for a in 0..k {
            let ga = j.g_r[a];
            let r = d[a];
            // (66)
            self.inertia_r[r] +=
                (eye * (g.dot(&ga) * 2.0) - ga * g.transpose() - g * ga.transpose()) * m;
            self.h[r] += g.cross(&ga) * m; // (61)
            for b in 0..k {
                let (gb, gab) = (j.g_r[b], j.g_rs[a][b]);
                let s = d[b];
                // h_{u,r} with u = r(a), r = s(b): m (g_{,r} × g_{,u} + g × g_{,ur})
                self.h_ur[r][s] += (gb.cross(&ga) + g.cross(&gab)) * m; // (62)
                self.m[(r, s)] += m * ga.dot(&gb); // (55)
                if !self.inertia_rs.is_empty() {
                    // (67)
                    self.inertia_rs[r][s] += (eye * ((gb.dot(&ga) + g.dot(&gab)) * 2.0)
                        - gab * g.transpose()
                        - ga * gb.transpose()
                        - gb * ga.transpose()
                        - g * gab.transpose())
                        * m;
                }
                if !self.m_s.is_empty() {
                    for c in 0..k {
                        // M_{ur,s}: u = d[a], r = d[b], s = d[c]
                        let v = j.g_rs[a][c].dot(&gb) + ga.dot(&j.g_rs[b][c]);
                        self.m_s[d[c]][(r, s)] += m * v;
                    }
                }
            }
        }
        // Rotational part: J = β I βᵀ and its derivatives.
        let Some(ib) = t.inertia_body else {
            return;
        };
        let ib: Matrix3<T> = ib.map(T::from);
        let beta = j.beta;
        let jm = beta * ib * beta.transpose();
        self.inertia += jm; // (65), rotational part
        let j_r: Vec<Matrix3<T>> = (0..k)
            .map(|a| {
                let x = j.beta_r[a] * ib * beta.transpose();
                x + x.transpose()
            })
            .collect();
        for a in 0..k {
            let r = d[a];
            self.inertia_r[r] += j_r[a]; // (66)
            self.h[r] += jm * j.omega_r[a]; // (61)
            for b in 0..k {
                let s = d[b];
                let wa = j.omega_r[a];
                let wb = j.omega_r[b];
                self.h_ur[r][s] += j_r[b] * wa + jm * j.omega_rs[a][b]; // (62)
                self.m[(r, s)] += wa.dot(&(jm * wb)); // (55)
                if !self.inertia_rs.is_empty() {
                    let x = j.beta_rs[a][b] * ib * beta.transpose()
                        + j.beta_r[a] * ib * j.beta_r[b].transpose();
                    self.inertia_rs[r][s] += x + x.transpose();
                }
                if !self.m_s.is_empty() {
                    for c in 0..k {
                        let v = j.omega_rs[a][c].dot(&(jm * wb))
                            + wa.dot(&(j_r[c] * wb))
                            + wa.dot(&(jm * j.omega_rs[b][c]));
                        self.m_s[d[c]][(r, s)] += v;
                    }
                }
            }
        }
    }
}

/// The velocity terms of the exact equations (19), contracted without forming M_{ur,s}:
/// κ_u = Σ_{r,s} (M_{ur,s} − ½ M_{rs,u}) q̇_r q̇_s, at the configuration of the jets.
///
/// Body by body (local coordinates a, b, c of its `deps`), with ġ-like sums
/// A = Σ_{b,c} g_{,bc} q̇_b q̇_c, Ω = Σ_b ω_{,b} q̇_b, W_a = Σ_c ω_{,ac} q̇_c,
/// W'_a = Σ_b ω_{,ba} q̇_b, B = Σ_b W_b q̇_b and J̇ = Σ_c J_{,c} q̇_c, the product rule on
/// (55) gives
///
/// ```text
/// κ_a = m g_{,a}·A + (W_a − W'_a)·J Ω + ω_{,a}·J̇ Ω + ω_{,a}·J B − ½ Ω·J_{,a} Ω
/// ```
///
/// and the particle at S* (mass −m, g*_{,u} = Σ m_R g^R_{,u} / m) adds
/// −(Σ_R m_R g^R_{,u})·(Σ_R m_R A^R) / m. Each body costs O(k²) for its k coordinates, so
/// κ costs O(Σ k²) where M_{ur,s} would cost O(n³).
pub fn convective<T: Real>(n: usize, bodies: &[(f64, Mat3, BodyJet<T>)], qd: &[T]) -> Vec<T> {
    let zero = T::from(0.0);
    let v0 = Vector3::from_element(zero);
    let mut kappa = vec![zero; n];
    let mut weighted_gu = vec![v0; n];
    let mut weighted_a = v0;
    let mut total = 0.0;
    for (m, inertia, j) in bodies {
        total += m;
        let k = j.deps.len();
        let mt = T::from(*m);
        let mut acc = v0;
        for b in 0..k {
            for c in 0..k {
                acc += j.g_rs[b][c] * (qd[j.deps[b]] * qd[j.deps[c]]);
            }
        }
        weighted_a += acc * mt;
        for a in 0..k {
            let u = j.deps[a];
            kappa[u] += j.g_r[a].dot(&acc) * mt; // translational part
            weighted_gu[u] += j.g_r[a] * mt;
        }
        if inertia.iter().all(|x| *x == 0.0) || k == 0 {
            continue;
        }
        let ib: Matrix3<T> = inertia.map(T::from);
        let bt = j.beta.transpose();
        let jm = j.beta * ib * bt;
        let mut omega = v0;
        let mut j_dot = Matrix3::from_element(zero);
        let mut w = vec![v0; k];
        let mut w_t = vec![v0; k];
        let j_r: Vec<Matrix3<T>> = (0..k)
            .map(|a| {
                let x = j.beta_r[a] * ib * bt;
                x + x.transpose()
            })
            .collect();
        for b in 0..k {
            let qb = qd[j.deps[b]];
            omega += j.omega_r[b] * qb;
            j_dot += j_r[b] * qb;
            for c in 0..k {
                let qc = qd[j.deps[c]];
                w[b] += j.omega_rs[b][c] * qc; // W_b = Σ_c ω_{,bc} q̇_c
                w_t[c] += j.omega_rs[b][c] * qb; // W'_c = Σ_b ω_{,bc} q̇_b
            }
        }
        let mut bb = v0;
        for b in 0..k {
            bb += w[b] * qd[j.deps[b]];
        }
        let j_omega = jm * omega;
        let jd_omega = j_dot * omega;
        let j_b = jm * bb;
        for a in 0..k {
            let wa = j.omega_r[a];
            kappa[j.deps[a]] += (w[a] - w_t[a]).dot(&j_omega) + wa.dot(&jd_omega) + wa.dot(&j_b)
                - omega.dot(&(j_r[a] * omega)) * 0.5; // rotational part
        }
    }
    if total > 0.0 {
        for u in 0..n {
            kappa[u] -= weighted_gu[u].dot(&weighted_a) / T::from(total); // S*
        }
    }
    kappa
}

/// The jet of the mass centre S*: g* = Σ m_R g^R / Σ m_R, over all coordinates used
/// (translational part only: β, ω and their derivatives are left empty).
fn centroid_jet<T: Real>(n: usize, bodies: &[(f64, Mat3, BodyJet<T>)]) -> BodyJet<T> {
    let mut used = vec![false; n];
    for (_, _, jet) in bodies {
        for &r in &jet.deps {
            used[r] = true;
        }
    }
    let deps: Vec<usize> = (0..n).filter(|&r| used[r]).collect();
    let mut local = vec![usize::MAX; n];
    for (a, &r) in deps.iter().enumerate() {
        local[r] = a;
    }
    // S* is a particle: only g, g_{,r}, g_{,rs} are read (`add` with no inertia), so the
    // rotational derivatives (k² matrices) are left empty rather than allocated as zeros.
    let k = deps.len();
    let v0 = Vector3::from_element(T::from(0.0));
    let mut c = BodyJet {
        g: v0,
        g_r: vec![v0; k],
        g_rs: vec![vec![v0; k]; k],
        beta: Matrix3::identity(),
        beta_r: Vec::new(),
        beta_rs: Vec::new(),
        omega_r: Vec::new(),
        omega_rs: Vec::new(),
        deps,
    };
    let total: f64 = bodies.iter().map(|b| b.0).sum();
    for (m, _, jet) in bodies {
        let w = T::from(m / total);
        c.g += jet.g * w;
        for (a, &r) in jet.deps.iter().enumerate() {
            c.g_r[local[r]] += jet.g_r[a] * w;
            for (b, &s) in jet.deps.iter().enumerate() {
                c.g_rs[local[r]][local[s]] += jet.g_rs[a][b] * w;
            }
        }
    }
    c
}

impl MassProperties<f64> {
    /// Adds the beam appendages' foreshortening parts of h_{u,r} and I_{,ur} at q = 0 to
    /// properties summed from the jets at rest ([`crate::appendage::PolynomialGeometry::
    /// jet_at_rest`], which leave g_{,rs} out), in B rotated by `rotation` if given.
    ///
    /// A beam point p at g_p = root + s_p d with g_{p,rs} = −d Q_p, and S* (mass m,
    /// g*_{,rs} = −d Σ_p m_p Q_p / m), contribute through (62) and (67)
    ///
    /// ```text
    /// h_{u,r} += −(ρ × d) W0_ur                       (62)
    /// I_{,ur} += W0_ur A0 + W1_ur A1                   (67)
    /// A0 = −2 (ρ·d) E + d ρᵀ + ρ dᵀ,  A1 = −2 (d·d) E + 2 d dᵀ,  ρ = root − g*
    /// ```
    ///
    /// with W0 = Σ_p m_p Q_p and W1 = Σ_p m_p s_p Q_p, which the beam forms as band
    /// matrices ([`crate::appendage::BeamForms::foreshortening`]). Dense here, for the
    /// tilde quantities; the structured engine applies them in O(n) instead.
    pub fn add_beam_foreshortening(&mut self, appendages: &[Appendage], rotation: Option<&Mat3>) {
        let rt = rotation.map(|r| r.transpose());
        let rot = |v: Vec3| match &rt {
            Some(r) => r * v,
            None => v,
        };
        let eye = Mat3::identity();
        for a in appendages {
            let f = &a.forms;
            let m: Vec<f64> = f.points().iter().map(|p| p.mass_kg).collect();
            let ms: Vec<f64> = f.points().iter().map(|p| p.mass_kg * p.s_m).collect();
            let (w0, w1) = (f.foreshortening(&m), f.foreshortening(&ms));
            let d = rot(a.spec.direction);
            let rho = rot(a.spec.root_m) - self.mass_centre_m;
            let h_coef = -rho.cross(&d); // (62)
            let a0 = eye * (-2.0 * rho.dot(&d)) + d * rho.transpose() + rho * d.transpose();
            let a1 = eye * (-2.0 * d.dot(&d)) + d * d.transpose() * 2.0; // (67)
            for (plane, pc) in f.planes().iter().enumerate() {
                let dense = f.dense(&[&w0, &w1], plane);
                for (i, &ci) in pc.coords.iter().enumerate() {
                    let u = a.offset + ci;
                    for (j, &cj) in pc.coords.iter().enumerate() {
                        let r = a.offset + cj;
                        let (x0, x1) = (dense[0][(i, j)], dense[1][(i, j)]);
                        self.h_ur[u][r] += h_coef * x0; // (62)
                        if !self.inertia_rs.is_empty() {
                            self.inertia_rs[u][r] += a0 * x0 + a1 * x1; // (67)
                        }
                    }
                }
            }
        }
    }
}
