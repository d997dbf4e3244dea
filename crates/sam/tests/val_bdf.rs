//! The time scales behind `integration.method = "auto"`: the fastest rates of shipped
//! examples against hand formulas and the finite-element scaling law.

use sam::model::System;
use sam::time_scales::TimeScales;

fn example_text(name: &str) -> String {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).expect("shipped example reads")
}

fn system(text: &str) -> System {
    System::from_toml_str(text, "test.toml").expect("valid system")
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
    assert!(!ts.is_stiff(s.integration().dt_s));
    let reason = ts.reason(s.integration().dt_s);
    assert!(
        reason.starts_with("fastest rate 2.07 1/s (damping"),
        "{reason}"
    );
}

/// A lumped-mass Euler–Bernoulli beam's highest frequency grows like N² with the number of
/// elements N (element length L/N, node mass ρA L/N, element stiffness ∝ EI N³/L³): twice
/// the elements, four times the rate. The shipped 10-element booms are not stiff at
/// dt = 0.1 s; 40-element booms are (16× the rate).
#[test]
fn val_boom_rate_grows_like_elements_squared() {
    let text = example_text("spinning_booms.toml");
    let with = |n: usize| system(&text.replace("elements = 10", &format!("elements = {n}")));
    let (s10, s20, s40) = (with(10), with(20), with(40));
    let (t10, t20, t40) = (
        TimeScales::of(&s10),
        TimeScales::of(&s20),
        TimeScales::of(&s40),
    );
    let ratio = t20.fastest_mode_rad_s / t10.fastest_mode_rad_s;
    assert!((3.6..4.2).contains(&ratio), "ratio {ratio}");
    let ratio = t40.fastest_mode_rad_s / t20.fastest_mode_rad_s;
    assert!((3.8..4.2).contains(&ratio), "ratio {ratio}");
    assert!(!t10.is_stiff(0.1), "{}", t10.reason(0.1));
    assert!(t40.is_stiff(0.1), "{}", t40.reason(0.1));
    let reason = t40.reason(0.1);
    assert!(
        reason.contains("(mode ") && reason.contains("stiff above 100"),
        "{reason}"
    );
}
