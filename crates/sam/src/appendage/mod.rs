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
pub mod forms;
pub mod report;

pub use forms::BeamForms;

use crate::beam::{BeamMesh, MassModel, Modes, PlaneModel};
use crate::forces::Quadratic;
use crate::jet::{BodyJet, Vec3};
use crate::linear::banded::SymBand;
use crate::scalar::Real;
use forms::FormPoint;
use nalgebra::DMatrix;
use std::sync::Arc;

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

impl BeamSpec {
    /// The number of coordinates [`Appendage::build`] makes of this spec, known before it
    /// forms any matrix: the kept modes, or per node two deflections (lumped mass) or two
    /// deflections and two slopes (consistent mass).
    pub fn coordinate_count(&self) -> usize {
        match self.modes {
            Some(k) => k,
            None => {
                let per_node = match self.mass_model {
                    MassModel::Lumped => 2,
                    MassModel::Consistent => 4,
                };
                self.elements.saturating_mul(per_node)
            }
        }
    }
}

/// A mass point whose position is a polynomial of degree two in q, fixed orientation:
/// g(q) = g0 + Σ_r g_r q_r + `quadratic_direction` ½ qᵀ Q q, with Q the point's
/// foreshortening form, kept by its beam ([`BeamForms`]) rather than per point.
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialGeometry {
    /// The linear part: (global index of q_r, ∂g/∂q_r at q = 0), sorted by index, non-zero.
    pub linear: Vec<(usize, Vec3)>,
    /// Position at q = 0, m.
    pub g0: Vec3,
    /// The direction of the quadratic part (−d for foreshortening).
    pub quadratic_direction: Vec3,
    /// The quadratic part: the beam's forms, this point's index among their points, and
    /// the beam's first coordinate in q. None: the point does not move (a root share).
    pub quadratic: Option<(Arc<BeamForms>, usize, usize)>,
}

impl PolynomialGeometry {
    /// The jet at q = 0 with its linear part only (g_{,rs} left out), for the quantities
    /// at rest that need no second derivative in g: deps are the linear part's.
    pub fn jet_at_rest(&self) -> BodyJet {
        let mut jet = BodyJet::zero(self.linear.iter().map(|x| x.0).collect());
        jet.g = self.g0;
        for (a, (_, v)) in self.linear.iter().enumerate() {
            jet.g_r[a] = *v;
        }
        jet
    }

    /// The jet at q (global coordinates), over `f64` or a dual number: exact, since the
    /// position is a quadratic. Its deps are the linear part's and the coordinates its
    /// foreshortening uses (for a lumped beam, all of the beam's: O(n²) per point, which
    /// only the exact model asks for).
    pub fn jet<T: Real>(&self, q: &[T]) -> BodyJet<T> {
        let lift = |v: &Vec3| v.map(T::from);
        let Some((forms, k, offset)) = &self.quadratic else {
            let mut jet = BodyJet::zero(self.linear.iter().map(|x| x.0).collect());
            jet.g = lift(&self.g0);
            for (a, (r, v)) in self.linear.iter().enumerate() {
                jet.g += lift(v) * q[*r];
                jet.g_r[a] = lift(v);
            }
            return jet;
        };
        let form = forms.point_form(*k);
        let nc = form.nrows();
        let mut used = vec![false; nc];
        for (c, u) in used.iter_mut().enumerate() {
            *u = form.row(c).iter().any(|x| *x != 0.0);
        }
        for (r, _) in &self.linear {
            used[r - offset] = true;
        }
        let local: Vec<usize> = (0..nc).filter(|&c| used[c]).collect();
        let mut jet = BodyJet::zero(local.iter().map(|c| c + offset).collect());
        let mut lin = vec![Vec3::zeros(); nc];
        for (r, v) in &self.linear {
            lin[r - offset] = *v;
        }
        let x: Vec<T> = local.iter().map(|&c| q[c + offset]).collect();
        let dir = lift(&self.quadratic_direction);
        let mut quad = T::from(0.0);
        jet.g = lift(&self.g0);
        for (a, &ca) in local.iter().enumerate() {
            let mut qa = T::from(0.0);
            for (b, &cb) in local.iter().enumerate() {
                qa += x[b] * form[(ca, cb)];
            }
            quad += x[a] * qa * 0.5;
            jet.g += lift(&lin[ca]) * x[a];
            jet.g_r[a] = lift(&lin[ca]) + dir * qa;
            for (b, &cb) in local.iter().enumerate() {
                jet.g_rs[a][b] = dir * T::from(form[(ca, cb)]);
            }
        }
        jet.g += dir * quad;
        jet
    }
}

/// One bending plane's coordinates within an appendage and their shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneCoordinates {
    /// Indices (within the appendage's coordinates) of the plane's coordinates, ascending.
    pub coords: Vec<usize>,
    /// Φ: the plane's degrees of freedom x = Φ q_p (modal), or None when x = q_p (nodal).
    pub phi: Option<DMatrix<f64>>,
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
    /// Its quadratic forms kept structured (foreshortening, stiffness, mass), for the
    /// O(n) engine and the points' jets.
    pub forms: Arc<BeamForms>,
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
        // The shapes do not depend on EI; ω scales as √EI (one eigenproblem for both planes).
        let unit = plane
            .modes(1.0)
            .ok_or("the beam's mass matrix is not positive definite")?;
        let modes: Vec<Modes> = spec
            .ei_nm2
            .iter()
            .map(|&ei| Modes {
                omega_rad_s: unit.omega_rad_s.iter().map(|w| w * ei.sqrt()).collect(),
                shapes: unit.shapes.clone(),
            })
            .collect();
        let m_translation = &plane.mass_kg * &plane.translation;
        let mut info = Vec::with_capacity(2 * dim);
        let mut shapes = Vec::with_capacity(2);
        for (p, m) in modes.iter().enumerate() {
            let (s, masses) = tip_normalized(m, &plane);
            for k in 0..dim {
                let l = s.column(k).dot(&m_translation);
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
        // Each coordinate c: its plane and (modal) its column of the plane's shapes.
        let mut coords: Vec<(usize, Option<usize>)> = Vec::new();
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
                    coords.push((mi.plane, Some(*col)));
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
                for _node in 0..spec.elements {
                    for stride in 0..per_node {
                        for p in 0..2 {
                            coords.push((p, None));
                            angles.push(stride == 1);
                        }
                    }
                }
                for node in 0..spec.elements {
                    for kind in ["", "d"].iter().take(per_node) {
                        for axis in ["u", "w"] {
                            names.push(format!("{}_{kind}{axis}{}", spec.name, node + 1));
                        }
                    }
                }
            }
        }
        let nc = coords.len();
        // Per plane: its coordinates and Φ_p (dim × n_p), None when Φ_p is the identity
        // (nodal coordinates: the plane's c-th coordinate is its x_c).
        let planes: [PlaneCoordinates; 2] = [0, 1].map(|p| {
            let idx: Vec<usize> = (0..nc).filter(|&c| coords[c].0 == p).collect();
            let phi = spec.modes.map(|_| {
                DMatrix::from_fn(dim, idx.len(), |i, j| match coords[idx[j]].1 {
                    Some(col) => shapes[p][(i, col)],
                    None => 0.0,
                })
            });
            PlaneCoordinates { coords: idx, phi }
        });
        let project = |a: &DMatrix<f64>, p: usize| match &planes[p].phi {
            Some(f) => f.transpose() * a * f,
            None => a.clone(),
        };
        let place = |blocks: [DMatrix<f64>; 2]| {
            let mut out = DMatrix::zeros(nc, nc);
            for (p, block) in blocks.iter().enumerate() {
                for (i, &ci) in planes[p].coords.iter().enumerate() {
                    for (j, &cj) in planes[p].coords.iter().enumerate() {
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
                // Per plane: C_x = M Φ diag(2ζω) Φᵀ M (mass-normalized Φ), then projected:
                // dense by nature, formed once (O(N³) set-up, O(N²) per product).
                let c_x: Vec<DMatrix<f64>> = modes
                    .iter()
                    .map(|m| {
                        let mut mphi = &plane.mass_kg * &m.shapes;
                        let mphi_t = mphi.transpose();
                        for (k, w) in m.omega_rad_s.iter().enumerate() {
                            mphi.column_mut(k).scale_mut(2.0 * zeta * w);
                        }
                        mphi * mphi_t
                    })
                    .collect();
                place([0, 1].map(|p| project(&c_x[p], p)))
            }
        };
        // x-index of the plane's dofs → index in d (lumped x = v: v_i is d_{2i}).
        let to_d = |i: usize| match plane.mass_model {
            MassModel::Lumped => 2 * i,
            MassModel::Consistent => i,
        };
        let mut mass_band = SymBand::zeros(2 * spec.elements, 3);
        for pt in &plane.points {
            for &(i, a) in &pt.shape {
                for &(j, b) in &pt.shape {
                    mass_band.add(to_d(i), to_d(j), pt.mass_kg * a * b);
                }
            }
        }
        let forms = Arc::new(BeamForms::new(
            spec.elements,
            plane.stiffness_band_per_ei.clone(),
            mass_band,
            plane.slope_factor.clone(),
            plane.element_foreshortening,
            plane
                .points
                .iter()
                .map(|pt| FormPoint {
                    mass_kg: pt.mass_kg,
                    s_m: pt.s_m,
                    element: pt.element,
                    partial: pt.partial,
                })
                .collect(),
            planes.clone(),
        ));
        let d = spec.direction;
        let mut points = Vec::with_capacity(plane.points.len() + 1);
        if plane.root_mass_kg > 0.0 {
            points.push((
                plane.root_mass_kg,
                PolynomialGeometry {
                    linear: Vec::new(),
                    g0: spec.root_m,
                    quadratic_direction: -d,
                    quadratic: None,
                },
            ));
        }
        for (k, pt) in plane.points.iter().enumerate() {
            // Linear part ψ·Φ_c along the plane's bending direction.
            let mut linear = Vec::new();
            for (p, pc) in planes.iter().enumerate() {
                match &pc.phi {
                    None => {
                        for &(i, a) in &pt.shape {
                            if a != 0.0 {
                                linear.push((offset + pc.coords[i], spec.bending[p] * a));
                            }
                        }
                    }
                    Some(f) => {
                        for (j, &c) in pc.coords.iter().enumerate() {
                            let v: f64 = pt.shape.iter().map(|&(i, a)| a * f[(i, j)]).sum();
                            if v != 0.0 {
                                linear.push((offset + c, spec.bending[p] * v));
                            }
                        }
                    }
                }
            }
            linear.sort_by_key(|x| x.0);
            points.push((
                pt.mass_kg,
                PolynomialGeometry {
                    linear,
                    g0: spec.root_m + d * pt.s_m,
                    quadratic_direction: -d,
                    quadratic: Some((forms.clone(), k, offset)),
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
            forms,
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
