//! Overrides of parameters and initial conditions (`sam::overrides`): an override gives the
//! same system as editing the file by hand, and a bad name is refused, naming what exists.

mod common;

use common::{run_linear, with_line};
use sam::input::RawSystem;
use sam::model::System;
use sam::overrides::{apply_all, OverrideError, Target};
use sam::problems::NUTATION_DAMPER;

fn raw(text: &str) -> RawSystem {
    toml::from_str(text).expect("valid TOML")
}

/// The motion over 30 s of a system given as raw input.
fn motion(raw: &RawSystem) -> Vec<sam::engine::Row> {
    let system = System::from_raw(raw, "test.toml").expect("valid system");
    run_linear(&system, 30.0, 1.0, 1e-10, 1e-12).rows
}

#[test]
fn val_overrides_equal_the_hand_edited_file() {
    // The independent reference: the same numbers typed into the file.
    let mut edited = with_line(NUTATION_DAMPER, "mu", "200.0");
    edited = with_line(&edited, "sigma", "30.0");
    edited = with_line(&edited, "m_W", "6000.0"); // the inertia expressions must follow
    edited = with_line(&edited, "omega", "[0.9, 0.2, 0.05]");
    edited = with_line(&edited, "initial", "0.01"); // x(0)
    edited = with_line(&edited, "initial_rate", "-0.002"); // x_dot(0)
    let overrides: Vec<(String, f64)> = [
        ("mu", 200.0),
        ("sigma", 30.0),
        ("m_W", 6000.0),
        ("omega1", 0.9),
        ("omega2", 0.2),
        ("omega3", 0.05),
        ("x", 0.01),
        ("x_dot", -0.002),
    ]
    .iter()
    .map(|(n, v)| (n.to_string(), *v))
    .collect();
    let by_override = apply_all(&raw(NUTATION_DAMPER), "test.toml", &overrides).unwrap();
    let reference = motion(&raw(&edited));
    assert_eq!(motion(&by_override), reference);
    // And the change is real: the unchanged file moves differently.
    assert_ne!(motion(&raw(NUTATION_DAMPER)), reference);
}

#[test]
fn val_an_override_does_not_touch_the_original() {
    let original = raw(NUTATION_DAMPER);
    let _ = apply_all(&original, "test.toml", &[("mu".into(), 1.0)]).unwrap();
    assert_eq!(motion(&original), motion(&raw(NUTATION_DAMPER)));
}

#[test]
fn val_names_resolve_to_their_targets() {
    let r = raw(NUTATION_DAMPER);
    let t = |n: &str| Target::resolve(&r, "f.toml", n).unwrap();
    assert_eq!(t("sigma"), Target::Parameter("sigma".into()));
    assert_eq!(t("omega3"), Target::Omega(2));
    assert_eq!(t("x"), Target::Q(0));
    assert_eq!(t("x_dot"), Target::QDot(0));
    assert_eq!(t("x_dot").describe(&r), "q_dot(0) of coordinate `x`");
}

#[test]
fn err_unknown_name_lists_what_exists() {
    let e = Target::resolve(&raw(NUTATION_DAMPER), "nutation_damper.toml", "nu").unwrap_err();
    assert!(matches!(e, OverrideError::Unknown { .. }));
    let msg = e.to_string();
    assert!(
        msg.starts_with("nutation_damper.toml: `nu` is neither"),
        "{msg}"
    );
    assert!(
        msg.contains("parameters: L1, L2, L3, a, m_P, m_W, mu, sigma"),
        "{msg}"
    );
    assert!(
        msg.contains("initial conditions: omega1, omega2, omega3, x, x_dot"),
        "{msg}"
    );
}

#[test]
fn err_parameter_named_like_an_initial_condition_is_ambiguous() {
    let text = NUTATION_DAMPER.replace("[parameters]", "[parameters]\nomega2 = 0.5");
    let e = Target::resolve(&raw(&text), "f.toml", "omega2").unwrap_err();
    assert_eq!(
        e.to_string(),
        "f.toml: `omega2` is both a parameter and component 2 of omega(0); rename the \
         parameter to sweep either"
    );
}

#[test]
fn err_non_finite_value_and_short_omega() {
    let e = apply_all(&raw(NUTATION_DAMPER), "f.toml", &[("mu".into(), f64::NAN)]).unwrap_err();
    assert_eq!(e.to_string(), "f.toml: `mu` = NaN is not a finite number");
    let short = with_line(NUTATION_DAMPER, "omega", "[1.0, 0.1]");
    let e = Target::resolve(&raw(&short), "f.toml", "omega3").unwrap_err();
    assert_eq!(
        e.to_string(),
        "f.toml: field `initial.omega` has 2 components, so `omega3` cannot be set"
    );
}
