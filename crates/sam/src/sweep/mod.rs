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
pub mod metrics;
pub mod plot;
pub mod spec;
pub mod store;
pub mod table;

pub use cases::{Case, Dist, Shard, Var, VarKind};
pub use metrics::{run_case, run_case_with_tables, CaseRow, Metrics};

use crate::input::RawSystem;
use serde::Deserialize;
use std::path::{Path, PathBuf};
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

/// Why a sweep cannot run. Each names the file (and field) at fault.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A field of the sweep file has a wrong value.
    #[error("{file}: field `{field}`: {reason}")]
    Field {
        /// The sweep file.
        file: String,
        /// The field, e.g. `vary.mu`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A varied name is not in the system file.
    #[error("{file}: field `{field}`: {source}")]
    Name {
        /// The sweep file.
        file: String,
        /// The field.
        field: String,
        /// What the system file offers instead.
        source: Box<crate::overrides::OverrideError>,
    },
    /// A file (the sweep file, its system file, a sidecar) cannot be read or parsed, the
    /// system file does not pass its checks, or an output cannot be written.
    #[error(transparent)]
    Sam(#[from] crate::SamError),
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
    range
        .map(|i| (i, table::row_line(plan, &run_case(plan, i))))
        .collect()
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
}

/// What [`run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Cases in the shard.
    pub cases: usize,
    /// Cases already in the table before this run (resumed).
    pub resumed: usize,
    /// Cases that failed (in the whole table).
    pub failed: usize,
    /// Worker threads used.
    pub threads: usize,
    /// The finished table's bytes.
    pub table: Vec<u8>,
}

/// Runs the cases of one shard that are not yet in `options.out`, appending each row as
/// it finishes; `progress(done, total)` is told after every case. Writes the sorted table.
pub fn run(
    plan: &SweepPlan,
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunReport, SweepError> {
    use rayon::prelude::*;
    let range = options.shard.range(plan.len());
    let sidecar = store::sidecar_for(&plan.file, &plan.hash, options.shard, plan.len());
    let output = store::Output::open(&options.out, table::header_line(plan), &sidecar)?;
    let todo: Vec<usize> = range.clone().filter(|&i| !output.is_done(i)).collect();
    let resumed = range.len() - todo.len();
    if let Some(dir) = &options.tables {
        std::fs::create_dir_all(dir).map_err(|io| crate::SamError::Write {
            path: dir.clone(),
            io,
        })?;
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = options.threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| SweepError::Threads {
        threads: options.threads.unwrap_or(0),
        reason: e.to_string(),
    })?;
    let state = Mutex::new((output, resumed, None::<SweepError>));
    let width = plan.len().saturating_sub(1).to_string().len();
    progress(resumed, range.len());
    pool.install(|| {
        todo.par_iter().for_each(|&index| {
            if state.lock().map(|s| s.2.is_some()).unwrap_or(true) {
                return; // an output error stopped the sweep
            }
            let (row, trajectories) = run_case_with_tables(plan, index);
            let tables = options
                .tables
                .as_deref()
                .map(|dir| write_tables(plan, dir, index, width, &trajectories))
                .transpose();
            let line = table::row_line(plan, &row);
            if let Ok(mut s) = state.lock() {
                let result = tables.and_then(|_| s.0.append(index, line));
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
    let (output, _, error) = state.into_inner().map_err(|_| SweepError::Resume {
        file: options.out.display().to_string(),
        reason: "a worker thread panicked".into(),
    })?;
    if let Some(e) = error {
        return Err(e);
    }
    let bytes = output.finish()?;
    let failed = table::SweepTable::parse(&bytes)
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
    Ok(RunReport {
        cases: range.len(),
        resumed,
        failed,
        threads: pool.current_num_threads(),
        table: bytes,
    })
}

fn write_tables(
    plan: &SweepPlan,
    dir: &Path,
    index: usize,
    width: usize,
    trajectories: &[crate::integrate::Trajectory],
) -> Result<(), SweepError> {
    for traj in trajectories {
        let name = if trajectories.len() > 1 {
            format!("case_{index:0width$}_{}.csv", traj.model)
        } else {
            format!("case_{index:0width$}.csv")
        };
        crate::output::write_table(&dir.join(name), &traj.rows, &plan.coordinates)?;
    }
    Ok(())
}
