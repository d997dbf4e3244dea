//! Validation of beam appendages against independent results: analytic Euler–Bernoulli
//! cantilever frequencies and static deflection, and the published rotating-cantilever
//! table (centrifugal stiffening).

mod common;

use nalgebra::DMatrix;
use sam::beam::{frequency_errors, MassModel, CANTILEVER_BETA_L};
use sam::engine::Engine;
use sam::linear::LinearModel;
use sam::model::System;

/// A hub with one beam along +b1 from O, spinning about b3 at `omega_rad_s`.
fn hub_with_beam(hub: f64, extra: &str, omega_rad_s: f64) -> String {
    common::hub_with_beam(
        hub,
        [hub, hub, hub],
        [0.0, 0.0, 0.0],
        &format!("bending = [[0, 1, 0], [0, 0, 1]]\n{extra}"),
        [0.0, 0.0, omega_rad_s],
    )
}

#[test]
fn val_cantilever_frequencies_converge_to_euler_bernoulli() {
    // Analytic: ω_n = (β_n L)² √(EI/(ρA L⁴)), β_n L the roots of cos βL cosh βL = −1
    // (e.g. Blevins, Formulas for Natural Frequency and Mode Shape, 1979, Table 8-1).
    let consistent = frequency_errors(20, MassModel::Consistent, 3);
    let lumped = frequency_errors(20, MassModel::Lumped, 3);
    // Measured: consistent +5.4e-8, +2.1e-6, +1.6e-5; lumped −0.115 %, −0.397 %, −0.650 %.
    for (k, e) in consistent.iter().enumerate() {
        assert!(e.abs() < 1e-3, "consistent mode {}: error {e:e}", k + 1);
        assert!(
            *e > 0.0,
            "consistent mass gives upper bounds (Rayleigh–Ritz)"
        );
    }
    for (k, (e, bound)) in lumped.iter().zip([0.0012, 0.0041, 0.0066]).enumerate() {
        assert!(
            *e < 0.0 && e.abs() < bound,
            "lumped mode {}: error {e:e}",
            k + 1
        );
    }
    // Through the input: the check's cantilever frequencies of a real appendage.
    let sys = common::system(&hub_with_beam(1e3, "elements = 20", 0.0));
    let a = &sys.appendages()[0];
    let scale = |ei: f64| (ei / (1.5 * 2.0_f64.powi(4))).sqrt();
    let w: Vec<f64> = a
        .cantilever_modes
        .iter()
        .filter(|m| m.plane == 1)
        .map(|m| m.omega_rad_s)
        .collect();
    for k in 0..3 {
        let exact = CANTILEVER_BETA_L[k].powi(2) * scale(20.0);
        assert!(
            (w[k] / exact - 1.0).abs() < 1e-3,
            "mode {} {} vs {exact}",
            k + 1,
            w[k]
        );
    }
}

/// The analytic static deflection under a tip load P, v = P s²(3L − s)/(6EI), is a cubic:
/// Hermite elements hold it exactly. At that q the potential must be the strain energy
/// P²L³/(6EI) and its gradient must be the load (P at the tip, zero elsewhere): the
/// potential's minimum under the load, i.e. the tip deflection P L³/(3 EI).
#[test]
fn val_static_tip_deflection_is_pl3_over_3ei() {
    let (l, ei, p): (f64, f64, f64) = (2.0, 20.0, 3.0);
    let sys = common::system(&hub_with_beam(1e3, "elements = 8", 0.0));
    let n = sys.n();
    let mut q = vec![0.0; n];
    for (r, name) in sys.coordinates().iter().enumerate() {
        let (kind, node) = name.trim_start_matches("b_").split_at(
            name.trim_start_matches("b_")
                .find(|c: char| c.is_ascii_digit())
                .unwrap(),
        );
        let s = l * node.parse::<f64>().unwrap() / 8.0;
        q[r] = match kind {
            "w" => p * s * s * (3.0 * l - s) / (6.0 * ei),
            "dw" => p * s * (2.0 * l - s) / (2.0 * ei),
            _ => 0.0,
        };
    }
    let (v_u, _) = sys.forces().generalized(&q, &vec![0.0; n]);
    let energy = sys.forces().potential_j(&q, &vec![0.0; n]);
    let expected = p * p * l.powi(3) / (6.0 * ei);
    assert!(
        (energy / expected - 1.0).abs() < 1e-12,
        "V = {energy} J, expected {expected} J"
    );
    for (r, name) in sys.coordinates().iter().enumerate() {
        let load = if name == "b_w8" { p } else { 0.0 };
        assert!(
            (v_u[r] - load).abs() < 1e-9 * p,
            "{name}: V_,u = {}",
            v_u[r]
        );
    }
    let tip = q[sys.coordinates().iter().position(|c| c == "b_w8").unwrap()];
    assert!((tip - p * l.powi(3) / (3.0 * ei)).abs() < 1e-12);
    // And the other way round: solving Ṽ_,rs q = P e_tip gives the same tip deflection.
    let k = &sys.tilde().forces.v_rs;
    let tip_index = sys.coordinates().iter().position(|c| c == "b_w8").unwrap();
    let mut f = nalgebra::DVector::zeros(n);
    f[tip_index] = p;
    let x = k.clone().cholesky().expect("K positive definite").solve(&f);
    assert!((x[tip_index] / (p * l.powi(3) / (3.0 * ei)) - 1.0).abs() < 1e-10);
}

/// ∂(q̈)/∂(q, q̇) of the linear engine about the steady spin, restricted to `coords`, by
/// central differences (exact up to rounding: the engine is linear in q and q̇ at fixed
/// attitude), and its eigenvalues' imaginary parts, ascending and positive.
fn frequencies(system: &System, coords: &[usize]) -> Vec<f64> {
    let engine = LinearModel::new(system);
    let n = system.n();
    let m = coords.len();
    let y0 = engine.initial_state();
    let mut jac = DMatrix::zeros(2 * m, 2 * m);
    let h = 1e-6;
    for (a, &c) in coords.iter().enumerate() {
        for (block, slot) in [(0, 4 + c), (m, 4 + n + c)] {
            let mut yp = y0.clone();
            let mut ym = y0.clone();
            yp[slot] += h;
            ym[slot] -= h;
            let mut dp = vec![0.0; y0.len()];
            let mut dm = vec![0.0; y0.len()];
            engine.rhs(&yp, &mut dp);
            engine.rhs(&ym, &mut dm);
            for (b, &r) in coords.iter().enumerate() {
                jac[(b, block + a)] = (dp[4 + r] - dm[4 + r]) / (2.0 * h);
                jac[(m + b, block + a)] = (dp[4 + n + r] - dm[4 + n + r]) / (2.0 * h);
            }
        }
    }
    let mut w: Vec<f64> = jac
        .complex_eigenvalues()
        .iter()
        .map(|z| z.im)
        .filter(|x| *x > 0.0)
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

/// Flapwise (out-of-plane) frequencies of a cantilever on a hub of zero radius spinning at
/// Ω about an axis normal to the beam, ω √(ρA L⁴/EI) against λ = Ω √(ρA L⁴/EI):
/// Wright, Smith, Thompson & Worley, "Vibration modes of centrifugally stiffened beams",
/// J. Appl. Mech. 49 (1982) 197–202, Table 1 (r = 0); the same values in Hodges &
/// Rutkowski, AIAA J. 19 (1981) 1459–1466, and Yoo & Shin, J. Sound Vib. 212 (1998).
const WRIGHT_1982: [(f64, f64, f64); 6] = [
    (0.0, 3.5160, 22.0345),
    (1.0, 3.6816, 22.1810),
    (2.0, 4.1373, 22.6149),
    (3.0, 4.7973, 23.3203),
    (4.0, 5.5850, 24.2734),
    (5.0, 6.4495, 25.4461),
];

#[test]
fn val_centrifugal_stiffening_matches_rotating_cantilever_table() {
    // ρA = 1.5 kg/m, L = 2 m, EI (flapwise, along b3 = the spin axis) = 20 N m².
    let scale = (20.0_f64 / (1.5 * 16.0)).sqrt(); // √(EI/(ρA L⁴)), 1/s
    let mut worst: f64 = 0.0;
    for (lambda, w1, w2) in WRIGHT_1982 {
        // A hub of 10⁹ kg m²: the spin is prescribed to 1e-8.
        let sys = common::system(&hub_with_beam(1e9, "elements = 20", lambda * scale));
        let flap: Vec<usize> = (0..sys.n())
            .filter(|&r| sys.coordinates()[r].contains('w'))
            .collect();
        let w = frequencies(&sys, &flap);
        for (got, want) in [(w[0] / scale, w1), (w[1] / scale, w2)] {
            let e = got / want - 1.0;
            worst = worst.max(e.abs());
            assert!(
                e.abs() < 0.01,
                "λ = {lambda}: {got:.4} vs {want:.4} (table)"
            );
        }
    }
    // Measured (20 consistent elements): 3.51602, 22.03454; 3.68165, 22.18106; 4.13732,
    // 22.61497; 4.79728, 23.32031; 5.58500, 24.27339; 6.44955, 25.44612: the worst relative
    // difference is 1.3e-5, at the table's rounding.
    assert!(worst < 5e-5, "worst {worst:e}");
}
