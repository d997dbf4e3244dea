//! Checks an `[[appendages]]` entry as written ([`crate::input::RawAppendage`]) into a
//! [`BeamSpec`]: every number positive where it must be, vectors of three, unit
//! directions orthogonal, damping given once. Field paths are those of the file.

use super::{derived_bending, BeamSpec, Damping};
use crate::beam::MassModel;
use crate::error::{Result, SamError};
use crate::input::{RawAppendage, RawExpr};
use crate::jet::Vec3;

/// Evaluates a number or parameter expression, naming the field on failure.
pub type NumberFn<'a> = dyn Fn(&RawExpr, &str) -> Result<f64> + 'a;
/// Builds an input error from a field path and a reason.
pub type ErrFn<'a> = dyn Fn(&str, String) -> SamError + 'a;

/// Most elements accepted per appendage. The beam's own forms are band matrices (O(N)), but
/// its set-up still finds the cantilever modes by a dense eigendecomposition (O(N³) for
/// the reported frequencies and modal damping) and the tilde quantities at q = 0 are
/// dense n × n tensors: at 500 elements a lumped boom (n = 1000) loads in about a second.
pub const MAX_ELEMENTS: usize = 500;

fn vec3(raw: &[RawExpr], field: &str, number: &NumberFn<'_>, err: &ErrFn<'_>) -> Result<Vec3> {
    if raw.len() != 3 {
        return Err(err(
            field,
            format!("needs 3 components, found {}", raw.len()),
        ));
    }
    let mut v = Vec3::zeros();
    for i in 0..3 {
        v[i] = number(&raw[i], &format!("{field}[{}]", i + 1))?;
    }
    Ok(v)
}

fn unit(v: Vec3, field: &str, err: &ErrFn<'_>) -> Result<Vec3> {
    let n = v.norm();
    if n.is_nan() || n <= 1e-12 {
        return Err(err(field, "must be a nonzero vector".to_string()));
    }
    Ok(v / n)
}

fn positive(x: f64, field: &str, err: &ErrFn<'_>) -> Result<f64> {
    if x > 0.0 {
        Ok(x)
    } else {
        Err(err(field, format!("must be positive, found {x}")))
    }
}

fn count(x: f64, field: &str, err: &ErrFn<'_>) -> Result<usize> {
    if x.fract() != 0.0 || !(1.0..=1e6).contains(&x) {
        return Err(err(field, format!("must be a whole number ≥ 1, found {x}")));
    }
    Ok(x as usize)
}

/// Checks appendage `raw`; `f` is its field prefix, e.g. `appendages[1] (boom_a)`.
pub fn check(
    raw: &RawAppendage,
    f: &str,
    number: &NumberFn<'_>,
    err: &ErrFn<'_>,
) -> Result<BeamSpec> {
    if raw.kind != "beam" {
        return Err(err(
            &format!("{f}.kind"),
            format!("must be \"beam\" (the only kind), found \"{}\"", raw.kind),
        ));
    }
    let root_m = vec3(&raw.root, &format!("{f}.root"), number, err)?;
    let direction = unit(
        vec3(&raw.direction, &format!("{f}.direction"), number, err)?,
        &format!("{f}.direction"),
        err,
    )?;
    let bending = match &raw.bending {
        None => derived_bending(&direction),
        Some(rows) => {
            let field = format!("{f}.bending");
            if rows.len() != 2 {
                return Err(err(
                    &field,
                    format!("needs two directions [[..], [..]], found {}", rows.len()),
                ));
            }
            let eu = unit(
                vec3(&rows[0], &format!("{field}[0]"), number, err)?,
                &field,
                err,
            )?;
            let ew = unit(
                vec3(&rows[1], &format!("{field}[1]"), number, err)?,
                &field,
                err,
            )?;
            let worst = eu
                .dot(&direction)
                .abs()
                .max(ew.dot(&direction).abs())
                .max(eu.dot(&ew).abs());
            if worst > 1e-6 {
                return Err(err(
                    &field,
                    format!(
                        "the two bending directions must be orthogonal to `direction` and to each \
                         other (largest cosine {worst:.3e})"
                    ),
                ));
            }
            [eu, ew]
        }
    };
    let length_m = positive(
        number(&raw.length, &format!("{f}.length"))?,
        &format!("{f}.length"),
        err,
    )?;
    let mass_per_length_kg_m = positive(
        number(&raw.mass_per_length, &format!("{f}.mass_per_length"))?,
        &format!("{f}.mass_per_length"),
        err,
    )?;
    if raw.ei.len() != 2 {
        return Err(err(
            &format!("{f}.EI"),
            format!("needs two values [EI1, EI2], found {}", raw.ei.len()),
        ));
    }
    let mut ei_nm2 = [0.0; 2];
    for (i, e) in raw.ei.iter().enumerate() {
        let field = format!("{f}.EI[{}]", i + 1);
        ei_nm2[i] = positive(number(e, &field)?, &field, err)?;
    }
    let elements = match &raw.elements {
        Some(e) => count(
            number(e, &format!("{f}.elements"))?,
            &format!("{f}.elements"),
            err,
        )?,
        None => 20,
    };
    if elements > MAX_ELEMENTS {
        return Err(err(
            &format!("{f}.elements"),
            format!(
                "at most {MAX_ELEMENTS} elements per appendage (found {elements}): the set-up's \
                 cantilever modes cost O(N³) and the quantities at q = 0 are dense in n; for \
                 finer meshes keep a few modes (`modes`)"
            ),
        ));
    }
    let tip_mass_kg = match &raw.tip_mass {
        Some(e) => number(e, &format!("{f}.tip_mass"))?,
        None => 0.0,
    };
    if tip_mass_kg < 0.0 {
        return Err(err(
            &format!("{f}.tip_mass"),
            format!("must not be negative, found {tip_mass_kg}"),
        ));
    }
    let damping = match (&raw.damping_ratio, &raw.rayleigh) {
        (Some(_), Some(_)) => {
            return Err(err(
                &format!("{f}.rayleigh"),
                "give either `damping_ratio` or `rayleigh`, not both".to_string(),
            ))
        }
        (Some(z), None) => {
            let field = format!("{f}.damping_ratio");
            let z = number(z, &field)?;
            if !(0.0..1.0).contains(&z) {
                return Err(err(&field, format!("must be in [0, 1), found {z}")));
            }
            Damping::Ratio(z)
        }
        (None, Some(ab)) => {
            let field = format!("{f}.rayleigh");
            if ab.len() != 2 {
                return Err(err(
                    &field,
                    format!("needs [a, b], found {} values", ab.len()),
                ));
            }
            let a = number(&ab[0], &format!("{field}[0]"))?;
            let b = number(&ab[1], &format!("{field}[1]"))?;
            if a < 0.0 || b < 0.0 {
                return Err(err(
                    &field,
                    format!("a and b must not be negative, found [{a}, {b}]"),
                ));
            }
            Damping::Rayleigh(a, b)
        }
        (None, None) => Damping::None,
    };
    let mass_model = match raw.mass.as_deref() {
        None | Some("consistent") => MassModel::Consistent,
        Some("lumped") => MassModel::Lumped,
        Some(other) => {
            return Err(err(
                &format!("{f}.mass"),
                format!("must be \"consistent\" or \"lumped\", found \"{other}\""),
            ))
        }
    };
    let modes = match &raw.modes {
        Some(e) => Some(count(
            number(e, &format!("{f}.modes"))?,
            &format!("{f}.modes"),
            err,
        )?),
        None => None,
    };
    Ok(BeamSpec {
        name: raw.name.clone(),
        root_m,
        direction,
        bending,
        length_m,
        mass_per_length_kg_m,
        ei_nm2,
        elements,
        tip_mass_kg,
        damping,
        mass_model,
        modes,
    })
}
