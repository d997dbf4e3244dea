//! BDF, ESDIRK34 and Kvaerno5 against DOP853 on the paper's example and on stiff booms, the choice
//! `integration.method = "auto"` makes and its explanation, and the time scales behind it
//! (against hand formulas and the finite-element scaling law).

use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::integrate::{choose, stream, Control, Flow, Integration, Method, Stats};
use sam::linear::LinearModel;
use sam::model::System;
use sam::time_scales::TimeScales;

fn example_text(name: &str) -> String {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).expect("shipped example reads")
}

fn system(text: &str) -> System {
    System::from_toml_str(text, "test.toml").expect("valid system")
}

/// α on the grid and the run's statistics, with `method` and the given tolerances; an
/// unlimited step budget (so DOP853's stiffness test is off for the reference runs).
fn alpha(engine: &dyn Engine, base: &Integration, method: Method, rtol: f64) -> (Vec<f64>, Stats) {
    let settings = Integration {
        method,
        rtol,
        atol: rtol * 1e-2,
        ..*base
    };
    let mut rows = Vec::new();
    let mut progress = |_t: f64| {};
    let mut control = Control::new(&mut progress);
    control.max_steps = u64::MAX;
    let stats = stream(engine, &settings, &mut control, &mut |row| {
        rows.push(row.alpha_deg);
        Ok(Flow::Continue)
    })
    .expect("integrates");
    (rows, stats)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The accuracy contract of both methods: α on the grid within 10·rtol·max|α| of a
/// reference (DOP853 at rtol 1e-13) over the whole run.
fn assert_meets_contract(what: &str, got: &[f64], reference: &[f64], rtol: f64) {
    let err = max_diff(got, reference);
    let bound = 10.0 * rtol * max_abs(reference);
    assert!(err <= bound, "{what}: |Δα| = {err:.3e}° > {bound:.3e}°");
}

/// The paper's example over its whole 2000 s (α from 13.9° to 83°, about 300 nutation
/// periods), linear and exact models: BDF, ESDIRK34, Kvaerno5 and DOP853 all meet the
/// contract at rtol 1e-7.
#[test]
fn val_bdf_agrees_with_dop853_on_the_paper_example() {
    let s = system(&example_text("nutation_damper.toml"));
    let base = *s.integration();
    let rtol = 1e-7;
    let linear = LinearModel::new(&s);
    let (reference, _) = alpha(&linear, &base, Method::Dop853, 1e-13);
    let (dop, _) = alpha(&linear, &base, Method::Dop853, rtol);
    assert_meets_contract("linear, DOP853", &dop, &reference, rtol);
    for method in [Method::Bdf, Method::Esdirk34, Method::Kvaerno5] {
        let (got, stats) = alpha(&linear, &base, method, rtol);
        assert_meets_contract(&format!("linear, {method}"), &got, &reference, rtol);
        assert!(stats.jacobian_evaluations > 0 && stats.evaluations > stats.accepted_steps);
        assert!(
            stats.lu_factorizations >= stats.jacobian_evaluations,
            "{stats:?}"
        );
        assert_eq!(stats.rows, 2001);
    }

    let exact = ExactModel::new(&s).expect("functions form");
    let short = Integration {
        t_end_s: 500.0,
        ..base
    };
    let (reference, _) = alpha(&exact, &short, Method::Dop853, 1e-13);
    for method in [Method::Bdf, Method::Esdirk34, Method::Kvaerno5] {
        let (got, _) = alpha(&exact, &short, method, rtol);
        assert_meets_contract(&format!("exact, {method}"), &got, &reference, rtol);
    }
}

/// "auto" keeps DOP853 for the paper's example and says why, with the numbers.
#[test]
fn val_auto_keeps_dop853_for_the_paper_example() {
    let s = system(&example_text("nutation_damper.toml"));
    let choice = choose(s.integration(), &TimeScales::of(&s));
    assert_eq!(choice.method, Method::Dop853);
    assert!(
        choice
            .reason
            .starts_with("auto, not stiff: fastest rate 2.07 1/s (damping"),
        "{}",
        choice.reason
    );
    assert!(
        choice.reason.contains("0.591 per 1 s output interval"),
        "{}",
        choice.reason
    );
    // Asked for, the method is kept, and the time scales still explained.
    let bdf = Integration {
        method: Method::Bdf,
        ..*s.integration()
    };
    let choice = choose(&bdf, &TimeScales::of(&s));
    assert_eq!(choice.method, Method::Bdf);
    assert!(
        choice.reason.starts_with("asked for; fastest rate"),
        "{}",
        choice.reason
    );
}

/// The paper's example (Table 1): P slides along b1 at offset a·b2 with spring σ and dashpot
/// μ. About S*, P and W move with the reduced mass μ_r = m_P m_W / (m_P + m_W); h̃_1 =
/// μ_r (a b2 × b1) = −μ_r a b3, so U = μ_r − μ_r² a² / Ĩ_3 (49), with Ĩ_3 = I_W3 + μ_r a².
/// The undamped frequency is √(σ/U), the dashpot's rate μ/U, the spin |ω(0)| = √1.01.
#[test]
fn val_time_scales_of_the_paper_example_by_hand() {
    let s = system(&example_text("nutation_damper.toml"));
    let (m_w, m_p, a, sigma, mu): (f64, f64, f64, f64, f64) =
        (5274.824, 52.748, 1.0, 52.748, 105.496);
    let (l1, l2): (f64, f64) = (2.0, 0.948);
    let mu_r = m_p * m_w / (m_p + m_w);
    let i3 = m_w * (l1 * l1 + l2 * l2) / 12.0 + mu_r * a * a;
    let u = mu_r - mu_r * mu_r * a * a / i3;
    let ts = TimeScales::of(&s);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-10 * y;
    assert!(close(ts.fastest_mode_rad_s, (sigma / u).sqrt()), "{ts:?}");
    assert!(close(ts.fastest_damping_1_s, mu / u), "{ts:?}");
    assert!(close(ts.spin_rad_s, 1.01f64.sqrt()), "{ts:?}");
    // The dashpot is the fastest: 2.07 1/s against 1.02 + 1.00 rad/s.
    assert!(close(ts.fastest_rate_1_s(), mu / u));
    assert!(!ts.is_stiff(s.integration()));
    let reason = ts.reason(s.integration());
    assert!(
        reason.starts_with("fastest rate 2.07 1/s (damping"),
        "{reason}"
    );
}

/// A lumped-mass Euler–Bernoulli beam's highest frequency grows like N² with the number of
/// elements N (element length L/N, node mass ρA L/N, element stiffness ∝ EI N³/L³): twice
/// the elements, four times the rate. The shipped 10-element booms are not stiff (stability
/// asks DOP853 for 29 times the steps accuracy needs at rtol 1e-10); 40-element booms are
/// (16× the rate: 480 times, above 100).
#[test]
fn val_boom_rate_grows_like_elements_squared() {
    let text = example_text("spinning_booms.toml");
    let with = |n: usize| system(&text.replace("elements = 10", &format!("elements = {n}")));
    let (s10, s20, s40) = (with(10), with(20), with(40));
    assert_eq!(s10.integration().dt_s, 0.1);
    let (t10, t20, t40) = (
        TimeScales::of(&s10),
        TimeScales::of(&s20),
        TimeScales::of(&s40),
    );
    let ratio = t20.fastest_mode_rad_s / t10.fastest_mode_rad_s;
    assert!((3.6..4.2).contains(&ratio), "ratio {ratio}");
    let ratio = t40.fastest_mode_rad_s / t20.fastest_mode_rad_s;
    assert!((3.8..4.2).contains(&ratio), "ratio {ratio}");
    let (i10, i40) = (*s10.integration(), *s40.integration());
    assert!(!t10.is_stiff(&i10), "{}", t10.reason(&i10));
    assert!(t40.is_stiff(&i40), "{}", t40.reason(&i40));
    let reason = t40.reason(&i40);
    assert!(
        reason.contains("(mode ") && reason.contains("stiff above 100"),
        "{reason}"
    );
}

/// An unknown method is refused, naming the field and the allowed values.
#[test]
fn err_unknown_method_names_the_field_and_the_choices() {
    let with_method = |name: &str| {
        example_text("nutation_damper.toml").replace(
            "[integration]\n",
            &format!("[integration]\nmethod = \"{name}\"\n"),
        )
    };
    let err = System::from_toml_str(&with_method("rk4"), "nd.toml").expect_err("refused");
    let msg = err.to_string();
    assert!(msg.contains("integration.method"), "{msg}");
    assert!(
        msg.contains(
            "must be \"auto\", \"dop853\", \"bdf\", \"esdirk34\" or \"kvaerno5\", found \"rk4\""
        ),
        "{msg}"
    );
    assert_eq!(
        system(&with_method("bdf")).integration().method,
        Method::Bdf
    );
    assert_eq!(
        system(&with_method("dop853")).integration().method,
        Method::Dop853
    );
    assert_eq!(
        system(&with_method("esdirk34")).integration().method,
        Method::Esdirk34
    );
    assert_eq!(
        system(&with_method("kvaerno5")).integration().method,
        Method::Kvaerno5
    );
}

/// `spinning_booms.toml` made stiff: 4 elements per boom (n = 16), EI = 10⁹ N m² and
/// stiffness-proportional damping C = 2·10⁻⁵ s · K, which critically damps the top mode
/// (rate 1.4·10⁵ 1/s, DOP853 stable only below 2.5·10⁻⁵ s: 3941 steps per 0.1 s interval).
fn stiff_boom() -> System {
    let text = example_text("spinning_booms.toml")
        .replace("elements = 10", "elements = 4")
        .replace("EI = 2000.0", "EI = 1.0e9")
        .replace("damping_ratio = 0.01", "rayleigh = [0.0, 2.0e-5]")
        .replace("t_end = 100.0", "t_end = 2.0");
    system(&text)
}

/// On the stiff boom "auto" picks Kvaerno5 and says why; BDF, ESDIRK34, Kvaerno5 and DOP853
/// all meet the contract against a tight DOP853 reference, and the implicit methods get there in
/// far fewer steps and right-hand-side evaluations (Jacobian-vector products counted as
/// evaluations).
#[test]
fn val_auto_picks_kvaerno5_for_a_stiff_boom_and_the_implicit_methods_agree() {
    let s = stiff_boom();
    let base = *s.integration();
    let engine = LinearModel::new(&s);
    let choice = choose(&base, &engine.time_scales());
    assert_eq!(choice.method, Method::Kvaerno5, "{}", choice.reason);
    assert!(
        choice
            .reason
            .starts_with("auto, stiff: fastest rate 1.38e5 1/s (damping"),
        "{}",
        choice.reason
    );
    assert!(
        choice.reason.contains("3941 per 0.1 s output interval"),
        "{}",
        choice.reason
    );

    let rtol = 1e-6;
    let (reference, _) = alpha(&engine, &base, Method::Dop853, 1e-10);
    let (dop, dop_stats) = alpha(&engine, &base, Method::Dop853, rtol);
    assert_meets_contract("stiff boom, DOP853", &dop, &reference, rtol);
    let steps = |s: &Stats| s.accepted_steps + s.rejected_steps;
    let work = |s: &Stats| s.evaluations + s.jacobian_evaluations * engine.dim() as u64;
    for method in [Method::Auto, Method::Bdf, Method::Esdirk34] {
        let (got, stats) = alpha(&engine, &base, method, rtol);
        assert_meets_contract(&format!("stiff boom, {method}"), &got, &reference, rtol);
        assert!(
            stats.jacobian_evaluations > 0,
            "{method} ran implicitly: {stats:?}"
        );
        assert!(
            2 * steps(&stats) < steps(&dop_stats),
            "steps: {method} {stats:?}, DOP853 {dop_stats:?}"
        );
        assert!(
            10 * work(&stats) < work(&dop_stats),
            "evaluations: {method} {stats:?}, DOP853 {dop_stats:?}"
        );
    }
}

/// A lightly damped boom (`sam::problems::boom`: 50 lumped elements, n = 100, damping
/// ratio 0.01, the boom of `examples/large_boom.toml` at a tenth of its elements) over 2 s:
/// stiff (fastest rate 5475 rad/s), so "auto" picks Kvaerno5; it and ESDIRK34 meet the
/// contract against DOP853 at rtol 1e-10 with a fraction of DOP853's steps and evaluations
/// (the gap grows like the number of elements squared: DOP853's steps are bounded by the
/// fastest mode, the ESDIRKs' by accuracy on the slow ones).
#[test]
fn val_esdirks_on_a_lightly_damped_boom() {
    let s = system(&sam::problems::boom(
        50,
        "lumped",
        "damping_ratio = 0.01",
        2.0,
        0.1,
    ));
    let base = *s.integration();
    let engine = LinearModel::new(&s);
    let choice = choose(&base, &engine.time_scales());
    assert_eq!(choice.method, Method::Kvaerno5, "{}", choice.reason);
    let rtol = 1e-6;
    let (reference, _) = alpha(&engine, &base, Method::Dop853, 1e-10);
    let (_, dop_stats) = alpha(&engine, &base, Method::Dop853, rtol);
    let work = |s: &Stats| s.evaluations + s.jacobian_evaluations * engine.dim() as u64;
    for method in [Method::Auto, Method::Esdirk34] {
        let (got, stats) = alpha(&engine, &base, method, rtol);
        assert_meets_contract(
            &format!("lightly damped boom, {method}"),
            &got,
            &reference,
            rtol,
        );
        assert!(
            3 * (stats.accepted_steps + stats.rejected_steps) < 2 * dop_stats.accepted_steps
                && 3 * work(&stats) < work(&dop_stats),
            "{method} {stats:?}, DOP853 {dop_stats:?}"
        );
    }
}

/// The boom of `examples/large_boom.toml` cut into 20 elements (n = 40) over the example's
/// whole 100 s at its tolerances (rtol 1e-6, atol 1e-8): Kvaerno5 keeps α within the
/// examples' contract of 1e-6° of DOP853 at rtol 1e-12 (measured at 50 elements: 3.2·10⁻⁷°
/// in 1,492 steps, where ESDIRK34 needs 15,389 steps for 6.1·10⁻⁷°), and in fewer steps than
/// ESDIRK34 at the same tolerances. Both errors are filtered through the Newton matrix, so
/// the stiff, barely excited nodal modes do not set the steps: Kvaerno5 takes far fewer
/// steps than DOP853, which its fastest mode bounds.
#[test]
fn val_kvaerno5_keeps_alpha_within_1e_6_deg_on_a_boom_over_100_s() {
    let s = system(&sam::problems::boom(
        20,
        "lumped",
        "damping_ratio = 0.01",
        100.0,
        0.1,
    ));
    let base = *s.integration();
    let engine = LinearModel::new(&s);
    let (reference, dop_stats) = alpha(&engine, &base, Method::Dop853, 1e-12);
    let settings = |method| Integration {
        method,
        rtol: 1e-6,
        atol: 1e-8,
        ..base
    };
    let run = |method| {
        let mut rows = Vec::new();
        let mut progress = |_t: f64| {};
        let stats = stream(
            &engine,
            &settings(method),
            &mut Control::new(&mut progress),
            &mut |row| {
                rows.push(row.alpha_deg);
                Ok(Flow::Continue)
            },
        )
        .expect("integrates");
        (rows, stats)
    };
    let (kv, kv_stats) = run(Method::Kvaerno5);
    let err = max_diff(&kv, &reference);
    assert!(err <= 1e-6, "Kvaerno5: |Δα| = {err:.3e}°, {kv_stats:?}");
    let (_, e34_stats) = run(Method::Esdirk34);
    assert!(
        3 * kv_stats.accepted_steps < e34_stats.accepted_steps
            && 10 * kv_stats.accepted_steps < dop_stats.accepted_steps,
        "Kvaerno5 {kv_stats:?}, ESDIRK34 {e34_stats:?}, DOP853 {dop_stats:?}"
    );
}
