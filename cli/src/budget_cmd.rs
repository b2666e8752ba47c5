//! `airbag budget FILE [--json]`: the weight budget of a design (paper sections 1.13–1.14 and
//! 3): fabric, packed volume and container, EDF inflation and fill times, power, covers, total
//! mass and the rescue system's share of the MTOW before and after the airbag.

use crate::failure::Failure;
use crate::input::read_design;
use airbag_core::sizing::budget::weight_budget;

/// Arguments of `airbag budget`.
#[derive(clap::Args)]
pub struct BudgetArgs {
    /// Design file: `.ron`, `.json`, or `-` for RON on stdin.
    pub file: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `airbag budget`. An invalid design exits 1 with every problem; rows over their limits
/// are reported (flagged `OVER LIMIT`, or listed in the JSON's `over_limit`), not errors.
pub fn run(args: BudgetArgs) -> Result<(), Failure> {
    let design = read_design(&args.file)?;
    let report = weight_budget(&design).map_err(|p| {
        Failure::invalid(p.0.iter().map(|p| format!("{}: {p}", args.file)).collect())
    })?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report.to_json()).unwrap_or_default()
        );
    } else {
        print!("{}", report.sheet.to_text());
    }
    Ok(())
}
