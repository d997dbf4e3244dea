//! Validation of `sam::stability` against results it does not compute itself: Euler's
//! equations for a rigid body (n = 0), and growth and decay rates fitted to integrated
//! motions (`sam run`'s engines) of disturbed spins.
//!
//! References:
//! - Rigid body, spin Ω about b_k, the other axes i, j: Euler's equations
//!   I_i ω̇_i = (I_j − I_k) ω_j ω_k, I_j ω̇_j = (I_k − I_i) ω_k ω_i, linearized with
//!   ω_k = Ω, give ω̈_i = Ω² (I_j − I_k)(I_k − I_i) / (I_i I_j) ω_i. So λ² =
//!   Ω² (I_j − I_k)(I_k − I_i) / (I_i I_j): for the intermediate axis (I_i < I_k < I_j)
//!   a real pair ±Ω √((I_k − I_i)(I_j − I_k)/(I_i I_j)), the growth rate; for the major and
//!   minor axes an imaginary pair at that frequency.
//! - Energy sink (the paper's example): the spin about the minor axis b1 is unstable; a
//!   disturbed spin's nutation angle α grows as exp(Re λ t) while it is small, fitted here
//!   by least squares of ln α against t.

mod common;

use common::{run_exact, run_linear, system, with_line};
use sam::stability::{analyse, Options, Verdict};

fn options(axis: usize, spin: f64) -> Options {
    Options {
        axis: Some(axis),
        spin_rad_s: Some(spin),
    }
}

/// Least-squares slope of ln(y) against t over the points with t in [t0, t1].
fn log_slope(points: &[(f64, f64)], t0: f64, t1: f64) -> f64 {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(t, _)| *t >= t0 && *t <= t1)
        .map(|&(t, y)| (t, y.ln()))
        .collect();
    let n = p.len() as f64;
    let (mt, my) = (
        p.iter().map(|x| x.0).sum::<f64>() / n,
        p.iter().map(|x| x.1).sum::<f64>() / n,
    );
    let sxy: f64 = p.iter().map(|(t, y)| (t - mt) * (y - my)).sum();
    let sxx: f64 = p.iter().map(|(t, _)| (t - mt) * (t - mt)).sum();
    sxy / sxx
}

#[test]
fn val_rigid_body_major_minor_marginal_intermediate_grows_as_euler() {
    let inertia = [1200.0, 900.0, 500.0]; // b1 major, b2 intermediate, b3 minor
    let omega = 0.7;
    let s = system(&sam::problems::rigid_body(
        inertia,
        [0.0, 0.0, omega],
        10.0,
        1.0,
    ));
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let (ii, ij, ik) = (inertia[i], inertia[j], inertia[k]);
        let lambda_sq = omega * omega * (ij - ik) * (ik - ii) / (ii * ij); // Euler, above
        let report = analyse(&s, &options(k, omega)).unwrap();
        let sp = report.axes[0]
            .spectrum()
            .expect("a rigid body spins about any axis");
        assert_eq!(
            sp.modes.len(),
            2,
            "the |H| mode is removed: two modes remain"
        );
        assert!(sp.modes.iter().all(|m| m.label == "nutation"));
        if k == 1 {
            let growth = lambda_sq.sqrt();
            assert_eq!(sp.verdict, Verdict::Unstable);
            assert!(((sp.max_re_per_s - growth) / growth).abs() < 1e-12);
            assert!(((sp.efold_s().unwrap() - 1.0 / growth) * growth).abs() < 1e-12);
            assert!((sp.modes[1].eigenvalue.re + growth).abs() < 1e-12 * growth);
        } else {
            let frequency = (-lambda_sq).sqrt();
            assert_eq!(sp.verdict, Verdict::Marginal, "axis {}", k + 1);
            assert_eq!(sp.efold_s(), None);
            for m in &sp.modes {
                assert!(m.eigenvalue.re.abs() < 1e-12 * frequency);
                assert!(((m.frequency_rad_s - frequency) / frequency).abs() < 1e-12);
            }
        }
        assert!(sp.linear_exact_difference.unwrap() < 1e-12);
    }
}

/// The paper's example disturbed from the minor-axis spin by ω2(0) = `w2` rad/s.
fn disturbed_example(w2: f64) -> (String, f64) {
    let omega = (1.0_f64 + 0.01).sqrt(); // |ω(0)| of the file: the default spin rate
    let text = with_line(
        sam::problems::NUTATION_DAMPER,
        "omega",
        &format!("[{omega:.17}, {w2:e}, 0.0]"),
    );
    (text, omega)
}

#[test]
fn val_energy_sink_minor_axis_growth_matches_a_disturbed_run() {
    let paper = system(sam::problems::NUTATION_DAMPER);
    let report = analyse(&paper, &Options::default()).unwrap();
    let b1 = report.axes[0].spectrum().unwrap();
    assert_eq!(report.axes[0].kind, "minor");
    assert_eq!(b1.verdict, Verdict::Unstable);
    assert_eq!(b1.modes[0].label, "nutation");
    let predicted = b1.max_re_per_s;
    // A spin about b1 at the same rate, disturbed by 1e-5 rad/s: α starts near 2.5e-5 rad
    // and stays below a few degrees up to 900 s (e-folding time about 130 s).
    let (text, omega) = disturbed_example(1e-5);
    assert!((omega - report.spin_rad_s).abs() < 1e-15);
    let s = system(&text);
    for traj in [
        run_linear(&s, 900.0, 1.0, 1e-11, 1e-14),
        run_exact(&s, 900.0, 1.0, 1e-11, 1e-14),
    ] {
        let alpha: Vec<(f64, f64)> = traj.rows.iter().map(|r| (r.t_s, r.alpha_deg)).collect();
        let last = alpha.last().unwrap().1;
        assert!(last < 5.0, "still small at 900 s: {last} deg");
        // After the damped modes have died out (a few times 1/0.88 s), over many periods.
        let fitted = log_slope(&alpha, 200.0, 900.0);
        let rel = (fitted - predicted) / predicted;
        println!(
            "minor axis, {}: predicted {predicted:.7e} 1/s, fitted {fitted:.7e} 1/s ({rel:+.2e})",
            traj.model
        );
        assert!(
            rel.abs() < 0.01,
            "{}: fitted growth {fitted:.7e} 1/s vs predicted {predicted:.7e} 1/s ({rel:.2e})",
            traj.model
        );
    }
}

/// A box with distinct moments whose particle damper slides parallel to b3 through a·b2:
/// the nutation of a spin about the major axis b3 moves it (Ĩ_,x has a 2-3 product).
const MAJOR_AXIS_DAMPER: &str = r#"
title = "Major-axis spin, damper excited by the nutation"
form = "functions"
[parameters]
m_W = 5274.824
L1 = 2.0
L2 = 1.5
L3 = 0.5
m_P = 52.748
a = 1.0
sigma = 36.9
mu = 105.496
[[coordinates]]
name = "z"
dissipation = "-mu*z_dot"
[[bodies]]
name = "W"
mass = "m_W"
position = [0, 0, 0]
inertia = ["m_W*(L2^2 + L3^2)/12", "m_W*(L3^2 + L1^2)/12", "m_W*(L1^2 + L2^2)/12"]
[[bodies]]
name = "P"
mass = "m_P"
position = [0, "a", "z"]
[forces]
potential = "sigma*z^2/2"
[initial]
omega = [0.001, 0.0, 1.0]
[integration]
t_end = 100.0
dt = 0.5
"#;

#[test]
fn val_major_axis_with_excited_damper_decays_as_predicted() {
    let s = system(MAJOR_AXIS_DAMPER);
    let report = analyse(&s, &options(2, 1.0)).unwrap();
    assert_eq!(report.axes[0].kind, "major");
    let sp = report.axes[0].spectrum().unwrap();
    assert_eq!(sp.verdict, Verdict::AsymptoticallyStable);
    assert!(sp.linear_exact_difference.unwrap() < 1e-8);
    let nutation = sp
        .modes
        .iter()
        .find(|m| m.label == "nutation")
        .expect("a nutation mode");
    assert_eq!(
        nutation.eigenvalue.re, sp.max_re_per_s,
        "nutation decays slowest"
    );
    let predicted = sp.max_re_per_s;
    // Nutation amplitude: A² = I1(I3 − I1)ω1² + I2(I3 − I2)ω2², constant in the linearized
    // rigid motion about b3 (from Euler's equations), so ln A follows Re λ of the nutation.
    let i = s.tilde().mass.inertia.diagonal();
    let amplitude = |w: &sam::jet::Vec3| {
        (i[0] * (i[2] - i[0]) * w[0] * w[0] + i[1] * (i[2] - i[1]) * w[1] * w[1]).sqrt()
    };
    let t_end = 6.0 / predicted.abs();
    let traj = run_linear(&s, t_end, 0.5, 1e-11, 1e-14);
    let a: Vec<(f64, f64)> = traj
        .rows
        .iter()
        .map(|r| (r.t_s, amplitude(&r.omega)))
        .collect();
    let fitted = log_slope(&a, 0.5 / predicted.abs(), t_end);
    let rel = (fitted - predicted) / predicted;
    println!("major axis: predicted {predicted:.7e} 1/s, fitted {fitted:.7e} 1/s ({rel:+.2e})");
    assert!(
        rel.abs() < 0.01,
        "fitted decay {fitted:.7e} 1/s vs predicted {predicted:.7e} 1/s ({rel:.2e})"
    );
}

#[test]
fn val_damper_not_excited_at_linear_order_leaves_the_spin_critical() {
    // The paper's damper slides along b1; the nutation of a spin about b3 does not move it
    // at linear order. At 1 rad/s the spring beats the centrifugal pull, so nothing grows
    // either: the verdict must be critical, not "asymptotically stable".
    let s = system(sam::problems::NUTATION_DAMPER);
    let report = analyse(&s, &options(2, 1.0)).unwrap();
    let sp = report.axes[0].spectrum().unwrap();
    assert_eq!(sp.verdict, Verdict::Critical);
    assert_eq!(sp.efold_s(), None);
    let nutation: Vec<_> = sp.modes.iter().filter(|m| m.label == "nutation").collect();
    assert_eq!(nutation.len(), 2);
    assert!(nutation.iter().all(|m| m.eigenvalue.re.abs() < 1e-12));
    assert!(sp
        .modes
        .iter()
        .filter(|m| m.label == "x")
        .all(|m| m.eigenvalue.re < 0.0));
    // The text is folded at 80 columns; the fold may fall inside the phrase.
    let text = report
        .render()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(text.contains("linear theory is inconclusive"), "{text}");
}

#[test]
fn val_linear_and_exact_eigenvalues_agree() {
    let files = [
        sam::problems::NUTATION_DAMPER.to_string(),
        MAJOR_AXIS_DAMPER.to_string(),
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/two_dampers_and_panel.toml"
        ))
        .unwrap(),
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/hinged_panel.toml"
        ))
        .unwrap(),
    ];
    let mut analysed = 0;
    for text in &files {
        let s = system(text);
        for spin in [0.5, 1.0] {
            let report = analyse(
                &s,
                &Options {
                    axis: None,
                    spin_rad_s: Some(spin),
                },
            )
            .unwrap();
            for a in &report.axes {
                let Some(sp) = a.spectrum() else { continue };
                analysed += 1;
                let d = sp.linear_exact_difference.unwrap();
                assert!(d < 1e-8, "{}: b{} at {spin}: {d:e}", s.title(), a.axis + 1);
                assert!(sp.conservation_residual < 1e-12);
            }
        }
    }
    assert!(analysed >= 10, "only {analysed} spins analysed");
}

#[test]
fn val_constants_form_gives_the_same_spectrum() {
    let f = analyse(&system(sam::problems::NUTATION_DAMPER), &Options::default()).unwrap();
    let c = analyse(
        &system(sam::problems::NUTATION_DAMPER_CONSTANTS),
        &Options::default(),
    )
    .unwrap();
    assert!(!c.exact_available);
    for (a, b) in f.axes.iter().zip(&c.axes) {
        let (sa, sb) = (a.spectrum().unwrap(), b.spectrum().unwrap());
        assert_eq!(sa.verdict, sb.verdict);
        for (x, y) in sa.modes.iter().zip(&sb.modes) {
            assert!((x.eigenvalue - y.eigenvalue).norm() < 1e-9);
        }
    }
}

#[test]
fn val_chart_verdict_flips_where_runs_flip() {
    // The paper's damper slides along b1, across a spin about b3: the centrifugal pull on P
    // grows with Ω² until it beats the spring, and the spin about b3 turns from critical
    // (x damped, nutation not felt) to unstable (x runs away).
    use sam::stability::chart::{chart, Range};
    let raw: sam::input::RawSystem = toml::from_str(sam::problems::NUTATION_DAMPER).unwrap();
    let spin = Range::parse("spin=0.9..1.1:21").unwrap();
    let c = chart(&raw, "nutation_damper.toml", &[spin], Some(2), None).unwrap();
    let flip = c
        .points
        .windows(2)
        .position(|w| w[0].verdict != w[1].verdict)
        .expect("the verdict flips in 0.9..1.1 rad/s");
    let (below, above) = (&c.points[flip], &c.points[flip + 1]);
    assert_eq!(below.verdict, Some(Verdict::Critical));
    assert_eq!(above.verdict, Some(Verdict::Unstable));
    assert!(c.points[flip + 1..]
        .iter()
        .all(|p| p.verdict == Some(Verdict::Unstable)));
    // Runs at the two grid values either side: ω(0) = Ω b3, x(0) = 1 mm.
    let x_late = |omega: f64| {
        let changes = [
            ("omega1".to_string(), 0.0),
            ("omega2".to_string(), 0.0),
            ("omega3".to_string(), omega),
            ("x".to_string(), 1e-3),
        ];
        let changed = sam::overrides::apply_all(&raw, "f.toml", &changes).unwrap();
        let s = sam::model::System::from_raw(&changed, "f.toml").unwrap();
        [
            run_linear(&s, 1000.0, 1.0, 1e-10, 1e-13),
            run_exact(&s, 1000.0, 1.0, 1e-10, 1e-13),
        ]
        .map(|t| {
            t.rows[900..]
                .iter()
                .map(|r| r.q[0].abs())
                .fold(0.0, f64::max)
                / 1e-3
        })
    };
    let (w_below, w_above) = (below.values[0], above.values[0]);
    let (decay, growth) = (x_late(w_below), x_late(w_above));
    println!("x(900..1000 s)/x(0): {decay:?} at {w_below} rad/s, {growth:?} at {w_above} rad/s");
    assert!(
        decay.iter().all(|&r| r < 0.1),
        "x decays below the flip: {decay:?}"
    );
    assert!(
        growth.iter().all(|&r| r > 10.0),
        "x grows above the flip: {growth:?}"
    );
}

/// A particle on the b2 axis at c = 0.5 m from W*, sliding along b2 (radially), with a
/// spring preloaded by F: a spin about b1 or b3 pulls it out with m_r Ω² c (m_r the reduced
/// mass), which (23) requires the preload F to balance: only at Ω² = F / (m_r c).
fn radial_damper(preload_n: f64) -> String {
    format!(
        r#"
title = "Radial damper"
form = "functions"
[parameters]
m_W = 1000.0
m_P = 10.0
F = {preload_n}
[[coordinates]]
name = "y"
dissipation = "-20*y_dot"
[[bodies]]
name = "W"
mass = "m_W"
position = [0, 0, 0]
inertia = [400, 300, 200]
[[bodies]]
name = "P"
mass = "m_P"
position = [0, "0.5 + y", 0]
[forces]
potential = "40*y^2/2 + F*y"
[initial]
omega = [1.0, 0.0, 0.0]
[integration]
t_end = 10.0
dt = 1.0
"#
    )
}

#[test]
fn val_no_simple_spin_where_23_fails_and_the_rate_where_it_holds() {
    let m_r: f64 = 1000.0 * 10.0 / 1010.0;
    let omega_23 = (5.0 / (m_r * 0.5)).sqrt(); // (23): ½Ω²·2 m_r c = F
    let s = system(&radial_damper(5.0));
    let report = analyse(&s, &options(0, 1.0)).unwrap();
    match &report.axes[0].outcome {
        sam::stability::Outcome::NoSpin { reason } => {
            assert!(reason.contains("no simple spin about b1"), "{reason}");
            assert!(reason.contains("for `y`"), "{reason}");
            assert!(
                reason.contains(&format!("holds at Ω = {omega_23:.7}")),
                "{reason}"
            );
        }
        other => panic!("expected no spin, found {other:?}"),
    }
    let at = analyse(&s, &options(0, omega_23)).unwrap();
    assert!(at.axes[0].spectrum().is_some(), "(23) holds at {omega_23}");
    // About b2 the particle moves along the spin axis: no centrifugal pull, but the preload
    // is unbalanced at every rate.
    let b2 = analyse(&system(&radial_damper(0.0)), &options(1, 1.0)).unwrap();
    assert!(b2.axes[0].spectrum().is_some());
}

/// A point whose changed file fails its checks is named once, with the point: the CLI
/// printed the failed check twice (it was both the message and the error's source), and
/// the file's name three times (reviewer's R10).
#[test]
fn err_chart_point_failure_names_the_check_once() {
    use sam::stability::chart::{chart, parse_raw, Range};
    let raw = parse_raw(sam::problems::NUTATION_DAMPER, "nutation_damper.toml").unwrap();
    let m_p = Range::parse("m_P=-1..10:5").unwrap();
    let err = chart(&raw, "nutation_damper.toml", &[m_p], Some(0), None).unwrap_err();
    assert!(std::error::Error::source(&err).is_none());
    let text = err.to_string();
    assert_eq!(
        text,
        "nutation_damper.toml: field `bodies[2] (P).mass`: must be positive, found -1 \
         (at the chart's point m_P = -1)"
    );
}

/// `--spin` beside `--vary spin=…` was ignored at every point without a word (R11); the
/// refusal says what to do, not what sam once did.
#[test]
fn err_chart_spin_given_twice_is_refused() {
    use sam::stability::chart::{chart, parse_raw, Range};
    let raw = parse_raw(sam::problems::NUTATION_DAMPER, "nutation_damper.toml").unwrap();
    let spin = Range::parse("spin=0.1..1:5").unwrap();
    let err = chart(&raw, "nutation_damper.toml", &[spin], Some(0), Some(2.0)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "--spin and --vary spin=… both set the spin rate Ω: give one (drop --spin to chart \
         over the range of spin, or drop spin from --vary to analyse at the one rate of --spin)"
    );
}

/// The paper's damper at Ω = 1e10 rad/s: the nutation about b1 grows at +0.19483 1/s, the
/// rate it has at 1e5 rad/s (it tends to a limit as the spin grows) and the exact model's,
/// against |λ| = 5.5e9 1/s. The zero tolerance was 1e-9 |λ| = 5.5 1/s, and this growth,
/// computed to 9 digits, was called "critical" (reviewer's R5).
#[test]
fn regress_fast_spin_growth_is_not_called_zero() {
    let sys = system(sam::problems::NUTATION_DAMPER);
    let at = |spin: f64| {
        let r = analyse(&sys, &options(0, spin)).unwrap();
        r.axes[0].spectrum().unwrap().clone()
    };
    let (fast, slower) = (at(1e10), at(1e5));
    assert_eq!(fast.verdict, Verdict::Unstable);
    assert!(
        (fast.max_re_per_s - 0.19483).abs() < 1e-5,
        "{}",
        fast.max_re_per_s
    );
    assert!((fast.max_re_per_s - slower.max_re_per_s).abs() < 1e-8);
    let exact_re = fast.exact.as_ref().unwrap()[0].re;
    assert!((fast.max_re_per_s - exact_re).abs() < 1e-8, "{exact_re}");
    // The tolerance is the shift-invert bound, far below the growth.
    assert!(
        fast.zero_tolerance_per_s < 1e-3,
        "{}",
        fast.zero_tolerance_per_s
    );
    let text = analyse(&sys, &options(0, 1e10)).unwrap().render();
    assert!(text.contains("Ω = 1e10 rad/s"), "{text}");
}

/// The paper's example keeps its verdicts: b1 and b2 unstable (the energy sink), b3 unstable
/// at |ω(0)| (the centrifugal pull just beats the spring) and critical at 1 rad/s.
#[test]
fn val_paper_example_verdicts_are_unchanged_by_the_tolerance() {
    let sys = system(sam::problems::NUTATION_DAMPER);
    let r = analyse(&sys, &Options::default()).unwrap();
    let verdicts: Vec<Verdict> = r
        .axes
        .iter()
        .map(|a| a.spectrum().unwrap().verdict)
        .collect();
    assert_eq!(verdicts, vec![Verdict::Unstable; 3]);
    let b3 = r.axes[2].spectrum().unwrap();
    assert!(
        (b3.max_re_per_s - 2.2524e-8).abs() < 1e-11,
        "{}",
        b3.max_re_per_s
    );
    let at_1 = analyse(&sys, &options(2, 1.0)).unwrap();
    assert_eq!(at_1.axes[0].spectrum().unwrap().verdict, Verdict::Critical);
}

/// A slow spin whose real part is resolved is judged by it, and one whose real part is
/// below its bound is critical; Ω is printed in powers of ten, not `0.0000000` (R5).
#[test]
fn val_slow_spin_real_part_is_judged_by_its_bound() {
    let sys = system(sam::problems::NUTATION_DAMPER);
    let r = analyse(&sys, &options(0, 1e-3)).unwrap();
    let sp = r.axes[0].spectrum().unwrap();
    assert_eq!(sp.verdict, Verdict::Unstable);
    // The exact model, another code path, agrees with the growth to 1e-6 of it.
    let exact_re = sp.exact.as_ref().unwrap()[0].re;
    assert!(
        (sp.max_re_per_s - exact_re).abs() < 1e-6 * exact_re,
        "{exact_re}"
    );
    let r = analyse(&sys, &options(0, 1e-8)).unwrap();
    assert_eq!(r.axes[0].spectrum().unwrap().verdict, Verdict::Critical);
    assert!(r.render().contains("Ω = 1e-8 rad/s"), "{}", r.render());
}

/// Spin rates double precision cannot analyse are refused, naming the rate as written and
/// the range or what to do (R5): at 1e-300 the verdict was "critical (|Re λ| < 1.3e286)".
#[test]
fn err_spin_rates_beyond_double_precision_are_refused() {
    let sys = system(sam::problems::NUTATION_DAMPER);
    let refused = |spin: f64| analyse(&sys, &options(0, spin)).unwrap_err().to_string();
    for tiny in [1e-300, 5e-324, 1e-160] {
        let e = refused(tiny);
        assert!(
            e.contains(&format!(
                "the spin rate {} rad/s",
                sam::units::written(tiny)
            )) && e.contains(
                "below the smallest normal number; give a rate from 1.5e-154 to 1.3e154 rad/s"
            ),
            "{e}"
        );
    }
    let e = refused(1e160);
    assert!(e.contains("above the largest number"), "{e}");
    let e = refused(1e16);
    assert!(
        e.contains("the spin rate 1e16 rad/s")
            && e.contains(
                "more than 1/ε = 4.5e15 times the model's fastest internal rate (2.069 1/s"
            )
            && e.contains("give a rate below 9.3e15 rad/s"),
        "{e}"
    );
    for slow in [1e-20, 1e-150] {
        let e = refused(slow);
        assert!(
            e.contains(&format!("at Ω = {} rad/s", sam::units::written(slow)))
                && e.contains("the modes of the spin about b1 span |λ| from")
                && e.contains("more than double precision resolves")
                && e.contains("the fastest is about 2.069 1/s"),
            "{e}"
        );
    }
}

#[test]
fn val_every_axis_keeps_its_verdict_beside_an_axis_without_one() {
    // `sam stability examples/large_boom.toml` (every axis) failed after a minute because
    // the intermediate axis b2's modes span more than double precision resolves at 0.5 rad/s,
    // losing b1's and b3's verdicts. Now that axis says "no verdict" and the others keep
    // theirs; asked for that axis alone, the analysis still fails with the error.
    let sys = system(sam::problems::NUTATION_DAMPER);
    let every = Options {
        axis: None,
        spin_rad_s: Some(1e-20),
    };
    let report = analyse(&sys, &every).expect("every axis is reported");
    assert_eq!(report.axes.len(), 3);
    let unresolved: Vec<&str> = report
        .axes
        .iter()
        .filter_map(|a| match &a.outcome {
            sam::stability::Outcome::Unresolved { reason } => Some(reason.as_str()),
            _ => None,
        })
        .collect();
    assert!(!unresolved.is_empty(), "{}", report.render());
    for reason in &unresolved {
        assert!(
            reason.starts_with("no verdict: the modes of the spin about b")
                && reason.contains("more than double precision resolves")
                && reason.contains("the fastest is about 2.069 1/s"),
            "{reason}"
        );
    }
    let text = report.render();
    assert!(
        text.contains("no verdict: the modes of the spin about b1"),
        "{text}"
    );
    assert!(
        report.verdict_lines().contains("b1 (minor): no verdict"),
        "{}",
        report.verdict_lines()
    );
    assert!(analyse(&sys, &options(0, 1e-20)).is_err());
}
