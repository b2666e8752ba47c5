//! One run of the validation box and of the TL Stream, with and without a trace.
//!
//! `cargo bench -p airbag_core --bench simulate`. The tolerances are those of the presets
//! (rtol 1e-7) and a looser 1e-5, whose peak pressure is within 0.1 % of a converged run
//! (checked in `simulation::tests::peaks_do_not_depend_on_the_tolerance`). "summary, reused"
//! reruns one [`Simulator`], as a sweep does on each thread.

use airbag_core::document::presets::preset;
use airbag_core::run::simulation::Simulator;
use airbag_core::{Design, RunOptions, simulate_with};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn load(name: &str) -> Design {
    preset(name).expect("preset exists").expect("preset parses")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate");
    for (label, name) in [
        ("lee-box", "lee-1991-box.ron"),
        // Set 2509, the paper's recommended set, as measured in docs/performance.md.
        ("tl-stream-2509", "tl-stream-2509.ron"),
    ] {
        for rtol in [1e-5, 1e-7] {
            let mut d = load(name);
            d.solver.rtol = rtol;
            g.bench_function(format!("{label}/rtol {rtol:e}/summary"), |b| {
                b.iter(|| simulate_with(black_box(&d), RunOptions { trace: false }).unwrap())
            });
            // What a sweep does per design: one Simulator reused, its buffers kept.
            let mut sim = Simulator::new();
            g.bench_function(format!("{label}/rtol {rtol:e}/summary, reused"), |b| {
                b.iter(|| sim.run(black_box(&d), RunOptions { trace: false }).unwrap())
            });
            g.bench_function(format!("{label}/rtol {rtol:e}/trace"), |b| {
                b.iter(|| simulate_with(black_box(&d), RunOptions { trace: true }).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);

fn bench_parts(c: &mut Criterion) {
    let d = load("tl-stream-2509.ron");
    c.bench_function("validate/tl-stream-2509", |b| {
        b.iter(|| black_box(&d).validate().unwrap())
    });
}

criterion_group!(parts, bench_parts);
criterion_main!(benches, parts, rhs);

fn bench_rhs(c: &mut Criterion) {
    use airbag_core::solver::integrator::OdeSystem;
    let d = load("lee-1991-box.ron");
    let mut m = airbag_core::run::model::Model::new(&d);
    m.open.iter_mut().for_each(|o| *o = true);
    let mut y = m.initial_state();
    y[0] = 0.9;
    let mut dy = vec![0.0; y.len()];
    c.bench_function("rhs/lee-box", |b| {
        b.iter(|| {
            m.rhs(0.0, black_box(&y), &mut dy);
            black_box(&dy);
        })
    });
}

criterion_group!(rhs, bench_rhs);
