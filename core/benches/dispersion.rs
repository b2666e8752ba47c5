//! 10^5 samples of the TL Stream landing dispersion (`presets/tl-stream-dispersion.ron`) on
//! all cores: runs, DRI and statistics.
//!
//! `cargo bench -p airbag_core --bench dispersion`.

use airbag_core::document::io::{Format, parse};
use airbag_core::document::presets::preset;
use airbag_core::study::dispersion::{DispersionSpec, run_dispersion};
use airbag_core::study::sweep::SweepControl;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut spec: DispersionSpec = parse(
        include_str!("../../presets/tl-stream-dispersion.ron"),
        Format::Ron,
        None,
    )
    .expect("dispersion spec parses");
    spec.samples = 100_000;
    let base = preset("tl-stream-2509.ron").unwrap().unwrap();
    let mut g = c.benchmark_group("dispersion");
    g.sample_size(10);
    g.bench_function("tl-stream 1e5 samples", |b| {
        b.iter(|| {
            run_dispersion(black_box(&base), &spec, &SweepControl::default(), |_| {}).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
