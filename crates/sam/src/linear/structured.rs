//! The structured linear engine: (50)–(54) contracted through their structure, O(n + nnz)
//! per evaluation, for systems whose couplings are sparse (chains, booms, many bodies
//! each moving with few coordinates).
//!
//! Measured from S*, the coefficient tensors of (50)–(52) split into parts each cheap to
//! contract. With c_u = g̃*_{,u} (the partial velocities of S*) and m the total mass, the
//! fictitious particle at S* contributes exactly −m c_r × c_u to h̃_{u,r}, −m c_u·c_r to
//! M̃_ur and −m (2 c_u·c_r E − c_u c_rᵀ − c_r c_uᵀ) to Ĩ_{,ur} wherever no body couples
//! u and r ((55), (62), (67) in [`crate::mass`]); adding these back gives the barred
//! tensors, whose entries vanish (exactly, in floating point too: the same products are
//! added back) wherever no body couples u and r:
//!
//! - rank-3 parts, through n-vectors: h̃_u, A_u = Ĩ_{,u}, c_u = g̃*_{,u}, e.g.
//!   Σ_r h̃_u·Ĩ⁻¹A_r ω⁰ q̇_r = h̃_u·Ĩ⁻¹(Σ_r q̇_r A_r) ω⁰ and the particle-at-S* terms
//!   m c_r × c_u, m c_u·c_r, m (2 c_u·c_r E − c_u c_rᵀ − c_r c_uᵀ);
//! - sparse parts, as lists of non-zero entries: h̄_{u,r}, Ī_{,ur}, D̃_{u,ṙ},
//!   −Ṽ_{,ur} + D̃_{u,r};
//! - beam appendages' foreshortening, condensed stiffness and damping, dense as
//!   matrices, through their band forms ([`super::beams`]), O(N) per beam (modal-ratio
//!   damping, dense by nature: one pass over a packed triangle per bending plane, O(N²));
//! - U = M̄ − W D Wᵀ of (49), solved by Woodbury over M̄'s band Cholesky factor
//!   ([`super::banded`]), factored once.
//!
//! The sums are the same as the dense engine's ([`super::dense`]); only their order
//! differs, so the two agree to round-off (tested on every shipped example and a
//! generated boom, `val_engines`).

use super::banded::{half_bandwidth, Woodbury};
use super::beams::BeamTerms;
use super::dense::PAIRS;
use crate::forces::ForceTildes;
use crate::jet::BodyJet;
use crate::jet::{Mat3, Vec3};
use crate::mass::{MassProperties, Needs};
use crate::model::{Geometry, System};
use crate::scalar::Real;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// A non-zero entry (u, r) of a sparse coefficient tensor.
#[derive(Debug, Clone, Copy)]
struct Entry<V> {
    u: u32,
    r: u32,
    v: V,
}

/// What the structured engine found in the system, for the choice of engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sparsity {
    /// Non-zero entries in h̄_{u,r}, Ī_{,ur}, D̃_{u,ṙ} and −Ṽ_{,ur} + D̃_{u,r} together
    /// (without the beams' couplings, applied through their band forms).
    pub nnz: usize,
    /// Entries of the beams' modal-ratio damping, dense by nature (packed upper
    /// triangles, n_p(n_p + 1)/2 per bending plane): O(n²) per evaluation.
    pub dense_damping: usize,
    /// Half-bandwidth of M̄ (the bodies' own M̃, without S*'s rank-3 part).
    pub band: usize,
    /// Coordinates of beam appendages, whose foreshortening, stiffness and damping are
    /// applied through band forms (about 60 operations per coordinate).
    pub beam_coordinates: usize,
}

impl Sparsity {
    /// Operations per evaluation, roughly, of the structured engine.
    pub fn structured_cost(&self, n: usize) -> usize {
        3 * self.nnz
            + 2 * self.dense_damping
            + n * (4 * self.band + 130)
            + 60 * self.beam_coordinates
    }
}

/// Operations per evaluation, roughly, of the dense engine.
pub fn dense_cost(n: usize) -> usize {
    14 * n * n + 10 * n
}

/// The structured engine's data.
#[derive(Debug, Clone)]
pub(super) struct Structured {
    n: usize,
    mass_kg: f64,
    i_inv: Vec3,
    a_r: Vec<Mat3>,
    h: Vec<Vec3>,
    c: Vec<Vec3>,
    v_r: Vec<f64>,
    /// h̄_{u,r}.
    h_ur: Vec<Entry<Vec3>>,
    /// ½ Ī_{,ur} as coefficients of ω⁰_j ω⁰_l, (j, l) in [`PAIRS`].
    i_ur: Vec<Entry<[f64; 6]>>,
    /// D̃_{u,ṙ}.
    d_dot: Vec<Entry<f64>>,
    /// −Ṽ_{,ur} + D̃_{u,r}.
    y0: Vec<Entry<f64>>,
    /// The beam appendages' dense couplings, through their band forms.
    beams: Vec<BeamTerms>,
    u_solve: Woodbury,
}

/// The non-zero entries of a dense matrix.
fn entries(m: &DMatrix<f64>) -> Vec<Entry<f64>> {
    let mut out = Vec::new();
    for r in 0..m.ncols() {
        for u in 0..m.nrows() {
            let v = m[(u, r)];
            if v != 0.0 {
                out.push(Entry {
                    u: u as u32,
                    r: r as u32,
                    v,
                });
            }
        }
    }
    out
}

impl Structured {
    /// Builds the engine, or says why not (None: M̄ or U's Woodbury form is singular).
    pub(super) fn new(system: &System) -> Option<(Self, Sparsity)> {
        let n = system.n();
        let t = system.tilde();
        // With beam appendages: the tensors without their foreshortening and their
        // stiffness and damping blocks, which `beams` applies instead.
        let appendages = system.appendages();
        let (own_mass, own_forces): (Option<MassProperties>, Option<ForceTildes>) =
            if appendages.is_empty() {
                (None, None)
            } else {
                let needs = Needs {
                    inertia_rs: true,
                    m_s: false,
                };
                (
                    Some(MassProperties::from_jets(n, &system.jets_at_rest(), needs)),
                    Some(system.forces().tildes_without_quadratic(n)),
                )
            };
        let mp = own_mass.as_ref().unwrap_or(&t.mass);
        let beams: Vec<BeamTerms> = appendages
            .iter()
            .map(|a| BeamTerms::new(a, &mp.mass_centre_m, system.b_rotation()))
            .collect();
        let c = centre_partials(system);
        let m = mp.mass_kg;
        let eye = Mat3::identity();
        let mut h_ur = Vec::new();
        let mut i_ur = Vec::new();
        let mut m_bar = mp.m.clone();
        for u in 0..n {
            for r in 0..n {
                let (cu, cr) = (c[u], c[r]);
                // (62): S*'s −m c_r × c_u added back, with the products of mass.rs.
                let v = mp.h_ur[u][r] + cr.cross(&cu) * m;
                if v != Vec3::zeros() {
                    h_ur.push(Entry {
                        u: u as u32,
                        r: r as u32,
                        v,
                    });
                }
                // (67): S*'s −m (2 c_u·c_r E − c_u c_rᵀ − c_r c_uᵀ) added back.
                let star =
                    (eye * (cr.dot(&cu) * 2.0) - cu * cr.transpose() - cr * cu.transpose()) * m;
                let a = mp.inertia_rs[u][r] + star;
                if a != Mat3::zeros() {
                    let s = PAIRS.map(|(j, l)| {
                        if j == l {
                            0.5 * a[(j, j)]
                        } else {
                            0.5 * (a[(j, l)] + a[(l, j)])
                        }
                    });
                    i_ur.push(Entry {
                        u: u as u32,
                        r: r as u32,
                        v: s,
                    });
                }
                m_bar[(u, r)] += m * cu.dot(&cr); // (55): S*'s −m c_u·c_r added back
            }
        }
        let f = own_forces.as_ref().unwrap_or(&t.forces);
        let d_dot = entries(&f.d_rsdot);
        let y0 = entries(&(-&f.v_rs + &f.d_rs));
        let band = half_bandwidth(&m_bar);
        let i_diag = mp.inertia.diagonal();
        let w = DMatrix::from_fn(n, 6, |u, k| if k < 3 { c[u][k] } else { mp.h[u][k - 3] });
        let d = [m, m, m, 1.0 / i_diag[0], 1.0 / i_diag[1], 1.0 / i_diag[2]];
        let u_solve = Woodbury::new(&m_bar, band, w, d)?; // (49)
        let sparsity = Sparsity {
            nnz: h_ur.len() + i_ur.len() + d_dot.len() + y0.len(),
            dense_damping: beams.iter().map(BeamTerms::dense_entries).sum(),
            band,
            beam_coordinates: beams.iter().map(BeamTerms::coordinates).sum(),
        };
        Some((
            Structured {
                n,
                mass_kg: m,
                i_inv: i_diag.map(|x| 1.0 / x),
                a_r: mp.inertia_r.clone(),
                h: mp.h.clone(),
                c,
                v_r: f.v_r.iter().copied().collect(),
                h_ur,
                i_ur,
                d_dot,
                y0,
                beams,
                u_solve,
            },
            sparsity,
        ))
    }

    /// q̈ from (54) given η, η̇, q and q̇, into `qdd` (which also holds U q̈ on the way).
    pub(super) fn qdd<T: Real>(
        &self,
        eta: &Vector3<T>,
        eta_dot: &Vector3<T>,
        q: &[T],
        qd: &[T],
        qdd: &mut [T],
    ) {
        let zero = T::from(0.0);
        let v0 = Vector3::from_element(zero);
        let inv = |v: Vector3<T>| v.zip_map(&self.i_inv, |x, i| x * i);
        let lift = |v: &Vec3| v.map(T::from);
        let w0 = inv(*eta); // ω⁰ = Ĩ⁻¹η
        let e = inv(*eta_dot); // Ĩ⁻¹η̇
        let mut aq = Matrix3::from_element(zero);
        let mut aqd = Matrix3::from_element(zero);
        let (mut hqd, mut cq, mut cqd) = (v0, v0, v0);
        for r in 0..self.n {
            let a = self.a_r[r].map(T::from);
            aq += a * q[r];
            aqd += a * qd[r];
            hqd += lift(&self.h[r]) * qd[r];
            cq += lift(&self.c[r]) * q[r];
            cqd += lift(&self.c[r]) * qd[r];
        }
        let m = self.mass_kg;
        let p1 = inv(aqd * w0); // Ĩ⁻¹ Σ q̇_r A_r ω⁰, (50)
        let p2 = inv(hqd); // Ĩ⁻¹ Σ q̇_r h̃_r, (50)
        let aqe = aq * e; // Σ q_r A_r Ĩ⁻¹η̇, (51)
        let p3 = inv(aq * w0); // Ĩ⁻¹ Σ q_r A_r ω⁰, (51)
        let k1 = cqd.cross(&w0) * T::from(-2.0 * m); // (50), S*'s part of h_{r,u} − h_{u,r}
        let k2 = e.cross(&cq) * T::from(m); // (51), S*'s part of h_{u,r}
        let w2 = w0.dot(&w0);
        let w0_cq = w0.dot(&cq);
        for u in 0..self.n {
            let au = self.a_r[u].map(T::from) * w0;
            let hu = lift(&self.h[u]);
            let cu = lift(&self.c[u]);
            let x = hu.dot(&p1) - au.dot(&p2) + cu.dot(&k1); // (50), rank-3 parts
            let y = inv(hu).dot(&aqe) + cu.dot(&k2)
                - au.dot(&p3)
                - (w2 * cu.dot(&cq) - w0.dot(&cu) * w0_cq) * m; // (51), rank-3 parts
            let z = -e.dot(&hu) + w0.dot(&au) * 0.5 - T::from(self.v_r[u]); // (52)
            qdd[u] = x + y + z;
        }
        for Entry { u, r, v } in &self.h_ur {
            let (u, r) = (*u as usize, *r as usize);
            let v = lift(v);
            let wv = w0.dot(&v);
            qdd[r] += wv * qd[u]; // (50), ω⁰·h̄_{r,u} q̇_r with the roles swapped
            qdd[u] -= wv * qd[r] + e.dot(&v) * q[r]; // (50) and (51)
        }
        let ww = PAIRS.map(|(j, l)| w0[j] * w0[l]);
        for Entry { u, r, v } in &self.i_ur {
            let mut s = zero;
            for k in 0..6 {
                s += ww[k] * v[k];
            }
            qdd[*u as usize] += s * q[*r as usize]; // (51), ½ ω⁰·Ī_{,ur} ω⁰ q_r
        }
        for Entry { u, r, v } in &self.d_dot {
            qdd[*u as usize] += qd[*r as usize] * *v; // (50), D̃_{u,ṙ}
        }
        for Entry { u, r, v } in &self.y0 {
            qdd[*u as usize] += q[*r as usize] * *v; // (51), −Ṽ_{,ur} + D̃_{u,r}
        }
        for b in &self.beams {
            b.add(&w0, &e, q, qd, qdd); // (50), (51): the beams' dense couplings
        }
        self.u_solve.solve_in_place(qdd); // (54)
    }
}

/// c_r = g̃*_{,r} = Σ_R m_R g̃^R_{,r} / m, in B (rotated as the system's B is), summed in
/// the order and with the products of [`crate::mass`]'s mass-centre jet, so that S*'s
/// terms added back cancel its terms in the tilde quantities bit for bit. Only first
/// derivatives are formed (an appendage point's are its linear part).
fn centre_partials(system: &System) -> Vec<Vec3> {
    let n = system.n();
    let zero_q = vec![0.0; n];
    let total: f64 = system.bodies().iter().map(|b| b.mass_kg).sum();
    let rt = system.b_rotation().map(|r| r.transpose());
    let mut c = vec![Vec3::zeros(); n];
    for b in system.bodies() {
        let (deps, g_r): (Vec<usize>, Vec<Vec3>) = match &b.geometry {
            Geometry::Functions(f) => {
                let j: BodyJet = f.jet(&zero_q);
                (j.deps, j.g_r)
            }
            Geometry::Constants(j) => (j.deps.clone(), j.g_r.clone()),
            Geometry::Polynomial(p) => p.linear.iter().copied().unzip(),
        };
        let w = b.mass_kg / total;
        for (&r, g) in deps.iter().zip(&g_r) {
            let g = match &rt {
                Some(rt) => rt * g,
                None => *g,
            };
            c[r] += g * w;
        }
    }
    c
}
