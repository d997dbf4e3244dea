//! The beam appendages' terms of the structured engine ([`super::structured`]), applied
//! through their band forms ([`crate::appendage::BeamForms`]) in O(N) per evaluation.
//!
//! A beam's dense couplings are its foreshortening, its (condensed) stiffness and its
//! damping. With W0 = Σ_p m_p Q_p, W1 = Σ_p m_p s_p Q_p and the constants of
//! [`crate::mass::MassProperties::add_beam_foreshortening`], its terms of (50)–(52) are
//!
//! ```text
//! (50)  ω⁰·(h̄_{r,u} − h̄_{u,r}) q̇_r = 0          (the foreshortening part of h̄_{u,r} is symmetric)
//!       D̃_{u,ṙ} q̇_r = −(C q̇)_u
//! (51)  −Ĩ⁻¹η̇·h̄_{u,r} q_r = (Ĩ⁻¹η̇·(ρ × d)) (W0 q)_u
//!       ½ ω⁰·Ī_{,ur} ω⁰ q_r = ½ ω⁰·A0 ω⁰ (W0 q)_u + ½ ω⁰·A1 ω⁰ (W1 q)_u
//!       −Ṽ_{,ur} q_r = −(K q)_u
//! ```
//!
//! per bending plane, with K = EI Φᵀ Pᵀ (K_d/EI) P Φ and C Rayleigh (a M + b K, bands) or
//! modal (C = M Φ diag(2ζω) Φᵀ M over all modes: dense by nature, formed once and
//! applied by one pass over its packed upper triangle per plane, [`super::packed`]).
//!
//! Per plane, the terms on q and on q̇ are two groups of bands of
//! [`BeamForms::apply_add`]: (c0 W0 + c1 W1 − EI K) P q and −(a M + b EI K) P q̇, lifted
//! once each and lowered by Pᵀ once together.

use super::packed::SymPacked;
use crate::appendage::forms::BandGroup;
use crate::appendage::{Appendage, BeamForms, Damping};
use crate::jet::{Mat3, Vec3};
use crate::linear::banded::SymBand;
use crate::scalar::Real;
use nalgebra::{DMatrix, Vector3};
use std::sync::Arc;

/// How one beam dissipates, as the engine applies it.
#[derive(Debug, Clone)]
enum BeamDamping {
    None,
    /// C = a M + b K.
    Rayleigh(f64, f64),
    /// Per plane, −C over the plane's coordinates, dense, packed.
    Dense([SymPacked; 2]),
    /// −C of both planes, equal bit for bit (equal EI and mass in both planes): one
    /// packed triangle, applied to both planes' q̇ in one pass.
    Shared(SymPacked),
}

/// One beam's terms (module doc).
#[derive(Debug, Clone)]
pub(super) struct BeamTerms {
    forms: Arc<BeamForms>,
    /// Index of the beam's first coordinate in q.
    offset: usize,
    /// EI per plane, N m².
    ei_nm2: [f64; 2],
    w0: SymBand,
    w1: SymBand,
    /// ρ × d (51), in B.
    rho_x_d: Vec3,
    /// A0, A1 of (67) as coefficients of ω⁰_j ω⁰_l, symmetric.
    a0: Mat3,
    a1: Mat3,
    damping: BeamDamping,
}

impl BeamTerms {
    /// The terms of appendage `a`, with S* at `centre_m` and B rotated by `rotation`.
    pub(super) fn new(a: &Appendage, centre_m: &Vec3, rotation: Option<&Mat3>) -> Self {
        let rot = |v: Vec3| match rotation {
            Some(r) => r.transpose() * v,
            None => v,
        };
        let f = &a.forms;
        let m: Vec<f64> = f.points().iter().map(|p| p.mass_kg).collect();
        let ms: Vec<f64> = f.points().iter().map(|p| p.mass_kg * p.s_m).collect();
        let d = rot(a.spec.direction);
        let rho = rot(a.spec.root_m) - centre_m;
        let eye = Mat3::identity();
        let damping = match a.spec.damping {
            Damping::None => BeamDamping::None,
            Damping::Rayleigh(x, y) => BeamDamping::Rayleigh(x, y),
            Damping::Ratio(_) => {
                let [c0, c1] = [0, 1].map(|p| {
                    let idx = &f.planes()[p].coords;
                    let c =
                        DMatrix::from_fn(idx.len(), idx.len(), |i, j| a.damping[(idx[i], idx[j])]);
                    SymPacked::from_upper(&c, -1.0)
                });
                if c0 == c1 {
                    BeamDamping::Shared(c0)
                } else {
                    BeamDamping::Dense([c0, c1])
                }
            }
        };
        BeamTerms {
            forms: f.clone(),
            offset: a.offset,
            ei_nm2: a.spec.ei_nm2,
            w0: f.foreshortening(&m),
            w1: f.foreshortening(&ms),
            rho_x_d: rho.cross(&d),
            a0: eye * (-2.0 * rho.dot(&d)) + d * rho.transpose() + rho * d.transpose(), // (67)
            a1: eye * (-2.0 * d.dot(&d)) + d * d.transpose() * 2.0,                     // (67)
            damping,
        }
    }

    /// Entries of the dense damping applied per evaluation (packed: n_p(n_p + 1)/2 per
    /// plane, whether or not the planes share them; for the choice of engine and `sam
    /// check`).
    pub(super) fn dense_entries(&self) -> usize {
        match &self.damping {
            BeamDamping::Dense(c) => c.iter().map(SymPacked::stored).sum(),
            BeamDamping::Shared(c) => 2 * c.stored(),
            _ => 0,
        }
    }

    /// Coordinates of the beam.
    pub(super) fn coordinates(&self) -> usize {
        self.forms.planes().iter().map(|p| p.coords.len()).sum()
    }

    /// Adds the beam's terms of U q̈ (module doc) to `out`, given ω⁰ and Ĩ⁻¹η̇ (`e`).
    pub(super) fn add<T: Real>(
        &self,
        w0: &Vector3<T>,
        e: &Vector3<T>,
        q: &[T],
        qd: &[T],
        out: &mut [T],
    ) {
        let half = |a: &Mat3| (a.map(T::from) * w0).dot(w0) * 0.5;
        let c0 = half(&self.a0) + e.dot(&self.rho_x_d.map(T::from)); // (51)
        let c1 = half(&self.a1); // (51)
        let k = self.forms.stiffness_band();
        let zero = T::from(0.0);
        let mut work = self.forms.work::<T>();
        let planes = self.forms.planes();
        let [n0, n1] = [0, 1].map(|p| planes[p].coords.len());
        // Per plane: q_p, q̇_p and the plane's sum y_p, side by side.
        let mut buf = vec![zero; 3 * (n0 + n1)];
        let (first, second) = buf.split_at_mut(3 * n0);
        fn split<T>(b: &mut [T], np: usize) -> (&mut [T], &mut [T], &mut [T]) {
            let (qp, rest) = b.split_at_mut(np);
            let (qdp, y) = rest.split_at_mut(np);
            (qp, qdp, y)
        }
        let mut per_plane = [split(first, n0), split(second, n1)];
        for (p, (pc, (qp, qdp, y))) in planes.iter().zip(per_plane.iter_mut()).enumerate() {
            for (i, &c) in pc.coords.iter().enumerate() {
                qp[i] = q[self.offset + c];
                qdp[i] = qd[self.offset + c];
            }
            let ei = self.ei_nm2[p];
            let on_q = [(&self.w0, c0), (&self.w1, c1), (k, T::from(-ei))]; // (51)
            match &self.damping {
                BeamDamping::Rayleigh(a, b) => {
                    let on_qd = [(self.forms.mass_band(), T::from(-a)), (k, T::from(-b * ei))];
                    let groups: [BandGroup<'_, T>; 2] = [(qp, &on_q), (qdp, &on_qd)];
                    self.forms.apply_add(p, &groups, &mut work, y); // (50), (51)
                }
                BeamDamping::None | BeamDamping::Dense(_) | BeamDamping::Shared(_) => {
                    let groups: [BandGroup<'_, T>; 1] = [(qp, &on_q)];
                    self.forms.apply_add(p, &groups, &mut work, y); // (51)
                }
            }
            if let BeamDamping::Dense(c) = &self.damping {
                c[p].mul_add(qdp, y); // (50), −C q̇
            }
        }
        if let BeamDamping::Shared(c) = &self.damping {
            let [(_, qd0, y0), (_, qd1, y1)] = &mut per_plane;
            c.mul_add_pair(qd0, y0, qd1, y1); // (50), −C q̇
        }
        for (pc, (_, _, y)) in planes.iter().zip(per_plane.iter()) {
            for (&c, v) in pc.coords.iter().zip(y.iter()) {
                out[self.offset + c] += *v;
            }
        }
    }
}
