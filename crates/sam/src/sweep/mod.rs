//! Design sweeps and Monte Carlo: many cases of one system file, on every core.
//!
//! The pieces, each usable alone (the Python bindings map them onto Dask workers):
//!
//! 1. [`SweepPlan::from_file`] reads a sweep file ([`spec`]), checks it and its system
//!    file, and fixes the list of cases ([`cases`]): a deterministic function of the files.
//! 2. [`SweepPlan::case`] gives case `i` (its index and values); [`Shard::range`] a
//!    deterministic slice of the list.
//! 3. [`run_case`] runs one case and returns its [`CaseRow`]: pure, independent of every
//!    other case.
//! 4. [`table::row_line`] formats a row; [`table::assemble`] sorts lines into the table.
//!
//! [`run`] does all of it for one shard on a rayon pool, appending rows to the table on disk
//! as they finish ([`store`]), so an interrupted sweep resumes where it stopped.
//!
//! ```
//! use sam::sweep::{run_case, table, SweepPlan};
//! let sweep = r#"
//! system = "nutation_damper.toml"
//! t_end = 20.0
//! [vary]
//! mu = [50.0, 100.0]
//! "#;
//! let plan = SweepPlan::from_parts(sweep, "s.toml", sam::problems::NUTATION_DAMPER, "nutation_damper.toml").unwrap();
//! assert_eq!(plan.len(), 2);
//! let row = run_case(&plan, 1);
//! assert_eq!(row.values, vec![100.0]);
//! let line = table::row_line(&plan, &row);
//! assert!(line.starts_with(b"1,100.0,ok,"));
//! ```

pub mod cases;
pub mod estimate;
pub mod metrics;
pub mod plot;
pub mod spec;
pub mod store;
pub mod table;

pub use cases::{Case, Dist, Shard, Var, VarKind};
pub use metrics::{run_case, run_case_forced, run_case_with, CaseOptions, CaseRow, Metrics};

use crate::error::escape_controls;
use crate::input::RawSystem;
use serde::Deserialize;
use std::path::PathBuf;
use std::sync::Mutex;

/// Which equations each case integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelChoice {
    /// SAM's linearized equations.
    Linear,
    /// The exact equations (functions form only).
    Exact,
    /// Both; the row's figures are the exact model's, plus max |Δα|.
    Both,
}

impl ModelChoice {
    /// As written in the sweep file: "linear", "exact" or "both".
    pub fn name(&self) -> &'static str {
        match self {
            ModelChoice::Linear => "linear",
            ModelChoice::Exact => "exact",
            ModelChoice::Both => "both",
        }
    }
}

/// A checked sweep: the system file as written, what varies, and how each case runs.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The sweep file (for messages and the sidecar).
    pub file: String,
    /// The system file it names.
    pub system_file: String,
    /// The system file as written, with the sweep's t_end and dt applied.
    pub base: RawSystem,
    /// Coordinate names of the system.
    pub coordinates: Vec<String>,
    /// The varied quantities, in the order of the file.
    pub vars: Vec<Var>,
    /// Draws per grid point (`cases`; 1 without draws).
    pub cases_per_point: usize,
    /// Seed of the draws.
    pub seed: Option<u64>,
    /// Which model runs.
    pub model: ModelChoice,
    /// Threshold of the `t_cross_s` column, deg.
    pub alpha_threshold_deg: Option<f64>,
    /// Whether rows carry a stability verdict.
    pub stability: bool,
    /// `sha256:…` of the sweep file and the system file.
    pub hash: String,
    /// The sweep file's text (to rebuild the same plan elsewhere with
    /// [`SweepPlan::from_parts`], e.g. on a cluster worker).
    pub text: String,
    /// The system file's text.
    pub system_text: String,
}

impl SweepPlan {
    /// The same sweep with every case's integrator tolerances overridden (`sam sweep
    /// --rtol/--atol`), checked as the system file's are. They become part of the hash,
    /// so a table started under other tolerances is neither resumed nor merged. (They are
    /// not in [`SweepPlan::text`]: a plan rebuilt from its texts has the file's.)
    pub fn with_tolerances(
        mut self,
        tolerances: &crate::overrides::SettingsOverrides,
    ) -> Result<SweepPlan, SweepError> {
        if tolerances.rtol.is_none() && tolerances.atol.is_none() && tolerances.method.is_none() {
            return Ok(self);
        }
        let system = crate::model::System::from_raw(&self.base, &self.system_file)?;
        let checked = tolerances
            .apply(system)
            .map_err(|e| SweepError::Sam(crate::SamError::Settings(Box::new(e))))?;
        let settings = checked.integration();
        self.base.integration.rtol = Some(settings.rtol);
        self.base.integration.atol = Some(settings.atol);
        self.base.integration.method = Some(settings.method.name().to_string());
        use sha2::{Digest, Sha256};
        let mut hasher = Sha256::new();
        hasher.update(self.hash.as_bytes());
        hasher.update(format!(
            "\0rtol={:e}\0atol={:e}{}",
            settings.rtol,
            settings.atol,
            match tolerances.method {
                Some(m) => format!("\0method={m}"),
                None => String::new(),
            }
        ));
        self.hash = format!("sha256:{:x}", hasher.finalize());
        Ok(self)
    }
}

/// `sha256:…` of the sweep file and its system file alone (the plan's hash without the
/// `--rtol/--atol/--method` of [`SweepPlan::with_tolerances`]), so that a refused resume can
/// tell changed files from changed options.
fn files_hash(plan: &SweepPlan) -> String {
    use sha2::{Digest, Sha256};
    let mut hasher = Sha256::new();
    hasher.update(plan.text.as_bytes());
    hasher.update([0u8]);
    hasher.update(plan.system_text.as_bytes());
    format!("sha256:{:x}", hasher.finalize())
}

/// The integrator options every case runs with, as a resume refusal shows them:
/// `rtol = 1e-8, atol = 1e-9, method = auto` (`as in the system file` for those not set).
fn integration_options(plan: &SweepPlan) -> String {
    let i = &plan.base.integration;
    let or_file = |v: Option<String>| v.unwrap_or_else(|| "as in the system file".into());
    format!(
        "rtol = {}, atol = {}, method = {}",
        or_file(i.rtol.map(|v| format!("{v:e}"))),
        or_file(i.atol.map(|v| format!("{v:e}"))),
        or_file(i.method.clone())
    )
}

/// Why a sweep cannot run. Each names the file (and field) at fault.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A field of the sweep file has a wrong value. Control characters (of a `[vary]`
    /// name, a key) are shown escaped, as in every input error.
    #[error(
        "{file}: field `{}`: {}",
        escape_controls(field),
        escape_controls(reason)
    )]
    Field {
        /// The sweep file.
        file: String,
        /// The field, e.g. `vary.mu`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A varied name is not in the system file.
    #[error(
        "{file}: field `{}`: {}",
        escape_controls(field),
        escape_controls(&offer.to_string())
    )]
    Name {
        /// The sweep file.
        file: String,
        /// The field.
        field: String,
        /// What the system file offers instead (displayed, not chained: a field named
        /// `source` would be printed twice by an error chain).
        offer: Box<crate::overrides::OverrideError>,
    },
    /// A file (the sweep file, its system file, a sidecar) cannot be read or parsed, the
    /// system file does not pass its checks, or an output cannot be written.
    #[error(transparent)]
    Sam(#[from] crate::SamError),
    /// A sweep plot is not drawn: no case finished, or none gives a finite value to plot.
    #[error("--plot {file}: not drawn: {reason}")]
    NoPlot {
        /// The figure asked for.
        file: String,
        /// Why there is nothing to draw.
        reason: String,
    },
    /// An existing table cannot be resumed.
    #[error("{file}: {reason}")]
    Resume {
        /// The table.
        file: String,
        /// Why.
        reason: String,
    },
    /// Shard tables cannot be merged.
    #[error("{file}: {reason}")]
    Merge {
        /// The part at fault.
        file: String,
        /// Why.
        reason: String,
    },
    /// More worker threads were asked for than [`max_threads`].
    #[error(
        "{origin} {threads}: a sweep starts at most {limit} threads here ({MAX_THREADS_PER_CORE} \
         for each of this machine's {cores} cores); its cases are CPU-bound, so more threads \
         than cores only slow it"
    )]
    TooManyThreads {
        /// Threads asked for.
        threads: usize,
        /// Where they were asked for: `--threads`, Python's `threads=`, or `RAYON_NUM_THREADS`.
        origin: &'static str,
        /// [`max_threads`].
        limit: usize,
        /// This machine's cores.
        cores: usize,
    },
    /// The thread pool could not be built.
    #[error("cannot start {threads} threads: {reason}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why.
        reason: String,
    },
}

/// Runs the cases `range` one after the other and returns their (index, line) pairs, for
/// drivers that spread chunks of cases over workers themselves (Dask): the lines of all
/// chunks, [`table::assemble`]d under [`table::header_line`], are the table `sam sweep`
/// writes.
pub fn run_chunk(plan: &SweepPlan, range: std::ops::Range<usize>) -> Vec<(usize, Vec<u8>)> {
    run_chunk_forced(plan, range, false)
}

/// [`run_chunk`], with each case's own work estimate and step budget lifted if `force`
/// (`sam sweep --force`).
pub fn run_chunk_forced(
    plan: &SweepPlan,
    range: std::ops::Range<usize>,
    force: bool,
) -> Vec<(usize, Vec<u8>)> {
    range
        .map(|i| (i, table::row_line(plan, &run_case_forced(plan, i, force))))
        .collect()
}

/// Digits of a case's number in the names of its `--tables` files: enough for the last.
fn table_width(plan: &SweepPlan) -> usize {
    plan.len().saturating_sub(1).to_string().len()
}

/// The file names `--tables DIR` writes in DIR for the cases `range` of `plan`, so that
/// they can be checked before any case runs (none may be an input:
/// [`crate::target::check_folder`]).
pub fn case_table_names(plan: &SweepPlan, range: std::ops::Range<usize>) -> Vec<String> {
    let width = table_width(plan);
    range
        .flat_map(|index| metrics::table_names(plan, index, width))
        .collect()
}

/// Most worker threads a sweep starts per core of the machine: cases are CPU-bound, so
/// more threads than cores only add memory and switching (`--threads 100000` once started
/// 100,000 threads and brought a 2-core machine to a load of 2,900).
pub const MAX_THREADS_PER_CORE: usize = 8;

/// The most worker threads a sweep may start on this machine:
/// [`MAX_THREADS_PER_CORE`] × its cores.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    MAX_THREADS_PER_CORE * cores
}

/// The pool a sweep's cases run on: `threads` workers (asked for by `flag`: `--threads`,
/// or Python's `threads=`), or rayon's default (`RAYON_NUM_THREADS`, else every core).
/// More than [`max_threads`] is refused, from either source, before any thread starts.
pub fn thread_pool(
    threads: Option<usize>,
    flag: &'static str,
) -> Result<rayon::ThreadPool, SweepError> {
    let asked = threads.or_else(|| {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
    });
    let limit = max_threads();
    if let Some(n) = asked.filter(|&n| n > limit) {
        return Err(SweepError::TooManyThreads {
            threads: n,
            origin: if threads.is_some() {
                flag
            } else {
                "RAYON_NUM_THREADS"
            },
            limit,
            cores: limit / MAX_THREADS_PER_CORE,
        });
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    builder.build().map_err(|e| SweepError::Threads {
        threads: threads.unwrap_or(0),
        reason: e.to_string(),
    })
}

/// How [`run`] runs a shard.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The table to write (resumed if it holds finished cases of the same sweep).
    pub out: PathBuf,
    /// Which slice of the cases.
    pub shard: Shard,
    /// Worker threads; `None`: rayon's default (`RAYON_NUM_THREADS`, else every core).
    pub threads: Option<usize>,
    /// Also write each case's motion table(s) into this folder.
    pub tables: Option<PathBuf>,
    /// Run cases whose own work estimate is absurd, without a step budget (`--force`).
    pub force: bool,
}

/// What [`run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Cases in the shard.
    pub cases: usize,
    /// Cases already in the table before this run (resumed).
    pub resumed: usize,
    /// The file they were read from (`OUT.csv.partial`, or `OUT.csv` if it was complete).
    pub resumed_from: PathBuf,
    /// Cases in the table now (resumed and run).
    pub done: usize,
    /// Cases that failed (in the whole table; 0 if stopped).
    pub failed: usize,
    /// Worker threads used.
    pub threads: usize,
    /// Whether the stop flag ended the run: the finished cases are in `OUT.csv.partial`
    /// and a rerun resumes them; `OUT.csv` is not written.
    pub stopped: bool,
    /// The finished table's bytes (empty if stopped).
    pub table: Vec<u8>,
}

/// Runs the cases of one shard that are not yet in `options.out`, appending each row as
/// it finishes; `progress(done, total)` is told after every case. Writes the sorted table.
///
/// `stop` is polled after every integrator step: once true, the running cases end at a
/// whole row without being recorded, no other case starts, and the rows of the finished
/// cases stay in `OUT.csv.partial` for a rerun to resume ([`RunReport::stopped`]).
/// Cases are taken from the shard's range as workers free up; nothing the size of the
/// case list is allocated.
pub fn run(
    plan: &SweepPlan,
    options: &RunOptions,
    stop: &(dyn Fn() -> bool + Sync),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunReport, SweepError> {
    use rayon::prelude::*;
    let pool = thread_pool(options.threads, "--threads")?;
    let range = options.shard.range(plan.len());
    let mut sidecar = store::sidecar_for(&plan.file, &plan.hash, options.shard, plan.len());
    sidecar.files = Some(files_hash(plan));
    sidecar.options = Some(integration_options(plan));
    sidecar.tables = options.tables.as_ref().map(|d| d.display().to_string());
    let output = store::Output::open(&options.out, table::header_line(plan), &sidecar)?;
    let resumed = output.done_count();
    let resumed_from = output.resumed_from().to_path_buf();
    if let Some(dir) = &options.tables {
        if let Err(io) = std::fs::create_dir_all(dir) {
            // Nothing of the sweep is left behind (its record nor its partial table).
            output.discard();
            return Err(crate::SamError::Write {
                path: dir.clone(),
                io,
            }
            .into());
        }
    }
    let state = Mutex::new((output, resumed, None::<SweepError>));
    let width = table_width(plan);
    progress(resumed, range.len());
    let case_options = CaseOptions {
        force: options.force,
        stop,
        tables: options.tables.as_deref().map(|dir| (dir, width)),
    };
    pool.install(|| {
        range.clone().into_par_iter().for_each(|index| {
            let skip = state
                .lock()
                .map(|s| s.2.is_some() || s.0.is_done(index))
                .unwrap_or(true);
            if skip || stop() {
                return; // done before, an output error stopped the sweep, or a signal
            }
            let row = match run_case_with(plan, index, &case_options) {
                Ok(Some(row)) => Ok(row),
                Ok(None) => return, // stopped mid-case: not recorded
                Err(e) => Err(SweepError::Sam(e)),
            };
            if let Ok(mut s) = state.lock() {
                let result = row.and_then(|row| s.0.append(index, table::row_line(plan, &row)));
                match result {
                    Ok(()) => {
                        s.1 += 1;
                        progress(s.1, range.len());
                    }
                    Err(e) => {
                        s.2.get_or_insert(e);
                    }
                }
            }
        })
    });
    let (output, done, error) = state.into_inner().map_err(|_| SweepError::Resume {
        file: options.out.display().to_string(),
        reason: "a worker thread panicked".into(),
    })?;
    if let Some(e) = error {
        return Err(e);
    }
    let mut report = RunReport {
        cases: range.len(),
        resumed,
        resumed_from,
        done,
        failed: 0,
        threads: pool.current_num_threads(),
        stopped: false,
        table: Vec::new(),
    };
    if done < range.len() {
        output.keep_partial()?;
        report.stopped = true;
        return Ok(report);
    }
    report.table = output.finish()?;
    report.failed = table::SweepTable::parse(&report.table)
        .ok()
        .and_then(|t| {
            let k = t.header.iter().position(|h| h == "status")?;
            Some(
                t.rows
                    .iter()
                    .filter(|r| r.get(k).map(String::as_str) == Some("failed"))
                    .count(),
            )
        })
        .unwrap_or(0);
    Ok(report)
}
