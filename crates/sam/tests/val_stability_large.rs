//! Validation of `sam stability` beyond the old n ≤ 400 limit: the shift-invert faer path
//! against nalgebra's dense eigenvalues of the same reduced Jacobian (the path it replaced),
//! and the verdict on the 500-element boom (examples/large_boom.toml, n = 1000)
//! against energy-sink theory and a coarse boom's lowest modes.
//!
//! References: the reduced Jacobian's eigenvalues by nalgebra's `complex_eigenvalues` (an
//! independent eigensolver, unshifted and unbalanced); Euler's rigid-body nutation
//! frequency Ω √((I1 − I2)(I1 − I3)/(I2 I3)) for a spin about b1.

mod common;

use common::{example, system};
use nalgebra::Complex;
use sam::model::System;
use sam::stability::{analyse, reduced_jacobian, Options, Verdict};

fn about(axis: usize) -> Options {
    Options {
        axis: Some(axis),
        spin_rad_s: None,
    }
}

/// Every nalgebra eigenvalue of the reduced Jacobian J has a new eigenvalue within
/// `1e-9 max(|λ|, Ω) + 1000 ε |J|_F`: the old path's own zero tolerance plus its own
/// accuracy (an unshifted, unbalanced solver finds λ to about ε |J|; on a 50-element boom
/// |J|_F is near 1.3e8 and nalgebra's fastest modes are off by 1.4e-5 1/s, 500 ε |J|_F).
/// Returns the largest distance found,
/// relative to that tolerance.
fn agree_with_nalgebra(s: &System, axis: usize, omega: f64, new: &[Complex<f64>]) -> f64 {
    let j = reduced_jacobian(s, axis, omega);
    let reference = j.clone().complex_eigenvalues();
    assert_eq!(reference.len(), new.len());
    let scale = reference.iter().map(|l| l.norm()).fold(omega, f64::max);
    let tol = 1e-9 * scale + 1000.0 * f64::EPSILON * j.norm();
    let mut worst: f64 = 0.0;
    for r in reference.iter() {
        let d = new
            .iter()
            .map(|l| (l - r).norm())
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d / tol);
    }
    assert!(
        worst < 1.0,
        "{}: b{}: {worst:e} of the tolerance {tol:e}",
        s.title(),
        axis + 1
    );
    worst
}

fn boom(elements: usize) -> System {
    system(&sam::problems::boom(
        elements,
        "lumped",
        "damping_ratio = 0.01",
        1.0,
        0.1,
    ))
}

#[test]
fn val_shift_invert_eigenvalues_equal_nalgebras_on_every_example_and_a_lumped_boom() {
    let mut compared = 0;
    for name in [
        "nutation_damper.toml",
        "nutation_damper_constants.toml",
        "hinged_panel.toml",
        "spinning_booms.toml",
        "spinning_booms_modal.toml",
        "two_dampers_and_panel.toml",
    ] {
        let s = system(&example(name));
        let report = analyse(&s, &Options::default()).unwrap();
        for a in &report.axes {
            let Some(sp) = a.spectrum() else { continue };
            let new: Vec<Complex<f64>> = sp.modes.iter().map(|m| m.eigenvalue).collect();
            agree_with_nalgebra(&s, a.axis, report.spin_rad_s, &new);
            compared += 1;
        }
    }
    assert!(compared >= 12, "only {compared} spins compared");
    // A lumped boom of 30 elements (n = 60, 122 eigenvalues), about its major axis b1 (the
    // exact model is linearized beside it up to n = 400, at a cost growing like n⁴: this
    // size keeps the test short).
    let s = boom(30);
    let report = analyse(&s, &about(0)).unwrap();
    let sp = report.axes[0].spectrum().unwrap();
    let new: Vec<Complex<f64>> = sp.modes.iter().map(|m| m.eigenvalue).collect();
    agree_with_nalgebra(&s, 0, report.spin_rad_s, &new);
}

/// The spin about b1 of examples/large_boom.toml. b1 is the axis of maximum inertia
/// (hub 3000 kg m² plus the boom's ∫ρA (R0 + s)² ds ≈ 826 kg m², against 1500 and about
/// 2826 about b2 and b3). For a given |H| the kinetic energy H²/(2I) is least for a spin
/// about the major axis; the boom's modal damping dissipates energy while |H| is conserved,
/// so a nutation drains towards that spin (the energy-sink rule), and every boom mode is
/// damped (1 % of critical) and stiffened, not softened, by the spin (the boom lies in the
/// spin plane, radial, so the centrifugal load tensions it). So every mode decays: the
/// spin is asymptotically stable, the slowest mode being the nutation, at nearly the
/// rigid body's frequency Ω √((I1 − I2)(I1 − I3)/(I2 I3)) (the boom's flexibility lowers it
/// a little) and with a small decay rate, the damper being weakly excited by it. A
/// 50-element boom, analysed by the same path and whose spectrum nalgebra's dense solver
/// also gives, has the same slowest mode to 0.2 %: its lowest modes are converged in the
/// mesh. The old global tolerance 1e-9 max|λ| (5e-4 1/s at this mesh) would have called
/// the decay rate, about 5e-6 1/s, zero (critical): the per-mode tolerance resolves it.
#[test]
fn val_large_boom_major_axis_spin_is_asymptotically_stable_as_the_energy_sink_rule_says() {
    let s = system(&example("large_boom.toml"));
    assert_eq!(s.n(), 1000);
    let report = analyse(&s, &about(0)).unwrap();
    let a = &report.axes[0];
    assert_eq!(a.kind, "major");
    let sp = a.spectrum().unwrap();
    assert_eq!(sp.modes.len(), 2 * 1000 + 2);
    assert_eq!(sp.verdict, Verdict::AsymptoticallyStable);
    assert!(sp.max_re_per_s < 0.0 && sp.max_re_per_s < -sp.zero_tolerance_per_s);
    let slowest = sp.modes[0].eigenvalue;
    let i = s.tilde().mass.inertia.diagonal();
    let omega = report.spin_rad_s;
    let rigid = omega * ((i[0] - i[1]) * (i[0] - i[2]) / (i[1] * i[2])).sqrt(); // Euler
    let w = slowest.im.abs();
    assert!(
        w < rigid && w > 0.98 * rigid,
        "nutation {w} vs rigid {rigid}"
    );
    assert!(
        slowest.re < 0.0 && slowest.re > -1e-3,
        "decay {}",
        slowest.re
    );

    // The 50-element boom: nalgebra's eigenvalues (the dense path) agree with the new path,
    // and its slowest mode with the 500-element one.
    let coarse = boom(50);
    let rc = analyse(&coarse, &about(0)).unwrap();
    let spc = rc.axes[0].spectrum().unwrap();
    assert_eq!(spc.verdict, Verdict::AsymptoticallyStable);
    let new: Vec<Complex<f64>> = spc.modes.iter().map(|m| m.eigenvalue).collect();
    agree_with_nalgebra(&coarse, 0, rc.spin_rad_s, &new);
    let c = spc.modes[0].eigenvalue;
    assert!(
        ((c.re - slowest.re) / slowest.re).abs() < 2e-3,
        "{c} vs {slowest}"
    );
    assert!(((c.im.abs() - w) / w).abs() < 2e-3, "{c} vs {slowest}");
    // The energy-sink rule's other half on a 20-element boom: about the minor axis b2,
    // unstable.
    let minor = analyse(&boom(20), &about(1)).unwrap();
    assert_eq!(minor.axes[0].kind, "minor");
    let spm = minor.axes[0].spectrum().unwrap();
    assert_eq!(spm.verdict, Verdict::Unstable);
}

/// Two opposite booms of 251 elements each (n = 1004; one appendage takes at most 500).
/// Two 251-element booms: n = 1004, one boom beyond `large_boom`'s 1000.
fn two_booms_text() -> String {
    let one = sam::problems::boom(251, "lumped", "damping_ratio = 0.01", 1.0, 0.1);
    let (head, tail) = one
        .split_once("[initial]")
        .expect("boom text has [initial]");
    let start = head
        .find("[[appendages]]")
        .expect("boom text has an appendage");
    let other = head[start..]
        .replace("name = \"boom\"", "name = \"boom2\"")
        .replace("root = [0, 0.8, 0]", "root = [0, -0.8, 0]")
        .replace("direction = [0, 1, 0]", "direction = [0, -1, 0]");
    format!("{head}{other}[initial]{tail}")
}

#[test]
fn err_stability_beyond_max_n_is_refused_naming_the_file_and_the_limit() {
    // Since the cap on the total n (sam::model::MAX_COORDINATES = 1000, ≤ MAX_N by a
    // compile-time assertion), such a model is refused when the file is read, by counting
    // its appendages' coordinates: stability never builds a model it would refuse.
    let e = System::from_toml_str(&two_booms_text(), "test.toml").unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("test.toml: field `appendages[2] (boom2).elements`")
            && text.contains("n = 1004")
            && text.contains(&sam::model::MAX_COORDINATES.to_string()),
        "{text}"
    );
}
