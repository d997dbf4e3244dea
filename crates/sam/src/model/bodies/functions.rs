//! A body in the functions form: g^R(q) and β^R(q) as expressions over the coordinates,
//! checked to be finite and (for a matrix) a rotation at q = 0 and nearby.

use super::check_orthonormal;
use crate::error::{Reason, Result};
use crate::expr::Expr;
use crate::input::RawBody;
use crate::jet::{FunctionGeometry, Mat3, Orientation};
use crate::model::fields::{index, sample_configurations, Ctx};
use std::collections::BTreeSet;

/// The geometry of body `b` (field path `f`) over the coordinates `names`.
pub(super) fn geometry(
    ctx: &Ctx<'_>,
    b: &RawBody,
    f: &str,
    names: &[String],
) -> Result<FunctionGeometry> {
    let n = names.len();
    let field = format!("{f}.position");
    let pos = b.position.as_ref().ok_or_else(|| {
        ctx.err(
            &field,
            Reason::Missing {
                what: "g^R(q), 3 components",
            },
        )
    })?;
    if pos.len() != 3 {
        return Err(ctx.err(
            field,
            Reason::WrongLength {
                expected: 3,
                found: pos.len(),
            },
        ));
    }
    let mut position = Vec::with_capacity(3);
    for (i, p) in pos.iter().enumerate() {
        position.push(smooth_expr(ctx, p, names, &index(&field, i))?);
    }
    let orientation = orientation(ctx, b, f, names)?;
    let mut deps = BTreeSet::new();
    for e in &position {
        deps.extend(e.vars_used());
    }
    match &orientation {
        Orientation::Fixed => {}
        Orientation::Rotations(seq) => seq.iter().for_each(|(_, e)| deps.extend(e.vars_used())),
        Orientation::Matrix(m) => m.iter().flatten().for_each(|e| deps.extend(e.vars_used())),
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
            check_orthonormal(ctx, &m, &format!("{f}.orientation_matrix"), label)?;
        }
    }
    let beta_field = match geom.orientation {
        Orientation::Matrix(_) => "orientation_matrix",
        _ => "rotations",
    };
    crate::model::finite::check_body_jet(ctx, f, beta_field, &geom.jet(&vec![0.0; n]), names)?;
    for (label, q) in sample_configurations(n) {
        let jet = geom.jet(&q);
        let bad = jet.g.iter().chain(jet.beta.iter()).any(|x| !x.is_finite());
        if bad {
            return Err(ctx.err(field, Reason::NotFiniteAt { at: label }));
        }
    }
    Ok(geom)
}

/// An expression of the geometry over the coordinates `names`, refused if it has a kink at
/// q = 0: the model needs its first and second derivatives there (Table 1's g̃_{,rs} and
/// β̃_{,rs}).
fn smooth_expr(
    ctx: &Ctx<'_>,
    raw: &crate::input::RawExpr,
    names: &[String],
    field: &str,
) -> Result<Expr> {
    let e = ctx.expr(raw, names, field)?;
    crate::model::finite::check_kinks(ctx, field, &e, names, names.len(), 2, "q = 0")?;
    Ok(e)
}

/// β^R(q): fixed, a sequence of body-fixed rotations, or a matrix of expressions.
fn orientation(ctx: &Ctx<'_>, b: &RawBody, f: &str, names: &[String]) -> Result<Orientation> {
    Ok(match (&b.rotations, &b.orientation_matrix) {
        (Some(_), Some(_)) => {
            return Err(ctx.err(
                format!("{f}.rotations"),
                Reason::BothGiven {
                    first: "`rotations`",
                    second: "`orientation_matrix`",
                },
            ))
        }
        (Some(seq), None) => {
            let mut out = Vec::with_capacity(seq.len());
            for (j, rot) in seq.iter().enumerate() {
                let at = index(&format!("{f}.rotations"), j);
                if !(1..=3).contains(&rot.axis) {
                    return Err(ctx.err(format!("{at}.axis"), Reason::NotAnAxis { axis: rot.axis }));
                }
                let angle = smooth_expr(ctx, &rot.angle, names, &format!("{at}.angle"))?;
                out.push((rot.axis as usize - 1, angle));
            }
            Orientation::Rotations(out)
        }
        (None, Some(m)) => {
            if m.len() != 3 || m.iter().any(|row| row.len() != 3) {
                return Err(ctx.err(format!("{f}.orientation_matrix"), Reason::NotThreeByThree));
            }
            let mut rows: Vec<[Expr; 3]> = Vec::with_capacity(3);
            for (i, row) in m.iter().enumerate() {
                let at = index(&format!("{f}.orientation_matrix"), i);
                let e = |j: usize| smooth_expr(ctx, &row[j], names, &index(&at, j));
                rows.push([e(0)?, e(1)?, e(2)?]);
            }
            let arr: [[Expr; 3]; 3] = [rows[0].clone(), rows[1].clone(), rows[2].clone()];
            Orientation::Matrix(Box::new(arr))
        }
        (None, None) => Orientation::Fixed,
    })
}
