//! The integration driver's contract (`sam::integrate::drive`): rows in order on the exact
//! grid, bounded memory through windows that keep the accuracy, a step budget, an early
//! stop for runs whose steps are too small, the stop flag and `Flow::Stop`, determinism.

mod common;

use common::{max_diff, run_linear, settings, system, with_line};
use sam::advice;
use sam::error::IntegrationFailure;
use sam::integrate::{drive, integrate_with, stream, Control, Flow, Integration, Method};
use sam::linear::LinearModel;
use sam::problems::NUTATION_DAMPER;
use sam::time_scales::TimeScales;
use sam::SamError;
use std::sync::atomic::{AtomicU64, Ordering};

/// A run of many windows (3·10⁵ rows, windows of at most 65 536) meets the tolerance on
/// its whole grid, across the window boundaries: compared at every second with a converged
/// run that needs a single window.
#[test]
fn val_windowed_run_meets_tolerance_across_windows() {
    let s = system(NUTATION_DAMPER);
    let fine = run_linear(&s, 300.0, 1e-3, 1e-10, 1e-12);
    assert_eq!(fine.rows.len(), 300_001);
    let reference = run_linear(&s, 300.0, 1.0, 1e-13, 1e-15);
    let every_second: Vec<_> = fine.rows.iter().step_by(1000).cloned().collect();
    for (k, row) in every_second.iter().enumerate() {
        assert_eq!(row.t_s, k as f64, "t on the grid k·dt exactly");
    }
    let d = max_diff(&every_second, &reference.rows, |r| r.alpha_deg);
    assert!(d < 1e-6, "alpha off by {d} deg");
    let d = max_diff(&every_second, &reference.rows, |r| r.q[0]);
    assert!(d < 1e-8, "x off by {d} m");
    let drift = fine
        .rows
        .iter()
        .map(|r| (r.eps_sq() - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(drift < 1e-9, "eps norm drift {drift}");
}

#[test]
fn regress_runs_are_deterministic() {
    let s = system(NUTATION_DAMPER);
    let a = run_linear(&s, 100.0, 1e-3, 1e-9, 1e-11);
    let b = run_linear(&s, 100.0, 1e-3, 1e-9, 1e-11);
    assert_eq!(a.rows, b.rows);
    assert_eq!(
        (a.accepted_steps, a.rejected_steps, a.evaluations),
        (b.accepted_steps, b.rejected_steps, b.evaluations)
    );
}

#[test]
fn regress_step_budget_is_enforced() {
    let s = system(NUTATION_DAMPER);
    let mut progress = |_| {};
    let mut control = Control::new(&mut progress);
    control.max_steps = 3000;
    let err = integrate_with(
        &LinearModel::new(&s),
        &settings(1e5, 1.0, 1e-12, 1e-14),
        &mut control,
    )
    .expect_err("the budget is too small");
    match err {
        SamError::Integration {
            reason: IntegrationFailure::StepBudgetSpent { steps, .. },
            ..
        } => assert_eq!(steps, 3000),
        other => panic!("{other}"),
    }
}

#[test]
fn regress_a_run_whose_steps_are_too_small_stops_early() {
    // A spring of 5e10 N/m: DOP853's steps of about 1e-4 s; 2000 s would take about 2·10⁷
    // steps. (Stiff at dt = 1 s, "auto" would take Kvaerno5, whose projection waits for a
    // tenth of the budget: `regress_an_implicit_stiff_start_is_not_projected` below.)
    let s = system(&with_line(NUTATION_DAMPER, "sigma", "5e10"));
    let mut progress = |_| {};
    let mut control = Control::new(&mut progress);
    control.max_steps = 1_000_000;
    let dop853 = Integration {
        method: Method::Dop853,
        ..settings(2000.0, 1.0, 1e-9, 1e-11)
    };
    let err =
        integrate_with(&LinearModel::new(&s), &dop853, &mut control).expect_err("too many steps");
    let message = err.to_string();
    match err {
        SamError::Integration {
            t_s,
            reason:
                IntegrationFailure::StepsTooSmall {
                    projected_steps,
                    mean_step_s,
                    ..
                },
            ..
        } => {
            assert!(t_s < 20.0, "stopped early, at t = {t_s} s");
            assert!(projected_steps > 1e6 && mean_step_s < 1e-3, "{message}");
        }
        other => panic!("{other}"),
    }
    assert!(message.contains("a larger dt does not help"), "{message}");
}

/// A stiff start is a transient for an L-stable method: with a spring of 5e16 N/m
/// (3.1e7 rad/s), at the example's tolerances, Kvaerno5 ("auto") resolves the mode excited at t = 0 for its first
/// millisecond (about 37,500 steps, a pace that projects to 10¹¹ steps over 2000 s) and
/// then takes about 30 steps a second. Projected after DOP853's 20,000 steps the run was
/// stopped at t = 0.0004 s; the implicit drivers project only after a tenth of the budget,
/// and the run ends (20 s here, about 38,000 steps) with its rows on the grid.
#[test]
fn regress_an_implicit_stiff_start_is_not_projected() {
    let s = system(&with_line(NUTATION_DAMPER, "sigma", "5e16"));
    let settings = settings(20.0, 1.0, 1e-9, 1e-11);
    assert_eq!(
        sam::integrate::choose(&settings, &sam::time_scales::TimeScales::of(&s)).method,
        Method::Kvaerno5
    );
    let mut progress = |_| {};
    let mut control = Control::new(&mut progress);
    let trajectory =
        integrate_with(&LinearModel::new(&s), &settings, &mut control).expect("the run ends");
    assert_eq!(trajectory.rows.len(), 21);
    let steps = trajectory.accepted_steps + trajectory.rejected_steps;
    assert!(
        steps > sam::integrate::dop853::PROJECTION_MIN_STEPS && steps < 100_000,
        "{steps} steps"
    );
}

#[test]
fn regress_the_stop_flag_ends_the_run_after_a_whole_row() {
    let s = system(NUTATION_DAMPER);
    let polls = AtomicU64::new(0);
    let stop = || polls.fetch_add(1, Ordering::Relaxed) >= 500;
    let mut progress = |_| {};
    let mut control = Control {
        max_steps: u64::MAX,
        stop: &stop,
        progress: &mut progress,
    };
    let mut times = Vec::new();
    let stats = stream(
        &LinearModel::new(&s),
        &settings(2000.0, 0.01, 1e-10, 1e-12),
        &mut control,
        &mut |row| {
            times.push(row.t_s);
            Ok(Flow::Continue)
        },
    )
    .expect("stopped, not failed");
    let last = *times.last().expect("rows before the stop");
    assert_eq!(stats.stopped_at_s, Some(last));
    assert_eq!(stats.rows, times.len() as u64);
    assert!(last > 1.0 && last < 1999.0, "{last}");
    for (k, t) in times.iter().enumerate() {
        assert_eq!(
            *t,
            k as f64 / 100.0,
            "t_k the double nearest k·dt in decimal"
        );
    }
}

/// #8 item 4: the implicit methods poll the stop flag inside each step, in every
/// right-hand side, Jacobian product, factorization and solve, so no evaluation starts
/// after it goes up (here at its 2000th poll): the run has done at most 2000 evaluations.
/// Polled only after each step, as before, the flag would go up after 2000 steps of 7
/// stages with their Newton iterations (tens of thousands of evaluations), and a step of a
/// large model (a Jacobian of 2n + 4 products and an LU) would run to its end.
#[test]
fn regress_the_implicit_methods_poll_the_stop_flag_in_every_evaluation() {
    let s = system(NUTATION_DAMPER);
    for method in [Method::Kvaerno5, Method::Esdirk34, Method::Bdf] {
        let polls = AtomicU64::new(0);
        let stop = || polls.fetch_add(1, Ordering::Relaxed) >= 2000;
        let mut progress = |_| {};
        let mut control = Control {
            max_steps: u64::MAX,
            stop: &stop,
            progress: &mut progress,
        };
        let run = Integration {
            method,
            ..settings(2000.0, 1.0, 1e-10, 1e-12)
        };
        let mut rows = 0;
        let stats = stream(&LinearModel::new(&s), &run, &mut control, &mut |_| {
            rows += 1;
            Ok(Flow::Continue)
        })
        .expect("stopped, not failed");
        assert_eq!(stats.rows, rows, "{method}");
        assert_eq!(stats.stopped_at_s, Some((rows - 1) as f64), "{method}");
        assert!(
            stats.evaluations <= 2000 && stats.evaluations > 500,
            "{method}: {stats:?}"
        );
    }
}

#[test]
fn regress_flow_stop_ends_the_run_at_that_row() {
    let s = system(NUTATION_DAMPER);
    let mut progress = |_| {};
    let mut seen = Vec::new();
    let stats = drive(
        &LinearModel::new(&s),
        &settings(2000.0, 1.0, 1e-10, 1e-12),
        &mut Control::new(&mut progress),
        &mut |k, t_s, y| {
            assert_eq!(y.len(), 6);
            seen.push((k, t_s));
            Ok(if k == 10 { Flow::Stop } else { Flow::Continue })
        },
    )
    .expect("runs");
    assert_eq!(stats.rows, 11);
    assert_eq!(stats.stopped_at_s, None);
    assert_eq!(seen, (0..=10).map(|k| (k, k as f64)).collect::<Vec<_>>());
}

/// The message of a run of `text` (written to `damper.toml` in `dir`) with `method`
/// stopped by a budget of 3000 steps: `sam run`'s (`to_table`) or `sam compare`'s
/// (`to_tables`, both models in lockstep).
fn stopped_message(dir: &std::path::Path, text: &str, method: Method, pair: bool) -> String {
    let path = dir.join("damper.toml");
    std::fs::write(&path, text).expect("write");
    let s = sam::model::System::from_file(&path).expect("loads");
    let mut progress = |_| {};
    let mut control = Control::new(&mut progress);
    control.max_steps = 3000;
    let mut settings = settings(1e5, 1.0, 1e-12, 1e-14);
    settings.method = method;
    let result = if pair {
        let exact = sam::exact::ExactModel::new(&s).expect("functions form");
        let tables = [dir.join("l.csv"), dir.join("e.csv")];
        sam::compare::to_tables(
            &s,
            &exact,
            &settings,
            [&tables[0], &tables[1]],
            0.2,
            &mut control,
        )
        .map(|_| ())
    } else {
        let out = dir.join("t.csv");
        sam::run::to_table(&LinearModel::new(&s), &s, &settings, &out, &mut control).map(|_| ())
    };
    match result {
        Err(e) => e.to_string(),
        Ok(()) => panic!("3000 steps cannot reach 1e5 s"),
    }
}

#[test]
fn err_a_stopped_run_names_its_file_in_short_sentences() {
    // The budget runs out in `sam::run::to_table`: the message names the input file, then
    // gives the reason, the model's fastest rate and the rows kept, a sentence a line.
    let dir = tempfile::tempdir().expect("tempdir");
    let err = stopped_message(dir.path(), NUTATION_DAMPER, Method::Dop853, false);
    let file = dir.path().join("damper.toml").display().to_string();
    assert!(
        err.starts_with(&format!("{file}: integration stopped at t = ")),
        "{err}"
    );
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines.len() >= 4, "{err}");
    for line in &lines[1..] {
        assert!(
            line.starts_with(|c: char| c.is_uppercase()) && line.chars().count() <= 200,
            "a short sentence starting upper-case: {line}"
        );
    }
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("The model's fastest rate")),
        "{err}"
    );
    assert!(
        lines
            .last()
            .is_some_and(|l| l.contains("computed are kept in") && l.contains("t.csv.partial")),
        "{err}"
    );
}

#[test]
fn err_a_failed_run_advises_for_the_method_that_failed() {
    // #8: after an implicit failure, DOP853's stability advice was appended. Each method
    // now gets its own: DOP853 its stability limit (the paper's example is far from stiff,
    // so its short steps at rtol 1e-12 came from accuracy); Kvaerno5 that no mode limits
    // it and that this model suits DOP853; BDF its A-stability; in run and compare alike.
    let dir = tempfile::tempdir().expect("tempdir");
    for pair in [false, true] {
        let explicit = stopped_message(dir.path(), NUTATION_DAMPER, Method::Dop853, pair);
        assert!(
            explicit.contains("DOP853 is stable only for steps below 1.69 s")
                && explicit.contains("were far below that limit, so accuracy made them small"),
            "{explicit}"
        );
        for method in [Method::Kvaerno5, Method::Esdirk34] {
            let implicit = stopped_message(dir.path(), NUTATION_DAMPER, method, pair);
            assert!(!implicit.contains("DOP853 is stable only"), "{implicit}");
            for part in [
                "The model's fastest rate 2.07 1/s (damping, 2π/rate = 3.04 s).",
                &format!("The method {method} is L-stable, so no mode limits its steps"),
                "or rtol and atol are tight.",
                "--method dop853 suits it better",
            ] {
                assert!(implicit.contains(part), "{part}: {implicit}");
            }
            assert!(
                implicit
                    .lines()
                    .last()
                    .is_some_and(|l| l.contains("kept in")),
                "{implicit}"
            );
        }
        let bdf = stopped_message(dir.path(), NUTATION_DAMPER, Method::Bdf, pair);
        assert!(
            bdf.contains("The method bdf is not A-stable at orders 3 to 5")
                && !bdf.contains("DOP853 is stable only"),
            "{bdf}"
        );
    }
    // A spring of 5e16 N/m (3.1e7 rad/s), stiff at dt = 1 s: the cure for DOP853 is an
    // L-stable method (at rtol 1e-12 its steps follow the excited mode: accuracy); for
    // Kvaerno5, which no mode limits, the excited mode and the tolerances.
    assert!(NUTATION_DAMPER.contains("sigma = 52.748 "));
    let stiff = NUTATION_DAMPER.replace("sigma = 52.748 ", "sigma = 5e16 ");
    let explicit = stopped_message(dir.path(), &stiff, Method::Dop853, false);
    assert!(
        explicit.contains("DOP853 is stable only for steps below 1.12e-7 s")
            && explicit.contains("The method kvaerno5 (--method kvaerno5), which no mode limits"),
        "{explicit}"
    );
    let implicit = stopped_message(dir.path(), &stiff, Method::Kvaerno5, false);
    assert!(
        implicit.contains("The method kvaerno5 is L-stable")
            && implicit.contains("Start the fast coordinates nearer rest")
            && !implicit.contains("DOP853 is stable only"),
        "{implicit}"
    );
}

/// The paper's example's time scales, about: fastest rate 2.07 1/s (damping).
fn paper_scales() -> TimeScales {
    TimeScales {
        fastest_mode_rad_s: 1.0,
        fastest_damping_1_s: 2.07,
        spin_rad_s: 0.1,
        initial_motion_rad_s: 0.0,
    }
}

fn budget_spent(mean_step_s: f64) -> IntegrationFailure {
    IntegrationFailure::StepBudgetSpent {
        steps: 1000,
        mean_step_s,
        dt_s: 1.0,
    }
}

#[test]
fn regress_explicit_advice_tells_mode_held_steps_from_accuracy_held_ones() {
    let s = paper_scales();
    let mut dop853 = settings(100.0, 1.0, 1e-10, 1e-12);
    dop853.method = Method::Dop853;
    // Steps near DOP853's limit 3.5 / 2.07 = 1.69 s: held there by the mode.
    let held = advice::after(&budget_spent(1.2), &s, &dop853);
    assert!(
        held.contains("DOP853 is stable only for steps below 1.69 s")
            && held.contains("(mean 1.20 s) were held near that limit by the fastest mode")
            && held.contains("--method kvaerno5"),
        "{held}"
    );
    // Steps far shorter on a model that is not stiff: accuracy, no implicit method.
    let small = advice::after(&budget_spent(1e-4), &s, &dop853);
    assert!(
        small.contains("(mean 1.00e-4 s) were far below that limit") && !small.contains("kvaerno5"),
        "{small}"
    );
    // An implicit method's divergence: no step advice, no DOP853.
    let mut k5 = dop853;
    k5.method = Method::Kvaerno5;
    let diverged = advice::after(&IntegrationFailure::NotFinite, &s, &k5);
    assert_eq!(
        diverged,
        "The model's fastest rate 2.07 1/s (damping, 2π/rate = 3.04 s).\nThe method kvaerno5 \
         is L-stable, so no mode limits its steps"
    );
}

/// The reviewer's D2: an implicit run at a steady pace that cannot finish within its
/// budget was judged only after a tenth of it (10⁷ steps at the default budget, minutes of
/// Kvaerno5). The paper's example with Kvaerno5 over 10⁵ s takes about 2.5·10⁶ steps; with a
/// budget of 10⁶ it is now stopped at the projection's first judgement (20,000 steps at that
/// budget, from the pace over the later half of the run), not after 100,000.
#[test]
fn regress_an_implicit_run_at_a_steady_pace_is_stopped_early() {
    let s = system(NUTATION_DAMPER);
    let mut progress = |_| {};
    let mut control = Control::new(&mut progress);
    control.max_steps = 1_000_000;
    let kvaerno5 = Integration {
        method: Method::Kvaerno5,
        ..settings(1e5, 100.0, 1e-9, 1e-11)
    };
    let err =
        integrate_with(&LinearModel::new(&s), &kvaerno5, &mut control).expect_err("too many steps");
    let message = err.to_string();
    match err {
        SamError::Integration {
            t_s,
            reason:
                IntegrationFailure::StepsTooSmall {
                    projected_steps, ..
                },
            ..
        } => {
            assert!(t_s < 2000.0, "stopped early, at t = {t_s} s: {message}");
            assert!(projected_steps > 1e6, "{message}");
        }
        other => panic!("{other}"),
    }
}

/// The reviewer's D8: after an implicit failure on a model whose fastest period is far
/// below anything DOP853 could step (masses of 1e-300 kg), the advice was "try --method
/// dop853" (about 10³⁰⁵ steps). It now says DOP853 is no way out, with its steps.
#[test]
fn regress_implicit_advice_never_suggests_an_absurd_dop853() {
    let absurd = TimeScales {
        fastest_mode_rad_s: 1e150,
        fastest_damping_1_s: 4.7e302,
        spin_rad_s: 1.0,
        initial_motion_rad_s: 0.0,
    };
    let mut k5 = settings(2000.0, 1.0, 1e-9, 1e-11);
    k5.method = Method::Kvaerno5;
    let text = advice::after(&IntegrationFailure::NewtonFailed, &absurd, &k5);
    assert!(
        text.contains("DOP853 is no way out: it would take about 2.69e305 steps")
            && !text.contains("--method dop853"),
        "{text}"
    );
    // On the paper's example (not stiff, 2000 s) DOP853 remains the advice.
    let text = advice::after(&IntegrationFailure::NewtonFailed, &paper_scales(), &k5);
    assert!(text.contains("--method dop853 suits it better"), "{text}");
}
