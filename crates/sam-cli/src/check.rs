//! `sam check`: the file validated and its derived quantities printed, without
//! integrating; with `-q` only the verdict. The exit code is the verdict: 0 when `sam run`
//! would go ahead with the file's own settings, 1 when the file is invalid or NOT READY
//! (the work estimate `run`, `compare` and `report` apply would refuse it, [`sam::work`]).
//! The text is the library's ([`sam::check`]), which Python's `System.describe()` returns.

use anyhow::Result;
use sam::check::{details, Verdict};
use sam::model::System;
use std::path::Path;
use std::process::ExitCode;

/// Runs `sam check`: [`ExitCode::SUCCESS`] when the file is ready to integrate,
/// [`ExitCode::FAILURE`] when `run` would refuse it (the verdict line says why).
pub fn cmd_check(file: &Path, quiet: bool) -> Result<ExitCode> {
    // The text is made whole before any of it is printed, under a spinner on a terminal.
    let working = crate::terminal::Working::new(format!("checking {}", file.display()), quiet);
    let system = System::from_file(file)?;
    let text = (!quiet).then(|| details(&system));
    let verdict = Verdict::of(&system);
    drop(working);
    if let Some(text) = text {
        print!("{text}");
    }
    for w in &verdict.warnings {
        eprintln!("{}", sam::summary::wrap(&format!("warning: {w}"), 80, 9));
    }
    print!("{}", verdict.render());
    Ok(if verdict.ready {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
