//! Appendages in motion: modal reduction is a change of coordinates when every mode is
//! kept, truncation errors when not; the exact model conserves H and balances energy on
//! an appendage, and the linear model agrees with it for small deflections.

mod common;

use sam::model::System;

/// A hub (principal moments 40, 50, 70 kg m²) with a 2 m beam along +b1 from 0.3 m,
/// spinning mostly about b3 with a transverse rate: the boom is loaded centrifugally and
/// excited by the nutation.
fn spinning(extra: &str) -> System {
    common::system(&common::hub_with_beam(
        100.0,
        [40.0, 50.0, 70.0],
        [0.3, 0.0, 0.0],
        &format!("tip_mass = 0.2\ndamping_ratio = 0.02\n{extra}"),
        [0.05, 0.03, 0.8],
    ))
}

#[test]
fn val_modal_with_every_mode_kept_is_the_nodal_model() {
    let nodal = spinning("elements = 4");
    assert_eq!(nodal.n(), 16);
    let (t, dt, rtol, atol) = (30.0, 0.1, 1e-12, 1e-14);
    let a = common::run_linear(&nodal, t, dt, rtol, atol);
    let full = spinning("elements = 4\nmodes = 16");
    let b = common::run_linear(&full, t, dt, rtol, atol);
    let d_full = common::max_diff(&a.rows, &b.rows, |r| r.alpha_deg);
    let alpha_max = a.rows.iter().map(|r| r.alpha_deg).fold(0.0, f64::max);
    eprintln!("all modes: max |Δα| = {d_full:e} deg, max α = {alpha_max} deg");
    // Measured: 1.7e-13 deg (α, from b1 to H, is about 90 deg: the spin is about b3).
    assert!(d_full < 1e-9, "all 16 modes kept: |Δα| = {d_full:e} deg");
    assert!(alpha_max > 1.0);
    // Truncation: K = 2, 4, 8 modes of the 16 (measured 8.6e-5, 4.4e-6, 7.7e-8 deg).
    let mut last = f64::INFINITY;
    for (k, bound) in [(2, 2e-4), (4, 1e-5), (8, 2e-7)] {
        let r = common::run_linear(
            &spinning(&format!("elements = 4\nmodes = {k}")),
            t,
            dt,
            rtol,
            atol,
        );
        let d = common::max_diff(&a.rows, &r.rows, |r| r.alpha_deg);
        eprintln!("K = {k}: max |Δα| = {d:e} deg");
        assert!(d < bound && d < last, "K = {k}: |Δα| = {d:e} deg");
        last = d;
    }
}

#[test]
fn val_exact_model_on_an_appendage_conserves_h_and_energy() {
    let sys = spinning("elements = 6\nmodes = 4");
    let run = common::run_exact(&sys, 20.0, 0.1, 1e-11, 1e-13);
    let h0 = run.rows[0].h_n;
    let e0 = run.rows[0].energy_balance_j.unwrap();
    let energy = run.rows[0].energy_j.unwrap();
    let mut drift_h: f64 = 0.0;
    let mut drift_e: f64 = 0.0;
    for r in &run.rows {
        drift_h = drift_h.max((r.h_n - h0).norm() / h0.norm());
        drift_e = drift_e.max((r.energy_balance_j.unwrap() - e0).abs() / energy);
    }
    // The damper removes energy: the balance T + V − W stays, T + V does not.
    let last = run.rows.last().unwrap().energy_j.unwrap();
    eprintln!(
        "H drift {drift_h:e}, energy balance drift {drift_e:e}, T+V lost {:e}",
        energy - last
    );
    assert!(
        drift_h < 1e-8 && drift_e < 1e-8,
        "H {drift_h:e}, energy {drift_e:e}"
    );
    assert!(energy - last > 1e-6 * energy);
    // Measured: H drift 1.5e-15, energy balance drift 2.6e-15 (relative), T + V lost 7.4e-5 J.
    // Small deflections: SAM's linearized model agrees with the exact one (6.3e-5 deg).
    let lin = common::run_linear(&sys, 20.0, 0.1, 1e-11, 1e-13);
    let d = common::max_diff(&lin.rows, &run.rows, |r| r.alpha_deg);
    eprintln!("linear vs exact: {d:e} deg");
    assert!(d < 1e-3, "linear vs exact |Δα| = {d:e} deg");
}
