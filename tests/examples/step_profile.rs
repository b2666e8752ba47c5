//! Where a run's steps go: the accepted steps of the stroke and of the landing after it, and
//! their sizes over time, from the per-step trace.
//!
//! `cargo run --release -p airbag-integration-tests --example step_profile -- PRESET [RTOL] [BINS]`
//! (default rtol: the preset's own; 12 bins over the run). With `valgrind --tool=callgrind`
//! the call counts of `Dopri5::step` and `Rodas3::step` split the right-hand-side evaluations
//! between the methods.

use airbag_core::document::presets::preset;
use airbag_core::{RunOptions, simulate_with};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("tl-stream-drift.ron", String::as_str);
    let mut d = preset(name).expect("known preset").expect("preset parses");
    if let Some(r) = args.get(1) {
        d.solver.rtol = r.parse().expect("rtol");
    }
    let bins: usize = args.get(2).map_or(12, |s| s.parse().expect("bins"));
    let run = simulate_with(&d, RunOptions { trace: true }).expect("runs");
    let s = &run.summary;
    let t = &run.trace.time_s;
    let end = *t.last().unwrap_or(&0.0);
    // Trace rows are the accepted steps' ends and the events (an event row repeats the time
    // of the step it cut, or falls inside a step that is then cut there).
    let steps: Vec<(f64, f64)> = t
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| (w[1], w[1] - w[0]))
        .collect();
    let in_stroke = steps.iter().filter(|(t, _)| *t <= s.end_time_s).count();
    println!(
        "{name} rtol {:e}: {} steps, {} rejected, {} rhs, {} events; stroke ends at {:.4} s ({}), run at {:.4} s",
        d.solver.rtol,
        s.stats.steps,
        s.stats.rejected_steps,
        s.stats.rhs_evals,
        s.stats.events,
        s.end_time_s,
        s.end_reason.as_str(),
        end
    );
    println!(
        "trace segments: {in_stroke} in the stroke, {} after it",
        steps.len() - in_stroke
    );
    println!(
        "{:>10} {:>10} {:>7} {:>11} {:>11}",
        "from s", "to s", "steps", "min h s", "median h s"
    );
    for b in 0..bins {
        let (lo, hi) = (
            end * b as f64 / bins as f64,
            end * (b + 1) as f64 / bins as f64,
        );
        let mut h: Vec<f64> = steps
            .iter()
            .filter(|(t, _)| *t > lo && *t <= hi)
            .map(|(_, h)| *h)
            .collect();
        h.sort_by(f64::total_cmp);
        let (min, med) = match h.len() {
            0 => (f64::NAN, f64::NAN),
            n => (h[0], h[n / 2]),
        };
        println!("{lo:10.4} {hi:10.4} {:7} {min:11.3e} {med:11.3e}", h.len());
    }
}
