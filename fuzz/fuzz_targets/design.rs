//! The whole input path: bytes → RON or JSON design → `validate()` → simulate (step-capped).
//! Properties: no panic, no hang, and a valid design never yields NaN or infinity.

#![no_main]

use airbag_core::document::io::{Format, parse_design};
use airbag_core::{RunOptions, SimError, simulate_with};
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    // `load_design` refuses non-UTF-8 files before parsing; the lossy text still exercises
    // the parsers with whatever the bytes spell.
    let text = String::from_utf8_lossy(data);
    for format in [Format::Ron, Format::Json] {
        let Ok(mut design) = parse_design(&text, format, Some("fuzz")) else {
            continue;
        };
        if design.validate().is_err() {
            continue;
        }
        design.solver.max_steps = design.solver.max_steps.min(common::FUZZ_MAX_STEPS);
        // A trace only where it stays small (output_interval_s can ask for a million points).
        let points = design
            .solver
            .output_interval_s
            .map_or(0.0, |dt| design.solver.max_time_s / dt);
        let trace = points <= 1e4;
        match simulate_with(&design, RunOptions { trace }) {
            Ok(run) => {
                common::assert_finite(&run.summary);
                if trace {
                    let n = run.trace.len();
                    assert!(n >= 1);
                    for b in &run.trace.bags {
                        assert_eq!(b.gauge_pressure_pa.len(), n);
                    }
                }
            }
            Err(SimError::MaxStepsReached { .. }) => {}
            Err(SimError::Integrator(_)) => {}
            Err(SimError::Invalid(p)) => panic!("validated, then refused: {p}"),
        }
    }
});
