//! `sam`: the command-line program. A thin layer over the `sam` library: it parses
//! arguments ([`args`]), calls the library, prints; `main` reports errors and sets the
//! exit code.

use anyhow::{Context, Result};
use args::{Cli, Command, CompareArgs, PlotArgs, ReportArgs};
use clap::Parser;
use sam::exact::ExactModel;
use sam::overrides::load;
use sam::target::{check_file, check_folder};
use sam::units::coordinate_units as units;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use terminal::{intro, Progress};

mod args;
mod check;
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
        Ok(code) => code,
        Err(err) => match err.downcast_ref::<signals::Interrupted>() {
            Some(stopped) => {
                eprintln!("{}", terminal::for_stderr(&stopped.to_string()));
                ExitCode::from(stopped.code)
            }
            None => {
                let message = format!("error: {}", plain_chain(&err));
                eprintln!("{}", terminal::for_stderr(&message));
                ExitCode::FAILURE
            }
        },
    }
}

/// The error and its causes joined by ": " (as `{:#}` joins them), the operating system's
/// reasons in plain words ([`sam::error::plain_io`]).
fn plain_chain(err: &anyhow::Error) -> String {
    err.chain()
        .map(|cause| match cause.downcast_ref::<std::io::Error>() {
            Some(io) => sam::error::plain_io(io),
            None => cause.to_string(),
        })
        .collect::<Vec<_>>()
        .join(": ")
}

/// The command's work; its exit code when it ends without an error (`sam check`'s says
/// whether the file is ready, every other command's is 0).
fn run() -> Result<ExitCode> {
    let done = match Cli::parse().command {
        Command::Check { file, quiet } => return check::cmd_check(&file, quiet),
        Command::Run(args) => run::cmd_run(&args),
        Command::Compare(args) => cmd_compare(&args),
        Command::Plot(args) => cmd_plot(&args),
        Command::Report(args) => cmd_report(&args),
        Command::Sweep(args) => sweep::cmd_sweep(&args),
        Command::Stability(args) => stability::cmd_stability(&args),
    };
    done.map(|()| ExitCode::SUCCESS)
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
        sam::plot::Format::of(p).map_err(|e| anyhow::anyhow!("--plot {e}"))?;
        check_file("--plot", p, inputs)?;
        let mut all = others.to_vec();
        all.push(("--plot", p));
        sam::target::check_distinct(&all)?;
    }
    Ok(())
}

fn cmd_compare(args: &CompareArgs) -> Result<()> {
    // As in `sam run`: a signal during the set-up ends sam at once (nothing is written yet).
    let signals = signals::Signals::install()?;
    let setup = signals::AtOnce::install(format!(
        "the comparison was being set up; nothing was computed or written in {}",
        args.output.display()
    ))?;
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
    setup.writing();
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating the output folder {}", args.output.display()))?;
    let tables = [
        args.output.join("linear.csv"),
        args.output.join("exact.csv"),
    ];
    let stop = || signals.stop();
    let progress = Progress::new(&system, quiet);
    let mut tell = |t: f64| progress.update(sam::engine::Model::Exact, t);
    let mut control = sam::integrate::Control {
        max_steps: sam::work::Estimate::max_steps(force),
        stop: &stop,
        progress: &mut tell,
    };
    let pair = sam::compare::to_tables(
        &system,
        &exact_engine,
        system.integration(),
        [&tables[0], &tables[1]],
        args.threshold,
        &mut control,
    );
    drop(progress);
    let pair = pair?;
    if !pair.complete {
        signals.check(|signal| {
            format!(
                "interrupted by {signal} at t = {} s: {}; {}, nor the plot or the verdict",
                sam::units::num(pair.summaries[0].t_end_s, 10),
                kept_partial(pair.rows, &pair.tables),
                crate::run::not_written(&[&tables[0], &tables[1]])
            )
        })?;
        anyhow::bail!("compare stopped before t_end");
    }
    let names = system.coordinates();
    let units = units(&system);
    for summary in &pair.summaries {
        print!("{}", summary.render(names, &units));
        println!();
    }
    let c = &pair.differences;
    print!("{}", c.render(names, &units));
    let method = sam::integrate::choose(
        system.integration(),
        &sam::time_scales::TimeScales::of(&system),
    );
    println!("{}", sam::summary::method_line(&method));
    if let Some(p) = &args.plot {
        // A signal while the plot is drawn ends sam at once: the tables are kept, whole.
        let kept = format!(
            "the tables {} and {} are complete",
            pair.tables[0].display(),
            pair.tables[1].display()
        );
        signals::plot_at_once(&signals, p, &kept, || {
            let fig = sam::plot::compare_figure_of_tables(
                system.title(),
                system.date(),
                [&pair.tables[0], &pair.tables[1]],
                &pair.table_stats(),
                c.threshold_deg,
                &units,
            )?;
            Ok(sam::plot::render_figure(&fig, p)?)
        })?;
        println!("plot             {}", p.display());
    }
    println!(
        "tables           {} and {}",
        tables[0].display(),
        tables[1].display()
    );
    println!("{}", sam::summary::wrap(&c.verdict(), 80, 9));
    Ok(())
}

/// "the 12 rows computed of each model are kept in A.partial and B.partial".
fn kept_partial(rows: u64, partial: &[PathBuf]) -> String {
    let kept: Vec<String> = partial.iter().map(|p| p.display().to_string()).collect();
    format!(
        "the {} computed of each model {} kept in {}",
        sam::units::count(rows, "row", "rows"),
        sam::units::is_are(rows),
        kept.join(" and ")
    )
}

fn cmd_plot(args: &PlotArgs) -> Result<()> {
    let output = &args.output;
    sam::plot::Format::of(output).map_err(|e| anyhow::anyhow!("-o {e}"))?;
    let mut inputs: Vec<&Path> = args.tables.iter().map(PathBuf::as_path).collect();
    inputs.extend(args.system.as_deref());
    check_file("-o", output, &inputs)?;
    // A signal while the tables are read and drawn ends sam at once (nothing of the plot
    // exists yet, not even its .partial); one during the write is let be, so the plot is
    // written whole.
    let watcher = signals::AtOnce::install("the plot was not drawn".into())?;
    let (bytes, warning) = sam::plot::render_tables(
        &args.tables,
        output,
        args.system.as_deref(),
        args.title.as_deref(),
    )?;
    watcher.writing();
    sam::output::write_atomic(output, &bytes)?;
    for w in warning.iter().flat_map(|w| w.lines()) {
        eprintln!("{}", terminal::for_stderr(&format!("warning: {w}")));
    }
    if !args.quiet {
        println!("plot             {}", output.display());
    }
    Ok(())
}

fn cmd_report(args: &ReportArgs) -> Result<()> {
    // As in `sam run`: a signal during the set-up ends sam at once (nothing is written yet).
    let signals = signals::Signals::install()?;
    let setup = signals::AtOnce::install(format!(
        "the report was being set up; nothing was computed or written in {}",
        args.output.display()
    ))?;
    let system = load(&args.file, &args.overrides.settings())?;
    args::check_threshold(args.threshold)?;
    let written = ["report.html", "linear.csv", "exact.csv"];
    check_folder("-o", &args.output, &written, &[&args.file])?;
    let options = sam::report::Options {
        threshold_deg: args.threshold,
        command_line: args::command_line(),
        input_name: args.file.display().to_string(),
        input_text: sam::input::read::read_text(&args.file, &args.file.display().to_string())?,
        max_steps: sam::work::Estimate::max_steps(args.overrides.force),
    };
    run::check_work(&args.file, &system, args.overrides.force)?;
    setup.writing();
    let progress = Progress::new(&system, args.overrides.quiet);
    let report = sam::report::Report::write(
        &system,
        &options,
        &args.output,
        &|| signals.stop(),
        &mut |m, t| progress.update(m, t),
    );
    drop(progress);
    let report = report?;
    let Ok(page) = report.page() else {
        signals.check(|signal| match report.stopped {
            Some((_, t_s)) if !report.tables_complete => format!(
                "interrupted by {signal} at t = {} s: {}; the report page was not written",
                sam::units::num(t_s, 10),
                kept_partial(report.rows, &report.tables)
            ),
            _ => format!(
                "interrupted by {signal}: the tables are complete ({}); the report page was \
                 not written",
                report
                    .tables
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?;
        anyhow::bail!("the report stopped before its page was written");
    };
    println!("report           {}", page.display());
    println!("{}", sam::summary::wrap(&report.verdict(), 80, 9));
    Ok(())
}
