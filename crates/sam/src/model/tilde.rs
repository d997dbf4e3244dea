//! The derived quantities at q = 0 (the paper's tilde quantities): Ĩ, h̃_r, M̃ and their
//! derivatives, Ṽ and D̃, and U of (49); the checks that need them; and the simple-spin
//! condition (23).

use super::fields::{item, Ctx};
use super::{axes, jets_at_rest, Body};
use crate::appendage::Appendage;
use crate::error::{MasslessCombination, Reason, Result};
use crate::forces::{ForceTildes, Forces};
use crate::jet::{Mat3, Vec3};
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
    bodies: &[Body],
    forces: &Forces,
    appendages: &[Appendage],
    origins: &[Origin],
    align: bool,
    names: &[String],
) -> Result<(Option<Mat3>, Tilde)> {
    let n = names.len();
    let mut tilde = Tilde::of(n, bodies, appendages, None, forces);
    // Sizes out of all physical scale (a length of 1e160 m) overflow: named as such, by the
    // body at fault where one is, before a check of the values they spoil would blame the
    // geometry.
    check_finite(ctx, &tilde, bodies, origins, n)?;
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
        // U is left out: it is NaN whenever Ĩ is singular, which the moments' test names.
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
    if d.iter().any(|&x| x <= 0.0) {
        return Err(ctx.err(
            "bodies",
            Reason::MomentsNotPositive {
                moments_kgm2: [d[0], d[1], d[2]],
            },
        ));
    }
    if d.iter().any(|&x| x <= MOMENT_RELATIVE_TOLERANCE * scale) {
        let (field, dominant, share) = dominant_body(&tilde, bodies, origins, rotation.as_ref());
        return Err(ctx.err(
            field,
            Reason::MomentsSingular {
                moments_kgm2: Box::new([d[0], d[1], d[2]]),
                ratio: d.min() / scale,
                dominant: dominant.into(),
                share,
            },
        ));
    }
    if !is_symmetric(&tilde.forces.v_rs) {
        return Err(ctx.err("forces.v_rs", Reason::HessianNotSymmetric));
    }
    if n > 0 {
        let at_fault = |r: usize| dependence(bodies, origins, rotation.as_ref(), n, r);
        check_u(ctx, &tilde.u, &tilde.mass.m, names, at_fault)?;
    }
    Ok((rotation, tilde))
}

/// Smallest central principal moment of S, relative to the largest, below which the
/// inertia counts as singular to working precision.
pub const MOMENT_RELATIVE_TOLERANCE: f64 = 1e-12;

/// Where a body of [`super::System::bodies`] was given in the file, for messages.
#[derive(Debug, Clone)]
pub(super) struct Origin {
    /// Its item, e.g. `bodies[2] (P)` or `appendages[1] (boom_a)`.
    pub item: String,
    /// The field of its position: `position`, `g`, or `length` or `root` for an
    /// appendage's point (the larger).
    pub position: &'static str,
    /// The field of its mass: `mass`, or `mass_per_length` or `tip_mass` for an
    /// appendage's point (the larger).
    pub mass: &'static str,
    /// Whether it is a mass point of an appendage (whose mass and positions follow from
    /// the appendage's length and mass per length).
    pub appendage: bool,
}

impl Origin {
    fn position_field(&self) -> String {
        format!("{}.{}", self.item, self.position)
    }

    fn inertia_field(&self) -> String {
        if self.appendage {
            self.position_field()
        } else {
            format!("{}.inertia", self.item)
        }
    }
}

/// The first non-finite sum of the bodies' contributions (Ĩ, Ĩ_{,r}, h̃_r, M̃): which, and
/// its value. U is left out: it is NaN whenever Ĩ is singular, which the test of the
/// moments names.
fn first_not_finite(t: &Tilde) -> Option<(&'static str, f64)> {
    let m = &t.mass;
    fn bad(mut it: impl Iterator<Item = f64>) -> Option<f64> {
        it.find(|x| !x.is_finite())
    }
    let candidates: [(&'static str, Option<f64>); 4] = [
        (
            "Ĩ (the inertia of S for S*)",
            bad(m.inertia.iter().copied()),
        ),
        (
            "Ĩ_{,r} (its derivatives)",
            bad(m.inertia_r.iter().flat_map(|a| a.iter().copied())),
        ),
        (
            "h̃_r (the paper's (61))",
            bad(m.h.iter().flat_map(|h| h.iter().copied())),
        ),
        ("M̃ (the paper's (55))", bad(m.m.iter().copied())),
    ];
    candidates
        .into_iter()
        .find_map(|(what, v)| v.map(|v| (what, v)))
}

/// `10^log10` written as `5.3e401` (a figure that would overflow as an `f64`).
fn power_of_ten(log10: f64) -> String {
    let e = log10.floor();
    format!("{:.1}e{e}", 10f64.powf(log10 - e))
}

/// Refuses mass properties that overflow (a position of 1e200 m makes m |g|² infinite),
/// naming the first body whose own contribution overflows, before the tests of
/// definiteness, which would only see NaN.
fn check_finite(
    ctx: &Ctx<'_>,
    tilde: &Tilde,
    bodies: &[Body],
    origins: &[Origin],
    n: usize,
) -> Result<()> {
    let Some((quantity, value)) = first_not_finite(tilde) else {
        return Ok(());
    };
    let needs = Needs {
        inertia_rs: false,
        m_s: false,
    };
    let finite = |p: &MassProperties| {
        p.inertia.iter().all(|x| x.is_finite())
            && p.inertia_r.iter().all(|a| a.iter().all(|x| x.is_finite()))
            && p.h.iter().all(|h| h.iter().all(|x| x.is_finite()))
            && p.m.iter().all(|x| x.is_finite())
    };
    for (b, origin) in bodies.iter().zip(origins) {
        let mut jet = jets_at_rest(std::slice::from_ref(b), None, n);
        let (mass_kg, inertia, _) = jet[0].clone();
        // Translational part alone: the mass at its position.
        jet[0].1 = Mat3::zeros();
        let translation = MassProperties::from_jets(n, &jet, needs);
        let (field, cause) = if !finite(&translation) {
            let j = &jet[0].2;
            let g_m = j.g.amax();
            let g_r = j.g_r.iter().map(|v| v.amax()).fold(0.0, f64::max);
            let (symbol, size, unit) = if g_m >= g_r {
                ("|g^R|", g_m, " m")
            } else {
                ("|∂g^R/∂q|", g_r, "")
            };
            let cause = format!(
                "m_R {symbol}² ≈ {} kg m² (m_R = {} kg, {symbol} = {}{unit})",
                power_of_ten(mass_kg.log10() + 2.0 * size.log10()),
                crate::units::num(mass_kg, 7),
                crate::units::written(size)
            );
            // The factor that overflows more: m_R of 1e308 kg at 2 m is the mass's fault,
            // not the position's (an appendage's was blamed on its length).
            let field = if mass_kg.log10() > 2.0 * size.log10() {
                format!("{}.{}", origin.item, origin.mass)
            } else {
                origin.position_field()
            };
            (field, cause)
        } else {
            jet[0].1 = inertia;
            if finite(&MassProperties::from_jets(n, &jet, needs)) {
                continue;
            }
            let cause = format!(
                "its inertia ({} kg m²), rotated and summed,",
                crate::units::written(inertia.amax())
            );
            (origin.inertia_field(), cause)
        };
        return Err(ctx.err(
            field,
            Reason::MassOverflow {
                quantity,
                value,
                cause: cause.into(),
            },
        ));
    }
    Err(ctx.err(
        "bodies",
        Reason::MassOverflow {
            quantity,
            value,
            cause: "the sum of the bodies' contributions".into(),
        },
    ))
}

/// The item that gives the largest share of the trace of Ĩ (each body's m_R |g^R − g*|²
/// twice plus its own moments, summed by item), its field and the share: what makes the
/// largest moments, when the smallest is negligible next to them.
fn dominant_body(
    tilde: &Tilde,
    bodies: &[Body],
    origins: &[Origin],
    rotation: Option<&Mat3>,
) -> (String, String, f64) {
    let jets = jets_at_rest(bodies, rotation, tilde.mass.n);
    let centre = tilde.mass.mass_centre_m;
    let mut shares: Vec<(&Origin, f64, f64)> = Vec::new();
    for ((m, inertia, jet), origin) in jets.iter().zip(origins) {
        let translation = 2.0 * m * (jet.g - centre).norm_squared();
        let own = inertia.trace();
        match shares.iter_mut().find(|s| s.0.item == origin.item) {
            Some(s) => {
                s.1 += translation;
                s.2 += own;
            }
            None => shares.push((origin, translation, own)),
        }
    }
    let total = tilde.mass.inertia.trace().max(f64::MIN_POSITIVE);
    let Some(&(origin, translation, own)) = shares
        .iter()
        .max_by(|a, b| (a.1 + a.2).total_cmp(&(b.1 + b.2)))
    else {
        return ("bodies".to_string(), "no body".to_string(), 0.0);
    };
    let field = if translation >= own {
        origin.position_field()
    } else {
        origin.inertia_field()
    };
    let share = ((translation + own) / total).min(1.0);
    (field, origin.item.clone(), share)
}

/// The first body whose geometry at q = 0 depends on coordinate `r` and whether only at
/// second order: (its item, true) if its first derivatives in q_r vanish but a second
/// derivative does not, (its item, false) if a first derivative does not vanish (the body
/// then moves no mass with it: a particle turned by q_r); None if none depends on q_r.
fn dependence(
    bodies: &[Body],
    origins: &[Origin],
    rotation: Option<&Mat3>,
    n: usize,
    r: usize,
) -> Option<(String, bool)> {
    let jets = jets_at_rest(bodies, rotation, n);
    let mut second = None;
    for ((_, _, jet), origin) in jets.iter().zip(origins) {
        let Some(a) = jet.deps.iter().position(|&d| d == r) else {
            continue;
        };
        let nonzero3 = |v: &Vec3| v.iter().any(|x| *x != 0.0);
        let nonzero33 = |m: &Mat3| m.iter().any(|x| *x != 0.0);
        if nonzero3(&jet.g_r[a]) || nonzero33(&jet.beta_r[a]) {
            return Some((origin.item.clone(), false));
        }
        let bends =
            (0..jet.deps.len()).any(|b| nonzero3(&jet.g_rs[a][b]) || nonzero33(&jet.beta_rs[a][b]));
        if bends && second.is_none() {
            second = Some((origin.item.clone(), true));
        }
    }
    second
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
///
/// A coordinate with M̃_rr = 0 is named with what `dependence` finds of the bodies'
/// dependence on it.
fn check_u(
    ctx: &Ctx<'_>,
    u: &DMatrix<f64>,
    m: &DMatrix<f64>,
    names: &[String],
    dependence: impl Fn(usize) -> Option<(String, bool)>,
) -> Result<()> {
    let n = names.len();
    if let Some(r) = (0..n).find(|&r| !(m[(r, r)] > 0.0 && m[(r, r)].is_finite())) {
        let (name, m_rr) = (names[r].clone(), m[(r, r)]);
        let reason = match dependence(r) {
            Some((body, second_order)) if m_rr == 0.0 => Reason::NoFirstOrderMass {
                name,
                m_rr,
                body,
                second_order,
            },
            _ => Reason::MovesNoMass { name, m_rr },
        };
        return Err(ctx.err(item("coordinates", r, &names[r]), reason));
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
    // The combination Σ c_r q_r in the coordinates' own units: the eigenvector v of D U D
    // is mass-scaled, and U (D v) = 0, so c = D v (for a mass at x + 2y, δx = 1, δy = −0.5,
    // which was printed δx = 1, δy = −1). The largest |c_r| is +1.
    let v = &d * eig.eigenvectors.column(k);
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    let involved: Vec<String> = (0..n)
        .filter(|&r| v[r].abs() > 1e-3 * big.abs())
        .map(|r| format!("{:+.3}·{}", v[r] / big, names[r]))
        .collect();
    let which: Vec<&str> = (0..n)
        .filter(|&r| v[r].abs() > 1e-3 * big.abs())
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
