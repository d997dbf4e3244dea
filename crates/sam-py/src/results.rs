//! `sam.Run` and `sam.Comparison`: a run's table, summary figures and plots.

use crate::errors::{check_output, to_py};
use crate::table::Columns;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sam::integrate::Trajectory;
use sam::model::System;
use sam::summary::Summary;
use sam::units::coordinate_units;
use std::path::PathBuf;
use std::sync::Arc;

/// `{name: value}` over the coordinates.
fn by_name<'py>(py: Python<'py>, names: &[String], v: &[f64]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, x) in names.iter().zip(v) {
        d.set_item(name, *x)?;
    }
    Ok(d)
}

/// Checks that `path` ends in .png or .svg before anything runs: an `InputError` (a
/// `ValueError`) on the argument `path` otherwise, with the words of `sam run --plot`.
fn plot_format(path: &std::path::Path) -> PyResult<()> {
    sam::plot::Format::of(path).map(|_| ()).map_err(to_py)
}

/// The CSV text of a trajectory, exactly as `sam run` writes it.
fn csv_of(traj: &Trajectory, names: &[String]) -> PyResult<Vec<u8>> {
    sam::output::to_csv(&traj.rows, names).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The motion of one model: table, summary figures and plots.
///
/// ``table`` is a dict of NumPy arrays keyed by the CSV's column names (``t``,
/// ``alpha_deg``, ``H_mag``, ``omega1..3``, ``eps1..4``, ``eps_sq``, then ``NAME``,
/// ``NAME_dot`` per coordinate), holding exactly the numbers ``sam run`` writes;
/// ``to_pandas()`` gives the same as a DataFrame. The summary figures of the CLI are
/// attributes: ``alpha_final_deg``, ``q_max_abs``, the drifts, the step counts.
#[pyclass(module = "sam", frozen)]
pub struct Run {
    system: Arc<System>,
    traj: Trajectory,
    summary: Summary,
    columns: Columns,
    /// `sam run`'s `method` line, for a run made by `System.run`.
    pub method_line: Option<String>,
}

impl Run {
    /// Summarizes `traj` of `system` and reads its table.
    pub fn new(py: Python<'_>, system: Arc<System>, traj: Trajectory) -> PyResult<Self> {
        let (summary, columns) = py.detach(|| {
            (
                Summary::of(&traj),
                Columns::from_rows(&traj.rows, system.coordinates()),
            )
        });
        Ok(Run {
            system,
            traj,
            summary,
            columns,
            method_line: None,
        })
    }
}

#[pymethods]
impl Run {
    /// "linear" or "exact".
    #[getter]
    fn model(&self) -> &'static str {
        self.traj.model.name()
    }

    /// The system's title.
    #[getter]
    fn title(&self) -> &str {
        self.system.title()
    }

    /// The table's column names, in order.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.names.clone()
    }

    /// The table: a new dict {column name: numpy.ndarray (float64)} in the CSV's order.
    #[getter]
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.columns.to_numpy(py)
    }

    /// The table as a pandas DataFrame (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.columns.to_pandas(py)
    }

    /// Writes the table to ``path`` as ``sam run -o path`` would (atomically); without a
    /// path, returns the CSV text.
    #[pyo3(signature = (path = None))]
    fn to_csv(&self, path: Option<PathBuf>) -> PyResult<Option<String>> {
        let names = self.system.coordinates();
        match path {
            Some(p) => {
                check_output(&p, &[std::path::Path::new(self.system.source())])?;
                sam::output::write_table(&p, &self.traj.rows, names).map_err(to_py)?;
                Ok(None)
            }
            None => Ok(Some(
                String::from_utf8_lossy(&csv_of(&self.traj, names)?).into_owned(),
            )),
        }
    }

    /// Last time of the table, s.
    #[getter]
    fn t_end_s(&self) -> f64 {
        self.summary.t_end_s
    }

    /// α at t = 0, deg.
    #[getter]
    fn alpha_initial_deg(&self) -> f64 {
        self.summary.alpha_initial_deg
    }

    /// α at the end, deg.
    #[getter]
    fn alpha_final_deg(&self) -> f64 {
        self.summary.alpha_final_deg
    }

    /// Largest α over the run, deg.
    #[getter]
    fn alpha_max_deg(&self) -> f64 {
        self.summary.alpha_max_deg
    }

    /// Largest |q_r| over the run: {coordinate name: value}.
    #[getter]
    fn q_max_abs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        by_name(py, self.system.coordinates(), &self.summary.q_max_abs)
    }

    /// Time of the largest |q_r|, s: {coordinate name: t}.
    #[getter]
    fn q_max_time_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        by_name(py, self.system.coordinates(), &self.summary.q_max_time_s)
    }

    /// max |(|H(t)| − |H(0)|)| / |H(0)| (|H_lin| for the linear model).
    #[getter]
    fn h_mag_drift(&self) -> f64 {
        self.summary.h_mag_drift
    }

    /// max |H(t) − H(0)| / |H(0)|, H as a vector in N.
    #[getter]
    fn h_vector_drift(&self) -> f64 {
        self.summary.h_vector_drift
    }

    /// max |ε1²+ε2²+ε3²+ε4² − 1|.
    #[getter]
    fn eps_norm_drift(&self) -> f64 {
        self.summary.eps_norm_drift
    }

    /// Relative drift of T + V − dissipated work (exact model; None for linear).
    #[getter]
    fn energy_balance_drift(&self) -> Option<f64> {
        self.summary.energy_balance_drift
    }

    /// Energy dissipated over the run, J (exact model; None for linear).
    #[getter]
    fn energy_dissipated_j(&self) -> Option<f64> {
        self.summary.energy_dissipated_j
    }

    /// Accepted integrator steps.
    #[getter]
    fn accepted_steps(&self) -> u64 {
        self.traj.accepted_steps
    }

    /// Rejected integrator steps.
    #[getter]
    fn rejected_steps(&self) -> u64 {
        self.traj.rejected_steps
    }

    /// Right-hand-side evaluations.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.traj.evaluations
    }

    /// The warnings ``sam run`` prints (empty if none).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.summary.warnings()
    }

    /// The summary as ``sam run`` prints it (without its ``table`` line: nothing is
    /// written).
    fn summary(&self) -> String {
        let method = self
            .method_line
            .as_ref()
            .map_or(String::new(), |l| format!("{l}\n"));
        let t = &self.traj;
        let stats = sam::integrate::Stats {
            evaluations: t.evaluations,
            jacobian_evaluations: t.jacobian_evaluations,
            accepted_steps: t.accepted_steps,
            rejected_steps: t.rejected_steps,
            lu_factorizations: t.lu_factorizations,
            ..sam::integrate::Stats::default()
        };
        format!(
            "{}{method}{}",
            self.summary
                .render(self.system.coordinates(), &coordinate_units(&self.system)),
            sam::summary::steps_line(&stats)
        )
    }

    /// Draws the motion to ``path`` (.png or .svg) as ``sam run --plot`` does: α(t) with
    /// the rigid-body line (coordinates locked), q_r(t), ω(t) and the drifts.
    fn plot(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        plot_format(&path)?;
        check_output(&path, &[std::path::Path::new(self.system.source())])?;
        let system = &self.system;
        py.detach(|| {
            let rigid = sam::compare::rigid_body(system)?;
            let fig = sam::plot::run_figure(
                system.title(),
                system.date(),
                &self.traj.rows,
                system.coordinates(),
                &coordinate_units(system),
                self.traj.model,
                Some(&rigid.rows),
            );
            sam::plot::write_figure(&fig, &path)
        })
        .map_err(to_py)
    }

    fn __len__(&self) -> usize {
        self.columns.len()
    }

    fn __repr__(&self) -> String {
        let s = &self.summary;
        let q: Vec<String> = self
            .system
            .coordinates()
            .iter()
            .zip(&s.q_max_abs)
            .map(|(n, x)| format!("max |{n}| = {x:.4e}"))
            .collect();
        format!(
            "<sam.Run {} model of {:?}: {} rows over 0..{} s; alpha {:.4} -> {:.4} deg{}{}; {} steps>",
            s.model,
            self.system.title(),
            self.columns.len(),
            s.t_end_s,
            s.alpha_initial_deg,
            s.alpha_final_deg,
            if q.is_empty() { "" } else { "; " },
            q.join(", "),
            self.traj.accepted_steps
        )
    }
}

/// Linear versus exact (``sam compare``): both runs, their largest differences and the
/// verdict on whether the linearization can be trusted for this motion.
#[pyclass(module = "sam", frozen)]
pub struct Comparison {
    system: Arc<System>,
    inner: sam::compare::Comparison,
    linear: Py<Run>,
    exact: Py<Run>,
}

impl Comparison {
    /// Wraps a finished comparison.
    pub fn new(py: Python<'_>, system: Arc<System>, c: sam::compare::Comparison) -> PyResult<Self> {
        let linear = Py::new(py, Run::new(py, system.clone(), c.linear.clone())?)?;
        let exact = Py::new(py, Run::new(py, system.clone(), c.exact.clone())?)?;
        Ok(Comparison {
            system,
            inner: c,
            linear,
            exact,
        })
    }
}

#[pymethods]
impl Comparison {
    /// The linear model's run.
    #[getter]
    fn linear(&self, py: Python<'_>) -> Py<Run> {
        self.linear.clone_ref(py)
    }

    /// The exact model's run.
    #[getter]
    fn exact(&self, py: Python<'_>) -> Py<Run> {
        self.exact.clone_ref(py)
    }

    /// max |α_lin − α_exact|, deg.
    #[getter]
    fn max_dalpha_deg(&self) -> f64 {
        self.inner.max_dalpha_deg
    }

    /// Time of that maximum, s.
    #[getter]
    fn max_dalpha_time_s(&self) -> f64 {
        self.inner.max_dalpha_time_s
    }

    /// max |Δq_r|: {coordinate name: value}.
    #[getter]
    fn max_dq<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        by_name(py, self.system.coordinates(), &self.inner.max_dq)
    }

    /// max |Δq̇_r|: {coordinate name: value}.
    #[getter]
    fn max_dq_dot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        by_name(py, self.system.coordinates(), &self.inner.max_dq_dot)
    }

    /// The threshold on |Δα|, deg.
    #[getter]
    fn threshold_deg(&self) -> f64 {
        self.inner.threshold_deg
    }

    /// First time |Δα| exceeded its value at t = 0 by more than the threshold, s, or None.
    #[getter]
    fn first_exceed_s(&self) -> Option<f64> {
        self.inner.first_exceed_s
    }

    /// α_lin − α_exact at t = 0, deg (second order in q(0)).
    #[getter]
    fn initial_dalpha_deg(&self) -> f64 {
        self.inner.initial_dalpha_deg
    }

    /// Whether |Δα| stayed within the threshold beyond its value at t = 0 over the run.
    #[getter]
    fn trustworthy(&self) -> bool {
        self.inner.first_exceed_s.is_none()
    }

    /// The one-sentence verdict ``sam compare`` ends with.
    #[getter]
    fn verdict(&self) -> String {
        self.inner.verdict()
    }

    /// The summary as ``sam compare`` prints it: each model's, the differences, the
    /// method and the verdict (without its ``tables`` line: nothing is written).
    fn summary(&self, py: Python<'_>) -> String {
        let names = self.system.coordinates();
        let units = coordinate_units(&self.system);
        let mut out = String::new();
        for run in [&self.linear, &self.exact] {
            out.push_str(&run.borrow(py).summary.render(names, &units));
            out.push('\n');
        }
        out.push_str(&self.inner.render(names, &units));
        let method = sam::integrate::choose(
            self.system.integration(),
            &sam::time_scales::TimeScales::of(&self.system),
        );
        out.push_str(&sam::summary::method_line(&method));
        out.push('\n');
        out.push_str(&sam::summary::wrap(&self.inner.verdict(), 80, 9));
        out.push('\n');
        out
    }

    /// Draws both models and their difference to ``path`` (.png or .svg), as
    /// ``sam compare --plot`` does.
    fn plot(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        plot_format(&path)?;
        check_output(&path, &[std::path::Path::new(self.system.source())])?;
        let s = &self.system;
        py.detach(|| {
            let fig = sam::plot::compare_figure(
                s.title(),
                s.date(),
                &self.inner,
                s.coordinates(),
                &coordinate_units(s),
            );
            sam::plot::write_figure(&fig, &path)
        })
        .map_err(to_py)
    }

    fn __repr__(&self) -> String {
        format!(
            "<sam.Comparison of {:?}: max |delta alpha| = {:.3e} deg at t = {} s, threshold {} deg: {}>",
            self.system.title(),
            self.inner.max_dalpha_deg,
            self.inner.max_dalpha_time_s,
            self.inner.threshold_deg,
            if self.inner.first_exceed_s.is_none() {
                "linearization trustworthy"
            } else {
                "linearization NOT trustworthy"
            }
        )
    }
}
