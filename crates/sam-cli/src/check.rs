//! `sam check`: the file validated and its derived quantities printed, without
//! integrating; with `-q` only the verdict.

use anyhow::Result;
use sam::linear::LinearModel;
use sam::model::System;
use std::path::Path;

/// Above this many coordinates `sam check` leaves the stability verdict to `sam stability`.
const CHECK_STABILITY_MAX_N: usize = 200;

/// Runs `sam check`.
pub fn cmd_check(file: &Path, quiet: bool) -> Result<()> {
    let system = System::from_file(file)?;
    if !quiet {
        details(&system);
    }
    let settings = system.integration();
    match sam::equilibrium::Divergence::of(&system) {
        None => println!("check            OK: ready to integrate"),
        Some(d) => {
            let what = format!(
                "warning: {}: {}",
                file.display(),
                d.finding(settings.t_end_s)
            );
            eprintln!("{}", sam::summary::wrap(&what, 80, 9));
            let verdict = if d.is_absurd(settings.t_end_s) {
                format!(
                    "NOT READY: q diverges from q = 0 (see the warning); run, compare and \
                     report refuse it over more than {} e-foldings unless --force. {}",
                    sam::equilibrium::MAX_E_FOLDINGS,
                    d.advice()
                )
            } else {
                "ready to integrate, but q diverges from q = 0 (see the warning)".to_string()
            };
            for (i, line) in sam::summary::wrap(&verdict, 63, 0).lines().enumerate() {
                let head = if i == 0 { "check" } else { "" };
                println!("{head:<17}{line}");
            }
        }
    }
    Ok(())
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
