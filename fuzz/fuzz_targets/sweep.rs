//! The sweep spec: bytes → RON or JSON `SweepSpec` → `Grid::new` against a preset → build the
//! first, middle and last points, and for one input in four evaluate one of them (step-capped).
//! Properties: no panic, no hang, and every point that ran has finite metrics.

#![no_main]

use airbag_core::Design;
use airbag_core::document::io::{Format, parse};
use airbag_core::document::presets::{PRESETS, preset};
use airbag_core::study::sweep::{Grid, Outcome, SweepSpec};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

#[path = "common.rs"]
mod common;

/// The presets, parsed once, with the fuzzing step cap.
fn bases() -> &'static [Design] {
    static BASES: OnceLock<Vec<Design>> = OnceLock::new();
    BASES.get_or_init(|| {
        PRESETS
            .iter()
            .map(|(name, _)| {
                let mut d = preset(name).unwrap().unwrap();
                d.solver.max_steps = common::FUZZ_MAX_STEPS;
                d
            })
            .collect()
    })
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // The base design: a preset picked by the input, so every preset's paths get exercised.
    let sum = data.iter().fold(0usize, |a, b| a.wrapping_add(*b as usize));
    let which = sum % PRESETS.len();
    let base = &bases()[which];
    // A simulation costs milliseconds against tens of microseconds for the rest: one input in
    // four runs one, so that 10^6 inputs (parse, grid, points) fit in a working session.
    let simulate = (sum / PRESETS.len()) % 4 == 0;
    for format in [Format::Ron, Format::Json] {
        let Ok(spec) = parse::<SweepSpec>(&text, format, Some("fuzz")) else {
            continue;
        };
        let Ok(grid) = Grid::new(base, &spec) else {
            continue;
        };
        let n = grid.len();
        assert!(n >= 1);
        let mut indices = vec![0, n / 2, n - 1];
        indices.dedup();
        // Every input builds the three points; one of them (picked by the input) is simulated,
        // which keeps a run near 2 ms so that 10^6 inputs fit in a working session.
        let simulated = indices[which % indices.len()];
        for i in indices {
            let values = grid.point(i);
            assert_eq!(values.len(), spec.parameters.len());
            let d = grid.design(&values);
            if d.solver.max_steps > common::FUZZ_MAX_STEPS {
                panic!("a sweep raised the step cap");
            }
            if !simulate || i != simulated {
                continue;
            }
            if let Outcome::Ran(m) = grid.evaluate(&values) {
                for (k, v) in m.named().into_iter().chain([("score", m.score)]) {
                    assert!(v.is_finite(), "{k} = {v} at grid point {i}");
                }
            }
        }
    }
});
