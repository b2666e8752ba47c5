//! The drift-safe TL Stream (`presets/tl-stream-drift-safe.ron`, docs/drift-safe.md) holds its
//! claim: at every corner of touch-down pitch and roll ±5° and at level, its landing envelope
//! passes every criterion at 0, 1, …, 5 m/s of drift in eight directions (every 45°), and its
//! weight budget stays within 10 % of MTOW with every bag filled within 3 s.
//!
//! Coverage: 8 directions (the envelope's own search, each speed a full run with every
//! criterion), 1 m/s steps up to 5 m/s, the four attitude corners and level: 5 × 8 × 6 = 240
//! landings. The finer look (24 directions to 12 m/s at each corner) is in docs/drift-safe.md;
//! between the corners and the steps the claim rests on those runs, not on this test.

use airbag_core::Design;
use airbag_core::document::presets::preset;
use airbag_core::sizing::budget::weight_budget;
use airbag_core::study::landing_envelope::{
    EnvelopeControl, LandingEnvelopeSpec, run_landing_envelope,
};

const NAME: &str = "tl-stream-drift-safe.ron";

fn design() -> Design {
    preset(NAME)
        .expect("the preset is built in")
        .expect("the preset parses")
}

#[test]
fn every_direction_passes_5_mps_of_drift_at_the_attitude_corners() {
    let spec = LandingEnvelopeSpec {
        directions_deg: (0..8).map(|k| f64::from(k) * 45.0).collect(),
        max_speed_mps: 5.0,
        tolerance_mps: 0.05,
        scan_step_mps: 1.0,
    };
    for (pitch, roll) in [
        (5.0, 5.0),
        (5.0, -5.0),
        (-5.0, 5.0),
        (-5.0, -5.0),
        (0.0, 0.0),
    ] {
        let mut d = design();
        let l = d.landing.as_mut().expect("a rigid-body design");
        l.touchdown.pitch_deg = pitch;
        l.touchdown.roll_deg = roll;
        let env = run_landing_envelope(&d, &spec, &EnvelopeControl::default(), |_| {})
            .unwrap_or_else(|e| panic!("pitch {pitch}, roll {roll}: {e}"));
        assert_eq!(env.directions.len(), 8);
        for dir in &env.directions {
            assert_eq!(
                dir.max_speed_mps,
                Some(5.0),
                "pitch {pitch}°, roll {roll}°, drift from {}°: fails at {:?} m/s ({:?})",
                dir.direction_deg,
                dir.failing_speed_mps,
                dir.limiting
            );
            assert!(dir.limiting.is_empty(), "{:?}", dir.limiting);
        }
    }
}

#[test]
fn its_budget_is_within_10_percent_of_mtow_on_its_own_fabric_area() {
    let d = design();
    let r = weight_budget(&d).expect("the preset has a budget");
    assert!(
        !r.fabric_area_overridden,
        "the fabric area is the bags' own"
    );
    assert!(
        r.mtow_fraction_after <= 0.1,
        "rescue system and airbag {:.4} of MTOW",
        r.mtow_fraction_after
    );
    assert!(
        r.fill_time_max_s <= r.required_time_s,
        "a bag fills in {:.3} s, more than {} s",
        r.fill_time_max_s,
        r.required_time_s
    );
    assert_eq!(r.sheet.over_limit().count(), 0, "an item is over its limit");
}

#[test]
fn the_nominal_touch_down_passes_every_criterion() {
    // The preset's own touch-down: 5 m/s nose-first at 5° nose-up and 5° roll, the corner and
    // direction where the envelope is narrowest.
    let run = airbag_core::simulate(&design()).expect("the preset runs");
    let s = &run.summary;
    let failed: Vec<&str> = s
        .checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| c.key.as_str())
        .collect();
    assert!(failed.is_empty(), "fails {failed:?}");
    assert!(s.peak_g <= 15.0);
}
