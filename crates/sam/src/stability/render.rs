//! The stability report as text: a table per axis and a one-line verdict.

use super::{AxisReport, Outcome, Spectrum, StabilityReport, Verdict};
use crate::summary::wrap;
use std::fmt::Write;

/// Width the text is folded at.
const WIDTH: usize = 80;

/// Most modes listed per axis (those with the largest real parts); the rest are summed up
/// in one line (all are in [`Spectrum::modes`]).
pub const MAX_LISTED_MODES: usize = 40;

impl StabilityReport {
    /// The full report: per axis, the eigenvalue table, max Re, e-folding time, the
    /// linear-versus-exact agreement and the verdict.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "stability of the simple spins, Ω = {} rad/s ({})",
            rate(self.spin_rad_s),
            if self.dissipation {
                "dissipation present"
            } else {
                "no dissipation"
            }
        );
        let models = format!(
            "variational equations about q = q̇ = 0, ω = Ω b_k: linear model{}, Jacobian by \
             automatic differentiation; removed: the zero eigenvalue of |H| conservation (a \
             neighbouring spin); the attitude ε does not feed back.",
            match (&self.exact_absent, self.exact_available) {
                (_, true) => " and exact model".to_string(),
                (Some(why), false) => format!(" (not the exact model: {why})"),
                (None, false) => " (the exact model needs the functions form)".to_string(),
            }
        );
        let _ = writeln!(s, "{}", wrap(&models, WIDTH, 0));
        for a in &self.axes {
            let _ = writeln!(s);
            s.push_str(&a.render());
        }
        s
    }

    /// One line per axis: `b1 (minor): unstable, e-folding time 123.4567 s`.
    pub fn verdict_lines(&self) -> String {
        self.axes
            .iter()
            .map(AxisReport::verdict_line)
            .fold(String::new(), |mut s, l| {
                let _ = writeln!(s, "{l}");
                s
            })
    }
}

impl AxisReport {
    /// The table and verdict of one axis.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "axis b{} ({} axis, Ĩ{} = {} kg m²)",
            self.axis + 1,
            self.kind,
            self.axis + 1,
            crate::units::num(self.moment_kgm2, 8)
        );
        match &self.outcome {
            Outcome::NoSpin { reason } | Outcome::Unresolved { reason } => {
                let _ = writeln!(s, "  {}", wrap(reason, WIDTH - 2, 2));
            }
            Outcome::Analysed(sp) => {
                let _ = writeln!(
                    s,
                    "  {:<12} {:>16} {:>16} {:>14}",
                    "mode", "Re λ (1/s)", "|Im λ| (rad/s)", "damping ratio"
                );
                for m in sp.modes.iter().take(MAX_LISTED_MODES) {
                    let zeta = m
                        .damping_ratio
                        .map_or_else(|| "-".to_string(), |z| format!("{z:+.6e}"));
                    let _ = writeln!(
                        s,
                        "  {:<12} {:>+16.9e} {:>16.9e} {:>14}",
                        m.label, m.eigenvalue.re, m.frequency_rad_s, zeta
                    );
                }
                if let Some(rest) = sp.modes.get(MAX_LISTED_MODES..).filter(|r| !r.is_empty()) {
                    let lo = rest
                        .iter()
                        .map(|m| m.eigenvalue.re)
                        .fold(f64::INFINITY, f64::min);
                    let hi = rest[0].eigenvalue.re;
                    let _ = writeln!(
                        s,
                        "  ... {} more modes, Re λ from {hi:+.3e} to {lo:+.3e} 1/s",
                        rest.len()
                    );
                }
                if let Some(e) = &sp.exact {
                    let _ = writeln!(s, "  exact model, same modes: Re λ (1/s), Im λ (rad/s)");
                    for (m, l) in sp.modes.iter().zip(e).take(MAX_LISTED_MODES) {
                        let _ = writeln!(s, "  {:<12} {:>+16.9e} {:>+16.9e}", m.label, l.re, l.im);
                    }
                }
                let _ = writeln!(s, "  max Re λ     {:+.9e} 1/s", sp.max_re_per_s);
                match (sp.verdict, sp.efold_s()) {
                    (Verdict::Unstable, Some(t)) => {
                        let _ = writeln!(s, "  e-folding time of the growth {} s", sig7(t));
                    }
                    (Verdict::AsymptoticallyStable, Some(t)) => {
                        let _ = writeln!(s, "  decay time constant {} s", sig7(t));
                    }
                    _ => {}
                }
                if let Some(d) = sp.linear_exact_difference {
                    let _ = writeln!(
                        s,
                        "  linear vs exact: largest eigenvalue difference {d:.3e} (of max |λ|)"
                    );
                }
                let verdict = format!("verdict: {}", sentence(self.axis, sp));
                let _ = writeln!(s, "  {}", wrap(&verdict, WIDTH - 2, 4));
            }
        }
        s
    }

    /// `b1 (minor): unstable, ...` in one line.
    pub fn verdict_line(&self) -> String {
        let head = format!("b{} ({})", self.axis + 1, self.kind);
        match &self.outcome {
            Outcome::NoSpin { .. } => format!("{head}: no simple spin at this rate"),
            Outcome::Unresolved { .. } => {
                format!("{head}: no verdict (modes beyond double precision at this rate)")
            }
            Outcome::Analysed(sp) => format!("{head}: {}", short(sp)),
        }
    }
}

/// A spin rate Ω: 7 decimals from 1e-3 to 1e7 rad/s (`1.0049876`), else 8 significant
/// digits in powers of ten (`1e-300`, `1.2345679e10`): never `0.0000000` for a tiny rate.
pub(super) fn rate(omega_rad_s: f64) -> String {
    if (1e-3..1e7).contains(&omega_rad_s.abs()) {
        format!("{omega_rad_s:.7}")
    } else {
        crate::units::num(omega_rad_s, 8)
    }
}

/// `x` with 7 significant digits: plain decimals from 1e-3 to 1e7, else exponent form.
fn sig7(x: f64) -> String {
    let a = x.abs();
    if (1e-3..1e7).contains(&a) {
        let decimals = (6 - a.log10().floor() as i64).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        crate::units::num(x, 7)
    }
}

fn short(sp: &Spectrum) -> String {
    match (sp.verdict, sp.efold_s()) {
        (Verdict::Unstable, Some(t)) => format!("unstable, e-folding time {} s", sig7(t)),
        (Verdict::AsymptoticallyStable, Some(t)) => {
            format!("asymptotically stable, decay time constant {} s", sig7(t))
        }
        (Verdict::Critical, _) => "critical (linear theory inconclusive)".to_string(),
        (v, _) => v.words().to_string(),
    }
}

/// The one-sentence verdict.
fn sentence(axis: usize, sp: &Spectrum) -> String {
    let b = format!("b{}", axis + 1);
    match sp.verdict {
        Verdict::Unstable => {
            let m = &sp.modes[0];
            format!(
                "unstable: the spin about {b} diverges; its {} mode grows as exp({} t/s)",
                m.label,
                sig7(sp.max_re_per_s)
            )
        }
        Verdict::AsymptoticallyStable => format!(
            "asymptotically stable: every mode of the spin about {b} decays, the slowest with \
             time constant {} s",
            sig7(1.0 / sp.max_re_per_s.abs())
        ),
        Verdict::Critical => format!(
            "critical: the largest real part is zero to working precision (|Re λ| < {:.1e} 1/s) \
             although dissipation is present; a mode of the spin about {b} does not feel the \
             damper at linear order, so linear theory is inconclusive",
            sp.zero_tolerance_per_s
        ),
        Verdict::Marginal => format!(
            "marginal: no dissipation, and every mode of the spin about {b} is purely \
             oscillatory at linear order"
        ),
    }
}
