//! `airbag compare DESIGN TEST.csv`: a design's simulation against a measured drop test.

use crate::failure::Failure;
use crate::input::read_design;
use airbag_core::SimError;
use airbag_core::validation::cfc::Cfc;
use airbag_core::validation::droptest::{
    Alignment, ColumnSelector, ImportOptions, PressureReference, load_csv,
};
use airbag_core::validation::metrics::{CompareError, CompareOptions, compare, format_table};
use std::path::PathBuf;

/// Arguments of `airbag compare`.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// Design file: `.ron`, `.json`, or `-` for RON on stdin.
    pub design: String,
    /// Measured drop test: CSV with a header row, e.g. `time [ms],pressure [kPa],acceleration [g]`.
    pub test: PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// With --json, include the aligned measured and the simulated curves (SI).
    #[arg(long)]
    pub curves: bool,
    /// Time column (default: detected, e.g. `time [ms]`).
    #[arg(long, value_name = "NAME[:UNIT]")]
    pub time_col: Option<String>,
    /// Gauge-pressure column, e.g. `p1:kPa` (default: detected).
    #[arg(long, value_name = "NAME[:UNIT]")]
    pub pressure_col: Option<String>,
    /// Acceleration column, e.g. `az:g` (default: detected).
    #[arg(long, value_name = "NAME[:UNIT]")]
    pub accel_col: Option<String>,
    /// Displacement (stroke, down positive) column, e.g. `stroke:mm` (default: detected).
    #[arg(long, value_name = "NAME[:UNIT]")]
    pub displacement_col: Option<String>,
    /// Lid-position column, e.g. `lid:%` (default: detected).
    #[arg(long, value_name = "NAME[:UNIT]")]
    pub lid_col: Option<String>,
    /// Use only the columns named by the options above (no detection from the header).
    #[arg(long)]
    pub no_detect: bool,
    /// Field delimiter: `,`, `;`, `tab` or `|` (default: detected).
    #[arg(long, value_name = "CHAR")]
    pub delimiter: Option<String>,
    /// Numbers use a decimal comma (default: detected).
    #[arg(long)]
    pub decimal_comma: bool,
    /// The pressure column is absolute; the design's ambient pressure is subtracted.
    #[arg(long)]
    pub pressure_absolute: bool,
    /// Flip the sign of the acceleration (accelerometer mounted the other way up).
    #[arg(long)]
    pub accel_negate: bool,
    /// The acceleration is an accelerometer reading (+1 g at rest); 1 g is subtracted.
    #[arg(long)]
    pub accel_includes_gravity: bool,
    /// Put measured time on the simulation's clock: `accel:5g`, `pressure:1000Pa`,
    /// `offset:0.012s` (measured time of touch-down) or `none`.
    #[arg(long, default_value = "none", value_name = "SPEC")]
    pub align: String,
    /// SAE J211 CFC low-pass filter for the acceleration: 60, 180, 600 or 1000.
    #[arg(long, value_name = "CLASS")]
    pub cfc: Option<u32>,
    /// The bag whose pressure was measured (default: the one with the highest peak).
    #[arg(long, value_name = "NAME")]
    pub bag: Option<String>,
    /// Comparison window in seconds after touch-down (default: the simulated stroke).
    #[arg(long, value_name = "FROM:TO")]
    pub window: Option<String>,
}

fn selector(spec: &Option<String>) -> Result<Option<ColumnSelector>, Failure> {
    spec.as_deref()
        .map(ColumnSelector::parse)
        .transpose()
        .map_err(|e| Failure::usage(e.to_string()))
}

/// Runs `airbag compare`.
pub fn run(args: CompareArgs) -> Result<(), Failure> {
    let design = read_design(&args.design)?;
    let mut options = ImportOptions {
        decimal_comma: args.decimal_comma.then_some(true),
        ..ImportOptions::default()
    };
    options.delimiter = match args.delimiter.as_deref() {
        None => None,
        Some("tab" | "\\t" | "\t") => Some('\t'),
        Some(d) if d.chars().count() == 1 => d.chars().next(),
        Some(d) => {
            return Err(Failure::usage(format!(
                "--delimiter `{d}`: give one character, or `tab`"
            )));
        }
    };
    let m = &mut options.mapping;
    m.time = selector(&args.time_col)?;
    m.pressure = selector(&args.pressure_col)?;
    m.acceleration = selector(&args.accel_col)?;
    m.displacement = selector(&args.displacement_col)?;
    m.lid_position = selector(&args.lid_col)?;
    m.auto_detect = !args.no_detect;
    m.negate_acceleration = args.accel_negate;
    m.acceleration_includes_gravity = args.accel_includes_gravity;
    if args.pressure_absolute {
        m.pressure_reference = PressureReference::Absolute {
            ambient_pa: design.environment.ambient.conditions().0,
        };
    }
    let test = load_csv(&args.test, &options).map_err(|e| Failure::usage(e.to_string()))?;
    let alignment = Alignment::parse(&args.align).map_err(|e| Failure::usage(e.to_string()))?;
    let filter = args
        .cfc
        .map(Cfc::from_class)
        .transpose()
        .map_err(|e| Failure::usage(format!("--cfc: {e}")))?;
    let window_s = match args.window.as_deref() {
        None => None,
        Some(w) => {
            let parsed = w
                .split_once(':')
                .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)));
            Some(parsed.ok_or_else(|| {
                Failure::usage(format!(
                    "--window `{w}`: expected FROM:TO in seconds, e.g. 0:0.2"
                ))
            })?)
        }
    };
    let compare_options = CompareOptions {
        alignment,
        filter,
        bag: args.bag,
        window_s,
    };
    let comparison = compare(&design, &test, &compare_options).map_err(|e| match e {
        CompareError::Simulation(SimError::Invalid(p)) => {
            Failure::invalid(p.0.iter().map(ToString::to_string).collect())
        }
        CompareError::Simulation(other) => Failure::invalid(vec![other.to_string()]),
        other => Failure::usage(other.to_string()),
    })?;
    if args.json {
        let mut v = serde_json::to_value(&comparison)
            .map_err(|e| Failure::invalid(vec![format!("cannot write JSON: {e}")]))?;
        if !args.curves
            && let Some(o) = v.as_object_mut()
        {
            o.remove("overlays");
        }
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        print!("{}", format_table(&comparison));
    }
    Ok(())
}
