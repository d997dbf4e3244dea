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
    let vec3 = |raw: &Vec<_>, path: &str| ctx.vec3(raw, path);
    let mat3 = |raw: &Vec<_>, path: &str| ctx.mat3(raw, path);
    let row = "row [g1, g2, g3]";
    if let Some(rows) = &b.g_r {
        jet.g_r = per_coordinate(ctx, rows, n, &format!("{f}.g_r"), row, vec3)?;
    }
    if let Some(t) = &b.g_rs {
        jet.g_rs = block(ctx, t, n, &format!("{f}.g_rs"), ["n×3 block", row], vec3)?;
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
    let matrix = "3×3 matrix";
    if let Some(t) = &b.beta_r {
        jet.beta_r = per_coordinate(ctx, t, n, &format!("{f}.beta_r"), matrix, mat3)?;
    }
    if let Some(t) = &b.beta_rs {
        let what = ["list of n 3×3 matrices", matrix];
        jet.beta_rs = block(ctx, t, n, &format!("{f}.beta_rs"), what, mat3)?;
    }
    let row = "row [ω1, ω2, ω3]";
    if let Some(rows) = &b.omega_r {
        jet.omega_r = per_coordinate(ctx, rows, n, &format!("{f}.omega_r"), row, vec3)?;
    }
    if let Some(t) = &b.omega_rs {
        jet.omega_rs = block(
            ctx,
            t,
            n,
            &format!("{f}.omega_rs"),
            ["n×3 block", row],
            vec3,
        )?;
    }
    if !is_particle {
        check_omega_consistency(ctx, &jet, f)?;
    }
    Ok(jet)
}

/// One item per coordinate at `path` (`what` each is, for the message), each read by
/// `read` with its 1-based path `path[r]`.
fn per_coordinate<R, T>(
    ctx: &Ctx<'_>,
    raw: &[R],
    n: usize,
    path: &str,
    what: &'static str,
    read: impl Fn(&R, &str) -> Result<T>,
) -> Result<Vec<T>> {
    ctx.rows(raw, n, path, what)?;
    raw.iter()
        .enumerate()
        .map(|(r, item)| read(item, &format!("{path}[{}]", r + 1)))
        .collect()
}

/// An n×n block of items at `path` (`what`: the block's and each row's description),
/// each read by `read` with its 1-based path `path[r][s]`.
fn block<R, T>(
    ctx: &Ctx<'_>,
    raw: &[Vec<R>],
    n: usize,
    path: &str,
    what: [&'static str; 2],
    read: impl Fn(&R, &str) -> Result<T> + Copy,
) -> Result<Vec<Vec<T>>> {
    per_coordinate(ctx, raw, n, path, what[0], |row, row_path| {
        per_coordinate(ctx, row, n, row_path, what[1], read)
    })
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
