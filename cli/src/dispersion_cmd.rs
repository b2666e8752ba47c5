//! `airbag dispersion` and `airbag merge`: landing dispersions, split into shards (e.g. SLURM
//! array tasks) and merged back into exactly the single run's result.

use crate::batch;
use crate::failure::Failure;
use crate::input::{read_base_design, read_design};
use airbag_core::Design;
use airbag_core::document::io::{self, Format};
use airbag_core::study::dispersion::{
    DispersionPart, DispersionReport, DispersionSpec, Output, Status, Study, analyse, merge,
    run_range, shard_range,
};
use airbag_core::study::dispersion_defaults::default_spec;
use airbag_core::study::sweep::SweepControl;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `--json` of a shard carries: `kind` tells `airbag merge` what it reads.
pub const PART_KIND: &str = "airbag-dispersion-part";

/// Arguments of `airbag dispersion`.
#[derive(clap::Args)]
pub struct DispersionArgs {
    /// Dispersion spec (RON or JSON) naming its base design, e.g.
    /// presets/tl-stream-dispersion.ron; with `--defaults`, a design.
    pub file: PathBuf,
    /// FILE is a design: disperse its default inputs (impact speed and mass ±5 %, the vents'
    /// c_D ±0.05 at 2σ, the landing site 0–1500 m above its elevation; the workbench's
    /// dispersion window starts from the same), 1000 Monte-Carlo samples unless --samples.
    #[arg(long)]
    pub defaults: bool,
    /// Number of samples (replaces the spec's).
    #[arg(long, value_name = "N")]
    pub samples: Option<u64>,
    /// Seed (replaces the spec's).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Print one JSON object instead of a table (a shard prints its raw part for `merge`).
    #[arg(long)]
    pub json: bool,
    /// Write every sample (index, inputs, status, outputs, failed criteria) as CSV.
    #[arg(long, value_name = "OUT")]
    pub csv: Option<PathBuf>,
    /// Run only shard I of N (0 <= I < N; default from SLURM_ARRAY_TASK_ID minus
    /// SLURM_ARRAY_TASK_MIN, and SLURM_ARRAY_TASK_COUNT, when set).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Print progress and ETA on stderr (on by default when stderr is a terminal).
    #[arg(long)]
    pub progress: bool,
    /// Write the worst samples as designs (`sample-INDEX.ron`) into this folder.
    #[arg(long, value_name = "DIR")]
    pub worst_dir: Option<PathBuf>,
}

/// Loads a dispersion spec and its base design (relative to the spec's folder).
fn load(file: &Path) -> Result<(DispersionSpec, Design), Failure> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| Failure::usage(format!("cannot read {}: {e}", file.display())))?;
    let spec: DispersionSpec = io::parse(
        &text,
        Format::from_path(file),
        Some(&file.display().to_string()),
    )
    .map_err(|e| Failure::usage(e.to_string()))?;
    let base = read_base_design(file, spec.design.as_deref(), "study")?;
    Ok((spec, base))
}

fn status_str(s: Status) -> &'static str {
    match s {
        Status::Ran => "ran",
        Status::Invalid => "invalid",
        Status::Failed => "failed",
    }
}

/// The report as the documented JSON object (plus `elapsed_s`).
pub fn report_json(r: &DispersionReport, elapsed_s: f64) -> serde_json::Value {
    let mut v = serde_json::to_value(r).unwrap_or_default();
    if let Some(o) = v.as_object_mut() {
        o.insert("elapsed_s".into(), serde_json::json!(elapsed_s));
    }
    v
}

/// `airbag dispersion`.
pub fn run(args: DispersionArgs) -> Result<(), Failure> {
    let (mut spec, base) = if args.defaults {
        let base = read_design(&args.file.display().to_string())?;
        base.validate().map_err(|p| {
            Failure::invalid(
                p.0.iter()
                    .map(|p| format!("{}: {p}", args.file.display()))
                    .collect(),
            )
        })?;
        (default_spec(&base), base)
    } else {
        load(&args.file)?
    };
    if let Some(n) = args.samples {
        spec.samples = n;
    }
    if let Some(s) = args.seed {
        spec.seed = s;
    }
    let shard = batch::shard_of(args.shard.as_deref())?;
    let pool = batch::pool(args.threads)?;
    let study = Study::new(&base, &spec)
        .map_err(|e| Failure::usage(format!("{}: {e}", args.file.display())))?;
    let range = match shard {
        Some((i, n)) => {
            shard_range(spec.samples, i, n).map_err(|e| Failure::usage(e.to_string()))?
        }
        None => 0..spec.samples,
    };
    let mut csv = batch::csv_out(args.csv.as_deref())?;
    if let Some(c) = csv.as_mut() {
        let mut h = String::from("index,");
        for p in &spec.parameters {
            let _ = write!(h, "{},", p.path);
        }
        h.push_str("status,");
        for o in Output::ALL {
            let _ = write!(h, "{} [{}],", o.key(), o.unit());
        }
        h.push_str("failed\n");
        c.write(&h);
    }
    let control = SweepControl::default();
    let started = Instant::now();
    let total = (range.end - range.start) as usize;
    let show_progress = args.progress || std::io::stderr().is_terminal();
    let part = batch::with_progress(&control, show_progress, total, "samples", || {
        pool.install(|| {
            run_range(&study, range.clone(), &control, |chunk| {
                if let Some(c) = csv.as_mut() {
                    let mut out = String::new();
                    for s in chunk {
                        let _ = write!(out, "{},", s.index);
                        for v in study.inputs(s.index) {
                            let _ = write!(out, "{v},");
                        }
                        let _ = write!(out, "{},", status_str(s.status));
                        for v in s.outputs {
                            if v.is_finite() {
                                let _ = write!(out, "{v},");
                            } else {
                                out.push(',');
                            }
                        }
                        let failed: Vec<&str> = study
                            .criteria()
                            .iter()
                            .enumerate()
                            .filter(|(k, _)| s.failed & (1 << k) != 0)
                            .map(|(_, c)| c.as_str())
                            .collect();
                        let _ = writeln!(out, "{}", failed.join(" "));
                    }
                    c.write(&out);
                }
            })
        })
    });
    let elapsed = started.elapsed().as_secs_f64();
    if let Some(c) = csv {
        c.finish()?;
    }
    if let Some((i, n)) = shard {
        let v = serde_json::json!({
            "kind": PART_KIND,
            "shard": [i, n],
            "part": part,
            "elapsed_s": elapsed,
        });
        if args.json {
            println!("{v}");
        } else {
            eprintln!(
                "airbag: shard {i}/{n}: samples {}..{} done in {elapsed:.2} s; print with --json to merge",
                part.start,
                part.start + part.evaluated
            );
        }
        return Ok(());
    }
    let report = analyse(&part).map_err(|e| Failure::usage(e.to_string()))?;
    if let Some(dir) = &args.worst_dir {
        write_worst(&study, &report, dir)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report, elapsed)).unwrap_or_default()
        );
    } else {
        print_report(&report, elapsed);
    }
    Ok(())
}

/// Writes each worst sample as a design file.
fn write_worst(study: &Study, r: &DispersionReport, dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::invalid(vec![format!("cannot create {}: {e}", dir.display())]))?;
    for w in &r.worst {
        let mut d = study.design(w.index);
        d.name = format!("{} (dispersion sample {})", d.name, w.index);
        let path = dir.join(format!("sample-{}.ron", w.index));
        io::save_design(&path, &d)
            .map_err(|e| Failure::invalid(vec![format!("{}: {e}", path.display())]))?;
    }
    Ok(())
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.4}"))
}

fn print_report(r: &DispersionReport, elapsed: f64) {
    println!("{}", r.name);
    println!(
        "  {} of {} samples ({:?}, seed {}) in {elapsed:.2} s: {} ran, {} invalid designs, {} failed runs",
        r.samples, r.planned, r.sampling, r.seed, r.ran, r.invalid_designs, r.failed_runs
    );
    println!(
        "  {:<28} {:>9} {:>10} {:>23} {:>14}",
        "criterion", "failures", "P(fail)", "Wilson 95 %", "R at 90 % conf"
    );
    for c in &r.criteria {
        println!(
            "  {:<28} {:>9} {:>10.5} [{:>9.5}, {:>9.5}] {:>14.6}",
            c.key, c.failures, c.probability, c.interval[0], c.interval[1], c.reliability_90
        );
    }
    println!(
        "  {:<24} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "output", "p1", "p5", "p50", "p95", "p99"
    );
    for (k, s) in &r.percentiles {
        println!(
            "  {:<24} {:>10} {:>10} {:>10} {:>10} {:>10}",
            format!("{k} [{}]", s.unit),
            fmt_opt(s.p1),
            fmt_opt(s.p5),
            fmt_opt(s.p50),
            fmt_opt(s.p95),
            fmt_opt(s.p99)
        );
    }
    println!("  sensitivity (Spearman rank correlation):");
    for s in &r.sensitivity {
        let list: Vec<String> = s
            .inputs
            .iter()
            .map(|c| format!("{} {}", c.path, fmt_opt(c.rho)))
            .collect();
        println!("    {:<24} {}", s.output, list.join(", "));
    }
    println!("  worst by {}:", r.worst_by);
    for w in r.worst.iter().take(5) {
        let inputs: Vec<String> = w
            .inputs
            .iter()
            .map(|(k, v)| format!("{k}={v:.4}"))
            .collect();
        println!(
            "    #{:<8} {} = {:.4}  {}  failed: {}",
            w.index,
            r.worst_by,
            w.outputs.get(&r.worst_by).copied().unwrap_or(f64::NAN),
            inputs.join(" "),
            if w.failed.is_empty() {
                "-".into()
            } else {
                w.failed.join(" ")
            }
        );
    }
    for (i, e) in &r.errors {
        println!("  sample {i}: {e}");
    }
}

/// `airbag merge` of dispersion parts: prints the single run's report.
pub fn merge_parts(texts: Vec<batch::PartText<'_>>, elapsed: f64) -> Result<(), Failure> {
    #[derive(serde::Deserialize)]
    struct PartFile {
        part: DispersionPart,
    }
    let mut parts = Vec::new();
    for (p, text) in texts {
        let f: PartFile = serde_json::from_str(&text)
            .map_err(|e| Failure::usage(format!("{}: {e}", p.display())))?;
        parts.push(f.part);
    }
    let merged = merge(parts).map_err(|e| Failure::usage(e.to_string()))?;
    if merged.start != 0 || merged.start + merged.evaluated != merged.spec.samples {
        eprintln!(
            "airbag: merge: the parts cover samples {}..{} of {}",
            merged.start,
            merged.start + merged.evaluated,
            merged.spec.samples
        );
    }
    let report = analyse(&merged).map_err(|e| Failure::usage(e.to_string()))?;
    println!(
        "{}",
        serde_json::to_string_pretty(&report_json(&report, elapsed)).unwrap_or_default()
    );
    Ok(())
}
