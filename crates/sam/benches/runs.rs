//! Whole runs of the shared test problems (`sam::problems`): the paper's example over
//! 0..2000 s at its shipped tolerances, and generated spring chains of growing n, to show
//! the O(n²) cost of a linear-model step. Throughput is reported twice: per integrator step
//! (elements = accepted steps) and per simulated second (elements = seconds).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use sam::integrate::integrate;
use sam::linear::LinearModel;
use sam::model::System;
use sam::problems::{spring_chain, NUTATION_DAMPER};
use std::hint::black_box;

fn whole_run(text: &str) -> (usize, u64) {
    let system = System::from_toml_str(text, "bench.toml").expect("valid");
    let engine = LinearModel::new(&system);
    let traj = integrate(&engine, system.integration(), &mut |_| {}).expect("integrates");
    (traj.rows.len(), traj.accepted_steps)
}

fn bench(c: &mut Criterion) {
    let (_, steps) = whole_run(NUTATION_DAMPER);
    let mut g = c.benchmark_group("nutation_damper_0_2000s");
    g.sample_size(20);
    g.throughput(Throughput::Elements(steps));
    g.bench_function("per_step", |b| {
        b.iter(|| black_box(whole_run(NUTATION_DAMPER)))
    });
    g.throughput(Throughput::Elements(2000));
    g.bench_function("per_simulated_second", |b| {
        b.iter(|| black_box(whole_run(NUTATION_DAMPER)))
    });
    g.finish();

    // Integration only (the system is built once outside the loop): cost per step vs n.
    let mut g = c.benchmark_group("spring_chain_linear_20s");
    g.sample_size(10);
    for n in [25usize, 50, 100, 200] {
        let system =
            System::from_toml_str(&spring_chain(n, 20.0, 1.0), "chain.toml").expect("valid");
        let engine = LinearModel::new(&system);
        let run = || integrate(&engine, system.integration(), &mut |_| {}).expect("integrates");
        g.throughput(Throughput::Elements(run().accepted_steps));
        g.bench_function(BenchmarkId::new("per_step_n", n), |b| {
            b.iter(|| black_box(run().rows.len()))
        });
        g.throughput(Throughput::Elements(20));
        g.bench_function(BenchmarkId::new("per_simulated_second_n", n), |b| {
            b.iter(|| black_box(run().rows.len()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
