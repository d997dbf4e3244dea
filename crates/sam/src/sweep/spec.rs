//! The sweep file: read, check every field once, and turn it into a [`SweepPlan`].
//!
//! Layout (documented field by field in `docs/sweep.md`):
//!
//! ```toml
//! system = "nutation_damper.toml"   # the system file, relative to this file
//! model = "linear"                  # linear | exact | both
//! t_end = 2000.0                    # s, optional: overrides the system file
//! dt = 1.0                          # s, optional
//! alpha_threshold_deg = 20.0        # optional: adds the column t_cross_s
//! stability = true                  # optional: adds stability, e_fold_s
//! cases = 1000                      # draws only: cases per grid point
//! seed = 1                          # draws only
//!
//! [vary]
//! mu = { from = 10.0, to = 1000.0, n = 9, log = true }   # a range grid
//! sigma = [20.0, 52.748, 100.0]                          # a list grid
//! omega2 = { normal = [0.1, 0.01] }                      # a draw
//! omega3 = { uniform = [-0.01, 0.01] }                   # a draw
//! ```

use super::cases::{Dist, Var, VarKind, MAX_CASES};
use super::{ModelChoice, SweepError, SweepPlan};
use crate::input::RawSystem;
use crate::integrate::{Setting, SettingsError};
use crate::overrides::Target;
use crate::SamError;
use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// The sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    system: String,
    #[serde(default)]
    model: Option<ModelChoice>,
    #[serde(default)]
    t_end: Option<f64>,
    #[serde(default)]
    dt: Option<f64>,
    #[serde(default)]
    alpha_threshold_deg: Option<f64>,
    #[serde(default)]
    cases: Option<i64>,
    #[serde(default)]
    seed: Option<i64>,
    #[serde(default)]
    stability: Option<bool>,
    #[serde(default)]
    vary: BTreeMap<String, toml::Spanned<toml::Value>>,
}

const GRID_KEYS: [&str; 4] = ["from", "to", "n", "log"];
const DRAW_KEYS: [&str; 2] = ["normal", "uniform"];

fn parse(text: &str, file: &str) -> Result<RawSweep, SweepError> {
    crate::input::read::parse(text, file).map_err(|e| as_sweep_file(e, file))
}

/// A sweep file's unknown field, said as a sweep file's (reviewer's R8): the reader's hint
/// "this looks like a sweep file: run it with `sam sweep`" is for a sweep file given where a
/// system file belongs, so here the sweep fields are listed instead; and a system file
/// given to `sam sweep` (its unknown field is `bodies` or `coordinates`) is named as one.
fn as_sweep_file(mut e: SamError, file: &str) -> SweepError {
    use crate::error::{LayoutProblem, Reason};
    if let SamError::Input {
        field,
        reason: Reason::Layout(layout),
        ..
    } = &mut e
    {
        // A whole number beyond TOML's 64 bits, said with the range the field takes
        // (reviewer's R9: a seed was told the range of i64, negative numbers included).
        if let LayoutProblem::OutOfRange { found, range } = &mut layout.problem {
            match whole_number_range(field) {
                Some(r) => *range = r,
                None if field.starts_with("vary.") => {
                    return SweepError::Field {
                        file: file.to_string(),
                        field: field.clone(),
                        reason: format!(
                            "the whole number {found} is beyond the whole numbers a TOML \
                             file holds ({range}); write a value this large with an \
                             exponent, e.g. 1e23"
                        ),
                    }
                }
                None => {}
            }
        }
        if let LayoutProblem::UnknownField { sweep_file, .. } = &mut layout.problem {
            if field == "bodies" || field == "coordinates" || field == "appendages" {
                return SweepError::Field {
                    file: file.to_string(),
                    field: field.clone(),
                    reason: format!(
                        "is a system file's field: {file} is a system file, not a sweep file; \
                         `sam sweep` takes a sweep file whose `system` names it (docs/sweep.md)"
                    ),
                };
            }
            *sweep_file = false;
        }
    }
    SweepError::from(e)
}

/// Largest seed: a TOML whole number is at most i64::MAX.
const MAX_SEED: i64 = i64::MAX;

/// The whole numbers a sweep file's field takes, in words (None: not a whole-number field).
fn whole_number_range(field: &str) -> Option<String> {
    match field {
        "seed" => Some(format!("0 to {MAX_SEED}")),
        "cases" => Some(format!("1 to {MAX_CASES}")),
        f if f.starts_with("vary.") && f.ends_with(".n") => Some(format!("2 to {MAX_CASES}")),
        _ => None,
    }
}

fn peek_system(text: &str, file: &str) -> Result<String, SweepError> {
    Ok(parse(text, file)?.system)
}

impl SweepPlan {
    /// Reads and checks a sweep file and the system file it names.
    pub fn from_file(path: impl AsRef<Path>) -> Result<SweepPlan, SweepError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = crate::input::read::read_text(path, &file)?;
        let system_name = peek_system(&text, &file)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let system_path = dir.join(&system_name);
        let system_file = system_path.display().to_string();
        let system_text = crate::input::read::read_text(
            &system_path,
            &format!("{system_file} (field `system` of {file})"),
        )?;
        SweepPlan::from_parts(&text, &file, &system_text, &system_file)
    }

    /// Checks a sweep given as text, with the text of its system file (`file` and
    /// `system_file` name them in messages; nothing is read from disk), e.g. on a
    /// cluster worker.
    pub fn from_parts(
        text: &str,
        file: &str,
        system_text: &str,
        system_file: &str,
    ) -> Result<SweepPlan, SweepError> {
        let raw = parse(text, file)?;
        let field = |field: &str, reason: String| SweepError::Field {
            file: file.to_string(),
            field: field.to_string(),
            reason,
        };
        let mut base = RawSystem::from_toml(system_text, system_file)
            .map_err(|e| names_a_sweep(e, file, system_file))?;
        for (name, value) in [("t_end", raw.t_end), ("dt", raw.dt)] {
            if let Some(v) = value {
                if !(v.is_finite() && v > 0.0) {
                    return Err(field(
                        name,
                        format!(
                            "must be a positive number of seconds, found {}",
                            crate::units::written(v)
                        ),
                    ));
                }
            }
        }
        if let Some(t) = raw.t_end {
            base.integration.t_end = t;
        }
        if let Some(dt) = raw.dt {
            base.integration.dt = dt;
        }
        if let Some(a) = raw.alpha_threshold_deg {
            if !(a.is_finite() && a > 0.0 && a < 180.0) {
                return Err(field(
                    "alpha_threshold_deg",
                    format!(
                        "must be an angle between 0 and 180 degrees, found {}",
                        crate::units::written(a)
                    ),
                ));
            }
        }
        let model = raw.model.unwrap_or(ModelChoice::Linear);

        // The variables, in the order of the file.
        let mut entries: Vec<(&String, &toml::Spanned<toml::Value>)> = raw.vary.iter().collect();
        entries.sort_by_key(|(_, v)| v.span().start);
        if entries.is_empty() {
            return Err(field(
                "vary",
                "names nothing to vary: add at least one `NAME = ...`".into(),
            ));
        }
        let mut vars = Vec::with_capacity(entries.len());
        for (name, value) in entries {
            let path = format!("vary.{name}");
            let kind = var_kind(value.get_ref()).map_err(|reason| field(&path, reason))?;
            let target =
                Target::resolve(&base, system_file, name).map_err(|e| SweepError::Name {
                    file: file.to_string(),
                    field: path.clone(),
                    offer: Box::new(e),
                })?;
            vars.push(Var {
                name: name.clone(),
                target,
                kind,
            });
        }
        let draws = vars.iter().any(|v| matches!(v.kind, VarKind::Draw(_)));
        let cases_per_point = match (draws, raw.cases) {
            (true, None) => {
                return Err(field(
                    "cases",
                    "draws need `cases = N`, the number of cases to draw".into(),
                ))
            }
            (true, Some(n)) if n < 1 => {
                return Err(field(
                    "cases",
                    format!("must be a whole number from 1 to {MAX_CASES}, found {n}"),
                ))
            }
            (true, Some(n)) if n as u64 > MAX_CASES as u64 => {
                return Err(field(
                    "cases",
                    format!("= {n} is more cases than a sweep may have ({MAX_CASES})"),
                ))
            }
            (true, Some(n)) => {
                usize::try_from(n).map_err(|_| field("cases", "is too large".into()))?
            }
            (false, Some(_)) => {
                return Err(field(
                    "cases",
                    "is only for draws (normal, uniform); a grid has one case per point".into(),
                ))
            }
            (false, None) => 1,
        };
        let seed = match (draws, raw.seed) {
            (true, None) => {
                return Err(field(
                    "seed",
                    format!(
                        "draws need a `seed` (a whole number from 0 to {MAX_SEED}) so that \
                         every case can be reproduced"
                    ),
                ))
            }
            (true, Some(s)) if s < 0 => {
                return Err(field(
                    "seed",
                    format!("must be a whole number from 0 to {MAX_SEED}, found {s}"),
                ))
            }
            (true, Some(s)) => Some(s as u64),
            (false, Some(_)) => {
                return Err(field("seed", "is only for draws (normal, uniform)".into()))
            }
            (false, None) => None,
        };

        let sizes = vars.iter().filter_map(|v| match &v.kind {
            VarKind::Grid(values) => Some(values.len()),
            VarKind::Draw(_) => None,
        });
        let total = sizes
            .chain([cases_per_point])
            .try_fold(1_usize, |t, k| t.checked_mul(k).filter(|t| *t <= MAX_CASES));
        if total.is_none() {
            // The count itself, in floating point (it may not fit a usize).
            let count: f64 = vars
                .iter()
                .filter_map(|v| match &v.kind {
                    VarKind::Grid(values) => Some(values.len() as f64),
                    VarKind::Draw(_) => None,
                })
                .product::<f64>()
                * cases_per_point as f64;
            return Err(field(
                "vary",
                format!(
                    "gives more cases than a sweep may have ({MAX_CASES} at most; this one gives \
                     {}: the grids' sizes multiplied, times `cases`); split it into several \
                     sweeps",
                    // Powers of ten beyond 10⁷ (1e35, not 35 digits of round-off).
                    crate::units::num(count, 3)
                ),
            ));
        }
        // The sweep's t_end and dt are checked as the sweep file's fields.
        blame_settings(&base, &raw, file)?;
        // The unchanged system must pass every check before any case runs.
        let system = crate::model::System::from_raw(&base, system_file)?;
        if model != ModelChoice::Linear {
            crate::exact::ExactModel::new(&system)?;
        }
        let mut hasher = Sha256::new();
        hasher.update(text.as_bytes());
        hasher.update([0u8]);
        hasher.update(system_text.as_bytes());
        let hash = format!("sha256:{:x}", hasher.finalize());
        let plan = SweepPlan {
            file: file.to_string(),
            system_file: system_file.to_string(),
            base,
            coordinates: system.coordinates().to_vec(),
            vars,
            cases_per_point,
            seed,
            model,
            alpha_threshold_deg: raw.alpha_threshold_deg,
            stability: raw.stability.unwrap_or(false),
            hash,
            text: text.to_string(),
            system_text: system_text.to_string(),
        };
        let header = super::table::header(&plan);
        for v in &plan.vars {
            if header.iter().filter(|h| **h == v.name).count() > 1 {
                return Err(field(
                    &format!("vary.{}", v.name),
                    "has the name of an output column; rename the parameter".into(),
                ));
            }
        }
        Ok(plan)
    }
}

/// A system file that does not read as one, said as the sweep file's fault when it is a
/// sweep file itself (it has `system` and `[vary]`): `system` must name a system file.
fn names_a_sweep(e: SamError, file: &str, system_file: &str) -> SweepError {
    use crate::error::{LayoutProblem, Reason};
    match &e {
        SamError::Input {
            reason: Reason::Layout(layout),
            ..
        } if matches!(
            layout.problem,
            LayoutProblem::UnknownField {
                sweep_file: true,
                ..
            }
        ) =>
        {
            SweepError::Field {
                file: file.to_string(),
                field: "system".to_string(),
                reason: format!(
                    "names {system_file}, which is a sweep file (it has `system` and [vary]), \
                     not a system file: `system` must name the system file (bodies, \
                     coordinates, [integration]) whose parameters the sweep varies"
                ),
            }
        }
        _ => e.into(),
    }
}

/// The integration settings with the sweep's t_end and dt applied, checked: a fault that
/// a field of the sweep file causes is reported as that field's (file, field, reason),
/// not as the system file's.
fn blame_settings(base: &RawSystem, raw: &RawSweep, file: &str) -> Result<(), SweepError> {
    if raw.t_end.is_none() && raw.dt.is_none() {
        return Ok(());
    }
    let it = &base.integration;
    let settings = crate::integrate::Integration {
        t_end_s: it.t_end,
        dt_s: it.dt,
        rtol: it.rtol.unwrap_or(crate::integrate::DEFAULT_RTOL),
        atol: it.atol.unwrap_or(crate::integrate::DEFAULT_ATOL),
        method: crate::integrate::Method::Auto,
    };
    let Err(e) = settings.validate() else {
        return Ok(());
    };
    // A fault of one setting is that field's, if the sweep gave it (else the system
    // file's own value, which its check reports); one of both together (dt longer than
    // t_end, too many rows) is dt's, else t_end's.
    let given = |setting: Setting| match setting {
        Setting::TEnd => raw.t_end.is_some(),
        Setting::Dt => raw.dt.is_some(),
        Setting::Rtol | Setting::Atol => false,
    };
    let key = match &e {
        SettingsError::NotPositive { setting, .. } | SettingsError::Subnormal { setting, .. } => {
            if !given(*setting) {
                return Ok(());
            }
            setting.key()
        }
        SettingsError::RtolOutOfRange { .. }
        | SettingsError::AtolTooLarge { .. }
        | SettingsError::AtolTooSmall { .. } => return Ok(()),
        _ if raw.dt.is_some() => "dt",
        _ => "t_end",
    };
    let written = crate::units::written;
    let reason = match e {
        SettingsError::DtLongerThanEnd { dt_s, t_end_s } => format!(
            "dt = {} s is longer than t_end = {} s (t_end and dt are the sweep's where it \
             gives them, else the system file's)",
            written(dt_s),
            written(t_end_s)
        ),
        SettingsError::TooManyRows { .. } => format!(
            "{e} (t_end and dt are the sweep's where it gives them, else the system file's)"
        ),
        // Said after the field, as the CLI says it after `--dt` (`must be at least …`).
        SettingsError::NotPositive { .. } | SettingsError::Subnormal { .. } => e.to_string(),
        other => format!("{} {other}", other.setting().key()),
    };
    Err(SweepError::Field {
        file: file.to_string(),
        field: key.to_string(),
        reason,
    })
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(x) => Some(*x),
        _ => None,
    }
}

/// `x` as written in the file, for echoing it in a message.
fn w(x: f64) -> String {
    crate::units::written(x)
}

/// A TOML value as the file gives it, briefly, for "found …".
fn found(v: &toml::Value) -> String {
    crate::input::read::describe(v)
}

fn finite_pair(v: &toml::Value, key: &str, what: &str) -> Result<(f64, f64), String> {
    let pair: Option<Vec<f64>> = v.as_array().and_then(|a| a.iter().map(number).collect());
    match pair.as_deref() {
        Some([a, b]) if a.is_finite() && b.is_finite() => Ok((*a, *b)),
        // Two numbers, one of them inf or nan (reviewer's R9: it was told "must be two
        // numbers").
        Some([a, b]) => Err(format!(
            "`{key}` must be two finite numbers [{what}], found [{}, {}]",
            w(*a),
            w(*b)
        )),
        Some(numbers) => Err(format!(
            "`{key}` must be two numbers [{what}], found a list of {}",
            crate::units::count(numbers.len() as u64, "number", "numbers")
        )),
        None => Err(format!(
            "`{key}` must be two numbers [{what}], found {}",
            match v.as_array() {
                Some(items) => format!(
                    "a list holding {}",
                    items
                        .iter()
                        .find(|x| number(x).is_none())
                        .map_or_else(|| "something else".to_string(), found)
                ),
                None => found(v),
            }
        )),
    }
}

/// What one `[vary]` entry asks for, or why it cannot be used.
fn var_kind(value: &toml::Value) -> Result<VarKind, String> {
    let table = match value {
        toml::Value::Array(items) => {
            if items.is_empty() {
                return Err("empty list: give at least one value".into());
            }
            let bad = items
                .iter()
                .enumerate()
                .find(|(_, x)| !number(x).is_some_and(f64::is_finite));
            return match bad {
                None => Ok(VarKind::Grid(items.iter().filter_map(number).collect())),
                Some((k, x)) => Err(format!(
                    "a list must hold finite numbers only; item {} is {}",
                    k + 1,
                    match number(x) {
                        Some(v) => format!("the number {}", w(v)),
                        None => found(x),
                    }
                )),
            };
        }
        toml::Value::Table(t) => t,
        other => {
            return Err(format!(
                "must be a list of values, {{ from, to, n }}, {{ normal = [MEAN, SD] }} or \
                 {{ uniform = [LO, HI] }}, found {}",
                found(other)
            ))
        }
    };
    if let Some(k) = table
        .keys()
        .find(|k| !GRID_KEYS.contains(&k.as_str()) && !DRAW_KEYS.contains(&k.as_str()))
    {
        return Err(format!(
            "unknown key `{}`; a range has from, to, n (and log), a draw has normal or \
             uniform",
            crate::expr::one_line(k, 40)
        ));
    }
    let grid = GRID_KEYS.iter().any(|k| table.contains_key(*k));
    let draw: Vec<&str> = DRAW_KEYS
        .iter()
        .copied()
        .filter(|k| table.contains_key(*k))
        .collect();
    if grid && !draw.is_empty() {
        return Err(format!(
            "gives both a grid (from, to, n) and a draw ({}); choose one",
            draw.join(", ")
        ));
    }
    if draw.len() > 1 {
        return Err("gives both normal and uniform; choose one".into());
    }
    if let Some(&kind) = draw.first() {
        let v = &table[kind];
        return if kind == "normal" {
            let (mean, sd) = finite_pair(v, kind, "MEAN, SD")?;
            if sd < 0.0 {
                return Err(format!(
                    "normal = [{}, {}]: the standard deviation SD must not be negative",
                    w(mean),
                    w(sd)
                ));
            }
            Ok(VarKind::Draw(Dist::Normal { mean, sd }))
        } else {
            let (lo, hi) = finite_pair(v, kind, "LO, HI")?;
            if lo >= hi {
                return Err(format!(
                    "uniform = [{}, {}]: empty range, LO must be less than HI",
                    w(lo),
                    w(hi)
                ));
            }
            Ok(VarKind::Draw(Dist::Uniform { lo, hi }))
        };
    }
    range(table).map(VarKind::Grid)
}

/// The values of `{ from, to, n, log }`.
fn range(table: &toml::Table) -> Result<Vec<f64>, String> {
    let get = |k: &str| -> Result<f64, String> {
        match table.get(k) {
            Some(v) => match number(v) {
                Some(x) if x.is_finite() => Ok(x),
                Some(x) => Err(format!("`{k}` must be a finite number, found {}", w(x))),
                None => Err(format!("`{k}` must be a finite number, found {}", found(v))),
            },
            None => Err(format!("a range needs from, to and n; `{k}` is missing")),
        }
    };
    let (from, to) = (get("from")?, get("to")?);
    let n = match table.get("n") {
        Some(toml::Value::Integer(n)) => *n,
        Some(v) => {
            return Err(format!(
                "`n` must be a whole number (the number of points), found {}",
                found(v)
            ))
        }
        None => return Err("a range needs from, to and n; `n` is missing".into()),
    };
    let log = match table.get("log") {
        None => false,
        Some(toml::Value::Boolean(b)) => *b,
        Some(v) => return Err(format!("`log` must be true or false, found {}", found(v))),
    };
    if n > MAX_CASES as i64 {
        return Err(format!(
            "n = {n} is more points than a sweep may have cases ({MAX_CASES})"
        ));
    }
    if n < 2 {
        return Err(format!(
            "n = {n}: a range needs n >= 2 points (for one value write a list, `[{}]`)",
            w(from)
        ));
    }
    if from >= to {
        return Err(format!(
            "empty range: from ({}) must be less than to ({})",
            w(from),
            w(to)
        ));
    }
    if log && from <= 0.0 {
        return Err(format!("log = true needs from > 0, found {}", w(from)));
    }
    let n = usize::try_from(n).map_err(|_| "`n` is too large".to_string())?;
    let last = (n - 1) as f64;
    let mut values: Vec<f64> = (0..n)
        .map(|k| {
            let f = k as f64 / last;
            if log {
                from * (to / from).powf(f)
            } else {
                from + (to - from) * f
            }
        })
        .collect();
    // The ends exactly as written.
    values[0] = from;
    values[n - 1] = to;
    Ok(values)
}
