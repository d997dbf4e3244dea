//! The checked model of a system S: what the physics code works on.
//!
//! [`System::from_file`] reads a TOML file ([`crate::input`]), checks every field once, and
//! returns a [`System`] that is known to be usable: names resolve, dimensions fit, masses
//! are positive, β̃ is orthonormal, ω̃ agrees with β̃, D_r(q, 0) = 0, b_1, b_2, b_3 are
//! principal axes of S for S* at q = 0 (or B was rotated onto them on request), Ĩ and U
//! (the paper's (49)) are positive definite. Like SAM, sam stops with a message naming the
//! file, the field and the problem before integrating anything.

use crate::error::{Result, SamError};
use crate::expr::{Expr, Scope};
use crate::forces::{ForceTildes, Forces};
use crate::input::{Form, RawBody, RawExpr, RawSystem};
use crate::jet::{BodyJet, FunctionGeometry, Mat3, Orientation, Vec3};
use crate::mass::{MassProperties, Needs};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

/// Default relative tolerance of the integrator.
pub const DEFAULT_RTOL: f64 = 1e-10;
/// Default absolute tolerance of the integrator.
pub const DEFAULT_ATOL: f64 = 1e-12;

/// How a body's geometry is known.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// As functions of q (exact at any q).
    Functions(FunctionGeometry),
    /// As tilde values and derivatives at q = 0 only (Table 1).
    Constants(BodyJet),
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

/// End time, output interval and tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integration {
    /// t_end, s.
    pub t_end_s: f64,
    /// Output interval, s.
    pub dt_s: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

/// Derived quantities at q = 0, computed once at load.
#[derive(Debug, Clone)]
pub struct Tilde {
    /// Mass properties of S at q = 0, with I_{,rs}.
    pub mass: MassProperties,
    /// Ṽ and D̃ derivatives.
    pub forces: ForceTildes,
    /// U = M̃ − h̃_u·Ĩ⁻¹h̃_r, (49).
    pub u: DMatrix<f64>,
}

/// A checked system, ready for the engines.
#[derive(Debug, Clone)]
pub struct System {
    /// The file it came from (for messages).
    pub source: String,
    /// Title.
    pub title: String,
    /// Date, free text.
    pub date: Option<String>,
    /// Names of q_1..q_n.
    pub coordinates: Vec<String>,
    /// Bodies R = 1..γ.
    pub bodies: Vec<Body>,
    /// V and D.
    pub forces: Forces,
    /// q(0).
    pub q0: Vec<f64>,
    /// q̇(0).
    pub q0_dot: Vec<f64>,
    /// ω(0) in b-components, rad/s (in the rotated B if `b_rotation` is set).
    pub omega0_rad_s: Vec3,
    /// Integration settings.
    pub integration: Integration,
    /// If sam rotated B onto the principal axes: the new axes (columns) in the file's B.
    pub b_rotation: Option<Mat3>,
    /// Quantities at q = 0.
    pub tilde: Tilde,
}

struct Ctx<'a> {
    file: &'a str,
    params: HashMap<String, f64>,
}

impl Ctx<'_> {
    fn err(&self, field: impl Into<String>, reason: impl Into<String>) -> SamError {
        SamError::Input {
            file: self.file.to_string(),
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// A number from a number or a parameter expression (no coordinates allowed).
    fn number(&self, raw: &RawExpr, field: &str) -> Result<f64> {
        let v = match raw {
            RawExpr::Number(x) => *x,
            RawExpr::Text(t) => {
                let scope = Scope {
                    params: &self.params,
                    vars: &[],
                };
                let e =
                    Expr::parse(t, &scope).map_err(|e| self.err(field, format!("`{t}`: {e}")))?;
                e.as_constant()
                    .ok_or_else(|| self.err(field, "must not depend on the coordinates"))?
            }
        };
        if !v.is_finite() {
            return Err(self.err(field, format!("value {v} is not finite")));
        }
        Ok(v)
    }

    fn expr(&self, raw: &RawExpr, vars: &[String], field: &str) -> Result<Expr> {
        match raw {
            RawExpr::Number(x) => Ok(Expr::constant(*x)),
            RawExpr::Text(t) => {
                let scope = Scope {
                    params: &self.params,
                    vars,
                };
                Expr::parse(t, &scope).map_err(|e| self.err(field, format!("`{t}`: {e}")))
            }
        }
    }

    fn vec3(&self, raw: &[RawExpr], field: &str) -> Result<Vec3> {
        if raw.len() != 3 {
            return Err(self.err(field, format!("needs 3 components, found {}", raw.len())));
        }
        let mut v = Vec3::zeros();
        for i in 0..3 {
            v[i] = self.number(&raw[i], &format!("{field}[{i}]"))?;
        }
        Ok(v)
    }

    fn mat3(&self, raw: &[Vec<RawExpr>], field: &str) -> Result<Mat3> {
        if raw.len() != 3 {
            return Err(self.err(
                field,
                format!("needs 3 rows of 3, found {} rows", raw.len()),
            ));
        }
        let mut m = Mat3::zeros();
        for i in 0..3 {
            let row = self.vec3(&raw[i], &format!("{field}[{i}]"))?;
            for j in 0..3 {
                m[(i, j)] = row[j];
            }
        }
        Ok(m)
    }

    fn rows<T>(&self, raw: &[T], n: usize, field: &str, what: &str) -> Result<()> {
        if raw.len() != n {
            return Err(self.err(
                field,
                format!(
                    "needs one {what} per internal coordinate ({n}), found {}",
                    raw.len()
                ),
            ));
        }
        Ok(())
    }
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

const RESERVED: &[&str] = &[
    "pi", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "sqrt",
    "exp", "ln", "log10", "abs",
];

/// Resolves parameters that may refer to each other, in any order.
fn resolve_parameters(raw: &RawSystem, file: &str) -> Result<HashMap<String, f64>> {
    let mut ctx = Ctx {
        file,
        params: HashMap::new(),
    };
    for name in raw.parameters.keys() {
        if !is_identifier(name) || RESERVED.contains(&name.as_str()) {
            return Err(ctx.err(
                format!("parameters.{name}"),
                "is not a usable name (letters, digits and _; not a function name or pi)",
            ));
        }
    }
    let mut pending: Vec<(&String, &RawExpr)> = raw.parameters.iter().collect();
    while !pending.is_empty() {
        let mut progress = false;
        let mut last_error = None;
        let mut still = Vec::new();
        for (name, value) in pending {
            match ctx.number(value, &format!("parameters.{name}")) {
                Ok(v) => {
                    ctx.params.insert(name.clone(), v);
                    progress = true;
                }
                Err(e) => {
                    last_error = Some(e);
                    still.push((name, value));
                }
            }
        }
        if !progress {
            if let Some(e) = last_error {
                return Err(e);
            }
        }
        pending = still;
    }
    Ok(ctx.params)
}

impl System {
    /// Reads and checks a system file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<System> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|io| SamError::Read {
            file: file.clone(),
            io,
        })?;
        System::from_toml_str(&text, &file)
    }

    /// Checks a system given as TOML text; `file` names it in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<System> {
        let raw: RawSystem = toml::from_str(text).map_err(|e| SamError::Syntax {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        System::from_raw(&raw, file)
    }

    /// Checks raw input.
    pub fn from_raw(raw: &RawSystem, file: &str) -> Result<System> {
        let params = resolve_parameters(raw, file)?;
        let ctx = Ctx { file, params };
        let n = raw.coordinates.len();

        // Coordinates: names, then initial values.
        let mut names: Vec<String> = Vec::with_capacity(n);
        for (r, c) in raw.coordinates.iter().enumerate() {
            let field = format!("coordinates[{r}].name");
            if !is_identifier(&c.name) || RESERVED.contains(&c.name.as_str()) {
                return Err(ctx.err(field, format!("`{}` is not a usable name", c.name)));
            }
            if names.contains(&c.name) || names.iter().any(|x| format!("{x}_dot") == c.name) {
                return Err(ctx.err(field, format!("`{}` is used twice", c.name)));
            }
            if ctx.params.contains_key(&c.name)
                || ctx.params.contains_key(&format!("{}_dot", c.name))
            {
                return Err(ctx.err(field, format!("`{}` is also a parameter", c.name)));
            }
            names.push(c.name.clone());
        }
        let mut q0 = vec![0.0; n];
        let mut q0_dot = vec![0.0; n];
        for (r, c) in raw.coordinates.iter().enumerate() {
            if let Some(v) = &c.initial {
                q0[r] = ctx.number(v, &format!("coordinates[{r}].initial"))?;
            }
            if let Some(v) = &c.initial_rate {
                q0_dot[r] = ctx.number(v, &format!("coordinates[{r}].initial_rate"))?;
            }
        }
        let mut rate_vars = names.clone();
        rate_vars.extend(names.iter().map(|x| format!("{x}_dot")));

        if raw.bodies.is_empty() {
            return Err(ctx.err("bodies", "the system needs at least one body"));
        }
        let mut bodies = Vec::with_capacity(raw.bodies.len());
        for (k, b) in raw.bodies.iter().enumerate() {
            bodies.push(check_body(&ctx, raw.form, b, k, &names)?);
        }

        let forces = check_forces(&ctx, raw, &names, &rate_vars)?;

        let omega0 = ctx.vec3(&raw.initial.omega, "initial.omega")?;
        let it = &raw.integration;
        let integration = Integration {
            t_end_s: it.t_end,
            dt_s: it.dt,
            rtol: it.rtol.unwrap_or(DEFAULT_RTOL),
            atol: it.atol.unwrap_or(DEFAULT_ATOL),
        };
        check_integration(&ctx, &integration)?;

        let (b_rotation, tilde) = derive(&ctx, n, &bodies, &forces, raw.align_b_to_principal_axes)?;
        // ω(0) was given in the file's axes.
        let omega0_rad_s = b_rotation.map_or(omega0, |r| r.transpose() * omega0);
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
        })
    }

    /// Number n of internal coordinates.
    pub fn n(&self) -> usize {
        self.coordinates.len()
    }

    /// Whether the geometry is known at any q (functions form), as the exact model needs.
    pub fn has_functions(&self) -> bool {
        self.bodies
            .iter()
            .all(|b| matches!(b.geometry, Geometry::Functions(_)))
            && matches!(self.forces, Forces::Functions { .. })
    }

    /// Each body's mass, inertia and jet at configuration `q`, in the (possibly rotated) B.
    ///
    /// Constants-form bodies are known at q = 0 only; their jet is returned whatever `q`
    /// is, which is what the linear model needs. Use [`System::has_functions`] first.
    pub fn jets(&self, q: &[f64]) -> Vec<(f64, Mat3, BodyJet)> {
        body_jets(&self.bodies, self.b_rotation.as_ref(), q)
    }

    /// Mass properties of S at configuration `q`.
    pub fn mass_properties(&self, q: &[f64], needs: Needs) -> MassProperties {
        MassProperties::from_jets(self.n(), &self.jets(q), needs)
    }

    /// The same system with every internal coordinate locked at q = 0: a rigid body
    /// (n = 0) with the same inertia and initial ω. Fig. 2's "rigid body motion".
    pub fn locked(&self) -> System {
        let zero = vec![0.0; self.n()];
        let bodies: Vec<Body> = self
            .jets(&zero)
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
        let tilde = tilde_of(0, &bodies, None, &forces);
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
        }
    }
}

/// Each body's mass, inertia and jet at `q`, in B rotated by `rotation` if given.
fn body_jets(bodies: &[Body], rotation: Option<&Mat3>, q: &[f64]) -> Vec<(f64, Mat3, BodyJet)> {
    bodies
        .iter()
        .map(|b| {
            let jet = match &b.geometry {
                Geometry::Functions(f) => f.jet(q),
                Geometry::Constants(j) => j.clone(),
            };
            let jet = match rotation {
                Some(r) => jet.rotated(r),
                None => jet,
            };
            (b.mass_kg, b.inertia_kgm2, jet)
        })
        .collect()
}

/// The quantities at q = 0, unchecked.
fn tilde_of(n: usize, bodies: &[Body], rotation: Option<&Mat3>, forces: &Forces) -> Tilde {
    let needs = Needs {
        inertia_rs: true,
        m_s: false,
    };
    let mass = MassProperties::from_jets(n, &body_jets(bodies, rotation, &vec![0.0; n]), needs);
    let u = u_matrix(&mass);
    Tilde {
        mass,
        forces: forces.tildes(n),
        u,
    }
}

/// Computes the tilde quantities and runs the checks that need them; returns the rotation
/// of B onto the principal axes, if `align` asked for one and it was needed.
fn derive(
    ctx: &Ctx<'_>,
    n: usize,
    bodies: &[Body],
    forces: &Forces,
    align: bool,
) -> Result<(Option<Mat3>, Tilde)> {
    let mut rotation = None;
    let mut tilde = tilde_of(n, bodies, None, forces);
    {
        let i = tilde.mass.inertia;
        let scale = i.diagonal().abs().max().max(f64::MIN_POSITIVE);
        let off = [(0, 1), (0, 2), (1, 2)];
        let nonzero: Vec<String> = off
            .iter()
            .filter(|&&(a, b)| i[(a, b)].abs() > 1e-9 * scale)
            .map(|&(a, b)| format!("I{}{} = {:.6e} kg m²", a + 1, b + 1, i[(a, b)]))
            .collect();
        if !nonzero.is_empty() {
            let r = principal_axes(&i);
            if !align {
                let axes: Vec<String> = (0..3)
                    .map(|k| {
                        format!(
                            "b{}' = [{:.6}, {:.6}, {:.6}] (moment {:.6e} kg m²)",
                            k + 1,
                            r[(0, k)],
                            r[(1, k)],
                            r[(2, k)],
                            (r.transpose() * i * r)[(k, k)]
                        )
                    })
                    .collect();
                return Err(ctx.err(
                    "bodies",
                    format!(
                        "b1, b2, b3 are not principal axes of inertia of S for S* at q = 0: \
                         the products of inertia {} are nonzero. The principal axes, in b-components, \
                         are {}. Describe the bodies in those axes, or set \
                         `align_b_to_principal_axes = true` to let sam rotate B onto them",
                        nonzero.join(", "),
                        axes.join("; ")
                    ),
                ));
            }
            rotation = Some(r);
            tilde = tilde_of(n, bodies, rotation.as_ref(), forces);
        }
        let d = tilde.mass.inertia.diagonal();
        if d.iter().any(|&x| x <= 1e-12 * scale) {
            return Err(ctx.err(
                "bodies",
                format!(
                    "the central principal moments of inertia of S at q = 0 ({:.6e}, {:.6e}, {:.6e} kg m²) \
                     must all be positive",
                    d[0], d[1], d[2]
                ),
            ));
        }
        if !is_symmetric(&tilde.forces.v_rs) {
            return Err(ctx.err("forces.v_rs", "Ṽ_{,rs} must be symmetric (it is a Hessian)"));
        }
        if n > 0 && tilde.u.clone().cholesky().is_none() {
            let eig = SymmetricEigen::new(tilde.u.clone()).eigenvalues;
            let list: Vec<String> = eig.iter().map(|x| format!("{x:.6e}")).collect();
            return Err(ctx.err(
                "coordinates",
                format!(
                    "U = M̃ − h̃·Ĩ⁻¹h̃ (the paper's (49)) is not positive definite (eigenvalues {}): \
                     some coordinate moves no mass, or the coordinates are not independent",
                    list.join(", ")
                ),
            ));
        }
    }
    Ok((rotation, tilde))
}

/// U_ur = M̃_ur − h̃_u · Ĩ⁻¹ h̃_r, (49). Ĩ is diagonal here.
pub fn u_matrix(mass: &MassProperties) -> DMatrix<f64> {
    let n = mass.n;
    let inv = mass.inertia.diagonal().map(|x| 1.0 / x);
    DMatrix::from_fn(n, n, |u, r| {
        mass.m[(u, r)] - mass.h[u].component_mul(&inv).dot(&mass.h[r])
    })
}

fn is_symmetric(m: &DMatrix<f64>) -> bool {
    let scale = m.amax().max(f64::MIN_POSITIVE);
    (m - m.transpose()).amax() <= 1e-9 * scale
}

/// Principal axes of a symmetric matrix as the columns of a rotation, ordered and signed to
/// stay as close as possible to b1, b2, b3.
fn principal_axes(i: &Mat3) -> Mat3 {
    let eig = SymmetricEigen::new(*i);
    let v = eig.eigenvectors;
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let best = perms
        .iter()
        .max_by(|a, b| {
            let score = |p: &[usize; 3]| (0..3).map(|k| v[(k, p[k])].abs()).sum::<f64>();
            score(a).total_cmp(&score(b))
        })
        .copied()
        .unwrap_or([0, 1, 2]);
    let mut r = Mat3::from_fn(|row, k| v[(row, best[k])]);
    for k in 0..3 {
        if r[(k, k)] < 0.0 {
            for row in 0..3 {
                r[(row, k)] = -r[(row, k)];
            }
        }
    }
    if r.determinant() < 0.0 {
        let k = (0..3)
            .min_by(|&a, &b| r[(a, a)].abs().total_cmp(&r[(b, b)].abs()))
            .unwrap_or(2);
        for row in 0..3 {
            r[(row, k)] = -r[(row, k)];
        }
    }
    r
}

fn check_integration(ctx: &Ctx<'_>, it: &Integration) -> Result<()> {
    it.validate()
        .map_err(|(key, reason)| ctx.err(format!("integration.{key}"), reason))
}

impl Integration {
    /// Checks the settings (also after command-line overrides). On failure: the offending
    /// key (`t_end`, `dt`, `rtol` or `atol`) and a reason that reads after the key's name.
    pub fn validate(&self) -> std::result::Result<(), (&'static str, String)> {
        for (key, v) in [
            ("t_end", self.t_end_s),
            ("dt", self.dt_s),
            ("rtol", self.rtol),
            ("atol", self.atol),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err((key, format!("must be a positive number, found {v}")));
            }
        }
        if self.dt_s > self.t_end_s {
            return Err((
                "dt",
                format!(
                    "is longer than t_end ({} s > {} s)",
                    self.dt_s, self.t_end_s
                ),
            ));
        }
        if self.t_end_s / self.dt_s > 1e8 {
            return Err((
                "dt",
                "gives more than 10⁸ output rows; use a longer interval".to_string(),
            ));
        }
        Ok(())
    }
}

fn inertia_of(ctx: &Ctx<'_>, b: &RawBody, f: &str) -> Result<Mat3> {
    let i = match (&b.inertia, &b.inertia_matrix) {
        (Some(_), Some(_)) => {
            return Err(ctx.err(
                format!("{f}.inertia"),
                "give either `inertia` (principal moments) or `inertia_matrix`, not both",
            ))
        }
        (Some(d), None) => Mat3::from_diagonal(&ctx.vec3(d, &format!("{f}.inertia"))?),
        (None, Some(m)) => {
            let m = ctx.mat3(m, &format!("{f}.inertia_matrix"))?;
            if (m - m.transpose()).amax() > 1e-12 * m.amax() {
                return Err(ctx.err(format!("{f}.inertia_matrix"), "must be symmetric"));
            }
            m
        }
        (None, None) => Mat3::zeros(),
    };
    let eig = SymmetricEigen::new(i).eigenvalues;
    let tol = 1e-12 * i.amax();
    let (a, b2, c) = (eig[0], eig[1], eig[2]);
    if eig.iter().any(|&x| x < -tol) || a + b2 < c - tol || b2 + c < a - tol || a + c < b2 - tol {
        return Err(ctx.err(
            format!("{f}.inertia"),
            format!(
                "principal moments {a:.6e}, {b2:.6e}, {c:.6e} kg m² are not those of a physical body \
                 (each must be ≥ 0 and no larger than the sum of the other two)"
            ),
        ));
    }
    Ok(i)
}

fn check_orthonormal(ctx: &Ctx<'_>, m: &Mat3, field: &str, at: &str) -> Result<()> {
    let dev = (m * m.transpose() - Mat3::identity()).amax();
    if dev > 1e-9 || m.determinant() < 0.0 {
        return Err(ctx.err(
            field,
            format!(
                "β must be a proper rotation (orthonormal, determinant +1){at}; β βᵀ differs from \
                 the identity by {dev:.3e} and det β = {:.6}",
                m.determinant()
            ),
        ));
    }
    Ok(())
}

fn check_body(ctx: &Ctx<'_>, form: Form, b: &RawBody, k: usize, names: &[String]) -> Result<Body> {
    let f = format!("bodies[{k}] ({})", b.name);
    let n = names.len();
    let mass = ctx.number(&b.mass, &format!("{f}.mass"))?;
    if mass <= 0.0 {
        return Err(ctx.err(
            format!("{f}.mass"),
            format!("must be positive, found {mass}"),
        ));
    }
    let inertia = inertia_of(ctx, b, &f)?;
    let constants_fields = [
        ("g", b.g.is_some()),
        ("g_r", b.g_r.is_some()),
        ("g_rs", b.g_rs.is_some()),
        ("beta", b.beta.is_some()),
        ("beta_r", b.beta_r.is_some()),
        ("beta_rs", b.beta_rs.is_some()),
        ("omega_r", b.omega_r.is_some()),
        ("omega_rs", b.omega_rs.is_some()),
    ];
    let function_fields = [
        ("position", b.position.is_some()),
        ("rotations", b.rotations.is_some()),
        ("orientation_matrix", b.orientation_matrix.is_some()),
    ];
    let geometry = match form {
        Form::Functions => {
            if let Some((name, _)) = constants_fields.iter().find(|x| x.1) {
                return Err(ctx.err(
                    format!("{f}.{name}"),
                    "belongs to the constants form; this file says form = \"functions\"",
                ));
            }
            let pos = b.position.as_ref().ok_or_else(|| {
                ctx.err(format!("{f}.position"), "is missing (g^R(q), 3 components)")
            })?;
            if pos.len() != 3 {
                return Err(ctx.err(
                    format!("{f}.position"),
                    format!("needs 3 components, found {}", pos.len()),
                ));
            }
            let mut position = Vec::with_capacity(3);
            for (i, p) in pos.iter().enumerate() {
                position.push(ctx.expr(p, names, &format!("{f}.position[{i}]"))?);
            }
            let orientation = match (&b.rotations, &b.orientation_matrix) {
                (Some(_), Some(_)) => {
                    return Err(ctx.err(
                        format!("{f}.rotations"),
                        "give either `rotations` or `orientation_matrix`, not both",
                    ))
                }
                (Some(seq), None) => {
                    let mut out = Vec::with_capacity(seq.len());
                    for (j, rot) in seq.iter().enumerate() {
                        if !(1..=3).contains(&rot.axis) {
                            return Err(ctx.err(
                                format!("{f}.rotations[{j}].axis"),
                                format!("must be 1, 2 or 3, found {}", rot.axis),
                            ));
                        }
                        let angle =
                            ctx.expr(&rot.angle, names, &format!("{f}.rotations[{j}].angle"))?;
                        out.push((rot.axis as usize - 1, angle));
                    }
                    Orientation::Rotations(out)
                }
                (None, Some(m)) => {
                    if m.len() != 3 || m.iter().any(|row| row.len() != 3) {
                        return Err(ctx.err(format!("{f}.orientation_matrix"), "needs 3 rows of 3"));
                    }
                    let mut rows: Vec<[Expr; 3]> = Vec::with_capacity(3);
                    for (i, row) in m.iter().enumerate() {
                        let e = |j: usize| {
                            ctx.expr(&row[j], names, &format!("{f}.orientation_matrix[{i}][{j}]"))
                        };
                        rows.push([e(0)?, e(1)?, e(2)?]);
                    }
                    let arr: [[Expr; 3]; 3] = [rows[0].clone(), rows[1].clone(), rows[2].clone()];
                    Orientation::Matrix(Box::new(arr))
                }
                (None, None) => Orientation::Fixed,
            };
            let mut deps = BTreeSet::new();
            for e in &position {
                deps.extend(e.vars_used());
            }
            match &orientation {
                Orientation::Fixed => {}
                Orientation::Rotations(seq) => {
                    seq.iter().for_each(|(_, e)| deps.extend(e.vars_used()))
                }
                Orientation::Matrix(m) => {
                    m.iter().flatten().for_each(|e| deps.extend(e.vars_used()))
                }
            }
            let position: [Expr; 3] = [
                position[0].clone(),
                position[1].clone(),
                position[2].clone(),
            ];
            let geom = FunctionGeometry {
                position,
                orientation,
                deps: deps.into_iter().collect(),
            };
            // β must be a rotation wherever it is evaluated: check at q = 0 and nearby.
            if matches!(geom.orientation, Orientation::Matrix(_)) {
                for (label, q) in sample_configurations(n) {
                    let m = geom.orientation.eval(&q);
                    let m = Mat3::from_fn(|i, j| m[i][j]);
                    check_orthonormal(ctx, &m, &format!("{f}.orientation_matrix"), &label)?;
                }
            }
            for (label, q) in sample_configurations(n) {
                let jet = geom.jet(&q);
                let bad = jet.g.iter().chain(jet.beta.iter()).any(|x| !x.is_finite());
                if bad {
                    return Err(ctx.err(format!("{f}.position"), format!("is not finite{label}")));
                }
            }
            Geometry::Functions(geom)
        }
        Form::Constants => {
            if let Some((name, _)) = function_fields.iter().find(|x| x.1) {
                return Err(ctx.err(
                    format!("{f}.{name}"),
                    "belongs to the functions form; this file says form = \"constants\"",
                ));
            }
            let g = ctx.vec3(
                b.g.as_ref()
                    .ok_or_else(|| ctx.err(format!("{f}.g"), "is missing (g̃^R, 3 components)"))?,
                &format!("{f}.g"),
            )?;
            let mut jet = BodyJet::zero((0..n).collect());
            jet.g = g;
            if let Some(rows) = &b.g_r {
                ctx.rows(rows, n, &format!("{f}.g_r"), "row [g1, g2, g3]")?;
                for r in 0..n {
                    jet.g_r[r] = ctx.vec3(&rows[r], &format!("{f}.g_r[{r}]"))?;
                }
            }
            if let Some(t) = &b.g_rs {
                ctx.rows(t, n, &format!("{f}.g_rs"), "n×3 block")?;
                for r in 0..n {
                    ctx.rows(&t[r], n, &format!("{f}.g_rs[{r}]"), "row [g1, g2, g3]")?;
                    for s in 0..n {
                        jet.g_rs[r][s] = ctx.vec3(&t[r][s], &format!("{f}.g_rs[{r}][{s}]"))?;
                    }
                }
            }
            let is_particle = inertia.iter().all(|x| *x == 0.0);
            jet.beta = match &b.beta {
                Some(m) => ctx.mat3(m, &format!("{f}.beta"))?,
                None if is_particle => Mat3::identity(),
                None => {
                    return Err(ctx.err(
                        format!("{f}.beta"),
                        "is missing (β̃, 3×3), needed for a body with inertia",
                    ))
                }
            };
            if is_particle && jet.beta == Mat3::zeros() {
                // Table 1 sets every rotational quantity of a particle to zero.
                jet.beta = Mat3::identity();
            } else {
                check_orthonormal(ctx, &jet.beta, &format!("{f}.beta"), "")?;
            }
            if let Some(t) = &b.beta_r {
                ctx.rows(t, n, &format!("{f}.beta_r"), "3×3 matrix")?;
                for r in 0..n {
                    jet.beta_r[r] = ctx.mat3(&t[r], &format!("{f}.beta_r[{r}]"))?;
                }
            }
            if let Some(t) = &b.beta_rs {
                ctx.rows(t, n, &format!("{f}.beta_rs"), "list of n 3×3 matrices")?;
                for r in 0..n {
                    ctx.rows(&t[r], n, &format!("{f}.beta_rs[{r}]"), "3×3 matrix")?;
                    for s in 0..n {
                        jet.beta_rs[r][s] =
                            ctx.mat3(&t[r][s], &format!("{f}.beta_rs[{r}][{s}]"))?;
                    }
                }
            }
            if let Some(rows) = &b.omega_r {
                ctx.rows(rows, n, &format!("{f}.omega_r"), "row [ω1, ω2, ω3]")?;
                for r in 0..n {
                    jet.omega_r[r] = ctx.vec3(&rows[r], &format!("{f}.omega_r[{r}]"))?;
                }
            }
            if let Some(t) = &b.omega_rs {
                ctx.rows(t, n, &format!("{f}.omega_rs"), "n×3 block")?;
                for r in 0..n {
                    ctx.rows(&t[r], n, &format!("{f}.omega_rs[{r}]"), "row [ω1, ω2, ω3]")?;
                    for s in 0..n {
                        jet.omega_rs[r][s] =
                            ctx.vec3(&t[r][s], &format!("{f}.omega_rs[{r}][{s}]"))?;
                    }
                }
            }
            if !is_particle {
                check_omega_consistency(ctx, &jet, &f)?;
            }
            Geometry::Constants(jet)
        }
    };
    Ok(Body {
        name: b.name.clone(),
        mass_kg: mass,
        inertia_kgm2: inertia,
        geometry,
    })
}

/// ω̃_{,r} and ω̃_{,rs} must follow from β̃: [ω_{,r}]× = β_{,r}βᵀ, [ω_{,rs}]× = β_{,rs}βᵀ + β_{,r}β_{,s}ᵀ.
fn check_omega_consistency(ctx: &Ctx<'_>, jet: &BodyJet, f: &str) -> Result<()> {
    let mut derived = jet.clone();
    derived.derive_omega();
    let n = jet.deps.len();
    let bt = jet.beta.transpose();
    for r in 0..n {
        let s = jet.beta_r[r] * bt;
        if (s + s.transpose()).amax() > 1e-9 {
            return Err(ctx.err(
                format!("{f}.beta_r[{r}]"),
                "β̃_{,r} β̃ᵀ must be skew-symmetric (β stays a rotation as q_r changes)",
            ));
        }
        if (derived.omega_r[r] - jet.omega_r[r]).amax() > 1e-9 {
            let d = derived.omega_r[r];
            return Err(ctx.err(
                format!("{f}.omega_r[{r}]"),
                format!(
                    "ω̃_{{,r}} is inconsistent with β̃ and β̃_{{,r}}: [ω̃_{{,r}}]× = β̃_{{,r}} β̃ᵀ gives [{:.6}, {:.6}, {:.6}]",
                    d[0], d[1], d[2]
                ),
            ));
        }
        for s2 in 0..n {
            if (derived.omega_rs[r][s2] - jet.omega_rs[r][s2]).amax() > 1e-9 {
                let d = derived.omega_rs[r][s2];
                return Err(ctx.err(
                    format!("{f}.omega_rs[{r}][{s2}]"),
                    format!(
                        "ω̃_{{,rs}} is inconsistent with β̃: β̃_{{,rs}} β̃ᵀ + β̃_{{,r}} β̃_{{,s}}ᵀ gives [{:.6}, {:.6}, {:.6}]",
                        d[0], d[1], d[2]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Configurations at which properties that must hold for every q are spot-checked.
fn sample_configurations(n: usize) -> Vec<(String, Vec<f64>)> {
    let a: Vec<f64> = (0..n)
        .map(|r| 0.1 * if r % 2 == 0 { 1.0 } else { -0.7 })
        .collect();
    let b: Vec<f64> = (0..n)
        .map(|r| -0.05 * (1.0 + r as f64 * 0.37).sin())
        .collect();
    let mut out = vec![(String::new(), vec![0.0; n])];
    if n > 0 {
        out.push((format!(" at q = {a:?}"), a));
        out.push((format!(" at q = {b:?}"), b));
    }
    out
}

fn check_forces(
    ctx: &Ctx<'_>,
    raw: &RawSystem,
    names: &[String],
    rate_vars: &[String],
) -> Result<Forces> {
    let n = names.len();
    let fr = &raw.forces;
    match raw.form {
        Form::Functions => {
            for (field, present) in [
                ("v_r", fr.v_r.is_some()),
                ("v_rs", fr.v_rs.is_some()),
                ("d_rs", fr.d_rs.is_some()),
                ("d_rsdot", fr.d_rsdot.is_some()),
            ] {
                if present {
                    return Err(ctx.err(
                        format!("forces.{field}"),
                        "belongs to the constants form; give `potential` and each coordinate's `dissipation`",
                    ));
                }
            }
            let potential = match &fr.potential {
                Some(p) => {
                    let e = ctx.expr(p, rate_vars, "forces.potential")?;
                    if e.vars_used().iter().any(|&i| i >= n) {
                        return Err(ctx.err(
                            "forces.potential",
                            "V must depend on q only, not on the rates",
                        ));
                    }
                    e
                }
                None => Expr::constant(0.0),
            };
            let mut dissipation = Vec::with_capacity(n);
            for (r, c) in raw.coordinates.iter().enumerate() {
                let field = format!("coordinates[{r}].dissipation");
                let e = match &c.dissipation {
                    Some(d) => ctx.expr(d, rate_vars, &field)?,
                    None => Expr::constant(0.0),
                };
                // (3): D_r(q, 0) = 0.
                let scale = crate::forces::gradient(&e, &vec![0.0; 2 * n], n, n)
                    .iter()
                    .fold(1.0_f64, |m, x| m.max(x.abs()));
                for (label, q) in sample_configurations(n) {
                    let mut x = q.clone();
                    x.extend(std::iter::repeat_n(0.0, n));
                    let v: f64 = e.eval(&x);
                    if !v.is_finite() || v.abs() > 1e-12 * scale {
                        let at = if label.is_empty() {
                            " at q = 0".to_string()
                        } else {
                            label
                        };
                        return Err(ctx.err(
                            field,
                            format!(
                                "D_r(q, 0) must vanish (the paper's (3)): with all rates zero it is {v:.6e}{at}"
                            ),
                        ));
                    }
                }
                dissipation.push(e);
            }
            Ok(Forces::Functions {
                potential,
                dissipation,
            })
        }
        Form::Constants => {
            if fr.potential.is_some() {
                return Err(ctx.err(
                    "forces.potential",
                    "belongs to the functions form; give v_r and v_rs",
                ));
            }
            if let Some((r, _)) = raw
                .coordinates
                .iter()
                .enumerate()
                .find(|(_, c)| c.dissipation.is_some())
            {
                return Err(ctx.err(
                    format!("coordinates[{r}].dissipation"),
                    "belongs to the functions form; give forces.d_rs and forces.d_rsdot",
                ));
            }
            let vec = |raw: &Option<Vec<RawExpr>>, field: &str| -> Result<DVector<f64>> {
                let mut v = DVector::zeros(n);
                if let Some(rows) = raw {
                    ctx.rows(rows, n, field, "value")?;
                    for r in 0..n {
                        v[r] = ctx.number(&rows[r], &format!("{field}[{r}]"))?;
                    }
                }
                Ok(v)
            };
            let mat = |raw: &Option<Vec<Vec<RawExpr>>>, field: &str| -> Result<DMatrix<f64>> {
                let mut m = DMatrix::zeros(n, n);
                if let Some(rows) = raw {
                    ctx.rows(rows, n, field, "row")?;
                    for r in 0..n {
                        ctx.rows(&rows[r], n, &format!("{field}[{r}]"), "value")?;
                        for s in 0..n {
                            m[(r, s)] = ctx.number(&rows[r][s], &format!("{field}[{r}][{s}]"))?;
                        }
                    }
                }
                Ok(m)
            };
            Ok(Forces::Constants(ForceTildes {
                v_r: vec(&fr.v_r, "forces.v_r")?,
                v_rs: mat(&fr.v_rs, "forces.v_rs")?,
                d_rs: mat(&fr.d_rs, "forces.d_rs")?,
                d_rsdot: mat(&fr.d_rsdot, "forces.d_rsdot")?,
            }))
        }
    }
}
