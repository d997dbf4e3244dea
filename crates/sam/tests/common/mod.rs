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

/// An independent reference: ω(t) of a torque-free rigid body on the grid k·dt, by
/// fixed-step RK4 of Euler's equations I ω̇ = (Iω) × ω (step dt/500).
pub fn euler_equations_rk4(inertia: [f64; 3], w0: [f64; 3], dt: f64, rows: usize) -> Vec<[f64; 3]> {
    let f = |w: [f64; 3]| {
        let h = [inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]];
        let c = [
            h[1] * w[2] - h[2] * w[1],
            h[2] * w[0] - h[0] * w[2],
            h[0] * w[1] - h[1] * w[0],
        ];
        [c[0] / inertia[0], c[1] / inertia[1], c[2] / inertia[2]]
    };
    let h = dt / 500.0;
    let mut w = w0;
    let mut out = vec![w];
    for _ in 1..rows {
        for _ in 0..500 {
            let k1 = f(w);
            let k2 = f(std::array::from_fn(|i| w[i] + 0.5 * h * k1[i]));
            let k3 = f(std::array::from_fn(|i| w[i] + 0.5 * h * k2[i]));
            let k4 = f(std::array::from_fn(|i| w[i] + h * k3[i]));
            w = std::array::from_fn(|i| {
                w[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        out.push(w);
    }
    out
}

/// The shipped example `name` (examples/NAME).
pub fn example(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read_to_string(path).expect("example exists")
}
