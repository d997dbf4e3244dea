//! The library's typed errors as Python exceptions.
//!
//! Input at fault (a file that cannot be read, bad TOML, a bad field, a request the system
//! cannot meet, a bad argument) raises `sam.InputError`, a `ValueError` whose message is the
//! CLI's error line (without `error: `) and whose attributes `file`, `field` (None when no
//! single field is at fault) and `reason` carry its parts. A failed integration raises
//! `sam.IntegrationError` (a `RuntimeError`, attributes `t_s` and `reason`); an output that
//! cannot be written, `OSError`; a plot file name sam cannot draw to, `ValueError`. A run
//! the work estimate finds absurd is refused before any work with `sam.WorkError`, an
//! `InputError` carrying the estimate's numbers (`rows`, `table_bytes`, `min_steps`); its
//! message is the CLI's, naming the keyword `force=True` where the CLI names `--force`.

use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sam::SamError;

pyo3::create_exception!(
    sam,
    InputError,
    PyValueError,
    "Bad input: the message names the file, the field and what is wrong, as the CLI does.\n\n\
     Attributes: `file` (str), `field` (str, or None when no single field is at fault) and\n\
     `reason` (str)."
);

pyo3::create_exception!(
    sam,
    IntegrationError,
    PyRuntimeError,
    "The integrator gave up. Attributes: `t_s` (time reached, s) and `reason` (str)."
);

pyo3::create_exception!(
    sam,
    WorkError,
    InputError,
    "A run refused before any work by the work estimate (as the CLI refuses it; docs/output.md,\n\
     \"Bounded work\"): too many rows, or too many steps forced by the fastest time scale.\n\
     Pass force=True to insist. Attributes: those of InputError (`field` is None), and the\n\
     estimate's `rows` (int), `table_bytes` (float, about) and `min_steps` (float)."
);

/// The work estimate of `system` (its integration settings) checked before any work, as
/// `sam run`, `compare` and `report` check it: an absurd run raises `WorkError` unless
/// `force`.
pub fn check_work(py: Python<'_>, system: &sam::model::System, force: bool) -> PyResult<()> {
    let settings = system.integration();
    let estimate = py.detach(|| sam::work::Estimate::of(system, settings));
    let Err(e) = estimate.check(settings, force) else {
        return Ok(());
    };
    Err(work_error(
        py,
        system.source(),
        &e.to_string(),
        estimate.rows,
        estimate.table_bytes,
        estimate.min_steps,
    ))
}

/// Most bytes the tables of one `run()` or `compare()` may hold in memory without
/// `force=True`: the CLI streams its tables to disk, Python keeps them (the rows, for
/// `to_csv` and the plots, and the NumPy columns).
pub const MAX_TABLE_MEMORY_BYTES: f64 = 4e9;

/// Bytes one row of `system`'s table takes in memory: the row itself (with its two
/// coordinate vectors and the allocator's overhead) and its cells as float64 columns.
fn row_bytes(system: &sam::model::System, exact: bool) -> f64 {
    let n = system.coordinates().len() as f64;
    let row = std::mem::size_of::<sam::engine::Row>() as f64 + 2.0 * (8.0 * n + 16.0);
    let cells = 11.0 + 2.0 * n + if exact { 5.0 } else { 0.0 };
    row + 8.0 * cells
}

/// The memory `tables` (the models run: linear, and exact too for `compare()`) of
/// `system` will hold, checked before any work: more than [`MAX_TABLE_MEMORY_BYTES`]
/// raises `WorkError` unless `force`. `sam run` streams the same table to disk, so it is
/// refused only by the work estimate ([`check_work`]).
pub fn check_memory(
    py: Python<'_>,
    system: &sam::model::System,
    models: &[sam::engine::Model],
    force: bool,
) -> PyResult<()> {
    let rows = system.integration().rows();
    let bytes: f64 = models
        .iter()
        .map(|m| rows as f64 * row_bytes(system, *m == sam::engine::Model::Exact))
        .sum();
    if force || bytes <= MAX_TABLE_MEMORY_BYTES {
        return Ok(());
    }
    let reason = format!(
        "the {} would take about {} of memory (more than the {} Python holds without \
         force=True); `sam run`, which streams its table to disk, takes it in little memory, \
         or a coarser dt or a shorter t_end makes fewer rows",
        sam::units::count(rows, "row", "rows"),
        sam::work::size_text(bytes),
        sam::work::size_text(MAX_TABLE_MEMORY_BYTES),
    );
    // table_bytes carries the memory figure here; min_steps is not estimated (NaN).
    Err(work_error(
        py,
        system.source(),
        &reason,
        rows,
        bytes,
        f64::NAN,
    ))
}

/// A `WorkError` for `file` whose message is the CLI's `reason` (with `force=True` for
/// `--force`), carrying the estimate's rows, table bytes and fewest steps (of one case, for
/// a sweep).
pub fn work_error(
    py: Python<'_>,
    file: &str,
    reason: &str,
    rows: u64,
    table_bytes: f64,
    min_steps: f64,
) -> PyErr {
    let reason = reason.replace("--force", "force=True");
    let err = WorkError::new_err(format!("{file}: {reason}"));
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", file)?;
        value.setattr("field", py.None())?;
        value.setattr("reason", &reason)?;
        value.setattr("rows", rows)?;
        value.setattr("table_bytes", table_bytes)?;
        value.setattr("min_steps", min_steps)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// An `InputError` with its attributes set.
pub fn input_error(file: &str, field: Option<&str>, reason: &str, message: String) -> PyErr {
    Python::attach(|py| {
        let err = InputError::new_err(message);
        let value = err.value(py);
        let set = || -> PyResult<()> {
            value.setattr("file", file)?;
            value.setattr("field", field)?;
            value.setattr("reason", reason)?;
            Ok(())
        };
        match set() {
            Ok(()) => err,
            Err(e) => e,
        }
    })
}

/// A real number from Python: an `int` or a `float`, never a `bool` (Python counts `True`
/// as 1, but `t_end=True` is a slip, not one second); refused with a `TypeError` naming
/// the argument, as any other wrong type is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real(pub f64);

impl<'a, 'py> FromPyObject<'a, 'py> for Real {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_instance_of::<pyo3::types::PyBool>() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "must be a number (int or float), not a bool",
            ));
        }
        <f64 as FromPyObject<'a, 'py>>::extract(obj).map(Real)
    }
}

/// The numbers of optional [`Real`] arguments.
pub fn real(x: Option<Real>) -> Option<f64> {
    x.map(|r| r.0)
}

/// An `InputError` for a bad keyword argument `field` of a call on the system from `file`.
pub fn argument_error(file: &str, field: &str, reason: &str) -> PyErr {
    input_error(
        file,
        Some(field),
        reason,
        format!("{file}: argument `{field}` {reason}"),
    )
}

/// Checks, before anything is written, that `path` may be written as the CLI checks its
/// `-o` and `--plot` targets ([`sam::target::check_file`]): its folder exists and can be
/// written to, and it is absent or a regular file that is none of `inputs` (never a device,
/// a folder or the system's own file). `InputError` naming the argument `path` otherwise.
pub fn check_output(path: &std::path::Path, inputs: &[&std::path::Path]) -> PyResult<()> {
    sam::target::check_file("path", path, inputs).map_err(|e| {
        let reason = format!("{}: {}", e.path.display(), e.problem);
        argument_error(&path.display().to_string(), "path", &reason)
    })
}

/// Maps a library error onto the Python exception described in the module doc.
pub fn to_py(err: SamError) -> PyErr {
    let message = err.to_string();
    match &err {
        SamError::Input {
            file,
            field,
            reason,
        } => input_error(file, Some(field), &reason.to_string(), message),
        SamError::Syntax { file, message: m } => input_error(file, None, m, message),
        SamError::Unsupported { file, reason } => {
            input_error(file, None, &reason.to_string(), message)
        }
        SamError::Table {
            file,
            line,
            problem,
        } => {
            let field = line.map(|l| format!("line {l}"));
            input_error(file, field.as_deref(), &problem.to_string(), message)
        }
        SamError::Read { file, io } => input_error(
            file,
            None,
            &format!("cannot read the file: {}", sam::error::plain_io(io)),
            message,
        ),
        SamError::TooLarge { file, .. } => {
            let reason = message
                .strip_prefix(&format!("{file}: "))
                .unwrap_or(&message)
                .to_string();
            input_error(file, None, &reason, message)
        }
        SamError::Integration { t_s, reason, .. } => Python::attach(|py| {
            let e = IntegrationError::new_err(message);
            let value = e.value(py);
            match value
                .setattr("t_s", *t_s)
                .and_then(|()| value.setattr("reason", reason.to_string()))
            {
                Ok(()) => e,
                Err(set) => set,
            }
        }),
        SamError::Write { .. } | SamError::WriteKept { .. } => PyOSError::new_err(message),
        SamError::Stopped { .. } => PyKeyboardInterrupt::new_err(message),
        SamError::PlotFormat { path } => input_error(
            &path.display().to_string(),
            Some("path"),
            "a plot file must end in .png or .svg",
            message,
        ),
        SamError::Settings(e) => input_error(
            &e.file,
            Some(e.error.setting().key()),
            &e.error.to_string(),
            message,
        ),
    }
}
