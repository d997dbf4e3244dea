//! `sam.Stability`: the stability of the simple spins of a system (`sam stability`).

use crate::errors::{argument_error, input_error};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sam::stability::{Outcome, StabilityError, StabilityReport};

/// Maps a stability error onto `InputError`, naming the argument at fault.
pub fn stability_error(file: &str, err: StabilityError) -> PyErr {
    let message = err.to_string();
    match &err {
        StabilityError::SpinRate { file, .. }
        | StabilityError::SpinOutOfRange { file, .. }
        | StabilityError::Unresolved { file, .. } => {
            let reason = message
                .strip_prefix(&format!("{file}: "))
                .unwrap_or(&message)
                .to_string();
            input_error(file, Some("spin"), &reason, message.clone())
        }
        StabilityError::Axis(k) => argument_error(
            file,
            "axis",
            &format!("must be 1, 2 or 3 (b1, b2, b3), found {}", k + 1),
        ),
        StabilityError::TooLarge { file, .. } | StabilityError::NoConvergence { file, .. } => {
            let reason = message
                .strip_prefix(&format!("{file}: "))
                .unwrap_or(&message)
                .to_string();
            input_error(file, None, &reason, message.clone())
        }
    }
}

/// Checks the `axis` argument (1, 2 or 3, as `sam stability --axis`) and makes it 0-based.
pub fn axis_index(file: &str, axis: Option<usize>) -> PyResult<Option<usize>> {
    match axis {
        None => Ok(None),
        Some(k @ 1..=3) => Ok(Some(k - 1)),
        Some(k) => Err(argument_error(
            file,
            "axis",
            &format!("must be 1, 2 or 3 (b1, b2, b3), found {k}"),
        )),
    }
}

/// The stability of the simple spins about the principal axes (``system.stability()``).
///
/// ``axes`` holds one dict per axis analysed: ``axis`` (1, 2, 3 for b1, b2, b3),
/// ``moment_kgm2``, ``kind`` ("minor", "intermediate", "major"), ``verdict`` ("unstable",
/// "asymptotically stable", "critical", "marginal"; None when (23) admits no simple spin,
/// with the ``reason``), ``max_re_per_s``, ``e_fold_s``, ``modes`` (dicts with
/// ``eigenvalue`` (complex, 1/s), ``frequency_rad_s``, ``damping_ratio``, ``label``),
/// ``exact_eigenvalues`` and ``linear_exact_difference`` (functions form).
#[pyclass(module = "sam", frozen)]
pub struct Stability {
    report: StabilityReport,
}

impl Stability {
    /// Wraps a finished analysis.
    pub fn new(report: StabilityReport) -> Self {
        Stability { report }
    }
}

#[pymethods]
impl Stability {
    /// Ω, rad/s.
    #[getter]
    fn spin_rad_s(&self) -> f64 {
        self.report.spin_rad_s
    }

    /// Whether dissipation is present at linear order.
    #[getter]
    fn dissipation(&self) -> bool {
        self.report.dissipation
    }

    /// Whether the exact model was linearized too (functions form).
    #[getter]
    fn exact_available(&self) -> bool {
        self.report.exact_available
    }

    /// Why the exact model was not linearized, or None if it was: it needs the functions
    /// form, and the appendages must not be too finely meshed (more than
    /// `sam::stability::MAX_N_EXACT` coordinates).
    #[getter]
    fn exact_absent(&self) -> Option<String> {
        match (&self.report.exact_absent, self.report.exact_available) {
            (_, true) => None,
            (Some(why), false) => Some(why.clone()),
            (None, false) => Some("the exact model needs the functions form".to_string()),
        }
    }

    /// One dict per axis analysed (see the class docstring).
    #[getter]
    fn axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for a in &self.report.axes {
            let d = PyDict::new(py);
            d.set_item("axis", a.axis + 1)?;
            d.set_item("moment_kgm2", a.moment_kgm2)?;
            d.set_item("kind", a.kind)?;
            match &a.outcome {
                Outcome::NoSpin { reason } | Outcome::Unresolved { reason } => {
                    d.set_item("verdict", py.None())?;
                    d.set_item("reason", reason)?;
                }
                Outcome::Analysed(sp) => {
                    d.set_item("verdict", sp.verdict.words())?;
                    d.set_item("max_re_per_s", sp.max_re_per_s)?;
                    d.set_item("e_fold_s", sp.efold_s())?;
                    let modes = PyList::empty(py);
                    for m in &sp.modes {
                        let md = PyDict::new(py);
                        md.set_item(
                            "eigenvalue",
                            pyo3::types::PyComplex::from_doubles(
                                py,
                                m.eigenvalue.re,
                                m.eigenvalue.im,
                            ),
                        )?;
                        md.set_item("frequency_rad_s", m.frequency_rad_s)?;
                        md.set_item("damping_ratio", m.damping_ratio)?;
                        md.set_item("label", &m.label)?;
                        modes.append(md)?;
                    }
                    d.set_item("modes", modes)?;
                    let exact = sp.exact.as_ref().map(|e| {
                        e.iter()
                            .map(|z| pyo3::types::PyComplex::from_doubles(py, z.re, z.im))
                            .collect::<Vec<_>>()
                    });
                    d.set_item("exact_eigenvalues", exact)?;
                    d.set_item("linear_exact_difference", sp.linear_exact_difference)?;
                }
            }
            list.append(d)?;
        }
        Ok(list)
    }

    /// {"b1": verdict, ...}: each analysed axis's verdict (None: no simple spin).
    #[getter]
    fn verdicts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for a in &self.report.axes {
            let v = a.spectrum().map(|s| s.verdict.words());
            d.set_item(format!("b{}", a.axis + 1), v)?;
        }
        Ok(d)
    }

    /// The report as ``sam stability`` prints it (after the title line).
    fn summary(&self) -> String {
        self.report.render()
    }

    fn __repr__(&self) -> String {
        format!(
            "<sam.Stability of {:?} at {} rad/s: {}>",
            self.report.title,
            self.report.spin_rad_s,
            self.report.verdict_lines().trim_end().replace('\n', "; ")
        )
    }
}
