//! `sam`: the command-line program. A thin layer over the `sam` library: it parses
//! arguments, reports errors and sets the exit code; all the work is in the library.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::integrate::{integrate, Setting, SettingsError, Trajectory};
use sam::linear::LinearModel;
use sam::model::System;
use sam::summary::Summary;
use std::cell::RefCell;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

mod stability;
mod sweep;

/// Attitude motions of torque-free, deformable spacecraft (Roth & Kane's SAM).
///
/// sam revives Roth & Kane's 1976 program SAM. Describe the spacecraft once, in a TOML file (docs/input.md; examples/ has some):
/// `sam check FILE` validates it and prints the derived quantities, `sam run FILE
/// --plot fig.png` integrates it, `sam compare FILE` judges the linearization.
#[derive(Parser, Debug)]
#[command(name = "sam", version, term_width = 80)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Integrate a system and write its motion table (CSV).
    Run(RunArgs),
    /// Run the linear and the exact model and report where the linearization holds.
    Compare(CompareArgs),
    /// Check a system file and print the derived quantities, without integrating.
    Check {
        /// The system file (TOML).
        file: PathBuf,
    },
    /// Plot tables written by `run` or `compare` (overlaid): alpha, q_r, omega, drift.
    Plot {
        /// One or more CSV tables.
        #[arg(required = true, value_name = "TABLE.csv")]
        tables: Vec<PathBuf>,
        /// The image to write: .png or .svg.
        #[arg(short, long, value_name = "FILE.png|.svg", default_value = "plot.png")]
        output: PathBuf,
        /// Title across the top (default: the table names).
        #[arg(long)]
        title: Option<String>,
        /// The system file the tables came from: labels q_r with each coordinate's unit.
        #[arg(long, value_name = "FILE.toml")]
        system: Option<PathBuf>,
    },
    /// Run a system and write a one-page, self-contained HTML report with plots.
    Report(ReportArgs),
    /// Run a design sweep or Monte Carlo of a system on every core (see docs/sweep.md).
    Sweep(sweep::SweepArgs),
    /// Is a simple spin about each principal axis stable? Eigenvalues and a verdict.
    Stability(stability::StabilityArgs),
}

#[derive(Args, Debug)]
struct ReportArgs {
    /// The system file (TOML).
    file: PathBuf,
    /// Folder for report.html and the tables (created if needed).
    #[arg(short, long, value_name = "DIR", default_value = "report")]
    output: PathBuf,
    /// |delta alpha| in degrees for the linear-versus-exact verdict (functions form).
    #[arg(long, value_name = "DEG", default_value_t = sam::compare::DEFAULT_THRESHOLD_DEG)]
    threshold: f64,
    #[command(flatten)]
    overrides: Overrides,
}

#[derive(Args, Debug, Clone)]
struct Overrides {
    /// End time in s (overrides the file's integration.t_end).
    #[arg(long = "t-end", value_name = "T")]
    t_end: Option<f64>,
    /// Output interval in s (overrides the file's integration.dt).
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
    /// Print only the summary (no input echo, no progress bar).
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
enum Model {
    /// SAM's equations, linearized in q (the paper's (46)-(54)).
    Linear,
    /// The exact equations, nonlinear in q (the paper's (16) and (19)); functions form only.
    Exact,
}

#[derive(Args, Debug)]
struct CompareArgs {
    /// The system file (TOML), functions form.
    file: PathBuf,
    /// Folder for linear.csv and exact.csv (created if needed).
    #[arg(short, long, value_name = "DIR", default_value = "compare")]
    output: PathBuf,
    /// |Δα| in degrees beyond which the linearization is judged untrustworthy.
    #[arg(long, value_name = "DEG", default_value_t = sam::compare::DEFAULT_THRESHOLD_DEG)]
    threshold: f64,
    /// Also draw both models and their difference to this .png or .svg file.
    #[arg(long, value_name = "FILE.png|.svg")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    overrides: Overrides,
}

#[derive(Args, Debug)]
struct RunArgs {
    /// The system file (TOML).
    file: PathBuf,
    /// Where to write the table (default: FILE's stem + .csv in the current folder).
    #[arg(short, long, value_name = "OUT.csv")]
    output: Option<PathBuf>,
    /// Which equations to integrate.
    #[arg(long, value_enum, default_value = "linear")]
    model: Model,
    /// Also draw the motion (the paper's Fig. 2 view and more) to this .png or .svg file.
    #[arg(long, value_name = "FILE.png|.svg")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    overrides: Overrides,
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => cmd_run(&args),
        Command::Compare(args) => cmd_compare(&args),
        Command::Check { file } => cmd_check(&file),
        Command::Plot {
            tables,
            output,
            title,
            system,
        } => cmd_plot(&tables, &output, title.as_deref(), system.as_deref()),
        Command::Report(args) => cmd_report(&args),
        Command::Sweep(args) => sweep::cmd_sweep(&args),
        Command::Stability(args) => stability::cmd_stability(&args),
    }
}

/// Loads a system and applies the command-line overrides, re-checking them.
fn load(file: &Path, o: &Overrides) -> Result<System> {
    let system = System::from_file(file)?;
    let mut settings = *system.integration();
    if let Some(t) = o.t_end {
        settings.t_end_s = t;
    }
    if let Some(dt) = o.dt {
        settings.dt_s = dt;
    }
    system
        .with_integration(settings)
        .map_err(|e| anyhow::anyhow!("{}: {}", file.display(), settings_message(&e, o)))
}

/// A settings error blamed on what the user gave: an option, or the file's key. An error of
/// t_end and dt together names the one given on the command line, with the other's source.
fn settings_message(e: &SettingsError, o: &Overrides) -> String {
    let from = |given: bool, option: &str, key: &str| {
        if given {
            option.to_string()
        } else {
            format!("integration.{key} (from the file)")
        }
    };
    let (t_end, dt) = (
        from(o.t_end.is_some(), "--t-end", "t_end"),
        from(o.dt.is_some(), "--dt", "dt"),
    );
    match e {
        SettingsError::DtLongerThanEnd { dt_s, t_end_s } if o.t_end.is_some() && o.dt.is_none() => {
            format!("{t_end} {t_end_s} s is shorter than {dt}, {dt_s} s")
        }
        SettingsError::TooManyRows { rows } if o.t_end.is_some() => format!(
            "{t_end} with {dt} gives {rows:.1e} output rows, more than 10⁸; \
             shorten the run or lengthen the interval"
        ),
        _ if e.setting() == Setting::TEnd => format!("{t_end} {e}"),
        _ if e.setting() == Setting::Dt => format!("{dt} {e}"),
        _ => format!("integration.{} (from the file) {e}", e.setting().key()),
    }
}

fn units(system: &System) -> Vec<sam::units::Unit> {
    sam::units::coordinate_units(system)
}

fn check_threshold(deg: f64) -> Result<()> {
    anyhow::ensure!(
        deg.is_finite() && deg > 0.0,
        "--threshold must be a positive number of degrees, found {deg}"
    );
    Ok(())
}

/// On a terminal (and without --quiet) the input echo; otherwise only the title, so that
/// piped output is the summary alone.
fn intro(system: &System, quiet: bool) {
    if interactive() && !quiet {
        print!("{}", sam::report::echo(system));
        println!();
    } else {
        println!("{}", system.title());
    }
}

fn interactive() -> bool {
    std::io::stdout().is_terminal() && std::io::stderr().is_terminal()
}

/// A progress bar on a terminal (without --quiet): simulated time, rate and ETA of the
/// model being integrated; nothing otherwise. Cleared when dropped.
struct Progress {
    bar: Option<ProgressBar>,
    t_end_s: f64,
    /// The model being integrated and when it started (the rate is per model).
    current: RefCell<(Option<sam::engine::Model>, Instant)>,
}

impl Progress {
    fn new(system: &System, quiet: bool) -> Self {
        let bar = (interactive() && !quiet).then(|| {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} {msg} [{wide_bar}] {percent:>3}% eta {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar
        });
        Progress {
            bar,
            t_end_s: system.integration().t_end_s,
            current: RefCell::new((None, Instant::now())),
        }
    }

    fn update(&self, model: sam::engine::Model, t: f64) {
        let Some(bar) = &self.bar else { return };
        let mut current = self.current.borrow_mut();
        if current.0 != Some(model) {
            *current = (Some(model), Instant::now());
            bar.reset_eta();
        }
        let rate = t / current.1.elapsed().as_secs_f64().max(1e-9);
        bar.set_position(((t / self.t_end_s) * 1000.0) as u64);
        bar.set_message(format!("{model} t = {t:.1} s, {rate:.0} s/s"));
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Integrates with a progress bar on a terminal, silently otherwise.
fn simulate(engine: &dyn Engine, system: &System, quiet: bool) -> Result<Trajectory> {
    let progress = Progress::new(system, quiet);
    Ok(integrate(engine, system.integration(), &mut |t| {
        progress.update(engine.model(), t)
    })?)
}

fn default_output(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "sam".into());
    PathBuf::from(format!("{stem}.csv"))
}

fn cmd_run(args: &RunArgs) -> Result<()> {
    let system = load(&args.file, &args.overrides)?;
    if let Some(p) = &args.plot {
        sam::plot::Format::of(p)?; // a bad extension fails before the run
    }
    // Built before echoing, so that a constants file asked for the exact model fails first.
    let engine: Box<dyn Engine> = match args.model {
        Model::Linear => Box::new(LinearModel::new(&system)),
        Model::Exact => Box::new(ExactModel::new(&system)?),
    };
    intro(&system, args.overrides.quiet);
    let traj = simulate(engine.as_ref(), &system, args.overrides.quiet)?;
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.file));
    sam::output::write_table(&out, &traj.rows, system.coordinates())
        .with_context(|| format!("writing the table for {}", args.file.display()))?;
    if let Some(p) = &args.plot {
        let rigid = sam::compare::rigid_body(&system)?;
        let fig = sam::plot::run_figure(
            system.title(),
            system.date(),
            &traj.rows,
            system.coordinates(),
            &units(&system),
            traj.model,
            Some(&rigid.rows),
        );
        sam::plot::write_figure(&fig, p)?;
    }
    let summary = Summary::of(&traj);
    print!("{}", summary.render(system.coordinates(), &units(&system)));
    println!(
        "steps            {} accepted, {} rejected, {} evaluations",
        traj.accepted_steps, traj.rejected_steps, traj.evaluations
    );
    println!(
        "table            {} ({} rows)",
        out.display(),
        traj.rows.len()
    );
    if let Some(p) = &args.plot {
        println!("plot             {}", p.display());
    }
    for w in summary.warnings() {
        eprintln!("{}", sam::summary::wrap(&format!("warning: {w}"), 80, 9));
    }
    Ok(())
}

fn cmd_check(file: &Path) -> Result<()> {
    let system = System::from_file(file)?;
    print!("{}", sam::report::echo(&system));
    println!();
    print!("{}", sam::report::derived(&system));
    for (i, line) in sam::stability::summary(&system).1.lines().enumerate() {
        let head = if i == 0 { "stability" } else { "" };
        println!("{head:<17}{line}");
    }
    println!("check            OK: ready to integrate");
    Ok(())
}

fn cmd_compare(args: &CompareArgs) -> Result<()> {
    let system = load(&args.file, &args.overrides)?;
    check_threshold(args.threshold)?;
    if let Some(p) = &args.plot {
        sam::plot::Format::of(p)?;
    }
    let quiet = args.overrides.quiet;
    // Fail before echoing or integrating if the exact model is not available.
    let exact_engine = ExactModel::new(&system)?;
    intro(&system, quiet);
    let linear = simulate(&LinearModel::new(&system), &system, quiet)?;
    let exact = simulate(&exact_engine, &system, quiet)?;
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

fn cmd_plot(
    tables: &[PathBuf],
    output: &Path,
    title: Option<&str>,
    system: Option<&Path>,
) -> Result<()> {
    sam::plot::Format::of(output)?;
    let system = system.map(System::from_file).transpose()?;
    let mut read = Vec::with_capacity(tables.len());
    for path in tables {
        let label = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().to_string(),
        );
        read.push((label, sam::output::read_table(path)?));
    }
    let title = title.map_or_else(
        || {
            read.iter()
                .map(|(l, _)| l.as_str())
                .collect::<Vec<_>>()
                .join(" vs ")
        },
        str::to_string,
    );
    if let Some(w) = sam::plot::unrelated_tables(&read) {
        eprintln!("warning: {w}");
    }
    let fig = match &system {
        Some(s) => sam::plot::tables_figure_in_units(&title, &read, s.coordinates(), &units(s)),
        None => sam::plot::tables_figure(&title, &read),
    };
    sam::plot::write_figure(&fig, output)?;
    println!("plot             {}", output.display());
    Ok(())
}

fn cmd_report(args: &ReportArgs) -> Result<()> {
    let system = load(&args.file, &args.overrides)?;
    check_threshold(args.threshold)?;
    let options = sam::report::Options {
        threshold_deg: args.threshold,
        command_line: command_line(),
        input_name: args.file.display().to_string(),
        input_text: std::fs::read_to_string(&args.file)
            .with_context(|| format!("{}: cannot read the file", args.file.display()))?,
    };
    let progress = Progress::new(&system, args.overrides.quiet);
    let report = sam::report::Report::build(&system, &options, &mut |m, t| progress.update(m, t))?;
    drop(progress);
    let page = report.write(&args.output)?;
    println!("report           {}", page.display());
    println!("{}", sam::summary::wrap(&report.verdict(), 80, 9));
    Ok(())
}

/// The command line as typed (program name `sam`), quoted where a shell would need it.
fn command_line() -> String {
    let quote = |a: String| {
        if !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@".contains(c))
        {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    };
    std::iter::once("sam".to_string())
        .chain(std::env::args().skip(1).map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}
