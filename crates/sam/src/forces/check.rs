//! Checking the internal forces of the input: V(q) and each D_r(q, q̇) (functions form),
//! with D_r(q, 0) = 0 (the paper's (3)), or their tilde derivatives (constants form).

use super::{gradient, ForceTildes, Forces};
use crate::error::{Reason, Result};
use crate::expr::Expr;
use crate::input::{Form, RawExpr, RawSystem};
use crate::model::fields::{item, sample_configurations, Ctx};
use crate::model::finite::check_function;
use nalgebra::{DMatrix, DVector};

/// Reads and checks the forces of `raw`; `names` are the coordinates, `rate_vars` the
/// coordinates followed by their rates (`x`, …, `x_dot`, …).
pub(crate) fn check_forces(
    ctx: &Ctx<'_>,
    raw: &RawSystem,
    names: &[String],
    rate_vars: &[String],
) -> Result<Forces> {
    match raw.form {
        Form::Functions => functions(ctx, raw, names.len(), rate_vars),
        Form::Constants => constants(ctx, raw, names.len()),
    }
}

fn functions(ctx: &Ctx<'_>, raw: &RawSystem, n: usize, rate_vars: &[String]) -> Result<Forces> {
    let fr = &raw.forces;
    for (field, present) in [
        ("v_r", fr.v_r.is_some()),
        ("v_rs", fr.v_rs.is_some()),
        ("d_rs", fr.d_rs.is_some()),
        ("d_rsdot", fr.d_rsdot.is_some()),
    ] {
        if present {
            return Err(ctx.err(
                format!("forces.{field}"),
                Reason::OtherForm {
                    belongs_to: Form::Constants,
                    instead: "give `potential` and each coordinate's `dissipation`",
                },
            ));
        }
    }
    let potential = match &fr.potential {
        Some(p) => {
            let e = ctx.expr(p, rate_vars, "forces.potential")?;
            if e.vars_used().iter().any(|&i| i >= n) {
                return Err(ctx.err("forces.potential", Reason::PotentialDependsOnRates));
            }
            check_function(ctx, "forces.potential", "V", &e, rate_vars, true)?;
            e
        }
        None => Expr::constant(0.0),
    };
    let mut dissipation = Vec::with_capacity(n);
    for (r, c) in raw.coordinates.iter().enumerate() {
        let field = format!("{}.dissipation", item("coordinates", r, &c.name));
        let e = match &c.dissipation {
            Some(d) => ctx.expr(d, rate_vars, &field)?,
            None => Expr::constant(0.0),
        };
        check_function(ctx, &field, &format!("D_{}", r + 1), &e, rate_vars, false)?;
        // (3): D_r(q, 0) = 0.
        let scale = gradient(&e, &vec![0.0; 2 * n], n, n)
            .iter()
            .fold(1.0_f64, |m, x| m.max(x.abs()));
        for (label, q) in sample_configurations(n) {
            let mut x = q.clone();
            x.extend(std::iter::repeat_n(0.0, n));
            let v: f64 = e.eval(&x);
            if !v.is_finite() || v.abs() > 1e-12 * scale {
                return Err(ctx.err(
                    field,
                    Reason::DissipationAtRest {
                        value: v,
                        at: label,
                    },
                ));
            }
        }
        dissipation.push(e);
    }
    Ok(Forces::Functions {
        potential,
        dissipation,
        quadratic: Vec::new(),
    })
}

fn constants(ctx: &Ctx<'_>, raw: &RawSystem, n: usize) -> Result<Forces> {
    let fr = &raw.forces;
    if fr.potential.is_some() {
        return Err(ctx.err(
            "forces.potential",
            Reason::OtherForm {
                belongs_to: Form::Functions,
                instead: "give v_r and v_rs",
            },
        ));
    }
    if let Some((r, c)) = raw
        .coordinates
        .iter()
        .enumerate()
        .find(|(_, c)| c.dissipation.is_some())
    {
        return Err(ctx.err(
            format!("{}.dissipation", item("coordinates", r, &c.name)),
            Reason::OtherForm {
                belongs_to: Form::Functions,
                instead: "give forces.d_rs and forces.d_rsdot",
            },
        ));
    }
    let vec = |raw: &Option<Vec<RawExpr>>, field: &str| -> Result<DVector<f64>> {
        let mut v = DVector::zeros(n);
        if let Some(rows) = raw {
            ctx.rows(rows, n, field, "value")?;
            for r in 0..n {
                v[r] = ctx.number(&rows[r], &format!("{field}[{}]", r + 1))?;
            }
        }
        Ok(v)
    };
    let mat = |raw: &Option<Vec<Vec<RawExpr>>>, field: &str| -> Result<DMatrix<f64>> {
        let mut m = DMatrix::zeros(n, n);
        if let Some(rows) = raw {
            ctx.rows(rows, n, field, "row")?;
            for r in 0..n {
                ctx.rows(&rows[r], n, &format!("{field}[{}]", r + 1), "value")?;
                for s in 0..n {
                    m[(r, s)] =
                        ctx.number(&rows[r][s], &format!("{field}[{}][{}]", r + 1, s + 1))?;
                }
            }
        }
        Ok(m)
    };
    Ok(Forces::Constants(ForceTildes {
        v_r: vec(&fr.v_r, "forces.v_r")?,
        v_rs: mat(&fr.v_rs, "forces.v_rs")?,
        d_rs: mat(&fr.d_rs, "forces.d_rs")?,
        d_rsdot: mat(&fr.d_rsdot, "forces.d_rsdot")?,
    }))
}
