//! `airbag sweep` and `airbag optimize`: the design-space search of the paper's section 1.12.

use crate::batch;
use crate::failure::Failure;
use crate::input::read_base_design;
use airbag_core::Design;
use airbag_core::document::io::{self, Format};
use airbag_core::run::outputs::{self, Output};
use airbag_core::study::optimize::{OptimizeSettings, optimize};
use airbag_core::study::sweep::{
    Objective, Outcome, SweepControl, SweepReport, SweepRow, SweepSpec, run_sweep,
};
use airbag_core::study::sweep_csv;
use airbag_core::study::sweep_shard::{merge_sweep_reports, run_sweep_range};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `airbag sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Sweep spec (RON or JSON) naming its base design, e.g. presets/tl-stream-sweep.ron.
    pub file: PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write every grid point (values, outcome and metrics) as CSV to this file.
    #[arg(long, value_name = "OUT")]
    pub csv: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// How many of the best rows to print.
    #[arg(long, default_value_t = 10)]
    pub top: usize,
    /// Rank by this objective instead of the spec's.
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Print progress and ETA on stderr (on by default when stderr is a terminal).
    #[arg(long)]
    pub progress: bool,
    /// Run only shard I of N of the grid (0 <= I < N; default from SLURM_ARRAY_TASK_ID minus
    /// SLURM_ARRAY_TASK_MIN, and SLURM_ARRAY_TASK_COUNT, when set); with --json it prints a
    /// part for `airbag merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
}

/// What `--json` of a sweep shard carries: `kind` tells `airbag merge` what it reads.
pub const SWEEP_PART_KIND: &str = "airbag-sweep-part";

/// The objectives, as command-line values.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ObjectiveArg {
    /// Largest work W.
    MaxWork,
    /// Largest W / W_ideal.
    MaxWorkRatio,
    /// Lowest peak deceleration.
    MinPeakG,
    /// Lowest peak gauge pressure.
    MinPeakPressure,
    /// Shortest time above the g threshold.
    MinTimeAbove,
}

impl From<ObjectiveArg> for Objective {
    fn from(o: ObjectiveArg) -> Self {
        match o {
            ObjectiveArg::MaxWork => Objective::MaxWork,
            ObjectiveArg::MaxWorkRatio => Objective::MaxWorkRatio,
            ObjectiveArg::MinPeakG => Objective::MinPeakG,
            ObjectiveArg::MinPeakPressure => Objective::MinPeakPressure,
            ObjectiveArg::MinTimeAbove => Objective::MinTimeAboveThreshold,
        }
    }
}

/// Arguments of `airbag optimize`.
#[derive(clap::Args)]
pub struct OptimizeArgs {
    /// Sweep spec (RON or JSON): the grid gives the bounds and the starting point.
    pub file: PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Worker threads for the grid (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Most Nelder–Mead iterations.
    #[arg(long, default_value_t = 300)]
    pub max_iters: u64,
    /// Optimise this objective instead of the spec's.
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
}

/// Loads a sweep spec and its base design (relative to the spec's folder).
fn load(file: &Path, objective: Option<ObjectiveArg>) -> Result<(SweepSpec, Design), Failure> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| Failure::usage(format!("cannot read {}: {e}", file.display())))?;
    let mut spec: SweepSpec = io::parse(
        &text,
        Format::from_path(file),
        Some(&file.display().to_string()),
    )
    .map_err(|e| Failure::usage(e.to_string()))?;
    if let Some(o) = objective {
        spec.objective = o.into();
    }
    let base = read_base_design(file, spec.design.as_deref(), "sweep")?;
    Ok((spec, base))
}

fn row_json(paths: &[String], r: &SweepRow) -> serde_json::Value {
    let params: serde_json::Map<String, serde_json::Value> = paths
        .iter()
        .zip(&r.values)
        .map(|(p, v)| (p.clone(), serde_json::json!(v)))
        .collect();
    let mut o = serde_json::json!({ "index": r.index, "parameters": params });
    match &r.outcome {
        Outcome::Ran(m) => {
            if let Some(obj) = o.as_object_mut() {
                for (k, v) in m.named() {
                    obj.insert(k.into(), serde_json::json!(v));
                }
                obj.insert("oscillating".into(), m.oscillating.into());
                obj.insert("valid".into(), m.valid.into());
            }
        }
        Outcome::Invalid(e) | Outcome::Failed(e) => {
            o["error"] = serde_json::json!(e);
        }
    }
    o
}

/// `airbag sweep`.
pub fn run_sweep_cmd(args: SweepArgs) -> Result<(), Failure> {
    let (spec, base) = load(&args.file, args.objective)?;
    let pool = batch::pool(args.threads)?;
    let control = SweepControl::default();
    // The CSV streams to a temporary file beside the target, renamed at the end.
    let mut csv = batch::csv_out(args.csv.as_deref())?;
    if let Some(c) = csv.as_mut() {
        let paths: Vec<String> = spec.parameters.iter().map(|p| p.path.clone()).collect();
        c.write(&sweep_csv::header(&paths));
    }
    let started = Instant::now();
    let grid_total = airbag_core::study::sweep::Grid::new(&base, &spec)
        .map(|g| g.len())
        .unwrap_or(0);
    let shard = batch::shard_of(args.shard.as_deref())?;
    let range = match shard {
        Some((i, n)) => {
            let at = |k: u64| (k as u128 * grid_total as u128 / n as u128) as usize;
            at(i)..at(i + 1)
        }
        None => 0..grid_total,
    };
    let show_progress = args.progress || std::io::stderr().is_terminal();
    let report = batch::with_progress(&control, show_progress, range.len(), "designs", || {
        let mut write_rows = |rows: &[SweepRow]| {
            if let Some(c) = csv.as_mut() {
                let mut chunk = String::new();
                rows.iter()
                    .for_each(|r| sweep_csv::write_row(&mut chunk, r));
                c.write(&chunk);
            }
        };
        pool.install(|| match shard {
            // Unsharded: the whole grid, exactly as before.
            None => run_sweep(&base, &spec, &control, &mut write_rows),
            Some(_) => run_sweep_range(&base, &spec, range.clone(), &control, &mut write_rows),
        })
    })
    .map_err(|e| Failure::usage(format!("{}: {e}", args.file.display())))?;
    let elapsed = started.elapsed().as_secs_f64();
    if let Some(c) = csv {
        c.finish()?;
    }
    if let Some((i, n)) = shard
        && args.json
    {
        let v = serde_json::json!({
            "kind": SWEEP_PART_KIND,
            "shard": [i, n],
            "range": [range.start, range.end],
            "spec": spec,
            "report": report,
            "elapsed_s": elapsed,
        });
        println!("{v}");
    } else if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&sweep_json(&spec, &report, elapsed)).unwrap_or_default()
        );
    } else {
        print_report(&spec, &report, args.top, elapsed);
    }
    Ok(())
}

/// The sweep's `--json` object.
fn sweep_json(spec: &SweepSpec, report: &SweepReport, elapsed: f64) -> serde_json::Value {
    let best: Vec<_> = report
        .best
        .iter()
        .map(|r| row_json(&report.paths, r))
        .collect();
    serde_json::json!({
        "name": spec.name,
        "total": report.total,
        "evaluated": report.evaluated,
        "valid": report.valid,
        "invalid_designs": report.invalid_designs,
        "failed_runs": report.failed_runs,
        "oscillating": report.oscillating,
        "cancelled": report.cancelled,
        "objective": format!("{:?}", spec.objective),
        "best": best,
        "elapsed_s": elapsed,
    })
}

/// `airbag merge` of sweep parts: prints what the unsharded `sweep --json` prints.
pub fn merge_parts(parts: Vec<batch::PartText<'_>>, elapsed: f64) -> Result<(), Failure> {
    let mut spec: Option<SweepSpec> = None;
    let mut reports = Vec::new();
    let mut ranges = Vec::new();
    for (p, text) in parts {
        let bad = |e: serde_json::Error| Failure::usage(format!("{}: {e}", p.display()));
        let v: serde_json::Value = serde_json::from_str(&text).map_err(bad)?;
        let s: SweepSpec = serde_json::from_value(v["spec"].clone()).map_err(bad)?;
        let r: SweepReport = serde_json::from_value(v["report"].clone()).map_err(bad)?;
        let range: [usize; 2] = serde_json::from_value(v["range"].clone()).map_err(bad)?;
        if spec.as_ref().is_some_and(|x| *x != s) {
            return Err(Failure::usage(format!(
                "merge: {} is a part of another sweep",
                p.display()
            )));
        }
        spec = Some(s);
        reports.push(r);
        ranges.push(range);
    }
    let Some(spec) = spec else {
        return Err(Failure::usage("merge: no parts"));
    };
    ranges.sort_unstable();
    let covered = ranges.windows(2).all(|w| w[0][1] == w[1][0]);
    let report = merge_sweep_reports(&reports, spec.keep_best)
        .filter(|_| covered)
        .ok_or_else(|| {
            Failure::usage("merge: the parts overlap, leave gaps or are of different grids")
        })?;
    if ranges.first().is_some_and(|r| r[0] != 0)
        || ranges.last().is_some_and(|r| r[1] != report.total)
    {
        eprintln!(
            "airbag: merge: the parts cover grid points {}..{} of {}",
            ranges[0][0],
            ranges[ranges.len() - 1][1],
            report.total
        );
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&sweep_json(&spec, &report, elapsed)).unwrap_or_default()
    );
    Ok(())
}

fn print_report(spec: &SweepSpec, r: &SweepReport, top: usize, elapsed: f64) {
    println!("{}", spec.name);
    println!(
        "  evaluated {} of {} in {:.3} s: {} valid, {} invalid designs, {} failed runs, {} filtered as oscillating",
        r.evaluated, r.total, elapsed, r.valid, r.invalid_designs, r.failed_runs, r.oscillating
    );
    println!("  best by {:?}:", spec.objective);
    for row in r.best.iter().take(top) {
        let Some(m) = row.metrics() else { continue };
        let vals: Vec<String> = r
            .paths
            .iter()
            .zip(&row.values)
            .map(|(p, v)| format!("{}={v}", short(p)))
            .collect();
        let v = |o: &Output| m.value(o).unwrap_or(f64::NAN);
        println!(
            "  #{:<5} W {:>8.0} J  n {:>6.2} g  p {:>6.0} Pa  s_end {:.3} m  v_end {:>6.2} m/s  {}",
            row.index,
            v(&outputs::WORK),
            v(&outputs::PEAK_G),
            v(&outputs::PEAK_PRESSURE),
            v(&outputs::END_HEIGHT),
            v(&outputs::END_VELOCITY),
            vals.join(" ")
        );
    }
}

/// The last two segments of a path, for compact tables.
fn short(path: &str) -> String {
    let parts: Vec<&str> = path.split('.').collect();
    parts[parts.len().saturating_sub(2)..].join(".")
}

/// `airbag optimize`.
pub fn run_optimize_cmd(args: OptimizeArgs) -> Result<(), Failure> {
    let (spec, base) = load(&args.file, args.objective)?;
    let pool = batch::pool(args.threads)?;
    let sweep = pool
        .install(|| run_sweep(&base, &spec, &SweepControl::default(), |_| {}))
        .map_err(|e| Failure::usage(format!("{}: {e}", args.file.display())))?;
    let settings = OptimizeSettings {
        max_iters: args.max_iters,
        ..OptimizeSettings::default()
    };
    let started = Instant::now();
    let r = optimize(&base, &spec, &sweep, &settings)
        .map_err(|e| Failure::invalid(vec![e.to_string()]))?;
    let elapsed = started.elapsed().as_secs_f64();
    let best_row = SweepRow {
        index: 0,
        values: r.best_values.clone(),
        outcome: r.best.clone(),
    };
    if args.json {
        let mut best = row_json(&r.paths, &best_row);
        if let Some(o) = best.as_object_mut() {
            o.remove("index");
        }
        let start: serde_json::Map<String, serde_json::Value> = r
            .paths
            .iter()
            .zip(&r.start_values)
            .map(|(p, v)| (p.clone(), serde_json::json!(v)))
            .collect();
        let v = serde_json::json!({
            "name": spec.name,
            "evaluated": sweep.evaluated + r.evaluations,
            "grid_evaluated": sweep.evaluated,
            "valid": sweep.valid,
            "optimizer_evaluations": r.evaluations,
            "iterations": r.iterations,
            "start": { "parameters": start, "objective": r.start_objective },
            "best": [best],
            "gain": r.gain,
            "elapsed_s": elapsed,
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        println!("{}", spec.name);
        println!(
            "  grid: {} evaluated, {} valid; Nelder–Mead: {} iterations, {} runs in {:.3} s",
            sweep.evaluated, sweep.valid, r.iterations, r.evaluations, elapsed
        );
        println!(
            "  objective {:?}: grid best {:.6} -> optimum {:.6} ({:+.3} %)",
            spec.objective,
            r.start_objective,
            r.best_objective,
            100.0 * r.gain
        );
        for ((p, a), b) in r.paths.iter().zip(&r.start_values).zip(&r.best_values) {
            println!("  {p:<45} {a:>12.6} -> {b:>12.6}");
        }
        if let Some(m) = best_row.metrics() {
            let v = |o: &Output| m.value(o).unwrap_or(f64::NAN);
            println!(
                "  optimum: W {:.0} J, n_max {:.3} g, p_max {:.0} Pa, s_end {:.3} m, v_end {:.3} m/s",
                v(&outputs::WORK),
                v(&outputs::PEAK_G),
                v(&outputs::PEAK_PRESSURE),
                v(&outputs::END_HEIGHT),
                v(&outputs::END_VELOCITY)
            );
        }
    }
    Ok(())
}
