//! The system file as written: raw serde structures, before any check.
//!
//! These types mirror the TOML layout documented in `docs/input.md` field by field. They
//! are deliberately loose (optional fields, numbers or expression strings); turning them
//! into a [`crate::model::System`] is the job of [`crate::model`], which checks everything
//! once, at this boundary. Physics code never sees these types. [`read`] turns a file's
//! text into them, with messages in the file's terms.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;

pub mod read;

/// A number, or a math expression over parameters (and, where allowed, coordinates).
#[derive(Debug, Clone, PartialEq)]
pub enum RawExpr {
    /// A plain number.
    Number(f64),
    /// An expression to parse, e.g. `"m_W*(L2^2 + L3^2)/12"`.
    Text(String),
}

impl<'de> Deserialize<'de> for RawExpr {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = RawExpr;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or an expression in quotes")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawExpr, E> {
                Ok(RawExpr::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawExpr, E> {
                Ok(RawExpr::Number(v as f64))
            }
            // TOML integers beyond 64 bits: numbers like any other (the checks that follow
            // judge their size).
            fn visit_i128<E: de::Error>(self, v: i128) -> Result<RawExpr, E> {
                Ok(RawExpr::Number(v as f64))
            }
            fn visit_u128<E: de::Error>(self, v: u128) -> Result<RawExpr, E> {
                Ok(RawExpr::Number(v as f64))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawExpr, E> {
                Ok(RawExpr::Number(v))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawExpr, E> {
                Ok(RawExpr::Text(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// Which of the two ways of describing the geometry the file uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// Geometry, potential and dissipation as functions of q; sam differentiates.
    Functions,
    /// The tilde values and derivatives of the paper's Table 1, given by the user.
    Constants,
}

impl<'de> Deserialize<'de> for Form {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Form;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("\"functions\" or \"constants\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Form, E> {
                match v {
                    "functions" => Ok(Form::Functions),
                    "constants" => Ok(Form::Constants),
                    other => Err(E::unknown_variant(other, &["functions", "constants"])),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// A plain number: any TOML integer (even beyond 64 bits) or float.
fn number<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    match RawExpr::deserialize(d)? {
        RawExpr::Number(x) => Ok(x),
        RawExpr::Text(t) => Err(de::Error::invalid_type(
            de::Unexpected::Str(&t),
            &"a number",
        )),
    }
}

/// A rotation's axis: any TOML integer; one beyond 64 bits is refused here with the rule
/// (1, 2 or 3) that [`crate::model`] applies to the others.
fn axis<'de, D: Deserializer<'de>>(d: D) -> Result<i64, D::Error> {
    struct V;
    impl Visitor<'_> for V {
        type Value = i64;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("the whole number 1, 2 or 3")
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<i64, E> {
            Ok(v)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<i64, E> {
            i64::try_from(v).map_err(|_| E::custom(format!("must be 1, 2 or 3, found {v}")))
        }
        fn visit_i128<E: de::Error>(self, v: i128) -> Result<i64, E> {
            i64::try_from(v).map_err(|_| E::custom(format!("must be 1, 2 or 3, found {v}")))
        }
        fn visit_u128<E: de::Error>(self, v: u128) -> Result<i64, E> {
            i64::try_from(v).map_err(|_| E::custom(format!("must be 1, 2 or 3, found {v}")))
        }
    }
    d.deserialize_any(V)
}

/// An optional plain number (see [`number`]).
fn some_number<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    number(d).map(Some)
}

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSystem {
    /// Title of the run (printed, and used in plots).
    pub title: String,
    /// Date of the run, free text.
    #[serde(default)]
    pub date: Option<String>,
    /// `"functions"` or `"constants"`.
    pub form: Form,
    /// Let sam rotate B onto the principal axes of S at q = 0 if they differ.
    #[serde(default)]
    pub align_b_to_principal_axes: bool,
    /// Named parameters: numbers or expressions of other parameters.
    #[serde(default)]
    pub parameters: BTreeMap<String, RawExpr>,
    /// The internal coordinates q_1..q_n, in order.
    #[serde(default)]
    pub coordinates: Vec<RawCoordinate>,
    /// The bodies and particles R = 1..γ.
    #[serde(default)]
    pub bodies: Vec<RawBody>,
    /// V and D_r (functions form) or their tilde derivatives (constants form).
    #[serde(default)]
    pub forces: RawForces,
    /// Flexible appendages built by sam (functions form).
    #[serde(default)]
    pub appendages: Vec<RawAppendage>,
    /// Initial angular velocity of B in N.
    pub initial: RawInitial,
    /// End time, output interval, tolerances.
    pub integration: RawIntegration,
}

impl RawSystem {
    /// Reads a system file's text (`file` names it in messages): syntax and layout only;
    /// [`crate::model::System::from_raw`] checks the values.
    pub fn from_toml(text: &str, file: &str) -> Result<RawSystem, crate::SamError> {
        read::parse(text, file)
    }
}

/// One internal coordinate.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCoordinate {
    /// Name used in expressions and as the output column.
    pub name: String,
    /// q_r(0).
    #[serde(default)]
    pub initial: Option<RawExpr>,
    /// q̇_r(0).
    #[serde(default)]
    pub initial_rate: Option<RawExpr>,
    /// D_r(q, q̇), functions form.
    #[serde(default)]
    pub dissipation: Option<RawExpr>,
}

/// One elementary rotation of a body relative to B.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRotation {
    /// Axis 1, 2 or 3 of the frame reached so far (body-fixed, successive rotations).
    #[serde(deserialize_with = "axis")]
    pub axis: i64,
    /// Angle in radians, an expression over parameters and coordinates.
    pub angle: RawExpr,
}

/// One body or particle.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    /// Name, for messages.
    pub name: String,
    /// m_R in kg.
    pub mass: RawExpr,
    /// Principal central moments of inertia in the body axes r_1..r_3 (kg m²).
    #[serde(default)]
    pub inertia: Option<Vec<RawExpr>>,
    /// Full central inertia matrix in the body axes, I_jk^{R/R*} (kg m²).
    #[serde(default)]
    pub inertia_matrix: Option<Vec<Vec<RawExpr>>>,
    /// Functions form: g^R(q), b-components of the mass centre from O (m).
    #[serde(default)]
    pub position: Option<Vec<RawExpr>>,
    /// Functions form: β^R(q) as successive rotations from B to the body axes.
    #[serde(default)]
    pub rotations: Option<Vec<RawRotation>>,
    /// Functions form: β^R(q) as a matrix of expressions, β_ij = b_i·r_j.
    #[serde(default)]
    pub orientation_matrix: Option<Vec<Vec<RawExpr>>>,
    /// Constants form: g̃_i.
    #[serde(default)]
    pub g: Option<Vec<RawExpr>>,
    /// Constants form: g̃_{i,r}, one row `[g1, g2, g3]` per r.
    #[serde(default)]
    pub g_r: Option<Vec<Vec<RawExpr>>>,
    /// Constants form: g̃_{i,rs}, `[r][s][i]`.
    #[serde(default)]
    pub g_rs: Option<Vec<Vec<Vec<RawExpr>>>>,
    /// Constants form: β̃_ij.
    #[serde(default)]
    pub beta: Option<Vec<Vec<RawExpr>>>,
    /// Constants form: β̃_{ij,r}, `[r][i][j]`.
    #[serde(default)]
    pub beta_r: Option<Vec<Vec<Vec<RawExpr>>>>,
    /// Constants form: β̃_{ij,rs}, `[r][s][i][j]`.
    #[serde(default)]
    pub beta_rs: Option<Vec<Vec<Vec<Vec<RawExpr>>>>>,
    /// Constants form: ω̃_{i,r}, one row per r.
    #[serde(default)]
    pub omega_r: Option<Vec<Vec<RawExpr>>>,
    /// Constants form: ω̃_{i,rs} = ∂(ω_{i,r})/∂q_s, `[r][s][i]`.
    #[serde(default)]
    pub omega_rs: Option<Vec<Vec<Vec<RawExpr>>>>,
}

/// One flexible appendage, from its engineering data (documented in `docs/input.md`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAppendage {
    /// Name: prefix of its coordinates.
    pub name: String,
    /// `"beam"`.
    pub kind: String,
    /// The body it is clamped to (default: the first body).
    #[serde(default)]
    pub body: Option<String>,
    /// Root position in b-components, m.
    pub root: Vec<RawExpr>,
    /// Direction of the undeformed beam, b-components.
    pub direction: Vec<RawExpr>,
    /// The two bending directions, b-components (default: derived from `direction`).
    #[serde(default)]
    pub bending: Option<Vec<Vec<RawExpr>>>,
    /// Length, m.
    pub length: RawExpr,
    /// Mass per unit length, kg/m.
    pub mass_per_length: RawExpr,
    /// Bending stiffnesses [EI1, EI2], N m².
    #[serde(rename = "EI")]
    pub ei: Vec<RawExpr>,
    /// Number of finite elements (default 20).
    #[serde(default)]
    pub elements: Option<RawExpr>,
    /// Tip mass, kg (default 0).
    #[serde(default)]
    pub tip_mass: Option<RawExpr>,
    /// Modal damping ratio ζ.
    #[serde(default)]
    pub damping_ratio: Option<RawExpr>,
    /// Rayleigh damping [a (1/s), b (s)]: C = a M + b K.
    #[serde(default)]
    pub rayleigh: Option<Vec<RawExpr>>,
    /// Keep this many lowest cantilever modes instead of the nodal coordinates.
    #[serde(default)]
    pub modes: Option<RawExpr>,
    /// `"consistent"` (default) or `"lumped"`.
    #[serde(default)]
    pub mass: Option<String>,
}

/// The internal forces.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawForces {
    /// Functions form: V(q), J.
    #[serde(default)]
    pub potential: Option<RawExpr>,
    /// Constants form: Ṽ_{,r}.
    #[serde(default)]
    pub v_r: Option<Vec<RawExpr>>,
    /// Constants form: Ṽ_{,rs}.
    #[serde(default)]
    pub v_rs: Option<Vec<Vec<RawExpr>>>,
    /// Constants form: D̃_{r,s} = ∂D_r/∂q_s.
    #[serde(default)]
    pub d_rs: Option<Vec<Vec<RawExpr>>>,
    /// Constants form: D̃_{r,ṡ} = ∂D_r/∂q̇_s.
    #[serde(default)]
    pub d_rsdot: Option<Vec<Vec<RawExpr>>>,
}

/// Initial attitude rates, and initial values of coordinates by name.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    /// ω(0), b-components, rad/s.
    pub omega: Vec<RawExpr>,
    /// q_r(0) by coordinate name: for the coordinates sam makes (appendages'); a
    /// `[[coordinates]]` entry takes its own `initial`.
    #[serde(default)]
    pub q: BTreeMap<String, RawExpr>,
    /// q̇_r(0) by coordinate name, likewise.
    #[serde(default)]
    pub q_dot: BTreeMap<String, RawExpr>,
}

/// Integration settings (the paper's "four integration parameters").
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawIntegration {
    /// End time t_end in s (start is t = 0).
    #[serde(deserialize_with = "number")]
    pub t_end: f64,
    /// Output interval in s.
    #[serde(deserialize_with = "number")]
    pub dt: f64,
    /// Relative tolerance of the error-controlled integrator.
    #[serde(default, deserialize_with = "some_number")]
    pub rtol: Option<f64>,
    /// Absolute tolerance.
    #[serde(default, deserialize_with = "some_number")]
    pub atol: Option<f64>,
    /// `"auto"` (default), `"dop853"` or `"bdf"`.
    #[serde(default)]
    pub method: Option<String>,
}
