//! Checking one body R: its mass, its inertia I^{R/R*}, and its geometry in whichever form
//! the file uses ([`functions`]: g^R(q) and β^R(q) as expressions; [`constants`]: the
//! tilde values and derivatives of Table 1).

mod constants;
mod functions;

use super::fields::{item, Ctx};
use super::{Body, Geometry};
use crate::error::{Reason, Result};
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
    let f = item("bodies", k, &b.name);
    let mass = ctx.number(&b.mass, &format!("{f}.mass"))?;
    if mass <= 0.0 {
        return Err(ctx.err(format!("{f}.mass"), Reason::NotPositive { value: mass }));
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
    let (other_form, belongs_to, instead) = match form {
        Form::Functions => (
            &constants_fields[..],
            Form::Constants,
            "this file says form = \"functions\"",
        ),
        Form::Constants => (
            &function_fields[..],
            Form::Functions,
            "this file says form = \"constants\"",
        ),
    };
    if let Some((name, _)) = other_form.iter().find(|x| x.1) {
        return Err(ctx.err(
            format!("{f}.{name}"),
            Reason::OtherForm {
                belongs_to,
                instead,
            },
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
                Reason::BothGiven {
                    first: "`inertia` (principal moments)",
                    second: "`inertia_matrix`",
                },
            ))
        }
        (Some(d), None) => Mat3::from_diagonal(&ctx.vec3(d, &format!("{f}.inertia"))?),
        (None, Some(m)) => {
            let m = ctx.mat3(m, &format!("{f}.inertia_matrix"))?;
            if (m - m.transpose()).amax() > 1e-12 * m.amax() {
                return Err(ctx.err(format!("{f}.inertia_matrix"), Reason::NotSymmetric));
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
            Reason::NotPhysicalInertia {
                moments_kgm2: [a, b2, c],
            },
        ));
    }
    Ok(i)
}

/// β must be a proper rotation; `at` says where it was evaluated (`None`: q = 0).
fn check_orthonormal(ctx: &Ctx<'_>, m: &Mat3, field: &str, at: Option<Vec<f64>>) -> Result<()> {
    let dev = (m * m.transpose() - Mat3::identity()).amax();
    if dev > 1e-9 || m.determinant() < 0.0 {
        return Err(ctx.err(
            field,
            Reason::NotRotation {
                deviation: dev,
                determinant: m.determinant(),
                at,
            },
        ));
    }
    Ok(())
}
