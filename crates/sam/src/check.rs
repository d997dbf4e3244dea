//! What `sam check` prints, for the CLI and Python's `System.describe()` alike: the input
//! echo, the derived quantities at q = 0, the linear engine, the stability verdicts, the
//! integration method, and the verdict — whether `run`, `compare` and `report` would go
//! ahead with the file's own settings ([`crate::work`]).

use crate::linear::LinearModel;
use crate::model::System;
use crate::work::{Estimate, WorkError};

/// Above this many coordinates `sam check` leaves the stability verdict to `sam stability`:
/// the dense eigenproblem of order 2n + 2 per axis takes about half a minute at n = 1000.
pub const STABILITY_MAX_N: usize = 200;

/// The input echo, the derived quantities, the engine, the stability verdicts and the
/// integration method: `sam check`'s lines before its verdict.
pub fn details(system: &System) -> String {
    let mut out = String::new();
    out.push_str(&crate::report::echo(system));
    out.push('\n');
    out.push_str(&crate::report::derived(system));
    out.push_str(&format!(
        "{:<17}{}\n",
        "linear engine",
        LinearModel::new(system).engine_choice()
    ));
    if system.n() > STABILITY_MAX_N {
        out.push_str(&format!(
            "{:<17}not analysed here (n = {} > {STABILITY_MAX_N}): `sam stability` \
             gives\n{:<17}the verdict (about 30 s an axis at n = 1000)\n",
            "stability",
            system.n(),
            ""
        ));
    } else {
        for (i, line) in crate::stability::summary(system).1.lines().enumerate() {
            let head = if i == 0 { "stability" } else { "" };
            out.push_str(&format!("{head:<17}{line}\n"));
        }
    }
    let scales = crate::time_scales::TimeScales::of(system);
    let method = crate::integrate::choose(system.integration(), &scales);
    out.push_str(&crate::summary::method_line(&method));
    out.push('\n');
    out
}

/// `sam check`'s verdict on a system with its own settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Whether `run` would go ahead (`sam check` exits 0).
    pub ready: bool,
    /// The verdict's text: "OK: ready to integrate", or "NOT READY: …" with the reason.
    pub text: String,
    /// The warnings `sam check` prints on stderr (q diverging from q = 0, a dissipation
    /// that adds energy), each naming the file.
    pub warnings: Vec<String>,
}

impl Verdict {
    /// The verdict of `system` with its own settings (the work estimate of
    /// [`crate::work::Estimate`], without `--force`).
    pub fn of(system: &System) -> Verdict {
        let settings = system.integration();
        let estimate = Estimate::of(system, settings);
        // q running away from q = 0: a potential with no minimum there, or a dissipation
        // that adds energy.
        let findings: Vec<String> = [
            estimate
                .divergence
                .as_ref()
                .map(|d| d.finding(settings.t_end_s)),
            estimate
                .antidamping
                .as_ref()
                .map(|a| a.finding(settings.t_end_s)),
        ]
        .into_iter()
        .flatten()
        .map(|finding| format!("{}: {finding}", system.source()))
        .collect();
        let (text, ready) = match estimate.check(settings, false) {
            Ok(()) if !findings.is_empty() => (
                "ready to integrate, but q diverges from q = 0 (see the warning)".to_string(),
                true,
            ),
            Ok(()) => ("OK: ready to integrate".to_string(), true),
            Err(WorkError::Diverges { advice, .. }) => (
                format!(
                    "NOT READY: q diverges from q = 0 (see the warning); run, compare and \
                     report refuse it over more than {} e-foldings unless --force. {advice}",
                    crate::equilibrium::MAX_E_FOLDINGS,
                ),
                false,
            ),
            Err(e) => (
                format!("NOT READY: run, compare and report refuse it: {e}"),
                false,
            ),
        };
        Verdict {
            ready,
            text,
            warnings: findings,
        }
    }

    /// The verdict as `sam check` prints it: `check` and the text, folded at 80 columns.
    pub fn render(&self) -> String {
        let mut out = String::new();
        for (i, line) in crate::summary::wrap(&self.text, 63, 0).lines().enumerate() {
            let head = if i == 0 { "check" } else { "" };
            out.push_str(&format!("{head:<17}{line}\n"));
        }
        out
    }
}
