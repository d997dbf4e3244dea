//! Singular functions at q = 0: SAM's equations use the values and the first and second
//! derivatives of g^R, β^R, V and D_r at q = 0, so each must be finite there. A function
//! that is not (`ln(x)`, `sigma/x`, `sqrt(abs(x))`) is refused with the field, the
//! derivative and its value, instead of surfacing later as a non-symmetric Hessian or a
//! NaN eigenvalue.

use super::fields::Ctx;
use crate::error::{Reason, Result};
use crate::expr::Expr;
use crate::forces::{gradient, hessian};
use crate::jet::BodyJet;

fn refuse(ctx: &Ctx<'_>, field: &str, what: &str, value: f64) -> crate::SamError {
    ctx.err(
        field,
        Reason::SingularAtZero {
            what: what.to_string(),
            value,
        },
    )
}

/// Checks g^R, β^R and their derivatives at q = 0 (`jet`, over coordinates `names`) of the
/// body with field path `f`; `beta_field` names where β^R was given.
pub(crate) fn check_body_jet(
    ctx: &Ctx<'_>,
    f: &str,
    beta_field: &str,
    jet: &BodyJet,
    names: &[String],
) -> Result<()> {
    let q = |r: usize| names[jet.deps[r]].as_str();
    for i in 0..3 {
        let field = format!("{f}.position[{}]", i + 1);
        let what = |d: &str| format!("{d}g_{}", i + 1);
        if !jet.g[i].is_finite() {
            return Err(refuse(
                ctx,
                &field,
                &format!("the value {}", what("")),
                jet.g[i],
            ));
        }
        for r in 0..jet.deps.len() {
            let v = jet.g_r[r][i];
            if !v.is_finite() {
                return Err(refuse(ctx, &field, &what(&format!("∂/∂{} of ", q(r))), v));
            }
            for s in 0..jet.deps.len() {
                let v = jet.g_rs[r][s][i];
                if !v.is_finite() {
                    let d = format!("∂²/∂{}∂{} of ", q(r), q(s));
                    return Err(refuse(ctx, &field, &what(&d), v));
                }
            }
        }
    }
    let field = format!("{f}.{beta_field}");
    if let Some(v) = jet.beta.iter().find(|x| !x.is_finite()) {
        return Err(refuse(ctx, &field, "the value of β", *v));
    }
    for r in 0..jet.deps.len() {
        if let Some(v) = jet.beta_r[r].iter().find(|x| !x.is_finite()) {
            return Err(refuse(ctx, &field, &format!("∂β/∂{}", q(r)), *v));
        }
        for s in 0..jet.deps.len() {
            if let Some(v) = jet.beta_rs[r][s].iter().find(|x| !x.is_finite()) {
                return Err(refuse(ctx, &field, &format!("∂²β/∂{}∂{}", q(r), q(s)), *v));
            }
        }
    }
    Ok(())
}

/// Refuses a kink of `e` (over the variables `vars`, all zero at `point`) where sam needs
/// its derivatives up to `order` in the first `slots` variables: a kinked `abs` whose
/// argument is 0 at q = 0 (docs/input.md, "Kinks").
pub(crate) fn check_kinks(
    ctx: &Ctx<'_>,
    field: &str,
    e: &Expr,
    vars: &[String],
    slots: usize,
    order: usize,
    point: &'static str,
) -> Result<()> {
    let slot_list: Vec<usize> = (0..slots).collect();
    match e.kink(&vec![0.0; vars.len()], &slot_list, vars, order) {
        None => Ok(()),
        Some(kink) => Err(ctx.err(
            field,
            Reason::KinkAtZero {
                kink: Box::new(kink),
                point,
                needs: order,
            },
        )),
    }
}

/// Checks V (over q) or D_r (over q and q̇: `rate_vars`) at q = q̇ = 0: value, gradient
/// and, for V, the Hessian.
pub(crate) fn check_function(
    ctx: &Ctx<'_>,
    field: &str,
    symbol: &str,
    e: &Expr,
    rate_vars: &[String],
    second: bool,
) -> Result<()> {
    let n = rate_vars.len() / 2;
    let zero = vec![0.0; 2 * n];
    let v: f64 = e.eval(&zero);
    if !v.is_finite() {
        return Err(refuse(ctx, field, &format!("the value of {symbol}"), v));
    }
    let vars = if second { n } else { 2 * n };
    let g = gradient(e, &zero, vars, 0);
    if let Some(r) = (0..vars).find(|&r| !g[r].is_finite()) {
        let what = format!("∂{symbol}/∂{}", rate_vars[r]);
        return Err(refuse(ctx, field, &what, g[r]));
    }
    if second {
        let h = hessian(e, &zero, n);
        for r in 0..n {
            for s in 0..n {
                if !h[(r, s)].is_finite() {
                    let what = format!("∂²{symbol}/∂{}∂{}", rate_vars[r], rate_vars[s]);
                    return Err(refuse(ctx, field, &what, h[(r, s)]));
                }
            }
        }
    }
    // V needs its second derivatives in q at q = 0 (Ṽ_,rs), D_r its first in q and q̇.
    match second {
        true => check_kinks(ctx, field, e, rate_vars, vars, 2, "q = 0"),
        false => check_kinks(ctx, field, e, rate_vars, vars, 1, "q = q̇ = 0"),
    }
}
