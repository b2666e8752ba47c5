//! `airbag landing-envelope FILE [--json]`: the landing envelope of a rigid-body design — for
//! each drift direction the largest drift speed that passes every criterion, and the criterion
//! that limits it (`airbag_core::study::landing_envelope`).

use crate::failure::Failure;
use crate::input::read_design;
use crate::params_cmd::apply_sets;
use airbag_core::SimError;
use airbag_core::study::landing_envelope::{
    EnvelopeControl, LandingEnvelope, LandingEnvelopeError, LandingEnvelopeSpec,
    run_landing_envelope,
};
use std::time::Instant;

/// Arguments of `airbag landing-envelope`.
#[derive(clap::Args)]
pub struct LandingEnvelopeArgs {
    /// Design file with a `landing` section (`.ron`, `.json`, or `-` for RON on stdin).
    pub file: String,
    /// Drift directions (degrees, 0 nose-first, 90 to the left), comma-separated; default
    /// 0,15,…,345.
    #[arg(long, value_name = "DEG,DEG,…", value_delimiter = ',')]
    pub directions: Vec<f64>,
    /// Largest drift speed searched (m/s).
    #[arg(long, value_name = "MPS", default_value_t = 12.0)]
    pub max_speed: f64,
    /// Width of the final bracket (m/s).
    #[arg(long, value_name = "MPS", default_value_t = 0.05)]
    pub tolerance: f64,
    /// Step of the coarse scan from zero (m/s).
    #[arg(long, value_name = "MPS", default_value_t = 1.0)]
    pub scan_step: f64,
    /// Set a design parameter first (as `simulate --set`; repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Print one JSON object (keys `directions[].direction_deg`, `max_speed_mps`,
    /// `failing_speed_mps`, `limiting`, `runs`; `runs`, `elapsed_s`, `cancelled`).
    #[arg(long)]
    pub json: bool,
}

/// The spec the arguments ask for.
pub fn spec_of(args: &LandingEnvelopeArgs) -> LandingEnvelopeSpec {
    let mut spec = LandingEnvelopeSpec {
        max_speed_mps: args.max_speed,
        tolerance_mps: args.tolerance,
        scan_step_mps: args.scan_step,
        ..LandingEnvelopeSpec::default()
    };
    if !args.directions.is_empty() {
        spec.directions_deg.clone_from(&args.directions);
    }
    spec
}

/// The envelope as a table, one row per direction.
pub fn to_text(env: &LandingEnvelope) -> String {
    let mut s = format!(
        "{:>9}  {:>13}  {:>11}  limiting criterion\n",
        "direction", "max drift", "fails at"
    );
    for d in &env.directions {
        let speed = |v: Option<f64>| v.map_or("—".to_owned(), |v| format!("{v:.2} m/s"));
        let limiting = if d.limiting.is_empty() {
            format!("none up to {} m/s", env.max_speed_mps)
        } else {
            d.limiting.join(", ")
        };
        s.push_str(&format!(
            "{:>8}°  {:>13}  {:>11}  {limiting}\n",
            d.direction_deg,
            match d.max_speed_mps {
                Some(v) => format!("{v:.2} m/s"),
                None => "fails at 0".into(),
            },
            speed(d.failing_speed_mps),
        ));
    }
    if let Some(w) = env.worst() {
        s.push_str(&format!(
            "worst direction {}°: {}\n",
            w.direction_deg,
            w.max_speed_mps
                .map_or("fails without drift".into(), |v| format!("{v:.2} m/s"))
        ));
    }
    s
}

/// Runs `airbag landing-envelope`. A design without a landing section or an invalid one
/// exits 1; bad spec numbers exit 2.
pub fn run(args: LandingEnvelopeArgs) -> Result<(), Failure> {
    let mut design = read_design(&args.file)?;
    apply_sets(&mut design, &args.set)?;
    let spec = spec_of(&args);
    let start = Instant::now();
    let env =
        run_landing_envelope(&design, &spec, &EnvelopeControl::default(), |_| {}).map_err(|e| {
            match e {
                LandingEnvelopeError::NoLanding => Failure::invalid(vec![e.to_string()]),
                LandingEnvelopeError::Spec(_) => Failure::usage(e.to_string()),
                LandingEnvelopeError::Design(SimError::Invalid(p)) => {
                    Failure::invalid(p.0.iter().map(ToString::to_string).collect())
                }
                LandingEnvelopeError::Design(e) => Failure::invalid(vec![e.to_string()]),
            }
        })?;
    let elapsed = start.elapsed().as_secs_f64();
    if args.json {
        let mut v = serde_json::to_value(&env)
            .map_err(|e| Failure::usage(format!("cannot write JSON: {e}")))?;
        v["elapsed_s"] = serde_json::json!(elapsed);
        println!("{v:#}");
    } else {
        print!("{}", to_text(&env));
        println!(
            "{} simulations in {elapsed:.2} s on {} threads",
            env.runs,
            rayon::current_num_threads()
        );
    }
    Ok(())
}
