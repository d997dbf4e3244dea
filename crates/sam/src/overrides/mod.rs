//! Overrides of parameters and initial conditions, applied to a system file as written,
//! and of the integration settings, applied to the checked system.
//!
//! A design study changes a few numbers of a system file and runs it again: a damper
//! constant, a mass, a spin rate. An override does that on the raw file
//! ([`crate::input::RawSystem`]) before it is checked into a [`crate::model::System`], so
//! every check of the model applies to the changed system too, and this module knows
//! nothing of the model's internals.
//!
//! Names, the same as the columns of `sam run`'s table:
//!
//! | name | what it sets |
//! |---|---|
//! | a name of `[parameters]`, e.g. `mu` | that parameter (expressions using it follow) |
//! | `omega1`, `omega2`, `omega3` | ω(0) · b_1, b_2, b_3, rad/s (`initial.omega`) |
//! | a coordinate's name, e.g. `x` | q_r(0) (`coordinates[r].initial`) |
//! | a coordinate's name + `_dot`, e.g. `x_dot` | q̇_r(0) (`coordinates[r].initial_rate`) |
//! | a name of `[initial] q` (an appendage's coordinate), e.g. `boom_m1` | its q(0) |
//! | a name of `[initial] q_dot` + `_dot`, e.g. `boom_m1_dot` | its q̇(0) |
//!
//! ```
//! use sam::overrides::{apply_all, Target};
//! let raw: sam::input::RawSystem = toml::from_str(sam::problems::NUTATION_DAMPER).unwrap();
//! let changed = apply_all(&raw, "nutation_damper.toml", &[("mu".into(), 200.0), ("omega2".into(), 0.2)]).unwrap();
//! let system = sam::model::System::from_raw(&changed, "nutation_damper.toml").unwrap();
//! assert_eq!(Target::resolve(&raw, "f.toml", "x_dot").unwrap(), Target::QDot(0));
//! assert!(Target::resolve(&raw, "f.toml", "nu").is_err());
//! # let _ = system;
//! ```
//!
//! [`SettingsOverrides`] does the same for the integration settings given on the command
//! line (`--t-end`, `--dt`, `--rtol`, `--atol`), on the checked system.

use crate::input::{RawExpr, RawSystem};

mod settings;
pub use settings::{load, load_for, option, SettingsOverrideError, SettingsOverrides};

/// What an override sets, resolved against one raw system.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// The parameter of this name in `[parameters]`.
    Parameter(String),
    /// Component 0, 1 or 2 of ω(0) (b-components).
    Omega(usize),
    /// q_r(0) of coordinate r (0-based).
    Q(usize),
    /// q̇_r(0) of coordinate r (0-based).
    QDot(usize),
    /// q(0) of a coordinate sam makes, named in `[initial] q`.
    NamedQ(String),
    /// q̇(0) of a coordinate sam makes, named in `[initial] q_dot`.
    NamedQDot(String),
}

/// Why an override cannot be applied. Each names the file and the override.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// The name is neither a parameter nor an initial condition of the file.
    #[error(
        "{file}: `{name}` is neither a parameter nor an initial condition of this system; \
         parameters: {}; initial conditions: {}",
        list(parameters),
        list(initial)
    )]
    Unknown {
        /// The system file.
        file: String,
        /// The name asked for.
        name: String,
        /// The file's parameters.
        parameters: Vec<String>,
        /// The initial conditions that can be set (`omega1..3`, coordinates and their rates).
        initial: Vec<String>,
    },
    /// The name is a parameter and an initial condition at once.
    #[error(
        "{file}: `{name}` is both a parameter and {other}; rename the parameter to sweep either"
    )]
    Ambiguous {
        /// The system file.
        file: String,
        /// The name asked for.
        name: String,
        /// The initial condition it also names.
        other: String,
    },
    /// `initial.omega` does not have the component to set.
    #[error("{file}: field `initial.omega` has {len} components, so `{name}` cannot be set")]
    OmegaLength {
        /// The system file.
        file: String,
        /// The name asked for.
        name: String,
        /// Components in the file.
        len: usize,
    },
    /// The value is NaN or infinite.
    #[error("{file}: `{name}` = {value} is not a finite number")]
    NotFinite {
        /// The system file.
        file: String,
        /// The name.
        name: String,
        /// The value.
        value: f64,
    },
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

const OMEGA: [&str; 3] = ["omega1", "omega2", "omega3"];

/// The initial conditions of `raw` that can be overridden, in order: `omega1..3`, then each
/// coordinate's name and its name + `_dot`.
pub fn initial_names(raw: &RawSystem) -> Vec<String> {
    let mut names: Vec<String> = OMEGA.iter().map(|s| s.to_string()).collect();
    for c in &raw.coordinates {
        names.push(c.name.clone());
        names.push(format!("{}_dot", c.name));
    }
    names.extend(raw.initial.q.keys().cloned());
    names.extend(raw.initial.q_dot.keys().map(|k| format!("{k}_dot")));
    names
}

impl Target {
    /// Finds what `name` sets in `raw` (`file` names it in messages).
    pub fn resolve(raw: &RawSystem, file: &str, name: &str) -> Result<Target, OverrideError> {
        let initial = Self::resolve_initial(raw, name);
        let is_parameter = raw.parameters.contains_key(name);
        match (is_parameter, initial) {
            (true, Some(other)) => Err(OverrideError::Ambiguous {
                file: file.to_string(),
                name: name.to_string(),
                other: other.describe(raw),
            }),
            (true, None) => Ok(Target::Parameter(name.to_string())),
            (false, Some(Target::Omega(i))) if raw.initial.omega.len() <= i => {
                Err(OverrideError::OmegaLength {
                    file: file.to_string(),
                    name: name.to_string(),
                    len: raw.initial.omega.len(),
                })
            }
            (false, Some(t)) => Ok(t),
            (false, None) => Err(OverrideError::Unknown {
                file: file.to_string(),
                name: name.to_string(),
                parameters: raw.parameters.keys().cloned().collect(),
                initial: initial_names(raw),
            }),
        }
    }

    fn resolve_initial(raw: &RawSystem, name: &str) -> Option<Target> {
        if let Some(i) = OMEGA.iter().position(|o| *o == name) {
            return Some(Target::Omega(i));
        }
        let coordinate = |n: &str| raw.coordinates.iter().position(|c| c.name == n);
        if let Some(r) = coordinate(name) {
            return Some(Target::Q(r));
        }
        if let Some(r) = name.strip_suffix("_dot").and_then(coordinate) {
            return Some(Target::QDot(r));
        }
        if raw.initial.q.contains_key(name) {
            return Some(Target::NamedQ(name.to_string()));
        }
        name.strip_suffix("_dot")
            .filter(|n| raw.initial.q_dot.contains_key(*n))
            .map(|n| Target::NamedQDot(n.to_string()))
    }

    /// What the target is, in words, e.g. "q(0) of coordinate `x`".
    pub fn describe(&self, raw: &RawSystem) -> String {
        let coordinate = |r: usize| raw.coordinates.get(r).map_or("?", |c| c.name.as_str());
        match self {
            Target::Parameter(p) => format!("parameter `{p}`"),
            Target::Omega(i) => format!("component {} of omega(0)", i + 1),
            Target::Q(r) => format!("q(0) of coordinate `{}`", coordinate(*r)),
            Target::QDot(r) => format!("q_dot(0) of coordinate `{}`", coordinate(*r)),
            Target::NamedQ(n) => format!("q(0) of coordinate `{n}`"),
            Target::NamedQDot(n) => format!("q_dot(0) of coordinate `{n}`"),
        }
    }

    /// Sets the target to `value_si` (SI units: those of the field it replaces) in `raw`,
    /// which must be the system it was resolved against.
    pub fn set(&self, raw: &mut RawSystem, value_si: f64) {
        let v = RawExpr::Number(value_si);
        match self {
            Target::Parameter(p) => {
                raw.parameters.insert(p.clone(), v);
            }
            Target::Omega(i) => {
                if let Some(slot) = raw.initial.omega.get_mut(*i) {
                    *slot = v;
                }
            }
            Target::Q(r) => {
                if let Some(c) = raw.coordinates.get_mut(*r) {
                    c.initial = Some(v);
                }
            }
            Target::QDot(r) => {
                if let Some(c) = raw.coordinates.get_mut(*r) {
                    c.initial_rate = Some(v);
                }
            }
            Target::NamedQ(n) => {
                raw.initial.q.insert(n.clone(), v);
            }
            Target::NamedQDot(n) => {
                raw.initial.q_dot.insert(n.clone(), v);
            }
        }
    }
}

/// A copy of `raw` with each `(name, value)` applied in order (`file` names it in messages).
pub fn apply_all(
    raw: &RawSystem,
    file: &str,
    overrides: &[(String, f64)],
) -> Result<RawSystem, OverrideError> {
    let mut changed = raw.clone();
    for (name, value) in overrides {
        if !value.is_finite() {
            return Err(OverrideError::NotFinite {
                file: file.to_string(),
                name: name.clone(),
                value: *value,
            });
        }
        Target::resolve(raw, file, name)?.set(&mut changed, *value);
    }
    Ok(changed)
}
