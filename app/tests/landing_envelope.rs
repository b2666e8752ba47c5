//! The landing envelope's polar diagram in the real app, headless through AccessKit: running
//! a small envelope of the level TL Stream, the polar plot and the result summary, clicking a
//! boundary point of the polar plot to set the drift (undoable), and the plain view.

use airbag_core::document::presets::preset;
use airbag_workbench::WorkbenchApp;
use airbag_workbench::tools::envelope_plot::POLAR_REACH;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

mod common;
use common::{harness, open_coarse_envelope, result, settle};

/// The accessible value of the node labelled `name`, if it is there.
fn value(h: &Harness<'_, WorkbenchApp>, name: &str) -> Option<String> {
    h.query_by(|n| n.label().as_deref() == Some(name))
        .map(|n| n.accesskit_node().value().unwrap_or_default())
}

/// Steps frames (the envelope repaints while it runs) until `done` holds, for at most 120 s.
fn until(h: &mut Harness<'_, WorkbenchApp>, done: impl Fn(&Harness<'_, WorkbenchApp>) -> bool) {
    let start = Instant::now();
    while !done(h) {
        assert!(start.elapsed() < Duration::from_secs(120), "timed out");
        std::thread::sleep(Duration::from_millis(20));
        h.run_steps(1);
    }
    h.run_steps(2);
}

#[test]
fn the_polar_envelope_shows_its_summary_and_a_click_sets_the_drift() {
    let mut h = harness(WorkbenchApp::with_design(
        preset("tl-stream-level.ron").unwrap().unwrap(),
    ));
    settle(&mut h);
    // Four directions (nose, left, tail, right), a coarse search.
    open_coarse_envelope(&mut h, 90.0);
    assert!(value(&h, "Landing envelope polar plot").is_none());
    h.get_by_label("Run envelope").click_accesskit();
    h.run_steps(1);
    until(&mut h, |h| value(h, "Landing envelope status").is_some());
    let status = value(&h, "Landing envelope status").unwrap();
    assert!(status.starts_with("Done: 4 directions"), "{status}");
    assert!(status.contains("worst"), "{status}");
    let polar = value(&h, "Landing envelope polar plot").expect("the polar plot");
    assert!(polar.starts_with("4 directions: "), "{polar}");
    assert!(polar.contains("pass up to 4 m/s"), "{polar}");
    assert!(value(&h, "Landing envelope plot").is_none());

    // The farthest boundary, clicked in the polar plot: the plot is square, its bounds
    // ±POLAR_REACH × the largest speed round the centre, the nose up the screen and the left
    // to the left.
    h.get_by_label("Directions").click_accesskit();
    h.run();
    let (dir, boundary, row) = [0.0, 90.0, 180.0, 270.0]
        .into_iter()
        .map(|dir: f64| {
            let row = value(&h, &format!("Envelope {dir}°")).unwrap();
            let v: f64 = row.split(" m/s").next().unwrap().parse().unwrap_or(0.0);
            (dir, v, row)
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(boundary > 1.0, "{row}");
    let rect = h.get_by_label("Landing envelope polar plot").rect();
    let scale = f64::from(rect.width()) / (2.0 * POLAR_REACH * 4.0);
    let (x, y) = (
        -boundary * dir.to_radians().sin(),
        boundary * dir.to_radians().cos(),
    );
    let at = rect.center() + egui::vec2((x * scale) as f32, (-y * scale) as f32);
    let before = h.state().design().clone();
    assert_ne!(
        before
            .landing
            .as_ref()
            .map(|l| l.touchdown.drift_direction_deg),
        Some(dir)
    );
    h.hover_at(at);
    h.run_steps(2);
    // A click: press and release in place.
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    h.run_steps(2);
    let l = h.state().design().landing.clone().unwrap();
    assert_eq!(l.touchdown.drift_direction_deg, dir);
    assert!(
        (l.touchdown.drift_speed_mps - boundary).abs() < 0.006,
        "{dir}° {row}: {}",
        l.touchdown.drift_speed_mps
    );
    settle(&mut h);
    assert!(result(&h, "Max pitch").is_some_and(|p| p.contains('°')));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(*h.state().design(), before);

    // The plain view instead, and back.
    h.get_by_label("Against direction").click_accesskit();
    h.run_steps(2);
    let plain = value(&h, "Landing envelope plot").expect("the plain plot");
    assert_eq!(plain, polar);
    assert!(value(&h, "Landing envelope polar plot").is_none());
    h.get_by_label("Polar").click_accesskit();
    h.run_steps(2);
    assert!(value(&h, "Landing envelope polar plot").is_some());
}
