//! Tests of the structured factor: the banded LU against dense algebra, the whole factor on
//! the Newton matrix of a generated nodal boom (`crate::problems::boom`), and whole implicit
//! runs of that boom with the structured and the dense path side by side.

use super::{contraction, StructuredLu};
use crate::engine::Engine;
use crate::integrate::band_lu::BandLu;
use crate::integrate::bdf::{drive_with, Implicit};
use crate::integrate::{Control, Flow, Integration, Method};
use crate::linear::LinearModel;
use crate::model::System;
use faer::Mat;

/// A banded matrix whose small diagonal forces row interchanges: the banded LU's solves and
/// transposed solves give back the right-hand side to round-off.
#[test]
fn band_lu_solves_with_pivoting() {
    let (m, b) = (40, 3);
    let entry = |r: usize, s: usize| {
        if r.abs_diff(s) > b {
            0.0
        } else if r == s {
            1e-3 * (r as f64 + 1.0).sin()
        } else {
            ((r * 5 + s * 11) as f64 * 0.37).cos()
        }
    };
    let lu = BandLu::new(m, b, entry).expect("non-singular");
    assert!((0..m).any(|k| lu.pivot[k] != k), "no interchange tested");
    let rhs: Vec<f64> = (0..m).map(|i| (i as f64 * 0.3).sin() + 0.5).collect();
    for transpose in [false, true] {
        let mut x = rhs.clone();
        if transpose {
            lu.solve_transpose(&mut x);
        } else {
            lu.solve(&mut x);
        }
        for (i, &bi) in rhs.iter().enumerate() {
            let ax: f64 = (0..m)
                .map(|j| if transpose { entry(j, i) } else { entry(i, j) } * x[j])
                .sum();
            assert!(
                (ax - bi).abs() < 1e-10,
                "row {i} ({transpose}): {ax} vs {bi}"
            );
        }
    }
}

/// The lumped boom of `examples/large_boom.toml` cut into `elements` elements, with 1 %
/// modal damping, over `t_end_s`.
fn boom(elements: usize, t_end_s: f64) -> LinearModel {
    let text = crate::problems::boom(elements, "lumped", "damping_ratio = 0.01", t_end_s, 0.1);
    LinearModel::new(&System::from_toml_str(&text, "boom.toml").expect("valid boom"))
}

/// The reduced Newton matrix Ã = A_KK + c A_KE S and the coupling A_KE of A = I − cJ at a
/// deflected, moving state (the module documentation of [`super::super::newton`]).
fn reduced(engine: &LinearModel, c: f64) -> (Mat<f64>, Mat<f64>, Vec<usize>) {
    let mut y = engine.initial_state();
    let n = (y.len() - 4) / 2;
    for r in 0..n {
        y[4 + r] = 1e-3 * (r as f64).sin();
        y[4 + n + r] = 1e-3 * (r as f64).cos();
    }
    let dim = y.len();
    let mut j = Mat::<f64>::zeros(dim, dim);
    let (mut v, mut jv) = (vec![0.0; dim], vec![0.0; dim]);
    for col in 0..dim {
        v.fill(0.0);
        v[col] = 1.0;
        engine.jacobian_times(&y, &v, &mut jv);
        for (row, x) in jv.iter().enumerate() {
            j[(row, col)] = *x;
        }
    }
    let a = |r: usize, s: usize| f64::from(u8::from(r == s)) - c * j[(r, s)];
    let kept: Vec<usize> = (0..4).chain(4 + n..dim).collect();
    let m = kept.len();
    let coupling = Mat::from_fn(m, n, |r, e| a(kept[r], 4 + e));
    let red = Mat::from_fn(m, m, |r, s| {
        a(kept[r], kept[s])
            + if s >= 4 {
                c * coupling[(r, s - 4)]
            } else {
                0.0
            }
    });
    (red, coupling, (4..4 + n).collect())
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// On the Newton matrix of a 110-element boom (m = 224) at the c = hγ of large_boom's steps
/// and ten times larger: the structured path is taken, ρ(I − P⁻¹Ã) < 1e-3 (Newton's
/// contraction from the approximation) and ‖P⁻¹Ã x − x‖ < 1e-3 ‖x‖ for probe vectors; the
/// transposed solve is the adjoint of the forward one; the compressed coupling applies A_KE
/// to 1e-3 relative and A_KEᵀ as its adjoint.
#[test]
fn val_structured_factor_solves_a_boom_newton_matrix() {
    let engine = boom(110, 1.0);
    for c in [0.012, 0.12] {
        let (red, coupling, partner) = reduced(&engine, c);
        let m = red.nrows();
        let s = StructuredLu::try_new(red.as_ref(), coupling.as_ref(), &partner)
            .expect("the structured path is taken");
        let (b, k, kc) = s.shape();
        assert!(b <= super::MAX_BAND && k <= m / 8, "band {b}, rank {k}");
        assert!(kc.is_some(), "the coupling is compressed");
        let rho = contraction(red.as_ref(), &|x| s.solve(x, false));
        assert!(rho < 1e-3, "c {c}: ρ(I − P⁻¹Ã) = {rho:e}");
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        for probe in 0..4 {
            let x: Vec<f64> = (0..m)
                .map(|i| ((i * (probe + 3)) as f64 * 0.71).sin())
                .collect();
            let mut y: Vec<f64> = (0..m)
                .map(|i| (0..m).map(|j| red[(i, j)] * x[j]).sum())
                .collect();
            s.solve(&mut y, false);
            let err: Vec<f64> = y.iter().zip(&x).map(|(a, b)| a - b).collect();
            let rel = norm(&err) / norm(&x);
            assert!(rel < 1e-3, "c {c}: ‖P⁻¹Ãx − x‖/‖x‖ = {rel:e}");
            // The transposed solve is the forward one's adjoint: ⟨P⁻ᵀz, x⟩ = ⟨z, P⁻¹x⟩.
            let z: Vec<f64> = (0..m).map(|i| (i as f64 * 0.37 + 1.0).cos()).collect();
            let (mut pz, mut px) = (z.clone(), x.clone());
            s.solve(&mut pz, true);
            s.solve(&mut px, false);
            let (lhs, rhs) = (dot(&pz, &x), dot(&z, &px));
            assert!(
                (lhs - rhs).abs() <= 1e-10 * norm(&pz) * norm(&x),
                "{lhs} vs {rhs}"
            );
            // The coupling: A_KE x_E to 1e-3 relative, its transpose the adjoint.
            let xe: Vec<f64> = (0..partner.len())
                .map(|i| ((i * (probe + 2)) as f64 * 0.53).cos())
                .collect();
            let exact: Vec<f64> = (0..m)
                .map(|r| (0..xe.len()).map(|e| coupling[(r, e)] * xe[e]).sum())
                .collect();
            let mut t = vec![0.0; m];
            s.subtract_coupling(&xe, &mut t);
            let err: Vec<f64> = t.iter().zip(&exact).map(|(a, b)| a + b).collect();
            assert!(
                norm(&err) <= 1e-3 * norm(&exact),
                "coupling {:e}",
                norm(&err)
            );
            let got = s.coupling_transpose(&z);
            let (lhs, rhs) = (dot(&got, &xe), -dot(&z, &t));
            assert!(
                (lhs - rhs).abs() <= 1e-10 * norm(&got) * norm(&xe),
                "{lhs} vs {rhs}"
            );
        }
    }
}

/// Whole Kvaerno5 runs of a 100-element boom (n = 200) over 10 s with the structured and
/// the dense Newton solve: α agrees to the asked tolerance (10 rtol max|α|, the contract of
/// `val_bdf`), and the structured path costs about the same steps and Newton iterations.
#[test]
fn val_structured_and_dense_runs_agree() {
    let engine = boom(100, 10.0);
    let settings = Integration {
        t_end_s: 10.0,
        dt_s: 0.1,
        rtol: 1e-6,
        atol: 1e-8,
        method: Method::Kvaerno5,
    };
    let run = |dense: bool| {
        let mut alpha = Vec::new();
        let mut progress = |_t: f64| {};
        let mut control = Control::new(&mut progress);
        let stats = drive_with(
            &engine,
            &settings,
            &mut control,
            &mut |_, t, y| {
                alpha.push(engine.observe(t, y).alpha_deg);
                Ok(Flow::Continue)
            },
            Implicit::Kvaerno5,
            dense,
        )
        .expect("integrates");
        (alpha, stats)
    };
    let (structured, s) = run(false);
    let (dense, d) = run(true);
    eprintln!("structured: {s:?}\ndense: {d:?}");
    let max_alpha = dense.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let diff = structured
        .iter()
        .zip(&dense)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff <= 10.0 * settings.rtol * max_alpha, "|Δα| = {diff:e}°");
    let ratio = |a: u64, b: u64| a as f64 / b as f64;
    assert!(ratio(s.accepted_steps, d.accepted_steps) < 1.1, "steps");
    assert!(
        ratio(s.newton_iterations, d.newton_iterations) < 1.15,
        "Newton iterations"
    );
}

/// A small model, and a large matrix without a band, keep the dense LU.
#[test]
fn dense_where_no_structure_pays() {
    let pseudo = |i: usize, j: usize| ((i * 7 + j * 13) as f64 * 0.731).sin();
    for m in [50, 300] {
        let a = Mat::from_fn(m, m, |i, j| {
            f64::from(u8::from(i == j)) * 10.0 + pseudo(i, j)
        });
        let coupling = Mat::from_fn(m, m - 4, |i, j| pseudo(j, i));
        let partner: Vec<usize> = (4..m).collect();
        assert!(StructuredLu::try_new(a.as_ref(), coupling.as_ref(), &partner).is_none());
    }
}
