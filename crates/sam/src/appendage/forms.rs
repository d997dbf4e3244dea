//! A beam appendage's quadratic forms kept structured: foreshortening, stiffness and mass
//! as band matrices over the finite-element degrees of freedom, applied in O(N).
//!
//! One bending plane's full degrees of freedom are d = (v_1, θ_1, …, v_N, θ_N)
//! ([`crate::beam`]). Its coordinates q_p map onto them as d = P Φ q_p: Φ is the identity
//! (nodal) or the kept mode shapes (modal), and P is the identity (consistent mass, x = d)
//! or the static condensation P x = (v, S v), S v = −K_θθ⁻¹ K_θv v (lumped mass, x = v).
//! Every quadratic form of the appendage is Φᵀ Pᵀ B P Φ with B a band matrix over d
//! (half-width 3): the stiffness K/EI, the mass, and the foreshortening
//!
//! ```text
//! Σ_p w_p F_p = Σ_e (Σ_{p beyond e} w_p) g_e + Σ_{p in e} w_p g_e(x_p)      (assembled over d)
//! ```
//!
//! for any weights w_p of the mass points p (F_p = Σ_{e before p} g_e + g_{e_p}(x_p), the
//! point's foreshortening, module doc of [`crate::beam`]). Lumped, P is applied by two
//! banded solves with the tridiagonal K_θθ: so K_c = Pᵀ K P = K_vv − K_vθ K_θθ⁻¹ K_θv and
//! the condensed foreshortening, dense as matrices, cost O(N) per product. Materialized
//! dense forms are for the dense engine and the exact model's jets only.

use super::PlaneCoordinates;
use crate::linear::banded::{BandCholesky, SymBand};
use crate::scalar::Real;
use nalgebra::{DMatrix, Matrix4};
use std::sync::OnceLock;

/// A moving mass point of the beam as the forms see it.
#[derive(Debug, Clone, PartialEq)]
pub struct FormPoint {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Arc length from the root, m.
    pub s_m: f64,
    /// The element it lies in.
    pub element: usize,
    /// g_e(x), that element's foreshortening up to the point.
    pub partial: Matrix4<f64>,
}

/// The structured forms of one beam appendage (module doc).
#[derive(Debug, Clone)]
pub struct BeamForms {
    /// N, elements.
    elements: usize,
    /// K / EI over d.
    stiffness: SymBand,
    /// M over d (the moving points' masses).
    mass: SymBand,
    /// Lumped: K_θθ / EI factored; consistent: None.
    slope_factor: Option<BandCholesky>,
    /// g_e (uniform mesh).
    g: Matrix4<f64>,
    /// The moving mass points, in the appendage's order.
    points: Vec<FormPoint>,
    /// Each plane's coordinates and Φ.
    planes: [PlaneCoordinates; 2],
    /// Per point, its foreshortening over the appendage's coordinates, dense (formed on
    /// the first request, for the exact model's jets).
    dense_points: OnceLock<Vec<DMatrix<f64>>>,
}

impl PartialEq for BeamForms {
    fn eq(&self, other: &Self) -> bool {
        // The cache is derived from the rest.
        self.elements == other.elements
            && self.stiffness == other.stiffness
            && self.mass == other.mass
            && self.slope_factor == other.slope_factor
            && self.g == other.g
            && self.points == other.points
            && self.planes == other.planes
    }
}

impl BeamForms {
    /// Collects the forms; `mass` is over d, `points` in the appendage's order.
    pub(super) fn new(
        elements: usize,
        stiffness: SymBand,
        mass: SymBand,
        slope_factor: Option<BandCholesky>,
        g: Matrix4<f64>,
        points: Vec<FormPoint>,
        planes: [PlaneCoordinates; 2],
    ) -> Self {
        BeamForms {
            elements,
            stiffness,
            mass,
            slope_factor,
            g,
            points,
            planes,
            dense_points: OnceLock::new(),
        }
    }

    /// The moving mass points.
    pub fn points(&self) -> &[FormPoint] {
        &self.points
    }

    /// Each plane's coordinates (indices within the appendage) and Φ.
    pub fn planes(&self) -> &[PlaneCoordinates; 2] {
        &self.planes
    }

    /// K / EI over d.
    pub(crate) fn stiffness_band(&self) -> &SymBand {
        &self.stiffness
    }

    /// M over d.
    pub(crate) fn mass_band(&self) -> &SymBand {
        &self.mass
    }

    /// Σ_p w_p F_p over d for the weights `w` (one per point), O(N) (module doc).
    pub(crate) fn foreshortening(&self, w: &[f64]) -> SymBand {
        let ne = self.elements;
        // Per element: the weight of the points beyond it, and its own points' partials.
        let mut beyond = vec![0.0; ne + 1];
        let mut own = vec![Matrix4::zeros(); ne];
        for (p, wp) in self.points.iter().zip(w) {
            beyond[p.element] += wp;
            own[p.element] += p.partial * *wp;
        }
        // beyond[e] = Σ of weights of points in elements > e.
        let mut acc = 0.0;
        for e in (0..ne).rev() {
            let here = beyond[e];
            beyond[e] = acc;
            acc += here;
        }
        let mut out = SymBand::zeros(2 * ne, 3);
        for e in 0..ne {
            let block = self.g * beyond[e] + own[e];
            for a in 0..4 {
                for b in 0..4 {
                    let (na, nb) = (e + a / 2, e + b / 2);
                    if na == 0 || nb == 0 {
                        continue;
                    }
                    out.add(2 * (na - 1) + a % 2, 2 * (nb - 1) + b % 2, block[(a, b)]);
                }
            }
        }
        out
    }

    /// d = P x (module doc), over `f64` or a dual number.
    fn lift<T: Real>(&self, x: &[T]) -> Vec<T> {
        let Some(f) = &self.slope_factor else {
            return x.to_vec();
        };
        let ne = self.elements;
        let zero = T::from(0.0);
        let mut d = vec![zero; 2 * ne];
        for i in 0..ne {
            d[2 * i] = x[i];
        }
        let mut kd = vec![zero; 2 * ne];
        self.stiffness.mul_add(&d, &mut kd);
        let mut t: Vec<T> = (0..ne).map(|i| kd[2 * i + 1]).collect();
        f.solve_in_place(&mut t); // K_θθ⁻¹ K_θv v
        for i in 0..ne {
            d[2 * i + 1] = -t[i]; // θ = S v
        }
        d
    }

    /// x = Pᵀ y for y over d (module doc): y_v − K_vθ K_θθ⁻¹ y_θ lumped.
    fn lower<T: Real>(&self, y: Vec<T>) -> Vec<T> {
        let Some(f) = &self.slope_factor else {
            return y;
        };
        let ne = self.elements;
        let zero = T::from(0.0);
        let mut z: Vec<T> = (0..ne).map(|i| y[2 * i + 1]).collect();
        f.solve_in_place(&mut z);
        let mut lz = vec![zero; 2 * ne];
        for i in 0..ne {
            lz[2 * i + 1] = z[i];
        }
        let mut w = vec![zero; 2 * ne];
        self.stiffness.mul_add(&lz, &mut w);
        (0..ne).map(|i| y[2 * i] - w[2 * i]).collect()
    }

    /// Φᵀ Pᵀ (Σ_j c_j B_j) P Φ x_p for plane p's coordinates x_p and the bands B_j with
    /// coefficients c_j (over `f64` or a dual number): one lift P, one product per band,
    /// one Pᵀ; O(N) per band (plus Φ's dense products when modal).
    pub(crate) fn apply<T: Real>(&self, terms: &[(&SymBand, T)], plane: usize, x: &[T]) -> Vec<T> {
        let phi = &self.planes[plane].phi;
        let full: Vec<T> = match phi {
            Some(f) => {
                let mut out = vec![T::from(0.0); f.nrows()];
                T::gemv(&mut out, f, x, false);
                out
            }
            None => x.to_vec(),
        };
        let d = self.lift(&full);
        let mut y = vec![T::from(0.0); d.len()];
        let mut by = vec![T::from(0.0); d.len()];
        for (band, c) in terms {
            by.iter_mut().for_each(|v| *v = T::from(0.0));
            band.mul_add(&d, &mut by);
            for (yi, bi) in y.iter_mut().zip(&by) {
                *yi += *bi * *c;
            }
        }
        let back = self.lower(y);
        match phi {
            Some(f) => {
                let mut out = vec![T::from(0.0); f.ncols()];
                for (j, o) in out.iter_mut().enumerate() {
                    let mut s = T::from(0.0);
                    for (i, b) in back.iter().enumerate() {
                        s += *b * f[(i, j)];
                    }
                    *o = s;
                }
                out
            }
            None => back,
        }
    }

    /// P Φ of plane p, dense (2N × n_p).
    fn lifted_basis(&self, plane: usize) -> DMatrix<f64> {
        let k = self.planes[plane].coords.len();
        let dim = match &self.planes[plane].phi {
            Some(f) => f.nrows(),
            None => k,
        };
        let mut out = DMatrix::zeros(2 * self.elements, k);
        for j in 0..k {
            let col: Vec<f64> = match &self.planes[plane].phi {
                Some(f) => f.column(j).iter().copied().collect(),
                None => (0..dim).map(|i| if i == j { 1.0 } else { 0.0 }).collect(),
            };
            let d = self.lift(&col);
            out.column_mut(j).copy_from_slice(&d);
        }
        out
    }

    /// Φᵀ Pᵀ B P Φ of plane p for each band B, dense (n_p × n_p), symmetric.
    pub(crate) fn dense(&self, bands: &[&SymBand], plane: usize) -> Vec<DMatrix<f64>> {
        let x = self.lifted_basis(plane);
        bands.iter().map(|b| self.dense_with(b, &x)).collect()
    }

    fn dense_with(&self, band: &SymBand, x: &DMatrix<f64>) -> DMatrix<f64> {
        let mut bx = DMatrix::zeros(x.nrows(), x.ncols());
        for j in 0..x.ncols() {
            let col: Vec<f64> = x.column(j).iter().copied().collect();
            let mut y = vec![0.0; col.len()];
            band.mul_add(&col, &mut y);
            bx.column_mut(j).copy_from_slice(&y);
        }
        let m = x.transpose() * bx;
        0.5 * (&m + m.transpose())
    }

    /// Point k's foreshortening Q_k over the appendage's coordinates (both planes, block
    /// diagonal), dense: the point moves inward by ½ qᵀ Q_k q. Formed for all points on
    /// the first call (O(points · n²) memory: the exact model's jets need them dense).
    pub fn point_form(&self, k: usize) -> &DMatrix<f64> {
        let all = self.dense_points.get_or_init(|| {
            let nc = self.planes[0].coords.len() + self.planes[1].coords.len();
            let bases = [self.lifted_basis(0), self.lifted_basis(1)];
            (0..self.points.len())
                .map(|p| {
                    let mut w = vec![0.0; self.points.len()];
                    w[p] = 1.0;
                    let band = self.foreshortening(&w);
                    let mut out = DMatrix::zeros(nc, nc);
                    for (plane, basis) in bases.iter().enumerate() {
                        let block = self.dense_with(&band, basis);
                        let idx = &self.planes[plane].coords;
                        for (i, &ci) in idx.iter().enumerate() {
                            for (j, &cj) in idx.iter().enumerate() {
                                out[(ci, cj)] = block[(i, j)];
                            }
                        }
                    }
                    out
                })
                .collect()
        });
        &all[k]
    }
}
