//! Linear versus exact: how far SAM's linearization can be trusted for a given motion.
//!
//! Both models are integrated on the same grid with the same tolerances; the comparison
//! reports the largest differences in α, q_r and q̇_r and the first time |Δα| exceeds a
//! threshold (default 0.2°, the paper's figure for its example) beyond its value at t = 0.
//!
//! The two α already differ at t = 0 when q(0) ≠ 0: the linear model's inertia is
//! Ĩ + A_r q_r, without the terms of second order in q, so its H and α at the start are
//! not the exact ones (0.207° for the paper's damper started at x(0) = 0.8 m). That offset
//! is the linearization's definition, not its motion, and it fades as q does; the motion
//! is judged by how far |Δα(t)| grows beyond |Δα(0)| ([`Differences::excess_deg`]), and
//! the offset is reported beside it (reviewer's R30: the verdict had been "NOT trustworthy
//! beyond t = 0 s", before any motion).
//!
//! The differences are accumulated row pair by row pair ([`Differences`]), so they need
//! none of the rows in memory: [`lockstep`] runs the two models side by side over the
//! output grid and streams both tables to disk (`sam compare`, `sam report`, sweeps of
//! `model = "both"`); [`Comparison`] keeps both trajectories in memory as well (Python).

use crate::engine::{Model, Row};
use crate::exact::ExactModel;
use crate::integrate::{integrate, Trajectory};
use crate::linear::LinearModel;
use crate::model::System;
use crate::units::{with_unit, Unit};
use crate::Result;

pub mod lockstep;

pub use lockstep::{lockstep, to_tables, PairRun};

/// The paper's agreement figure for its example, degrees.
pub const DEFAULT_THRESHOLD_DEG: f64 = 0.2;

/// The same system with every coordinate locked (a rigid body with the same inertia and
/// ω(0)), integrated on the same grid: the paper's Fig. 2 "rigid body motion" line, which
/// `run --plot` and the report draw beside the motion.
pub fn rigid_body(system: &System) -> Result<Trajectory> {
    let locked = system.locked();
    integrate(
        &LinearModel::new(&locked),
        locked.integration(),
        &mut |_| {},
    )
}

/// The largest differences between the two models over a run, accumulated pair of rows
/// by pair of rows ([`Differences::push`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Differences {
    /// max |α_lin − α_exact|, deg.
    pub max_dalpha_deg: f64,
    /// Time of that maximum, s.
    pub max_dalpha_time_s: f64,
    /// max |Δq_r| per coordinate.
    pub max_dq: Vec<f64>,
    /// max |Δq̇_r| per coordinate.
    pub max_dq_dot: Vec<f64>,
    /// The threshold used, deg.
    pub threshold_deg: f64,
    /// First time |Δα| exceeded its value at t = 0 by more than the threshold
    /// ([`Differences::excess_deg`]), if it did.
    pub first_exceed_s: Option<f64>,
    /// α_lin − α_exact at the first pair of rows (t = 0), deg: second order in q(0).
    pub initial_dalpha_deg: f64,
    /// Whether a pair of rows was taken yet.
    started: bool,
    /// Time of the last pair of rows, s.
    pub t_end_s: f64,
}

impl Differences {
    /// No rows yet, for `coordinates` coordinates, judged by `threshold_deg`.
    pub fn new(threshold_deg: f64, coordinates: usize) -> Self {
        Differences {
            max_dalpha_deg: 0.0,
            max_dalpha_time_s: 0.0,
            max_dq: vec![0.0; coordinates],
            max_dq_dot: vec![0.0; coordinates],
            threshold_deg,
            first_exceed_s: None,
            initial_dalpha_deg: 0.0,
            started: false,
            t_end_s: 0.0,
        }
    }

    /// How far |Δα| may grow beyond |Δα(0)| before the motion counts as not followed: the
    /// threshold; the first time it does is [`Differences::first_exceed_s`].
    pub fn excess_deg(&self, dalpha_deg: f64) -> f64 {
        dalpha_deg.abs() - self.initial_dalpha_deg.abs()
    }

    /// Whether the offset at t = 0 is worth a word: at least 1e-3 of the threshold (the
    /// paper's example starts at 2e-15°).
    pub fn initial_offset_shown(&self) -> bool {
        self.initial_dalpha_deg.abs() >= 1e-3 * self.threshold_deg
    }

    /// Takes the next pair of rows (the linear model's `a`, the exact model's `b`, at the
    /// same time).
    pub fn push(&mut self, a: &Row, b: &Row) {
        let signed = a.alpha_deg - b.alpha_deg;
        if !self.started {
            self.started = true;
            self.initial_dalpha_deg = signed;
        }
        let d = signed.abs();
        if d > self.max_dalpha_deg {
            self.max_dalpha_deg = d;
            self.max_dalpha_time_s = a.t_s;
        }
        if self.excess_deg(d) > self.threshold_deg && self.first_exceed_s.is_none() {
            self.first_exceed_s = Some(a.t_s);
        }
        for (r, (m, m_dot)) in self.max_dq.iter_mut().zip(&mut self.max_dq_dot).enumerate() {
            *m = m.max((a.q[r] - b.q[r]).abs());
            *m_dot = m_dot.max((a.q_dot[r] - b.q_dot[r]).abs());
        }
        self.t_end_s = a.t_s;
    }

    /// The differences as the terminal shows them (without the verdict), with units, one
    /// figure a line, within 80 columns for coordinate names of up to 10 characters;
    /// `units` are the coordinates' (see [`crate::units::coordinate_units`]). Of many
    /// coordinates only the first and the largest differences ([`crate::listing`]).
    pub fn render(&self, names: &[String], units: &[Unit]) -> String {
        let mut out = String::new();
        let mut line = |label: &str, value: String| out.push_str(&format!("{label:<20} {value}\n"));
        line(
            "max |delta alpha|",
            format!(
                "{} at t = {}",
                with_unit(self.max_dalpha_deg, "deg"),
                with_unit(self.max_dalpha_time_s, "s")
            ),
        );
        // Of many coordinates, the first and those of the largest |delta q_r| only.
        let sizes: Vec<f64> = (0..names.len())
            .map(|r| self.max_dq.get(r).copied().unwrap_or(0.0))
            .collect();
        let mut why = Some(", smaller; all in the tables");
        for listed in crate::listing::listed(&sizes) {
            let (r, name) = match listed {
                crate::listing::Listed::Item(r) => (r, &names[r]),
                crate::listing::Listed::Gap(k) => {
                    let why = why.take().unwrap_or_default();
                    line("", crate::listing::gap_line(0, k, why).trim_end().into());
                    continue;
                }
            };
            let (u, u_dot) = units
                .get(r)
                .map_or(("", ""), |u| (u.symbol(), u.rate_symbol()));
            let (dq, dq_dot) = (
                self.max_dq.get(r).copied().unwrap_or(0.0),
                self.max_dq_dot.get(r).copied().unwrap_or(0.0),
            );
            line(&format!("max |delta {name}|"), with_unit(dq, u));
            line(&format!("max |delta {name}_dot|"), with_unit(dq_dot, u_dot));
        }
        if self.initial_offset_shown() {
            line(
                "delta alpha at t = 0",
                format!(
                    "{} (second order in q(0))",
                    with_unit(self.initial_dalpha_deg, "deg")
                ),
            );
        }
        let threshold = if self.initial_offset_shown() {
            format!(
                "|delta alpha| > {} + {}",
                crate::units::num(self.initial_dalpha_deg.abs(), 7),
                with_unit(self.threshold_deg, "deg")
            )
        } else {
            format!("|delta alpha| > {}", with_unit(self.threshold_deg, "deg"))
        };
        match self.first_exceed_s {
            Some(t) => line(&threshold, format!("first at t = {}", with_unit(t, "s"))),
            None => line(&threshold, "never".into()),
        }
        out
    }

    /// The verdict (one line; [`crate::summary::wrap`] folds it for a terminal): one
    /// sentence, and one more on the offset at t = 0 when it is shown.
    pub fn verdict(&self) -> String {
        let deg = |x: f64| with_unit(x, "deg");
        let s = |x: f64| with_unit(x, "s");
        if self.initial_offset_shown() {
            return self.verdict_with_offset();
        }
        match self.first_exceed_s {
            None => format!(
                "verdict: the linearized model is trustworthy for this motion: its alpha stays \
                 within {} of the exact equations' (threshold {}) over 0..{}.",
                deg(self.max_dalpha_deg),
                deg(self.threshold_deg),
                s(self.t_end_s)
            ),
            Some(t) => format!(
                "verdict: the linearized model is NOT trustworthy beyond t = {}: |delta alpha| \
                 exceeds {} there (max {} at t = {}); use the exact model or a smaller \
                 disturbance.",
                s(t),
                deg(self.threshold_deg),
                deg(self.max_dalpha_deg),
                s(self.max_dalpha_time_s)
            ),
        }
    }
}

impl Differences {
    /// [`Differences::verdict`] when the two α differ at t = 0 by a visible amount.
    fn verdict_with_offset(&self) -> String {
        let deg = |x: f64| with_unit(x, "deg");
        let s = |x: f64| with_unit(x, "s");
        let offset = deg(self.initial_dalpha_deg.abs());
        let why = format!(
            "At t = 0 the linear model's alpha differs by {offset} before any motion: its \
             inertia is Ĩ + A_r q_r, without the terms of second order in the initial \
             deflection q(0), so its H and alpha at the start are not the exact ones; the \
             motion is judged by how far |delta alpha| grows beyond that."
        );
        match self.first_exceed_s {
            None => format!(
                "verdict: the linearized model is trustworthy for this motion: over 0..{} its \
                 alpha never differs from the exact equations' by more than {} (the \
                 threshold) beyond their difference at t = 0 (max |delta alpha| {} at \
                 t = {}). {why}",
                s(self.t_end_s),
                deg(self.threshold_deg),
                deg(self.max_dalpha_deg),
                s(self.max_dalpha_time_s),
            ),
            Some(t) => format!(
                "verdict: the linearized model is NOT trustworthy beyond t = {}: |delta alpha| \
                 exceeds its value at t = 0 by more than {} there (max {} at t = {}); use the \
                 exact model or a smaller disturbance. {why}",
                s(t),
                deg(self.threshold_deg),
                deg(self.max_dalpha_deg),
                s(self.max_dalpha_time_s)
            ),
        }
    }
}

/// Both runs held in memory, and their [`Differences`] (which a comparison dereferences
/// to: `c.max_dalpha_deg`, `c.verdict()`). For callers that want the rows (Python); the
/// CLI streams instead ([`to_tables`]).
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The linear model's motion.
    pub linear: Trajectory,
    /// The exact model's motion.
    pub exact: Trajectory,
    /// Their differences.
    pub differences: Differences,
}

impl std::ops::Deref for Comparison {
    type Target = Differences;

    fn deref(&self) -> &Differences {
        &self.differences
    }
}

impl Comparison {
    /// Runs both models of `system` with `progress` told the time reached (model, t).
    pub fn run(
        system: &System,
        threshold_deg: f64,
        progress: &mut dyn FnMut(Model, f64),
    ) -> Result<Self> {
        let exact_engine = ExactModel::new(system)?;
        let linear = integrate(&LinearModel::new(system), system.integration(), &mut |t| {
            progress(Model::Linear, t)
        })?;
        let exact = integrate(&exact_engine, system.integration(), &mut |t| {
            progress(Model::Exact, t)
        })?;
        Ok(Self::of(linear, exact, threshold_deg))
    }

    /// Compares two trajectories on the same grid.
    pub fn of(linear: Trajectory, exact: Trajectory, threshold_deg: f64) -> Self {
        let n = linear.rows.first().map_or(0, |r| r.q.len());
        let mut differences = Differences::new(threshold_deg, n);
        for (a, b) in linear.rows.iter().zip(&exact.rows) {
            differences.push(a, b);
        }
        Comparison {
            linear,
            exact,
            differences,
        }
    }
}
