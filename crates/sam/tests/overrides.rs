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

/// A t_end or dt below the smallest normal double is refused, naming the option (or the
/// file's key) and the number in powers of ten: `--t-end 5e-324 --dt 5e-324` ran one step
/// and then blamed "the motion may be singular" (reviewer's R6). A dt below the round-off
/// of t over t_end (t + dt == t) is refused by the grid's row limit, also in powers of ten.
#[test]
fn err_subnormal_and_unresolvable_dt_are_refused_naming_the_option() {
    use sam::overrides::SettingsOverrides;
    let refused = |t_end: Option<f64>, dt: Option<f64>| {
        let system = sam::model::System::from_toml_str(NUTATION_DAMPER, "f.toml").unwrap();
        let o = SettingsOverrides {
            t_end_s: t_end,
            dt_s: dt,
            ..Default::default()
        };
        o.apply(system).unwrap_err().to_string()
    };
    let why = "(the smallest normal double), found 5e-324 s: a subnormal number carries \
               fewer digits than a double, and the integrator's fractions of a step of that \
               size round away";
    assert_eq!(
        refused(Some(5e-324), Some(5e-324)),
        format!("f.toml: --t-end must be at least 2.2e-308 s {why}")
    );
    assert_eq!(
        refused(None, Some(5e-324)),
        format!("f.toml: --dt must be at least 2.2e-308 s {why}")
    );
    assert!(refused(Some(1e-310), Some(1e-310)).starts_with(
        "f.toml: --t-end must be at least 2.2e-308 s (the smallest normal double), found 1e-310 s"
    ));
    // The smallest normal numbers are accepted.
    let system = sam::model::System::from_toml_str(NUTATION_DAMPER, "f.toml").unwrap();
    let o = SettingsOverrides {
        t_end_s: Some(1e-300),
        dt_s: Some(1e-300),
        ..Default::default()
    };
    assert!(o.apply(system).is_ok());
    // t + dt == t at t = t_end: refused as too many rows, in powers of ten.
    let e = refused(Some(1e4), Some(1e-13));
    assert!(
        e.starts_with("f.toml: --t-end = 10000 s with --dt = 1e-13 s gives 1.0e17 output rows"),
        "{e}"
    );
    // From the file, its key is named.
    let text = with_line(NUTATION_DAMPER, "dt", "5e-324");
    let e = sam::model::System::from_toml_str(&text, "f.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("integration.dt") && e.contains("must be at least 2.2e-308 s"),
        "{e}"
    );
}
