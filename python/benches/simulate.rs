//! The Rust side of `airbag.simulate`'s cost: the run (with its trace and DRI check) and the
//! summary's outputs, without Python. `airbag.simulate(design)` timed from Python minus this
//! is what the binding adds (its "Speed" section in the package guide, python/README).

use _native::outputs::outputs;
use _native::simulate::run_design;
use airbag_core::document::presets::preset;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn simulate(c: &mut Criterion) {
    for name in ["tl-stream.ron", "lee-1991-box.ron"] {
        let d = preset(name).unwrap().unwrap();
        c.bench_function(&format!("run and outputs: {name}"), |b| {
            b.iter(|| {
                let run = run_design(black_box(&d)).unwrap();
                black_box(outputs(&d, &run))
            })
        });
    }
}

criterion_group!(benches, simulate);
criterion_main!(benches);
