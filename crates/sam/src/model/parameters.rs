//! Names and numbers the rest of the file refers to: the parameters (resolved in any
//! order) and the internal coordinates q_1..q_n with their initial values.

use super::fields::{item, Ctx};
use crate::error::{Reason, Result};
use crate::expr::is_reserved;
use crate::input::{RawExpr, RawSystem};
use std::collections::HashMap;

/// Whether `name` can name a parameter or a coordinate: an identifier that is not one of
/// the expression language's reserved names.
fn is_usable_name(name: &str) -> bool {
    let mut chars = name.chars();
    let identifier = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    identifier && !is_reserved(name)
}

/// Resolves parameters that may refer to each other, in any order.
pub(crate) fn resolve_parameters(raw: &RawSystem, file: &str) -> Result<HashMap<String, f64>> {
    let mut ctx = Ctx {
        file,
        params: HashMap::new(),
    };
    for name in raw.parameters.keys() {
        if !is_usable_name(name) {
            return Err(ctx.err(format!("parameters.{name}"), Reason::UnusableParameterName));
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

/// The coordinates' names, q(0) and q̇(0).
pub(crate) struct Coordinates {
    /// Names of q_1..q_n.
    pub names: Vec<String>,
    /// q(0).
    pub q0: Vec<f64>,
    /// q̇(0).
    pub q0_dot: Vec<f64>,
}

/// Checks the coordinates' names (usable, distinct, not a parameter, `x_dot` free for the
/// rate of `x`) and reads their initial values.
pub(crate) fn check_coordinates(ctx: &Ctx<'_>, raw: &RawSystem) -> Result<Coordinates> {
    let n = raw.coordinates.len();
    let mut names: Vec<String> = Vec::with_capacity(n);
    for (r, c) in raw.coordinates.iter().enumerate() {
        let field = format!("{}.name", item("coordinates", r, &c.name));
        let name = c.name.clone();
        if !is_usable_name(&c.name) {
            return Err(ctx.err(field, Reason::UnusableName { name }));
        }
        if names.contains(&c.name) || names.iter().any(|x| format!("{x}_dot") == c.name) {
            return Err(ctx.err(field, Reason::UsedTwice { name }));
        }
        if ctx.params.contains_key(&c.name) || ctx.params.contains_key(&format!("{}_dot", c.name)) {
            return Err(ctx.err(field, Reason::AlsoParameter { name }));
        }
        names.push(c.name.clone());
    }
    let mut q0 = vec![0.0; n];
    let mut q0_dot = vec![0.0; n];
    for (r, c) in raw.coordinates.iter().enumerate() {
        if let Some(v) = &c.initial {
            q0[r] = ctx.number(v, &format!("{}.initial", item("coordinates", r, &c.name)))?;
        }
        if let Some(v) = &c.initial_rate {
            let field = format!("{}.initial_rate", item("coordinates", r, &c.name));
            q0_dot[r] = ctx.number(v, &field)?;
        }
    }
    Ok(Coordinates { names, q0, q0_dot })
}
