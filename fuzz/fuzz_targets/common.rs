//! Shared by the fuzz targets: the step cap and the "every number is finite" property.

use airbag_core::Summary;

/// Step cap for fuzzing: every run ends within this many accepted steps.
pub const FUZZ_MAX_STEPS: usize = 20_000;

#[allow(dead_code)] // used by the design target only
/// Panics (a fuzz finding) when any summary number is NaN or infinite.
pub fn assert_finite(s: &Summary) {
    for (name, v) in s.numbers() {
        assert!(v.is_finite(), "summary.{name} = {v} for a valid design");
    }
}
