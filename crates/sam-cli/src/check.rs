//! `sam check`: the file validated and its derived quantities printed, without
//! integrating; with `-q` only the verdict. The exit code is the verdict: 0 when `sam run`
//! would go ahead with the file's own settings, 1 when the file is invalid or NOT READY
//! (the work estimate `run`, `compare` and `report` apply would refuse it, [`sam::work`]).

use anyhow::Result;
use sam::linear::LinearModel;
use sam::model::System;
use sam::work::{Estimate, WorkError};
use std::path::Path;
use std::process::ExitCode;

/// Above this many coordinates `sam check` leaves the stability verdict to `sam stability`.
const CHECK_STABILITY_MAX_N: usize = 200;

/// Runs `sam check`: [`ExitCode::SUCCESS`] when the file is ready to integrate,
/// [`ExitCode::FAILURE`] when `run` would refuse it (the verdict line says why).
pub fn cmd_check(file: &Path, quiet: bool) -> Result<ExitCode> {
    let system = System::from_file(file)?;
    if !quiet {
        details(&system);
    }
    let settings = system.integration();
    let estimate = Estimate::of(&system, settings);
    let grows = estimate.divergence.is_some() || estimate.antidamping.is_some();
    if grows {
        let findings = [
            estimate
                .divergence
                .as_ref()
                .map(|d| d.finding(settings.t_end_s)),
            estimate
                .antidamping
                .as_ref()
                .map(|a| a.finding(settings.t_end_s)),
        ];
        for finding in findings.iter().flatten() {
            let what = format!("warning: {}: {finding}", file.display());
            eprintln!("{}", sam::summary::wrap(&what, 80, 9));
        }
    }
    let (verdict, code) = match estimate.check(settings, false) {
        Ok(()) if grows => (
            "ready to integrate, but q diverges from q = 0 (see the warning)".to_string(),
            ExitCode::SUCCESS,
        ),
        Ok(()) => ("OK: ready to integrate".to_string(), ExitCode::SUCCESS),
        Err(WorkError::Diverges { advice, .. }) => (
            format!(
                "NOT READY: q diverges from q = 0 (see the warning); run, compare and \
                 report refuse it over more than {} e-foldings unless --force. {advice}",
                sam::equilibrium::MAX_E_FOLDINGS,
            ),
            ExitCode::FAILURE,
        ),
        Err(e) => (
            format!("NOT READY: run, compare and report refuse it: {e}"),
            ExitCode::FAILURE,
        ),
    };
    for (i, line) in sam::summary::wrap(&verdict, 63, 0).lines().enumerate() {
        let head = if i == 0 { "check" } else { "" };
        println!("{head:<17}{line}");
    }
    Ok(code)
}

/// The input echo, the derived quantities, the engine, the stability verdicts and the
/// integration method.
fn details(system: &System) {
    print!("{}", sam::report::echo(system));
    println!();
    print!("{}", sam::report::derived(system));
    println!(
        "{:<17}{}",
        "linear engine",
        LinearModel::new(system).engine_choice()
    );
    if system.n() > CHECK_STABILITY_MAX_N {
        // The dense eigenproblem of order 2n + 2 per axis takes about half a minute at
        // n = 1000: `sam check` stays quick and points to the command that takes it.
        println!(
            "{:<17}not analysed here (n = {} > {CHECK_STABILITY_MAX_N}): `sam stability` \
             gives\n{:<17}the verdict (about 30 s an axis at n = 1000)",
            "stability",
            system.n(),
            ""
        );
    } else {
        for (i, line) in sam::stability::summary(system).1.lines().enumerate() {
            let head = if i == 0 { "stability" } else { "" };
            println!("{head:<17}{line}");
        }
    }
    let scales = sam::time_scales::TimeScales::of(system);
    let method = sam::integrate::choose(system.integration(), &scales);
    println!("{}", sam::summary::method_line(&method));
}
