//! `sam::report::Report::build` under its caller's limits: the step budget of
//! [`sam::report::Options::max_steps`] (what `sam report --force` lifts) and the stop flag
//! (SIGINT/SIGTERM in the CLI), which ends the build with `SamError::Stopped` before
//! anything exists to write.

mod common;

use common::system;
use sam::engine::Model;
use sam::error::IntegrationFailure;
use sam::problems::NUTATION_DAMPER;
use sam::report::{Options, Report};
use sam::SamError;
use std::sync::atomic::{AtomicU64, Ordering};

fn options(max_steps: u64) -> Options {
    Options {
        threshold_deg: 0.2,
        command_line: "test".into(),
        input_name: "test.toml".into(),
        input_text: NUTATION_DAMPER.into(),
        max_steps,
    }
}

/// The error of a build expected to fail (a `Report` is too large to print).
fn failure(built: sam::Result<Report>) -> SamError {
    match built {
        Ok(_) => panic!("the report was built"),
        Err(e) => e,
    }
}

#[test]
fn regress_report_spends_no_more_steps_than_its_budget() {
    let s = system(NUTATION_DAMPER);
    // The linear run alone takes about 4000 steps.
    let err = failure(Report::build(&s, &options(1000), &|| false, &mut |_, _| {}));
    match err {
        SamError::Integration {
            reason: IntegrationFailure::StepBudgetSpent { steps, .. },
            ..
        } => assert_eq!(steps, 1000),
        other => panic!("{other}"),
    }
    let report = Report::build(&s, &options(u64::MAX), &|| false, &mut |_, _| {})
        .expect("no budget: the whole report");
    assert!(report.comparison().is_some());
}

#[test]
fn regress_report_stops_on_request_at_a_whole_row() {
    let s = system(NUTATION_DAMPER);
    let polls = AtomicU64::new(0);
    let count = || polls.fetch_add(1, Ordering::Relaxed) == u64::MAX;
    Report::build(&s, &options(u64::MAX), &count, &mut |_, _| {}).expect("never stopped");
    let total = polls.load(Ordering::Relaxed);
    // Early: in the linear run; 20 polls before the end: in the exact run, the last one.
    for (polls_before_stop, model) in [(50, Model::Linear), (total - 20, Model::Exact)] {
        let polls = AtomicU64::new(0);
        let stop = || polls.fetch_add(1, Ordering::Relaxed) >= polls_before_stop;
        let mut last_model = None;
        let err = failure(Report::build(&s, &options(u64::MAX), &stop, &mut |m, _| {
            last_model = Some(m)
        }));
        match err {
            SamError::Stopped { model: m, t_s } => {
                assert_eq!(Some(m), last_model);
                assert_eq!(
                    m, model,
                    "stopped after {polls_before_stop} of {total} polls"
                );
                let dt = s.integration().dt_s;
                assert!(t_s >= 0.0 && (t_s / dt - (t_s / dt).round()).abs() < 1e-9);
                assert!(t_s < s.integration().t_end_s, "t = {t_s} s");
            }
            other => panic!("{other}"),
        }
    }
}
