//! `airbag outputs`: the output table, every number a run reports with its key and unit.

use crate::failure::Failure;
use airbag_core::run::outputs;

/// Prints the table: aligned text, or the Markdown of `docs/outputs.md`.
pub fn run(markdown: bool) -> Result<(), Failure> {
    if markdown {
        print!("{}", outputs::markdown());
        return Ok(());
    }
    for o in outputs::TABLE {
        let needs = match (o.landing_only(), o.needs_trace()) {
            (true, _) => " [landing]",
            (_, true) => " [trace]",
            _ => "",
        };
        let line = format!(
            "{:<40} {:<34} {:<14}{needs}",
            o.generic_key(),
            o.name(),
            o.unit
        );
        println!("{}", line.trim_end());
    }
    Ok(())
}
