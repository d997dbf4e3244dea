//! Validation: every shipped example's own tolerances keep α within 1e-6° of its converged
//! motion, for each model the example supports, over the example's own t_end (issue #8,
//! item 6), and the accuracy each example states in its `# alpha accuracy` line is honest.
//!
//! "Converged" is the same run at rtol 1e-12, atol 1e-14; at 1e-13/1e-15 the motions move by
//! less than 4e-11° on every example (measured with `scripts/example_tolerances.py`), so
//! the reference is good to far better than the 1e-6° asked for.

use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::integrate::{integrate, Integration};
use sam::linear::LinearModel;
use sam::model::System;
use std::path::PathBuf;

/// The contract: α within this many degrees of the converged motion.
const ALPHA_TOL_DEG: f64 = 1e-6;

fn example(name: &str) -> (System, String) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("example exists");
    (System::from_file(&path).expect("example loads"), text)
}

/// The figure the example states for `model` in its `# alpha accuracy` line.
fn stated_deg(text: &str, model: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with("# alpha accuracy"))
        .expect("the example states its accuracy in a `# alpha accuracy` line");
    let after = line
        .split(&format!("{model} "))
        .nth(1)
        .unwrap_or_else(|| panic!("`{line}` gives no figure for the {model} model"));
    let figure: String = after
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | '-' | '+'))
        .collect();
    figure.parse().expect("a number of degrees")
}

fn alpha_deg(engine: &dyn Engine, settings: &Integration) -> Vec<f64> {
    integrate(engine, settings, &mut |_| {})
        .expect("integration")
        .rows
        .iter()
        .map(|r| r.alpha_deg)
        .collect()
}

fn check(engine: &dyn Engine, system: &System, text: &str, model: &str) {
    let shipped = *system.integration();
    let converged = Integration {
        rtol: 1e-12,
        atol: 1e-14,
        ..shipped
    };
    let a = alpha_deg(engine, &shipped);
    let c = alpha_deg(engine, &converged);
    assert_eq!(a.len(), c.len());
    let err = a
        .iter()
        .zip(&c)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let stated = stated_deg(text, model);
    assert!(
        err <= ALPHA_TOL_DEG,
        "{}: {model} model at rtol {:e} is {err:e}° off its converged α (> {ALPHA_TOL_DEG:e}°)",
        system.title(),
        shipped.rtol
    );
    // The stated figure is the measured one to within a small factor (the step sequence
    // moves with any change of the engine's rounding); below 1e-9° the error is round-off
    // and only its order of magnitude is stated.
    let honest = if stated < 1e-9 {
        err <= 1e-9
    } else {
        err <= 3.0 * stated && err >= stated / 30.0
    };
    assert!(
        honest,
        "{}: {model} model is {err:e}° off, the example states {stated:e}°",
        system.title()
    );
}

fn check_both(name: &str) {
    let (system, text) = example(name);
    check(&LinearModel::new(&system), &system, &text, "linear");
    check(
        &ExactModel::new(&system).expect("functions form"),
        &system,
        &text,
        "exact",
    );
}

#[test]
fn val_paper_example_tolerances() {
    check_both("nutation_damper.toml");
}

#[test]
fn val_paper_example_constants_form_tolerances() {
    // The constants form has the linear model only.
    let (system, text) = example("nutation_damper_constants.toml");
    check(&LinearModel::new(&system), &system, &text, "linear");
}

#[test]
fn val_hinged_panel_tolerances() {
    check_both("hinged_panel.toml");
}

#[test]
fn val_two_dampers_and_panel_tolerances() {
    check_both("two_dampers_and_panel.toml");
}

#[test]
fn val_spinning_booms_modal_tolerances() {
    check_both("spinning_booms_modal.toml");
}

#[test]
fn val_spinning_booms_nodal_tolerances() {
    // The exact model of the nodal booms (n = 40) costs minutes at rtol 1e-12 (about 90 s
    // of CPU at the shipped tolerances): its stated figure was measured by
    // scripts/example_tolerances.py and is not re-measured here.
    let (system, text) = example("spinning_booms.toml");
    check(&LinearModel::new(&system), &system, &text, "linear");
}

#[test]
fn regress_exact_nodal_booms_are_not_stopped_as_stiff() {
    // The exact model of the nodal booms takes about 24 stability-limited steps per output
    // interval: moderately stiff, cheap enough; DOP853's own stiffness test stopped it at
    // t = 6.4 s.
    let (system, _) = example("spinning_booms.toml");
    let settings = Integration {
        t_end_s: 8.0,
        ..*system.integration()
    };
    let engine = ExactModel::new(&system).expect("functions form");
    let traj = integrate(&engine, &settings, &mut |_| {}).expect("runs to its end");
    assert_eq!(traj.rows.len(), 81);
}
