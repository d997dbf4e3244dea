//! `sam.Sweep`: a checked sweep plan whose cases run anywhere, chunk by chunk.
//!
//! The library fixes the cases (deterministic by index) and formats each row
//! ([`sam::sweep::table::row_line`]); a chunk of cases is therefore the same text wherever
//! it runs: here on rayon's threads ([`Sweep::run_table`]) or on Dask workers
//! ([`Sweep::run_lines`] over [`sam::sweep::run_chunk`], shipped by pickling the texts
//! the plan carries). The Python function
//! `sam.sweep` (python/sam/_sweep.py) joins the chunks in case order into the table.

use crate::errors::{argument_error, input_error, to_py, work_error};
use crate::interrupt::Interrupt;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use sam::sweep::{
    run_case_forced, run_case_with, run_chunk_forced, table, CaseOptions, Shard, SweepError,
    SweepPlan,
};
use std::path::PathBuf;
use std::sync::Arc;

/// Maps a sweep error onto `InputError` (file, field, reason) or another exception.
fn sweep_error(err: SweepError) -> PyErr {
    let message = err.to_string();
    match err {
        SweepError::Field {
            file,
            field,
            reason,
        } => input_error(&file, Some(&field), &reason, message),
        SweepError::Name { file, field, offer } => {
            input_error(&file, Some(&field), &offer.to_string(), message)
        }
        SweepError::Sam(e) => to_py(e),
        SweepError::Resume { file, reason }
        | SweepError::Merge { file, reason }
        | SweepError::NoPlot { file, reason } => input_error(&file, None, &reason, message),
        SweepError::Threads { .. } => PyRuntimeError::new_err(message),
        SweepError::TooManyThreads { .. } => PyValueError::new_err(message),
    }
}

/// A design sweep or Monte Carlo over one system file (see docs/sweep.md), checked.
///
/// ``len(sweep)`` cases, numbered 0, 1, …; case ``i`` depends on the files and ``i`` alone.
/// ``sam.sweep(sweep)`` runs them all (locally or on a Dask client); ``run_lines(start,
/// stop)`` runs a chunk. A ``Sweep`` pickles (as its texts), so Dask can ship it to workers.
#[pyclass(module = "sam", frozen)]
pub struct Sweep {
    plan: Arc<SweepPlan>,
    /// The tolerances and method given (``rtol``, ``atol``, ``method``), kept so that a
    /// pickled sweep is rebuilt with them on a Dask worker.
    tolerances: Tolerances,
}

/// ``rtol``, ``atol`` and ``method`` of a sweep (``sam sweep --rtol --atol --method``).
#[derive(Debug, Clone, Default)]
struct Tolerances {
    rtol: Option<f64>,
    atol: Option<f64>,
    method: Option<String>,
}

impl Tolerances {
    /// `plan` with these tolerances applied as `sam sweep` applies its options (they join
    /// the hash); a bad value raises `InputError` on its argument.
    fn apply(&self, plan: SweepPlan) -> PyResult<SweepPlan> {
        let method = match self.method.as_deref() {
            None => None,
            Some(name) => Some(sam::integrate::Method::from_name(name).ok_or_else(|| {
                argument_error(
                    &plan.file,
                    "method",
                    &format!(
                        "must be {}, found {name:?}",
                        sam::integrate::Method::allowed()
                    ),
                )
            })?),
        };
        let overrides = sam::overrides::SettingsOverrides {
            rtol: self.rtol,
            atol: self.atol,
            method,
            ..sam::overrides::SettingsOverrides::default()
        };
        let file = plan.file.clone();
        plan.with_tolerances(&overrides).map_err(|e| match e {
            // Named as the argument, as `System.run(rtol=...)` names it: the library's
            // message names the CLI's option (`--rtol must be ...`).
            SweepError::Sam(sam::SamError::Settings(e)) => {
                let setting = e.error.setting();
                let reason = e.error.to_string();
                if e.given.get(setting).is_some() {
                    argument_error(&file, setting.key(), &reason)
                } else {
                    let field = format!("integration.{} (from the file)", setting.key());
                    argument_error(&e.file, &field, &reason)
                }
            }
            other => sweep_error(other),
        })
    }
}

impl Sweep {
    /// `start..stop` as case indices, if it lies within `0..len(sweep)` (a negative index
    /// gets this message, not pyo3's "can't convert negative int to unsigned").
    fn check_range(&self, start: i64, stop: i64) -> PyResult<std::ops::Range<usize>> {
        let len = self.plan.len();
        match (usize::try_from(start), usize::try_from(stop)) {
            (Ok(a), Ok(b)) if a <= b && b <= len => Ok(a..b),
            _ => Err(PyValueError::new_err(format!(
                "cases {start}..{stop} are not within 0..{len}"
            ))),
        }
    }
}

/// `threads=` as `sam sweep --threads` reads it: a whole number of at least 1, or None
/// (every core); 0 and negative numbers are refused with the CLI's words.
fn thread_count(threads: Option<i64>) -> PyResult<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(n) if n >= 1 => usize::try_from(n)
            .map(Some)
            .map_err(|_| PyValueError::new_err(format!("threads= {n} is too many"))),
        Some(n) => Err(PyValueError::new_err(format!(
            "threads must be at least 1, found {n}"
        ))),
    }
}

#[pymethods]
impl Sweep {
    /// Reads and checks a sweep file and the system file it names (``sam sweep FILE``).
    /// ``rtol``, ``atol`` and ``method`` override every case's integrator settings, as
    /// ``sam sweep --rtol --atol --method`` do (they are part of the sweep's hash).
    #[staticmethod]
    #[pyo3(signature = (path, *, rtol = None, atol = None, method = None))]
    fn from_file(
        py: Python<'_>,
        path: PathBuf,
        rtol: Option<f64>,
        atol: Option<f64>,
        method: Option<String>,
    ) -> PyResult<Self> {
        let plan = py
            .detach(|| SweepPlan::from_file(&path))
            .map_err(sweep_error)?;
        let tolerances = Tolerances { rtol, atol, method };
        Ok(Sweep {
            plan: Arc::new(tolerances.apply(plan)?),
            tolerances,
        })
    }

    /// A sweep from its text and its system file's text; ``name`` and ``system_name``
    /// stand for the files in messages (the text's ``system`` field is not read).
    /// ``rtol``, ``atol`` and ``method`` as in ``from_file``.
    #[staticmethod]
    #[pyo3(signature = (text, system_text, name = "<sweep>", system_name = "<system>", rtol = None, atol = None, method = None))]
    fn from_toml(
        text: &str,
        system_text: &str,
        name: &str,
        system_name: &str,
        rtol: Option<f64>,
        atol: Option<f64>,
        method: Option<String>,
    ) -> PyResult<Self> {
        let plan =
            SweepPlan::from_parts(text, name, system_text, system_name).map_err(sweep_error)?;
        let tolerances = Tolerances { rtol, atol, method };
        Ok(Sweep {
            plan: Arc::new(tolerances.apply(plan)?),
            tolerances,
        })
    }

    /// The sweep file (or the name given).
    /// The same sweep with every case's ``rtol``, ``atol`` and ``method`` overridden (those
    /// given; the others as before), as ``sam sweep --rtol --atol --method``.
    #[pyo3(signature = (*, rtol = None, atol = None, method = None))]
    fn with_tolerances(
        &self,
        rtol: Option<f64>,
        atol: Option<f64>,
        method: Option<String>,
    ) -> PyResult<Self> {
        let p = &self.plan;
        let plan = SweepPlan::from_parts(&p.text, &p.file, &p.system_text, &p.system_file)
            .map_err(sweep_error)?;
        let old = &self.tolerances;
        let tolerances = Tolerances {
            rtol: rtol.or(old.rtol),
            atol: atol.or(old.atol),
            method: method.or_else(|| old.method.clone()),
        };
        Ok(Sweep {
            plan: Arc::new(tolerances.apply(plan)?),
            tolerances,
        })
    }

    #[getter]
    fn file(&self) -> &str {
        &self.plan.file
    }

    /// The system file it varies.
    #[getter]
    fn system_file(&self) -> &str {
        &self.plan.system_file
    }

    /// ``sha256:…`` of the sweep file and the system file.
    #[getter]
    fn hash(&self) -> &str {
        &self.plan.hash
    }

    /// The names of the varied quantities, in the file's order.
    #[getter]
    fn variables(&self) -> Vec<String> {
        self.plan.vars.iter().map(|v| v.name.clone()).collect()
    }

    /// The table's column names, in order (as ``sam sweep`` writes them).
    #[getter]
    fn columns(&self) -> Vec<String> {
        table::header(&self.plan)
    }

    /// The table's header line (CSV, ending in a newline).
    #[getter]
    fn header_line(&self) -> String {
        String::from_utf8_lossy(&table::header_line(&self.plan)).into_owned()
    }

    /// The work estimate of the whole sweep checked before any case runs, as ``sam sweep``
    /// checks it (docs/sweep.md): an absurd sweep (too many cases, rows or steps, in one
    /// case or in all) raises ``sam.WorkError`` with the CLI's message, naming
    /// ``force=True`` where the CLI names ``--force``; ``force=True`` insists.
    #[pyo3(signature = (force = false))]
    fn check_work(&self, py: Python<'_>, force: bool) -> PyResult<()> {
        let plan = &self.plan;
        let estimate = py.detach(|| plan.estimate(Shard::ALL));
        match estimate.check(force) {
            Ok(()) => Ok(()),
            Err(e) => Err(work_error(
                py,
                &plan.file,
                &e.to_string(),
                estimate.rows_per_case,
                estimate.table_bytes_per_case,
                estimate.min_steps_per_case,
            )),
        }
    }

    /// The table rows of cases ``start..stop`` (CSV lines, in case order), run one after
    /// the other on this thread with the GIL released: a chunk for one worker. A case whose
    /// own work estimate is absurd is a failed row unless ``force`` (``sam sweep --force``).
    #[pyo3(signature = (start, stop, force = false))]
    fn run_lines(&self, py: Python<'_>, start: i64, stop: i64, force: bool) -> PyResult<String> {
        let range = self.check_range(start, stop)?;
        let plan = &self.plan;
        let bytes = py.detach(|| {
            let lines = run_chunk_forced(plan, range, force);
            lines
                .into_iter()
                .flat_map(|(_, line)| line)
                .collect::<Vec<u8>>()
        });
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// The whole table as CSV text, cases run on rayon's threads (``threads``, default
    /// every core) with the GIL released: the bytes ``sam sweep`` writes. ``force`` as in
    /// ``run_lines``; the sweep's own estimate is :meth:`check_work`'s. Ctrl-C stops the
    /// cases at their next step and raises ``KeyboardInterrupt`` (no table).
    #[pyo3(signature = (threads = None, force = false))]
    fn run_table(&self, py: Python<'_>, threads: Option<i64>, force: bool) -> PyResult<String> {
        let threads = thread_count(threads)?;
        use rayon::prelude::*;
        let plan = &self.plan;
        let pool = sam::sweep::thread_pool(threads, "threads=").map_err(sweep_error)?;
        let interrupt = Interrupt::new();
        let stop = || interrupt.stop();
        let options = CaseOptions {
            force,
            stop: &stop,
            tables: None,
        };
        // The cases poll `stop` on rayon's threads; this thread asks Python (Ctrl-C).
        let (bytes, done) = py.detach(|| {
            interrupt.watch(|| {
                let lines: Vec<(usize, Vec<u8>)> = pool.install(|| {
                    (0..plan.len())
                        .into_par_iter()
                        .filter_map(|i| match run_case_with(plan, i, &options) {
                            Ok(Some(row)) => Some((i, table::row_line(plan, &row))),
                            // Stopped: not recorded.
                            Ok(None) => None,
                            // Without tables nothing is written: as run_case_forced does.
                            Err(_) => {
                                Some((i, table::row_line(plan, &run_case_forced(plan, i, force))))
                            }
                        })
                        .collect()
                });
                let done = lines.len();
                (table::assemble(&table::header_line(plan), lines), done)
            })
        });
        if interrupt.seen() {
            return Err(PyKeyboardInterrupt::new_err(format!(
                "the sweep was stopped on request: {done} of {} cases had finished; no table \
                 is returned",
                plan.len()
            )));
        }
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    fn __len__(&self) -> usize {
        self.plan.len()
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py.get_type::<Sweep>().getattr("from_toml")?;
        // The plan carries the texts it was built from, and the sweep its tolerances: a
        // worker rebuilds the same plan (the same hash).
        let p = &self.plan;
        let t = &self.tolerances;
        let args = (
            p.text.clone(),
            p.system_text.clone(),
            p.file.clone(),
            p.system_file.clone(),
            t.rtol,
            t.atol,
            t.method.clone(),
        );
        (rebuild, args).into_pyobject(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "<sam.Sweep {} of {}: {} cases over {}>",
            self.plan.file,
            self.plan.system_file,
            self.plan.len(),
            self.variables().join(", ")
        )
    }
}
