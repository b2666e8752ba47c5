//! `airbag`: the headless command line of the airbag workbench.
//!
//! Exit codes: 0 success, 1 invalid design or failed simulation, 2 usage error (bad
//! arguments, unreadable or malformed file). Errors go to stderr, one line each.

use airbag_core::document::io;
use airbag_core::run::outputs;
use airbag_core::{Design, Run, SimError, simulate};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

mod batch;
mod budget_cmd;
mod compare_cmd;
mod dakota_cmd;
mod design_report;
mod dispersion_cmd;
mod envelope_cmd;
mod failure;
mod input;
mod landing_envelope_cmd;
mod outputs_cmd;
mod params_cmd;
mod report_cmd;
mod sweep_cmd;

use airbag_core::document::share::DEFAULT_BASE;
use failure::Failure;
use input::read_design;

/// Simulate vented impact-attenuation airbags (Hájek, Grim & Popela 2023) from the shell.
#[derive(Parser)]
#[command(name = "airbag", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a design and print its summary.
    Simulate {
        /// Design file: `.ron`, `.json`, or `-` for RON on stdin.
        file: String,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// Write the trace as CSV (header of names and units) to this file.
        #[arg(long, value_name = "OUT")]
        csv: Option<PathBuf>,
        /// Set a parameter before validating and simulating, e.g.
        /// `--set solver.output_interval_s=0.0002` or `--set bags[*].vents[lid].min_pressure_pa=5000`
        /// (every selected field gets the value; repeatable; `airbag params` lists the paths).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Write the CSV with one row every SECONDS (t = 0, SECONDS, 2·SECONDS, …), taken from
        /// the solver's dense output (it sets `solver.output_interval_s`), instead of one row
        /// per solver step and event: e.g. 0.0002 for a 5 kHz drop test.
        #[arg(long, value_name = "SECONDS", requires = "csv")]
        interval: Option<f64>,
    },
    /// Check a design; exit 0 when valid, else print every problem and exit 1.
    Validate {
        /// Design file: `.ron`, `.json`, or `-` for RON on stdin.
        file: String,
    },
    /// Run a design-space sweep (grid search) and print the best designs.
    Sweep(sweep_cmd::SweepArgs),
    /// Run a landing dispersion (Monte Carlo or Latin hypercube over dispersed inputs) and
    /// print the failure probabilities, percentiles and sensitivities.
    Dispersion(dispersion_cmd::DispersionArgs),
    /// Merge the `--json` outputs of `dispersion --shard` (or `sweep --shard`) runs into the
    /// result of a single run.
    Merge(batch::MergeArgs),
    /// Run a design for Dakota: read its parameters file (variable descriptors are parameter
    /// paths), write its results file (response descriptors are keys of the output table,
    /// `airbag outputs`).
    Dakota(dakota_cmd::DakotaArgs),
    /// Run a design once per row of a whitespace matrix (SALib, OpenMDAO ExternalCodeComp).
    Eval(dakota_cmd::EvalArgs),
    /// Search continuously (Nelder–Mead) from the best grid point of a sweep.
    Optimize(sweep_cmd::OptimizeArgs),
    /// Print the weight budget of a design (sections 1.13–1.14): fabric, EDF inflation, power,
    /// covers, total mass and the rescue system's share of the MTOW.
    Budget(budget_cmd::BudgetArgs),
    /// The landing envelope of a rigid-body design: for each drift direction the largest drift
    /// speed that passes every criterion, and the criterion that limits it.
    LandingEnvelope(landing_envelope_cmd::LandingEnvelopeArgs),
    /// Print the rescue envelope: the parachute's minimum activation height with and without
    /// the airbag.
    Envelope(envelope_cmd::EnvelopeArgs),
    /// Compare a design's simulation with a measured drop test (CSV): peak, time-of-peak and
    /// RMSE errors per channel.
    Compare(Box<compare_cmd::CompareArgs>),
    /// Run every built-in reference case and print computed against published values.
    ValidateReport(report_cmd::ValidateReportArgs),
    /// Print the parameter table: every path `--set` and sweeps accept, with label, unit and
    /// slider range.
    Params {
        /// Print it as Markdown, with tooltips and sources (what `docs/parameters.md` holds).
        #[arg(long)]
        markdown: bool,
    },
    /// Print the output table: every number a run reports (the keys of `simulate --json`,
    /// the sweep and dispersion outputs, Dakota's and `eval`'s responses), with label and unit.
    Outputs {
        /// Print it as Markdown, with meanings and sources (what `docs/outputs.md` holds).
        #[arg(long)]
        markdown: bool,
    },
    /// Print a link that opens a design in the web workbench (the design is in the link's
    /// `#d=` fragment: deflated RON in URL-safe base64), or with `--decode` the design in a link.
    Share {
        /// Design file: `.ron`, `.json`, or `-` for RON on stdin (with `--decode`: the link).
        file: String,
        /// The web workbench's address the link starts with.
        #[arg(long, value_name = "URL", default_value = DEFAULT_BASE)]
        base: String,
        /// Read FILE as a link and print its design as RON.
        #[arg(long)]
        decode: bool,
    },
    /// List the built-in presets, or print one as RON.
    Presets {
        /// Preset file name to print, e.g. `tl-stream.ron`.
        name: Option<String>,
    },
}

fn main() -> ExitCode {
    // Die quietly on a closed pipe (`airbag ... | head`) like other Unix tools, instead of
    // panicking in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            for l in f.lines {
                eprintln!("airbag: {l}");
            }
            ExitCode::from(f.code)
        }
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Simulate {
            file,
            json,
            csv,
            set,
            interval,
        } => {
            let mut design = read_design(&file)?;
            params_cmd::apply_sets(&mut design, &set)?;
            if interval.is_some() {
                design.solver.output_interval_s = interval;
            }
            let mut run = simulate(&design).map_err(sim_failure)?;
            airbag_core::sizing::crew::append_dri_check(&design, &mut run);
            if let Some(out) = csv {
                let text = match interval {
                    Some(dt) => run.trace.to_csv_rows(run.trace.interval_rows(dt)),
                    None => run.trace.to_csv(),
                };
                io::write_atomic(&out, text.as_bytes())
                    .map_err(|e| Failure::invalid(vec![e.to_string()]))?;
            }
            if json {
                println!("{}", summary_json(&design, &run));
            } else {
                print_table(&design, &run);
            }
            Ok(())
        }
        Command::Validate { file } => {
            let design = read_design(&file)?;
            match design.validate() {
                Ok(()) => {
                    println!("{file}: valid");
                    Ok(())
                }
                Err(p) => Err(Failure::invalid(
                    p.0.iter().map(|p| format!("{file}: {p}")).collect(),
                )),
            }
        }
        Command::Sweep(args) => sweep_cmd::run_sweep_cmd(args),
        Command::Optimize(args) => sweep_cmd::run_optimize_cmd(args),
        Command::Dispersion(args) => dispersion_cmd::run(args),
        Command::Merge(args) => batch::run_merge(
            args,
            &[
                (dispersion_cmd::PART_KIND, dispersion_cmd::merge_parts),
                (sweep_cmd::SWEEP_PART_KIND, sweep_cmd::merge_parts),
            ],
        ),
        Command::Dakota(args) => dakota_cmd::run_dakota(args),
        Command::Eval(args) => dakota_cmd::run_eval(args),
        Command::Budget(args) => budget_cmd::run(args),
        Command::Envelope(args) => envelope_cmd::run(args),
        Command::LandingEnvelope(args) => landing_envelope_cmd::run(args),
        Command::Compare(args) => compare_cmd::run(*args),
        Command::ValidateReport(args) => report_cmd::run(args),
        Command::Params { markdown } => params_cmd::run(markdown),
        Command::Outputs { markdown } => outputs_cmd::run(markdown),
        Command::Share { file, base, decode } => {
            use airbag_core::document::share;
            if decode {
                let design = share::decode(&file).map_err(|e| Failure::usage(e.to_string()))?;
                print!("{}", io::to_string(&design, io::Format::Ron));
            } else {
                let design = read_design(&file)?;
                println!("{}", share::link(&base, &design));
            }
            Ok(())
        }
        Command::Presets { name } => {
            match name {
                None => {
                    for (n, _) in airbag_core::document::presets::PRESETS {
                        println!("{n}");
                    }
                }
                Some(n) => {
                    let (_, text) = airbag_core::document::presets::PRESETS
                        .iter()
                        .find(|(p, _)| *p == n)
                        .ok_or_else(|| Failure::usage(format!("no built-in preset named {n}")))?;
                    print!("{text}");
                }
            }
            Ok(())
        }
    }
}

fn sim_failure(e: SimError) -> Failure {
    match e {
        SimError::Invalid(p) => Failure::invalid(p.0.iter().map(ToString::to_string).collect()),
        other => Failure::invalid(vec![other.to_string()]),
    }
}

/// The summary as one JSON object with the documented keys: the output table's top-level
/// outputs (`null` where the run has none; a landing output only for rigid-body designs), the
/// summary's other fields, the crew-tolerance keys and the landing's nested objects.
fn summary_json(design: &Design, run: &Run) -> String {
    let s = &run.summary;
    let mut v = serde_json::json!({
        "name": design.name,
        "peak_pressure_bag": design.bags.get(s.peak_pressure_bag).map(|b| b.name.clone()),
        "end_reason": s.end_reason.as_str(),
        "end_definition": "the stroke ends when the payload stops (v >= 0), reaches the bottom-out height, or the time limit",
        "oscillating": s.oscillating,
        "passes": s.passes,
        "checks": s.checks,
        "bags": s.bags,
        "energy": s.energy,
        "warnings": s.warnings,
        "stats": s.stats,
    });
    if let Some(o) = v.as_object_mut() {
        o.extend(airbag_core::sizing::crew::simulate_json_fields(design, run));
        if let Some(l) = &s.landing {
            // The landing's keys at the top level (rigid-body designs only).
            if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(l) {
                o.extend(m);
            }
        }
        for out in outputs::TABLE.iter().filter(|o| o.json) {
            let value = out.read_run(s, Some(&run.trace));
            if value.is_none() && out.landing_only() {
                continue;
            }
            let value = match value {
                Some(x) if out.count => serde_json::json!(x as u64),
                Some(x) => serde_json::json!(x),
                None => serde_json::Value::Null,
            };
            o.insert(out.key.to_owned(), value);
        }
    }
    serde_json::to_string_pretty(&v).unwrap_or_default()
}

fn print_table(design: &Design, run: &Run) {
    let s = &run.summary;
    println!("{}", design.name);
    let row = |k: &str, v: String| println!("  {k:<28} {v}");
    row(
        "peak deceleration",
        format!("{:.3} g at {:.4} s", s.peak_g, s.peak_g_time_s),
    );
    row("lowest acceleration", format!("{:.3} g", s.min_g));
    row(
        "peak gauge pressure",
        format!(
            "{:.0} Pa at {:.4} s ({})",
            s.peak_pressure_pa,
            s.peak_pressure_time_s,
            design.bags.get(s.peak_pressure_bag).map_or("", |b| &b.name)
        ),
    );
    row("work W", format!("{:.0} J", s.work_j));
    row(
        "W / ideal absorber",
        format!("{:.3} (ideal {:.0} J)", s.work_ratio, s.ideal_work_j),
    );
    row(
        &format!("time above {} g", s.g_threshold),
        format!("{:.4} s", s.time_above_threshold_s),
    );
    row(
        "end of stroke",
        format!("{} ({})", s.end_reason.as_str(), s.end_reason.describe()),
    );
    row("end time", format!("{:.4} s", s.end_time_s));
    row("end height s_end", format!("{:.4} m", s.end_height_m));
    row(
        "end velocity v_end",
        format!("{:.3} m/s", s.end_velocity_mps),
    );
    if let Some(r) = s.rebound_speed_mps {
        row("rebound speed", format!("{r:.3} m/s"));
    }
    row("lid reopenings", format!("{}", s.lid_reopenings));
    let crew = airbag_core::sizing::crew::crew_tolerance(design, run);
    row(
        "DRI (spine model)",
        format!("{:.2} (limit {})", crew.dri, crew.dri_limit),
    );
    for b in &s.bags {
        for v in &b.vents {
            let burst = v
                .burst_time_s
                .map_or("never opened".to_owned(), |t| format!("opened at {t:.4} s"));
            let lid = match (v.max_lid_angle_deg, v.max_lid_angle_time_s) {
                (Some(a), Some(t)) => format!(", max lid angle {a:.1}° at {t:.4} s"),
                (Some(a), None) => format!(", max lid angle {a:.1}°"),
                _ => String::new(),
            };
            row(
                &format!("vent {}/{}", b.name, v.name),
                format!("{burst}, vented {:.3} kg{lid}", v.vented_mass_kg),
            );
        }
    }
    if let Some(l) = &s.landing {
        row(
            "largest pitch",
            format!("{:.2}° at {:.4} s", l.max_pitch_deg, l.max_pitch_time_s),
        );
        row(
            "largest roll",
            format!("{:.2}° at {:.4} s", l.max_roll_deg, l.max_roll_time_s),
        );
        row(
            "airframe strike",
            l.strike.as_ref().map_or("none".to_owned(), |st| {
                format!("{} at {:.4} s", st.point, st.time_s)
            }),
        );
        row(
            "tip-over",
            format!(
                "{} (support margin {:.3} m)",
                if l.tipped_over { "TIPPED OVER" } else { "no" },
                l.tip_margin_m
            ),
        );
        row(
            "slide",
            format!(
                "{:.3} m, {:.3} m/s at {:.3} s",
                l.slide_m, l.end_ground_speed_mps, l.landing_end_time_s
            ),
        );
        let dri = airbag_core::run::landing_watch::seat_dri(&run.trace);
        for (k, seat) in l.seats.iter().enumerate() {
            row(
                &format!("seat {}", seat.name),
                format!(
                    "peak {:.2} g at {:.4} s, DRI {}",
                    seat.peak_g,
                    seat.peak_time_s,
                    dri.get(k).map_or("-".to_owned(), |d| format!("{d:.2}"))
                ),
            );
        }
        if let Some(c) = &l.canopy {
            row(
                "canopy pull",
                format!(
                    "peak {:.0} N at {:.4} s, work on the body {:.0} J, {}",
                    c.peak_force_n,
                    c.peak_force_time_s,
                    c.work_j,
                    c.released_time_s
                        .map_or("not released".to_owned(), |t| format!(
                            "released at {t:.3} s"
                        ))
                ),
            );
        }
        let e = &l.landing_energy;
        let canopy = if l.canopy.is_some() {
            format!(" − {:.0} canopy", e.canopy_work_j)
        } else {
            String::new()
        };
        row(
            "landing energy",
            format!(
                "{:.0} J = {:.0} left + {:.0} gas + {:.0} contact + {:.0} friction{canopy} (residual {:.1e})",
                e.initial_j, e.final_j, e.gas_work_j, e.contact_work_j, e.friction_j, e.residual
            ),
        );
    }
    for c in &s.checks {
        let mark = if c.passed { "pass" } else { "FAIL" };
        if c.unit.is_empty() && c.limit == 0.0 {
            // A yes/no check: its label says what happened.
            row(&format!("[{mark}] {}", c.key), c.label.clone());
        } else {
            row(
                &format!("[{mark}] {}", c.key),
                format!("{:.4} (limit {} {})", c.value, c.limit, c.unit),
            );
        }
    }
    for w in &s.warnings {
        row("warning", w.clone());
    }
    row(
        "result",
        (if s.passes { "PASS" } else { "FAIL" }).to_owned(),
    );
    row(
        "solver",
        format!(
            "{} steps, {} rejected, {} evaluations",
            s.stats.steps, s.stats.rejected_steps, s.stats.rhs_evals
        ),
    );
}
