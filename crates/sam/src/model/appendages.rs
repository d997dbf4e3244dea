//! Checks the `[[appendages]]` of a file and builds them ([`crate::appendage`]): names,
//! the body each is clamped to (which must be fixed in B), and their coordinates, which
//! follow the file's own in q.

use super::fields::Ctx;
use crate::appendage::Appendage;
use crate::error::{Reason, Result};

fn msg(message: String) -> Reason {
    Reason::Appendage { message }
}
use crate::input::{Form, RawExpr, RawSystem};

/// Whether an expression text mentions any of `names` (or their rates) as a word.
fn mentions(text: &str, names: &[String]) -> bool {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|w| names.iter().any(|n| n == w || format!("{n}_dot") == w))
}

/// Builds the appendages; `names` are the file's coordinates.
pub(crate) fn check_appendages(
    ctx: &Ctx<'_>,
    raw: &RawSystem,
    names: &[String],
) -> Result<Vec<Appendage>> {
    if raw.appendages.is_empty() {
        return Ok(Vec::new());
    }
    if raw.form == Form::Constants {
        return Err(ctx.err(
            "appendages",
            msg("belong to the functions form (sam derives their geometry); this file says form = \"constants\"".to_string()),
        ));
    }
    let number = |e: &RawExpr, field: &str| ctx.number(e, field);
    let err = |field: &str, reason: String| ctx.err(field, msg(reason));
    let mut taken: Vec<String> = names.to_vec();
    let mut tally = super::limits::Tally::new(names.len());
    let mut specs = Vec::with_capacity(raw.appendages.len());
    let mut out = Vec::with_capacity(raw.appendages.len());
    for (k, a) in raw.appendages.iter().enumerate() {
        let f = super::fields::item("appendages", k, &a.name);
        if !super::parameters::is_usable_name(&a.name) {
            return Err(ctx.err(
                format!("{f}.name"),
                msg(format!(
                    "is not a usable name: {}",
                    crate::error::unusable_name(&a.name)
                )),
            ));
        }
        let body_name = a.body.clone().unwrap_or_else(|| {
            raw.bodies
                .first()
                .map(|b| b.name.clone())
                .unwrap_or_default()
        });
        let Some(body) = raw.bodies.iter().find(|b| b.name == body_name) else {
            return Err(ctx.err(
                format!("{f}.body"),
                msg(format!("names no body of the file (`{body_name}`)")),
            ));
        };
        // The body must not move in B: its position and orientation use no coordinate.
        let text_mentions = |e: &RawExpr| matches!(e, RawExpr::Text(t) if mentions(t, names));
        let moves = body.position.iter().flatten().any(text_mentions)
            || body
                .rotations
                .iter()
                .flatten()
                .any(|r| text_mentions(&r.angle))
            || body
                .orientation_matrix
                .iter()
                .flatten()
                .flatten()
                .any(text_mentions);
        if moves {
            return Err(ctx.err(
                format!("{f}.body"),
                msg(format!(
                    "`{body_name}` moves with the coordinates; an appendage must be clamped to a body fixed in B"
                )),
            ));
        }
        let spec = crate::appendage::check::check(a, &f, &number, &err)?;
        // The total n is capped before the beam's matrices and modes are formed.
        let (field, how) = match spec.modes {
            Some(k) => ("modes", format!("{k} modes")),
            None => (
                "elements",
                format!(
                    "{} {} elements",
                    spec.elements,
                    match spec.mass_model {
                        crate::beam::MassModel::Lumped => "lumped",
                        crate::beam::MassModel::Consistent => "consistent",
                    }
                ),
            ),
        };
        tally.add(
            ctx,
            &format!("{f}.{field}"),
            format!("appendage `{}` ({how}", a.name),
            spec.coordinate_count(),
        )?;
        specs.push((f, spec));
    }
    // Built once all are counted: the finite-element models and modes cost O(N³).
    for (f, spec) in specs {
        let built = Appendage::build(&spec, taken.len()).map_err(|reason| {
            let field = if spec.modes.is_some() {
                "modes"
            } else {
                "elements"
            };
            ctx.err(format!("{f}.{field}"), msg(reason))
        })?;
        // EI over an element's length³ (12 EI/l³) can overflow where EI itself does not:
        // said here, not later as "Ṽ_{,rs} must be symmetric" (inf − inf is NaN).
        if built.stiffness.iter().any(|k| !k.is_finite()) {
            // The larger EI is the one at fault.
            let p = usize::from(spec.ei_nm2[1] > spec.ei_nm2[0]);
            return Err(ctx.err(
                format!("{f}.EI[{}]", p + 1),
                msg(format!(
                    "the beam's stiffness matrix overflows double precision with EI = [{}, {}] \
                     N m² over elements of {} m (about 12 EI/l³ each): give EI in N m² of a \
                     physical size",
                    crate::units::written(spec.ei_nm2[0]),
                    crate::units::written(spec.ei_nm2[1]),
                    crate::units::num(spec.length_m / spec.elements as f64, 3),
                )),
            ));
        }
        for c in &built.coordinates {
            if taken.contains(c) || ctx.params.contains_key(c) {
                return Err(ctx.err(
                    format!("{f}.name"),
                    msg(format!(
                        "its coordinate `{c}` is already a coordinate or parameter name"
                    )),
                ));
            }
        }
        taken.extend(built.coordinates.iter().cloned());
        out.push(built);
    }
    Ok(out)
}
