//! The initial values against the model's reach, checked once the tilde quantities are
//! known: q(0) must lie where the linear model means something, and ω(0), q̇(0) must give
//! an angular momentum and a kinetic energy that double precision can hold.
//!
//! The linear model (Roth & Kane 1976, (46)) expands the inertia about q = 0 to first
//! order, Ĩ + A_r q_r with A_r = Ĩ_{,r}, and inverts it to first order,
//! ω = ω⁰ − Ĩ⁻¹ A_r ω⁰ q_r − …; it holds while |A_r q_r| ≪ |Ĩ| (`crate::linear`, "Limits").
//! The test is the largest |eigenvalue| ρ of Ĩ^(-1/2) (A_r q_r(0)) Ĩ^(-1/2): from ρ ≥ 1
//! on, the first-order term is as large as Ĩ itself (the expansion of the inverse
//! diverges), and for an eigenvalue ≤ −1 the inertia Ĩ + A_r q_r(0) is not even positive
//! definite. Such a q(0) (x(0) = 1e10 m on the paper's damper) is refused, naming its
//! field; a smaller one is the user's choice, and the drift of |H_lin| reports how well
//! the model held. The overflow test refuses ω(0) = [1e200, 0.1, 0] rad/s, whose |ω|² is
//! infinite, instead of a run that writes H_mag = inf.

use super::fields::{item, Ctx};
use super::tilde::Tilde;
use crate::error::{Reason, Result};
use crate::jet::{Mat3, Vec3};
use crate::mass::MassProperties;
use nalgebra::SymmetricEigen;

/// The initial values and where the file gave them.
pub(super) struct Initial<'a> {
    /// Coordinate names (the file's, then the appendages').
    pub names: &'a [String],
    /// How many of them the file's `[[coordinates]]` declare.
    pub own: usize,
    /// q(0).
    pub q0: &'a [f64],
    /// q̇(0).
    pub q0_dot: &'a [f64],
    /// ω(0) in the axes of the tilde quantities.
    pub omega_rad_s: Vec3,
    /// ω(0) as the file gave it.
    pub omega_file_rad_s: Vec3,
    /// The inertia of S for S* at a configuration q (the exact model's).
    pub inertia_at: &'a dyn Fn(&[f64]) -> Mat3,
}

impl Initial<'_> {
    /// The field of q_r(0) (`rate`: of q̇_r(0)).
    fn field(&self, r: usize, rate: bool) -> String {
        let name = &self.names[r];
        match (r < self.own, rate) {
            (true, false) => format!("{}.initial", item("coordinates", r, name)),
            (true, true) => format!("{}.initial_rate", item("coordinates", r, name)),
            (false, false) => format!("initial.q.{name}"),
            (false, true) => format!("initial.q_dot.{name}"),
        }
    }
}

/// Checks q(0) against the linear model's reach, then ω(0) and q̇(0) for overflow. For the
/// exact model alone (`at_q0`: its mass properties at q(0)) there is no reach: the mass
/// properties at q(0) must be numbers, and the overflow test uses them.
pub(super) fn check_initial(
    ctx: &Ctx<'_>,
    tilde: &Tilde,
    at_q0: Option<&MassProperties>,
    init: &Initial<'_>,
) -> Result<()> {
    if let Some(p) = at_q0 {
        let finite = p.inertia.iter().all(|x| x.is_finite())
            && p.h.iter().flat_map(|h| h.iter()).all(|x| x.is_finite())
            && p.m.iter().all(|x| x.is_finite());
        let q = init.q0;
        let largest = (0..q.len()).max_by(|&a, &b| q[a].abs().total_cmp(&q[b].abs()));
        if let (false, Some(r)) = (finite, largest) {
            return Err(ctx.err(
                init.field(r, false),
                Reason::InitialOverflow {
                    value: format!("q(0) = {}", crate::units::written(q[r])),
                    quantity: "the inertia of S at q(0)",
                },
            ));
        }
        check_overflow(ctx, p, &p.inertia, init)?;
        let size = tilde.mass.inertia.diagonal().max();
        let growth = |q: &[f64]| {
            let i = (init.inertia_at)(q);
            i.iter().all(|x| x.is_finite()).then(|| i.amax() / size)
        };
        return check_rates(ctx, tilde, Some(&growth), init);
    }
    let m = &tilde.mass;
    // Ĩ is diagonal (principal axes) and positive: S = Ĩ^(-1/2).
    let s = Mat3::from_diagonal(&m.inertia.diagonal().map(|x| 1.0 / x.sqrt()));
    let mut a = Mat3::zeros();
    let mut worst: Option<(usize, f64)> = None;
    for (r, &q) in init.q0.iter().enumerate() {
        if q == 0.0 {
            continue;
        }
        let part = m.inertia_r[r] * q;
        a += part;
        let size = (s * part * s).amax();
        if worst.is_none_or(|(_, w)| size > w || size.is_nan()) {
            worst = Some((r, size));
        }
    }
    if let Some((r, _)) = worst {
        let scaled = s * a * s;
        let rho = if scaled.iter().all(|x| x.is_finite()) {
            SymmetricEigen::new(scaled).eigenvalues.amax()
        } else {
            f64::INFINITY
        };
        if rho >= 1.0 || rho.is_nan() {
            let inertia = m.inertia + a;
            let smallest = if inertia.iter().all(|x| x.is_finite()) {
                SymmetricEigen::new(inertia).eigenvalues.min()
            } else {
                f64::NAN
            };
            return Err(ctx.err(
                init.field(r, false),
                Reason::OutsideLinearModel {
                    name: init.names[r].as_str().into(),
                    value: init.q0[r],
                    ratio: rho,
                    smallest_kgm2: smallest,
                },
            ));
        }
    }
    check_overflow(ctx, m, &(m.inertia + a), init)?;
    check_rates(ctx, tilde, None, init)
}

/// Largest |eigenvalue| of Ĩ^(-1/2) (A_r q_r) Ĩ^(-1/2) at `q` (∞ if it overflows).
fn reach(m: &MassProperties, q: &[f64]) -> f64 {
    let s = Mat3::from_diagonal(&m.inertia.diagonal().map(|x| 1.0 / x.sqrt()));
    let mut a = Mat3::zeros();
    for (r, &x) in q.iter().enumerate() {
        if x != 0.0 {
            a += m.inertia_r[r] * x;
        }
    }
    let scaled = s * a * s;
    if scaled.iter().all(|x| x.is_finite()) {
        SymmetricEigen::new(scaled).eigenvalues.amax()
    } else {
        f64::INFINITY
    }
}

/// How far q̇_r(0) alone drives q_r from q_r(0): the amplitude |q̇_r(0)|·√(M̃_rr/Ṽ_rr) of the
/// oscillation its spring makes of it (energy: ½ M̃_rr q̇² = ½ Ṽ_rr a²); None without a
/// spring (Ṽ_rr ≤ 0) or a rate.
fn excursion(tilde: &Tilde, r: usize, rate: f64) -> Option<f64> {
    let k = tilde.forces.v_rs[(r, r)];
    let m = tilde.mass.m[(r, r)];
    (rate != 0.0 && k > 0.0 && m > 0.0).then(|| rate.abs() * (m / k).sqrt())
}

/// How much the inertia of S at a configuration q outgrows Ĩ (None if it overflows).
type Growth<'a> = dyn Fn(&[f64]) -> Option<f64> + 'a;

/// q̇(0) must keep the motion where the model can follow it: for the linear model (`exact`
/// None) within its reach at q(0) ± the excursion of each rate; for the exact model (its
/// mass properties at q: `exact`) where the inertia of S stays within double precision's
/// resolution of Ĩ (beyond 2^52 times Ĩ the rigid spin is lost in round-off) and finite.
fn check_rates(
    ctx: &Ctx<'_>,
    tilde: &Tilde,
    exact: Option<&Growth<'_>>,
    init: &Initial<'_>,
) -> Result<()> {
    for (r, &rate) in init.q0_dot.iter().enumerate() {
        let Some(a) = excursion(tilde, r, rate) else {
            continue;
        };
        for sign in [1.0, -1.0] {
            let mut q = init.q0.to_vec();
            q[r] += sign * a;
            let (ratio, limit) = match exact {
                None => (reach(&tilde.mass, &q), 1.0),
                Some(growth) => (growth(&q).unwrap_or(f64::INFINITY), 1.0 / f64::EPSILON),
            };
            if ratio >= limit || ratio.is_nan() {
                return Err(ctx.err(
                    init.field(r, true),
                    Reason::RateBeyondReach {
                        name: init.names[r].as_str().into(),
                        value: rate,
                        excursion: a,
                        ratio,
                        exact: exact.is_some(),
                    },
                ));
            }
        }
    }
    Ok(())
}

/// ω(0) and q̇(0) must give |ω|², twice the kinetic energy and |H|² that are numbers.
fn check_overflow(
    ctx: &Ctx<'_>,
    m: &MassProperties,
    inertia: &Mat3,
    init: &Initial<'_>,
) -> Result<()> {
    let w = init.omega_rad_s;
    let f = init.omega_file_rad_s;
    let omega_text = || {
        format!(
            "ω(0) = [{}, {}, {}] rad/s",
            crate::units::written(f[0]),
            crate::units::written(f[1]),
            crate::units::written(f[2])
        )
    };
    let refuse_omega = |quantity| {
        Err(ctx.err(
            "initial.omega",
            Reason::InitialOverflow {
                value: omega_text(),
                quantity,
            },
        ))
    };
    let spin_h = inertia * w;
    if !w.norm_squared().is_finite() {
        return refuse_omega("|ω(0)|²");
    }
    if !w.dot(&spin_h).is_finite() {
        return refuse_omega("ω(0)·Ĩ ω(0), twice the kinetic energy of the spin");
    }
    if !spin_h.norm_squared().is_finite() {
        return refuse_omega("|H(0)|² = |Ĩ ω(0)|², the angular momentum squared");
    }
    let qd = init.q0_dot;
    let Some(r) = (0..qd.len()).max_by(|&a, &b| qd[a].abs().total_cmp(&qd[b].abs())) else {
        return Ok(());
    };
    if qd[r] == 0.0 {
        return Ok(());
    }
    let mut h = spin_h;
    let mut internal = 0.0;
    for (u, &x) in qd.iter().enumerate() {
        if x == 0.0 {
            continue;
        }
        h += m.h[u] * x;
        for (s, &y) in qd.iter().enumerate() {
            if y != 0.0 {
                internal += x * m.m[(u, s)] * y;
            }
        }
    }
    let quantity = if !internal.is_finite() {
        Some("q̇(0)·M̃ q̇(0), twice the kinetic energy of the internal motion")
    } else if !h.norm_squared().is_finite() {
        Some("|H(0)|² = |Ĩ ω(0) + h̃_r q̇_r(0)|², the angular momentum squared")
    } else if !(w.dot(&spin_h) + 2.0 * w.dot(&(h - spin_h)) + internal).is_finite() {
        Some("twice the kinetic energy")
    } else {
        None
    };
    match quantity {
        None => Ok(()),
        Some(quantity) => Err(ctx.err(
            init.field(r, true),
            Reason::InitialOverflow {
                value: format!("q̇(0) = {}", crate::units::written(qd[r])),
                quantity,
            },
        )),
    }
}

#[cfg(test)]
mod tests {
    use crate::error::{Reason, SamError};
    use crate::model::System;
    use crate::problems::NUTATION_DAMPER;

    fn damper(from: &str, to: &str) -> Result<System, SamError> {
        assert!(NUTATION_DAMPER.contains(from), "{from}");
        System::from_toml_str(&NUTATION_DAMPER.replace(from, to), "d.toml")
    }

    fn refusal(r: Result<System, SamError>) -> (String, Reason) {
        match r {
            Err(SamError::Input { field, reason, .. }) => (field, reason),
            other => panic!("expected a refusal of a field, got {other:?}"),
        }
    }

    #[test]
    fn err_q0_beyond_the_linear_model_refused_within_it_accepted() {
        // Ĩ + A_x x has the off-diagonal −52.2 kg m · x against √(I1 I2) = 1404 kg m²:
        // not positive definite from x(0) ≈ 27 m on.
        assert!(damper("initial = 0.0", "initial = 20.0").is_ok());
        assert!(damper("initial = 0.0", "initial = -20.0").is_ok());
        let (field, reason) = refusal(damper("initial = 0.0", "initial = 30.0"));
        assert_eq!(field, "coordinates[1] (x).initial");
        match reason {
            Reason::OutsideLinearModel {
                value,
                ratio,
                smallest_kgm2: l,
                ..
            } => assert!(value == 30.0 && ratio > 1.0 && l < 0.0, "{ratio} {l}"),
            r => panic!("{r:?}"),
        }
    }

    #[test]
    fn err_q0_beyond_the_linear_model_is_accepted_for_the_exact_model_alone() {
        use crate::model::Models;
        let exact = |x0: &str| {
            System::from_toml_str_for(
                &NUTATION_DAMPER.replace("initial = 0.0", &format!("initial = {x0}")),
                "e.toml",
                Models::ExactOnly,
            )
        };
        // Beyond the linear model's reach, and far beyond: the exact inertia at q(0) is
        // positive definite whatever x(0).
        for x0 in ["30.0", "1e5", "-1e10"] {
            assert!(exact(x0).is_ok(), "{x0}");
        }
        let text = |e: SamError| e.to_string();
        let both = damper("initial = 0.0", "initial = 30.0").map_err(text);
        assert!(both
            .unwrap_err()
            .contains("`sam run --model exact` runs it"));
        // An overflow of the exact mass properties at q(0) is still refused, by its field.
        let (field, reason) = refusal(exact("1e200"));
        assert_eq!(field, "coordinates[1] (x).initial");
        assert!(
            reason
                .to_string()
                .contains("the inertia of S at q(0) overflows"),
            "{reason}"
        );
        // q̇(0) is still checked for overflow (with the mass properties at q(0)).
        let s = NUTATION_DAMPER
            .replace("initial = 0.0", "initial = 1e5")
            .replace("initial_rate = 0.0", "initial_rate = 1e154");
        let (field, _) = refusal(System::from_toml_str_for(&s, "e.toml", Models::ExactOnly));
        assert_eq!(field, "coordinates[1] (x).initial_rate");
    }

    #[test]
    fn err_rate_that_drives_q_beyond_the_model_refused_before_work() {
        use crate::model::Models;
        // x_dot(0) = 1e150 m/s was accepted (|H|² and the energy are numbers) and the run
        // then stopped at t = 0 with "the step size fell below round-off".
        let text =
            |v: &str| NUTATION_DAMPER.replace("initial_rate = 0.0", &format!("initial_rate = {v}"));
        let (field, reason) = refusal(System::from_toml_str(&text("1e150"), "d.toml"));
        assert_eq!(field, "coordinates[1] (x).initial_rate");
        let msg = reason.to_string();
        assert!(
            msg.starts_with("x_dot(0) = 1e150 drives x about 9.95e149 from x(0)"),
            "{msg}"
        );
        assert!(msg.contains("beyond the linear model"), "{msg}");
        let (field, reason) = refusal(System::from_toml_str_for(
            &text("1e150"),
            "d.toml",
            Models::ExactOnly,
        ));
        assert_eq!(field, "coordinates[1] (x).initial_rate");
        assert!(
            matches!(reason, Reason::RateBeyondReach { exact: true, ratio, .. } if ratio > 1e290),
            "{reason:?}"
        );
        // The linear model's reach is about 27 m of x: 30 m/s (amplitude 29.9 m) is
        // beyond it, 10 m/s is not; the exact model takes 1e5 m/s.
        assert!(System::from_toml_str(&text("30"), "d.toml").is_err());
        assert!(System::from_toml_str(&text("10"), "d.toml").is_ok());
        assert!(System::from_toml_str_for(&text("1e5"), "d.toml", Models::ExactOnly).is_ok());
    }

    #[test]
    fn err_q0_whose_inertia_change_exceeds_the_inertia_refused() {
        // P moving along b2 (radially): A_x is diagonal and positive, so Ĩ + A_x x stays
        // positive definite, but at x(0) = 1e5 m the first-order change is ~1e4 times Ĩ.
        let radial = |x0: &str| {
            System::from_toml_str(
                &NUTATION_DAMPER
                    .replace(
                        r#"position = ["x", "a", 0]"#,
                        r#"position = [0, "a + x", 0]"#,
                    )
                    .replace("initial = 0.0", &format!("initial = {x0}")),
                "r.toml",
            )
        };
        assert!(radial("0.5").is_ok());
        let (field, reason) = refusal(radial("1e5"));
        assert_eq!(field, "coordinates[1] (x).initial");
        assert!(
            matches!(reason, Reason::OutsideLinearModel { ratio, smallest_kgm2, .. }
                if ratio > 100.0 && smallest_kgm2 > 0.0),
            "{reason:?}"
        );
        assert!(reason.to_string().contains("times Ĩ"), "{reason}");
    }

    #[test]
    fn err_omega_whose_angular_momentum_overflows_refused() {
        // |ω|² = 1e304 is a number, |H|² = (I1 ω1)² ≈ 8e309 is not.
        let (field, reason) = refusal(damper(
            "omega = [1.0, 0.1, 0.0]",
            "omega = [1e152, 0.1, 0.0]",
        ));
        assert_eq!(field, "initial.omega");
        assert!(reason.to_string().contains("|H(0)|²"), "{reason}");
        // At 1e150 rad/s everything is a number (the step budget refuses the run).
        assert!(damper("omega = [1.0, 0.1, 0.0]", "omega = [1e150, 0.1, 0.0]").is_ok());
    }
}
