//! `airbag sweep` and `airbag optimize`: the design-space search of the paper's section 1.12.

use crate::failure::Failure;
use crate::input::read_base_design;
use airbag_core::Design;
use airbag_core::document::io::{self, Format};
use airbag_core::study::optimize::{OptimizeSettings, optimize};
use airbag_core::study::sweep::{
    Objective, Outcome, SweepControl, SweepReport, SweepRow, SweepSpec, run_sweep,
};
use airbag_core::study::sweep_shard::{merge_sweep_reports, run_sweep_range};
use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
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

pub(crate) fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(Failure::usage("--threads must be at least 1"));
        }
        b = b.num_threads(n);
    }
    b.build()
        .map_err(|e| Failure::usage(format!("cannot start threads: {e}")))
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

fn csv_row(out: &mut String, r: &SweepRow) {
    for v in &r.values {
        let _ = write!(out, "{v},");
    }
    match &r.outcome {
        Outcome::Ran(m) => {
            let _ = writeln!(
                out,
                "ran,{},{},{},{},{},{},{},{},{},",
                m.work_j,
                m.work_ratio,
                m.peak_g,
                m.peak_pressure_pa,
                m.end_height_m,
                m.end_velocity_mps,
                m.time_above_threshold_s,
                m.oscillating,
                m.valid
            );
        }
        Outcome::Invalid(e) | Outcome::Failed(e) => {
            let kind = if matches!(r.outcome, Outcome::Invalid(_)) {
                "invalid"
            } else {
                "failed"
            };
            let _ = writeln!(out, "{kind},,,,,,,,,false,\"{}\"", e.replace('"', "'"));
        }
    }
}

/// A CSV written to a temporary file and renamed over the target when complete.
pub(crate) struct CsvOut {
    path: PathBuf,
    tmp: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    error: Option<std::io::Error>,
}

impl CsvOut {
    pub(crate) fn create(path: &Path) -> Result<Self, Failure> {
        let name = path
            .file_name()
            .map_or("sweep.csv".into(), |n| n.to_string_lossy());
        let tmp = path
            .parent()
            .unwrap_or(Path::new("."))
            .join(format!(".{name}.tmp-{}", std::process::id()));
        let file = std::fs::File::create(&tmp)
            .map_err(|e| Failure::invalid(vec![format!("cannot write {}: {e}", path.display())]))?;
        Ok(Self {
            path: path.to_owned(),
            tmp,
            out: std::io::BufWriter::new(file),
            error: None,
        })
    }

    pub(crate) fn write(&mut self, text: &str) {
        if self.error.is_none()
            && let Err(e) = self.out.write_all(text.as_bytes())
        {
            self.error = Some(e);
        }
    }

    pub(crate) fn finish(mut self) -> Result<(), Failure> {
        let result = match self.error.take() {
            Some(e) => Err(e),
            None => self
                .out
                .flush()
                .and_then(|()| self.out.get_ref().sync_all())
                .and_then(|()| std::fs::rename(&self.tmp, &self.path)),
        };
        result.map_err(|e| {
            let _ = std::fs::remove_file(&self.tmp);
            Failure::invalid(vec![format!("cannot write {}: {e}", self.path.display())])
        })
    }
}

/// Prints `evaluated/total, rate, ETA` to stderr twice a second until `done` is set.
pub(crate) fn progress_loop(
    control: &SweepControl,
    done: &std::sync::atomic::AtomicBool,
    total: usize,
    started: Instant,
) {
    use std::sync::atomic::Ordering;
    let mut last = 0;
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(500));
        let n = control.done.load(Ordering::Relaxed);
        if n == last {
            continue;
        }
        last = n;
        let t = started.elapsed().as_secs_f64();
        let rate = n as f64 / t.max(1e-9);
        let eta = (total.saturating_sub(n)) as f64 / rate.max(1e-9);
        eprint!(
            "\r  {n}/{total} ({:.1} %), {rate:.0} designs/s, ETA {eta:.0} s   ",
            100.0 * n as f64 / total.max(1) as f64
        );
    }
    if last > 0 {
        eprintln!();
    }
}

/// `airbag sweep`.
pub fn run_sweep_cmd(args: SweepArgs) -> Result<(), Failure> {
    let (spec, base) = load(&args.file, args.objective)?;
    let pool = pool(args.threads)?;
    let control = SweepControl::default();
    // The CSV streams to a temporary file beside the target, renamed at the end: memory stays
    // flat however large the grid, and a failed run leaves any previous file as it was.
    let mut csv = match &args.csv {
        Some(path) => Some(CsvOut::create(path)?),
        None => None,
    };
    if let Some(c) = csv.as_mut() {
        let mut h = String::new();
        for p in &spec.parameters {
            let _ = write!(h, "{},", p.path);
        }
        h.push_str("outcome,work [J],work ratio [-],peak g [g],peak pressure [Pa],end height [m],end velocity [m/s],time above threshold [s],oscillating,valid,error\n");
        c.write(&h);
    }
    let started = Instant::now();
    let grid_total = airbag_core::study::sweep::Grid::new(&base, &spec)
        .map(|g| g.len())
        .unwrap_or(0);
    let shard = crate::dispersion_cmd::shard_of(args.shard.as_deref())?;
    let range = match shard {
        Some((i, n)) => {
            let at = |k: u64| (k as u128 * grid_total as u128 / n as u128) as usize;
            at(i)..at(i + 1)
        }
        None => 0..grid_total,
    };
    let total = range.len();
    let show_progress = args.progress || std::io::stderr().is_terminal();
    let done_flag = std::sync::atomic::AtomicBool::new(false);
    let report = std::thread::scope(|scope| {
        if show_progress {
            let (control, done_flag) = (&control, &done_flag);
            scope.spawn(move || progress_loop(control, done_flag, total, started));
        }
        let mut write_rows = |rows: &[SweepRow]| {
            if let Some(c) = csv.as_mut() {
                let mut chunk = String::new();
                rows.iter().for_each(|r| csv_row(&mut chunk, r));
                c.write(&chunk);
            }
        };
        let r = pool.install(|| match shard {
            // Unsharded: the whole grid, exactly as before.
            None => run_sweep(&base, &spec, &control, &mut write_rows),
            Some(_) => run_sweep_range(&base, &spec, range.clone(), &control, &mut write_rows),
        });
        done_flag.store(true, std::sync::atomic::Ordering::Relaxed);
        r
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
pub fn merge_parts(
    values: Vec<(&PathBuf, serde_json::Value)>,
    elapsed: f64,
) -> Result<(), Failure> {
    let mut spec: Option<SweepSpec> = None;
    let mut reports = Vec::new();
    let mut ranges = Vec::new();
    for (p, v) in values {
        let bad = |e: serde_json::Error| Failure::usage(format!("{}: {e}", p.display()));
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
        println!(
            "  #{:<5} W {:>8.0} J  n {:>6.2} g  p {:>6.0} Pa  s_end {:.3} m  v_end {:>6.2} m/s  {}",
            row.index,
            m.work_j,
            m.peak_g,
            m.peak_pressure_pa,
            m.end_height_m,
            m.end_velocity_mps,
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
    let pool = pool(args.threads)?;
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
            println!(
                "  optimum: W {:.0} J, n_max {:.3} g, p_max {:.0} Pa, s_end {:.3} m, v_end {:.3} m/s",
                m.work_j, m.peak_g, m.peak_pressure_pa, m.end_height_m, m.end_velocity_mps
            );
        }
    }
    Ok(())
}
