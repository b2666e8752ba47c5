//! The shape shared by commands that read one design and print one report (`budget`,
//! `envelope`): `FILE [--json]`, every problem of an invalid design with exit 1, the report as
//! a table or as one JSON object.

use crate::failure::Failure;
use crate::input::read_design;
use airbag_core::{Design, Problems};

/// Arguments of a design report: the design file and the output form.
#[derive(clap::Args)]
pub struct DesignReportArgs {
    /// Design file: `.ron`, `.json`, or `-` for RON on stdin.
    pub file: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Reads the design, computes the report, prints `to_json` (with `--json`) or `to_text`.
pub fn run<R>(
    args: &DesignReportArgs,
    compute: impl FnOnce(&Design) -> Result<R, Problems>,
    to_json: impl FnOnce(&R) -> serde_json::Value,
    to_text: impl FnOnce(&R) -> String,
) -> Result<(), Failure> {
    let design = read_design(&args.file)?;
    let report = compute(&design).map_err(|p| {
        Failure::invalid(p.0.iter().map(|p| format!("{}: {p}", args.file)).collect())
    })?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&to_json(&report)).unwrap_or_default()
        );
    } else {
        print!("{}", to_text(&report));
    }
    Ok(())
}
