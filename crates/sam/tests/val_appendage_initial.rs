//! Appendages started deflected: `[initial] q` / `q_dot` give the coordinates sam makes
//! their initial values. A cantilever released from its first mode shape on a hub far
//! heavier than it vibrates at the analytic first cantilever frequency; wrong names are
//! refused with the field and the reason.

mod common;

use sam::error::Reason;
use sam::model::System;
use sam::SamError;

/// A 2 m beam (1.5 kg/m, EI = 30 and 20 N m²) on a hub 10⁶ times heavier, hardly
/// spinning (Ω = 1e-3 rad/s: centrifugal stiffening Ω²/ω₁² ≈ 1e-7), undamped, two modes
/// kept (m1 is the lower, in the EI = 20 plane); `initial` is the `[initial]` table's
/// extra lines.
fn released(initial: &str) -> String {
    format!(
        r#"title = "Released cantilever"
form = "functions"
[[bodies]]
name = "hub"
mass = 1.0e6
inertia = [1.0e7, 1.0e7, 1.0e7]
position = [0, 0, 0]
[[appendages]]
name = "b"
kind = "beam"
root = [0.3, 0, 0]
direction = [1, 0, 0]
length = 2.0
mass_per_length = 1.5
EI = [30.0, 20.0]
elements = 20
modes = 2
[initial]
omega = [0, 0, 1.0e-3]
{initial}
[integration]
t_end = 20.0
dt = 0.005
rtol = 1e-11
atol = 1e-13
"#
    )
}

/// Times at which `x` crosses zero, by linear interpolation between rows.
fn zero_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&k| x[k - 1] != 0.0 && x[k - 1].signum() != x[k].signum())
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k]))
        .collect()
}

#[test]
fn val_released_cantilever_vibrates_at_its_first_frequency() {
    let system = common::system(&released("q = { b_m1 = 0.01 }\nq_dot = { b_m2 = 0.0 }"));
    let m1 = system
        .coordinates()
        .iter()
        .position(|c| c == "b_m1")
        .expect("b_m1");
    assert_eq!(system.q0()[m1], 0.01);
    // ω₁ = (β₁L)² √(EI/(ρA L⁴)), β₁L = 1.875104069 (clamped-free), EI = 20 N m².
    let omega1 = 1.875_104_069_f64.powi(2) * (20.0 / (1.5 * 2.0_f64.powi(4))).sqrt();
    let s = system.integration();
    for traj in [
        common::run_linear(&system, s.t_end_s, s.dt_s, s.rtol, s.atol),
        common::run_exact(&system, s.t_end_s, s.dt_s, s.rtol, s.atol),
    ] {
        assert_eq!(traj.rows[0].q[m1], 0.01, "the first row starts deflected");
        let t: Vec<f64> = traj.rows.iter().map(|r| r.t_s).collect();
        let x: Vec<f64> = traj.rows.iter().map(|r| r.q[m1]).collect();
        let z = zero_crossings(&t, &x);
        assert!(z.len() >= 18, "{} crossings", z.len());
        let half_period_s = (z[z.len() - 1] - z[0]) / (z.len() - 1) as f64;
        let measured = std::f64::consts::PI / half_period_s;
        let rel = measured / omega1 - 1.0;
        // 20 consistent elements: +5e-8; the hub's recoil (beam/hub mass 3e-6) and the
        // interpolation of crossings (< 1e-6 at 390 rows per period) stay below 1e-5
        // (measured: linear +1.3e-6). The exact model adds the amplitude's own effect, of
        // order (0.01 m / 2 m)² (measured: -5.9e-6).
        let bound = if traj.model == sam::engine::Model::Linear {
            5e-6
        } else {
            2e-5
        };
        assert!(
            rel.abs() < bound,
            "{:?}: ω = {measured} vs {omega1} rad/s ({rel:e})",
            traj.model
        );
        // Released from rest in a mode shape, undamped: the amplitude stays 0.01 m (the
        // peaks of the second half, sampled 390 times a period, to 1e-4).
        let amp = x[x.len() / 2..].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        assert!((amp / 0.01 - 1.0).abs() < 1e-4, "amplitude {amp}");
    }
}

#[test]
fn val_initial_rate_by_name() {
    let system = common::system(&released("q_dot = { b_m2 = 0.02 }"));
    let m2 = system
        .coordinates()
        .iter()
        .position(|c| c == "b_m2")
        .expect("b_m2");
    assert_eq!(system.q0_dot()[m2], 0.02);
    assert!(system.q0().iter().all(|&q| q == 0.0));
}

fn reason_of(text: &str) -> (String, Reason) {
    match System::from_toml_str(text, "bad.toml") {
        Err(SamError::Input { field, reason, .. }) => (field, reason),
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn err_initial_names_a_coordinate_the_system_lacks() {
    let (field, reason) = reason_of(&released("q = { b_m3 = 0.01 }"));
    assert_eq!(field, "initial.q.b_m3");
    match reason {
        Reason::NoSuchCoordinate { known } => assert_eq!(known, "b_m1, b_m2"),
        r => panic!("{r:?}"),
    }
    let text = released("q_dot = { x = 0.01 }").replace(
        "[[appendages]]",
        "[[coordinates]]\nname = \"x\"\n[[appendages]]",
    );
    let (field, reason) = reason_of(&text);
    assert_eq!(field, "initial.q_dot.x");
    match reason {
        Reason::SetInCoordinates { field } => assert_eq!(field, "coordinates[1] (x).initial_rate"),
        r => panic!("{r:?}"),
    }
    // Without appendages the message says so instead of listing "none".
    let rigid = released("q = { y = 0.01 }");
    let start = rigid.find("[[appendages]]").expect("appendage");
    let end = rigid.find("[initial]").expect("initial");
    let rigid = format!("{}{}", &rigid[..start], &rigid[end..]);
    let err = System::from_toml_str(&rigid, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("initial.q.y") && err.contains("it has no appendages"),
        "{err}"
    );
}

#[test]
fn val_sweeps_can_vary_a_named_initial_value() {
    let text = released("q = { b_m1 = 0.01 }");
    let raw: sam::input::RawSystem = toml::from_str(&text).expect("toml");
    let changed =
        sam::overrides::apply_all(&raw, "f.toml", &[("b_m1".into(), 0.02)]).expect("override");
    let system = System::from_raw(&changed, "f.toml").expect("valid");
    let m1 = system
        .coordinates()
        .iter()
        .position(|c| c == "b_m1")
        .expect("b_m1");
    assert_eq!(system.q0()[m1], 0.02);
    // A name the file's [initial] q does not list is still unknown to an override, which
    // reads the file as written.
    let err = sam::overrides::apply_all(&raw, "f.toml", &[("b_m2".into(), 0.02)]).unwrap_err();
    assert!(err.to_string().contains("b_m1"), "{err}");
}
