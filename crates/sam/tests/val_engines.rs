//! The structured linear engine against the dense one: the same derivatives f(y) to
//! 1e-12 relative on every shipped example, on generated booms and on a spring chain, at
//! states away from q = 0 (the engines must agree everywhere, not only at rest); and the
//! automatic choice picks the structured engine where the couplings are sparse. Their
//! Jacobian-vector products (dual numbers through the same code) agree too, and on
//! `examples/large_boom.toml` (n = 1000, too large for the dense engine's set-up) the
//! structured engine equals a direct evaluation of (46) and (50)–(54) from the dense tilde
//! tensors, summed entry by entry and solved by a dense Cholesky factor of U.

use nalgebra::{DVector, Matrix3, Vector3};
use sam::engine::Engine;
use sam::linear::{EngineKind, LinearModel};
use sam::model::System;
use sam::problems::{boom, spring_chain};

/// A deterministic state: ε of a finite rotation, q and q̇ of a few per cent of their scale.
fn state(n: usize) -> Vec<f64> {
    let mut y = vec![0.0; 4 + 2 * n];
    let (a, b, c) = (0.3f64, -0.2f64, 0.1f64);
    let norm = (a * a + b * b + c * c + 1.0).sqrt();
    y[..4].copy_from_slice(&[a / norm, b / norm, c / norm, 1.0 / norm]);
    for r in 0..n {
        let x = r as f64 + 1.0;
        y[4 + r] = 0.02 * (0.7 * x).sin();
        y[4 + n + r] = 0.01 * (1.3 * x).cos();
    }
    y
}

/// Largest difference of the two engines' f(y), relative to the largest |f_i| of each
/// block (ε̇, q̇, q̈).
fn worst_relative(system: &System) -> f64 {
    let n = system.n();
    let dense = LinearModel::with_engine(system, EngineKind::Dense).expect("dense");
    let structured =
        LinearModel::with_engine(system, EngineKind::Structured).expect("structured engine");
    let y = state(n);
    let (mut fd, mut fs) = (vec![0.0; y.len()], vec![0.0; y.len()]);
    dense.rhs(&y, &mut fd);
    structured.rhs(&y, &mut fs);
    let mut worst: f64 = 0.0;
    for (lo, hi) in [(0, 4), (4, 4 + n), (4 + n, 4 + 2 * n)] {
        let scale = fd[lo..hi].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in lo..hi {
            if scale > 0.0 {
                worst = worst.max((fd[i] - fs[i]).abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn val_engines_agree_on_every_shipped_example() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).expect("examples folder") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        // Sweep files are not systems; every system file must pass.
        let Ok(system) = System::from_file(&path) else {
            continue;
        };
        // The dense engine of large_boom (n = 1000) premultiplies 14 n² coefficients by
        // U⁻¹ (seconds); the same boom is compared below at n = 400 (`val_engines_agree_
        // on_a_lumped_boom_of_200_elements`).
        if system.n() == 0 || system.n() > 400 {
            continue;
        }
        let worst = worst_relative(&system);
        eprintln!(
            "{}: n = {}, largest difference {worst:.1e}",
            path.display(),
            system.n()
        );
        assert!(
            worst < 1e-12,
            "{}: engines differ by {worst:e}",
            path.display()
        );
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} examples checked");
}

#[test]
fn val_engines_agree_on_generated_booms_and_chains() {
    for text in [
        boom(12, "lumped", "damping_ratio = 0.01", 1.0, 0.1),
        boom(10, "consistent", "rayleigh = [0.0, 1e-4]", 1.0, 0.1),
        spring_chain(40, 1.0, 0.1),
    ] {
        let system = System::from_toml_str(&text, "generated.toml").expect("valid");
        let worst = worst_relative(&system);
        eprintln!(
            "{}: n = {}, largest difference {worst:.1e}",
            system.title(),
            system.n()
        );
        assert!(
            worst < 1e-12,
            "{}: engines differ by {worst:e}",
            system.title()
        );
    }
}

#[test]
fn val_engines_agree_on_a_lumped_boom_of_200_elements() {
    // n = 400: the structured engine applies the condensed stiffness, the condensed
    // foreshortening (centrifugal stiffening) and Rayleigh damping through band solves,
    // the dense engine through the materialized n × n tensors.
    for damping in ["damping_ratio = 0.01", "rayleigh = [0.01, 1e-4]"] {
        let text = boom(200, "lumped", damping, 1.0, 0.1);
        let system = System::from_toml_str(&text, "boom.toml").expect("valid");
        assert_eq!(system.n(), 400);
        let worst = worst_relative(&system);
        eprintln!("lumped boom n = 400 ({damping}): largest difference {worst:.1e}");
        assert!(worst < 1e-12, "{damping}: engines differ by {worst:e}");
        let choice = LinearModel::new(&system).engine_choice();
        assert_eq!(choice.kind, EngineKind::Structured, "{choice}");
    }
}

#[test]
fn regress_choice_is_structured_for_sparse_couplings_and_dense_for_small_n() {
    let chain = System::from_toml_str(&spring_chain(100, 1.0, 0.1), "chain.toml").expect("valid");
    let choice = LinearModel::new(&chain).engine_choice();
    assert_eq!(choice.kind, EngineKind::Structured, "{choice}");
    assert!(choice.to_string().starts_with("structured"), "{choice}");
    let paper = System::from_toml_str(sam::problems::NUTATION_DAMPER, "p.toml").expect("valid");
    let choice = LinearModel::new(&paper).engine_choice();
    assert_eq!(choice.kind, EngineKind::Dense);
    assert!(choice.to_string().contains("n = 1 is small"), "{choice}");
}

#[test]
fn val_engines_agree_on_jacobian_products_of_lumped_booms() {
    // J·v by dual numbers: the structured engine's band, packed and Woodbury kernels over
    // duals against the dense engine's, with modal and with Rayleigh damping.
    for damping in ["damping_ratio = 0.01", "rayleigh = [0.01, 1e-4]"] {
        let text = boom(60, "lumped", damping, 1.0, 0.1);
        let system = System::from_toml_str(&text, "boom.toml").expect("valid");
        let n = system.n();
        let dense = LinearModel::with_engine(&system, EngineKind::Dense).expect("dense");
        let structured = LinearModel::with_engine(&system, EngineKind::Structured).expect("s");
        let y = state(n);
        let v: Vec<f64> = (0..y.len()).map(|i| (0.37 * i as f64).sin()).collect();
        let (mut jd, mut js) = (vec![0.0; y.len()], vec![0.0; y.len()]);
        dense.jacobian_times(&y, &v, &mut jd);
        structured.jacobian_times(&y, &v, &mut js);
        let scale = jd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = jd
            .iter()
            .zip(&js)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / scale));
        eprintln!("J·v, lumped boom n = {n} ({damping}): largest difference {worst:.1e}");
        assert!(worst < 1e-12, "{damping}: J·v differ by {worst:e}");
    }
}

/// q̈ from (54) and ω from (46), by direct sums over the dense tilde tensors at ε = 1
/// (C = E, so η = H), and a dense Cholesky solve of U: independent of both engines.
fn direct_rhs(
    system: &System,
    h_n: Vector3<f64>,
    q: &[f64],
    qd: &[f64],
) -> (Vec<f64>, Vector3<f64>) {
    let t = system.tilde();
    let mp = &t.mass;
    let f = &t.forces;
    let n = system.n();
    let i_inv = Matrix3::from_diagonal(&mp.inertia.diagonal().map(|x| 1.0 / x));
    let eta = h_n;
    let w0 = i_inv * eta;
    let mut aq = Matrix3::zeros();
    let mut hq = Vector3::zeros();
    for r in 0..n {
        aq += mp.inertia_r[r] * q[r];
        hq += mp.h[r] * qd[r];
    }
    let w = w0 - i_inv * (aq * w0 + hq); // (46)
    let e = i_inv * eta.cross(&w); // Ĩ⁻¹η̇
    let mut rhs = DVector::zeros(n);
    for u in 0..n {
        let (au, hu) = (&mp.inertia_r[u], &mp.h[u]);
        let mut s = -e.dot(hu) + 0.5 * w0.dot(&(au * w0)) - f.v_r[u]; // (52)
        for r in 0..n {
            let (ar, hr) = (&mp.inertia_r[r], &mp.h[r]);
            let x = w0.dot(&(mp.h_ur[r][u] - mp.h_ur[u][r])) + hu.dot(&(i_inv * ar * w0))
                - w0.dot(&(au * i_inv * hr))
                + f.d_rsdot[(u, r)]; // (50)
            let y = e.dot(&(ar * i_inv * hu - mp.h_ur[u][r]))
                + w0.dot(&((0.5 * mp.inertia_rs[u][r] - au * i_inv * ar) * w0))
                - f.v_rs[(u, r)]
                + f.d_rs[(u, r)]; // (51)
            s += x * qd[r] + y * q[r];
        }
        rhs[u] = s;
    }
    let chol = t.u.clone().cholesky().expect("U positive definite");
    (chol.solve(&rhs).iter().copied().collect(), w) // (54)
}

#[test]
fn val_structured_engine_equals_direct_sums_on_large_boom() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/large_boom.toml"
    );
    let system = System::from_file(std::path::Path::new(path)).expect("large_boom loads");
    let n = system.n();
    assert_eq!(n, 1000);
    let engine = LinearModel::new(&system);
    assert_eq!(engine.engine_choice().kind, EngineKind::Structured);
    let mut y = state(n);
    y[..4].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    let mut f = vec![0.0; y.len()];
    engine.rhs(&y, &mut f);
    let (q, qd) = (&y[4..4 + n], &y[4 + n..]);
    let (qdd, w) = direct_rhs(&system, engine.angular_momentum_n(), q, qd);
    let scale = qdd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = qdd
        .iter()
        .zip(&f[4 + n..])
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / scale));
    let omega = engine.observe(0.0, &y).omega;
    let worst_w = (omega - w).norm() / w.norm();
    eprintln!("large_boom: q̈ differs by {worst:.1e}, ω by {worst_w:.1e} (relative)");
    assert!(worst < 1e-12, "q̈ differs by {worst:e}");
    assert!(worst_w < 1e-14, "ω differs by {worst_w:e}");
}
