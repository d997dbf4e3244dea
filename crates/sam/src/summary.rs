//! Figures of a run that an analyst reads first: final α, largest |q_r|, and the drift of
//! the quantities that exact motion conserves (H in N, ε1²+ε2²+ε3²+ε4², the energy balance).
//! Computed row by row ([`Accumulator`]), so a streamed run needs none of its rows in memory.

use crate::engine::{Model, Row};
use crate::integrate::Trajectory;
use crate::listing::{gap_line, Listed};
use crate::units::{num, small, with_unit, Unit};

/// Relative drift of |H_lin| above which `sam run` warns that the linearization degrades.
pub const H_LIN_DRIFT_WARNING: f64 = 1e-2;

/// Summary of one trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Which equations.
    pub model: Model,
    /// Last time, s.
    pub t_end_s: f64,
    /// α at t = 0, deg.
    pub alpha_initial_deg: f64,
    /// α at the end, deg.
    pub alpha_final_deg: f64,
    /// Largest α, deg.
    pub alpha_max_deg: f64,
    /// Time of the largest α, s.
    pub alpha_max_time_s: f64,
    /// Largest |q_r| over the run, per coordinate.
    pub q_max_abs: Vec<f64>,
    /// Time of the largest |q_r|, per coordinate.
    pub q_max_time_s: Vec<f64>,
    /// max |(|H(t)| − |H(0)|)| / |H(0)|; absolute (N m s) when H(0) = 0.
    pub h_mag_drift: f64,
    /// max |H(t) − H(0)| / |H(0)|, H in N-components; absolute (N m s) when H(0) = 0.
    pub h_vector_drift: f64,
    /// |H(0)|, N m s: when 0 (nothing turns or moves at t = 0) the drifts are absolute.
    pub h_initial_mag: f64,
    /// max |ε1²+ε2²+ε3²+ε4² − 1|.
    pub eps_norm_drift: f64,
    /// max |E_bal(t) − E_bal(0)| / T(0), where E_bal = T + V − W_dissipated (exact only).
    pub energy_balance_drift: Option<f64>,
    /// Energy dissipated over the run, J (exact only).
    pub energy_dissipated_j: Option<f64>,
}

/// A [`Summary`] computed row by row, without holding the rows: [`Accumulator::push`]
/// each row in order, then [`Accumulator::finish`].
#[derive(Debug, Clone)]
pub struct Accumulator {
    /// The figures so far (`t_end_s` and `alpha_final_deg` of the last row pushed).
    s: Summary,
    /// The first row's H, |H|, energy balance and energy.
    first: Option<(crate::jet::Vec3, f64, Option<f64>, Option<f64>)>,
    /// The last row's energy and energy balance.
    last_energy: (Option<f64>, Option<f64>),
}

impl Accumulator {
    /// An empty summary of a run of `model`.
    pub fn new(model: Model) -> Self {
        Accumulator {
            s: Summary {
                model,
                t_end_s: 0.0,
                alpha_initial_deg: f64::NAN,
                alpha_final_deg: f64::NAN,
                alpha_max_deg: f64::NEG_INFINITY,
                alpha_max_time_s: 0.0,
                q_max_abs: Vec::new(),
                q_max_time_s: Vec::new(),
                h_mag_drift: 0.0,
                h_vector_drift: 0.0,
                h_initial_mag: 0.0,
                eps_norm_drift: 0.0,
                energy_balance_drift: None,
                energy_dissipated_j: None,
            },
            first: None,
            last_energy: (None, None),
        }
    }

    /// Takes the next row into account.
    pub fn push(&mut self, row: &Row) {
        let s = &mut self.s;
        let (h0, h0_mag, b0, e0) = *self.first.get_or_insert_with(|| {
            s.alpha_initial_deg = row.alpha_deg;
            s.q_max_abs = vec![0.0; row.q.len()];
            s.q_max_time_s = vec![0.0; row.q.len()];
            if row.energy_balance_j.is_some() && row.energy_j.is_some() {
                s.energy_balance_drift = Some(0.0);
            }
            s.h_initial_mag = crate::attitude::magnitude(&row.h_n);
            (row.h_n, s.h_initial_mag, row.energy_balance_j, row.energy_j)
        });
        s.t_end_s = row.t_s;
        s.alpha_final_deg = row.alpha_deg;
        if row.alpha_deg > s.alpha_max_deg {
            s.alpha_max_deg = row.alpha_deg;
            s.alpha_max_time_s = row.t_s;
        }
        for (r, q) in row.q.iter().enumerate().take(s.q_max_abs.len()) {
            if q.abs() > s.q_max_abs[r] {
                s.q_max_abs[r] = q.abs();
                s.q_max_time_s[r] = row.t_s;
            }
        }
        // H(0) = 0: no scale to be relative to, so the drifts stay absolute.
        let scale = if h0_mag > 0.0 { h0_mag } else { 1.0 };
        s.h_mag_drift = s.h_mag_drift.max((row.h_mag - h0_mag).abs() / scale);
        s.h_vector_drift = s.h_vector_drift.max((row.h_n - h0).norm() / scale);
        s.eps_norm_drift = s.eps_norm_drift.max((row.eps_sq() - 1.0).abs());
        if let (Some(b0), Some(e0), Some(b), Some(drift)) = (
            b0,
            e0,
            row.energy_balance_j,
            s.energy_balance_drift.as_mut(),
        ) {
            let scale = e0.abs().max(f64::MIN_POSITIVE);
            *drift = drift.max((b - b0).abs() / scale);
        }
        self.last_energy = (row.energy_j, row.energy_balance_j);
    }

    /// Rows pushed so far: at least one?
    pub fn is_empty(&self) -> bool {
        self.first.is_none()
    }

    /// The summary of the rows pushed.
    pub fn finish(self) -> Summary {
        let mut s = self.s;
        if let (Some(e_end), Some(b_end)) = self.last_energy {
            if s.energy_balance_drift.is_some() {
                // E_bal = E − W with W the (negative) work of D; dissipated = −W = E_bal − E.
                s.energy_dissipated_j = Some(b_end - e_end);
            }
        }
        s
    }
}

impl Summary {
    /// Summarizes a trajectory (which has at least its initial row).
    pub fn of(traj: &Trajectory) -> Self {
        let mut acc = Accumulator::new(traj.model);
        for row in &traj.rows {
            acc.push(row);
        }
        acc.finish()
    }

    /// Warnings an analyst should see (empty if none).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.model == Model::Linear
            && self.h_initial_mag > 0.0
            && self.h_mag_drift > H_LIN_DRIFT_WARNING
        {
            w.push(format!(
                "|H_lin| drifted by {:.2} % (more than {:.0} %): the internal motion is no longer \
                 small and the linearized model may be inaccurate; check with `sam compare`",
                100.0 * self.h_mag_drift,
                100.0 * H_LIN_DRIFT_WARNING
            ));
        }
        if self.eps_norm_drift > 1e-6 {
            w.push(format!(
                "ε1²+ε2²+ε3²+ε4² drifted by {:.2e}: tighten the tolerances",
                self.eps_norm_drift
            ));
        }
        w
    }

    /// The summary as the terminal shows it: one `label value` line per figure, each with
    /// its unit, no line wider than 80 columns (for coordinate names of up to 10 characters);
    /// of many coordinates only the first and the largest |q_r| ([`crate::listing`]).
    /// `names` and `units` are the coordinates' (see [`crate::units::coordinate_units`]).
    pub fn render(&self, names: &[String], units: &[Unit]) -> String {
        let mut out = String::new();
        // A label of 16 characters or more (a long coordinate name) still gets its space.
        let mut line = |label: &str, value: String| out.push_str(&format!("{label:<16} {value}\n"));
        let h = if self.model == Model::Linear {
            "H_lin"
        } else {
            "H"
        };
        let deg = |x: f64| with_unit(x, "deg");
        let t = |x: f64| with_unit(x, "s");
        line("model", self.model.to_string());
        if self.h_initial_mag == 0.0 {
            // Torque-free: H = 0 at t = 0 is H = 0 throughout, and α, the angle between b1
            // and H, has no direction (the table writes 0).
            line(
                "alpha",
                format!("undefined: {h}(0) = 0 (nothing turns; alpha_deg written as 0)"),
            );
        } else {
            line(
                "alpha",
                format!(
                    "{} at t = 0 s, {} at t = {}",
                    deg(self.alpha_initial_deg),
                    deg(self.alpha_final_deg),
                    t(self.t_end_s)
                ),
            );
            line(
                "max alpha",
                format!(
                    "{} at t = {}",
                    deg(self.alpha_max_deg),
                    t(self.alpha_max_time_s)
                ),
            );
        }
        let mut why = Some(", smaller; all in the table");
        for listed in crate::listing::listed(&self.q_max_abs) {
            let r = match listed {
                Listed::Item(r) => r,
                Listed::Gap(k) => {
                    let why = why.take().unwrap_or_default();
                    line("", gap_line(0, k, why).trim_end().into());
                    continue;
                }
            };
            let (Some(name), Some(max)) = (names.get(r), self.q_max_abs.get(r)) else {
                continue;
            };
            let unit = units.get(r).map_or("", |u| u.symbol());
            line(
                &format!("max |{name}|"),
                format!(
                    "{} at t = {}",
                    with_unit(*max, unit),
                    t(self.q_max_time_s.get(r).copied().unwrap_or(f64::NAN))
                ),
            );
        }
        if self.h_initial_mag > 0.0 {
            line(
                &format!("drift |{h}|"),
                format!("{} (relative to |{h}(0)|)", small(self.h_mag_drift)),
            );
            line(
                &format!("drift {h} in N"),
                format!(
                    "{} (vector, relative to |{h}(0)|)",
                    small(self.h_vector_drift)
                ),
            );
        } else {
            line(
                &format!("drift |{h}|"),
                format!(
                    "{} N m s (absolute: {h}(0) = 0, nothing to be relative to)",
                    small(self.h_mag_drift)
                ),
            );
            line(
                &format!("drift {h} in N"),
                format!("{} N m s (vector, absolute)", small(self.h_vector_drift)),
            );
        }
        line(
            "drift eps norm",
            format!(
                "{} (max |eps1²+eps2²+eps3²+eps4² - 1|)",
                small(self.eps_norm_drift)
            ),
        );
        if let Some(e) = self.energy_balance_drift {
            line(
                "energy balance",
                format!("{} (T+V+dissipated, relative to (T+V)(0))", small(e)),
            );
        }
        if let Some(d) = self.energy_dissipated_j {
            line("dissipated", format!("{} J", num(d, 7)));
        }
        out
    }
}

/// The summary's line saying which integration method ran and why, folded at 80 columns:
/// "method           bdf (auto, stiff: fastest rate …)".
pub fn method_line(choice: &crate::integrate::Choice) -> String {
    // The label and its padding fold as one word of 16 characters.
    let folded = wrap(&format!("{:_<16} {choice}", "method"), 80, 17);
    folded.replacen(
        &format!("{:_<16}", "method"),
        &format!("{:<16}", "method"),
        1,
    )
}

/// The summary's lines of the integrator's work, as `sam run` prints them (and Python's
/// `Run.summary()`): "steps            8349 accepted, 196 rejected, 127402 evaluations,"
/// and, folded, the Jacobians and LU factorizations; each count in the singular for one.
pub fn steps_line(stats: &crate::integrate::Stats) -> String {
    use crate::units::count;
    format!(
        "steps            {} accepted, {} rejected, {},\n                 {}, {}\n",
        stats.accepted_steps,
        stats.rejected_steps,
        count(stats.evaluations, "evaluation", "evaluations"),
        count(stats.jacobian_evaluations, "Jacobian", "Jacobians"),
        count(
            stats.lu_factorizations,
            "LU factorization",
            "LU factorizations"
        )
    )
}

/// `text` folded at spaces into lines of at most `width` characters, every line after the
/// first indented by `indent` spaces (a word longer than a line stays whole).
pub fn wrap(text: &str, width: usize, indent: usize) -> String {
    let mut out = String::new();
    let mut len = 0;
    for word in text.split_whitespace() {
        let w = word.chars().count();
        if len > 0 && len + 1 + w > width {
            out.push('\n');
            out.push_str(&" ".repeat(indent));
            len = indent;
        } else if len > 0 {
            out.push(' ');
            len += 1;
        }
        out.push_str(word);
        len += w;
    }
    out
}

/// One line of a terminal summary: `head` in a 17-column field, then `text` folded so that
/// no line is wider than 80 columns, its folds indented under the text (`work             …`).
pub fn labelled(head: &str, text: &str) -> String {
    let mut out = String::new();
    for (i, line) in wrap(text, 63, 0).lines().enumerate() {
        let head = if i == 0 { head } else { "" };
        out.push_str(&format!("{head:<17}{line}\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{labelled, wrap};

    #[test]
    fn labelled_lines_stay_within_80_columns() {
        let text = "spin about b1, 4 points: 4 unstable, 0 asymptotically stable, 0 critical, \
                    0 marginal, 0 without a simple spin";
        let out = labelled("chart", text);
        assert!(out.starts_with("chart            spin about b1"), "{out}");
        assert!(out.lines().count() == 2, "{out}");
        assert!(out.lines().all(|l| l.chars().count() <= 80), "{out}");
        assert!(out
            .lines()
            .nth(1)
            .is_some_and(|l| l.starts_with(&" ".repeat(17))));
    }

    #[test]
    fn wrap_folds_at_spaces_with_a_hanging_indent() {
        let text = "verdict: the linearized model is trustworthy for this motion";
        let w = wrap(text, 30, 9);
        assert_eq!(
            w,
            "verdict: the linearized model\n         is trustworthy for\n         this motion"
        );
        assert!(w.lines().all(|l| l.chars().count() <= 30));
        assert_eq!(wrap("short", 80, 9), "short");
    }
}
