//! The derived quantities at q = 0 (the paper's tilde quantities): Ĩ, h̃_r, M̃ and their
//! derivatives, Ṽ and D̃, and U of (49); the checks that need them; and the simple-spin
//! condition (23).

use super::fields::{item, Ctx};
use super::{axes, jets_at_rest, Body};
use crate::appendage::Appendage;
use crate::error::{MasslessCombination, Reason, Result};
use crate::forces::{ForceTildes, Forces};
use crate::jet::Mat3;
use crate::mass::{MassProperties, Needs};
use nalgebra::{DMatrix, SymmetricEigen};
use std::fmt;

/// Derived quantities at q = 0, computed once at load.
#[derive(Debug, Clone)]
pub struct Tilde {
    /// Mass properties of S at q = 0, with I_{,rs}.
    pub mass: MassProperties,
    /// Ṽ and D̃ derivatives.
    pub forces: ForceTildes,
    /// U = M̃ − h̃_u·Ĩ⁻¹h̃_r, (49).
    pub u: DMatrix<f64>,
}

impl Tilde {
    /// The quantities at q = 0 of `bodies` (in B rotated by `rotation`, if given), unchecked.
    /// The appendages' mass points are among `bodies`; their foreshortening is added from
    /// their beams' forms ([`MassProperties::add_beam_foreshortening`]).
    pub(super) fn of(
        n: usize,
        bodies: &[Body],
        appendages: &[Appendage],
        rotation: Option<&Mat3>,
        forces: &Forces,
    ) -> Tilde {
        let needs = Needs {
            inertia_rs: true,
            m_s: false,
        };
        let mut mass = MassProperties::from_jets(n, &jets_at_rest(bodies, rotation, n), needs);
        mass.add_beam_foreshortening(appendages, rotation);
        // Ĩ is diagonal (principal axes): Ĩ⁻¹ = diag(1/I_1, 1/I_2, 1/I_3).
        let i_inv = Mat3::from_diagonal(&mass.inertia.diagonal().map(|x| 1.0 / x));
        let u = mass.u_matrix(&i_inv); // (49)
        Tilde {
            mass,
            forces: forces.tildes(n),
            u,
        }
    }

    /// Whether S can spin steadily about b1 with q ≡ 0, (23): −½ Ω² b1·Ĩ_{,u}·b1 + Ṽ_{,u} = 0
    /// for every u.
    pub fn simple_spin(&self) -> SimpleSpin {
        self.simple_spin_about(0)
    }

    /// The paper's (23) generalised from b1 to the axis b_k (k = 0, 1, 2):
    /// −½ Ω² b_k·Ĩ_{,u}·b_k + Ṽ_{,u} = 0 for every u. The rates Ω at which it holds.
    pub fn simple_spin_about(&self, k: usize) -> SimpleSpin {
        let m = &self.mass;
        let n = m.n;
        let akk: Vec<f64> = (0..n).map(|u| m.inertia_r[u][(k, k)]).collect();
        let v = &self.forces.v_r;
        let scale = m.inertia.diagonal().max();
        let tiny = |x: f64, sc: f64| x.abs() <= 1e-12 * sc.max(1.0);
        if (0..n).all(|u| tiny(akk[u], scale) && tiny(v[u], 1.0)) {
            return SimpleSpin::AnyRate;
        }
        // Ω² = 2 Ṽ_{,u} / (b_k·Ĩ_{,u}·b_k) must be the same positive number for all u.
        let mut omega_sq: Option<f64> = None;
        let mut ok = true;
        for u in 0..n {
            if tiny(akk[u], scale) {
                ok &= tiny(v[u], 1.0);
                continue;
            }
            let w2 = 2.0 * v[u] / akk[u]; // (23)
            match omega_sq {
                None => omega_sq = Some(w2),
                Some(x) => ok &= (x - w2).abs() <= 1e-9 * x.abs().max(1e-300),
            }
        }
        match omega_sq {
            Some(w2) if ok && w2 > 0.0 => SimpleSpin::OnlyAt {
                omega_rad_s: w2.sqrt(),
            },
            _ => SimpleSpin::Never,
        }
    }

    /// The coordinates for which (23) about b_k fails at the rate `omega_rad_s`, each with
    /// its two sides; empty if the spin exists at that rate.
    pub fn spin_imbalances(&self, k: usize, omega_rad_s: f64) -> Vec<SpinImbalance> {
        let w2 = omega_rad_s * omega_rad_s;
        (0..self.mass.n)
            .filter_map(|u| {
                let a = &self.mass.inertia_r[u];
                let v_u = self.forces.v_r[u];
                let centrifugal = 0.5 * w2 * a[(k, k)];
                let scale = 0.5 * w2 * a.amax() + v_u.abs();
                // (23), with the sign of the paper times −1
                ((centrifugal - v_u).abs() > 1e-9 * scale).then_some(SpinImbalance {
                    coordinate: u,
                    centrifugal,
                    v_u,
                })
            })
            .collect()
    }
}

/// A coordinate whose equation (23) fails at a spin rate: its two sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinImbalance {
    /// The coordinate u (0-based).
    pub coordinate: usize,
    /// ½ Ω² b_k·Ĩ_{,u}·b_k.
    pub centrifugal: f64,
    /// Ṽ_{,u}.
    pub v_u: f64,
}

/// The answer of the simple-spin condition (23) about an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SimpleSpin {
    /// b1·Ĩ_{,u}·b1 = 0 and Ṽ_{,u} = 0 for every u: a simple spin at any rate.
    AnyRate,
    /// Only at this spin rate Ω, rad/s.
    OnlyAt {
        /// Ω, rad/s.
        omega_rad_s: f64,
    },
    /// (23) holds for no spin rate.
    Never,
}

impl fmt::Display for SimpleSpin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimpleSpin::AnyRate => write!(
                f,
                "exists for every spin rate (b1·I~_,u·b1 = 0 and V~_,u = 0 for every u)"
            ),
            SimpleSpin::OnlyAt { omega_rad_s } => {
                write!(
                    f,
                    "exists only at the spin rate {} rad/s",
                    crate::units::num(*omega_rad_s, 7)
                )
            }
            SimpleSpin::Never => write!(f, "does not exist: (23) cannot hold for any spin rate"),
        }
    }
}

/// Computes the tilde quantities and runs the checks that need them; returns the rotation
/// of B onto the principal axes, if `align` asked for one and it was needed.
pub(super) fn derive(
    ctx: &Ctx<'_>,
    n: usize,
    bodies: &[Body],
    forces: &Forces,
    appendages: &[Appendage],
    align: bool,
    names: &[String],
) -> Result<(Option<Mat3>, Tilde)> {
    let mut tilde = Tilde::of(n, bodies, appendages, None, forces);
    // Sizes out of all physical scale (a length of 1e160 m) overflow: named as such, before
    // a check of the values they spoil would blame the geometry.
    let m = &tilde.mass;
    let overflowed = [
        (
            "the mass centre S* of S",
            m.mass_centre_m.iter().all(|x| x.is_finite()),
        ),
        (
            "the central inertia Ĩ of S",
            m.inertia.iter().all(|x| x.is_finite()),
        ),
        (
            "the coupling h̃_r of the coordinates with the rotation",
            m.h.iter().flat_map(|h| h.iter()).all(|x| x.is_finite()),
        ),
        (
            "the coordinates' mass matrix M̃",
            m.m.iter().all(|x| x.is_finite()),
        ),
        ("U = M̃ − h̃·Ĩ⁻¹h̃", tilde.u.iter().all(|x| x.is_finite())),
    ];
    if let Some((quantity, _)) = overflowed.iter().find(|(_, finite)| !finite) {
        return Err(ctx.err("bodies", Reason::NotFiniteAtRest { quantity }));
    }
    let scale = tilde
        .mass
        .inertia
        .diagonal()
        .abs()
        .max()
        .max(f64::MIN_POSITIVE);
    let rotation = axes::alignment(ctx, &tilde.mass.inertia, align)?;
    if rotation.is_some() {
        tilde = Tilde::of(n, bodies, appendages, rotation.as_ref(), forces);
    }
    let d = tilde.mass.inertia.diagonal();
    if d.iter().any(|&x| x <= 1e-12 * scale) {
        return Err(ctx.err(
            "bodies",
            Reason::MomentsNotPositive {
                moments_kgm2: [d[0], d[1], d[2]],
            },
        ));
    }
    if !is_symmetric(&tilde.forces.v_rs) {
        return Err(ctx.err("forces.v_rs", Reason::HessianNotSymmetric));
    }
    if n > 0 {
        check_u(ctx, &tilde.u, &tilde.mass.m, names)?;
    }
    Ok((rotation, tilde))
}

/// Smallest eigenvalue of U, relative to the coordinates' own masses, below which U counts
/// as singular (a coordinate, or a combination of them, moves no independent mass).
pub const U_RELATIVE_TOLERANCE: f64 = 1e-9;

/// U of (49) must be positive definite, tested without units: with D = diag(M̃_rr), the
/// eigenvalues of D^(-1/2) U D^(-1/2) lie in (0, 1] for a usable system, and one below
/// [`U_RELATIVE_TOLERANCE`] = τ means the combination of coordinates along its eigenvector
/// moves no mass of its own (it only turns S, or moves what another coordinate moves).
///
/// The test is a Cholesky factorization of D^(-1/2) U D^(-1/2) − τ E, which exists exactly
/// when every eigenvalue exceeds τ (Sylvester's law of inertia): O(n³/3), no
/// eigendecomposition. Only when it fails are the eigenvalues formed, to name the
/// combination.
fn check_u(ctx: &Ctx<'_>, u: &DMatrix<f64>, m: &DMatrix<f64>, names: &[String]) -> Result<()> {
    let n = names.len();
    if let Some(r) = (0..n).find(|&r| !(m[(r, r)] > 0.0 && m[(r, r)].is_finite())) {
        return Err(ctx.err(
            item("coordinates", r, &names[r]),
            Reason::MovesNoMass {
                name: names[r].clone(),
                m_rr: m[(r, r)],
            },
        ));
    }
    let d = DMatrix::from_fn(
        n,
        n,
        |r, s| if r == s { 1.0 / m[(r, r)].sqrt() } else { 0.0 },
    );
    let scaled = &d * u * &d;
    let shifted = &scaled - DMatrix::identity(n, n) * U_RELATIVE_TOLERANCE;
    if shifted.iter().all(|x| x.is_finite()) && shifted.cholesky().is_some() {
        return Ok(());
    }
    let eig = SymmetricEigen::new(scaled);
    let (k, &lambda) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &1.0));
    if lambda >= U_RELATIVE_TOLERANCE && lambda.is_finite() {
        return Ok(());
    }
    // The combination along the eigenvector, in the coordinates' own units.
    let v = eig.eigenvectors.column(k);
    let big = v.amax();
    let involved: Vec<String> = (0..n)
        .filter(|&r| v[r].abs() > 1e-3 * big)
        .map(|r| format!("{:+.3}·{}", v[r] / big, names[r]))
        .collect();
    let which: Vec<&str> = (0..n)
        .filter(|&r| v[r].abs() > 1e-3 * big)
        .map(|r| names[r].as_str())
        .collect();
    Err(ctx.err(
        "coordinates",
        Reason::NoIndependentMass(Box::new(MasslessCombination {
            names: which.iter().map(|s| s.to_string()).collect(),
            combination: involved.join(" "),
            relative_eigenvalue: lambda,
        })),
    ))
}

fn is_symmetric(m: &DMatrix<f64>) -> bool {
    let scale = m.amax().max(f64::MIN_POSITIVE);
    (m - m.transpose()).amax() <= 1e-9 * scale
}
