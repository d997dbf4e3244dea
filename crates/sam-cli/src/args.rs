//! The command line: every command's arguments (clap derive), and the line as typed.
//!
//! Numeric options accept values starting with a hyphen (`--dt -1`, `--rtol -1e-8`), so
//! that the library's check names what is wrong ("--dt must be a positive number") rather
//! than clap taking `-1` for a flag.

use clap::{Args, Parser, Subcommand, ValueEnum};
use sam::integrate::Method;
use sam::overrides::SettingsOverrides;
use std::path::PathBuf;

/// Attitude motions of torque-free, deformable spacecraft (Roth & Kane's SAM).
///
/// sam revives Roth & Kane's 1976 program SAM. Describe the spacecraft once, in a TOML file (docs/input.md; examples/ has some):
/// `sam check FILE` validates it and prints the derived quantities, `sam run FILE
/// --plot fig.png` integrates it, `sam compare FILE` judges the linearization.
#[derive(Parser, Debug)]
#[command(name = "sam", version, term_width = 80)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Integrate a system and write its motion table (CSV).
    Run(RunArgs),
    /// Run the linear and the exact model and report where the linearization holds.
    Compare(CompareArgs),
    /// Check a system file and print the derived quantities, without integrating; exit
    /// code 0 if `run` would go ahead with the file's settings, 1 if the file is invalid or
    /// NOT READY (the work estimate would refuse it).
    Check {
        /// The system file (TOML).
        file: PathBuf,
        /// Print only the verdict line (no input echo, derived quantities or
        /// stability); warnings and errors still go to stderr, and the exit code says
        /// whether the file is ready to integrate.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Plot tables written by `run` or `compare` (overlaid): alpha, q_r, omega, drift.
    Plot(PlotArgs),
    /// Run a system and write a one-page, self-contained HTML report with plots.
    Report(ReportArgs),
    /// Run a design sweep or Monte Carlo of a system on every core (see docs/sweep.md).
    Sweep(SweepArgs),
    /// Is a simple spin about each principal axis stable? Eigenvalues and a verdict.
    Stability(StabilityArgs),
}

/// Integration settings and verbosity, shared by the commands that integrate one system.
#[derive(Args, Debug, Clone)]
pub struct Overrides {
    /// End time in s (overrides the file's integration.t_end).
    #[arg(long = "t-end", value_name = "T", allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// Output interval in s (overrides the file's integration.dt).
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub dt: Option<f64>,
    #[command(flatten)]
    pub tolerances: Tolerances,
    /// Run even if the work estimate finds the run absurd (more than 2·10⁷ rows, or more
    /// than 10⁸ steps forced by the fastest time scale); also lifts the step budget
    /// (docs/output.md, "Bounded work").
    #[arg(long)]
    pub force: bool,
    /// Print only the summary (no input echo, no progress bar).
    #[arg(long, short)]
    pub quiet: bool,
}

/// The integrator's tolerances (overriding the file's), for every command that integrates.
#[derive(Args, Debug, Clone, Copy)]
pub struct Tolerances {
    /// Relative tolerance of the integrator, between 1e-14 and 1e-2 (overrides the
    /// file's integration.rtol).
    #[arg(long, value_name = "RTOL", allow_hyphen_values = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the integrator, between 1e-30 and 1e-2 (overrides the file's
    /// integration.atol).
    #[arg(long, value_name = "ATOL", allow_hyphen_values = true)]
    pub atol: Option<f64>,
    /// Integration method (overrides the file's integration.method): auto picks kvaerno5
    /// when the model is stiff, whatever dt (docs/integration.md).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
}

/// `--method`: the integration method.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// DOP853 unless the model is stiff (docs/integration.md), then Kvaerno5.
    Auto,
    /// Dormand-Prince 8(5,3), explicit.
    Dop853,
    /// Backward differentiation formulas (orders 1-5), implicit: for stiff, well-damped
    /// models.
    Bdf,
    /// ESDIRK34 (order 3, L-stable), implicit: for stiff models, lightly damped ones too.
    Esdirk34,
    /// Kvaerno's ESDIRK 5(4) (order 5, L-stable), implicit: for stiff models at tight
    /// tolerances.
    Kvaerno5,
}

impl MethodArg {
    /// The library's method.
    pub fn method(self) -> Method {
        match self {
            MethodArg::Auto => Method::Auto,
            MethodArg::Dop853 => Method::Dop853,
            MethodArg::Bdf => Method::Bdf,
            MethodArg::Esdirk34 => Method::Esdirk34,
            MethodArg::Kvaerno5 => Method::Kvaerno5,
        }
    }
}

impl Overrides {
    /// The settings given, for [`sam::overrides::load`].
    pub fn settings(&self) -> SettingsOverrides {
        SettingsOverrides {
            t_end_s: self.t_end,
            dt_s: self.dt,
            ..self.tolerances.settings()
        }
    }
}

impl Tolerances {
    /// The tolerances given, as settings overrides.
    pub fn settings(&self) -> SettingsOverrides {
        SettingsOverrides {
            rtol: self.rtol,
            atol: self.atol,
            method: self.method.map(MethodArg::method),
            ..SettingsOverrides::default()
        }
    }
}

/// Which equations `sam run` integrates.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Model {
    /// SAM's equations, linearized in q (the paper's (46)-(54)).
    Linear,
    /// The exact equations, nonlinear in q (the paper's (16) and (19)); functions form only.
    Exact,
}

/// Arguments of `sam run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The system file (TOML).
    pub file: PathBuf,
    /// Where to write the table (default: FILE's stem + .csv in the current folder).
    #[arg(short, long, value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Which equations to integrate.
    #[arg(long, value_enum, default_value = "linear")]
    pub model: Model,
    /// Also draw the motion (the paper's Fig. 2 view and more) to this .png or .svg file.
    #[arg(long, value_name = "FILE.png|.svg")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

impl RunArgs {
    /// The table to write: -o, or FILE's stem + .csv in the current folder.
    pub fn output_path(&self) -> PathBuf {
        self.output.clone().unwrap_or_else(|| {
            let stem = self
                .file
                .file_stem()
                .map(|s| s.to_string_lossy().to_string());
            PathBuf::from(format!("{}.csv", stem.as_deref().unwrap_or("sam")))
        })
    }
}

/// Checks --threshold: a positive number of degrees below 180 (α is an angle from 0° to
/// 180°, so |Δα| can never exceed 180°, and a threshold of 180 or more would judge every
/// run trustworthy, however far the models part).
pub fn check_threshold(deg: f64) -> anyhow::Result<()> {
    let written = sam::units::written(deg);
    anyhow::ensure!(
        deg.is_finite() && deg > 0.0,
        "--threshold must be a positive number of degrees, found {written}"
    );
    anyhow::ensure!(
        deg < 180.0,
        "--threshold must be below 180 (degrees), found {written}: alpha is an angle from 0 \
         to 180 degrees, so |delta alpha| can never exceed {written} and every run would be \
         judged trustworthy"
    );
    Ok(())
}

/// Arguments of `sam compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The system file (TOML), functions form.
    pub file: PathBuf,
    /// Folder for linear.csv and exact.csv (created if needed).
    #[arg(short, long, value_name = "DIR", default_value = "compare")]
    pub output: PathBuf,
    /// |Δα| in degrees beyond which the linearization is judged untrustworthy.
    #[arg(long, value_name = "DEG", default_value_t = sam::compare::DEFAULT_THRESHOLD_DEG, allow_hyphen_values = true)]
    pub threshold: f64,
    /// Also draw both models and their difference to this .png or .svg file.
    #[arg(long, value_name = "FILE.png|.svg")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Arguments of `sam plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// One or more CSV tables.
    #[arg(required = true, value_name = "TABLE.csv")]
    pub tables: Vec<PathBuf>,
    /// The image to write: .png or .svg.
    #[arg(short, long, value_name = "FILE.png|.svg", default_value = "plot.png")]
    pub output: PathBuf,
    /// Title across the top (default: the table names).
    #[arg(long)]
    pub title: Option<String>,
    /// The system file the tables came from: labels q_r with each coordinate's unit.
    #[arg(long, value_name = "FILE.toml")]
    pub system: Option<PathBuf>,
    /// Print nothing on stdout (not the plot's path); warnings and errors still go to
    /// stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `sam report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// The system file (TOML).
    pub file: PathBuf,
    /// Folder for report.html and the tables (created if needed).
    #[arg(short, long, value_name = "DIR", default_value = "report")]
    pub output: PathBuf,
    /// |delta alpha| in degrees for the linear-versus-exact verdict (functions form).
    #[arg(long, value_name = "DEG", default_value_t = sam::compare::DEFAULT_THRESHOLD_DEG, allow_hyphen_values = true)]
    pub threshold: f64,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Arguments of `sam sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// The sweep file (TOML, see docs/sweep.md); with --merge, the shard tables to join.
    #[arg(required = true, value_name = "SWEEP.toml | PART.csv")]
    pub inputs: Vec<PathBuf>,
    /// The table to write; rerunning resumes it (default: SWEEP's stem + .csv, or
    /// + .shard-K-of-N.csv with --shard).
    #[arg(short, long, value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Also keep every case's motion table in this folder.
    #[arg(long, value_name = "DIR")]
    pub tables: Option<PathBuf>,
    /// Worker threads (default: RAYON_NUM_THREADS, else every core).
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = thread_count)]
    pub threads: Option<usize>,
    /// Run only the K-th of N equal slices of the cases (1 <= K <= N), for job arrays.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Draw the table: metrics against a 1-D grid, a heat map over a 2-D grid, or
    /// histograms (Monte Carlo); .png or .svg.
    #[arg(long, value_name = "FIG.png|.svg")]
    pub plot: Option<PathBuf>,
    /// The metric of the heat map (a column of the table).
    #[arg(long, value_name = "NAME", default_value = "alpha_final_deg")]
    pub metric: String,
    /// Join the shard tables PART... into -o OUT.csv (the same bytes as one whole run).
    #[arg(long)]
    pub merge: bool,
    #[command(flatten)]
    pub tolerances: Tolerances,
    /// Run even if the work estimate finds the sweep absurd (more than 10⁶ cases, a case
    /// of more than 2·10⁷ rows or 10⁸ stability-forced steps, more than 10¹⁰ rows or steps
    /// in all); also lifts each case's step budget (docs/sweep.md, "Bounded work").
    #[arg(long)]
    pub force: bool,
    /// Print only the summary (no progress bar).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `sam stability`.
#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// The system file (TOML).
    pub file: PathBuf,
    /// Analyse only the spin about this principal axis (1, 2 or 3).
    #[arg(long, value_name = "1|2|3", allow_hyphen_values = true, value_parser = axis_number)]
    pub axis: Option<usize>,
    /// Spin rate in rad/s (default: |omega(0)| of the file).
    #[arg(long, value_name = "RATE", allow_hyphen_values = true)]
    pub spin: Option<f64>,
    /// Design chart: vary a parameter, initial condition or `spin` over N values
    /// (`:log` for geometric spacing); give once or twice. Needs -o.
    #[arg(long, value_name = "NAME=LO..HI:N[:log]")]
    pub vary: Vec<String>,
    /// The chart's table (CSV), with --vary.
    #[arg(short, long, value_name = "CHART.csv")]
    pub output: Option<PathBuf>,
    /// Also draw the chart (line or heat map with the stability boundary): .png or .svg.
    #[arg(long, value_name = "FIG.png|.svg")]
    pub plot: Option<PathBuf>,
    /// Print the analysis (or the chart's summary) without the system's title first, as
    /// `run -q` prints its summary; errors still go to stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The command line as typed (program name `sam`), quoted where a shell would need it.
pub fn command_line() -> String {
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

/// Reads `--threads`: a whole number of at least 1 (`-1` gets this message, not clap's tip
/// to write `-- -1`).
/// `--axis`: 1, 2 or 3 (clap's own words for a non-number would be "invalid digit found
/// in string").
fn axis_number(text: &str) -> Result<usize, String> {
    match text.trim() {
        "1" => Ok(1),
        "2" => Ok(2),
        "3" => Ok(3),
        other => Err(format!("must be 1, 2 or 3, found {other:?}")),
    }
}

fn thread_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<i64>() {
        Ok(n) if n >= 1 => usize::try_from(n).map_err(|_| format!("{n} is too many")),
        Ok(n) => Err(format!("must be at least 1, found {n}")),
        Err(_) => Err(format!(
            "must be a whole number of at least 1, found {text:?}"
        )),
    }
}
