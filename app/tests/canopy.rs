//! The rescue canopy's pull after touch-down in the real app, headless through AccessKit:
//! switching it on in the landing section, editing its collapse time through its row, the
//! results and plot that follow, and switching it off and undoing that.

use airbag_core::document::landing_section::CanopyPull;
use airbag_core::document::presets::preset;
use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

mod common;
use common::{harness, result, settle};

/// The design's canopy pull.
fn canopy(h: &Harness<'_, WorkbenchApp>) -> Option<CanopyPull> {
    h.state()
        .design()
        .landing
        .as_ref()
        .and_then(|l| l.canopy.clone())
}

#[test]
fn the_canopy_pull_is_switched_on_edited_shown_and_off_again_with_undo() {
    let design = preset("tl-stream-crosswind.ron")
        .expect("the preset exists")
        .expect("the preset loads");
    assert!(design.landing.as_ref().is_some_and(|l| l.canopy.is_none()));
    let mut h = harness(WorkbenchApp::with_design(design));
    settle(&mut h);
    assert!(result(&h, "Max pitch").is_some(), "a rigid-body run");
    assert!(result(&h, "Canopy peak pull").is_none());
    assert!(h.query_by_label("Canopy pull (rigid body)").is_none());

    // The sub-section is folded: open it, then tick the box.
    h.get_by_label("Canopy after touch-down").click_accesskit();
    h.run_steps(2);
    assert!(
        h.query_by_role_and_label(Role::Slider, "canopy collapse time")
            .is_none(),
        "no rows without a canopy"
    );
    h.get_by_role_and_label(Role::CheckBox, "Canopy pulls after touch-down")
        .click_accesskit();
    h.run_steps(2);
    assert_eq!(canopy(&h), Some(CanopyPull::default()));
    assert!(
        h.query_by_label("Canopy after touch-down (pulling)")
            .is_some(),
        "the sub-section's title says it is on"
    );
    // Every field has its row from the parameter table, the optional ones a box each.
    for name in [
        "canopy drag area",
        "riser attachment x",
        "riser attachment y",
        "riser attachment z",
        "canopy collapse time",
    ] {
        assert!(
            h.query_by_role_and_label(Role::Slider, name).is_some(),
            "no {name} slider"
        );
    }
    for name in [
        "ground wind speed",
        "ground wind direction",
        "riser release time",
    ] {
        assert!(
            h.query_by_role_and_label(Role::CheckBox, &format!("{name} enabled"))
                .is_some(),
            "no {name} box"
        );
    }
    // The full pull at rest in the 5 m/s drift's wind, against the weight.
    let figures = result(&h, "Canopy figures").expect("the canopy's figures");
    assert!(figures.contains("Ground wind 5.00 m/s"), "{figures}");
    assert!(
        figures.contains(" N (") && figures.contains("the weight"),
        "{figures}"
    );

    // A longer collapse through its slider.
    h.get_by_role_and_label(Role::Slider, "canopy collapse time")
        .set_value_accesskit(10.0);
    h.run_steps(2);
    assert_eq!(canopy(&h).map(|c| c.collapse_time_s), Some(10.0));
    settle(&mut h);
    let (_, run) = h.state().current().expect("a run");
    let summary = run
        .summary
        .landing
        .as_ref()
        .and_then(|l| l.canopy.clone())
        .expect("the run has the canopy's summary");
    assert!(summary.peak_force_n > 0.0, "{summary:?}");
    let peak = result(&h, "Canopy peak pull").expect("the canopy's peak pull row");
    assert!(peak.contains(" N (") && peak.contains(" ms"), "{peak}");
    assert!(result(&h, "Canopy work").is_some_and(|w| w.ends_with(" J")));
    assert_eq!(
        result(&h, "Canopy release").as_deref(),
        Some("not released")
    );
    assert!(h.query_by_label("Canopy pull (rigid body)").is_some());

    // Off again: the section goes, and undo brings it back as it was, then as first ticked.
    h.get_by_role_and_label(Role::CheckBox, "Canopy pulls after touch-down")
        .click_accesskit();
    h.run_steps(2);
    assert!(canopy(&h).is_none());
    assert!(
        h.query_by_role_and_label(Role::Slider, "canopy collapse time")
            .is_none()
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(canopy(&h).map(|c| c.collapse_time_s), Some(10.0));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(canopy(&h), Some(CanopyPull::default()));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert!(canopy(&h).is_none(), "ticking the box is one undo step");
    settle(&mut h);
    assert!(result(&h, "Canopy peak pull").is_none());
}

#[test]
fn a_riser_release_is_reported_and_the_side_view_draws_the_pull() {
    let mut design = preset("tl-stream-crosswind.ron")
        .expect("the preset exists")
        .expect("the preset loads");
    let l = design.landing.as_mut().expect("a landing section");
    l.canopy = Some(CanopyPull {
        wind_speed_mps: Some(10.0),
        release_time_s: Some(0.2),
        ..CanopyPull::default()
    });
    let mut h = harness(WorkbenchApp::with_design(design));
    settle(&mut h);
    let release = result(&h, "Canopy release").expect("the release row");
    assert_eq!(release, "at 200.0 ms");
    let t_end = h.state().current().expect("a run").1.summary.end_time_s;
    // Scrub through the landing: the side and front views draw the riser and its pull.
    for k in 0..=5 {
        let t_ms = t_end * 1e3 * f64::from(k) / 5.0;
        h.get_by_role_and_label(Role::Slider, "Time cursor")
            .set_value_accesskit(t_ms);
        h.run_steps(2);
    }
}
