//! The results panel through AccessKit: its rows are the output table's (label, value in its
//! display unit), and rounding noise of a zero shows as 0 without a time (the unit tests of
//! `widgets::units` hold the same rule for every display of a value, such as the landing
//! view's stroke line).

use airbag_core::document::presets::preset;
use airbag_core::run::outputs;
use airbag_workbench::WorkbenchApp;

mod common;
use common::{harness, result, settle};

#[test]
fn a_straight_drift_has_no_roll_and_the_rows_are_the_table_s() {
    // Drifting straight ahead, the body does not roll: its largest roll is rounding noise
    // (7.6e-18°), which the panel showed as "7.64e-18° at 1635 ms".
    let design = preset("tl-stream-drift.ron").unwrap().unwrap();
    let mut h = harness(WorkbenchApp::with_design(design));
    settle(&mut h);
    let run = h.state().current().map(|(_, r)| r.clone()).unwrap();
    let roll = outputs::MAX_ROLL.read(&run.summary).unwrap();
    assert!(
        roll.abs() < 1e-12 && roll != 0.0,
        "still noise in the data: {roll}"
    );
    assert_eq!(result(&h, outputs::MAX_ROLL.label).as_deref(), Some("0°"));
    // A real value keeps its time.
    let pitch = result(&h, outputs::MAX_PITCH.label).unwrap();
    assert!(pitch.contains("° at ") && !pitch.contains('e'), "{pitch}");
    // The rows are named after the table and show its values in their display units.
    let peak = result(&h, outputs::PEAK_G.label).unwrap();
    let (value, rest) = peak.split_once(' ').unwrap();
    let g = outputs::PEAK_G.read(&run.summary).unwrap();
    assert!(
        (value.parse::<f64>().unwrap() / g - 1.0).abs() < 1e-3,
        "{peak} vs {g}"
    );
    assert!(rest.starts_with("g at ") && rest.ends_with(" ms"), "{peak}");
}
