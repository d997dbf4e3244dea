//! Checking one body R: its mass, its inertia I^{R/R*}, and its geometry in whichever form
//! the file uses ([`functions`]: g^R(q) and β^R(q) as expressions; [`constants`]: the
//! tilde values and derivatives of Table 1).

mod constants;
mod functions;

use super::fields::Ctx;
use super::{Body, Geometry};
use crate::error::Result;
use crate::input::{Form, RawBody};
use crate::jet::Mat3;
use nalgebra::SymmetricEigen;

/// Checks body `k` of the file, whose coordinates are `names`.
pub(crate) fn check_body(
    ctx: &Ctx<'_>,
    form: Form,
    b: &RawBody,
    k: usize,
    names: &[String],
) -> Result<Body> {
    let f = format!("bodies[{k}] ({})", b.name);
    let mass = ctx.number(&b.mass, &format!("{f}.mass"))?;
    if mass <= 0.0 {
        return Err(ctx.err(
            format!("{f}.mass"),
            format!("must be positive, found {mass}"),
        ));
    }
    let inertia = inertia_of(ctx, b, &f)?;
    let constants_fields = [
        ("g", b.g.is_some()),
        ("g_r", b.g_r.is_some()),
        ("g_rs", b.g_rs.is_some()),
        ("beta", b.beta.is_some()),
        ("beta_r", b.beta_r.is_some()),
        ("beta_rs", b.beta_rs.is_some()),
        ("omega_r", b.omega_r.is_some()),
        ("omega_rs", b.omega_rs.is_some()),
    ];
    let function_fields = [
        ("position", b.position.is_some()),
        ("rotations", b.rotations.is_some()),
        ("orientation_matrix", b.orientation_matrix.is_some()),
    ];
    let (other_form, this_form) = match form {
        Form::Functions => (&constants_fields[..], "functions"),
        Form::Constants => (&function_fields[..], "constants"),
    };
    if let Some((name, _)) = other_form.iter().find(|x| x.1) {
        let other = if this_form == "functions" {
            "constants"
        } else {
            "functions"
        };
        return Err(ctx.err(
            format!("{f}.{name}"),
            format!("belongs to the {other} form; this file says form = \"{this_form}\""),
        ));
    }
    let geometry = match form {
        Form::Functions => Geometry::Functions(functions::geometry(ctx, b, &f, names)?),
        Form::Constants => Geometry::Constants(constants::jet(ctx, b, &f, names.len(), &inertia)?),
    };
    Ok(Body {
        name: b.name.clone(),
        mass_kg: mass,
        inertia_kgm2: inertia,
        geometry,
    })
}

/// I^{R/R*} from `inertia` (principal moments) or `inertia_matrix`; zero for a particle.
/// The moments must be those of a physical body (non-negative, triangle inequalities).
fn inertia_of(ctx: &Ctx<'_>, b: &RawBody, f: &str) -> Result<Mat3> {
    let i = match (&b.inertia, &b.inertia_matrix) {
        (Some(_), Some(_)) => {
            return Err(ctx.err(
                format!("{f}.inertia"),
                "give either `inertia` (principal moments) or `inertia_matrix`, not both",
            ))
        }
        (Some(d), None) => Mat3::from_diagonal(&ctx.vec3(d, &format!("{f}.inertia"))?),
        (None, Some(m)) => {
            let m = ctx.mat3(m, &format!("{f}.inertia_matrix"))?;
            if (m - m.transpose()).amax() > 1e-12 * m.amax() {
                return Err(ctx.err(format!("{f}.inertia_matrix"), "must be symmetric"));
            }
            m
        }
        (None, None) => Mat3::zeros(),
    };
    let eig = SymmetricEigen::new(i).eigenvalues;
    let tol = 1e-12 * i.amax();
    let (a, b2, c) = (eig[0], eig[1], eig[2]);
    if eig.iter().any(|&x| x < -tol) || a + b2 < c - tol || b2 + c < a - tol || a + c < b2 - tol {
        return Err(ctx.err(
            format!("{f}.inertia"),
            format!(
                "principal moments {a:.6e}, {b2:.6e}, {c:.6e} kg m² are not those of a physical body \
                 (each must be ≥ 0 and no larger than the sum of the other two)"
            ),
        ));
    }
    Ok(i)
}

/// β must be a proper rotation; `at` says where it was evaluated (empty at q = 0).
fn check_orthonormal(ctx: &Ctx<'_>, m: &Mat3, field: &str, at: &str) -> Result<()> {
    let dev = (m * m.transpose() - Mat3::identity()).amax();
    if dev > 1e-9 || m.determinant() < 0.0 {
        return Err(ctx.err(
            field,
            format!(
                "β must be a proper rotation (orthonormal, determinant +1){at}; β βᵀ differs from \
                 the identity by {dev:.3e} and det β = {:.6}",
                m.determinant()
            ),
        ));
    }
    Ok(())
}
