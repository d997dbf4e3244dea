//! What a test problem must produce: figures of a run (α, ω, q, drifts), each with the
//! range it must fall in and where that range comes from, and the check of runs against
//! them.

use crate::engine::Model;
use crate::integrate::Trajectory;
use crate::model::System;
use crate::summary::Summary;
use std::fmt;
use std::ops::RangeInclusive;

/// A figure of a run, measured from its trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Figure {
    /// α(0), deg.
    InitialAlphaDeg,
    /// α(t_end) − α(0), deg.
    AlphaRiseDeg,
    /// max |α(t) − α(0)| over the run, deg.
    AlphaSpreadDeg,
    /// ω · b_axis (axis 0, 1, 2) on the row at t_s, rad/s.
    OmegaAt {
        /// 0, 1 or 2.
        axis: usize,
        /// A time on the output grid, s.
        t_s: f64,
    },
    /// max |q_r| over the run (r 0-based), in the coordinate's unit.
    MaxAbsQ(usize),
    /// max |H(t) − H(0)| / |H(0)|, H in N-components.
    HDrift,
    /// max |ε1² + ε2² + ε3² + ε4² − 1|.
    EpsNormDrift,
    /// max |E_bal(t) − E_bal(0)| / T(0), E_bal = T + V − W_dissipated (exact model only).
    EnergyBalanceDrift,
    /// max |α_linear − α_exact| over the run, deg (reads both models' runs).
    MaxDeltaAlphaDeg,
}

impl fmt::Display for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Figure::InitialAlphaDeg => write!(f, "alpha(0), deg"),
            Figure::AlphaRiseDeg => write!(f, "alpha(t_end) - alpha(0), deg"),
            Figure::AlphaSpreadDeg => write!(f, "max |alpha - alpha(0)|, deg"),
            Figure::OmegaAt { axis, t_s } => write!(f, "omega{} at t = {t_s} s, rad/s", axis + 1),
            Figure::MaxAbsQ(r) => write!(f, "max |q_{}|", r + 1),
            Figure::HDrift => write!(f, "relative drift of H in N"),
            Figure::EpsNormDrift => write!(f, "drift of the eps norm"),
            Figure::EnergyBalanceDrift => write!(f, "relative drift of the energy balance"),
            Figure::MaxDeltaAlphaDeg => write!(f, "max |alpha_linear - alpha_exact|, deg"),
        }
    }
}

/// A figure a run must produce: its range, the model whose run it reads, and the source.
#[derive(Debug, Clone, PartialEq)]
pub struct Expected {
    /// What is measured.
    pub figure: Figure,
    /// The run it reads (both runs for [`Figure::MaxDeltaAlphaDeg`]).
    pub model: Model,
    /// Where the value must lie.
    pub range: RangeInclusive<f64>,
    /// Where the range comes from (published figure, analytic solution, conservation law).
    pub source: &'static str,
}

impl Expected {
    /// The figure measured on `runs` (by model); `None` if a run it reads is missing, or
    /// the figure does not exist for it (a time off the grid, a coordinate it lacks).
    pub fn measure(&self, runs: &[&Trajectory]) -> Option<f64> {
        let run = |m: Model| runs.iter().find(|t| t.model == m).copied();
        let traj = run(self.model)?;
        let summary = || Summary::of(traj);
        match self.figure {
            Figure::InitialAlphaDeg => traj.rows.first().map(|r| r.alpha_deg),
            Figure::AlphaRiseDeg => {
                let (first, last) = (traj.rows.first()?, traj.rows.last()?);
                Some(last.alpha_deg - first.alpha_deg)
            }
            Figure::AlphaSpreadDeg => {
                let a0 = traj.rows.first()?.alpha_deg;
                Some(
                    traj.rows
                        .iter()
                        .map(|r| (r.alpha_deg - a0).abs())
                        .fold(0.0, f64::max),
                )
            }
            Figure::OmegaAt { axis, t_s } => {
                let row = traj.rows.iter().find(|r| (r.t_s - t_s).abs() < 1e-9)?;
                row.omega.get(axis).copied()
            }
            Figure::MaxAbsQ(r) => summary().q_max_abs.get(r).copied(),
            Figure::HDrift => Some(summary().h_vector_drift),
            Figure::EpsNormDrift => Some(summary().eps_norm_drift),
            Figure::EnergyBalanceDrift => summary().energy_balance_drift,
            Figure::MaxDeltaAlphaDeg => {
                let (linear, exact) = (run(Model::Linear)?, run(Model::Exact)?);
                (linear.rows.len() == exact.rows.len()).then(|| {
                    linear
                        .rows
                        .iter()
                        .zip(&exact.rows)
                        .map(|(a, b)| (a.alpha_deg - b.alpha_deg).abs())
                        .fold(0.0, f64::max)
                })
            }
        }
    }
}

/// A test problem: its input and the figures a run of it must produce.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Short name (benchmark and test labels).
    pub name: &'static str,
    /// What it is and where it comes from.
    pub provenance: &'static str,
    /// The system file's text.
    pub toml: String,
    /// The figures its runs must produce.
    pub expected: Vec<Expected>,
}

/// A figure that a run missed, or could not be measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Miss {
    /// The expectation.
    pub expected: Expected,
    /// The value measured (`None`: the run it reads was not given, or lacks the figure).
    pub value: Option<f64>,
}

impl fmt::Display for Miss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.expected;
        let (lo, hi) = (e.range.start(), e.range.end());
        match self.value {
            Some(v) => write!(
                f,
                "{} ({}): {v:e}, outside {lo:e}..={hi:e}",
                e.figure, e.model
            )?,
            None => write!(f, "{} ({}): not measured (run missing)", e.figure, e.model)?,
        }
        write!(f, " [{}]", e.source)
    }
}

impl Problem {
    /// The checked system (the problem's text is sam's own, so an error is a bug in it).
    pub fn system(&self) -> crate::Result<System> {
        System::from_toml_str(&self.toml, &format!("{}.toml", self.name))
    }

    /// The models whose runs [`Problem::check`] needs.
    pub fn models(&self) -> Vec<Model> {
        let mut models = Vec::new();
        for e in &self.expected {
            let needs: &[Model] = match e.figure {
                Figure::MaxDeltaAlphaDeg => &[Model::Linear, Model::Exact],
                _ => std::slice::from_ref(&e.model),
            };
            for m in needs {
                if !models.contains(m) {
                    models.push(*m);
                }
            }
        }
        models
    }

    /// Every expected figure that `runs` miss (empty: all met).
    pub fn check(&self, runs: &[&Trajectory]) -> Vec<Miss> {
        self.expected
            .iter()
            .filter_map(|e| {
                let value = e.measure(runs);
                match value {
                    Some(v) if e.range.contains(&v) => None,
                    _ => Some(Miss {
                        expected: e.clone(),
                        value,
                    }),
                }
            })
            .collect()
    }
}
