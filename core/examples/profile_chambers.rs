//! The cost of chambers: the TL Stream's set 2524 (`tl-stream.ron`) run `N` times without a
//! trace, as it is (`plain`) or with an inner bag in the main bag and a link from the main bag
//! to the left wing bag (`chambers`), both bag by bag (no symmetry reduction, which chambers
//! turn off), for `valgrind --tool=callgrind`:
//! `cargo build --release -p airbag_core --example profile_chambers` then
//! `valgrind --tool=callgrind --dump-instr=no target/release/examples/profile_chambers chambers 3`
//! (and 1; half the difference is one run). Prints the solver statistics.

use airbag_core::RunOptions;
use airbag_core::document::presets::preset;
use airbag_core::physics::chamber::{ChamberRef, InnerBag, Link};
use airbag_core::physics::gas::Gas;
use airbag_core::physics::shape::Shape;
use airbag_core::run::simulation::Simulator;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let variant = args.get(1).map_or("chambers", String::as_str);
    let n: usize = args.get(2).map_or(100, |s| s.parse().expect("count"));
    let mut d = preset("tl-stream.ron")
        .expect("known preset")
        .expect("preset parses");
    if variant == "chambers" {
        d.bags[0].inner = Some(InnerBag {
            name: "anti-bottoming".into(),
            shape: Shape::Semicylinder {
                radius_m: 0.3,
                length_m: 2.0,
            },
            gas: Gas {
                initial_gauge_pressure_pa: 10_000.0,
                ..Gas::default()
            },
            vents: Vec::new(),
        });
        d.links.push(Link {
            name: "main-left".into(),
            a: ChamberRef::main(&d.bags[0].name.clone()),
            b: ChamberRef::main(&d.bags[1].name.clone()),
            area_m2: 0.05,
            ..Link::default()
        });
    }
    let mut last = None;
    let mut sim = Simulator::new();
    for _ in 0..n {
        last = Some(
            sim.run_unreduced(&d, RunOptions { trace: false })
                .expect("runs"),
        );
    }
    let s = last.expect("at least one run").summary;
    println!(
        "{variant}: {} steps, {} rejected, {} rhs, {} events, end {} at {:.6} s, {:.2} g, h_end {:.4} m",
        s.stats.steps,
        s.stats.rejected_steps,
        s.stats.rhs_evals,
        s.stats.events,
        s.end_reason.as_str(),
        s.end_time_s,
        s.peak_g,
        s.end_height_m
    );
}
