//! The checked model of a system S: what the physics code works on.
//!
//! [`System::from_file`] reads a TOML file ([`crate::input`]), checks every field once, and
//! returns a [`System`] that is known to be usable: names resolve, dimensions fit, masses
//! are positive, β̃ is orthonormal, ω̃ agrees with β̃, D_r(q, 0) = 0, b_1, b_2, b_3 are
//! principal axes of S for S* at q = 0 (or B was rotated onto them on request), Ĩ and U
//! (the paper's (49)) are positive definite. Like SAM, sam stops with a message naming the
//! file, the field and the problem before integrating anything. Its fields are private, so
//! a [`System`] stays checked.
//!
//! The checks, in the order [`System::from_raw`] runs them: parameters and coordinates
//! (`parameters`), each body (`bodies`, one file per input form), the forces
//! ([`crate::forces`]), the integration settings ([`crate::integrate::Integration`]), then
//! the quantities at q = 0 ([`tilde`]: finite, principal axes (`axes`), moments positive and
//! not negligible, U positive definite), and last the initial values against the model's
//! reach (`initial`: q(0) within the linear model, ω(0) and q̇(0) without overflow).

mod appendages;
mod axes;
mod bodies;
pub(crate) mod fields;
pub(crate) mod finite;
mod initial;
mod limits;
mod parameters;
pub mod tilde;

pub use limits::MAX_COORDINATES;
pub use tilde::{SimpleSpin, SpinImbalance, Tilde};

use crate::appendage::{Appendage, PolynomialGeometry};
use crate::error::{Reason, Result};
use crate::expr::Expr;
use crate::forces::check::check_forces;
use crate::forces::{ForceTildes, Forces};
use crate::input::RawSystem;
use crate::integrate::{Integration, Method, SettingsError, DEFAULT_ATOL, DEFAULT_RTOL};
use crate::jet::{BodyJet, FunctionGeometry, Mat3, Vec3};
use crate::mass::{MassProperties, Needs};
use fields::Ctx;
use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;
use std::path::Path;

/// How a body's geometry is known.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// As functions of q (exact at any q).
    Functions(FunctionGeometry),
    /// As tilde values and derivatives at q = 0 only (Table 1).
    Constants(BodyJet),
    /// A mass point of an appendage: position polynomial (degree 2) in q, exact at any q.
    Polynomial(PolynomialGeometry),
}

/// One rigid body or particle R.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name from the file.
    pub name: String,
    /// m_R, kg.
    pub mass_kg: f64,
    /// I^{R/R*} in the body axes r_1..r_3, kg m² (zero for a particle).
    pub inertia_kgm2: Mat3,
    /// g^R and β^R.
    pub geometry: Geometry,
}

/// A checked system, ready for the engines.
#[derive(Debug, Clone)]
pub struct System {
    source: String,
    title: String,
    date: Option<String>,
    coordinates: Vec<String>,
    bodies: Vec<Body>,
    forces: Forces,
    q0: Vec<f64>,
    q0_dot: Vec<f64>,
    omega0_rad_s: Vec3,
    integration: Integration,
    b_rotation: Option<Mat3>,
    tilde: Tilde,
    appendages: Vec<Appendage>,
}

/// The models a system is loaded for. Only the linear model has a reach in q(0)
/// (docs/input.md, "Limits"): a system loaded for the exact model alone is not refused for
/// a q(0) beyond it, and its initial values are checked against the exact mass
/// properties at q(0) instead.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Models {
    /// Both models (`sam check`, `compare`, `report`, a linear run, …).
    #[default]
    Both,
    /// The exact model only (`sam run --model exact`).
    ExactOnly,
}

impl System {
    /// Reads and checks a system file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<System> {
        System::from_file_for(path, Models::Both)
    }

    /// Reads and checks a system file for `models`.
    pub fn from_file_for(path: impl AsRef<Path>, models: Models) -> Result<System> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = crate::input::read::read_text(path, &file)?;
        System::from_toml_str_for(&text, &file, models)
    }

    /// Checks a system given as TOML text; `file` names it in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<System> {
        System::from_toml_str_for(text, file, Models::Both)
    }

    /// Checks a system given as TOML text for `models`.
    pub fn from_toml_str_for(text: &str, file: &str, models: Models) -> Result<System> {
        let raw = RawSystem::from_toml(text, file)?;
        System::from_raw_for(&raw, file, models)
    }

    /// Checks raw input.
    pub fn from_raw(raw: &RawSystem, file: &str) -> Result<System> {
        System::from_raw_for(raw, file, Models::Both)
    }

    /// Checks raw input for `models`.
    pub fn from_raw_for(raw: &RawSystem, file: &str, models: Models) -> Result<System> {
        // The size first, by counting (docs/input.md, "Limits").
        limits::check_file_coordinates(raw, file)?;
        let params = parameters::resolve_parameters(raw, file)?;
        let ctx = Ctx { file, params };
        let coords = parameters::check_coordinates(&ctx, raw)?;
        let mut names = coords.names;
        let (mut q0, mut q0_dot) = (coords.q0, coords.q0_dot);
        // Appendages: their coordinates follow the file's, starting at rest.
        let appendages = appendages::check_appendages(&ctx, raw, &names)?;
        for a in &appendages {
            names.extend(a.coordinates.iter().cloned());
        }
        let n = names.len();
        q0.resize(n, 0.0);
        q0_dot.resize(n, 0.0);
        parameters::initial_by_name(&ctx, raw, &names, &mut q0, &mut q0_dot)?;
        let mut rate_vars = names.clone();
        rate_vars.extend(names.iter().map(|x| format!("{x}_dot")));

        let labels = [("title", Some(&raw.title)), ("date", raw.date.as_ref())];
        for (what, text) in labels {
            let Some(text) = text else { continue };
            let chars = text.chars().count();
            let control = text.chars().find(|c| c.is_control());
            if chars > crate::error::MAX_LABEL_CHARS || control.is_some() {
                let reason = Reason::NotOneLine {
                    what,
                    chars,
                    control,
                };
                return Err(ctx.err(what, reason));
            }
        }
        if raw.bodies.is_empty() {
            return Err(ctx.err("bodies", Reason::NoBodies));
        }
        let mut bodies = Vec::with_capacity(raw.bodies.len());
        let mut seen: HashMap<&str, usize> = HashMap::with_capacity(raw.bodies.len());
        for (k, b) in raw.bodies.iter().enumerate() {
            if !crate::error::is_usable_body_name(&b.name) {
                return Err(ctx.err(
                    format!("bodies[{}].name", k + 1),
                    Reason::UnusableBodyName {
                        name: b.name.clone(),
                    },
                ));
            }
            if let Some(first) = seen.insert(b.name.as_str(), k) {
                return Err(ctx.err(
                    format!("{}.name", fields::item("bodies", k, &b.name)),
                    Reason::DuplicateBody {
                        name: b.name.clone(),
                        first: first + 1,
                    },
                ));
            }
            bodies.push(bodies::check_body(&ctx, raw.form, b, k, &names)?);
        }

        for a in &appendages {
            for (p, (m, geom)) in a.points.iter().enumerate() {
                bodies.push(Body {
                    name: format!("{} point {}", a.spec.name, p + 1),
                    mass_kg: *m,
                    inertia_kgm2: Mat3::zeros(),
                    geometry: Geometry::Polynomial(geom.clone()),
                });
            }
        }
        // The bodies checked, a coordinate no geometry mentions is seen by name lookup,
        // before any mass property is formed.
        limits::check_mentioned(&ctx, raw)?;
        let mut forces = check_forces(&ctx, raw, &names, &rate_vars)?;
        if let Forces::Functions {
            dissipation,
            quadratic,
            ..
        } = &mut forces
        {
            dissipation.resize(n, Expr::constant(0.0));
            quadratic.extend(appendages.iter().map(Appendage::quadratic_forces));
        }

        let omega0 = ctx.vec3(&raw.initial.omega, "initial.omega")?;
        let it = &raw.integration;
        let method = match it.method.as_deref() {
            None => Method::Auto,
            Some(name) => Method::from_name(name).ok_or_else(|| {
                ctx.err(
                    "integration.method",
                    Reason::UnknownMethod {
                        found: name.to_string(),
                    },
                )
            })?,
        };
        let integration = Integration {
            t_end_s: it.t_end,
            dt_s: it.dt,
            rtol: it.rtol.unwrap_or(DEFAULT_RTOL),
            atol: it.atol.unwrap_or(DEFAULT_ATOL),
            method,
        };
        integration.validate().map_err(|e| {
            ctx.err(
                format!("integration.{}", e.setting().key()),
                Reason::Settings(e),
            )
        })?;

        let origins = origins(raw, &appendages);
        let (b_rotation, tilde) = tilde::derive(
            &ctx,
            &bodies,
            &forces,
            &appendages,
            &origins,
            raw.align_b_to_principal_axes,
            &names,
        )?;
        // ω(0) was given in the file's axes.
        let omega0_rad_s = b_rotation.map_or(omega0, |r| r.transpose() * omega0);
        // The exact model starts from the mass properties at q(0) itself.
        let at_q0 = (models == Models::ExactOnly).then(|| {
            let needs = Needs {
                inertia_rs: false,
                m_s: false,
            };
            MassProperties::from_jets(n, &body_jets(&bodies, b_rotation.as_ref(), &q0), needs)
        });
        initial::check_initial(
            &ctx,
            &tilde,
            at_q0.as_ref(),
            &initial::Initial {
                names: &names,
                own: raw.coordinates.len(),
                q0: &q0,
                q0_dot: &q0_dot,
                omega_rad_s: omega0_rad_s,
                omega_file_rad_s: omega0,
                inertia_at: &|q: &[f64]| {
                    let needs = Needs {
                        inertia_rs: false,
                        m_s: false,
                    };
                    let jets = body_jets(&bodies, b_rotation.as_ref(), q);
                    MassProperties::from_jets(n, &jets, needs).inertia
                },
            },
        )?;
        Ok(System {
            source: file.to_string(),
            title: raw.title.clone(),
            date: raw.date.clone(),
            coordinates: names,
            bodies,
            forces,
            q0,
            q0_dot,
            omega0_rad_s,
            integration,
            b_rotation,
            tilde,
            appendages,
        })
    }

    /// The file it came from (for messages).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Date, free text.
    pub fn date(&self) -> Option<&str> {
        self.date.as_deref()
    }

    /// Names of q_1..q_n.
    pub fn coordinates(&self) -> &[String] {
        &self.coordinates
    }

    /// Bodies R = 1..γ.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// V and D.
    pub fn forces(&self) -> &Forces {
        &self.forces
    }

    /// q(0).
    pub fn q0(&self) -> &[f64] {
        &self.q0
    }

    /// q̇(0).
    pub fn q0_dot(&self) -> &[f64] {
        &self.q0_dot
    }

    /// ω(0) in b-components, rad/s (in the rotated B if [`System::b_rotation`] is set).
    pub fn omega0_rad_s(&self) -> Vec3 {
        self.omega0_rad_s
    }

    /// Integration settings (checked).
    pub fn integration(&self) -> &Integration {
        &self.integration
    }

    /// The same system with other integration settings, checked.
    pub fn with_integration(
        mut self,
        integration: Integration,
    ) -> std::result::Result<System, SettingsError> {
        integration.validate()?;
        self.integration = integration;
        Ok(self)
    }

    /// If sam rotated B onto the principal axes: the new axes (columns) in the file's B.
    pub fn b_rotation(&self) -> Option<&Mat3> {
        self.b_rotation.as_ref()
    }

    /// The appendages sam built from `[[appendages]]` (their mass points are among
    /// [`System::bodies`]; their coordinates among [`System::coordinates`]).
    pub fn appendages(&self) -> &[Appendage] {
        &self.appendages
    }

    /// Quantities at q = 0.
    pub fn tilde(&self) -> &Tilde {
        &self.tilde
    }

    /// The simple-spin condition (23) about b1.
    pub fn simple_spin(&self) -> SimpleSpin {
        self.tilde.simple_spin()
    }

    /// Number n of internal coordinates.
    pub fn n(&self) -> usize {
        self.coordinates.len()
    }

    /// Whether the geometry is known at any q (functions form), as the exact model needs.
    pub fn has_functions(&self) -> bool {
        self.bodies
            .iter()
            .all(|b| !matches!(b.geometry, Geometry::Constants(_)))
            && matches!(self.forces, Forces::Functions { .. })
    }

    /// Each body's mass, inertia and jet at configuration `q`, in the (possibly rotated) B.
    ///
    /// Constants-form bodies are known at q = 0 only; their jet is returned whatever `q`
    /// is, which is what the linear model needs. Use [`System::has_functions`] first.
    pub fn jets(&self, q: &[f64]) -> Vec<(f64, Mat3, BodyJet)> {
        body_jets(&self.bodies, self.b_rotation.as_ref(), q)
    }

    /// Each body's mass, inertia and jet at q = 0 with the appendages' mass points'
    /// g_{,rs} left out (their foreshortening is dense and kept by their beams,
    /// [`crate::appendage::BeamForms`]): for what needs g, β and first derivatives only.
    pub fn jets_at_rest(&self) -> Vec<(f64, Mat3, BodyJet)> {
        jets_at_rest(&self.bodies, self.b_rotation.as_ref(), self.n())
    }

    /// Mass properties of S at configuration `q`.
    pub fn mass_properties(&self, q: &[f64], needs: Needs) -> MassProperties {
        MassProperties::from_jets(self.n(), &self.jets(q), needs)
    }

    /// The same system with every internal coordinate locked at q = 0: a rigid body
    /// (n = 0) with the same inertia and initial ω. Fig. 2's "rigid body motion".
    pub fn locked(&self) -> System {
        let bodies: Vec<Body> = self
            .jets_at_rest()
            .into_iter()
            .zip(&self.bodies)
            .map(|((m, i, jet), b)| Body {
                name: b.name.clone(),
                mass_kg: m,
                inertia_kgm2: i,
                geometry: Geometry::Constants(BodyJet {
                    deps: Vec::new(),
                    g: jet.g,
                    beta: jet.beta,
                    ..BodyJet::zero(Vec::new())
                }),
            })
            .collect();
        let forces = Forces::Constants(ForceTildes {
            v_r: DVector::zeros(0),
            v_rs: DMatrix::zeros(0, 0),
            d_rs: DMatrix::zeros(0, 0),
            d_rsdot: DMatrix::zeros(0, 0),
        });
        // The locked body has the unlocked system's Ĩ, already principal: no re-check.
        let tilde = Tilde::of(0, &bodies, &[], None, &forces);
        System {
            source: self.source.clone(),
            title: format!("{} (locked: rigid body)", self.title),
            date: self.date.clone(),
            coordinates: Vec::new(),
            bodies,
            forces,
            q0: Vec::new(),
            q0_dot: Vec::new(),
            omega0_rad_s: self.omega0_rad_s,
            integration: self.integration,
            b_rotation: None,
            tilde,
            appendages: Vec::new(),
        }
    }
}

/// Where each body of the checked list was given: the file's bodies, then the appendages'
/// mass points, in the order [`System::from_raw`] pushes them.
fn origins(raw: &RawSystem, appendages: &[Appendage]) -> Vec<tilde::Origin> {
    let position = match raw.form {
        crate::input::Form::Functions => "position",
        crate::input::Form::Constants => "g",
    };
    let own = raw.bodies.iter().enumerate().map(|(k, b)| tilde::Origin {
        item: fields::item("bodies", k, &b.name),
        position,
        mass: "mass",
        appendage: false,
    });
    let points = appendages.iter().enumerate().flat_map(|(k, a)| {
        let item = fields::item("appendages", k, &a.spec.name);
        let spec = &a.spec;
        // What an overflow of a mass point is blamed on: the larger of the root's distance
        // and the length, of the tip mass and the beam's mass (compared in logarithms: the
        // product may itself overflow).
        let position = if spec.root_m.amax() > spec.length_m {
            "root"
        } else {
            "length"
        };
        let mass = if spec.tip_mass_kg > 0.0
            && spec.tip_mass_kg.log10() > spec.mass_per_length_kg_m.log10() + spec.length_m.log10()
        {
            "tip_mass"
        } else {
            "mass_per_length"
        };
        a.points.iter().map(move |_| tilde::Origin {
            item: item.clone(),
            position,
            mass,
            appendage: true,
        })
    });
    own.chain(points).collect()
}

/// Each body's jet at q = 0, appendage points without g_{,rs} ([`System::jets_at_rest`]).
fn jets_at_rest(bodies: &[Body], rotation: Option<&Mat3>, n: usize) -> Vec<(f64, Mat3, BodyJet)> {
    let zero = vec![0.0; n];
    bodies
        .iter()
        .map(|b| {
            let jet = match &b.geometry {
                Geometry::Functions(f) => f.jet(&zero),
                Geometry::Constants(j) => j.clone(),
                Geometry::Polynomial(p) => p.jet_at_rest(),
            };
            let jet = match rotation {
                Some(r) => jet.rotated(r),
                None => jet,
            };
            (b.mass_kg, b.inertia_kgm2, jet)
        })
        .collect()
}

/// Each body's mass, inertia and jet at `q`, in B rotated by `rotation` if given.
fn body_jets(bodies: &[Body], rotation: Option<&Mat3>, q: &[f64]) -> Vec<(f64, Mat3, BodyJet)> {
    bodies
        .iter()
        .map(|b| {
            let jet = match &b.geometry {
                Geometry::Functions(f) => f.jet(q),
                Geometry::Constants(j) => j.clone(),
                Geometry::Polynomial(p) => p.jet(q),
            };
            let jet = match rotation {
                Some(r) => jet.rotated(r),
                None => jet,
            };
            (b.mass_kg, b.inertia_kgm2, jet)
        })
        .collect()
}
