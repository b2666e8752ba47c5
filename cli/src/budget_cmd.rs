//! `airbag budget FILE [--json]`: the weight budget of a design (paper sections 1.13–1.14 and
//! 3): fabric, packed volume and container, EDF inflation and fill times, power, covers, total
//! mass and the rescue system's share of the MTOW before and after the airbag.

use crate::design_report::{self, DesignReportArgs};
use crate::failure::Failure;
use airbag_core::sizing::budget::weight_budget;

/// Arguments of `airbag budget`.
pub type BudgetArgs = DesignReportArgs;

/// Runs `airbag budget`. An invalid design exits 1 with every problem; rows over their limits
/// are reported (flagged `OVER LIMIT`, or listed in the JSON's `over_limit`), not errors.
pub fn run(args: BudgetArgs) -> Result<(), Failure> {
    design_report::run(&args, weight_budget, |r| r.to_json(), |r| r.sheet.to_text())
}
