//! The work a run will take, estimated before it starts: rows (and the table's size on
//! disk) from t_end and dt, and about the fewest steps the method the run uses
//! ([`crate::integrate::choose`]) will take, from the model's time scales
//! ([`crate::time_scales`]): DOP853's from its stability limit or from the steps its
//! accuracy needs to follow the motion (whichever asks for more; the accuracy constant
//! measured on the paper's example); BDF's from the stability limit (a lightly damped
//! fast mode bounds its steps as well); an L-stable method's (ESDIRK34, Kvaerno5), which
//! no mode limits, from Kvaerno5's accuracy steps at the follow rate (the constant the
//! largest of those measured on the paper's example, the stiff spring of 5e16 N/m and
//! `examples/large_boom.toml`, so about the fewest; ESDIRK34 takes more). So a stiff run
//! "auto" hands to Kvaerno5 is not refused for steps it will not take, while a run of 10¹² s
//! still is, and the paper's example over 2·10⁷ s is refused for the 1.25·10⁸ steps DOP853's
//! accuracy needs. An absurd run is refused with the numbers unless the user insists
//! (`--force`).
//!
//! Policy (docs/output.md): a run is refused before any work when it would write more
//! than [`MAX_ROWS`] rows, when the steps of its method (above) are more than
//! [`MAX_STEPS`] (the step budget, [`crate::integrate::DEFAULT_MAX_STEPS`]), or when its
//! model runs away from q = 0 ([`crate::equilibrium`]: a negative spring or a dissipation
//! that adds energy over more than 20 e-foldings, a force at q = 0 nothing holds). With
//! `--force` all of these and the step budget are lifted. The
//! settings' own hard limit, [`crate::integrate::MAX_GRID_ROWS`], holds even then.
//!
//! A sweep ([`SweepEstimate`]) is refused before any case runs when one case would be
//! refused as a run (its rows, or the steps of the stiffest case sampled), when its shard
//! has more than [`MAX_SWEEP_CASES`] cases, or when the whole shard would integrate more
//! than [`MAX_SWEEP_ROWS`] rows or take more than [`MAX_SWEEP_STEPS`] steps; `--force`
//! lifts these too. Each case also checks its own estimate when it starts.

use crate::equilibrium::{Antidamping, Divergence, Runaway, MAX_E_FOLDINGS};
use crate::integrate::{Integration, DEFAULT_MAX_STEPS};
use crate::model::System;
use crate::time_scales::TimeScales;

/// Most rows written without `--force` (about 5 GB of table for a few coordinates).
pub const MAX_ROWS: u64 = 20_000_000;

/// Most steps a run's estimate may need without `--force`: the step budget.
pub const MAX_STEPS: u64 = DEFAULT_MAX_STEPS;

/// Most cases in one sweep shard without `--force`: the finished table is sorted in
/// memory (about 1 kB a case at most), so this keeps a sweep under about 1 GB.
pub const MAX_SWEEP_CASES: u64 = 1_000_000;

/// Most rows a sweep shard integrates over all its cases (and models) without `--force`.
pub const MAX_SWEEP_ROWS: f64 = 1e10;

/// Most stability-forced steps a sweep shard takes over all its cases without `--force`.
pub const MAX_SWEEP_STEPS: f64 = 1e10;

/// Bytes per number in a table, about (shortest round-trip form and a comma).
const BYTES_PER_NUMBER: f64 = 20.0;

/// What a run is expected to cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Rows of the table.
    pub rows: u64,
    /// Size of the table, bytes (about).
    pub table_bytes: f64,
    /// About the fewest steps the run's method takes: for DOP853 t_end over the shorter of
    /// its stability limit and its accuracy step, for BDF over the stability limit, for an
    /// L-stable method over Kvaerno5's accuracy step ([`TimeScales`]).
    pub min_steps: f64,
    /// The model's time scales.
    pub scales: TimeScales,
    /// How q diverges from q = 0, if V has no minimum there ([`crate::equilibrium`]).
    pub divergence: Option<Divergence>,
    /// A force at q = 0 that no stiffness holds, if any ([`crate::equilibrium::Runaway`]).
    pub runaway: Option<Runaway>,
    /// A dissipation that adds energy, if any ([`crate::equilibrium::Antidamping`]).
    pub antidamping: Option<Antidamping>,
    /// Why a rate of [`Estimate::scales`] is not finite, naming the field, if one is not
    /// ([`WorkError::RateOverflows`]).
    pub overflow: Option<String>,
}

/// Why a run is refused before it starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorkError {
    /// Too many rows.
    #[error(
        "the run would write {rows} rows (t_end / dt), a table of about {}; more than \
         {MAX_ROWS} rows needs --force (or lengthen dt, shorten t_end)",
        size_text(*table_bytes)
    )]
    TooManyRows {
        /// Rows.
        rows: u64,
        /// Table size, bytes.
        table_bytes: f64,
    },
    /// Too many steps.
    #[error(
        "the run would take at least {min_steps:.2e} integrator steps, more than the budget of \
         {budget:.0e}: {reason}. A larger dt does not help; {advice}, or insist with --force",
        budget = MAX_STEPS as f64
    )]
    TooManySteps {
        /// Fewest steps.
        min_steps: f64,
        /// The time scale that forces them.
        reason: String,
        /// What would help: a softer model or an L-stable method when stability sets the
        /// steps, a shorter run or a looser rtol when accuracy does.
        advice: String,
    },
    /// The fastest time scale is shorter than double precision resolves t over the run.
    #[error(
        "the model's {rate}: that period is shorter than double precision resolves the time \
         over t_end = {} s ({resolution:.1e} s), so no method follows it: an implicit \
         method's Newton iterations fail at once, and DOP853 would need {} steps.\nCheck the \
         masses, inertias, stiffnesses and dampers for a value many orders of magnitude off \
         (a near-zero mass?), or insist with --force",
        crate::units::written(*t_end_s),
        if dop853.is_finite() {
            format!("about {dop853:.1e}")
        } else {
            format!("more than {}", crate::units::num(f64::MAX, 2))
        }
    )]
    BeyondPrecision {
        /// The fastest rate, what it comes from and its period.
        rate: String,
        /// t_end, s.
        t_end_s: f64,
        /// The resolution of t near t_end, s.
        resolution: f64,
        /// DOP853's steps.
        dop853: f64,
    },
    /// A rate of the model at q = 0 is not a finite number (a damper or spring beyond
    /// double precision): no estimate, and no method, can follow it. Refused even with
    /// `--force`.
    #[error("{message}")]
    RateOverflows {
        /// What overflows, the field and the advice.
        message: String,
    },
    /// A force at q = 0 that nothing holds: q runs away ([`crate::equilibrium::Runaway`]).
    #[error("{message}")]
    RunsAway {
        /// The finding and the advice.
        message: String,
    },
    /// V has no minimum at q = 0 and q would diverge absurdly far over t_end.
    #[error(
        "{finding}.\nBeyond {MAX_E_FOLDINGS} e-foldings (a growth of 4.9e8 times) q is far \
         past the small motion the linear model assumes, and the run would only record the \
         runaway while its steps shrink.\n{advice}, or insist with --force"
    )]
    Diverges {
        /// What V does at q = 0, with the rate and the e-foldings.
        finding: String,
        /// What to do.
        advice: String,
    },
    /// A sweep shard with too many cases.
    #[error(
        "the sweep has {cases} cases, more than {MAX_SWEEP_CASES} (its finished table is \
         sorted in memory); split it with --shard K/N, or insist with --force"
    )]
    TooManyCases {
        /// Cases in the shard.
        cases: u64,
    },
    /// Each case of a sweep would write too many rows.
    #[error(
        "each case would integrate {rows} rows (t_end / dt), a table of about {}; more \
         than {MAX_ROWS} rows a case needs --force (or lengthen dt, shorten t_end)",
        size_text(*table_bytes)
    )]
    CaseTooManyRows {
        /// Rows of one case.
        rows: u64,
        /// Table size of one case, bytes.
        table_bytes: f64,
    },
    /// A case of a sweep would take too many steps.
    #[error(
        "case {case} would take at least {min_steps:.2e} integrator steps, more than the budget \
         of {budget:.0e}: {reason}. A larger dt does not help; narrow the sweep, shorten t_end, \
         or insist with --force",
        budget = MAX_STEPS as f64
    )]
    CaseTooManySteps {
        /// The stiffest case sampled.
        case: usize,
        /// Its fewest steps.
        min_steps: f64,
        /// The time scale that forces them.
        reason: String,
    },
    /// The whole sweep would take too long.
    #[error(
        "the sweep would integrate {rows:.2e} rows and take up to {steps:.2e} integrator steps \
         over its {cases} cases ({rows_per_case} rows and up to {steps_per_case:.2e} steps a \
         case and model), more than {max_rows:.0e} rows or {max_steps:.0e} steps; split it with \
         --shard K/N, lengthen dt, shorten t_end, or insist with --force",
        max_rows = MAX_SWEEP_ROWS,
        max_steps = MAX_SWEEP_STEPS
    )]
    SweepTooLarge {
        /// Cases in the shard.
        cases: u64,
        /// Rows over the shard.
        rows: f64,
        /// Steps over the shard (if every case were as stiff as the stiffest sampled).
        steps: f64,
        /// Rows a case.
        rows_per_case: u64,
        /// Steps of the stiffest case sampled.
        steps_per_case: f64,
    },
}

/// What a sweep shard is expected to cost, from its cases' grid and a sample of its cases.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepEstimate {
    /// Cases in the shard.
    pub cases: u64,
    /// Models each case integrates (2 for `model = "both"`).
    pub models: u64,
    /// Rows of each case's table (the same for every case: t_end and dt are the sweep's).
    pub rows_per_case: u64,
    /// Table size of one case, bytes (about; written only with `--tables`).
    pub table_bytes_per_case: f64,
    /// The most stability-forced steps of one model among the cases sampled.
    pub min_steps_per_case: f64,
    /// The sampled case with that many steps, and the time scale that forces them.
    pub stiffest: Option<(usize, String)>,
    /// Cases sampled (evenly over the shard, its first and last among them).
    pub sampled: usize,
}

impl SweepEstimate {
    /// Rows integrated over the shard (every case, every model).
    pub fn total_rows(&self) -> f64 {
        self.cases as f64 * self.models as f64 * self.rows_per_case as f64
    }

    /// Steps over the shard if every case were as stiff as the stiffest sampled.
    pub fn total_steps(&self) -> f64 {
        self.cases as f64 * self.models as f64 * self.min_steps_per_case
    }

    /// Refuses the sweep (unless `force`) if it is absurd; see the module's policy.
    pub fn check(&self, force: bool) -> Result<(), WorkError> {
        if force {
            return Ok(());
        }
        if self.cases > MAX_SWEEP_CASES {
            return Err(WorkError::TooManyCases { cases: self.cases });
        }
        if self.rows_per_case > MAX_ROWS {
            return Err(WorkError::CaseTooManyRows {
                rows: self.rows_per_case,
                table_bytes: self.table_bytes_per_case,
            });
        }
        if let (true, Some((case, reason))) = (
            self.min_steps_per_case > MAX_STEPS as f64,
            self.stiffest.as_ref(),
        ) {
            return Err(WorkError::CaseTooManySteps {
                case: *case,
                min_steps: self.min_steps_per_case,
                reason: reason.clone(),
            });
        }
        if self.total_rows() > MAX_SWEEP_ROWS || self.total_steps() > MAX_SWEEP_STEPS {
            return Err(WorkError::SweepTooLarge {
                cases: self.cases,
                rows: self.total_rows(),
                steps: self.total_steps(),
                rows_per_case: self.rows_per_case,
                steps_per_case: self.min_steps_per_case,
            });
        }
        Ok(())
    }
}

impl Estimate {
    /// The estimate for `system` integrated with `settings`.
    pub fn of(system: &System, settings: &Integration) -> Estimate {
        let scales = TimeScales::of(system);
        let columns = 11 + 2 * system.coordinates().len();
        let rows = settings.rows();
        let min_steps = match crate::integrate::choose(settings, &scales).method {
            m if m.is_l_stable() => scales.implicit_steps(settings),
            crate::integrate::Method::Bdf => settings.t_end_s / scales.explicit_step_limit_s(),
            _ => scales.explicit_steps(settings),
        };
        Estimate {
            rows,
            table_bytes: rows as f64 * columns as f64 * BYTES_PER_NUMBER,
            min_steps: if min_steps.is_finite() {
                min_steps
            } else {
                0.0
            },
            scales,
            divergence: Divergence::of(system),
            runaway: Runaway::of(system),
            antidamping: Antidamping::of(system),
            overflow: scales
                .overflow()
                .map(|which| overflow_message(system, which)),
        }
    }

    /// Refuses the run (unless `force`) if it is absurd; see the module's policy.
    pub fn check(&self, settings: &Integration, force: bool) -> Result<(), WorkError> {
        if let Some(message) = &self.overflow {
            return Err(WorkError::RateOverflows {
                message: message.clone(),
            });
        }
        if force {
            return Ok(());
        }
        if let Some(d) = self
            .divergence
            .as_ref()
            .filter(|d| d.is_absurd(settings.t_end_s))
        {
            return Err(WorkError::Diverges {
                finding: d.finding(settings.t_end_s),
                advice: d.advice(),
            });
        }
        if let Some(a) = self
            .antidamping
            .as_ref()
            .filter(|a| a.is_absurd(settings.t_end_s))
        {
            return Err(WorkError::Diverges {
                finding: a.finding(settings.t_end_s),
                advice: a.advice(),
            });
        }
        if let Some(r) = &self.runaway {
            return Err(WorkError::RunsAway {
                message: r.message(settings.t_end_s),
            });
        }
        if self.rows > MAX_ROWS {
            return Err(WorkError::TooManyRows {
                rows: self.rows,
                table_bytes: self.table_bytes,
            });
        }
        if self.min_steps > MAX_STEPS as f64 {
            return Err(WorkError::TooManySteps {
                min_steps: self.min_steps,
                reason: self.steps_reason(settings),
                advice: self.steps_advice(settings),
            });
        }
        let resolution = settings.t_end_s * f64::EPSILON;
        if self.scales.fastest_period_s() < resolution {
            return Err(WorkError::BeyondPrecision {
                rate: self.scales.rate_text(),
                t_end_s: settings.t_end_s,
                resolution,
                // Not explicit_steps, which takes an overflow for no steps.
                dop853: settings.t_end_s
                    / self
                        .scales
                        .explicit_step_limit_s()
                        .min(self.scales.explicit_accuracy_step_s(settings)),
            });
        }
        Ok(())
    }

    /// Whether stability (a fast mode), not accuracy, sets the steps of the run's method.
    fn stability_bound(&self, settings: &Integration) -> bool {
        match crate::integrate::choose(settings, &self.scales).method {
            m if m.is_l_stable() => false,
            crate::integrate::Method::Bdf => true,
            _ => {
                self.scales.explicit_step_limit_s() < self.scales.explicit_accuracy_step_s(settings)
            }
        }
    }

    /// What would lower [`Estimate::min_steps`] for the run's method.
    fn steps_advice(&self, settings: &Integration) -> String {
        let method = crate::integrate::choose(settings, &self.scales).method;
        if method == crate::integrate::Method::Bdf {
            "the fastest mode sets BDF's steps: take --method kvaerno5 or esdirk34 (L-stable: \
             no mode limits their steps), soften the model (a softer spring, a heavier body, a \
             weaker damper), or shorten t_end"
                .to_string()
        } else if self.stability_bound(settings) {
            "the fastest mode sets the steps: soften the model (a softer spring, a heavier \
             body, a weaker damper), take --method kvaerno5 (no mode limits it), or shorten \
             t_end"
                .to_string()
        } else {
            "the motion itself needs these steps at this rtol: shorten t_end or loosen rtol"
                .to_string()
        }
    }

    /// What sets [`Estimate::min_steps`] for the method the run uses: the fastest time
    /// scale against DOP853's stability and accuracy (and BDF's), or Kvaerno5's accuracy
    /// step at the follow rate for an L-stable method.
    pub fn steps_reason(&self, settings: &Integration) -> String {
        let method = crate::integrate::choose(settings, &self.scales).method;
        if method.is_l_stable() {
            format!(
                "{method} takes steps of about {} s at rtol {} ({}), or shorter",
                crate::time_scales::sig3(self.scales.implicit_accuracy_step_s(settings)),
                crate::units::num(settings.rtol, 3),
                self.scales.follow_text()
            )
        } else {
            self.scales.reason_for(method, settings)
        }
    }

    /// The warning for a run that diverges from q = 0 or gains energy, but not absurdly
    /// (refused ones are [`WorkError::Diverges`]), if any.
    pub fn warning(&self, settings: &Integration) -> Option<String> {
        let mut found = Vec::new();
        if let Some(d) = &self.divergence {
            found.push(format!(
                "{}; the table shows the divergence (check the signs in `potential` if it was \
                 not meant)",
                d.finding(settings.t_end_s)
            ));
        }
        if let Some(a) = &self.antidamping {
            found.push(format!(
                "{}; the table shows the growth (check the signs in `dissipation` if it was \
                 not meant)",
                a.finding(settings.t_end_s)
            ));
        }
        (!found.is_empty()).then(|| found.join("\n"))
    }

    /// The step budget of a run: [`DEFAULT_MAX_STEPS`], or none if `force`.
    pub fn max_steps(force: bool) -> u64 {
        if force {
            u64::MAX
        } else {
            DEFAULT_MAX_STEPS
        }
    }
}

/// Why the rate `which` ([`TimeScales::overflow`]) of `system` is not finite: the
/// coordinate whose own rate (|C_rr| / U_rr or |K_rr| / U_rr) is the largest, and the
/// field it comes from.
fn overflow_message(system: &System, which: &str) -> String {
    let t = system.tilde();
    let (matrix, quantity, rate, field_of) = if which == "damping" {
        (
            &t.forces.d_rsdot,
            "∂D_{r}/∂{q}_dot",
            "damping rate (C v = σ U v, C = −∂D_r/∂q̇_s)",
            "dissipation",
        )
    } else {
        (
            &t.forces.v_rs,
            "∂²V/∂{q}²",
            "natural frequency (K v = ω² U v, K = ∂²V/∂q_r∂q_s)",
            "potential",
        )
    };
    let names = system.coordinates();
    let own = |r: usize| (matrix[(r, r)] / t.u[(r, r)]).abs();
    let r = (0..names.len())
        .max_by(|&a, &b| own(a).total_cmp(&own(b)))
        .unwrap_or(0);
    let name = crate::error::escape_controls(&crate::expr::one_line(
        names.get(r).map_or("", String::as_str),
        40,
    ));
    let field = if field_of == "potential" {
        "`forces.potential`".to_string()
    } else if system.appendages().is_empty() {
        format!(
            "`{}.dissipation`",
            crate::model::fields::item("coordinates", r, names.get(r).map_or("", |n| n))
        )
    } else {
        format!("the dissipation of {name}")
    };
    let quantity = quantity
        .replace("{r}", &(r + 1).to_string())
        .replace("{q}", &name);
    let (value, u) = if names.is_empty() {
        (f64::NAN, f64::NAN)
    } else {
        (matrix[(r, r)], t.u[(r, r)])
    };
    format!(
        "the model's fastest {rate} at q = 0 overflows double precision (beyond {}): {field} \
         gives {quantity} = {} against U_{r1}{r1} = {} (the coordinate's mass, (49)).\nNo method \
         can follow such a motion: check that field and the masses for a value many orders of \
         magnitude off",
        crate::units::num(f64::MAX, 2),
        crate::units::num(value, 4),
        crate::units::num(u, 4),
        r1 = r + 1,
    )
}

/// A size in bytes for people, two significant digits in the largest unit that fits:
/// "16 GB", "260 TB", "3.1e3 PB" beyond.
pub fn size_text(bytes: f64) -> String {
    const UNITS: [(f64, &str); 5] = [
        (1e15, "PB"),
        (1e12, "TB"),
        (1e9, "GB"),
        (1e6, "MB"),
        (1e3, "kB"),
    ];
    match UNITS.iter().find(|(scale, _)| bytes >= *scale) {
        Some((scale, unit)) => format!("{} {unit}", crate::units::num(bytes / scale, 2)),
        None => format!("{} bytes", crate::units::num(bytes, 2)),
    }
}

#[cfg(test)]
mod tests {
    use super::{size_text, Estimate};
    use crate::integrate::{Integration, Method};
    use crate::model::System;

    #[test]
    fn regress_sizes_read_in_the_unit_that_fits() {
        assert_eq!(size_text(2.6e14), "260 TB"); // was "260000.0 GB"
        assert_eq!(size_text(2.6e10), "26 GB");
        assert_eq!(size_text(4.0e9), "4 GB");
        assert_eq!(size_text(1.5e6), "1.5 MB");
        assert_eq!(size_text(999.0), "999 bytes");
        assert_eq!(size_text(3.1e18), "3100 PB");
    }

    /// The paper's example with a spring of 5e16 N/m (a mode of 3.1e7 rad/s): DOP853 would
    /// need 1.8e10 steps for stability and is refused; "auto" takes Kvaerno5, which no mode
    /// limits, so the estimate is Kvaerno5's accuracy steps following the spin (2000 s at
    /// steps of about 0.040 s: about 49,600, against the 38,000 measured over the first 20 s
    /// with its stiff first millisecond) and the run is accepted, as with `--method esdirk34`
    /// (the reviewer's case, refused with DOP853's numbers before). Over 10¹² s even
    /// Kvaerno5 is refused, with its own reason.
    #[test]
    fn regress_stiff_run_is_estimated_for_the_method_it_uses() {
        let text = crate::problems::NUTATION_DAMPER.replace("sigma = 52.748 ", "sigma = 5e16 ");
        let system = System::from_toml_str(&text, "stiff.toml").expect("valid system");
        let auto = *system.integration();
        assert_eq!(auto.method, Method::Auto);
        let e = Estimate::of(&system, &auto);
        assert!((4e4..6e4).contains(&e.min_steps), "{e:?}");
        assert!(e.check(&auto, false).is_ok());
        let esdirk34 = Integration {
            method: Method::Esdirk34,
            ..auto
        };
        let e34 = Estimate::of(&system, &esdirk34);
        assert_eq!(e34.min_steps, e.min_steps, "{e34:?}");
        assert!(e34.check(&esdirk34, false).is_ok());

        let dop = Integration {
            method: Method::Dop853,
            ..auto
        };
        let e = Estimate::of(&system, &dop);
        assert!(e.min_steps > 1e10, "{e:?}");
        let err = e.check(&dop, false).expect_err("refused").to_string();
        assert!(
            err.contains("the fastest mode sets the steps") && err.contains("--method kvaerno5"),
            "{err}"
        );

        let long = Integration {
            t_end_s: 1e12,
            dt_s: 1e6,
            ..auto
        };
        let err = Estimate::of(&system, &long)
            .check(&long, false)
            .expect_err("refused")
            .to_string();
        assert!(
            err.contains("at least 2.49e13 integrator steps")
                && err.contains("kvaerno5 takes steps of about 0.0402 s at rtol 1e-9")
                && err.contains("the motion itself needs these steps"),
            "{err}"
        );
    }

    /// The reviewer's D2: the paper's example, not stiff at any dt, over 2·10⁷ s with
    /// dt = 1000 s was handed to Kvaerno5 (stiff "per output interval") and accepted (one
    /// step per radian: 2·10⁷ steps), then crawled (0.4 % in 170 s). Now it is DOP853's, and
    /// refused up front for the 1.25·10⁸ steps its accuracy needs; at dt = 200 s over
    /// 20,000 s it runs with DOP853 (was Kvaerno5: 43 s, 496,000 steps).
    #[test]
    fn regress_a_coarse_dt_does_not_make_the_paper_example_stiff() {
        let system = System::from_toml_str(crate::problems::NUTATION_DAMPER, "nd.toml")
            .expect("valid system");
        for dt_s in [1.0, 200.0, 1000.0, 1e6] {
            let settings = Integration {
                t_end_s: 2e7,
                dt_s,
                ..*system.integration()
            };
            let choice =
                crate::integrate::choose(&settings, &crate::time_scales::TimeScales::of(&system));
            assert_eq!(
                choice.method,
                Method::Dop853,
                "dt = {dt_s}: {}",
                choice.reason
            );
        }
        let coarse = Integration {
            t_end_s: 2e7,
            dt_s: 1000.0,
            ..*system.integration()
        };
        let e = Estimate::of(&system, &coarse);
        assert!((1.1e8..1.4e8).contains(&e.min_steps), "{e:?}");
        let err = e.check(&coarse, false).expect_err("refused").to_string();
        assert!(
            err.contains("accuracy at rtol 1e-9 asks for steps of about 0.160 s")
                && err.contains("shorten t_end or loosen rtol"),
            "{err}"
        );
    }
}
