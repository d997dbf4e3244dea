//! Names and numbers the rest of the file refers to: the parameters (resolved in any
//! order) and the internal coordinates q_1..q_n with their initial values.

use super::fields::{item, Ctx};
use crate::error::{Reason, Result};
use crate::expr::{is_reserved, names_in, one_line};
use crate::input::{RawExpr, RawSystem};
use std::collections::HashMap;

/// Whether `name` can name a parameter or a coordinate: an identifier of at most
/// [`MAX_NAME_CHARS`](crate::error::MAX_NAME_CHARS) characters that is not one of the
/// expression language's reserved names.
pub(crate) fn is_usable_name(name: &str) -> bool {
    if name.len() > crate::error::MAX_NAME_CHARS {
        return false;
    }
    let mut chars = name.chars();
    let identifier = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    identifier && !is_reserved(name)
}

/// A name that may be unusable (long, with control characters) as a field label shows it.
fn shown_name(name: &str) -> String {
    crate::error::escape_controls(&one_line(name, 40))
}

/// Resolves parameters that may refer to each other, in any order.
///
/// Each parameter is evaluated once, after the parameters it names (a depth-first
/// topological order, kept on a heap stack): linear in the size of the table, however long
/// a chain of definitions. A parameter defined through itself is refused with the cycle.
pub(crate) fn resolve_parameters(raw: &RawSystem, file: &str) -> Result<HashMap<String, f64>> {
    let mut ctx = Ctx {
        file,
        params: HashMap::with_capacity(raw.parameters.len()),
    };
    for name in raw.parameters.keys() {
        if !is_usable_name(name) {
            return Err(ctx.err(
                format!("parameters.{}", shown_name(name)),
                Reason::UnusableParameterName { name: name.clone() },
            ));
        }
    }
    let entries: Vec<(&String, &RawExpr)> = raw.parameters.iter().collect();
    let index: HashMap<&str, usize> = entries
        .iter()
        .enumerate()
        .map(|(i, (name, _))| (name.as_str(), i))
        .collect();
    let deps: Vec<Vec<usize>> = entries
        .iter()
        .map(|(_, value)| match value {
            RawExpr::Number(_) => Vec::new(),
            RawExpr::Text(t) => names_in(t)
                .iter()
                .filter_map(|n| index.get(n.as_str()).copied())
                .collect(),
        })
        .collect();
    for i in evaluation_order(&deps).map_err(|cycle| {
        let path: Vec<String> = cycle.iter().map(|&k| one_line(entries[k].0, 40)).collect();
        // A long cycle is shown by its ends.
        let shown = if path.len() > 10 {
            format!(
                "{} -> … ({} more) … -> {}",
                path[..5].join(" -> "),
                path.len() - 9,
                path[path.len() - 4..].join(" -> ")
            )
        } else {
            path.join(" -> ")
        };
        ctx.err(
            format!("parameters.{}", path[0]),
            Reason::DefinedThroughItself { cycle: shown },
        )
    })? {
        let (name, value) = entries[i];
        let v = ctx.number(value, &format!("parameters.{name}"))?;
        ctx.params.insert(name.clone(), v);
    }
    Ok(ctx.params)
}

/// The nodes of the graph `deps` (node → the nodes it needs) in an order where each comes
/// after those it needs; or a cycle, as the path `a, b, …, a`.
fn evaluation_order(deps: &[Vec<usize>]) -> std::result::Result<Vec<usize>, Vec<usize>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    let mut mark = vec![Mark::New; deps.len()];
    let mut order = Vec::with_capacity(deps.len());
    // Depth-first search with an explicit stack of (node, next dependency to visit).
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for start in 0..deps.len() {
        if mark[start] != Mark::New {
            continue;
        }
        mark[start] = Mark::Open;
        stack.push((start, 0));
        while let Some(top) = stack.last_mut() {
            let (node, next) = *top;
            if let Some(&dep) = deps[node].get(next) {
                top.1 += 1;
                match mark[dep] {
                    Mark::New => {
                        mark[dep] = Mark::Open;
                        stack.push((dep, 0));
                    }
                    Mark::Open => {
                        let from = stack.iter().position(|&(k, _)| k == dep).unwrap_or(0);
                        let mut cycle: Vec<usize> = stack[from..].iter().map(|&(k, _)| k).collect();
                        cycle.push(dep);
                        return Err(cycle);
                    }
                    Mark::Done => {}
                }
            } else {
                mark[node] = Mark::Done;
                order.push(node);
                stack.pop();
            }
        }
    }
    Ok(order)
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

/// Checks the coordinates' names (usable, distinct, not a parameter nor a column of the
/// table, `x_dot` free for the rate of `x`) and reads their initial values.
pub(crate) fn check_coordinates(ctx: &Ctx<'_>, raw: &RawSystem) -> Result<Coordinates> {
    let n = raw.coordinates.len();
    let mut names: Vec<String> = Vec::with_capacity(n);
    for (r, c) in raw.coordinates.iter().enumerate() {
        let field = format!("{}.name", item("coordinates", r, &c.name));
        let name = c.name.clone();
        if !is_usable_name(&c.name) {
            return Err(ctx.err(field, Reason::UnusableName { name }));
        }
        if crate::output::is_table_column(&c.name) {
            return Err(ctx.err(field, Reason::TableColumn { name }));
        }
        if names.contains(&c.name) || names.iter().any(|x| format!("{x}_dot") == c.name) {
            return Err(ctx.err(field, Reason::UsedTwice { name }));
        }
        if ctx.params.contains_key(&c.name) {
            return Err(ctx.err(field, Reason::AlsoParameter { name }));
        }
        let rate = format!("{}_dot", c.name);
        if ctx.params.contains_key(&rate) {
            return Err(ctx.err(
                format!("parameters.{rate}"),
                Reason::RateIsParameter {
                    coordinate: item("coordinates", r, &c.name),
                    name,
                },
            ));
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

/// Reads `[initial] q` and `q_dot`: initial values by coordinate name, for the coordinates
/// sam makes (the appendages', which follow the file's `[[coordinates]]` in `names`).
pub(crate) fn initial_by_name(
    ctx: &Ctx<'_>,
    raw: &RawSystem,
    names: &[String],
    q0: &mut [f64],
    q0_dot: &mut [f64],
) -> Result<()> {
    let own = raw.coordinates.len();
    for (table, key, values) in [
        (&raw.initial.q, "initial.q", &mut *q0),
        (&raw.initial.q_dot, "initial.q_dot", &mut *q0_dot),
    ] {
        for (name, value) in table {
            let field = format!("{key}.{name}");
            match names.iter().position(|x| x == name) {
                Some(r) if r < own => {
                    let what = if key == "initial.q" {
                        "initial"
                    } else {
                        "initial_rate"
                    };
                    let field_there = format!("{}.{what}", item("coordinates", r, name));
                    return Err(ctx.err(field, Reason::SetInCoordinates { field: field_there }));
                }
                Some(r) => values[r] = ctx.number(value, &field)?,
                None => {
                    let made = &names[own..];
                    let known = match made.len() {
                        0 => String::new(),
                        1..=6 => made.join(", "),
                        k => format!("{}, …, {} ({k} in all)", made[..3].join(", "), made[k - 1]),
                    };
                    return Err(ctx.err(field, Reason::NoSuchCoordinate { known }));
                }
            }
        }
    }
    Ok(())
}
