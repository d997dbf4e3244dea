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
use crate::beam::add_element_block;
use crate::linear::banded::{mul_add_sum, BandCholesky, SymBand};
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

/// One group of [`BeamForms::apply_add`]: a vector of a plane's coordinates and the bands,
/// with their coefficients, that act on it.
pub(crate) type BandGroup<'a, T> = (&'a [T], &'a [(&'a SymBand, T)]);

/// Buffers of [`BeamForms::apply_add`] (one set per beam and evaluation, reused across
/// its planes and groups).
#[derive(Debug, Clone)]
pub(crate) struct FormsWork<T> {
    /// A plane's degrees of freedom x = Φ q_p (modal), length 2N or N.
    x: Vec<T>,
    /// d = P x, length 2N.
    d: Vec<T>,
    /// The sum over d, length 2N.
    y: Vec<T>,
    /// Slope-sized scratch, length N.
    t: Vec<T>,
}

/// The structured forms of one beam appendage (module doc).
#[derive(Debug, Clone, PartialEq)]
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
    dense_points: DensePoints,
}

/// Per point, its foreshortening over the appendage's coordinates, dense, formed on the
/// first request; derived from the rest of [`BeamForms`], so any two compare equal.
#[derive(Debug, Clone, Default)]
struct DensePoints(OnceLock<Vec<DMatrix<f64>>>);

impl PartialEq for DensePoints {
    fn eq(&self, _: &Self) -> bool {
        true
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
            dense_points: DensePoints::default(),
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
            add_element_block(e, &block, |i, j, v| out.add(i, j, v));
        }
        out
    }

    /// d = P x (module doc) into `d` (length 2N lumped, x's length consistent), over
    /// `f64` or a dual number; `t` (length N) is scratch. Lumped: θ = −K_θθ⁻¹ (K_θv v).
    fn lift_into<T: Real>(&self, x: &[T], d: &mut [T], t: &mut [T]) {
        let Some(f) = &self.slope_factor else {
            d.copy_from_slice(x);
            return;
        };
        let zero = T::from(0.0);
        for (i, di) in d.chunks_exact_mut(2).enumerate() {
            di[0] = x[i];
            di[1] = zero;
        }
        t.fill(zero);
        let one = [(&self.stiffness, T::from(1.0))];
        mul_add_sum(&one, d, t, (1..d.len()).step_by(2)); // K_θv v
        f.solve_in_place(t); // K_θθ⁻¹ K_θv v
        for (di, ti) in d.chunks_exact_mut(2).zip(t.iter()) {
            di[1] = -*ti; // θ = S v
        }
    }

    /// x = Pᵀ y for y over d (module doc), added to `out`: y_v − K_vθ K_θθ⁻¹ y_θ lumped.
    /// `y` is overwritten (scratch); `t` (length N) is scratch.
    fn lower_add<T: Real>(&self, y: &mut [T], t: &mut [T], out: &mut [T]) {
        let Some(f) = &self.slope_factor else {
            out.iter_mut().zip(y.iter()).for_each(|(o, v)| *o += *v);
            return;
        };
        let zero = T::from(0.0);
        for (ti, yi) in t.iter_mut().zip(y.chunks_exact(2)) {
            *ti = yi[1];
        }
        f.solve_in_place(t); // K_θθ⁻¹ y_θ
        for (yi, (ti, oi)) in y.chunks_exact_mut(2).zip(t.iter().zip(out.iter_mut())) {
            *oi += yi[0];
            yi[0] = zero;
            yi[1] = *ti;
        }
        let minus = [(&self.stiffness, T::from(-1.0))];
        mul_add_sum(&minus, y, out, (0..y.len()).step_by(2)); // − K_vθ K_θθ⁻¹ y_θ
    }

    /// out += Φᵀ Pᵀ Σ_g Σ_j c_gj B_gj P Φ x_g for plane p: each group g is a vector x_g of
    /// the plane's coordinates and the bands B_gj with coefficients c_gj (over `f64` or a
    /// dual number). One lift P per group, one fused pass over each group's bands, one Pᵀ
    /// for all: O(N) per band (plus Φ's dense products when modal); `work` holds the
    /// buffers, sized by [`BeamForms::work`].
    pub(crate) fn apply_add<T: Real>(
        &self,
        plane: usize,
        groups: &[BandGroup<'_, T>],
        work: &mut FormsWork<T>,
        out: &mut [T],
    ) {
        let phi = &self.planes[plane].phi;
        let zero = T::from(0.0);
        let FormsWork { x, d, y, t } = work;
        y.fill(zero);
        for (xg, bands) in groups {
            let xs: &[T] = match phi {
                Some(f) => {
                    T::gemv(x, f, xg, false);
                    x
                }
                None => xg,
            };
            self.lift_into(xs, d, t);
            mul_add_sum(bands, d, y, (0..d.len()).step_by(1));
        }
        match phi {
            Some(f) => {
                x.fill(zero);
                self.lower_add(y, t, x);
                for (j, o) in out.iter_mut().enumerate() {
                    let mut s = zero;
                    for (i, b) in x.iter().enumerate() {
                        s += *b * f[(i, j)];
                    }
                    *o += s;
                }
            }
            None => self.lower_add(y, t, out),
        }
    }

    /// Buffers for [`BeamForms::apply_add`].
    pub(crate) fn work<T: Real>(&self) -> FormsWork<T> {
        let zero = T::from(0.0);
        let dofs = 2 * self.elements;
        let plane_dim = if self.slope_factor.is_some() {
            self.elements
        } else {
            dofs
        };
        FormsWork {
            x: vec![zero; plane_dim],
            d: vec![zero; dofs],
            y: vec![zero; dofs],
            t: vec![zero; self.elements],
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
        let (mut d, mut t) = (vec![0.0; 2 * self.elements], vec![0.0; self.elements]);
        for j in 0..k {
            let col: Vec<f64> = match &self.planes[plane].phi {
                Some(f) => f.column(j).iter().copied().collect(),
                None => (0..dim).map(|i| if i == j { 1.0 } else { 0.0 }).collect(),
            };
            self.lift_into(&col, &mut d, &mut t);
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
        let all = self.dense_points.0.get_or_init(|| {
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
