//! `sam`: the command-line program. A thin layer over the `sam` library: it parses
//! arguments ([`args`]), calls the library, prints; `main` reports errors and sets the
//! exit code.

use anyhow::{Context, Result};
use args::{Cli, Command, CompareArgs, PlotArgs, ReportArgs};
use clap::Parser;
use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::linear::LinearModel;
use sam::model::System;
use sam::overrides::load;
use sam::summary::Summary;
use sam::target::{check_file, check_folder};
use sam::units::coordinate_units as units;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use terminal::{intro, simulate, Progress};

mod args;
mod run;
mod signals;
mod stability;
mod sweep;
mod terminal;

fn main() -> ExitCode {
    // A closed pipe (`sam check FILE | head`) ends sam quietly, as it ends other Unix
    // tools, instead of a panic in `println!`: Rust ignores SIGPIPE unless told otherwise.
    // SAFETY: restoring the default disposition of one signal, before any thread starts.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => match err.downcast_ref::<signals::Interrupted>() {
            Some(stopped) => {
                eprintln!("{stopped}");
                ExitCode::from(stopped.code)
            }
            None => {
                eprintln!("error: {err:#}");
                ExitCode::FAILURE
            }
        },
    }
}

fn run() -> Result<()> {
    match Cli::parse().command {
        Command::Run(args) => run::cmd_run(&args),
        Command::Compare(args) => cmd_compare(&args),
        Command::Check { file } => cmd_check(&file),
        Command::Plot(args) => cmd_plot(&args),
        Command::Report(args) => cmd_report(&args),
        Command::Sweep(args) => sweep::cmd_sweep(&args),
        Command::Stability(args) => stability::cmd_stability(&args),
    }
}

/// A plot's path checked before any work: its format (by extension), then as a target,
/// then against the command's other outputs `others` (option, path), which it must not
/// replace.
pub(crate) fn check_plot(
    plot: Option<&Path>,
    inputs: &[&Path],
    others: &[(&str, &Path)],
) -> Result<()> {
    if let Some(p) = plot {
        sam::plot::Format::of(p)?;
        check_file("--plot", p, inputs)?;
        let mut all = others.to_vec();
        all.push(("--plot", p));
        sam::target::check_distinct(&all)?;
    }
    Ok(())
}

fn cmd_check(file: &Path) -> Result<()> {
    let system = System::from_file(file)?;
    print!("{}", sam::report::echo(&system));
    println!();
    print!("{}", sam::report::derived(&system));
    println!(
        "{:<17}{}",
        "linear engine",
        LinearModel::new(&system).engine_choice()
    );
    for (i, line) in sam::stability::summary(&system).1.lines().enumerate() {
        let head = if i == 0 { "stability" } else { "" };
        println!("{head:<17}{line}");
    }
    let scales = sam::time_scales::TimeScales::of(&system);
    let method = sam::integrate::choose(system.integration(), &scales);
    println!("{}", sam::summary::method_line(&method));
    println!("check            OK: ready to integrate");
    Ok(())
}

fn cmd_compare(args: &CompareArgs) -> Result<()> {
    let system = load(&args.file, &args.overrides.settings())?;
    args::check_threshold(args.threshold)?;
    check_folder(
        "-o",
        &args.output,
        &["linear.csv", "exact.csv"],
        &[&args.file],
    )?;
    check_plot(args.plot.as_deref(), &[&args.file], &[])?;
    let quiet = args.overrides.quiet;
    // Fail before echoing or integrating if the exact model is not available.
    let exact_engine = ExactModel::new(&system)?;
    intro(&system, quiet);
    let force = args.overrides.force;
    run::check_work(&args.file, &system, force)?;
    let max_steps = sam::work::Estimate::max_steps(force);
    let mut runs = Vec::with_capacity(2);
    let signals = signals::Signals::install()?;
    let stop = || signals.stop();
    for engine in [&LinearModel::new(&system) as &dyn Engine, &exact_engine] {
        let run = simulate(engine, &system, quiet, max_steps, &stop)?;
        signals.check(|signal| interrupted(signal, &run))?;
        runs.push(run);
    }
    let [linear, exact] = <[_; 2]>::try_from(runs).map_err(|_| anyhow::anyhow!("two runs"))?;
    let c = sam::compare::Comparison::of(linear, exact, args.threshold);
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating the output folder {}", args.output.display()))?;
    let names = system.coordinates();
    sam::output::write_table(&args.output.join("linear.csv"), &c.linear.rows, names)?;
    sam::output::write_table(&args.output.join("exact.csv"), &c.exact.rows, names)?;
    let units = units(&system);
    for traj in [&c.linear, &c.exact] {
        print!("{}", Summary::of(traj).render(names, &units));
        println!();
    }
    print!("{}", c.render(names, &units));
    let method = sam::integrate::choose(
        system.integration(),
        &sam::time_scales::TimeScales::of(&system),
    );
    println!("{}", sam::summary::method_line(&method));
    if let Some(p) = &args.plot {
        let fig = sam::plot::compare_figure(system.title(), system.date(), &c, names, &units);
        sam::plot::write_figure(&fig, p)?;
        println!("plot             {}", p.display());
    }
    println!(
        "tables           {} and {}",
        args.output.join("linear.csv").display(),
        args.output.join("exact.csv").display()
    );
    println!("{}", sam::summary::wrap(&c.verdict(), 80, 9));
    Ok(())
}

/// What `sam compare` says when a signal stopped `run`.
fn interrupted(signal: &str, run: &sam::integrate::Trajectory) -> String {
    format!(
        "interrupted by {signal} at t = {} s of the {} model: nothing was written (compare \
         writes its tables and plot only once both models are complete)",
        sam::units::num(run.rows.last().map_or(0.0, |r| r.t_s), 10),
        run.model
    )
}

fn cmd_plot(args: &PlotArgs) -> Result<()> {
    let output = &args.output;
    sam::plot::Format::of(output)?;
    let mut inputs: Vec<&Path> = args.tables.iter().map(PathBuf::as_path).collect();
    inputs.extend(args.system.as_deref());
    check_file("-o", output, &inputs)?;
    let warning = sam::plot::plot_tables(
        &args.tables,
        output,
        args.system.as_deref(),
        args.title.as_deref(),
    )?;
    if let Some(w) = warning {
        eprintln!("warning: {w}");
    }
    println!("plot             {}", output.display());
    Ok(())
}

fn cmd_report(args: &ReportArgs) -> Result<()> {
    let system = load(&args.file, &args.overrides.settings())?;
    args::check_threshold(args.threshold)?;
    let written = ["report.html", "linear.csv", "exact.csv"];
    check_folder("-o", &args.output, &written, &[&args.file])?;
    let options = sam::report::Options {
        threshold_deg: args.threshold,
        command_line: args::command_line(),
        input_name: args.file.display().to_string(),
        input_text: std::fs::read_to_string(&args.file)
            .with_context(|| format!("{}: cannot read the file", args.file.display()))?,
        max_steps: sam::work::Estimate::max_steps(args.overrides.force),
    };
    run::check_work(&args.file, &system, args.overrides.force)?;
    let signals = signals::Signals::install()?;
    let progress = Progress::new(&system, args.overrides.quiet);
    let report = sam::report::Report::build(&system, &options, &|| signals.stop(), &mut |m, t| {
        progress.update(m, t)
    });
    drop(progress);
    let report = match report {
        Err(sam::SamError::Stopped { model, t_s }) => {
            signals.check(|signal| {
                format!(
                    "interrupted by {signal} at t = {} s of the {model} model: nothing was \
                     written (report writes its page and tables only once every run is complete)",
                    sam::units::num(t_s, 10)
                )
            })?;
            anyhow::bail!("stopped at t = {t_s} s of the {model} model")
        }
        other => other?,
    };
    let page = report.write(&args.output)?;
    println!("report           {}", page.display());
    println!("{}", sam::summary::wrap(&report.verdict(), 80, 9));
    Ok(())
}
