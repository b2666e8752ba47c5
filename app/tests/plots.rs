//! The plots' time axis headless through AccessKit: each plot's value is the time range it
//! shows.

mod common;

use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

/// The time range (ms) the plot titled `title` shows, from its accessible value
/// `t A to B ms`.
fn time_range(h: &Harness<'_, WorkbenchApp>, title: &str) -> (f64, f64) {
    let value = h
        .get_by(|n| n.label().as_deref() == Some(title) && n.role() != Role::Label)
        .accesskit_node()
        .value()
        .unwrap_or_default();
    let numbers: Vec<f64> = value
        .trim_start_matches("t ")
        .trim_end_matches(" ms")
        .split(" to ")
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(numbers.len(), 2, "{value}");
    (numbers[0], numbers[1])
}

/// Clicks the button whose label starts with `start`.
fn click(h: &mut Harness<'_, WorkbenchApp>, start: &str) {
    h.get_by(|n| n.role() == Role::Button && n.label().is_some_and(|l| l.starts_with(start)))
        .click();
    h.run();
}

#[test]
fn the_plots_open_on_the_stroke_and_one_click_shows_the_whole_run() {
    // The default design's stroke is over in about 150 ms; it creeps on to 1.36 s.
    let mut h = common::harness(WorkbenchApp::default());
    let run_end_ms = h.state().current().unwrap().1.summary.end_time_s * 1e3;
    assert!(run_end_ms > 1300.0);
    for title in ["Acceleration n", "Height h"] {
        let (t0, t1) = time_range(&h, title);
        assert_eq!(t0, 0.0);
        assert!(t1 > 140.0 && t1 < 250.0, "{title} opens on 0 to {t1} ms");
    }
    click(&mut h, "Whole run");
    let (t0, t1) = time_range(&h, "Acceleration n");
    assert_eq!(t0, 0.0);
    assert!((t1 - run_end_ms).abs() < 1.0, "{t1} against {run_end_ms}");
    // The linked axes follow.
    assert_eq!(time_range(&h, "Height h"), (t0, t1));
    // And back.
    click(&mut h, "Stroke");
    let (_, t1) = time_range(&h, "Acceleration n");
    assert!(t1 < 250.0, "{t1}");
}

#[test]
fn an_edit_keeps_the_axis_on_the_new_runs_stroke() {
    let mut h = common::harness(WorkbenchApp::default());
    let (_, before) = time_range(&h, "Acceleration n");
    // A heavier payload strokes for longer; the axis follows the run as it changes.
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(900.0);
    common::settle(&mut h);
    let (_, after) = time_range(&h, "Acceleration n");
    assert!(after > before, "{after} after {before}");
    assert!(after < 400.0, "{after}");
}
