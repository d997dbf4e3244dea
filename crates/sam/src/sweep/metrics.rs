//! One case, run: the system file with the case's values, integrated, reduced to the
//! figures of its row. [`run_case`] is a pure function of the plan and the case index.

use super::{ModelChoice, SweepPlan};
use crate::compare::Comparison;
use crate::engine::Row;
use crate::exact::ExactModel;
use crate::integrate::{integrate, Trajectory};
use crate::linear::LinearModel;
use crate::model::System;
use crate::summary::Summary;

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

/// Runs case `index` of `plan` and returns its row.
pub fn run_case(plan: &SweepPlan, index: usize) -> CaseRow {
    run_case_with_tables(plan, index).0
}

/// Runs case `index` and also returns its trajectories (one, or linear and exact).
pub fn run_case_with_tables(plan: &SweepPlan, index: usize) -> (CaseRow, Vec<Trajectory>) {
    let case = plan.case(index);
    let (outcome, trajectories) = match simulate(plan, &case.values) {
        Ok((m, t)) => (Ok(m), t),
        Err(e) => (Err(one_line(&e)), Vec::new()),
    };
    let row = CaseRow {
        index,
        values: case.values,
        outcome,
    };
    (row, trajectories)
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

fn simulate(plan: &SweepPlan, values: &[f64]) -> Result<(Metrics, Vec<Trajectory>), String> {
    if let Some((v, x)) = plan.vars.iter().zip(values).find(|(_, x)| !x.is_finite()) {
        return Err(format!("{} = {x} is not a finite number", v.name));
    }
    let system = case_system(plan, values).map_err(|e| e.to_string())?;
    let settings = *system.integration();
    let run = |linear: bool| -> Result<Trajectory, String> {
        let traj = if linear {
            integrate(&LinearModel::new(&system), &settings, &mut |_| {})
        } else {
            let engine = ExactModel::new(&system).map_err(|e| e.to_string())?;
            integrate(&engine, &settings, &mut |_| {})
        };
        traj.map_err(|e| e.to_string())
    };
    let (main, dalpha, trajectories) = match plan.model {
        ModelChoice::Linear => {
            let l = run(true)?;
            (l.clone(), None, vec![l])
        }
        ModelChoice::Exact => {
            let e = run(false)?;
            (e.clone(), None, vec![e])
        }
        ModelChoice::Both => {
            let l = run(true)?;
            let e = run(false)?;
            let c = Comparison::of(l, e, crate::compare::DEFAULT_THRESHOLD_DEG);
            (
                c.exact.clone(),
                Some(c.max_dalpha_deg),
                vec![c.linear, c.exact],
            )
        }
    };
    let s = Summary::of(&main);
    let metrics = Metrics {
        alpha_final_deg: s.alpha_final_deg,
        alpha_max_deg: s.alpha_max_deg,
        t_cross_s: plan
            .alpha_threshold_deg
            .and_then(|thr| first_crossing(&main.rows, thr)),
        q_max_abs: s.q_max_abs,
        dissipated_j: s.energy_dissipated_j,
        h_drift: s.h_vector_drift,
        eps_drift: s.eps_norm_drift,
        energy_drift: s.energy_balance_drift,
        max_dalpha_deg: dalpha,
        stability: if plan.stability {
            Some(stability_of(&system)?)
        } else {
            None
        },
    };
    Ok((metrics, trajectories))
}

/// The verdict on the simple spin about the principal axis nearest ω(0), at |ω(0)|
/// ([`crate::stability::analyse`]), as the table writes it, and its e-folding time, s.
pub fn stability_of(system: &System) -> Result<(String, Option<f64>), String> {
    use crate::stability::{analyse, nearest_axis, Options, Outcome};
    let options = Options {
        axis: Some(nearest_axis(system)),
        spin_rad_s: None,
    };
    let report = analyse(system, &options).map_err(|e| e.to_string())?;
    Ok(match report.axes.first().map(|a| &a.outcome) {
        Some(Outcome::Analysed(s)) => (s.verdict.token(), s.efold_s()),
        Some(Outcome::NoSpin { .. }) | None => ("no_simple_spin".to_string(), None),
    })
}

/// The first time α passes `threshold_deg` (upwards if it starts below, downwards if it
/// starts above), interpolated linearly between rows; 0 if it starts on it.
pub fn first_crossing(rows: &[Row], threshold_deg: f64) -> Option<f64> {
    let first = rows.first()?;
    let side = (first.alpha_deg - threshold_deg).signum();
    if first.alpha_deg == threshold_deg {
        return Some(first.t_s);
    }
    rows.windows(2).find_map(|w| {
        let (a, b) = (&w[0], &w[1]);
        let d = b.alpha_deg - threshold_deg;
        if d == 0.0 || d.signum() != side {
            let f = (threshold_deg - a.alpha_deg) / (b.alpha_deg - a.alpha_deg);
            Some(a.t_s + f * (b.t_s - a.t_s))
        } else {
            None
        }
    })
}
