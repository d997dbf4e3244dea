//! `sam.Chart`: a stability design chart (`sam stability --vary`), and `sam.plot_tables`
//! (`sam plot`).

use crate::errors::{argument_error, check_output, to_py};
use crate::stability::stability_error;
use crate::table::Columns;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sam::stability::chart::{Chart as LibChart, ChartError};
use std::path::PathBuf;

/// `plot_tables`'s `tables`: one path (`str` or `os.PathLike`) or a list of them.
#[derive(FromPyObject)]
pub enum Tables {
    /// One table.
    One(PathBuf),
    /// Several, overlaid in order.
    Many(Vec<PathBuf>),
}

/// Maps a chart error onto `InputError`: the `vary` argument, or the point that fails;
/// a thread count beyond the cap onto `ValueError`.
pub fn chart_error(file: &str, err: ChartError) -> PyErr {
    match err {
        ChartError::Stability(e) => stability_error(file, e),
        // RAYON_NUM_THREADS beyond the cap, or threads the system refused: no argument's
        // fault (as a sweep's, crate::sweep).
        ChartError::Threads(message) => pyo3::exceptions::PyValueError::new_err(message),
        other => argument_error(file, "vary", &other.to_string()),
    }
}

/// A stability design chart: the spin about one axis analysed over a grid of one or two
/// parameters (``system.stability_chart(vary=...)``, as ``sam stability --vary``).
///
/// ``table`` holds NumPy arrays keyed by the CSV's columns: the varied names, ``max_re``
/// (1/s), ``efold_s`` (s; inf when critical or marginal, NaN without a simple spin) and
/// ``verdict`` (``unstable``, ``asymptotically_stable``, ``critical``, ``marginal`` or
/// ``no_simple_spin``).
#[pyclass(module = "sam", frozen)]
pub struct Chart {
    chart: LibChart,
    columns: Columns,
    /// The system file the chart was made from: its writers never write there.
    source: PathBuf,
}

impl Chart {
    /// Wraps a chart made by the library from the system file `source`.
    pub fn new(chart: LibChart, source: &str) -> PyResult<Self> {
        let columns = Columns::from_csv(chart.to_csv().as_bytes())
            .map_err(pyo3::exceptions::PyRuntimeError::new_err)?;
        Ok(Chart {
            chart,
            columns,
            source: PathBuf::from(source),
        })
    }
}

#[pymethods]
impl Chart {
    /// The axis analysed: 1, 2 or 3 (b1, b2, b3).
    #[getter]
    fn axis(&self) -> usize {
        self.chart.axis + 1
    }

    /// The names varied, in order (the last varies fastest in the table).
    #[getter]
    fn varied(&self) -> Vec<String> {
        self.chart.ranges.iter().map(|r| r.name.clone()).collect()
    }

    /// The chart's table, as in the CSV of ``sam stability --vary ... -o``: a dict of NumPy
    /// arrays.
    #[getter]
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.columns.to_numpy(py)
    }

    /// The table as a pandas DataFrame.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.columns.to_pandas(py)
    }

    /// Writes the table to ``path`` (CSV, the CLI's bytes), or returns its text if no path.
    #[pyo3(signature = (path = None))]
    fn to_csv(&self, path: Option<PathBuf>) -> PyResult<Option<String>> {
        match path {
            None => Ok(Some(self.chart.to_csv())),
            Some(p) => {
                check_output(&p, &[&self.source])?;
                self.chart.write_csv(&p).map_err(to_py)?;
                Ok(None)
            }
        }
    }

    /// Draws the chart (a line over one parameter, a heat map over two, with the stability
    /// boundary) to ``path``, PNG or SVG by its extension.
    fn plot(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        sam::plot::Format::of(&path).map_err(to_py)?;
        check_output(&path, &[&self.source])?;
        py.detach(|| sam::stability::figure::write_chart_figure(&self.chart, &path))
            .map_err(to_py)
    }

    fn __len__(&self) -> usize {
        self.chart.points.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<sam.Chart {:?}: spin about b{}, {} points over {}>",
            self.chart.title,
            self.chart.axis + 1,
            self.chart.points.len(),
            self.varied().join(" x ")
        )
    }
}

/// Plots tables written by ``sam run``/``compare`` (or ``Run.to_csv``) into one figure, as
/// ``sam plot``: α of each table overlaid, then the coordinates. ``system`` (a path to the
/// system file) gives the coordinates' units; ``title`` defaults to the tables' names.
/// Returns the warning ``sam plot`` prints when the tables come from unrelated systems, or
/// None.
///
/// ``tables`` is one path or a list of paths (at least one, as ``sam plot`` needs).
#[pyfunction]
#[pyo3(signature = (tables, output, system = None, title = None))]
pub fn plot_tables(
    py: Python<'_>,
    tables: Tables,
    output: PathBuf,
    system: Option<PathBuf>,
    title: Option<String>,
) -> PyResult<Option<String>> {
    let tables = match tables {
        Tables::One(path) => vec![path],
        Tables::Many(paths) => paths,
    };
    if tables.is_empty() {
        return Err(argument_error(
            &output.display().to_string(),
            "tables",
            "names no table: give at least one (a path or a list of paths)",
        ));
    }
    let mut inputs: Vec<&std::path::Path> = tables.iter().map(PathBuf::as_path).collect();
    inputs.extend(system.as_deref());
    sam::target::check_file("output", &output, &inputs).map_err(|e| {
        let reason = format!("{}: {}", e.path.display(), e.problem);
        argument_error(&output.display().to_string(), "output", &reason)
    })?;
    py.detach(|| sam::plot::plot_tables(&tables, &output, system.as_deref(), title.as_deref()))
        .map_err(to_py)
}
