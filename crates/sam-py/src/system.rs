//! `sam.System`: a checked system, and the runs made of it.

use crate::chart::{chart_error, Chart};
use crate::errors::{argument_error, check_memory, check_work, real, to_py, Real};
use crate::interrupt::Interrupt;
use crate::results::{Comparison, Run};
use crate::stability::{axis_index, stability_error, Stability};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sam::exact::ExactModel;
use sam::integrate::{integrate_with, Control, Setting};
use sam::integrate::{Integration, Method};
use sam::linear::LinearModel;
use sam::work::Estimate;
use sam::SamError;
use std::path::PathBuf;
use std::sync::Arc;

/// Integrates `engine` under the step budget of `sam run` ([`Estimate::max_steps`]: none
/// if `force`), stopped by Ctrl-C ([`Interrupt`]); an integration error names `file`, as
/// `sam run`'s does.
fn integrate_budgeted(
    engine: &dyn sam::engine::Engine,
    settings: &Integration,
    force: bool,
    file: &str,
    interrupt: &Interrupt,
) -> sam::Result<sam::integrate::Trajectory> {
    let mut quiet = |_: f64| {};
    let stop = || interrupt.stop();
    let mut control = Control {
        max_steps: Estimate::max_steps(force),
        stop: &stop,
        progress: &mut quiet,
    };
    // A failure carries the advice `sam run` gives for the method that failed (sam::advice).
    let traj = integrate_with(engine, settings, &mut control)
        .map_err(|e| sam::advice::explained(e.in_file(file), &engine.time_scales(), settings))?;
    // Stopped at a whole row by Ctrl-C: the rows so far are not the run asked for.
    if interrupt.seen() {
        return Err(SamError::Stopped {
            model: traj.model,
            t_s: traj.rows.last().map_or(0.0, |r| r.t_s),
        });
    }
    Ok(traj)
}

/// `, name=value` for each keyword given, for the report's record of the call.
fn keywords(given: &[(&str, Option<String>)]) -> String {
    given
        .iter()
        .filter_map(|(name, value)| value.as_ref().map(|v| format!(", {name}={v}")))
        .collect()
}

/// A comparison threshold checked as the CLI checks `--threshold`.
fn check_threshold(file: &str, threshold: f64) -> PyResult<()> {
    let written = sam::units::written(threshold);
    let reason = if !(threshold.is_finite() && threshold > 0.0) {
        format!("must be a positive number of degrees, found {written}")
    } else if threshold >= 180.0 {
        // As the CLI's --threshold: α is an angle from 0° to 180°.
        format!(
            "must be below 180 (degrees), found {written}: alpha is an angle from 0 to 180 \
             degrees, so |delta alpha| can never exceed {written} and every run would be \
             judged trustworthy"
        )
    } else {
        return Ok(());
    };
    Err(argument_error(file, "threshold", &reason))
}

/// `vary`: one range or a list of them.
#[derive(FromPyObject)]
enum Vary {
    One(String),
    Many(Vec<String>),
}

/// A spacecraft system read from a TOML file and checked, ready to integrate.
///
/// Build one with ``System.from_file(path)`` or ``System.from_toml(text)``; bad input raises
/// ``sam.InputError`` naming the file, the field and the problem. ``run()`` integrates one
/// model, ``compare()`` both; the GIL is released while they integrate.
#[pyclass(module = "sam", frozen)]
pub struct System {
    pub(crate) inner: Arc<sam::model::System>,
    /// The input's text, for the report's record.
    text: Arc<String>,
}

/// The system with the call's overrides of its integration settings, checked as the CLI
/// checks its flags; errors name the argument (or the file's value it no longer fits).
fn with_settings(
    system: &sam::model::System,
    t_end: Option<Real>,
    dt: Option<Real>,
    rtol: Option<Real>,
    atol: Option<Real>,
    method: Option<&str>,
) -> PyResult<sam::model::System> {
    let (t_end, dt, rtol, atol) = (real(t_end), real(dt), real(rtol), real(atol));
    let file = system.integration();
    let method = match method {
        None => file.method,
        Some(name) => Method::from_name(name).ok_or_else(|| {
            argument_error(
                system.source(),
                "method",
                &format!("must be {}, found {name:?}", Method::allowed()),
            )
        })?,
    };
    let s = Integration {
        t_end_s: t_end.unwrap_or(file.t_end_s),
        dt_s: dt.unwrap_or(file.dt_s),
        rtol: rtol.unwrap_or(file.rtol),
        atol: atol.unwrap_or(file.atol),
        method,
    };
    system.clone().with_integration(s).map_err(|e| {
        let key = e.setting().key();
        let given = match e.setting() {
            Setting::TEnd => t_end.is_some(),
            Setting::Dt => dt.is_some(),
            Setting::Rtol => rtol.is_some(),
            Setting::Atol => atol.is_some(),
        };
        let field = if given {
            key.to_string()
        } else {
            format!("integration.{key} (from the file)")
        };
        argument_error(system.source(), &field, &e.to_string())
    })
}

#[pymethods]
impl System {
    /// Reads and checks a system file (TOML); raises ``InputError`` on bad input.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let (inner, text) = py
            .detach(|| {
                // Read once (within the size limit of docs/input.md, "Limits"), checked
                // as `System::from_file` checks it.
                let file = path.display().to_string();
                let text = sam::input::read::read_text(&path, &file)?;
                let system = sam::model::System::from_toml_str(&text, &file)?;
                Ok::<_, SamError>((system, text))
            })
            .map_err(to_py)?;
        Ok(System {
            inner: Arc::new(inner),
            text: Arc::new(text),
        })
    }

    /// Checks a system given as TOML text; ``name`` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, name: &str) -> PyResult<Self> {
        let inner = py
            .detach(|| sam::model::System::from_toml_str(text, name))
            .map_err(to_py)?;
        Ok(System {
            inner: Arc::new(inner),
            text: Arc::new(text.to_string()),
        })
    }

    /// The title from the file.
    #[getter]
    fn title(&self) -> &str {
        self.inner.title()
    }

    /// The file it came from (or the name given to ``from_toml``).
    #[getter]
    fn source(&self) -> &str {
        self.inner.source()
    }

    /// The date from the file, free text, or None.
    #[getter]
    fn date(&self) -> Option<&str> {
        self.inner.date()
    }

    /// Names of the internal coordinates q_1..q_n.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.inner.coordinates().to_vec()
    }

    /// Names of the bodies, in the file's order.
    #[getter]
    fn bodies(&self) -> Vec<String> {
        self.inner.bodies().iter().map(|b| b.name.clone()).collect()
    }

    /// Whether the geometry is given as functions of q (so the exact model is available).
    #[getter]
    fn has_functions(&self) -> bool {
        self.inner.has_functions()
    }

    /// The file's integration settings: {"t_end": s, "dt": s, "rtol": .., "atol": ..,
    /// "method": "auto" | "dop853" | "bdf" | "esdirk34" | "kvaerno5"}.
    #[getter]
    fn integration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.integration();
        let d = PyDict::new(py);
        d.set_item("t_end", s.t_end_s)?;
        d.set_item("dt", s.dt_s)?;
        d.set_item("rtol", s.rtol)?;
        d.set_item("atol", s.atol)?;
        d.set_item("method", s.method.name())?;
        Ok(d)
    }

    /// What ``sam check`` prints on stdout: the input echo, the derived quantities at
    /// q = 0 (S*, Ĩ, M̃, h̃_r, U and the simple-spin test), the linear engine, the
    /// stability verdicts, the integration method and the verdict line (``check  OK: …`` or
    /// ``NOT READY: …``; ``check_work()`` raises where it says NOT READY).
    fn describe(&self, py: Python<'_>) -> String {
        let system = &self.inner;
        py.detach(|| {
            let mut text = sam::check::details(system);
            text.push_str(&sam::check::Verdict::of(system).render());
            text
        })
    }

    /// ``sam check``'s verdict: raises ``sam.WorkError`` (with the message and the numbers
    /// ``run()`` would raise) when ``run()``, ``compare()`` and ``report()`` would refuse the
    /// system with these settings (the file's, or the keywords', as in ``run()``): too many
    /// rows or steps, or q diverging over more than 20 e-foldings. ``sam check`` exits 1
    /// where this raises. ``force=True`` passes, as ``--force`` does.
    #[pyo3(signature = (t_end = None, dt = None, rtol = None, atol = None, method = None, force = false))]
    #[allow(
        clippy::too_many_arguments,
        reason = "one argument per Python keyword, as the signature shows"
    )]
    fn check_work(
        &self,
        py: Python<'_>,
        t_end: Option<Real>,
        dt: Option<Real>,
        rtol: Option<Real>,
        atol: Option<Real>,
        method: Option<&str>,
        force: bool,
    ) -> PyResult<()> {
        let system = with_settings(&self.inner, t_end, dt, rtol, atol, method)?;
        check_work(py, &system, force)
    }

    /// Integrates one model and returns a ``Run``.
    ///
    /// ``model`` is ``"linear"`` (SAM's equations, linearized in q) or ``"exact"`` (the
    /// nonlinear equations; functions form only). ``t_end``, ``dt`` (s), ``rtol`` and
    /// ``atol`` override the file's ``[integration]``, and ``method`` (``"auto"``,
    /// ``"dop853"``, ``"bdf"``, ``"esdirk34"`` or ``"kvaerno5"``) its ``integration.method``. The GIL is released while
    /// integrating.
    ///
    /// Before any work the run's cost is estimated as ``sam run`` estimates it: more than
    /// 2·10⁷ rows, or more than 10⁸ steps forced by the fastest time scale, raises
    /// ``sam.WorkError`` with the numbers. ``force=True`` insists (``--force``), and also
    /// lifts the step budget.
    #[pyo3(signature = (model = "linear", t_end = None, dt = None, rtol = None, atol = None, method = None, force = false))]
    #[allow(
        clippy::too_many_arguments,
        reason = "one argument per Python keyword, as the signature shows"
    )]
    fn run(
        &self,
        py: Python<'_>,
        model: &str,
        t_end: Option<Real>,
        dt: Option<Real>,
        rtol: Option<Real>,
        atol: Option<Real>,
        method: Option<&str>,
        force: bool,
    ) -> PyResult<Run> {
        let system = Arc::new(with_settings(&self.inner, t_end, dt, rtol, atol, method)?);
        let s = *system.integration();
        // The method line of `sam run`'s summary: which method, and why.
        let method_line = |engine: &dyn sam::engine::Engine| {
            sam::summary::method_line(&sam::integrate::choose(&s, &engine.time_scales()))
        };
        // Built before the work check, so that a constants file asked for the exact model
        // fails first, as in `sam run`.
        // Send, not Sync (the exact engine keeps per-evaluation buffers): moved into the run.
        let engine: Box<dyn sam::engine::Engine + Send> = match model {
            "linear" => Box::new(LinearModel::new(&system)),
            "exact" => Box::new(ExactModel::new(&system).map_err(to_py)?),
            other => {
                return Err(argument_error(
                    system.source(),
                    "model",
                    &format!("must be \"linear\" or \"exact\", found {other:?}"),
                ))
            }
        };
        check_work(py, &system, force)?;
        let which = if model == "exact" {
            sam::engine::Model::Exact
        } else {
            sam::engine::Model::Linear
        };
        check_memory(py, &system, &[which], force)?;
        let method = method_line(engine.as_ref());
        let file = system.source().to_string();
        let interrupt = Interrupt::new();
        let traj =
            py.detach(move || integrate_budgeted(engine.as_ref(), &s, force, &file, &interrupt));
        let mut run = Run::new(py, system, traj.map_err(to_py)?)?;
        run.method_line = Some(method);
        Ok(run)
    }

    /// Integrates both models on the same grid and compares them (``sam compare``).
    ///
    /// ``threshold`` is the |Δα| in degrees beyond which the linearization is judged
    /// untrustworthy (default 0.2°, the paper's figure). Functions form only. The settings
    /// keywords, the work estimate and ``force`` are those of ``run()``.
    #[pyo3(signature = (threshold = Real(sam::compare::DEFAULT_THRESHOLD_DEG), t_end = None, dt = None, rtol = None, atol = None, method = None, force = false))]
    #[allow(
        clippy::too_many_arguments,
        reason = "one argument per Python keyword, as the signature shows"
    )]
    fn compare(
        &self,
        py: Python<'_>,
        threshold: Real,
        t_end: Option<Real>,
        dt: Option<Real>,
        rtol: Option<Real>,
        atol: Option<Real>,
        method: Option<&str>,
        force: bool,
    ) -> PyResult<Comparison> {
        let system = Arc::new(with_settings(&self.inner, t_end, dt, rtol, atol, method)?);
        let threshold = threshold.0;
        check_threshold(self.inner.source(), threshold)?;
        // The exact model first, as in `sam compare`: a constants file fails before work.
        let exact = ExactModel::new(&system).map_err(to_py)?;
        check_work(py, &system, force)?;
        let both = [sam::engine::Model::Linear, sam::engine::Model::Exact];
        check_memory(py, &system, &both, force)?;
        let s = *system.integration();
        let shared = Arc::clone(&system);
        let interrupt = Interrupt::new();
        let c = py
            .detach(move || -> sam::Result<_> {
                let file = shared.source();
                let linear = LinearModel::new(&shared);
                let linear = integrate_budgeted(&linear, &s, force, file, &interrupt)?;
                let exact = integrate_budgeted(&exact, &s, force, file, &interrupt)?;
                Ok(sam::compare::Comparison::of(linear, exact, threshold))
            })
            .map_err(to_py)?;
        Comparison::new(py, system, c)
    }

    /// The stability of the simple spins about the principal axes (``sam stability``):
    /// eigenvalues of both models' variational equations about ω = Ω b_k, q = q̇ = 0, and a
    /// verdict per axis. ``axis`` (1, 2 or 3) analyses one axis only; ``spin`` is Ω in
    /// rad/s (default |ω(0)| of the file).
    #[pyo3(signature = (axis = None, spin = None))]
    fn stability(
        &self,
        py: Python<'_>,
        axis: Option<usize>,
        spin: Option<Real>,
    ) -> PyResult<Stability> {
        let file = self.inner.source();
        let options = sam::stability::Options {
            axis: axis_index(file, axis)?,
            spin_rad_s: real(spin),
        };
        let report = py
            .detach(|| sam::stability::analyse(&self.inner, &options))
            .map_err(|e| stability_error(file, e))?;
        Ok(Stability::new(report))
    }

    /// A stability design chart (``sam stability --vary``): the simple spin about ``axis``
    /// (1, 2 or 3; default the principal axis nearest ω(0)) analysed at every point of a
    /// grid of one or two parameters. ``vary`` is one text or a list of two, each
    /// ``"NAME=LO..HI:N"`` or ``"NAME=LO..HI:N:log"``; NAME is a parameter of the file or
    /// ``spin`` (Ω, rad/s). ``spin`` fixes Ω when it is not varied. Returns a ``Chart``.
    #[pyo3(signature = (vary, axis = None, spin = None))]
    fn stability_chart(
        &self,
        py: Python<'_>,
        vary: Vary,
        axis: Option<usize>,
        spin: Option<Real>,
    ) -> PyResult<Chart> {
        let file = self.inner.source();
        let specs = match vary {
            Vary::One(s) => vec![s],
            Vary::Many(v) => v,
        };
        let ranges = specs
            .iter()
            .map(|s| sam::stability::chart::Range::parse(s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| chart_error(file, e))?;
        let raw = sam::stability::chart::parse_raw(&self.text, file).map_err(to_py)?;
        let axis = axis_index(file, axis)?;
        let interrupt = Interrupt::new();
        let points: usize = ranges.iter().map(|r| r.points).product();
        let done = std::sync::atomic::AtomicUsize::new(0);
        // The points run on the chart's threads; this thread asks Python (Ctrl-C), and the
        // sink, handed each point in order, ends the chart once a signal was seen.
        let chart = py.detach(|| {
            interrupt.watch(|| {
                let mut sink = |_: &sam::stability::chart::ChartPoint| {
                    if interrupt.stop() {
                        // Never shown: the stop is raised as KeyboardInterrupt below.
                        return Err(SamError::Stopped {
                            model: sam::engine::Model::Linear,
                            t_s: 0.0,
                        });
                    }
                    done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    Ok(())
                };
                sam::stability::chart::chart_streamed(
                    &raw,
                    file,
                    &ranges,
                    axis,
                    real(spin),
                    &mut sink,
                )
            })
        });
        if interrupt.seen() {
            return Err(PyKeyboardInterrupt::new_err(format!(
                "the chart was stopped on request: {} of {points} points had been analysed; \
                 no chart is returned",
                done.load(std::sync::atomic::Ordering::Relaxed)
            )));
        }
        Chart::new(chart.map_err(|e| chart_error(file, e))?, file)
    }

    /// Writes the one-page HTML report of ``sam report`` into ``output`` (created if
    /// needed): ``report.html`` with the input, the derived quantities, the summaries, the
    /// plots and (functions form) the linear-versus-exact verdict, beside ``linear.csv``
    /// and ``exact.csv``. Returns the page's path. The settings keywords (``method``
    /// included), the work estimate and ``force`` are those of ``run()``, as ``sam report``
    /// takes ``--t-end``, ``--dt``, ``--rtol``, ``--atol``, ``--method`` and ``--force``.
    #[pyo3(signature = (output = PathBuf::from("report"), threshold = Real(sam::compare::DEFAULT_THRESHOLD_DEG), t_end = None, dt = None, rtol = None, atol = None, method = None, force = false))]
    #[allow(
        clippy::too_many_arguments,
        reason = "the keyword arguments of sam report's options"
    )]
    fn report(
        &self,
        py: Python<'_>,
        output: PathBuf,
        threshold: Real,
        t_end: Option<Real>,
        dt: Option<Real>,
        rtol: Option<Real>,
        atol: Option<Real>,
        method: Option<&str>,
        force: bool,
    ) -> PyResult<PathBuf> {
        let system = with_settings(&self.inner, t_end, dt, rtol, atol, method)?;
        let threshold = threshold.0;
        check_threshold(self.inner.source(), threshold)?;
        // As `sam report -o` checks it: a writable folder (or one to create), whose three
        // files are absent or regular files other than the system's own file.
        let written = ["report.html", "linear.csv", "exact.csv"];
        let input = std::path::Path::new(self.inner.source());
        sam::target::check_folder("output", &output, &written, &[input]).map_err(|e| {
            let reason = format!("{}: {}", e.path.display(), e.problem);
            argument_error(&output.display().to_string(), "output", &reason)
        })?;
        check_work(py, &system, force)?;
        let options = sam::report::Options {
            threshold_deg: threshold,
            command_line: format!(
                "python: sam.System({:?}).report({:?}, threshold={threshold}{})",
                self.inner.source(),
                output.display().to_string(),
                keywords(&[
                    ("t_end", t_end.map(|v| v.0.to_string())),
                    ("dt", dt.map(|v| v.0.to_string())),
                    ("rtol", rtol.map(|v| v.0.to_string())),
                    ("atol", atol.map(|v| v.0.to_string())),
                    ("method", method.map(|m| format!("{m:?}"))),
                    ("force", force.then(|| "True".to_string())),
                ])
            ),
            input_name: self.inner.source().to_string(),
            input_text: self.text.as_ref().clone(),
            max_steps: Estimate::max_steps(force),
        };
        let interrupt = Interrupt::new();
        let stop = || interrupt.stop();
        py.detach(|| {
            let report =
                sam::report::Report::write(&system, &options, &output, &stop, &mut |_, _| {})?;
            report.page().map(std::path::Path::to_path_buf)
        })
        .map_err(to_py)
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        let form = if s.has_functions() {
            "functions"
        } else {
            "constants"
        };
        format!(
            "<sam.System {:?} from {}: {} bodies, n = {} ({}), {} form, t_end = {} s, dt = {} s>",
            s.title(),
            s.source(),
            s.bodies().len(),
            s.n(),
            s.coordinates().join(", "),
            form,
            s.integration().t_end_s,
            s.integration().dt_s
        )
    }
}
