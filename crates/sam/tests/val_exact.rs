//! Validation of the exact model, and of the linear model against it.

mod common;
use common::*;
use nalgebra::{Matrix3, Vector3};
use sam::model::System;
use sam::problems::{rigid_body, NUTATION_DAMPER};
use sam::summary::Summary;

/// n = 0: the exact equations are Euler's; compare with an independent RK4.
#[test]
fn val_exact_rigid_body_matches_euler_equations() {
    let inertia = [3.0, 5.0, 7.0];
    let w0 = [0.2, 1.0, 0.1];
    let s = system(&rigid_body(inertia, w0, 40.0, 0.5));
    let traj = run_exact(&s, 40.0, 0.5, 1e-12, 1e-14);
    let reference = sam::problems::euler_rk4(inertia, w0, 0.5, traj.rows.len());
    let worst = traj
        .rows
        .iter()
        .zip(&reference)
        .flat_map(|(r, w)| (0..3).map(move |i| (r.omega[i] - w[i]).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "max |Δω| = {worst}");
    let sum = Summary::of(&traj);
    assert!(sum.h_vector_drift < 1e-9 && sum.eps_norm_drift < 1e-9);
}

/// C = n_i·b_j from a quaternion (ε4 the scalar part), in the textbook form
/// (ε4² − e·e) U + 2 e eᵀ + 2 ε4 [e]×, written here apart from sam's (47).
fn rotation(eps: &[f64; 4]) -> Matrix3<f64> {
    let e = Vector3::new(eps[0], eps[1], eps[2]);
    Matrix3::identity() * (eps[3] * eps[3] - e.dot(&e))
        + e * e.transpose() * 2.0
        + e.cross_matrix() * (2.0 * eps[3])
}

/// Largest |H_N(t) − H_N(0)| / |H_N(0)| over the rows, H_N = C (I(q) ω + h_r(q) q̇_r)
/// recomputed from each row's ε, ω, q and q̇ with `inertia_and_h`.
fn h_drift_from_rows(
    rows: &[sam::engine::Row],
    inertia_and_h: impl Fn(&[f64]) -> (Matrix3<f64>, Vec<Vector3<f64>>),
) -> f64 {
    let h_of = |row: &sam::engine::Row| {
        let (i, h) = inertia_and_h(&row.q);
        let mut h_b = i * row.omega;
        for (h_r, qd) in h.iter().zip(&row.q_dot) {
            h_b += h_r * *qd;
        }
        rotation(&row.eps) * h_b
    };
    let h0 = h_of(&rows[0]);
    rows.iter()
        .map(|r| (h_of(r) - h0).norm() / h0.norm())
        .fold(0.0, f64::max)
}

/// The exact model takes ω from the constant H; H recomputed from its output (ε, ω, x, ẋ)
/// through the paper example's mass properties in closed form stays constant, and equals
/// I(0) ω(0) at t = 0. Closed form: W's central inertia plus the reduced mass
/// μ = m_W m_P / (m_W + m_P) at p = (x, a, 0) from W*, and h_x = μ p × p_,x = (0, 0, −μ a).
#[test]
fn val_exact_h_recomputed_in_closed_form_is_constant() {
    let (m_w, m_p, a) = (5274.824, 52.748, 1.0);
    let (l1, l2, l3) = (2.0, 0.948, 1.008);
    let mu = m_w * m_p / (m_w + m_p);
    let inertia_and_h = |q: &[f64]| {
        let p = Vector3::new(q[0], a, 0.0);
        let i_w = Matrix3::from_diagonal(&Vector3::new(
            m_w * (l2 * l2 + l3 * l3) / 12.0,
            m_w * (l3 * l3 + l1 * l1) / 12.0,
            m_w * (l1 * l1 + l2 * l2) / 12.0,
        ));
        let i = i_w + (Matrix3::identity() * p.dot(&p) - p * p.transpose()) * mu;
        (i, vec![Vector3::new(0.0, 0.0, -mu * a)])
    };
    let s = system(NUTATION_DAMPER);
    let engine = sam::exact::ExactModel::new(&s).expect("functions form");
    let (i0, _) = inertia_and_h(&[0.0]);
    let h0 = i0 * Vector3::new(1.0, 0.1, 0.0);
    assert!((engine.angular_momentum_n() - h0).norm() < 1e-12 * h0.norm());
    let traj = run_exact(&s, 400.0, 1.0, 1e-11, 1e-13);
    let x_max = traj.rows.iter().map(|r| r.q[0].abs()).fold(0.0, f64::max);
    assert!(x_max > 0.1, "the damper must move: max |x| = {x_max}");
    let drift = h_drift_from_rows(&traj.rows, inertia_and_h);
    assert!(
        drift < 1e-9,
        "H recomputed from the rows drifts by {drift:e}"
    );
}

/// H (a vector in N), the ε-norm and the energy balance T + V − W are conserved to tight
/// tolerances, while energy is really dissipated (so the balance is not trivially met).
/// H is recomputed from each row's state through `System::mass_properties` (the product
/// rule sums of `mass.rs`), not through the exact model's own contracted terms.
#[test]
fn val_exact_conserves_momentum_and_balances_energy() {
    for (name, t_end) in [
        ("nutation_damper.toml", 400.0),
        ("hinged_panel.toml", 200.0),
        ("two_dampers_and_panel.toml", 300.0),
        ("spinning_booms_modal.toml", 20.0),
    ] {
        let s = System::from_toml_str(&example(name), name).unwrap();
        let traj = run_exact(&s, t_end, 1.0, 1e-11, 1e-13);
        let sum = Summary::of(&traj);
        assert!(
            sum.h_vector_drift < 1e-8,
            "{name}: H drift {}",
            sum.h_vector_drift
        );
        let needs = sam::mass::Needs {
            inertia_rs: false,
            m_s: false,
        };
        let drift = h_drift_from_rows(&traj.rows, |q| {
            let mp = s.mass_properties(q, needs);
            (mp.inertia, mp.h)
        });
        assert!(
            drift < 1e-8,
            "{name}: H recomputed from the rows drifts by {drift:e}"
        );
        assert!(
            sum.eps_norm_drift < 1e-8,
            "{name}: eps drift {}",
            sum.eps_norm_drift
        );
        let balance = sum.energy_balance_drift.unwrap();
        assert!(balance < 1e-8, "{name}: energy balance off by {balance}");
        let first = traj.rows[0].energy_j.unwrap();
        let last = traj.rows.last().unwrap().energy_j.unwrap();
        let dissipated = sum.energy_dissipated_j.unwrap();
        assert!(
            dissipated > 1e3 * balance * first.abs(),
            "{name}: too little dissipation to test"
        );
        assert!(
            ((first - last) - dissipated).abs() < 1e-8 * first.abs(),
            "{name}: decay ≠ dissipated"
        );
    }
}

/// The paper's claim: SAM's α never differs from the exact equations' α by more than 0.2°
/// over the interval of its Fig. 2.
#[test]
fn val_paper_claim_linear_within_0_2_deg_of_exact() {
    let s = system(NUTATION_DAMPER);
    let c = sam::compare::Comparison::run(&s, 0.2, &mut |_, _| {}).unwrap();
    assert!(
        c.first_exceed_s.is_none(),
        "max Δα = {} at {}",
        c.max_dalpha_deg,
        c.max_dalpha_time_s
    );
    assert!(c.max_dalpha_deg > 1e-3, "suspiciously identical models");
    assert!(c.verdict().contains("trustworthy"));
}

/// The paper's damper started at x(0) = 0.8 m: the two α differ by 0.207° at t = 0, before
/// any motion, because the linear model's inertia lacks the terms of second order in q(0)
/// (halving x(0) quarters the offset). `compare` called that start "NOT trustworthy beyond
/// t = 0 s" (reviewer's R30); the motion is judged by how far |Δα| grows beyond its
/// value at t = 0, and the verdict says why the two differ at the start.
#[test]
fn val_compare_judges_the_motion_beyond_the_initial_offset() {
    let started_at = |x0: &str| {
        let s = system(&with_line(NUTATION_DAMPER, "initial", x0));
        sam::compare::Comparison::run(&s, 0.2, &mut |_, _| {}).unwrap()
    };
    let (c, half) = (started_at("0.8"), started_at("0.4"));
    let offset = c.initial_dalpha_deg;
    assert!((offset + 0.2067).abs() < 1e-3, "Δα(0) = {offset}");
    // Second order in q(0): a quarter at half the deflection (to 10 %: higher orders).
    let ratio = offset / half.initial_dalpha_deg;
    assert!((ratio - 4.0).abs() < 0.4, "ratio {ratio}");
    // The motion departs later: |Δα| passes 0.207 + 0.2 deg at t = 130 s, on the way to
    // its maximum near t = 186 s.
    let t = c.first_exceed_s.expect("the motion departs");
    assert!((100.0..=170.0).contains(&t), "first exceedance at {t} s");
    assert!(c.max_dalpha_deg > 0.4 && c.max_dalpha_deg - offset.abs() > 0.2);
    let v = c.verdict();
    assert!(v.contains("NOT trustworthy beyond t = 1"), "{v}");
    assert!(
        v.contains("At t = 0 the linear model's alpha differs by 0.2067473 deg before any motion")
            && v.contains("without the terms of second order in the initial deflection q(0)"),
        "{v}"
    );
    // The paper's own start (x(0) = 0) shows no offset and keeps its verdict.
    let paper = started_at("0.0");
    assert!(paper.initial_dalpha_deg.abs() < 1e-9);
    assert!(paper.verdict().starts_with(
        "verdict: the linearized model is trustworthy for this motion: its alpha stays within"
    ));
    assert!(!paper.verdict().contains("At t = 0"));
}

/// Ratio of the linear-vs-exact difference max |Δq| (and of the relative difference
/// max|Δq| / max|q|) between a disturbance scaled by k and by k/10.
fn convergence_ratios(
    text: &str,
    scale: impl Fn(&str, f64) -> String,
    t_end: f64,
    k: f64,
) -> (f64, f64) {
    let measure = |k: f64| {
        let s = System::from_toml_str(&scale(text, k), "scaled.toml").unwrap();
        let lin = run_linear(&s, t_end, 1.0, 1e-12, 1e-15);
        let ex = run_exact(&s, t_end, 1.0, 1e-12, 1e-15);
        let n = s.n();
        let dq = (0..n)
            .map(|r| max_diff(&lin.rows, &ex.rows, |row| row.q[r]))
            .fold(0.0, f64::max);
        let q = ex
            .rows
            .iter()
            .flat_map(|row| row.q.iter().map(|x| x.abs()))
            .fold(0.0, f64::max);
        (dq, dq / q)
    };
    let (d1, rel1) = measure(k);
    let (d2, rel2) = measure(0.1 * k);
    assert!(d1 > 1e-9, "the two models do not differ measurably: {d1:e}");
    (d1 / d2, rel1 / rel2)
}

/// With a spring that is not symmetric in x (a cubic term, dropped by the linearization),
/// the error is exactly of second order: 1/10 of the disturbance, 1/100 of max |Δq| and
/// 1/10 of the relative difference.
#[test]
fn val_linearization_error_is_quadratic_asymmetric_spring() {
    let text = NUTATION_DAMPER.replace("\"sigma*x^2/2\"", "\"sigma*x^2/2 + sigma*x^3\"");
    let scale = |t: &str, k: f64| {
        let t = with_line(t, "omega", &format!("[1.0, {}, 0.0]", 0.1 * k));
        with_line(&t, "initial", &format!("{}", 0.05 * k))
    };
    let (ratio, rel) = convergence_ratios(&text, scale, 100.0, 0.1);
    assert!(
        (60.0..160.0).contains(&ratio),
        "Δq ratio {ratio}, want ≈ 100"
    );
    assert!(
        (6.0..16.0).contains(&rel),
        "relative ratio {rel}, want ≈ 10"
    );
}

// On the shipped systems the second-order terms that the linearization drops cancel by
// symmetry (e.g. for the paper's example I(x) is exactly quadratic, h is constant and
// Ĩ_11,xx = 0, so the first neglected effect on q is of third order): the error shrinks at
// least like the square of the disturbance, and in fact about like its cube.

#[test]
fn val_linearization_error_at_least_quadratic_nutation_damper() {
    let scale = |t: &str, k: f64| with_line(t, "omega", &format!("[1.0, {}, 0.0]", 0.1 * k));
    let (ratio, rel) = convergence_ratios(NUTATION_DAMPER, scale, 100.0, 1.0);
    assert!(
        ratio > 60.0 && rel > 6.0,
        "Δq ratio {ratio}, relative {rel}"
    );
}

#[test]
fn val_linearization_error_at_least_quadratic_two_dampers_and_panel() {
    // n = 3 with a rotating body: exercises the ω·(h_u,r − h_r,u) coupling (zero for n = 1).
    let scale = |t: &str, k: f64| {
        let t = with_line(t, "omega", &format!("[1.0, {}, 0.0]", 0.05 * k));
        with_line(&t, "initial", &format!("{}", 0.01 * k))
    };
    let (ratio, rel) =
        convergence_ratios(&example("two_dampers_and_panel.toml"), scale, 100.0, 1.0);
    assert!(
        ratio > 60.0 && rel > 6.0,
        "Δq ratio {ratio}, relative {rel}"
    );
}

#[test]
fn val_linearization_error_at_least_quadratic_hinged_panel() {
    let scale = |t: &str, k: f64| {
        let t = with_line(t, "omega", &format!("[0.4, {}, {}]", 0.02 * k, 0.01 * k));
        with_line(&t, "initial", &format!("{}", 0.02 * k))
    };
    let (ratio, rel) = convergence_ratios(&example("hinged_panel.toml"), scale, 100.0, 1.0);
    assert!(
        ratio > 60.0 && rel > 6.0,
        "Δq ratio {ratio}, relative {rel}"
    );
}

#[test]
fn err_exact_model_of_constants_file() {
    let s = system(sam::problems::NUTATION_DAMPER_CONSTANTS);
    let err = sam::exact::ExactModel::new(&s).unwrap_err().to_string();
    assert!(
        err.contains("test.toml") && err.contains("functions form"),
        "{err}"
    );
}

/// The generated spring chain of the benchmarks: the exact model conserves H and balances
/// energy, and the linear model follows it closely (small disturbance).
#[test]
fn val_spring_chain_linear_follows_exact() {
    let s = system(&sam::problems::spring_chain(8, 30.0, 0.5));
    assert_eq!(s.n(), 8);
    let lin = run_linear(&s, 30.0, 0.5, 1e-11, 1e-13);
    let ex = run_exact(&s, 30.0, 0.5, 1e-11, 1e-13);
    let sum = Summary::of(&ex);
    assert!(sum.h_vector_drift < 1e-9 && sum.energy_balance_drift.unwrap() < 1e-9);
    let dq = (0..8)
        .map(|r| max_diff(&lin.rows, &ex.rows, |row| row.q[r]))
        .fold(0.0, f64::max);
    let q = ex
        .rows
        .iter()
        .flat_map(|r| r.q.iter().map(|x| x.abs()))
        .fold(0.0, f64::max);
    assert!(q > 5e-3 && dq < 1e-2 * q, "max |Δq| = {dq}, max |q| = {q}");
    assert!(max_diff(&lin.rows, &ex.rows, |r| r.alpha_deg) < 1e-3);
}
