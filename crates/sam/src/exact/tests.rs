//! The contracted terms of [`super::terms`] against the materialized tensors of
//! [`crate::mass`] (themselves checked against finite differences in tests/val_mass.rs).

use super::terms::{ldl_solve, Terms};
use super::{bodies_of, ExactModel};
use crate::mass::Needs;
use crate::model::System;
use nalgebra::{DMatrix, Vector3};
use num_dual::Dual64;

fn example(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read_to_string(path).expect("example exists")
}

fn worst(pairs: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    pairs.fold((0.0, 0.0), |(w, s), (a, b)| {
        (f64::max(w, (a - b).abs()), f64::max(s, b.abs()))
    })
}

#[test]
fn val_contracted_terms_equal_the_materialized_ones() {
    // A hinged panel with two sliding dampers (rotational terms, ω_{,rs} ≠ 0), lumped booms
    // (g_{,rs} ≠ 0) and a spring chain (many bodies).
    let texts = [
        (
            "two_dampers_and_panel.toml",
            example("two_dampers_and_panel.toml"),
        ),
        ("spinning_booms.toml", example("spinning_booms.toml")),
        ("hinged_panel.toml", example("hinged_panel.toml")),
        ("chain.toml", crate::problems::spring_chain(6, 1.0, 0.1)),
    ];
    let mut exercised = std::collections::BTreeSet::new();
    for (file, text) in texts {
        let s = System::from_toml_str(&text, file).expect("shipped system");
        let model = ExactModel::new(&s).expect("functions form");
        let (bodies, rotation, total) = bodies_of(&model);
        let n = s.n();
        let q: Vec<f64> = (0..n).map(|r| 0.05 + 0.03 * (r as f64).sin()).collect();
        let qd: Vec<f64> = (0..n).map(|r| 0.2 - 0.07 * (r as f64).cos()).collect();
        let w = Vector3::new(0.3, -0.7, 0.4);
        let mut t = Terms::<f64>::new(bodies, rotation, n);
        t.mass_terms(bodies, rotation, total, &q, &qd);
        t.velocity_terms(bodies, &w, total);
        let mp = s.mass_properties(
            &q,
            Needs {
                inertia_rs: false,
                m_s: true,
            },
        );
        let mut checks: Vec<(&str, f64, f64)> = Vec::new();
        let mut push = |what, pairs: Vec<(f64, f64)>| {
            let (w, s) = worst(pairs.into_iter());
            checks.push((what, w, s));
        };
        push(
            "I",
            t.inertia
                .iter()
                .copied()
                .zip(mp.inertia.iter().copied())
                .collect(),
        );
        push(
            "h",
            (0..n)
                .flat_map(|u| (0..3).map(move |i| (u, i)))
                .map(|(u, i)| (t.h[u][i], mp.h[u][i]))
                .collect(),
        );
        push("M", t.m.iter().copied().zip(mp.m.iter().copied()).collect());
        let mut hdot = Vector3::zeros();
        let mut i_dot = nalgebra::Matrix3::zeros();
        for r in 0..n {
            i_dot += mp.inertia_r[r] * qd[r];
            for s_ in 0..n {
                hdot += mp.h_ur[r][s_] * (qd[r] * qd[s_]);
            }
        }
        push(
            "Σ h_r,s q̇_r q̇_s",
            (0..3).map(|i| (t.hdot_qd[i], hdot[i])).collect(),
        );
        let idw = i_dot * w;
        push("İ ω", (0..3).map(|i| (t.i_dot_w[i], idw[i])).collect());
        let kappa: Vec<(f64, f64)> = (0..n)
            .map(|u| {
                let mut full = 0.0;
                for r in 0..n {
                    for s_ in 0..n {
                        full += (mp.m_s[s_][(u, r)] - 0.5 * mp.m_s[u][(r, s_)]) * qd[r] * qd[s_];
                    }
                }
                (t.kappa[u], full)
            })
            .collect();
        push("κ", kappa);
        let spin: Vec<(f64, f64)> = (0..n)
            .map(|u| {
                let mut full = 0.5 * w.dot(&(mp.inertia_r[u] * w));
                for r in 0..n {
                    full -= w.dot(&(mp.h_ur[u][r] - mp.h_ur[r][u])) * qd[r];
                }
                (t.spin_terms[u], full)
            })
            .collect();
        push("½ω·I_,u ω − ω·(h_u,r − h_r,u) q̇_r", spin);
        for (what, w, scale) in checks {
            let floor = 1e-15 * mp.inertia.amax(); // round-off of terms that cancel to zero
            assert!(
                w <= 1e-12 * scale + floor,
                "{file}: {what} off by {w:e} (scale {scale:e})"
            );
            if scale > 0.0 {
                exercised.insert(what);
            }
        }
    }
    assert_eq!(
        exercised.len(),
        7,
        "some term is zero on every system: {exercised:?}"
    );
}

#[test]
fn val_ldl_solve_matches_lu_and_differentiates() {
    let n = 5;
    let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) as f64).sin());
    let a0 = &b * b.transpose() + DMatrix::identity(n, n);
    let a1 = DMatrix::from_fn(n, n, |i, j| ((i + j) as f64).cos() * 0.1);
    let rhs: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
    let mut a = a0.clone();
    let mut x = rhs.clone();
    assert!(ldl_solve(&mut a, &mut x));
    let lu = a0
        .clone()
        .lu()
        .solve(&nalgebra::DVector::from_vec(rhs.clone()))
        .unwrap();
    for i in 0..n {
        assert!((x[i] - lu[i]).abs() < 1e-12 * lu.amax());
    }
    // d/dt (a0 + t a1)⁻¹ b = −a0⁻¹ a1 a0⁻¹ b.
    let mut ad = DMatrix::from_fn(n, n, |i, j| Dual64::new(a0[(i, j)], a1[(i, j)]));
    let mut xd: Vec<Dual64> = rhs.iter().map(|&v| Dual64::from(v)).collect();
    assert!(ldl_solve(&mut ad, &mut xd));
    let inv = a0.clone().try_inverse().unwrap();
    let dx = -(&inv * &a1 * &lu);
    for i in 0..n {
        assert!((xd[i].eps - dx[i]).abs() < 1e-12 * dx.amax());
    }
    let mut indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    assert!(!ldl_solve(&mut indefinite, &mut [1.0, 1.0]));
}
