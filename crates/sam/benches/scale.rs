//! Cost of one linear-model right-hand-side evaluation against n, for generated nodal
//! booms of fixed length and mass (`sam::problems::boom`: the boom of
//! `examples/large_boom.toml`, cut into more and more elements), with the engine
//! `LinearModel::new` chooses and with the dense engine side by side.
//!
//! Three families over n = 10 … 1000: lumped-mass booms (two deflections per node,
//! elements = n/2) with a modal damping ratio of 0.01 and with Rayleigh damping, and
//! consistent-mass booms (deflections and slopes, elements = n/4, Rayleigh damping). For
//! each family the log-log slope of the cost per evaluation against n is printed as
//! `slope: X` (least squares over the sizes run). The Rayleigh families are O(n) per
//! evaluation (band forms only); the modal-ratio family is not: its damping
//! C = M Φ diag(2ζω) Φᵀ M is dense by nature, one pass over a packed triangle of
//! n_p(n_p + 1)/2 entries per bending plane, so its slope tends to 2 as n grows.
//! Set-up times (reading and checking the file; building the engine) are printed beside,
//! and the dense engine's cost up to n = 300 (its set-up grows like n³).
//!
//! Then the exact model ([`sam::exact::ExactModel`]) on spring chains (`sam::problems::
//! spring_chain`, n particles each on its own coordinate), printed as `exact slope: X`.
//!
//! Run: `cargo bench -p sam --bench scale` (or `scripts/bench_scale.sh`); with `--test`,
//! each size is evaluated a few times only (a smoke test).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::linear::{EngineKind, LinearModel};
use sam::model::System;
use sam::problems::{boom, spring_chain};
use std::hint::black_box;
use std::time::Instant;

/// A state near rest with every coordinate moving (so no term is skipped).
fn state(n: usize) -> Vec<f64> {
    let mut y = vec![0.0; 4 + 2 * n];
    y[3] = 1.0;
    for r in 0..n {
        y[4 + r] = 1e-3 * (r as f64).sin();
        y[4 + n + r] = 1e-3 * (r as f64).cos();
    }
    y
}

/// Seconds per evaluation: the median over `batches` batches of evaluations.
fn per_rhs_s(engine: &dyn Engine, n: usize, batches: usize) -> f64 {
    let mut y = state(n);
    y.resize(engine.dim(), 0.0);
    let mut dy = vec![0.0; y.len()];
    // Enough evaluations per batch to last about a millisecond.
    let t0 = Instant::now();
    engine.rhs(&y, &mut dy);
    let once = t0.elapsed().as_secs_f64().max(1e-8);
    let reps = ((1e-3 / once) as usize).clamp(1, 100_000);
    let mut times: Vec<f64> = (0..batches)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..reps {
                engine.rhs(black_box(&y), &mut dy);
            }
            t0.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// Least-squares slope of log(cost) against log(n).
fn slope(points: &[(usize, f64)]) -> f64 {
    let k = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| (p.0 as f64).ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// One family of booms: prints a line per n and the slope; returns the systems built.
fn family(label: &str, sizes: &[(usize, String)], batches: usize) -> Vec<(usize, System)> {
    println!("{label}");
    let mut points = Vec::new();
    let mut systems = Vec::new();
    for (n, text) in sizes {
        let t0 = Instant::now();
        let system = System::from_toml_str(text, "boom.toml").expect("valid boom");
        let t_load = t0.elapsed().as_secs_f64();
        assert_eq!(system.n(), *n);
        let t0 = Instant::now();
        let engine = LinearModel::new(&system);
        let t_build = t0.elapsed().as_secs_f64();
        let cost = per_rhs_s(&engine, *n, batches);
        let dense = if *n <= 300 {
            let dense = LinearModel::with_engine(&system, EngineKind::Dense).expect("dense");
            format!("{:>10.2} µs", per_rhs_s(&dense, *n, batches) * 1e6)
        } else {
            "(not run)".to_string()
        };
        println!(
            "  n = {n:>4}: {:>10.2} µs per RHS ({}), dense {dense}; load {:.3} s, \
             engine {:.3} s",
            cost * 1e6,
            engine.engine_choice(),
            t_load,
            t_build
        );
        points.push((*n, cost));
        systems.push((*n, system));
    }
    println!(
        "slope: {:.2}  ({label}, per-RHS cost against n, log-log)",
        slope(&points)
    );
    systems
}

/// The exact model's cost per evaluation on spring chains; prints `exact slope: X`.
fn exact_family(batches: usize) {
    let paper = System::from_toml_str(sam::problems::NUTATION_DAMPER, "nd.toml").expect("valid");
    let engine = ExactModel::new(&paper).expect("functions form");
    println!(
        "exact model, paper example (n = 1): {:.3} µs per RHS",
        per_rhs_s(&engine, 1, batches) * 1e6
    );
    println!("exact model, spring chains (one coordinate per particle)");
    let mut points = Vec::new();
    for n in [12usize, 25, 50, 100] {
        let system =
            System::from_toml_str(&spring_chain(n, 1.0, 0.1), "chain.toml").expect("valid");
        let engine = ExactModel::new(&system).expect("functions form");
        let cost = per_rhs_s(&engine, n, batches);
        println!("  n = {n:>4}: {:>10.2} µs per RHS", cost * 1e6);
        points.push((n, cost));
    }
    println!(
        "exact slope: {:.2}  (exact model, per-RHS cost against n, log-log)",
        slope(&points)
    );
}

fn bench(c: &mut Criterion) {
    let quick = std::env::args().any(|a| a == "--test");
    let batches = if quick { 1 } else { 15 };
    exact_family(batches);
    // Lumped: n = 2N, up to the 500 elements of examples/large_boom.toml
    // (sam::appendage::check::MAX_ELEMENTS).
    let lumped_sizes = [5usize, 15, 50, 150, 500];
    let lumped: Vec<(usize, String)> = lumped_sizes
        .iter()
        .map(|&e| (2 * e, boom(e, "lumped", "damping_ratio = 0.01", 1.0, 0.1)))
        .collect();
    let lumped_rayleigh: Vec<(usize, String)> = lumped_sizes
        .iter()
        .map(|&e| (2 * e, boom(e, "lumped", "rayleigh = [0.0, 1e-4]", 1.0, 0.1)))
        .collect();
    // Consistent: n = 4N.
    let consistent: Vec<(usize, String)> = [3usize, 8, 25, 75, 250]
        .iter()
        .map(|&e| {
            (
                4 * e,
                boom(e, "consistent", "rayleigh = [0.0, 1e-4]", 1.0, 0.1),
            )
        })
        .collect();
    let lumped = family("lumped booms, modal damping (n = 2 N)", &lumped, batches);
    let lumped_rayleigh = family(
        "lumped booms, Rayleigh damping (n = 2 N)",
        &lumped_rayleigh,
        batches,
    );
    let consistent = family(
        "consistent booms, Rayleigh damping (n = 4 N)",
        &consistent,
        batches,
    );
    let mut g = c.benchmark_group("linear_rhs_boom");
    g.sample_size(10);
    for (label, systems) in [
        ("lumped", &lumped),
        ("lumped_rayleigh", &lumped_rayleigh),
        ("consistent", &consistent),
    ] {
        for (n, system) in systems {
            let engine = LinearModel::new(system);
            let y = state(*n);
            let mut dy = vec![0.0; y.len()];
            g.bench_function(BenchmarkId::new(label, n), |b| {
                b.iter(|| engine.rhs(black_box(&y), &mut dy))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
