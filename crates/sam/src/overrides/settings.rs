//! Integration settings given on the command line (`--t-end`, `--dt`, `--rtol`, `--atol`,
//! `--method`),
//! each overriding the file's `[integration]` value, checked once more after the change.
//!
//! An error is blamed on what the user gave: the option when it was given, the file's key
//! otherwise, and, for t_end and dt together, the one given with the other's source.
//!
//! ```
//! use sam::overrides::SettingsOverrides;
//! let system = sam::model::System::from_toml_str(sam::problems::NUTATION_DAMPER, "f.toml").unwrap();
//! let o = SettingsOverrides { dt_s: Some(-1.0), ..Default::default() };
//! let err = o.apply(system).unwrap_err();
//! assert_eq!(err.to_string(), "f.toml: --dt must be a positive number, found -1");
//! ```

use crate::integrate::{Method, Setting, SettingsError};
use crate::model::System;
use crate::units::{num, written};
use std::fmt;
use std::path::Path;

/// The settings given on the command line; `None` keeps the file's value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SettingsOverrides {
    /// `--t-end`, s.
    pub t_end_s: Option<f64>,
    /// `--dt`, s.
    pub dt_s: Option<f64>,
    /// `--rtol`.
    pub rtol: Option<f64>,
    /// `--atol`.
    pub atol: Option<f64>,
    /// `--method`.
    pub method: Option<Method>,
}

impl SettingsOverrides {
    /// The value given for `setting`, if any.
    pub fn get(&self, setting: Setting) -> Option<f64> {
        match setting {
            Setting::TEnd => self.t_end_s,
            Setting::Dt => self.dt_s,
            Setting::Rtol => self.rtol,
            Setting::Atol => self.atol,
        }
    }

    /// The same system with these settings applied, checked.
    pub fn apply(&self, system: System) -> Result<System, SettingsOverrideError> {
        let mut settings = *system.integration();
        for (slot, given) in [
            (&mut settings.t_end_s, self.t_end_s),
            (&mut settings.dt_s, self.dt_s),
            (&mut settings.rtol, self.rtol),
            (&mut settings.atol, self.atol),
        ] {
            if let Some(v) = given {
                *slot = v;
            }
        }
        if let Some(m) = self.method {
            settings.method = m;
        }
        let file = system.source().to_string();
        system
            .with_integration(settings)
            .map_err(|error| SettingsOverrideError {
                file,
                error,
                given: *self,
            })
    }
}

/// Reads and checks `file`, then applies `overrides`.
pub fn load(file: &Path, overrides: &SettingsOverrides) -> crate::Result<System> {
    load_for(file, overrides, crate::model::Models::Both)
}

/// [`load`] for `models` (`sam run --model exact`: the exact model only, which has no
/// reach in q(0); [`crate::model::Models`]).
pub fn load_for(
    file: &Path,
    overrides: &SettingsOverrides,
    models: crate::model::Models,
) -> crate::Result<System> {
    overrides
        .apply(System::from_file_for(file, models)?)
        .map_err(|e| crate::SamError::Settings(Box::new(e)))
}

/// Integration settings that do not fit after the command line's overrides.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SettingsOverrideError {
    /// The system file.
    pub file: String,
    /// What is wrong with the settings.
    pub error: SettingsError,
    /// What the command line gave.
    pub given: SettingsOverrides,
}

/// The command-line option of a setting.
pub fn option(setting: Setting) -> &'static str {
    match setting {
        Setting::TEnd => "--t-end",
        Setting::Dt => "--dt",
        Setting::Rtol => "--rtol",
        Setting::Atol => "--atol",
    }
}

impl SettingsOverrideError {
    /// Who gave `setting`: its option, or the file's key.
    fn source_of(&self, setting: Setting) -> String {
        if self.given.get(setting).is_some() {
            option(setting).to_string()
        } else {
            format!("integration.{} (from the file)", setting.key())
        }
    }
}

impl fmt::Display for SettingsOverrideError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (t_end, dt) = (self.source_of(Setting::TEnd), self.source_of(Setting::Dt));
        let end_alone = self.given.t_end_s.is_some() && self.given.dt_s.is_none();
        write!(f, "{}: ", self.file)?;
        match self.error {
            SettingsError::DtLongerThanEnd { dt_s, t_end_s } if end_alone => {
                let (t_end_s, dt_s) = (written(t_end_s), written(dt_s));
                write!(f, "{t_end} {t_end_s} s is shorter than {dt}, {dt_s} s")
            }
            SettingsError::TooManyRows { t_end_s, dt_s } => {
                let rows = t_end_s / dt_s;
                // Blame the option given (both or neither: the one further from 1 s).
                let lengthen = match (self.given.t_end_s, self.given.dt_s) {
                    (Some(_), None) => false,
                    (None, Some(_)) => true,
                    _ => t_end_s * dt_s <= 1.0,
                };
                let short = |setting: Setting| match self.given.get(setting) {
                    Some(_) => option(setting).to_string(),
                    None => format!("integration.{}", setting.key()),
                };
                let (end, step) = (short(Setting::TEnd), short(Setting::Dt));
                let advice = if lengthen {
                    format!("lengthen {step} (or shorten {end})")
                } else {
                    format!("shorten {end} (or lengthen {step})")
                };
                let (t_end_s, dt_s) = (num(t_end_s, 7), num(dt_s, 7));
                write!(
                    f,
                    "{t_end} = {t_end_s} s with {dt} = {dt_s} s gives {rows:.1e} output rows \
                     (t_end / dt), more than 10¹², beyond what double precision resolves on \
                     the grid t = k·dt; {advice}"
                )
            }
            e => write!(f, "{} {e}", self.source_of(e.setting())),
        }
    }
}
