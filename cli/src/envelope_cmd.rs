//! `airbag envelope FILE [--json]`: the rescue envelope of a design — the minimum activation
//! height of the parachute rescue system with and without the airbag (past the paper; the model
//! and its sources are documented in `airbag_core::sizing::envelope`).

use crate::failure::Failure;
use crate::input::read_design;
use airbag_core::sizing::envelope::rescue_envelope;

/// Arguments of `airbag envelope`.
#[derive(clap::Args)]
pub struct EnvelopeArgs {
    /// Design file: `.ron`, `.json`, or `-` for RON on stdin.
    pub file: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `airbag envelope`. An invalid design exits 1 with every problem; a minimum height that
/// is not reached within `rescue.max_height_m` is reported (`null` in the JSON, with a warning).
pub fn run(args: EnvelopeArgs) -> Result<(), Failure> {
    let design = read_design(&args.file)?;
    let report = rescue_envelope(&design).map_err(|p| {
        Failure::invalid(p.0.iter().map(|p| format!("{}: {p}", args.file)).collect())
    })?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report.to_json()).unwrap_or_default()
        );
    } else {
        print!("{}", report.sheet.to_text());
        for w in &report.warnings {
            println!("  warning: {w}");
        }
    }
    Ok(())
}
