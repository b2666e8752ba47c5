//! Work–precision data: each design run at tolerances from 1e-4 to 1e-10, its error against the
//! converged fixture (`tests/fixtures/converged/`) and its time per run, as CSV.
//!
//! `cargo run --release -p airbag-integration-tests --example work_precision -- LABEL [OUT.csv]`
//! (default `docs/performance/work-precision-LABEL.csv`); `scripts/work_precision.py` draws the
//! CSVs of several solvers into one SVG. `LABEL` names the solver in the diagram ("today",
//! "tsit5", ...). The time is that of a summary-only run on one reused `Simulator` (as a sweep
//! runs them and the benchmarks time them): the fastest of 7 batches of at least 20 ms each,
//! after a warm-up. The errors are those of `accuracy.rs`: each summary value's distance from its
//! converged value divided by `max(|converged|, scale)`; the CSV gives their median and largest
//! over the design's values, and a few values' own.
//!
//! Set `AIRBAG_WP_DESIGNS` (comma-separated preset files) or `AIRBAG_WP_RTOLS` to change the
//! defaults (`lee-1991-box.ron,tl-stream-2509.ron,tl-stream-level.ron,tl-stream-drift.ron`,
//! half decades from 1e-4 to 1e-10).

#[path = "../converged/mod.rs"]
mod converged;

use airbag_core::RunOptions;
use airbag_core::document::presets::preset;
use airbag_core::run::simulation::Simulator;
use converged::{Verdicts, median, normalized, read_fixture, values};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// The designs of the diagrams.
const DESIGNS: [&str; 4] = [
    "lee-1991-box.ron",
    "tl-stream-2509.ron",
    "tl-stream-level.ron",
    "tl-stream-drift.ron",
];

/// Values whose own errors the CSV carries (empty where a design has none).
const NAMED: [&str; 6] = [
    "peak_g",
    "work_j",
    "end_time_s",
    "max_pitch_deg",
    "tip_margin_m",
    "seat_peak_g",
];

/// Batches timed per point, and the shortest batch.
const BATCHES: usize = 7;
const MIN_BATCH: Duration = Duration::from_millis(20);

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let label = args.first().map_or("today", String::as_str).to_owned();
    let out = args.get(1).cloned().unwrap_or_else(|| {
        format!(
            "{}/../docs/performance/work-precision-{label}.csv",
            env!("CARGO_MANIFEST_DIR")
        )
    });
    let designs: Vec<String> = std::env::var("AIRBAG_WP_DESIGNS")
        .map(|s| s.split(',').map(str::to_owned).collect())
        .unwrap_or_else(|_| DESIGNS.iter().map(|s| (*s).to_owned()).collect());
    let rtols: Vec<f64> = std::env::var("AIRBAG_WP_RTOLS")
        .map(|s| s.split(',').map(|r| r.parse().expect("rtol")).collect())
        .unwrap_or_else(|_| {
            (0..=12)
                .map(|k| 10f64.powf(-4.0 - 0.5 * k as f64))
                .collect()
        });
    let fixture = read_fixture();

    let mut csv = String::from(
        "label,design,rtol,time_us,steps,rejected,rhs_evals,events,verdicts_agree,err_median,err_max,err_max_value",
    );
    for k in NAMED {
        write!(csv, ",err_{k}").unwrap();
    }
    csv.push('\n');
    for name in &designs {
        let conv = fixture
            .cases
            .get(&format!("preset/{name}"))
            .unwrap_or_else(|| panic!("{name}: not in the converged fixture"));
        for &rtol in &rtols {
            let mut d = preset(name).expect("known preset").expect("preset parses");
            d.solver.rtol = rtol;
            let mut sim = Simulator::new();
            let run = |sim: &mut Simulator| {
                sim.run(black_box(&d), RunOptions { trace: false })
                    .expect("runs")
            };
            let summary = run(&mut sim).summary;
            let now = values(&summary);
            let mut errs: Vec<(f64, &str)> = conv
                .values
                .iter()
                .map(|(k, c)| (normalized(k, now[k], c.value), k.as_str()))
                .collect();
            let (worst, worst_key) = errs
                .iter()
                .copied()
                .fold((0.0, ""), |a, b| if b.0 > a.0 { b } else { a });
            let mut all: Vec<f64> = errs.iter().map(|e| e.0).collect();
            let med = median(&mut all);
            errs.sort_by(|a, b| a.1.cmp(b.1));
            let time_us = time(|| {
                black_box(run(&mut sim));
            });
            let s = summary.stats;
            let agree = Verdicts::of(&summary) == conv.verdicts;
            write!(
                csv,
                "{label},{name},{rtol:e},{time_us:.3},{},{},{},{},{agree},{med:e},{worst:e},{worst_key}",
                s.steps, s.rejected_steps, s.rhs_evals, s.events
            )
            .unwrap();
            for k in NAMED {
                match conv.values.get(k) {
                    Some(c) => write!(csv, ",{:e}", normalized(k, now[k], c.value)).unwrap(),
                    None => csv.push(','),
                }
            }
            csv.push('\n');
            eprintln!(
                "{name} rtol {rtol:.1e}: {time_us:9.1} µs, {} steps, {} rejected, median error {med:.2e}, largest {worst:.2e} ({worst_key})",
                s.steps, s.rejected_steps
            );
        }
    }
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir).expect("output folder");
    }
    std::fs::write(&out, csv).expect("writes the CSV");
    eprintln!("wrote {out}");
}

/// Time per call of `f` (µs): the fastest of [`BATCHES`] batches of at least [`MIN_BATCH`].
fn time(mut f: impl FnMut()) -> f64 {
    // Warm-up, and the batch size.
    let start = Instant::now();
    let mut n = 0u32;
    while start.elapsed() < MIN_BATCH {
        f();
        n += 1;
    }
    let mut best = f64::INFINITY;
    for _ in 0..BATCHES {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / f64::from(n));
    }
    best * 1e6
}
