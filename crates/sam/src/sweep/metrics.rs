//! One case, run: the system file with the case's values, integrated, reduced to the
//! figures of its row. [`run_case`] is a pure function of the plan and the case index.
//!
//! A case's rows are never held: its figures are accumulated row by row (the summary,
//! the first crossing of the α threshold, and for `model = "both"` max |Δα| over the two
//! models run in lockstep, [`crate::compare::lockstep`]), and its motion tables, if asked
//! for, stream to disk through `.partial` files. So a case's memory does not grow with
//! its rows. Unless forced, a case whose own work estimate is absurd ([`crate::work`]) is
//! refused with its numbers before it runs.

use super::{ModelChoice, SweepPlan};
use crate::compare::{lockstep, Differences};
use crate::engine::{Engine, Model, Row};
use crate::exact::ExactModel;
use crate::integrate::{stream, Control, Flow, DEFAULT_MAX_STEPS};
use crate::linear::LinearModel;
use crate::model::System;
use crate::summary::Accumulator;
use crate::table_file::TableFile;
use crate::SamError;
use std::path::{Path, PathBuf};

/// The figures of one successful case.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// α at t_end, deg.
    pub alpha_final_deg: f64,
    /// Largest α over the run, deg.
    pub alpha_max_deg: f64,
    /// First time α crosses `alpha_threshold_deg` (linearly interpolated between output
    /// rows), s; `None` if it never does or no threshold was asked for.
    pub t_cross_s: Option<f64>,
    /// max |q_r| per coordinate.
    pub q_max_abs: Vec<f64>,
    /// Energy dissipated over the run, J (exact model only).
    pub dissipated_j: Option<f64>,
    /// max |H(t) − H(0)| / |H(0)|, H in N (H_lin for the linear model).
    pub h_drift: f64,
    /// max |ε1²+ε2²+ε3²+ε4² − 1|.
    pub eps_drift: f64,
    /// max |E_bal(t) − E_bal(0)| / (T+V)(0) (exact model only).
    pub energy_drift: Option<f64>,
    /// max |α_linear − α_exact|, deg (model = both only).
    pub max_dalpha_deg: Option<f64>,
    /// Stability verdict and e-folding time, s (when the sweep asks for it).
    pub stability: Option<(String, Option<f64>)>,
}

/// The outcome of one case: its values and its figures, or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRow {
    /// Case index.
    pub index: usize,
    /// The values of the plan's variables.
    pub values: Vec<f64>,
    /// The figures, or the error (one line) that stopped the case.
    pub outcome: Result<Metrics, String>,
}

/// How a case runs: its limits, its stop flag and where its motion tables go.
pub struct CaseOptions<'a> {
    /// Run even if the case's work estimate is absurd, without a step budget (`--force`).
    pub force: bool,
    /// Polled after every step; once true the case ends at a whole row and is not
    /// recorded ([`run_case_with`] returns `Ok(None)`).
    pub stop: &'a (dyn Fn() -> bool + Sync),
    /// The folder of each case's motion table(s) (`case_K.csv`, or `case_K_linear.csv`
    /// and `case_K_exact.csv` for both models), K zero-padded to `width` digits.
    pub tables: Option<(&'a Path, usize)>,
}

fn never() -> bool {
    false
}

impl CaseOptions<'static> {
    /// Within the limits, never stopped, no tables: what [`run_case`] uses.
    pub const PLAIN: CaseOptions<'static> = CaseOptions {
        force: false,
        stop: &never,
        tables: None,
    };
}

/// Runs case `index` of `plan` and returns its row.
pub fn run_case(plan: &SweepPlan, index: usize) -> CaseRow {
    run_case_forced(plan, index, false)
}

/// [`run_case`], with the case's own work estimate and step budget lifted if `force`.
pub fn run_case_forced(plan: &SweepPlan, index: usize, force: bool) -> CaseRow {
    let options = CaseOptions {
        force,
        ..CaseOptions::PLAIN
    };
    match run_case_with(plan, index, &options) {
        Ok(Some(row)) => row,
        // Neither happens without a stop flag or tables; recorded as a failure if it did.
        Ok(None) | Err(_) => CaseRow {
            index,
            values: plan.case(index).values,
            outcome: Err("the case was stopped".into()),
        },
    }
}

/// Runs case `index` under `options`: its row, or `None` if the stop flag ended it
/// (nothing recorded, so a resumed sweep runs it again). An error is an output that
/// cannot be written (which stops the sweep); a case that fails is a row.
pub fn run_case_with(
    plan: &SweepPlan,
    index: usize,
    options: &CaseOptions<'_>,
) -> Result<Option<CaseRow>, SamError> {
    let case = plan.case(index);
    let tables = options
        .tables
        .map(|(dir, width)| table_paths(plan, dir, index, width));
    let outcome = match simulate(plan, &case.values, options, tables.as_deref()) {
        Ok(Run::Done(m)) => Ok(m),
        Ok(Run::Stopped) => return Ok(None),
        Ok(Run::Output(e)) => return Err(e),
        Err(e) => Err(one_line(&e)),
    };
    Ok(Some(CaseRow {
        index,
        values: case.values,
        outcome,
    }))
}

/// Where case `index`'s motion tables go.
fn table_paths(plan: &SweepPlan, dir: &Path, index: usize, width: usize) -> Vec<PathBuf> {
    table_names(plan, index, width)
        .into_iter()
        .map(|name| dir.join(name))
        .collect()
}

/// The file names of case `index`'s motion tables (`--tables`), its number written with
/// `width` digits.
pub fn table_names(plan: &SweepPlan, index: usize, width: usize) -> Vec<String> {
    match plan.model {
        ModelChoice::Both => ["linear", "exact"]
            .iter()
            .map(|m| format!("case_{index:0width$}_{m}.csv"))
            .collect(),
        _ => vec![format!("case_{index:0width$}.csv")],
    }
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The system of a case: the base file with the case's values set, checked.
pub fn case_system(plan: &SweepPlan, values: &[f64]) -> crate::Result<System> {
    let mut raw = plan.base.clone();
    for (var, &v) in plan.vars.iter().zip(values) {
        var.target.set(&mut raw, v);
    }
    System::from_raw(&raw, &plan.system_file)
}

/// How a case's integration ended, short of a failure of the case.
enum Run {
    /// Its figures.
    Done(Metrics),
    /// The stop flag ended it.
    Stopped,
    /// A motion table could not be written.
    Output(SamError),
}

/// The running figures of a case: the summary of its main model, the first crossing of
/// the α threshold, max |Δα| (both models), and its tables.
struct Figures {
    summary: Accumulator,
    crossing: Option<Crossing>,
    differences: Option<Differences>,
    files: Vec<TableFile>,
    /// The first table that could not be written.
    failed: Option<SamError>,
}

impl Figures {
    /// Writes `rows` (one per table) to the case's tables; an error is kept and ends the run.
    fn write(&mut self, rows: &[&Row]) -> Flow {
        for (file, row) in self.files.iter_mut().zip(rows) {
            if let Err(e) = file.write_row(row) {
                self.failed.get_or_insert(e);
                return Flow::Stop;
            }
        }
        Flow::Continue
    }

    /// Takes the main model's row.
    fn push(&mut self, row: &Row) {
        self.summary.push(row);
        if let Some(c) = &mut self.crossing {
            c.push(row.t_s, row.alpha_deg);
        }
    }
}

fn simulate(
    plan: &SweepPlan,
    values: &[f64],
    options: &CaseOptions<'_>,
    tables: Option<&[PathBuf]>,
) -> Result<Run, String> {
    if let Some((v, x)) = plan.vars.iter().zip(values).find(|(_, x)| !x.is_finite()) {
        return Err(format!("{} = {x} is not a finite number", v.name));
    }
    let system = case_system(plan, values).map_err(|e| e.to_string())?;
    let settings = *system.integration();
    crate::work::Estimate::of(&system, &settings)
        .check(&settings, options.force)
        .map_err(|e| format!("refused before it ran: {e}"))?;
    let exact = match plan.model {
        ModelChoice::Linear => None,
        _ => Some(ExactModel::new(&system).map_err(|e| e.to_string())?),
    };
    let main_model = if exact.is_some() {
        Model::Exact
    } else {
        Model::Linear
    };
    let mut files = Vec::new();
    for (k, path) in tables.unwrap_or_default().iter().enumerate() {
        let with_energy = plan.model == ModelChoice::Exact || k == 1;
        match TableFile::create(path, system.coordinates(), with_energy) {
            Ok(f) => files.push(f),
            Err(e) => return Ok(Run::Output(e)),
        }
    }
    let mut figures = Figures {
        summary: Accumulator::new(main_model),
        crossing: plan.alpha_threshold_deg.map(Crossing::new),
        differences: (plan.model == ModelChoice::Both)
            .then(|| Differences::new(crate::compare::DEFAULT_THRESHOLD_DEG, system.n())),
        files,
        failed: None,
    };
    let mut quiet = |_: f64| {};
    let mut control = Control {
        max_steps: if options.force {
            u64::MAX
        } else {
            DEFAULT_MAX_STEPS
        },
        stop: options.stop,
        progress: &mut quiet,
    };
    let linear = LinearModel::new(&system);
    let (result, pairs) = match (&exact, plan.model) {
        (Some(exact), ModelChoice::Both) => {
            let r = lockstep(&linear, exact, &settings, &mut control, &mut |a, b| {
                let flow = figures.write(&[&a, &b]);
                if let Some(d) = &mut figures.differences {
                    d.push(&a, &b);
                }
                figures.push(&b);
                Ok(flow)
            });
            let pairs = r.as_ref().map_or(0, |l| l.pairs);
            (r.map(|_| ()), pairs)
        }
        (engine, _) => {
            let engine: &dyn Engine = match engine {
                Some(e) => e,
                None => &linear,
            };
            let mut rows = 0_u64;
            let r = stream(engine, &settings, &mut control, &mut |row| {
                rows += 1;
                let flow = figures.write(&[&row]);
                figures.push(&row);
                Ok(flow)
            });
            (r.map(|_| ()), rows)
        }
    };
    let Figures {
        summary,
        crossing,
        differences,
        files,
        failed,
    } = figures;
    if let Some(e) = failed {
        // A failed write (a full disk) is cut back to whole rows; say what is kept.
        let kept: Vec<String> = files
            .into_iter()
            .map(|f| {
                let (path, rows) = f.keep_whole_rows();
                format!(
                    "{} in {}",
                    crate::units::count(rows, "row", "rows"),
                    path.display()
                )
            })
            .collect();
        return Ok(Run::Output(e.with_advice(&format!(
            "The case's table keeps {}",
            kept.join(" and ")
        ))));
    }
    // A failed or stopped case keeps the rows of its tables as `.partial` files.
    let complete = result.is_ok() && pairs == settings.rows();
    for file in files {
        let kept = if complete {
            file.finish()
        } else {
            file.keep_partial()
        };
        if let Err(e) = kept {
            return Ok(Run::Output(e));
        }
    }
    result.map_err(|e| e.to_string())?;
    if !complete {
        return Ok(Run::Stopped);
    }
    let s = summary.finish();
    Ok(Run::Done(Metrics {
        alpha_final_deg: s.alpha_final_deg,
        alpha_max_deg: s.alpha_max_deg,
        t_cross_s: crossing.and_then(Crossing::finish),
        q_max_abs: s.q_max_abs,
        dissipated_j: s.energy_dissipated_j,
        h_drift: s.h_vector_drift,
        eps_drift: s.eps_norm_drift,
        energy_drift: s.energy_balance_drift,
        max_dalpha_deg: differences.map(|d| d.max_dalpha_deg),
        stability: if plan.stability {
            Some(stability_of(&system)?)
        } else {
            None
        },
    }))
}

/// The verdict on the simple spin about the principal axis nearest ω(0), at |ω(0)|
/// ([`crate::stability::analyse`]), as the table writes it, and its e-folding time, s.
/// A case at rest (ω(0) = 0) has no spin to analyse: `at_rest`, and its motion's figures
/// are kept (before, the whole case failed on the spin rate).
pub fn stability_of(system: &System) -> Result<(String, Option<f64>), String> {
    use crate::stability::{analyse, nearest_axis, Options, Outcome};
    let options = Options {
        axis: Some(nearest_axis(system)),
        spin_rad_s: None,
    };
    if system.omega0_rad_s().norm() == 0.0 {
        return Ok(("at_rest".to_string(), None));
    }
    let report = analyse(system, &options).map_err(|e| e.to_string())?;
    Ok(match report.axes.first().map(|a| &a.outcome) {
        Some(Outcome::Analysed(s)) => (s.verdict.token(), s.efold_s()),
        Some(Outcome::NoSpin { .. }) | None => ("no_simple_spin".to_string(), None),
        // One axis asked for: the analysis fails instead (its error above).
        Some(Outcome::Unresolved { reason }) => return Err(reason.clone()),
    })
}

/// The first time α passes a threshold (upwards if it starts below, downwards if it
/// starts above), interpolated linearly between rows; the first row's time if it starts on
/// it. Row by row: [`Crossing::push`] each (t, α) in order, then [`Crossing::finish`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    threshold_deg: f64,
    /// The first row's side of the threshold, and the previous row (t, α).
    seen: Option<(f64, (f64, f64))>,
    found: Option<f64>,
}

impl Crossing {
    /// Watching for `threshold_deg`.
    pub fn new(threshold_deg: f64) -> Self {
        Crossing {
            threshold_deg,
            seen: None,
            found: None,
        }
    }

    /// Takes the next row's time, s, and α, deg.
    pub fn push(&mut self, t_s: f64, alpha_deg: f64) {
        if self.found.is_some() {
            return;
        }
        let thr = self.threshold_deg;
        match self.seen {
            None => {
                if alpha_deg == thr {
                    self.found = Some(t_s);
                }
                self.seen = Some(((alpha_deg - thr).signum(), (t_s, alpha_deg)));
            }
            Some((side, (ta, a))) => {
                let d = alpha_deg - thr;
                if d == 0.0 || d.signum() != side {
                    let f = (thr - a) / (alpha_deg - a);
                    self.found = Some(ta + f * (t_s - ta));
                }
                self.seen = Some((side, (t_s, alpha_deg)));
            }
        }
    }

    /// The crossing time, s, if α crossed.
    pub fn finish(self) -> Option<f64> {
        self.found
    }
}

/// The first time α passes `threshold_deg` in `rows` ([`Crossing`]).
pub fn first_crossing(rows: &[Row], threshold_deg: f64) -> Option<f64> {
    let mut c = Crossing::new(threshold_deg);
    for r in rows {
        c.push(r.t_s, r.alpha_deg);
    }
    c.finish()
}
