//! Euler–Bernoulli cantilever beams by finite elements: stiffness, lumped mass, static
//! condensation of the slopes, foreshortening, and the generalized eigenproblem.
//!
//! One bending plane of a uniform beam of length L, cantilevered at s = 0, is cut into N
//! equal elements of length h = L/N with cubic Hermite shape functions (Przemieniecki,
//! *Theory of Matrix Structural Analysis*, 1968, §5.3; Cook et al., *Concepts and
//! Applications of Finite Element Analysis*, 4th ed., 2002, §16.3). Element e carries the
//! node values d_e = (v_a, θ_a, v_b, θ_b) of deflection v and slope θ = v' at its ends:
//!
//! ```text
//! k_e = EI/h³ [[12, 6h, −12, 6h], [6h, 4h², −6h, 2h²], [−12, −6h, 12, −6h], [6h, 2h², −6h, 4h²]]
//! g_e = ∫₀ʰ N'ᵀN' dx = 1/(30h) [[36, 3h, −36, 3h], [3h, 4h², −3h, −h²], [−36, −3h, 36, −3h], [3h, −h², −3h, 4h²]]
//! ```
//!
//! **Mass** is either
//! - *consistent* (the default): every element carries four Gauss points (4-point
//!   Gauss–Legendre, exact for the degree-6 products N_i N_j) as mass points of mass
//!   ρA h w_g/2, so Σ m_p N(x_p)ᵀN(x_p) is exactly the consistent mass matrix
//!   ρA h/420 [[156, 22h, 54, −13h], …]. Deflections and slopes are coordinates: four per node. At 20
//!   elements the first three cantilever frequencies are within 0.01 % of the analytic ones;
//! - *lumped*: ρA h at interior nodes, ρA h/2 at the root (carried by the body) and at the
//!   tip. The slopes then carry no mass and are removed by static condensation,
//!   θ = S v with S = −K_θθ⁻¹ K_θv, leaving one deflection per node and plane,
//!   K_c = K_vv + K_vθ S: two coordinates per node, for large nodal models. Lumped-mass
//!   frequencies converge like h², not h⁴: at 20 elements the first three are 0.11 %,
//!   0.40 % and 0.65 % low ([`frequency_errors`]; tested).
//!
//! A tip mass is a point mass at s = L.
//!
//! **Foreshortening**: when the beam bends, the material point at arc length s moves
//! inward along the beam by f(s) = ½ ∫₀ˢ (v'² + w'²) ds (inextensible beam, exact to
//! second order in the deflections). At node i, in one plane, f_i = ½ vᵀ F_i v with
//! F_i = Σ_{e ≤ i} T_eᵀ g_e T_e, where T_e picks d_e out of the plane's degrees of
//! freedom (and, lumped, through S out of the deflections). At a Gauss point x inside
//! element e the last term is T_eᵀ g_e(x) T_e with g_e(x) = ∫₀ˣ N'ᵀN' dx (3-point Gauss,
//! exact for the quartic integrand).
//! These quadratic terms of the node positions are SAM's g̃_{,rs}: with the centrifugal
//! load they give the geometric (centrifugal) stiffening of a spinning beam.

use crate::linear::banded::{BandCholesky, SymBand};
use nalgebra::{DMatrix, DVector, Matrix4};

/// Analytic β_n L of a uniform cantilever, the roots of cos βL cosh βL = −1 (modes 1..5).
pub const CANTILEVER_BETA_L: [f64; 5] = [
    1.875_104_068_711_961,
    4.694_091_132_974_175,
    7.854_757_438_237_613,
    10.995_540_734_875_467,
    14.137_168_391_046_47,
];

/// A uniform beam cut into equal elements, cantilevered at its root (one bending plane).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamMesh {
    /// L, m.
    pub length_m: f64,
    /// N, number of elements (and of free nodes).
    pub elements: usize,
}

/// The condensed model of one bending plane, per unit bending stiffness.
#[derive(Debug, Clone, PartialEq)]
pub struct Condensed {
    /// K_c / EI, N×N, 1/m³: stiffness on the free nodes' deflections v_1..v_N.
    pub stiffness_per_ei: DMatrix<f64>,
    /// S, N×N, 1/m: slopes θ = S v of the free nodes.
    pub slopes: DMatrix<f64>,
}

/// Cantilever modes of one plane: K φ = ω² M φ.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// ω_k, rad/s, ascending.
    pub omega_rad_s: Vec<f64>,
    /// φ_k as columns, normalized to unit modal mass (φᵀ M φ = 1 kg).
    pub shapes: DMatrix<f64>,
}

/// The element stiffness k_e for unit EI, 1/m³ (module doc).
pub fn element_stiffness(h_m: f64) -> Matrix4<f64> {
    let h = h_m;
    let h2 = h * h;
    Matrix4::new(
        12.0,
        6.0 * h,
        -12.0,
        6.0 * h,
        6.0 * h,
        4.0 * h2,
        -6.0 * h,
        2.0 * h2,
        -12.0,
        -6.0 * h,
        12.0,
        -6.0 * h,
        6.0 * h,
        2.0 * h2,
        -6.0 * h,
        4.0 * h2,
    ) / (h2 * h)
}

/// g_e = ∫₀ʰ N'ᵀN' dx, the element's foreshortening (geometric) matrix, 1/m (module doc).
pub fn element_foreshortening(h_m: f64) -> Matrix4<f64> {
    let h = h_m;
    let h2 = h * h;
    Matrix4::new(
        36.0,
        3.0 * h,
        -36.0,
        3.0 * h,
        3.0 * h,
        4.0 * h2,
        -3.0 * h,
        -h2,
        -36.0,
        -3.0 * h,
        36.0,
        -3.0 * h,
        3.0 * h,
        -h2,
        -3.0 * h,
        4.0 * h2,
    ) / (30.0 * h)
}

/// Adds element e's 4 × 4 block over (v_e, θ_e, v_{e+1}, θ_{e+1}) into the free degrees
/// of freedom (v_1, θ_1, …, v_N, θ_N) through `add(i, j, value)`: element e joins node e
/// and node e + 1, the free index of node j ≥ 1 is 2(j − 1), and the root's entries are
/// dropped (clamped).
pub(crate) fn add_element_block(
    e: usize,
    block: &Matrix4<f64>,
    mut add: impl FnMut(usize, usize, f64),
) {
    for a in 0..4 {
        for b in 0..4 {
            let (na, nb) = (e + a / 2, e + b / 2);
            if na == 0 || nb == 0 {
                continue;
            }
            add(2 * (na - 1) + a % 2, 2 * (nb - 1) + b % 2, block[(a, b)]);
        }
    }
}

impl BeamMesh {
    /// h = L/N, m.
    pub fn element_length_m(&self) -> f64 {
        self.length_m / self.elements as f64
    }

    /// Arc length of free node i = 1..N, m.
    pub fn node_s_m(&self, i: usize) -> f64 {
        self.length_m * i as f64 / self.elements as f64
    }

    /// The assembled stiffness for unit EI on the free degrees of freedom, ordered
    /// (v_1, θ_1, …, v_N, θ_N) (the root's v_0 = θ_0 = 0 are removed).
    pub fn stiffness_per_ei(&self) -> DMatrix<f64> {
        let n = self.elements;
        let k = element_stiffness(self.element_length_m());
        let mut out = DMatrix::zeros(2 * n, 2 * n);
        for e in 0..n {
            add_element_block(e, &k, |i, j, v| out[(i, j)] += v);
        }
        out
    }

    /// Lumped masses of the free nodes 1..N (kg) and of the root node (kg, carried by the
    /// body the beam is clamped to).
    pub fn lumped_masses_kg(&self, mass_per_length_kg_m: f64, tip_mass_kg: f64) -> (Vec<f64>, f64) {
        let m = mass_per_length_kg_m * self.element_length_m();
        let mut nodes = vec![m; self.elements];
        if let Some(tip) = nodes.last_mut() {
            *tip = 0.5 * m + tip_mass_kg;
        }
        (nodes, 0.5 * m)
    }

    /// The assembled stiffness for unit EI as a band matrix (half-width 3) over the same
    /// free degrees of freedom as [`BeamMesh::stiffness_per_ei`]: O(N) memory.
    pub(crate) fn stiffness_band_per_ei(&self) -> SymBand {
        let n = self.elements;
        let k = element_stiffness(self.element_length_m());
        let mut out = SymBand::zeros(2 * n, 3);
        for e in 0..n {
            add_element_block(e, &k, |i, j, v| out.add(i, j, v));
        }
        out
    }

    /// Static condensation of the slopes (module doc). `None` if K_θθ is singular, which a
    /// mesh with positive length never makes.
    pub fn condense(&self) -> Option<Condensed> {
        let n = self.elements;
        let k = self.stiffness_per_ei();
        let v_idx: Vec<usize> = (0..n).map(|i| 2 * i).collect();
        let t_idx: Vec<usize> = (0..n).map(|i| 2 * i + 1).collect();
        let pick = |rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| k[(rows[i], cols[j])])
        };
        let k_vv = pick(&v_idx, &v_idx);
        let k_vt = pick(&v_idx, &t_idx);
        let k_tt = pick(&t_idx, &t_idx);
        let k_tv = pick(&t_idx, &v_idx);
        let slopes = -k_tt.cholesky()?.solve(&k_tv);
        let stiffness_per_ei = &k_vv + &k_vt * &slopes;
        let stiffness_per_ei = 0.5 * (&stiffness_per_ei + stiffness_per_ei.transpose());
        Some(Condensed {
            stiffness_per_ei,
            slopes,
        })
    }

    /// The band Cholesky factor of K_θθ / EI (tridiagonal: each slope couples its
    /// neighbours), for θ = S v = −K_θθ⁻¹ K_θv v by banded solves; None if singular.
    pub(crate) fn slope_factor(&self, k: &SymBand) -> Option<BandCholesky> {
        BandCholesky::from_fn(self.elements, 1, |i, j| k.get(2 * i + 1, 2 * j + 1))
    }
}

/// Modes of K φ = ω² M φ, M symmetric positive definite, K symmetric: with the Cholesky
/// factor M = L Lᵀ, the symmetric matrix L⁻¹ K L⁻ᵀ has eigenvalues ω² and eigenvectors
/// y = Lᵀ φ. `None` if M is not positive definite.
pub fn generalized_modes(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Option<Modes> {
    let n = k.nrows();
    let chol = m.clone().cholesky()?;
    let l = chol.l();
    // C = L⁻¹ K L⁻ᵀ.
    let x = l.solve_lower_triangular(k)?; // L⁻¹ K
    let c = l.solve_lower_triangular(&x.transpose())?; // L⁻¹ (L⁻¹ K)ᵀ = L⁻¹ K L⁻ᵀ
    let c = 0.5 * (&c + c.transpose());
    let eig = c.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let lt = l.transpose();
    let mut shapes = DMatrix::zeros(n, n);
    let mut omega = Vec::with_capacity(n);
    for (col, &k_idx) in order.iter().enumerate() {
        let y: DVector<f64> = eig.eigenvectors.column(k_idx).into_owned();
        let mut phi = lt.solve_upper_triangular(&y)?; // φ = L⁻ᵀ y, φᵀMφ = yᵀy = 1
                                                      // Sign: largest component positive, so shapes are reproducible.
        let imax = phi.iamax();
        if phi[imax] < 0.0 {
            phi = -phi;
        }
        shapes.set_column(col, &phi);
        omega.push(eig.eigenvalues[k_idx].max(0.0).sqrt());
    }
    Some(Modes {
        omega_rad_s: omega,
        shapes,
    })
}

/// How the beam's mass is distributed (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassModel {
    /// Gauss points in every element: consistent mass, deflections and slopes as coordinates.
    Consistent,
    /// Masses at the nodes, slopes condensed: deflections only.
    Lumped,
}

/// A mass point of one plane's model: where it sits and how it moves with the plane's
/// degrees of freedom x (deflection v = ψ·x, inward motion ½ xᵀ F x, with F the
/// foreshortening of every element before `element` and of `element` up to the point).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanePoint {
    /// Arc length from the root, m.
    pub s_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// ψ: v(s) = ψ·x, as its non-zero entries (index in x, value).
    pub shape: Vec<(usize, f64)>,
    /// The element the point lies in (0-based from the root): the elements before it
    /// foreshorten the point whole, this one only up to the point.
    pub element: usize,
    /// g_e(x) = ∫₀ˣ N'ᵀN' dx of that element up to the point (all of g_e at its outer end).
    pub partial: Matrix4<f64>,
}

/// One bending plane of a cantilever: stiffness, mass and mass points over its degrees of
/// freedom x (consistent: v_1, θ_1, …, v_N, θ_N; lumped: v_1, …, v_N).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneModel {
    /// Which mass model.
    pub mass_model: MassModel,
    /// K / EI over x, 1/m³ (lumped: condensed, dense).
    pub stiffness_per_ei: DMatrix<f64>,
    /// K / EI over the full degrees of freedom d = (v_1, θ_1, …, v_N, θ_N), band form.
    pub(crate) stiffness_band_per_ei: SymBand,
    /// Lumped: the factor of K_θθ / EI, so that d = (v, S v) with S v = −K_θθ⁻¹ K_θv v;
    /// consistent: None (x = d).
    pub(crate) slope_factor: Option<BandCholesky>,
    /// g_e, the foreshortening matrix of every element (the mesh is uniform).
    pub element_foreshortening: Matrix4<f64>,
    /// M = Σ_p m_p ψ_p ψ_pᵀ, kg (root mass excluded: it does not move).
    pub mass_kg: DMatrix<f64>,
    /// The moving mass points (tip mass included).
    pub points: Vec<PlanePoint>,
    /// Mass that sits at the root and never moves, kg (lumped: half an element).
    pub root_mass_kg: f64,
    /// x of a rigid unit translation normal to the beam (v = 1 everywhere).
    pub translation: DVector<f64>,
    /// Index in x of the tip deflection v_N.
    pub tip_index: usize,
}

/// Hermite shape functions N(x) and their slopes N'(x) on an element of length h.
fn hermite(x_m: f64, h_m: f64) -> ([f64; 4], [f64; 4]) {
    let (h, t) = (h_m, x_m / h_m);
    let (t2, t3) = (t * t, t * t * t);
    (
        [
            1.0 - 3.0 * t2 + 2.0 * t3,
            h * (t - 2.0 * t2 + t3),
            3.0 * t2 - 2.0 * t3,
            h * (t3 - t2),
        ],
        [
            (6.0 * t2 - 6.0 * t) / h,
            1.0 - 4.0 * t + 3.0 * t2,
            (6.0 * t - 6.0 * t2) / h,
            3.0 * t2 - 2.0 * t,
        ],
    )
}

/// Gauss–Legendre nodes and weights on [−1, 1], 3 and 4 points.
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];
const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// g_e(x) = ∫₀ˣ N'ᵀN' dx by 3-point Gauss (exact: the integrand is quartic).
fn partial_foreshortening(x_m: f64, h_m: f64) -> Matrix4<f64> {
    let mut g = Matrix4::zeros();
    for (xi, w) in GAUSS3 {
        let (_, d) = hermite(0.5 * x_m * (xi + 1.0), h_m);
        let d = nalgebra::Vector4::from(d);
        g += (0.5 * x_m * w) * d * d.transpose();
    }
    g
}

impl PlaneModel {
    /// Builds one plane of a beam of `mass_per_length_kg_m` with a `tip_mass_kg`.
    /// `None` only if the mesh is degenerate (no elements or non-positive length).
    pub fn new(
        mesh: &BeamMesh,
        mass_model: MassModel,
        mass_per_length_kg_m: f64,
        tip_mass_kg: f64,
    ) -> Option<PlaneModel> {
        let ne = mesh.elements;
        if ne == 0 || mesh.length_m.is_nan() || mesh.length_m <= 0.0 {
            return None;
        }
        let h = mesh.element_length_m();
        let g = element_foreshortening(h);
        let band = mesh.stiffness_band_per_ei();
        match mass_model {
            MassModel::Lumped => {
                let c = mesh.condense()?;
                let slope_factor = Some(mesh.slope_factor(&band)?);
                let (masses, root) = mesh.lumped_masses_kg(mass_per_length_kg_m, tip_mass_kg);
                let points = (0..ne)
                    .map(|i| PlanePoint {
                        s_m: mesh.node_s_m(i + 1),
                        mass_kg: masses[i],
                        shape: vec![(i, 1.0)],
                        element: i,
                        partial: g,
                    })
                    .collect();
                Some(PlaneModel {
                    mass_model,
                    stiffness_per_ei: c.stiffness_per_ei,
                    stiffness_band_per_ei: band,
                    slope_factor,
                    element_foreshortening: g,
                    mass_kg: DMatrix::from_diagonal(&DVector::from_vec(masses)),
                    points,
                    root_mass_kg: root,
                    translation: DVector::from_element(ne, 1.0),
                    tip_index: ne - 1,
                })
            }
            MassModel::Consistent => {
                let dim = 2 * ne;
                let mut points = Vec::with_capacity(4 * ne + 1);
                // Global index of element e's local DOF a (None: clamped root).
                let index = |e: usize, a: usize| -> Option<usize> {
                    let node = e + a / 2;
                    (node > 0).then(|| 2 * (node - 1) + a % 2)
                };
                for e in 0..ne {
                    for (xi, w) in GAUSS4 {
                        let x = 0.5 * h * (xi + 1.0);
                        let (n, _) = hermite(x, h);
                        let shape = n
                            .iter()
                            .enumerate()
                            .filter_map(|(a, na)| index(e, a).map(|i| (i, *na)))
                            .collect();
                        points.push(PlanePoint {
                            s_m: e as f64 * h + x,
                            mass_kg: mass_per_length_kg_m * 0.5 * h * w,
                            shape,
                            element: e,
                            partial: partial_foreshortening(x, h),
                        });
                    }
                }
                if tip_mass_kg > 0.0 {
                    points.push(PlanePoint {
                        s_m: mesh.length_m,
                        mass_kg: tip_mass_kg,
                        shape: vec![(dim - 2, 1.0)],
                        element: ne - 1,
                        partial: g,
                    });
                }
                let mut mass = DMatrix::zeros(dim, dim);
                for p in &points {
                    for &(i, a) in &p.shape {
                        for &(j, b) in &p.shape {
                            mass[(i, j)] += p.mass_kg * a * b;
                        }
                    }
                }
                let translation = DVector::from_fn(dim, |i, _| if i % 2 == 0 { 1.0 } else { 0.0 });
                Some(PlaneModel {
                    mass_model,
                    stiffness_per_ei: mesh.stiffness_per_ei(),
                    stiffness_band_per_ei: band,
                    slope_factor: None,
                    element_foreshortening: g,
                    mass_kg: mass,
                    points,
                    root_mass_kg: 0.0,
                    translation,
                    tip_index: dim - 2,
                })
            }
        }
    }

    /// Number of degrees of freedom of the plane.
    pub fn dim(&self) -> usize {
        self.stiffness_per_ei.nrows()
    }

    /// The cantilever modes of the plane for bending stiffness `ei_nm2`.
    pub fn modes(&self, ei_nm2: f64) -> Option<Modes> {
        generalized_modes(&(ei_nm2 * &self.stiffness_per_ei), &self.mass_kg)
    }
}

/// Relative errors (FE/analytic − 1) of the first `count` (≤ 5) cantilever frequencies of
/// a uniform beam without tip mass, cut into `elements` elements.
pub fn frequency_errors(elements: usize, mass_model: MassModel, count: usize) -> Vec<f64> {
    let mesh = BeamMesh {
        length_m: 1.0,
        elements,
    };
    let Some(modes) = PlaneModel::new(&mesh, mass_model, 1.0, 0.0).and_then(|p| p.modes(1.0))
    else {
        return Vec::new();
    };
    CANTILEVER_BETA_L
        .iter()
        .take(count)
        .zip(&modes.omega_rad_s)
        .map(|(bl, w)| w / (bl * bl) - 1.0)
        .collect()
}
