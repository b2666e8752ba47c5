//! Runs one preset `N` times without a trace, for `valgrind --tool=callgrind`:
//! `cargo build --release -p airbag_core --example profile_run` then
//! `valgrind --tool=callgrind --dump-instr=no target/release/examples/profile_run lee-1991-box.ron 1e-7 100`.
//! Prints the summary's solver statistics so instruction counts can be put per run and step.

use airbag_core::RunOptions;
use airbag_core::document::presets::preset;
use airbag_core::run::simulation::Simulator;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("lee-1991-box.ron", String::as_str);
    let rtol: f64 = args.get(2).map_or(1e-7, |s| s.parse().expect("rtol"));
    let n: usize = args.get(3).map_or(100, |s| s.parse().expect("count"));
    let mut d = preset(name).expect("known preset").expect("preset parses");
    d.solver.rtol = rtol;
    let mut last = None;
    let mut sim = Simulator::new();
    for _ in 0..n {
        last = Some(sim.run(&d, RunOptions { trace: false }).expect("runs"));
    }
    let s = last.expect("at least one run").summary;
    println!(
        "{name} rtol {rtol:e}: {} steps, {} rejected, {} rhs, {} events, end {} at {:.6} s",
        s.stats.steps,
        s.stats.rejected_steps,
        s.stats.rhs_evals,
        s.stats.events,
        s.end_reason.as_str(),
        s.end_time_s
    );
}
