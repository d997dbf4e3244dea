//! Helpers shared by the integration tests.
#![allow(dead_code, reason = "each test binary uses a different subset")]

use sam::engine::Row;
use sam::integrate::{integrate, Trajectory};
use sam::linear::LinearModel;
use sam::model::System;

/// Loads a system from text.
pub fn system(text: &str) -> System {
    System::from_toml_str(text, "test.toml").expect("valid system")
}

/// Replaces `key = ...` lines (first occurrence) in a TOML text.
pub fn with_line(text: &str, key: &str, value: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.trim_start().starts_with(&format!("{key} =")) {
                done = true;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Integrates the linear model with the given end time and tolerances.
pub fn run_linear(system: &System, t_end: f64, dt: f64, rtol: f64, atol: f64) -> Trajectory {
    let s = settings(t_end, dt, rtol, atol);
    integrate(&LinearModel::new(system), &s, &mut |_| {}).expect("integration")
}

/// Integration settings.
pub fn settings(t_end_s: f64, dt_s: f64, rtol: f64, atol: f64) -> sam::integrate::Integration {
    sam::integrate::Integration {
        t_end_s,
        dt_s,
        rtol,
        atol,
        method: sam::integrate::Method::Auto,
    }
}

/// Largest difference of a column between two trajectories.
pub fn max_diff(a: &[Row], b: &[Row], f: impl Fn(&Row) -> f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (f(x) - f(y)).abs())
        .fold(0.0, f64::max)
}

/// Integrates the exact model with the given end time and tolerances.
pub fn run_exact(system: &System, t_end: f64, dt: f64, rtol: f64, atol: f64) -> Trajectory {
    let s = settings(t_end, dt, rtol, atol);
    let engine = sam::exact::ExactModel::new(system).expect("functions form");
    integrate(&engine, &s, &mut |_| {}).expect("integration")
}

/// The shipped example `name` (examples/NAME).
pub fn example(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read_to_string(path).expect("example exists")
}

/// A rigid hub at O (mass `hub_kg`, principal moments `inertia_kgm2`) with one beam `b`
/// along +b1 from `root_m`: 2 m long, 1.5 kg/m, EI = (30, 20) N m²; `extra` adds beam
/// fields (elements, modes, bending, tip mass...); ω(0) = `omega_rad_s`; 0..1 s by 0.1 s.
pub fn hub_with_beam(
    hub_kg: f64,
    inertia_kgm2: [f64; 3],
    root_m: [f64; 3],
    extra: &str,
    omega_rad_s: [f64; 3],
) -> String {
    // Debug formatting keeps the decimal point (`100.0`, not `100`): TOML floats.
    let list = |v: [f64; 3]| format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2]);
    format!(
        r#"title = "Hub and beam"
form = "functions"
[[bodies]]
name = "hub"
mass = {hub_kg:?}
inertia = {}
position = [0, 0, 0]
[[appendages]]
name = "b"
kind = "beam"
root = {}
direction = [1, 0, 0]
length = 2.0
mass_per_length = 1.5
EI = [30.0, 20.0]
{extra}
[initial]
omega = {}
[integration]
t_end = 1.0
dt = 0.1
"#,
        list(inertia_kgm2),
        list(root_m),
        list(omega_rad_s)
    )
}
