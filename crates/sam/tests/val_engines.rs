//! The structured linear engine against the dense one: the same derivatives f(y) to
//! 1e-12 relative on every shipped example, on generated booms and on a spring chain, at
//! states away from q = 0 (the engines must agree everywhere, not only at rest); and the
//! automatic choice picks the structured engine where the couplings are sparse.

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
