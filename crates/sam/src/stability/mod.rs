//! Is a simple spin stable? Eigenvalues of the variational equations about a steady spin
//! about each principal axis, from both models, and a verdict.
//!
//! Roth & Kane 1976, "simple spin", (20)–(23): with ω = Ω b_k constant and q = q̇ = 0, the
//! rotational equations hold identically (b_k is a principal axis of S at q = 0) and the
//! internal ones reduce to the paper's (23), generalised from b_1 to each axis b_k:
//!
//! ```text
//! −½ Ω² b_k·Ĩ_{,u}·b_k + Ṽ_{,u} = 0,   u = 1..n                                      (23)
//! ```
//!
//! If (23) holds, the spin is an equilibrium of the equations written in body variables,
//! and its stability is that of their linearization:
//!
//! - **linear model** (SAM, [`crate::linear`]): variables x = (η, q, q̇), η = Cᵀ H the
//!   b-components of H; ω from (46), q̈ from (54), η̇ = η × ω. The attitude ε enters only
//!   through η: the rotation about H itself is cyclic and does not feed back.
//! - **exact model** ([`crate::exact`], functions form): variables x = (q, q̇, ω); (16)
//!   and (19) do not contain ε at all (and the dissipated work W is only an output).
//!
//! The Jacobian ∂f/∂x at the spin is taken by automatic differentiation (dual numbers,
//! [`crate::scalar`]) of the models' own right-hand sides: one forward pass per column.
//! Both systems conserve |H| = |η| exactly, so c = ∂(½|η|²)/∂x is a left null vector of
//! the Jacobian (cᵀJ = 0): its zero eigenvalue belongs to the neighbouring spins at a
//! slightly different |H|, not to the stability of this one. sam restricts J to the
//! invariant hyperplane cᵀδx = 0, leaving 2n + 2 eigenvalues: the nutation pair and the
//! internal modes, found by shift-invert through faer's dense eigendecomposition
//! (`stability/eigen.rs`: accurate for the slow modes near the imaginary axis even when the fastest
//! boom modes are 10¹¹ times faster). Each real part is judged against its own tolerance
//! (zero to working precision: within the error bound (E1) of `stability/eigen.rs`,
//! 16 ε |λ − σ|² |(J − σI)⁻¹|_F, never below 16 ε |λ − σ|). A spin rate double precision
//! cannot analyse is refused: Ω² not a normal number, Ω above 1/ε times the model's fastest
//! internal rate, or modes so far apart in size that (E1) leaves the fastest without
//! [`UNRESOLVED`] accuracy.
//!
//! - **unstable**: some Re λ > 0;
//! - **asymptotically stable**: every Re λ < 0 (only possible with dissipation);
//! - **critical**: some Re λ is zero to working precision, none positive, while dissipation
//!   is present (a mode the damper does not feel at linear order): linear theory is
//!   inconclusive;
//! - **marginal**: no dissipation, all eigenvalues on the imaginary axis (purely
//!   oscillatory at linear order).
//!
//! # Limits
//! n ≤ [`MAX_N`] (1000: the issue's 500-element boom, about 20 s and 0.5 GB per axis); the
//! exact model is linearized beside the linear one only for n ≤ [`MAX_N_EXACT`] (its
//! Jacobian costs O(n³) dual evaluations of its jets).
//!
//! ```
//! use sam::stability::{analyse, Options, Verdict};
//! let system = sam::model::System::from_toml_str(
//!     sam::problems::NUTATION_DAMPER, "nutation_damper.toml").unwrap();
//! let report = analyse(&system, &Options::default()).unwrap();
//! // The energy-sink rule: the damper makes the minor-axis (b1) spin unstable...
//! let b1 = report.axes[0].spectrum().unwrap();
//! assert_eq!(b1.verdict, Verdict::Unstable);
//! assert!(b1.max_re_per_s > 0.0);
//! // ... and linear and exact models linearize the same motion.
//! assert!(b1.linear_exact_difference.unwrap() < 1e-8);
//! // The damper moves along b1: the nutation of a spin about b3 does not excite it at
//! // linear order, so at 1 rad/s (spring stiffer than the centrifugal pull) that spin is
//! // critical, not stable.
//! let at_1 = Options { axis: Some(2), spin_rad_s: Some(1.0) };
//! let b3 = analyse(&system, &at_1).unwrap();
//! assert_eq!(b3.axes[0].spectrum().unwrap().verdict, Verdict::Critical);
//! ```

pub mod chart;
mod eigen;
pub mod figure;
mod jacobian;
mod render;

use crate::exact::ExactModel;
use crate::linear::LinearModel;
use crate::model::{SimpleSpin, System};
pub use eigen::{AT_SHIFT, CONDITION_ALLOWANCE, FALLBACK_SHIFT, UNRESOLVED};
use nalgebra::{Complex, DMatrix, DVector};

/// What to analyse.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Options {
    /// Only this principal axis (0, 1 or 2 for b1, b2, b3); None: all three.
    pub axis: Option<usize>,
    /// Spin rate Ω, rad/s; None: |ω(0)| from the file.
    pub spin_rad_s: Option<f64>,
}

/// Why an analysis could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StabilityError {
    /// The spin rate is zero, negative or not finite.
    #[error("{file}: the spin rate must be a positive number of rad/s, found {} ({origin})", crate::units::written(*rate))]
    SpinRate {
        /// The system file.
        file: String,
        /// The rate, rad/s.
        rate: f64,
        /// Where it came from: the option, or |ω(0)| of the file.
        origin: String,
    },
    /// The spin rate is a positive number, but one the analysis cannot be made at in double
    /// precision: Ω² is not a normal number, or Ω is more than 1/ε times the model's
    /// fastest internal rate.
    #[error(
        "{file}: the spin rate {} rad/s ({origin}) is beyond what double precision can \
         analyse: {why}", crate::units::written(*rate)
    )]
    SpinOutOfRange {
        /// The system file.
        file: String,
        /// The rate, rad/s.
        rate: f64,
        /// Where it came from: the option, or |ω(0)| of the file.
        origin: String,
        /// Why, and what rate to give.
        why: String,
    },
    /// The modes span more sizes than the shift-invert resolves: the fastest mode's error
    /// bound (E1) exceeds [`UNRESOLVED`] of its size.
    #[error(
        "{file}: at Ω = {} rad/s ({origin}) the modes of the spin about b{axis} span |λ| \
         from {} to {} 1/s, more than double precision resolves (the error bound of the \
         fastest is {relative_bound:.2e} times its size, above {UNRESOLVED:.0e}): no verdict \
         can be drawn; {advice}",
        crate::units::written(*rate), crate::units::num(*slowest_per_s, 4),
        crate::units::num(*fastest_per_s, 4)
    )]
    Unresolved {
        /// The system file.
        file: String,
        /// The rate, rad/s.
        rate: f64,
        /// Where it came from.
        origin: String,
        /// The axis, 1, 2 or 3.
        axis: usize,
        /// |λ| of the mode nearest the shift, 1/s.
        slowest_per_s: f64,
        /// |λ| of the mode farthest from it, 1/s.
        fastest_per_s: f64,
        /// The fastest mode's (E1) / |λ − σ|.
        relative_bound: f64,
        /// What to do.
        advice: String,
    },
    /// The axis is not 0, 1 or 2.
    #[error("the axis must be 1, 2 or 3 (b1, b2, b3), found {0}")]
    Axis(usize),
    /// Too many coordinates for the dense eigenanalysis.
    #[error(
        "{file}: n = {n} coordinates is too many: the analysis takes the dense eigenvalues of \
         2n + 2 variables (O(n³) time, about 120 n² bytes), and is limited to n ≤ {max}"
    )]
    TooLarge {
        /// The system file.
        file: String,
        /// n.
        n: usize,
        /// [`MAX_N`].
        max: usize,
    },
    /// The dense eigensolver did not converge (faer's QR iteration).
    #[error("{file}: the eigenvalues of the spin about b{axis} did not converge")]
    NoConvergence {
        /// The system file.
        file: String,
        /// The axis, 1, 2 or 3.
        axis: usize,
    },
}

/// Most coordinates the analysis takes on: the dense shift-invert eigenproblem of order
/// 2n + 2 costs O(n³) (at n = 1000, the issue's 500-element boom: about 20 s and 0.5 GB
/// per axis on one core).
pub const MAX_N: usize = 1000;

// The model refuses n > MAX_COORDINATES when the file is read, before anything n²-sized is
// formed (docs/input.md, "Limits"), so no system too large for the analysis is ever built;
// a cap above MAX_N would need the analysis's own check before the model is built.
const _: () = assert!(crate::model::MAX_COORDINATES <= MAX_N);

/// Most coordinates for which the exact model is linearized too (its Jacobian takes 2n + 3
/// dual evaluations of its jets; the exact lumped boom's O(n⁴) at n = 400 took minutes).
pub const MAX_N_EXACT: usize = 400;

/// The verdict on one spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Some eigenvalue has a positive real part.
    Unstable,
    /// Every eigenvalue has a negative real part.
    AsymptoticallyStable,
    /// Largest real part zero to working precision with dissipation present.
    Critical,
    /// No dissipation and every eigenvalue on the imaginary axis.
    Marginal,
}

impl Verdict {
    /// The verdict's words: "unstable", "asymptotically stable", "critical", "marginal".
    pub fn words(&self) -> &'static str {
        match self {
            Verdict::Unstable => "unstable",
            Verdict::AsymptoticallyStable => "asymptotically stable",
            Verdict::Critical => "critical",
            Verdict::Marginal => "marginal",
        }
    }

    /// The words with spaces as underscores (for tables).
    pub fn token(&self) -> String {
        self.words().replace(' ', "_")
    }
}

/// One eigenvalue of the reduced variational equations.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// λ, 1/s.
    pub eigenvalue: Complex<f64>,
    /// |Im λ|, rad/s.
    pub frequency_rad_s: f64,
    /// ζ = −Re λ / |λ| (None for λ = 0).
    pub damping_ratio: Option<f64>,
    /// "nutation", or the name of the internal coordinate that dominates the mode.
    pub label: String,
}

/// The spectrum of the spin about one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// The modes (linear model), by decreasing real part.
    pub modes: Vec<Mode>,
    /// The exact model's eigenvalues, same order as `modes` (functions form only).
    pub exact: Option<Vec<Complex<f64>>>,
    /// max |λ_linear − λ_exact| / max |λ| (functions form only).
    pub linear_exact_difference: Option<f64>,
    /// The largest real part, 1/s.
    pub max_re_per_s: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// |cᵀJ| / (|c| |J|) before the reduction: how exactly |H| is conserved (≈ 1e-16).
    pub conservation_residual: f64,
    /// Below this |Re λ| (1/s) the real part of the mode that decided the verdict counts as
    /// zero (each mode has its own: the error bound of the shift-invert eigensolver, (E1)
    /// in `stability/eigen.rs`, [`CONDITION_ALLOWANCE`] ε |λ − σ|² |(J − σI)⁻¹|_F).
    pub zero_tolerance_per_s: f64,
}

impl Spectrum {
    /// 1/max Re λ, s: the e-folding time of the growth if unstable, the decay time
    /// constant if asymptotically stable; None if critical or marginal.
    pub fn efold_s(&self) -> Option<f64> {
        match self.verdict {
            Verdict::Unstable | Verdict::AsymptoticallyStable => {
                Some(1.0 / self.max_re_per_s.abs())
            }
            Verdict::Critical | Verdict::Marginal => None,
        }
    }
}

/// The outcome for one axis.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// (23) fails: there is no simple spin about this axis at this rate.
    NoSpin {
        /// Why, in a sentence.
        reason: String,
    },
    /// The spin exists and was analysed.
    Analysed(Box<Spectrum>),
    /// The spin exists, but its modes span more than double precision resolves at this
    /// rate, so no verdict can be drawn ([`StabilityError::Unresolved`]'s case). Only when
    /// every axis is analysed: the other axes keep their verdicts (asked for one axis, the
    /// analysis fails with the error instead).
    Unresolved {
        /// Why, and what to do, in a sentence.
        reason: String,
    },
}

/// The analysis of the spin about one principal axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisReport {
    /// 0, 1 or 2 (b1, b2, b3).
    pub axis: usize,
    /// Ĩ_k, kg m².
    pub moment_kgm2: f64,
    /// "minor", "intermediate" or "major" (or "equal" if it ties with another).
    pub kind: &'static str,
    /// The result.
    pub outcome: Outcome,
}

impl AxisReport {
    /// The spectrum, if a spin exists.
    pub fn spectrum(&self) -> Option<&Spectrum> {
        match &self.outcome {
            Outcome::Analysed(s) => Some(s),
            Outcome::NoSpin { .. } | Outcome::Unresolved { .. } => None,
        }
    }
}

/// The stability of the simple spins of one system.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityReport {
    /// The system's title.
    pub title: String,
    /// Ω, rad/s.
    pub spin_rad_s: f64,
    /// Whether D̃ has any nonzero derivative (dissipation present at linear order).
    pub dissipation: bool,
    /// Whether the exact model was also linearized (functions form, n ≤ [`MAX_N_EXACT`]).
    pub exact_available: bool,
    /// Why the exact model was not linearized, if it was not.
    pub exact_absent: Option<String>,
    /// Names of q_1..q_n.
    pub coordinates: Vec<String>,
    /// One entry per axis analysed.
    pub axes: Vec<AxisReport>,
}

/// The report at the file's spin rate, for `sam report` and `sam check`: the full text
/// and the one-line verdicts, or why there is none.
pub fn summary(system: &System) -> (String, String) {
    match analyse(system, &Options::default()) {
        Ok(r) => (r.render(), r.verdict_lines()),
        Err(e) => (
            format!("not available: {e}\n"),
            format!("not available: {e}\n"),
        ),
    }
}

/// The linear model's Jacobian about the spin at `spin_rad_s` about `axis` (0, 1, 2),
/// restricted to constant |H| (order 2n + 2; the matrix whose eigenvalues [`analyse`]
/// reports), for checking them with another eigensolver. (23) is not checked here.
pub fn reduced_jacobian(system: &System, axis: usize, spin_rad_s: f64) -> DMatrix<f64> {
    let linear = LinearModel::new(system);
    jacobian::reduce(&jacobian::linear(&linear, system, axis.min(2), spin_rad_s))
}

/// The principal axis nearest ω(0): the k with the largest |ω_k(0)|.
pub fn nearest_axis(system: &System) -> usize {
    let w = system.omega0_rad_s();
    (0..3)
        .max_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs()))
        .unwrap_or(0)
}

/// Analyses the simple spins of `system` (see the module documentation).
pub fn analyse(system: &System, options: &Options) -> Result<StabilityReport, StabilityError> {
    let (omega, origin) = match options.spin_rad_s {
        Some(w) => (w, "the spin rate asked for".to_string()),
        None => (
            system.omega0_rad_s().norm(),
            "|omega(0)| of the file".to_string(),
        ),
    };
    if system.n() > MAX_N {
        return Err(StabilityError::TooLarge {
            file: system.source().to_string(),
            n: system.n(),
            max: MAX_N,
        });
    }
    if !(omega.is_finite() && omega > 0.0) {
        return Err(StabilityError::SpinRate {
            file: system.source().to_string(),
            rate: omega,
            origin,
        });
    }
    let internal = internal_rate_per_s(system);
    if let Some(why) = spin_out_of_range(omega, internal) {
        return Err(StabilityError::SpinOutOfRange {
            file: system.source().to_string(),
            rate: omega,
            origin,
            why,
        });
    }
    let axes: Vec<usize> = match options.axis {
        Some(k) if k < 3 => vec![k],
        Some(k) => return Err(StabilityError::Axis(k + 1)),
        None => vec![0, 1, 2],
    };
    let f = &system.tilde().forces;
    let dissipation = f.d_rs.iter().chain(f.d_rsdot.iter()).any(|x| *x != 0.0);
    let linear = LinearModel::new(system);
    let (exact, exact_absent) = if system.n() > MAX_N_EXACT {
        let why = format!(
            "the exact model is linearized only for n ≤ {MAX_N_EXACT} (n = {})",
            system.n()
        );
        (None, Some(why))
    } else {
        match ExactModel::new(system) {
            Ok(e) => (Some(e), None),
            // The render's own words for a constants-form file.
            Err(crate::error::SamError::Unsupported {
                reason: crate::error::Unsupported::ExactNeedsFunctions,
                ..
            }) => (None, None),
            Err(e) => (None, Some(e.to_string())),
        }
    };
    let i = system.tilde().mass.inertia.diagonal();
    let every_axis = options.axis.is_none();
    let analysed = |k: usize| -> Result<Outcome, StabilityError> {
        if let Err(reason) = spin_exists(system, k, omega) {
            return Ok(Outcome::NoSpin { reason });
        }
        match spectrum(system, &linear, exact.as_ref(), k, omega, dissipation) {
            Ok(sp) => Ok(Outcome::Analysed(Box::new(sp))),
            Err(Failure::NoConvergence) => Err(StabilityError::NoConvergence {
                file: system.source().to_string(),
                axis: k + 1,
            }),
            Err(Failure::Unresolved(r)) if every_axis => Ok(Outcome::Unresolved {
                reason: format!(
                    "no verdict: {}",
                    unresolved_text(k + 1, &r, &unresolved_advice(internal))
                ),
            }),
            Err(Failure::Unresolved(r)) => Err(StabilityError::Unresolved {
                file: system.source().to_string(),
                rate: omega,
                origin: origin.clone(),
                axis: k + 1,
                slowest_per_s: r.slowest_per_s,
                fastest_per_s: r.fastest_per_s,
                relative_bound: r.relative_bound,
                advice: unresolved_advice(internal),
            }),
        }
    };
    let reports = axes
        .into_iter()
        .map(|k| {
            Ok(AxisReport {
                axis: k,
                moment_kgm2: i[k],
                kind: axis_kind(&[i[0], i[1], i[2]], k),
                outcome: analysed(k)?,
            })
        })
        .collect::<Result<Vec<_>, StabilityError>>()?;
    Ok(StabilityReport {
        title: system.title().to_string(),
        spin_rad_s: omega,
        dissipation,
        exact_available: exact.is_some(),
        exact_absent,
        coordinates: system.coordinates().to_vec(),
        axes: reports,
    })
}

/// The model's fastest internal rate at zero spin, 1/s, from the diagonals: the largest of
/// √|Ṽ_,rr / U_rr|, √|D̃_r,r / U_rr| and |D̃_r,ṙ / U_rr| (0 without coordinates or forces).
fn internal_rate_per_s(system: &System) -> f64 {
    let t = system.tilde();
    let f = &t.forces;
    (0..system.n())
        .map(|r| {
            let m = t.u[(r, r)];
            let k = (f.v_rs[(r, r)] / m).abs().sqrt();
            let d_q = (f.d_rs[(r, r)] / m).abs().sqrt();
            let d_qdot = (f.d_rsdot[(r, r)] / m).abs();
            k.max(d_q).max(d_qdot)
        })
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

/// Why a positive, finite Ω cannot be analysed in double precision (`internal`: the model's
/// fastest internal rate, [`internal_rate_per_s`]), or None if it can.
///
/// - Ω² must be a normal number: the centrifugal terms are Ω², and a subnormal Ω² (from
///   Ω < 1.5e-154) has lost digits or is zero.
/// - Ω at most `internal` / ε: above, the stiffness and damping terms are below the
///   round-off of the spin's own (Ω, Ω²), so no real part they make can be resolved.
fn spin_out_of_range(omega: f64, internal: f64) -> Option<String> {
    let (low, high) = (f64::MIN_POSITIVE.sqrt(), f64::MAX.sqrt());
    if !(low..=high).contains(&omega) {
        return Some(format!(
            "its square, which the centrifugal terms are made of, is {}; give a rate from \
             {} to {} rad/s",
            if omega < low {
                "below the smallest normal number"
            } else {
                "above the largest number"
            },
            crate::units::num(low, 2),
            crate::units::num(high, 2)
        ));
    }
    let top = internal / f64::EPSILON;
    (internal > 0.0 && omega > top).then(|| {
        format!(
            "it is more than 1/ε = {} times the model's fastest internal rate ({} 1/s, from \
             the diagonals of Ṽ_,rs, D̃ and U), so the stiffness and damping are below the \
             round-off of the spin's own terms and no real part they make can be resolved; \
             give a rate below {} rad/s",
            crate::units::num(1.0 / f64::EPSILON, 2),
            crate::units::num(internal, 4),
            crate::units::num(top, 2)
        )
    })
}

/// What to do when the spectrum is not resolved ([`StabilityError::Unresolved`]).
/// [`Outcome::Unresolved`]'s sentence: "the modes of the spin about b2 span |λ| from … to …
/// 1/s, more than double precision resolves (…): give a spin rate …".
fn unresolved_text(axis: usize, r: &eigen::Resolution, advice: &str) -> String {
    format!(
        "the modes of the spin about b{axis} span |λ| from {} to {} 1/s, more than double \
         precision resolves (the error bound of the fastest is {:.2e} times its size, above \
         {UNRESOLVED:.0e}); {advice}",
        crate::units::num(r.slowest_per_s, 4),
        crate::units::num(r.fastest_per_s, 4),
        r.relative_bound
    )
}

fn unresolved_advice(internal: f64) -> String {
    if internal > 0.0 {
        format!(
            "give a spin rate nearer the model's internal rates (the fastest is about {} 1/s)",
            crate::units::num(internal, 4)
        )
    } else {
        "give a spin rate nearer 1 rad/s".to_string()
    }
}

fn axis_kind(i: &[f64; 3], k: usize) -> &'static str {
    let others: Vec<f64> = (0..3).filter(|&j| j != k).map(|j| i[j]).collect();
    let tie = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    if others.iter().any(|&o| tie(o, i[k])) {
        "equal"
    } else if others.iter().all(|&o| o > i[k]) {
        "minor"
    } else if others.iter().all(|&o| o < i[k]) {
        "major"
    } else {
        "intermediate"
    }
}

/// The paper's (23) about b_k at Ω (the model's [`crate::model::Tilde::spin_imbalances`]):
/// Ok if it holds for every coordinate, else the reason, with the rate at which it would hold.
fn spin_exists(system: &System, k: usize, omega: f64) -> Result<(), String> {
    let failures: Vec<String> = system
        .tilde()
        .spin_imbalances(k, omega)
        .iter()
        .map(|f| {
            format!(
                "for `{}`, ½Ω² b{k1}·Ĩ_,u·b{k1} = {:.6e} but Ṽ_,u = {:.6e}",
                system.coordinates()[f.coordinate],
                f.centrifugal,
                f.v_u,
                k1 = k + 1
            )
        })
        .collect();
    if failures.is_empty() {
        return Ok(());
    }
    let mut reason = format!(
        "no simple spin about b{} at Ω = {} rad/s: the paper's (23) fails ({}), so q = 0 \
         is not an equilibrium of the internal equations while spinning",
        k + 1,
        render::rate(omega),
        failures.join("; ")
    );
    if let SimpleSpin::OnlyAt { omega_rad_s } = system.tilde().simple_spin_about(k) {
        reason.push_str(&format!(
            "; (23) holds at Ω = {} rad/s (give that rate)",
            render::rate(omega_rad_s)
        ));
    }
    Err(reason)
}

/// Why a spectrum was not found.
enum Failure {
    /// The eigensolver did not converge.
    NoConvergence,
    /// The modes span more sizes than the shift-invert resolves.
    Unresolved(eigen::Resolution),
}

impl From<eigen::NoConvergence> for Failure {
    fn from(_: eigen::NoConvergence) -> Self {
        Failure::NoConvergence
    }
}

/// The reduced spectrum of the spin about b_k at Ω (which (23) says exists).
fn spectrum(
    system: &System,
    linear: &LinearModel,
    exact: Option<&ExactModel>,
    k: usize,
    omega: f64,
    dissipation: bool,
) -> Result<Spectrum, Failure> {
    let lin = jacobian::linear(linear, system, k, omega);
    let j_lin = jacobian::reduce(&lin);
    let pairs = eigen::eigenpairs(&j_lin, omega, true)?;
    let bound = pairs.resolution.relative_bound;
    if bound > UNRESOLVED || bound.is_nan() {
        return Err(Failure::Unresolved(pairs.resolution));
    }
    let ev_lin = &pairs.values;
    let scale = ev_lin.iter().map(|l| l.norm()).fold(omega, f64::max);
    let mut residual = lin.residual;
    let exact_ev = match exact {
        Some(e) => {
            let ex = jacobian::exact(e, system, k, omega);
            residual = residual.max(ex.residual);
            let j = jacobian::reduce(&ex);
            let other = eigen::eigenpairs(&j, omega, false)?;
            Some(matched(ev_lin, &DVector::from_vec(other.values)))
        }
        None => None,
    };
    let difference = exact_ev.as_ref().map(|ex| {
        ev_lin
            .iter()
            .zip(ex)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
            / scale
    });
    let labels = match &pairs.vectors {
        Some(v) => jacobian::labels(&j_lin, v, system, k),
        None => vec!["nutation".to_string(); ev_lin.len()],
    };
    let modes = ev_lin
        .iter()
        .zip(labels)
        .map(|(l, label)| Mode {
            eigenvalue: *l,
            frequency_rad_s: l.im.abs(),
            damping_ratio: (l.norm() > 0.0).then(|| -l.re / l.norm() + 0.0),
            label,
        })
        .collect();
    let max_re = ev_lin.first().map_or(0.0, |l| l.re);
    let (verdict, tol) = verdict(ev_lin, &pairs.tolerances, dissipation, omega);
    Ok(Spectrum {
        modes,
        exact: exact_ev,
        linear_exact_difference: difference,
        max_re_per_s: max_re,
        verdict,
        conservation_residual: residual,
        zero_tolerance_per_s: tol,
    })
}

/// The verdict from eigenvalues (by decreasing real part) and each one's zero tolerance,
/// and the tolerance of the mode that decided it.
fn verdict(ev: &[Complex<f64>], tol: &[f64], dissipation: bool, omega: f64) -> (Verdict, f64) {
    let floor = CONDITION_ALLOWANCE * f64::EPSILON * omega;
    let growing = ev.iter().zip(tol).find(|(l, t)| l.re > **t);
    let zero = ev
        .iter()
        .zip(tol)
        .filter(|(l, t)| l.re.abs() <= **t)
        .map(|(_, t)| *t)
        .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t))));
    if let Some((_, t)) = growing {
        (Verdict::Unstable, *t)
    } else if !dissipation {
        (Verdict::Marginal, zero.unwrap_or(floor))
    } else if let Some(t) = zero {
        (Verdict::Critical, t)
    } else {
        (
            Verdict::AsymptoticallyStable,
            tol.first().copied().unwrap_or(floor),
        )
    }
}

/// `other` reordered to pair each of `reference` with its nearest unused eigenvalue.
fn matched(reference: &[Complex<f64>], other: &DVector<Complex<f64>>) -> Vec<Complex<f64>> {
    let mut pool: Vec<Complex<f64>> = other.iter().copied().collect();
    reference
        .iter()
        .map(|r| {
            let best = (0..pool.len())
                .min_by(|&a, &b| (pool[a] - r).norm().total_cmp(&(pool[b] - r).norm()))
                .unwrap_or(0);
            if pool.is_empty() {
                Complex::new(f64::NAN, f64::NAN)
            } else {
                pool.swap_remove(best)
            }
        })
        .collect()
}

/// A Jacobian with its conserved-quantity gradient, ready for the reduction.
struct Linearization {
    /// ∂f/∂x at the spin.
    j: DMatrix<f64>,
    /// c = ∂(½|η|²)/∂x at the spin.
    c: DVector<f64>,
    /// |cᵀJ| / (|c| |J|).
    residual: f64,
    /// Index of the η (or ω) component along the spin axis in x.
    spin_index: usize,
}
