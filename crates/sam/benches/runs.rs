//! Whole runs of the shared test problems (`sam::problems`, each checked against its known
//! figures before it is timed), then the paper's example over
//! 0..2000 s at its shipped tolerances, and generated spring chains of growing n, to show
//! the O(n²) cost of a linear-model step. Throughput is reported twice: per integrator step
//! (elements = accepted steps) and per simulated second (elements = seconds).
//!
//! First, the paper's example against a hand-written right-hand side of the same equations
//! ([`common::hand_written`]), with the same DOP853 and tolerances: whole runs (sam: the
//! text parsed and checked, the engine built, the motion integrated and every row
//! observed; by hand: the motion integrated and α on every row; no CSV either way),
//! alternated run by run so both see the same machine load, and the ratio of the medians
//! printed as `hand-written ratio: X`.

mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use sam::integrate::integrate;
use sam::linear::LinearModel;
use sam::model::System;
use sam::problems::{spring_chain, NUTATION_DAMPER};
use std::hint::black_box;
use std::time::Instant;

fn whole_run(text: &str) -> (usize, u64) {
    let system = System::from_toml_str(text, "bench.toml").expect("valid");
    let engine = LinearModel::new(&system);
    let traj = integrate(&engine, system.integration(), &mut |_| {}).expect("integrates");
    (traj.rows.len(), traj.accepted_steps)
}

/// sam's whole run against the hand-written one, alternated; prints the ratio of medians.
fn hand_written_ratio(repetitions: usize) {
    let system = System::from_toml_str(NUTATION_DAMPER, "bench.toml").expect("valid");
    let s = *system.integration();
    let by_hand = common::hand_written::whole_run(s.t_end_s, s.dt_s, s.rtol, s.atol);
    let engine = LinearModel::new(&system);
    let traj = integrate(&engine, &s, &mut |_| {}).expect("integrates");
    // The same equations: α agrees row by row to far better than the tolerance shows.
    let worst = traj
        .rows
        .iter()
        .zip(&by_hand)
        .map(|(r, a)| (r.alpha_deg - a).abs())
        .fold(0.0, f64::max);
    assert_eq!(traj.rows.len(), by_hand.len());
    assert!(
        worst < 1e-6,
        "sam and the hand-written RHS differ by {worst} deg"
    );
    let (mut t_sam, mut t_hand, mut t_setup) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..repetitions {
        let t0 = Instant::now();
        let system = System::from_toml_str(NUTATION_DAMPER, "bench.toml").expect("valid");
        black_box(LinearModel::new(&system));
        t_setup.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        black_box(whole_run(NUTATION_DAMPER));
        t_sam.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        black_box(common::hand_written::whole_run(
            s.t_end_s, s.dt_s, s.rtol, s.atol,
        ));
        t_hand.push(t0.elapsed().as_secs_f64());
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (m_sam, m_hand) = (median(&mut t_sam), median(&mut t_hand));
    println!(
        "paper's example, whole run 0..{} s ({} steps, {} RHS): sam {:.2} ms (of which \
         reading, checking and building the engine {:.2} ms), hand-written {:.2} ms \
         (medians of {repetitions}; largest α difference {worst:.1e} deg)",
        s.t_end_s,
        traj.accepted_steps,
        traj.evaluations,
        m_sam * 1e3,
        median(&mut t_setup) * 1e3,
        m_hand * 1e3
    );
    println!("hand-written ratio: {:.3}", m_sam / m_hand);
}

fn bench(c: &mut Criterion) {
    let quick = std::env::args().any(|a| a == "--test");
    hand_written_ratio(if quick { 1 } else { 41 });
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
    let s = *System::from_toml_str(NUTATION_DAMPER, "bench.toml")
        .expect("valid")
        .integration();
    g.bench_function("hand_written_whole_run", |b| {
        b.iter(|| {
            black_box(common::hand_written::whole_run(s.t_end_s, s.dt_s, s.rtol, s.atol).len())
        })
    });
    g.finish();

    // Whole runs (text checked, engine built, motion integrated) of every shared problem
    // with known answers, linear model, at the problem's own settings; each run is checked
    // against the problem's figures once first, so the benchmark times correct runs.
    let mut g = c.benchmark_group("problems_whole_run_linear");
    g.sample_size(10);
    for p in sam::problems::all() {
        let run = || {
            let system = p.system().expect("valid");
            let engine = LinearModel::new(&system);
            integrate(&engine, system.integration(), &mut |_| {}).expect("integrates")
        };
        let traj = run();
        let misses: Vec<_> = p
            .check(&[&traj])
            .into_iter()
            .filter(|m| m.expected.model == traj.model && m.value.is_some())
            .collect();
        assert!(misses.is_empty(), "{}: {misses:?}", p.name);
        g.bench_function(p.name, |b| b.iter(|| black_box(run().rows.len())));
    }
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
