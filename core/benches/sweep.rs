//! The paper's 2592-design vent search (`presets/tl-stream-sweep.ron`) on all cores.
//!
//! `cargo bench -p airbag_core --bench sweep`.

use airbag_core::document::io::{Format, parse};
use airbag_core::document::presets::preset;
use airbag_core::study::sweep::{SweepControl, SweepSpec, run_sweep};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let spec: SweepSpec = parse(
        include_str!("../../presets/tl-stream-sweep.ron"),
        Format::Ron,
        None,
    )
    .expect("sweep spec parses");
    let base = preset("tl-stream.ron").unwrap().unwrap();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("tl-stream 2592 designs", |b| {
        b.iter(|| run_sweep(black_box(&base), &spec, &SweepControl::default(), |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
