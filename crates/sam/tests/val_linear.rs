//! Validation of the linearized model against known answers: the paper's example, the
//! torque-free rigid body, and the integrator's accuracy on the output grid. (The paper's
//! published figures are checked with the shared problems, in val_problems.)

mod common;
use common::*;
use sam::problems::{rigid_body, NUTATION_DAMPER, NUTATION_DAMPER_CONSTANTS};

/// The two forms of the paper's example describe the same system: same table.
#[test]
fn val_functions_and_constants_forms_agree() {
    let f = system(NUTATION_DAMPER);
    let c = system(NUTATION_DAMPER_CONSTANTS);
    // Same tilde quantities, derived by AD on one side and typed from Table 1 on the other.
    assert!((f.tilde().mass.inertia - c.tilde().mass.inertia).amax() < 1e-9);
    assert!((&f.tilde().u - &c.tilde().u).amax() < 1e-12);
    let a = run_linear(&f, 2000.0, 1.0, 1e-11, 1e-13);
    let b = run_linear(&c, 2000.0, 1.0, 1e-11, 1e-13);
    assert!(max_diff(&a.rows, &b.rows, |r| r.alpha_deg) < 1e-8);
    assert!(max_diff(&a.rows, &b.rows, |r| r.q[0]) < 1e-9);
    assert!(max_diff(&a.rows, &b.rows, |r| r.eps[2]) < 1e-9);
}

/// α(0) is the angle between b1 and Ĩω(0), from the inertia of box and particle, with the
/// particle's reduced mass (S* moves with x): about 13.86°.
#[test]
fn val_initial_alpha_from_inertia() {
    let (m_w, m_p, a) = (5274.824_f64, 52.748_f64, 1.0_f64);
    let (l1, l2, l3) = (2.0_f64, 0.948_f64, 1.008_f64);
    let reduced = m_w * m_p / (m_w + m_p);
    let i1 = m_w * (l2 * l2 + l3 * l3) / 12.0 + reduced * a * a;
    let i2 = m_w * (l3 * l3 + l1 * l1) / 12.0;
    let alpha0 = (i2 * 0.1).atan2(i1 * 1.0).to_degrees();
    assert!((alpha0 - 13.86).abs() < 0.01, "independent value {alpha0}");
    let traj = run_linear(&system(NUTATION_DAMPER), 1.0, 1.0, 1e-10, 1e-12);
    assert!((traj.rows[0].alpha_deg - alpha0).abs() < 1e-9);
}

/// n = 0: SAM's equations reduce to the torque-free rigid body. Compare ω(t) with an
/// independent fixed-step RK4 integration of Euler's equations, and check conservation.
#[test]
fn val_rigid_body_matches_euler_equations() {
    let inertia = [3.0, 5.0, 7.0];
    let w0 = [0.2, 1.0, 0.1]; // near the intermediate axis: a large tumbling motion
    let s = system(&rigid_body(inertia, w0, 40.0, 0.5));
    assert_eq!(s.n(), 0);
    let traj = run_linear(&s, 40.0, 0.5, 1e-12, 1e-14);
    let reference = sam::problems::euler_rk4(inertia, w0, 0.5, traj.rows.len());
    let mut worst: f64 = 0.0;
    for (row, w) in traj.rows.iter().zip(&reference) {
        for (i, wi) in w.iter().enumerate() {
            worst = worst.max((row.omega[i] - wi).abs());
        }
        let hb = [inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]];
        let alpha = (hb[1].hypot(hb[2])).atan2(hb[0]).to_degrees();
        assert!((row.alpha_deg - alpha).abs() < 1e-6, "t = {}", row.t_s);
    }
    assert!(worst < 1e-8, "max |Δω| = {worst}");
    let sum = sam::summary::Summary::of(&traj);
    assert!(sum.h_vector_drift < 1e-9, "H drift {}", sum.h_vector_drift);
    assert!(
        sum.eps_norm_drift < 1e-9,
        "eps drift {}",
        sum.eps_norm_drift
    );
    // The tumbling is large (ω2 reverses), so the comparison is not trivial.
    let w2_min = traj
        .rows
        .iter()
        .map(|r| r.omega[1])
        .fold(f64::INFINITY, f64::min);
    assert!(w2_min < -0.5, "min ω2 = {w2_min}");
}

/// Values on the output grid (dense output, including the last row) meet the tolerance:
/// compare a run at rtol = 1e-8 with a converged one.
#[test]
fn val_dense_output_meets_tolerance() {
    let s = system(NUTATION_DAMPER);
    let loose = run_linear(&s, 500.0, 0.7, 1e-8, 1e-10);
    let reference = run_linear(&s, 500.0, 0.7, 1e-13, 1e-15);
    assert_eq!(loose.rows.len(), reference.rows.len());
    assert!((loose.rows.last().unwrap().t_s - 499.8).abs() < 1e-9);
    for col in 0..4 {
        let d = max_diff(&loose.rows, &reference.rows, |r| r.eps[col]);
        assert!(d < 1e-6, "eps{} off by {d}", col + 1);
    }
    let d = max_diff(&loose.rows, &reference.rows, |r| r.q[0]);
    assert!(d < 1e-7, "x off by {d}");
    let last = |t: &sam::integrate::Trajectory| t.rows.last().unwrap().eps_sq();
    assert!((last(&loose) - 1.0).abs() < 1e-8);
    assert!((last(&reference) - 1.0).abs() < 1e-12);
}
