//! One rigid-body landing of the TL Stream against one vertical run of the same design
//! (its budget: at most 5× the vertical run bag by bag).
//!
//! `cargo bench -p airbag_core --bench landing`. "vertical" is `tl-stream.ron` as it runs
//! (its three similar bags as one) and bag by bag; the landings are the rigid-body presets
//! (the canopy drag's followed 3 s after the stroke, not 1.5), and the drift cut into 64 strips
//! a bag instead of 16. Summary mode (no trace), one
//! reused `Simulator`, as a sweep runs them; then the vertical and the level runs with the
//! workbench's plot trace, as an edit reruns them.

use airbag_core::document::presets::preset;
use airbag_core::run::simulation::Simulator;
use airbag_core::{Design, RunOptions};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn load(name: &str) -> Design {
    preset(name).expect("preset exists").expect("preset parses")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("landing");
    // The vertical run bag by bag: `Simulator::run` would merge the three bags again.
    let three = load("tl-stream.ron");
    let mut sim = Simulator::new();
    g.bench_function("vertical (three bags)", |b| {
        b.iter(|| {
            sim.run_unreduced(black_box(&three), RunOptions { trace: false })
                .unwrap()
        })
    });
    for (label, d) in [
        ("vertical (reduced)", load("tl-stream.ron")),
        ("level", load("tl-stream-level.ron")),
        ("drift", load("tl-stream-drift.ron")),
        ("crosswind", load("tl-stream-crosswind.ron")),
        ("canopy drag", load("tl-stream-canopy-drag.ron")),
        // The strip-convergence check's cut: a tilted bag's sums are in closed form, so four
        // times the strips should cost about the same.
        ("drift, 64 strips", {
            let mut d = load("tl-stream-drift.ron");
            if let Some(l) = d.landing.as_mut() {
                l.strips = 64;
            }
            d
        }),
    ] {
        let mut sim = Simulator::new();
        g.bench_function(label, |b| {
            b.iter(|| sim.run(black_box(&d), RunOptions { trace: false }).unwrap())
        });
    }
    // As the workbench reruns them on an edit: with the trace it plots, a point at least
    // every 0.5 ms (`plot_design` in the app).
    for (label, name) in [
        ("vertical (reduced), plot trace", "tl-stream.ron"),
        ("level, plot trace", "tl-stream-level.ron"),
    ] {
        let mut d = load(name);
        d.solver.output_interval_s = Some(0.5e-3);
        let mut sim = Simulator::new();
        g.bench_function(label, |b| {
            b.iter(|| sim.run(black_box(&d), RunOptions { trace: true }).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
