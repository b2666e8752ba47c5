//! `airbag validate-report`: every reference case against its published values.

use crate::failure::Failure;
use airbag_core::validation::reference::{builtin_cases, format_table, load_dir, run_cases};
use std::path::PathBuf;

/// Arguments of `airbag validate-report`.
#[derive(clap::Args)]
pub struct ValidateReportArgs {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Run the `*.ron` cases of this folder instead of the built-in ones (`reference/`).
    #[arg(long, value_name = "DIR")]
    pub dir: Option<PathBuf>,
}

/// Runs `airbag validate-report`: prints the table (or JSON) and exits 1 when a case fails
/// that is not marked as a known discrepancy.
pub fn run(args: ValidateReportArgs) -> Result<(), Failure> {
    let cases = match &args.dir {
        Some(d) => load_dir(d).map_err(|e| Failure::usage(e.to_string()))?,
        None => builtin_cases(),
    };
    let report = run_cases(&cases);
    if args.json {
        let text = serde_json::to_string_pretty(&report)
            .map_err(|e| Failure::invalid(vec![format!("cannot write JSON: {e}")]))?;
        println!("{text}");
    } else {
        print!("{}", format_table(&report));
    }
    if report.ok() {
        Ok(())
    } else {
        Err(Failure::invalid(
            report
                .cases
                .iter()
                .filter(|c| {
                    matches!(
                        c.status,
                        airbag_core::validation::reference::CaseStatus::Fail
                            | airbag_core::validation::reference::CaseStatus::Error
                    )
                })
                .map(|c| {
                    format!(
                        "reference case {} ({}): {}",
                        c.file,
                        c.name,
                        c.status.as_str()
                    )
                })
                .collect(),
        ))
    }
}
