//! Which integration method a run uses: `integration.method = "auto" | "dop853" | "bdf" |
//! "esdirk34" | "kvaerno5"`, and the rule by which "auto" chooses.
//!
//! "auto" picks Kvaerno5 when the model is stiff: when DOP853's stability limit
//! h ≤ 3.5 / λ_fast forces it into more than 100 times the steps its accuracy needs to follow
//! the motion at the run's rtol ([`crate::time_scales`], where the rule, its constants and
//! their measurements are stated), and DOP853 otherwise. The output interval dt plays no
//! part: it changes no step. Of the implicit methods the ESDIRKs are the stiff choice because they
//! are A- and L-stable: a lightly damped structural mode (damping ratio ζ = 0.01 puts its
//! rate 89.4° from the negative real axis) is damped at any step, while BDF of orders 3–5 is
//! stable only within 86°, 73° and 52° of that axis, so its steps stay near 1/ω_max as an
//! explicit method's do (measured on a 50-element boom over 5 s, diffsol given rtol 1e-7
//! and atol 1e-9 for both: BDF 47,000 steps, ESDIRK34 258, the same α to 4·10⁻⁷
//! relative). Of the two ESDIRKs Kvaerno5 (order 5) is auto's: at the tolerances the α
//! contract needs it takes far fewer steps than ESDIRK34 (order 3): on the same boom over
//! 100 s at rtol 1e-6, atol 1e-8, 1,492 steps against 15,389, with α within 3.2·10⁻⁷° and
//! 6.1·10⁻⁷° of DOP853 at rtol 1e-12 ([`super::bdf`]). Every shipped example but the large
//! boom is far below the stiffness line (the paper's example: stability asks for 0.09 times
//! the steps accuracy needs, at any dt; the 10-element spinning booms: 28 times), so "auto"
//! changes nothing for them; the 500-element boom of `examples/large_boom.toml` is far above it.

use super::Integration;
use crate::time_scales::TimeScales;
use std::fmt;

/// An integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// DOP853 unless the model is stiff ([`crate::time_scales`]), then Kvaerno5.
    #[default]
    Auto,
    /// Dormand–Prince 8(5,3), explicit ([`super::dop853`]).
    Dop853,
    /// Backward differentiation formulas of orders 1–5, implicit (diffsol).
    Bdf,
    /// Explicit-first-stage singly diagonally implicit Runge–Kutta of order 3 with an
    /// embedded order-4 estimate, A- and L-stable (diffsol's ESDIRK34).
    Esdirk34,
    /// Kværnø's explicit-first-stage singly diagonally implicit Runge–Kutta method of order 5
    /// with an embedded order-4 estimate, A- and L-stable, stiffly accurate.
    Kvaerno5,
}

impl Method {
    /// Every method, in the order the documentation lists them.
    pub const ALL: [Method; 5] = [
        Method::Auto,
        Method::Dop853,
        Method::Bdf,
        Method::Esdirk34,
        Method::Kvaerno5,
    ];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Dop853 => "dop853",
            Method::Bdf => "bdf",
            Method::Esdirk34 => "esdirk34",
            Method::Kvaerno5 => "kvaerno5",
        }
    }

    /// The method named `name` (as in [`Method::name`]), if any.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The allowed names as a message lists them: `"auto", "dop853", "bdf" or "esdirk34"`.
    pub fn allowed() -> String {
        let names: Vec<String> = Method::ALL
            .iter()
            .map(|m| format!("\"{}\"", m.name()))
            .collect();
        match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => names.concat(),
        }
    }
}

impl Method {
    /// Whether the method is L-stable, so that no mode, however fast, limits its steps
    /// (the ESDIRKs); DOP853's and BDF's steps are bounded by the fastest mode.
    pub fn is_l_stable(self) -> bool {
        matches!(self, Method::Esdirk34 | Method::Kvaerno5)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The method a run uses, and why (one line).
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// A method other than [`Method::Auto`].
    pub method: Method,
    /// Why, e.g. "auto, not stiff: fastest rate 846 rad/s (…): DOP853 is stable only for steps
    /// below 0.00414 s (24.2 per 0.1 s output interval); accuracy at rtol 1e-10 asks for steps
    /// of about 0.119 s (following the spin 1.00 rad/s): stability forces 28.8 times as many
    /// (stiff above 100)".
    pub reason: String,
}

impl fmt::Display for Choice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.method, self.reason)
    }
}

/// The method of `settings` for a model with time scales `scales`: "auto" resolved by the
/// stiffness rule at the settings' tolerances and t_end.
pub fn choose(settings: &Integration, scales: &TimeScales) -> Choice {
    match settings.method {
        Method::Auto => {
            let method = if scales.is_stiff(settings) {
                Method::Kvaerno5
            } else {
                Method::Dop853
            };
            let verdict = if method == Method::Kvaerno5 {
                "stiff"
            } else {
                "not stiff"
            };
            Choice {
                method,
                reason: format!("auto, {verdict}: {}", scales.reason(settings)),
            }
        }
        m => Choice {
            method: m,
            reason: format!("asked for; {}", scales.reason_for(m, settings)),
        },
    }
}
