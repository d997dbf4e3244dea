//! Flexible appendages described by their engineering data: beam booms built by sam.
//!
//! An `[[appendages]]` entry of kind `"beam"` is a uniform Euler–Bernoulli beam clamped
//! at `root` to a body fixed in B, along the unit vector d = `direction`, bending along
//! e_u and e_w (`bending`, or derived). Its finite-element model ([`crate::beam`]) turns
//! into what SAM needs:
//!
//! - **mass points** with positions polynomial in the appendage's coordinates q:
//!   g_p(q) = root + s_p d + e_u (ψ_p·x_u) + e_w (ψ_p·x_w) − d ½ (x_uᵀF_p x_u + x_wᵀF_p x_w),
//!   where x_u, x_w are the plane degrees of freedom (nodal: the coordinates themselves;
//!   modal: x = Φ q through the kept mode shapes). The quadratic term is the
//!   foreshortening; it gives g̃_{,rs} and with it the centrifugal stiffening. Positions are
//!   exact to second order in the deflections, in the linear and in the exact model alike;
//!   [`PolynomialGeometry::jet`] gives the jet (g, g_{,r}, g_{,rs}) exactly at any q;
//! - the potential ½ qᵀ K q (K = EI Φᵀ K_plane Φ) and the dissipation D = −C q̇, with C
//!   from a modal damping ratio ζ (C = M Φ diag(2ζω) Φᵀ M over all modes, mass-normalized
//!   Φ; modal: diag(2ζ ω_k m_k)) or Rayleigh damping C = a M + b K.
//!
//! Coordinates are named per node, `NAME_u{i}`, `NAME_w{i}` (deflections along e_u, e_w,
//! m) and, with consistent mass, `NAME_du{i}`, `NAME_dw{i}` (slopes, rad), node by node; or
//! per mode, `NAME_m{k}` (tip deflection of mode k, m), in ascending frequency.

pub mod check;
pub mod report;

use crate::beam::{BeamMesh, MassModel, Modes, PlaneModel};
use crate::forces::Quadratic;
use crate::jet::{BodyJet, Vec3};
use crate::scalar::Real;
use nalgebra::{DMatrix, DVector};

/// How the appendage dissipates energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// None.
    None,
    /// The same modal damping ratio ζ in every cantilever mode.
    Ratio(f64),
    /// C = a M + b K (a in 1/s, b in s).
    Rayleigh(f64, f64),
}

/// The checked engineering data of a beam appendage (SI units, b-components).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamSpec {
    /// Name; prefix of the coordinate names.
    pub name: String,
    /// Root position in B, m.
    pub root_m: Vec3,
    /// d, unit vector along the undeformed beam.
    pub direction: Vec3,
    /// e_u, e_w: unit bending directions, orthogonal to d and to each other.
    pub bending: [Vec3; 2],
    /// L, m.
    pub length_m: f64,
    /// ρA, kg/m.
    pub mass_per_length_kg_m: f64,
    /// EI for bending along e_u and along e_w, N m².
    pub ei_nm2: [f64; 2],
    /// N, number of elements.
    pub elements: usize,
    /// Tip mass, kg.
    pub tip_mass_kg: f64,
    /// Damping.
    pub damping: Damping,
    /// Lumped or consistent mass.
    pub mass_model: MassModel,
    /// Keep the K lowest cantilever modes instead of the nodal coordinates.
    pub modes: Option<usize>,
}

/// A mass point whose position is a polynomial of degree two in q, fixed orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialGeometry {
    /// Global indices of the coordinates the point depends on, sorted.
    pub deps: Vec<usize>,
    /// Position at q = 0, m.
    pub g0: Vec3,
    /// ∂g/∂q_r at q = 0, one per entry of `deps`.
    pub linear: Vec<Vec3>,
    /// g_{,ab} = `quadratic_direction` × `quadratic[(a, b)]`, constant.
    pub quadratic: DMatrix<f64>,
    /// The direction of the quadratic part (−d for foreshortening).
    pub quadratic_direction: Vec3,
}

impl PolynomialGeometry {
    /// The jet at q (global coordinates), over `f64` or a dual number: exact, since the
    /// position is a quadratic.
    pub fn jet<T: Real>(&self, q: &[T]) -> BodyJet<T> {
        let k = self.deps.len();
        let x: Vec<T> = self.deps.iter().map(|&r| q[r]).collect();
        let mut jet = BodyJet::zero(self.deps.clone());
        let lift = |v: &Vec3| v.map(T::from);
        let dir = lift(&self.quadratic_direction);
        let mut quad = T::from(0.0);
        jet.g = lift(&self.g0);
        for a in 0..k {
            let mut qa = T::from(0.0);
            for b in 0..k {
                qa += x[b] * self.quadratic[(a, b)];
            }
            quad += x[a] * qa * 0.5;
            jet.g += lift(&self.linear[a]) * x[a];
            jet.g_r[a] = lift(&self.linear[a]) + dir * qa;
            for b in 0..k {
                jet.g_rs[a][b] = dir * T::from(self.quadratic[(a, b)]);
            }
        }
        jet.g += dir * quad;
        jet
    }
}

/// A cantilever mode as the appendage reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeInfo {
    /// Bending plane: 0 along e_u, 1 along e_w.
    pub plane: usize,
    /// ω, rad/s.
    pub omega_rad_s: f64,
    /// Modal mass for a unit tip deflection, kg.
    pub modal_mass_kg: f64,
    /// Effective mass in translation along the bending direction, kg ((φᵀM1)²/φᵀMφ).
    pub effective_mass_kg: f64,
}

/// A beam appendage, built: coordinates, mass points, stiffness and damping.
#[derive(Debug, Clone, PartialEq)]
pub struct Appendage {
    /// The data it was built from.
    pub spec: BeamSpec,
    /// Index of its first coordinate in q.
    pub offset: usize,
    /// Its coordinate names.
    pub coordinates: Vec<String>,
    /// Which of its coordinates are angles (the slopes of a consistent nodal model, rad);
    /// the others are lengths (deflections, m).
    pub angles: Vec<bool>,
    /// Its mass points: (mass kg, geometry). The first is the fixed root share, if any.
    pub points: Vec<(f64, PolynomialGeometry)>,
    /// K over its coordinates (N/m or N m/rad …).
    pub stiffness: DMatrix<f64>,
    /// C over its coordinates: D = −C q̇.
    pub damping: DMatrix<f64>,
    /// Cantilever modes of the whole beam (both planes), ascending.
    pub cantilever_modes: Vec<ModeInfo>,
    /// How many of them are kept (modal), or `None` (nodal).
    pub kept: Option<usize>,
    /// Total mass, kg.
    pub mass_kg: f64,
}

/// Tip-normalized shapes (unit tip deflection) with modal masses.
fn tip_normalized(modes: &Modes, plane: &PlaneModel) -> (DMatrix<f64>, Vec<f64>) {
    let mut shapes = modes.shapes.clone();
    let mut masses = Vec::with_capacity(shapes.ncols());
    for k in 0..shapes.ncols() {
        let tip = shapes[(plane.tip_index, k)];
        // Unit modal mass φᵀMφ = 1: scaled to tip 1 m, the modal mass is 1/tip².
        let scale = if tip.abs() > 1e-300 { 1.0 / tip } else { 1.0 };
        for i in 0..shapes.nrows() {
            shapes[(i, k)] *= scale;
        }
        masses.push(scale * scale);
    }
    (shapes, masses)
}

impl Appendage {
    /// Builds the appendage; its coordinates start at `offset` in q. Errors are reasons
    /// (the caller names the file and field).
    pub fn build(spec: &BeamSpec, offset: usize) -> Result<Appendage, String> {
        let mesh = BeamMesh {
            length_m: spec.length_m,
            elements: spec.elements,
        };
        let plane = PlaneModel::new(
            &mesh,
            spec.mass_model,
            spec.mass_per_length_kg_m,
            spec.tip_mass_kg,
        )
        .ok_or("the finite-element mesh is degenerate")?;
        let dim = plane.dim();
        let modes: Vec<Modes> = spec
            .ei_nm2
            .iter()
            .map(|&ei| {
                plane
                    .modes(ei)
                    .ok_or("the beam's mass matrix is not positive definite")
            })
            .collect::<Result<_, _>>()?;
        let mut info = Vec::with_capacity(2 * dim);
        let mut shapes = Vec::with_capacity(2);
        for (p, m) in modes.iter().enumerate() {
            let (s, masses) = tip_normalized(m, &plane);
            for k in 0..dim {
                let phi = s.column(k);
                let l = phi.dot(&(&plane.mass_kg * &plane.translation));
                info.push((
                    k,
                    ModeInfo {
                        plane: p,
                        omega_rad_s: m.omega_rad_s[k],
                        modal_mass_kg: masses[k],
                        effective_mass_kg: l * l / masses[k],
                    },
                ));
            }
            shapes.push(s);
        }
        // Ascending frequency; e_u before e_w on ties.
        info.sort_by(|a, b| {
            a.1.omega_rad_s
                .total_cmp(&b.1.omega_rad_s)
                .then(a.1.plane.cmp(&b.1.plane))
        });
        // Each coordinate c: its plane and its vector Φ_c in that plane's x.
        let mut coords: Vec<(usize, DVector<f64>)> = Vec::new();
        let mut names = Vec::new();
        let mut angles = Vec::new();
        match spec.modes {
            Some(k) => {
                if k == 0 || k > 2 * dim {
                    return Err(format!(
                        "must be between 1 and {} (the model's degrees of freedom), found {k}",
                        2 * dim
                    ));
                }
                for (j, (col, mi)) in info.iter().take(k).enumerate() {
                    coords.push((mi.plane, shapes[mi.plane].column(*col).into_owned()));
                    names.push(format!("{}_m{}", spec.name, j + 1));
                    angles.push(false);
                }
            }
            None => {
                let per_node = if spec.mass_model == MassModel::Lumped {
                    1
                } else {
                    2
                };
                for node in 0..spec.elements {
                    for (kind, stride) in [("", 0), ("d", 1)].iter().take(per_node) {
                        for (p, axis) in ["u", "w"].iter().enumerate() {
                            let mut e = DVector::zeros(dim);
                            e[per_node * node + stride] = 1.0;
                            coords.push((p, e));
                            names.push(format!("{}_{kind}{axis}{}", spec.name, node + 1));
                            angles.push(*stride == 1);
                        }
                    }
                }
            }
        }
        let nc = coords.len();
        // Per plane: its coordinates and Φ_p (dim × n_p), so that every projection is one
        // product Φ_pᵀ A Φ_p, or none when Φ_p is the identity (nodal coordinates).
        let planes: [Vec<usize>; 2] =
            [0, 1].map(|p| (0..nc).filter(|&c| coords[c].0 == p).collect());
        let phi: Vec<Option<DMatrix<f64>>> = planes
            .iter()
            .map(|idx| {
                let m = DMatrix::from_fn(dim, idx.len(), |i, j| coords[idx[j]].1[i]);
                let identity = idx.len() == dim && m == DMatrix::identity(dim, dim);
                (!identity).then_some(m)
            })
            .collect();
        let project = |a: &DMatrix<f64>, p: usize| match &phi[p] {
            Some(f) => f.transpose() * a * f,
            None => a.clone(),
        };
        let place = |blocks: [DMatrix<f64>; 2]| {
            let mut out = DMatrix::zeros(nc, nc);
            for (p, block) in blocks.iter().enumerate() {
                for (i, &ci) in planes[p].iter().enumerate() {
                    for (j, &cj) in planes[p].iter().enumerate() {
                        out[(ci, cj)] = block[(i, j)];
                    }
                }
            }
            out
        };
        let stiffness = place([0, 1].map(|p| project(&plane.stiffness_per_ei, p) * spec.ei_nm2[p]));
        let mass = place([0, 1].map(|p| project(&plane.mass_kg, p)));
        let damping = match spec.damping {
            Damping::None => DMatrix::zeros(nc, nc),
            Damping::Rayleigh(a, b) => a * &mass + b * &stiffness,
            Damping::Ratio(zeta) => {
                // Per plane: C_x = M Φ diag(2ζω) Φᵀ M (mass-normalized Φ), then projected.
                let c_x: Vec<DMatrix<f64>> = modes
                    .iter()
                    .map(|m| {
                        let d = DMatrix::from_diagonal(&DVector::from_iterator(
                            dim,
                            m.omega_rad_s.iter().map(|w| 2.0 * zeta * w),
                        ));
                        let mphi = &plane.mass_kg * &m.shapes;
                        &mphi * d * mphi.transpose()
                    })
                    .collect();
                place([0, 1].map(|p| project(&c_x[p], p)))
            }
        };
        let d = spec.direction;
        let mut points = Vec::with_capacity(plane.points.len() + 1);
        if plane.root_mass_kg > 0.0 {
            points.push((
                plane.root_mass_kg,
                PolynomialGeometry {
                    deps: Vec::new(),
                    g0: spec.root_m,
                    linear: Vec::new(),
                    quadratic: DMatrix::zeros(0, 0),
                    quadratic_direction: -d,
                },
            ));
        }
        for pt in &plane.points {
            // Linear part ψ·Φ_c along the plane's direction; quadratic Φ_cᵀ F Φ_c'.
            let lin_p = [0, 1].map(|p| match &phi[p] {
                Some(f) => f.transpose() * &pt.shape,
                None => pt.shape.clone(),
            });
            let q_p = [0, 1].map(|p| project(&pt.foreshortening, p));
            let mut lin = vec![0.0; nc];
            let mut local = vec![(0, 0); nc];
            let mut used = vec![false; nc];
            for p in 0..2 {
                for (i, &c) in planes[p].iter().enumerate() {
                    lin[c] = lin_p[p][i];
                    local[c] = (p, i);
                    used[c] = lin[c] != 0.0 || q_p[p].row(i).iter().any(|x| *x != 0.0);
                }
            }
            let deps_local: Vec<usize> = (0..nc).filter(|&c| used[c]).collect();
            let k = deps_local.len();
            let quadratic = DMatrix::from_fn(k, k, |a, b| {
                let ((pa, ia), (pb, ib)) = (local[deps_local[a]], local[deps_local[b]]);
                if pa == pb {
                    q_p[pa][(ia, ib)]
                } else {
                    0.0
                }
            });
            points.push((
                pt.mass_kg,
                PolynomialGeometry {
                    deps: deps_local.iter().map(|c| offset + c).collect(),
                    g0: spec.root_m + d * pt.s_m,
                    linear: deps_local
                        .iter()
                        .map(|&c| spec.bending[coords[c].0] * lin[c])
                        .collect(),
                    quadratic,
                    quadratic_direction: -d,
                },
            ));
        }
        Ok(Appendage {
            spec: spec.clone(),
            offset,
            coordinates: names,
            angles,
            points,
            stiffness,
            damping,
            cantilever_modes: info.into_iter().map(|x| x.1).collect(),
            kept: spec.modes,
            mass_kg: spec.mass_per_length_kg_m * spec.length_m + spec.tip_mass_kg,
        })
    }

    /// Its potential ½ qᵀ K q and dissipation D = −C q̇, for [`crate::forces`].
    pub fn quadratic_forces(&self) -> Quadratic {
        Quadratic {
            offset: self.offset,
            stiffness: self.stiffness.clone(),
            damping: self.damping.clone(),
        }
    }
}

/// The bending directions derived from d: e_u is the b-axis after the one d is most
/// aligned with (cyclically: d ≈ b1 gives e_u ≈ b2, b2 gives b3, b3 gives b1), made
/// orthogonal to d; e_w = d × e_u, so (d, e_u, e_w) is right-handed.
pub fn derived_bending(d: &Vec3) -> [Vec3; 2] {
    let k = (0..3)
        .max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
        .unwrap_or(0);
    let mut e = Vec3::zeros();
    e[(k + 1) % 3] = 1.0;
    let eu = (e - d * d.dot(&e)).normalize();
    [eu, d.cross(&eu)]
}
