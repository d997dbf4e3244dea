//! The principal axes of inertia of S for S* at q = 0: SAM requires b1, b2, b3 to be
//! principal axes; sam checks that, and on request finds the rotation of B onto them.

use super::fields::Ctx;
use crate::error::{Reason, Result};
use crate::jet::Mat3;
use nalgebra::SymmetricEigen;

/// If the products of inertia of `i` (kg m², in b-components) are not negligible: with
/// `align`, the rotation onto the principal axes (columns: the new b_i in the old b);
/// without, an error listing them and the principal axes. `None` if B is already principal.
pub(super) fn alignment(ctx: &Ctx<'_>, i: &Mat3, align: bool) -> Result<Option<Mat3>> {
    let scale = i.diagonal().abs().max().max(f64::MIN_POSITIVE);
    let off = [(0, 1), (0, 2), (1, 2)];
    let nonzero: Vec<(usize, usize, f64)> = off
        .iter()
        .filter(|&&(a, b)| i[(a, b)].abs() > 1e-9 * scale)
        .map(|&(a, b)| (a + 1, b + 1, i[(a, b)]))
        .collect();
    if nonzero.is_empty() {
        return Ok(None);
    }
    let r = principal_axes(i);
    if align {
        return Ok(Some(r));
    }
    let moments = r.transpose() * i * r;
    Err(ctx.err(
        "bodies",
        Reason::NotPrincipal {
            products: nonzero,
            axes: Box::new(std::array::from_fn(|row| {
                std::array::from_fn(|k| r[(row, k)])
            })),
            moments_kgm2: Box::new(std::array::from_fn(|k| moments[(k, k)])),
        },
    ))
}

/// Principal axes of a symmetric matrix as the columns of a rotation, ordered and signed to
/// stay as close as possible to b1, b2, b3.
fn principal_axes(i: &Mat3) -> Mat3 {
    let eig = SymmetricEigen::new(*i);
    let v = eig.eigenvectors;
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let best = perms
        .iter()
        .max_by(|a, b| {
            let score = |p: &[usize; 3]| (0..3).map(|k| v[(k, p[k])].abs()).sum::<f64>();
            score(a).total_cmp(&score(b))
        })
        .copied()
        .unwrap_or([0, 1, 2]);
    let mut r = Mat3::from_fn(|row, k| v[(row, best[k])]);
    for k in 0..3 {
        if r[(k, k)] < 0.0 {
            for row in 0..3 {
                r[(row, k)] = -r[(row, k)];
            }
        }
    }
    if r.determinant() < 0.0 {
        let k = (0..3)
            .min_by(|&a, &b| r[(a, a)].abs().total_cmp(&r[(b, b)].abs()))
            .unwrap_or(2);
        for row in 0..3 {
            r[(row, k)] = -r[(row, k)];
        }
    }
    r
}
