//! The size of a model, checked at the input boundary before anything n²-sized is formed
//! (docs/input.md, "Limits"), and the cheapest check of the coordinates: one that no
//! body's geometry mentions moves no mass, which a name lookup shows before the mass
//! properties at q = 0 (dense n × n, formed by [`super::tilde`]) are.
//!
//! The cap [`MAX_COORDINATES`] is on the total n: the file's `[[coordinates]]` and the
//! coordinates of its appendages. The file's are counted from the list alone, before
//! parameters are resolved; an appendage's from its checked spec
//! ([`crate::appendage::BeamSpec::coordinate_count`]), before its finite-element model and
//! cantilever modes (O(N³)) are formed.

use super::fields::Ctx;
use crate::error::{Reason, Result, SamError};
use crate::input::{Form, RawExpr, RawSystem};
use std::collections::HashSet;

/// Most coordinates (q_1..q_n in all: the file's and its appendages') sam takes. The set-up
/// forms dense n × n quantities at q = 0: measured with `sam check` on this 2-core machine
/// (under load), `examples/large_boom.toml` (n = 1000) took 5.7 s and 0.32 GB, a
/// consistent 500-element boom (n = 2000) 25.6 s and 1.25 GB, and 6000 `[[coordinates]]`
/// 17 s and 5.1 GB. It equals [`crate::stability::MAX_N`], so the stability analysis never
/// builds a model it would refuse.
pub const MAX_COORDINATES: usize = 1000;

/// Refuses a file with more than [`MAX_COORDINATES`] `[[coordinates]]` entries, by the
/// length of the list alone.
pub(crate) fn check_file_coordinates(raw: &RawSystem, file: &str) -> Result<()> {
    let n = raw.coordinates.len();
    if n > MAX_COORDINATES {
        return Err(SamError::Input {
            file: file.to_string(),
            field: "coordinates".to_string(),
            reason: Reason::TooManyCoordinates {
                parts: format!("{n} [[coordinates]] entries"),
                n,
                appendages: false,
            },
        });
    }
    Ok(())
}

/// The coordinates counted so far, for the message that refuses one appendage too many.
#[derive(Debug, Default)]
pub(crate) struct Tally {
    parts: Vec<String>,
    n: usize,
}

impl Tally {
    /// The file's own `count` coordinates.
    pub fn new(count: usize) -> Tally {
        let mut t = Tally::default();
        if count > 0 {
            t.parts.push(format!(
                "{count} [[coordinates]] {}",
                if count == 1 { "entry" } else { "entries" }
            ));
        }
        t.n = count;
        t
    }

    /// Adds `count` coordinates made by `what`, written with its parenthesis open (e.g.
    /// "appendage `a` (500 consistent elements"); refuses at `field` when the total
    /// passes [`MAX_COORDINATES`].
    pub fn add(&mut self, ctx: &Ctx<'_>, field: &str, what: String, count: usize) -> Result<()> {
        self.n = self.n.saturating_add(count);
        self.parts.push(format!("{what}: {count} coordinates)"));
        if self.n > MAX_COORDINATES {
            let parts = match self.parts.as_slice() {
                [one] => one.clone(),
                [init @ .., last] => format!("{} and {last}", init.join(", ")),
                [] => String::new(),
            };
            return Err(ctx.err(
                field,
                Reason::TooManyCoordinates {
                    parts,
                    n: self.n,
                    appendages: true,
                },
            ));
        }
        Ok(())
    }
}

/// Functions form: refuses the first `[[coordinates]]` entry that no body's `position`,
/// `rotations` or `orientation_matrix` mentions (its M̃_rr is zero, U of (49) singular),
/// by one pass over the geometry's words and a lookup per coordinate.
pub(crate) fn check_mentioned(ctx: &Ctx<'_>, raw: &RawSystem) -> Result<()> {
    if raw.form != Form::Functions || raw.coordinates.is_empty() {
        return Ok(());
    }
    let mut texts: Vec<&RawExpr> = Vec::new();
    for b in &raw.bodies {
        texts.extend(b.position.iter().flatten());
        texts.extend(b.rotations.iter().flatten().map(|r| &r.angle));
        texts.extend(b.orientation_matrix.iter().flatten().flatten());
    }
    let words: HashSet<&str> = texts
        .into_iter()
        .filter_map(|e| match e {
            RawExpr::Text(t) => Some(t.as_str()),
            RawExpr::Number(_) => None,
        })
        .flat_map(|t| t.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')))
        .collect();
    for (k, c) in raw.coordinates.iter().enumerate() {
        if !words.contains(c.name.as_str()) {
            return Err(ctx.err(
                super::fields::item("coordinates", k, &c.name),
                Reason::MentionedNowhere {
                    name: c.name.clone(),
                },
            ));
        }
    }
    Ok(())
}
