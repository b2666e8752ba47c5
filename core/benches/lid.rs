//! The cost of a hinged lid with inertia against the static variable vent it
//! replaces: one summary run of each, on one reused [`Simulator`].
//!
//! `cargo bench -p airbag_core --bench lid`. The static TL Stream set merges its three bags
//! into one (module `run::symmetry`); a design with hinged lids does not, so the unmerged
//! static run is the like-for-like comparison.

use airbag_core::document::presets::preset;
use airbag_core::run::simulation::{Simulator, simulate_unreduced};
use airbag_core::{Design, RunOptions};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn load(name: &str) -> Design {
    preset(name).expect("preset exists").expect("preset parses")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lid");
    for (label, name) in [
        ("tl-stream-2509 static lids", "tl-stream-2509.ron"),
        (
            "tl-stream-2509 hinged lids",
            "tl-stream-2509-dynamic-lid.ron",
        ),
        ("drop rig static lid", "drop-rig-variable-vent.ron"),
        ("drop rig hinged lid", "drop-rig-dynamic-lid.ron"),
    ] {
        let d = load(name);
        let mut sim = Simulator::new();
        g.bench_function(label, |b| {
            b.iter(|| sim.run(black_box(&d), RunOptions { trace: false }).unwrap())
        });
    }
    let d = load("tl-stream-2509.ron");
    g.bench_function("tl-stream-2509 static lids, bags unmerged", |b| {
        b.iter(|| simulate_unreduced(black_box(&d)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
