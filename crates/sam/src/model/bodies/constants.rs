//! A body in the constants form: the tilde values and derivatives of Table 1 (g̃, β̃, ω̃
//! and their derivatives in q at q = 0), checked for shape, for β̃ being a rotation, and
//! for ω̃ agreeing with β̃.

use super::check_orthonormal;
use crate::error::{Reason, Result};
use crate::input::RawBody;
use crate::jet::{BodyJet, Mat3};
use crate::model::fields::Ctx;

/// The jet of body `b` (field path `f`) at q = 0, for `n` coordinates.
pub(super) fn jet(
    ctx: &Ctx<'_>,
    b: &RawBody,
    f: &str,
    n: usize,
    inertia: &Mat3,
) -> Result<BodyJet> {
    let g = ctx.vec3(
        b.g.as_ref().ok_or_else(|| {
            ctx.err(
                format!("{f}.g"),
                Reason::Missing {
                    what: "g̃^R, 3 components",
                },
            )
        })?,
        &format!("{f}.g"),
    )?;
    let mut jet = BodyJet::zero((0..n).collect());
    jet.g = g;
    if let Some(rows) = &b.g_r {
        ctx.rows(rows, n, &format!("{f}.g_r"), "row [g1, g2, g3]")?;
        for r in 0..n {
            jet.g_r[r] = ctx.vec3(&rows[r], &format!("{f}.g_r[{}]", r + 1))?;
        }
    }
    if let Some(t) = &b.g_rs {
        ctx.rows(t, n, &format!("{f}.g_rs"), "n×3 block")?;
        for r in 0..n {
            ctx.rows(
                &t[r],
                n,
                &format!("{f}.g_rs[{}]", r + 1),
                "row [g1, g2, g3]",
            )?;
            for s in 0..n {
                jet.g_rs[r][s] = ctx.vec3(&t[r][s], &format!("{f}.g_rs[{}][{}]", r + 1, s + 1))?;
            }
        }
    }
    let is_particle = inertia.iter().all(|x| *x == 0.0);
    jet.beta = match &b.beta {
        Some(m) => ctx.mat3(m, &format!("{f}.beta"))?,
        None if is_particle => Mat3::identity(),
        None => {
            return Err(ctx.err(
                format!("{f}.beta"),
                Reason::Missing {
                    what: "β̃, 3×3; needed for a body with inertia",
                },
            ))
        }
    };
    if is_particle && jet.beta == Mat3::zeros() {
        // Table 1 sets every rotational quantity of a particle to zero.
        jet.beta = Mat3::identity();
    } else {
        check_orthonormal(ctx, &jet.beta, &format!("{f}.beta"), None)?;
    }
    if let Some(t) = &b.beta_r {
        ctx.rows(t, n, &format!("{f}.beta_r"), "3×3 matrix")?;
        for r in 0..n {
            jet.beta_r[r] = ctx.mat3(&t[r], &format!("{f}.beta_r[{}]", r + 1))?;
        }
    }
    if let Some(t) = &b.beta_rs {
        ctx.rows(t, n, &format!("{f}.beta_rs"), "list of n 3×3 matrices")?;
        for r in 0..n {
            ctx.rows(&t[r], n, &format!("{f}.beta_rs[{}]", r + 1), "3×3 matrix")?;
            for s in 0..n {
                jet.beta_rs[r][s] =
                    ctx.mat3(&t[r][s], &format!("{f}.beta_rs[{}][{}]", r + 1, s + 1))?;
            }
        }
    }
    if let Some(rows) = &b.omega_r {
        ctx.rows(rows, n, &format!("{f}.omega_r"), "row [ω1, ω2, ω3]")?;
        for r in 0..n {
            jet.omega_r[r] = ctx.vec3(&rows[r], &format!("{f}.omega_r[{}]", r + 1))?;
        }
    }
    if let Some(t) = &b.omega_rs {
        ctx.rows(t, n, &format!("{f}.omega_rs"), "n×3 block")?;
        for r in 0..n {
            ctx.rows(
                &t[r],
                n,
                &format!("{f}.omega_rs[{}]", r + 1),
                "row [ω1, ω2, ω3]",
            )?;
            for s in 0..n {
                jet.omega_rs[r][s] =
                    ctx.vec3(&t[r][s], &format!("{f}.omega_rs[{}][{}]", r + 1, s + 1))?;
            }
        }
    }
    if !is_particle {
        check_omega_consistency(ctx, &jet, f)?;
    }
    Ok(jet)
}

/// ω̃_{,r} and ω̃_{,rs} must follow from β̃: [ω_{,r}]× = β_{,r}βᵀ, [ω_{,rs}]× = β_{,rs}βᵀ + β_{,r}β_{,s}ᵀ.
fn check_omega_consistency(ctx: &Ctx<'_>, jet: &BodyJet, f: &str) -> Result<()> {
    let mut derived = jet.clone();
    derived.derive_omega();
    let n = jet.deps.len();
    let bt = jet.beta.transpose();
    for r in 0..n {
        let s = jet.beta_r[r] * bt;
        if (s + s.transpose()).amax() > 1e-9 {
            return Err(ctx.err(format!("{f}.beta_r[{}]", r + 1), Reason::BetaRateNotSkew));
        }
        if (derived.omega_r[r] - jet.omega_r[r]).amax() > 1e-9 {
            let d = derived.omega_r[r];
            return Err(ctx.err(
                format!("{f}.omega_r[{}]", r + 1),
                Reason::OmegaRInconsistent {
                    derived: [d[0], d[1], d[2]],
                },
            ));
        }
        for s2 in 0..n {
            if (derived.omega_rs[r][s2] - jet.omega_rs[r][s2]).amax() > 1e-9 {
                let d = derived.omega_rs[r][s2];
                return Err(ctx.err(
                    format!("{f}.omega_rs[{}][{}]", r + 1, s2 + 1),
                    Reason::OmegaRsInconsistent {
                        derived: [d[0], d[1], d[2]],
                    },
                ));
            }
        }
    }
    Ok(())
}
