//! `airbag envelope FILE [--json]`: the rescue envelope of a design — the minimum activation
//! height of the parachute rescue system with and without the airbag (past the paper; the model
//! and its sources are documented in `airbag_core::sizing::envelope`).

use crate::design_report::{self, DesignReportArgs};
use crate::failure::Failure;
use airbag_core::sizing::envelope::rescue_envelope;

/// Arguments of `airbag envelope`.
pub type EnvelopeArgs = DesignReportArgs;

/// Runs `airbag envelope`. An invalid design exits 1 with every problem; a minimum height that
/// is not reached within `rescue.max_height_m` is reported (`null` in the JSON, with a warning).
pub fn run(args: EnvelopeArgs) -> Result<(), Failure> {
    design_report::run(
        &args,
        rescue_envelope,
        |r| r.to_json(),
        |r| {
            let mut s = r.sheet.to_text();
            for w in &r.warnings {
                s.push_str(&format!("  warning: {w}\n"));
            }
            s
        },
    )
}
