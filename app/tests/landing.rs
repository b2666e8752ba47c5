//! The rigid-body landing model in the real app, headless through AccessKit: switching it on,
//! moving the drift slider, the landing envelope window, and dragging a bag in the top view.

use airbag_core::document::presets::preset;
use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

mod common;
use common::{harness, open_coarse_envelope, result};

fn level() -> WorkbenchApp {
    WorkbenchApp::with_design(preset("tl-stream-level.ron").unwrap().unwrap())
}

/// Steps the app (runs may be on the worker) until `done` holds, for at most `limit`.
fn settle(
    h: &mut Harness<'_, WorkbenchApp>,
    limit: Duration,
    done: impl Fn(&Harness<'_, WorkbenchApp>) -> bool,
) {
    let start = Instant::now();
    while !done(h) {
        assert!(start.elapsed() < limit, "timed out");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.step();
}

/// The drift speed of the design the results show.
fn shown_drift(h: &Harness<'_, WorkbenchApp>) -> Option<f64> {
    h.state()
        .current()
        .and_then(|(d, _)| d.landing.as_ref())
        .map(|l| l.touchdown.drift_speed_mps)
}

#[test]
fn switching_the_rigid_body_model_on_and_moving_the_drift_slider_reruns() {
    let mut h = harness(WorkbenchApp::with_design(
        preset("tl-stream.ron").unwrap().unwrap(),
    ));
    assert!(
        result(&h, "Max pitch").is_none(),
        "a vertical run has no landing summary"
    );
    assert!(h.query_by_label("Pitch limit enabled").is_none());
    h.get_by_label("Landing attitude and wind")
        .click_accesskit();
    h.run();
    h.get_by_role_and_label(Role::CheckBox, "Rigid-body landing")
        .click_accesskit();
    h.run_steps(2);
    assert!(h.state().design().landing.is_some());
    settle(&mut h, Duration::from_secs(60), |h| {
        h.state()
            .current()
            .is_some_and(|(d, r)| d.landing.is_some() && r.summary.landing.is_some())
    });
    let pitch = result(&h, "Max pitch").expect("the landing summary is shown");
    assert!(pitch.contains('°'), "{pitch}");
    // The default seat's row carries its DRI from the traced seat acceleration.
    let seat = result(&h, "Seat pilot").expect("the seat row");
    assert!(seat.contains(" g at ") && seat.contains("DRI "), "{seat}");
    let slide = result(&h, "Slide").unwrap();
    // The touch-down rows come from the parameter table.
    h.get_by_role_and_label(Role::Slider, "Drift speed")
        .set_value_accesskit(4.0);
    // The rerun goes to the worker thread and its spinner repaints until it is back: step
    // the frames (settle below waits for the result) instead of `run`, which demands that the
    // UI stop repainting within a few frames and so depends on the worker's speed.
    h.run_steps(2);
    assert_eq!(
        h.state()
            .design()
            .landing
            .as_ref()
            .map(|l| l.touchdown.drift_speed_mps),
        Some(4.0)
    );
    settle(&mut h, Duration::from_secs(60), |h| {
        shown_drift(h) == Some(4.0)
    });
    assert_ne!(
        result(&h, "Slide").unwrap(),
        slide,
        "the slide follows the drift"
    );
    // The rigid body's plots and the landing criteria appear for a rigid-body design.
    assert!(h.query_by_label("pitch (nose up +)").is_some());
    assert!(h.query_by_label("Pitch limit enabled").is_some());
    // Off again: undo brings the section back exactly.
    h.get_by_role_and_label(Role::CheckBox, "Rigid-body landing")
        .click_accesskit();
    h.run();
    assert!(h.state().design().landing.is_none());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(
        h.state()
            .design()
            .landing
            .as_ref()
            .map(|l| l.touchdown.drift_speed_mps),
        Some(4.0)
    );
}

#[test]
fn the_landing_envelope_runs_to_completion_and_sets_the_drift_as_an_undoable_edit() {
    let mut h = harness(level());
    // The vertical model's design would get an explanation instead; this one has the inputs.
    // Keep it fast: two directions, a coarse search.
    open_coarse_envelope(&mut h, 180.0);
    let plan: Vec<String> = h
        .query_all_by(|n| {
            n.label()
                .or_else(|| n.value())
                .is_some_and(|l| l.contains("directions, at most"))
        })
        .map(|n| {
            let n = n.accesskit_node();
            n.label().or_else(|| n.value()).unwrap_or_default()
        })
        .collect();
    assert!(
        plan.iter().all(|p| p == "2 directions, at most 10 runs"),
        "{plan:?}"
    );
    h.get_by_label("Run envelope").click_accesskit();
    h.step();
    let status = |h: &Harness<'_, WorkbenchApp>| {
        h.query_by(|n| n.label().as_deref() == Some("Landing envelope status"))
            .map(|n| n.accesskit_node().value().unwrap_or_default())
    };
    settle(&mut h, Duration::from_secs(120), |h| status(h).is_some());
    let text = status(&h).unwrap();
    assert!(text.starts_with("Done: 2 directions"), "{text}");
    h.get_by_label("Directions").click_accesskit();
    h.run();
    let row = h
        .get_by(|n| n.label().as_deref() == Some("Envelope 180°"))
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert!(row.contains("m/s"), "{row}");
    let before = h.state().design().clone();
    let uses: Vec<_> = h.query_all_by_label("Use").collect();
    assert_eq!(uses.len(), 2);
    uses[1].click_accesskit();
    h.run();
    let l = h.state().design().landing.clone().unwrap();
    assert_eq!(l.touchdown.drift_direction_deg, 180.0);
    let boundary: f64 = row.split(" m/s").next().unwrap().parse().unwrap_or(0.0);
    assert!(
        (l.touchdown.drift_speed_mps - boundary).abs() < 0.006,
        "{row}: {}",
        l.touchdown.drift_speed_mps
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(*h.state().design(), before);
}

#[test]
fn dragging_a_bag_in_the_top_view_moves_its_mount_and_undo_restores_it() {
    let mut h = harness(level());
    // Fold the bags away so that the top view is on screen for the pointer.
    h.get_by_label("Airbags (3)").click_accesskit();
    h.run();
    let bag = h.get_by_label("Top view: bag left-wing");
    assert_eq!(
        bag.accesskit_node().value().as_deref(),
        Some("x 0.00 m, y 2.30 m")
    );
    let from = bag.rect().center();
    // Drag 30 points down the screen: the bag moves aft (screen up is the nose).
    let to = from + egui::vec2(0.0, 30.0);
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.step();
    for k in 1..=6 {
        h.hover_at(from + (to - from) * (k as f32 / 6.0));
        h.step();
    }
    h.drop_at(to);
    h.run_steps(6);
    let mount = |h: &Harness<'_, WorkbenchApp>| {
        let l = h.state().design().landing.clone().unwrap();
        let m = l.mount("left-wing").unwrap().clone();
        (m.x_m, m.y_m)
    };
    let (x, y) = mount(&h);
    assert!(x < -0.05, "moved aft: x = {x}");
    assert!((y - 2.3).abs() < 0.02, "kept its span position: y = {y}");
    // The number fields show it, and one undo undoes the whole drag.
    h.get_by_label("Bag mounts").click_accesskit();
    h.run_steps(6);
    let field = h
        .get_by_role_and_label(Role::Slider, "left-wing: Mount x")
        .accesskit_node()
        .numeric_value();
    assert_eq!(field, Some(x));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(6);
    assert_eq!(mount(&h), (0.0, 2.3));
    // The mount's number field moves it too.
    h.get_by_role_and_label(Role::Slider, "main: Mount x")
        .set_value_accesskit(0.4);
    h.run_steps(6);
    assert_eq!(
        h.state().design().landing.as_ref().unwrap().mounts[0].x_m,
        0.4
    );
}

#[test]
fn a_landing_path_in_the_sweep_picker() {
    // The sweep's candidates come from the parameter table: a rigid-body design offers its
    // drift, mounts, seats and airframe points, a vertical one does not.
    let rigid = preset("tl-stream-drift.ron").unwrap().unwrap();
    let paths: Vec<String> = airbag_workbench::tools::sweep_candidates(&rigid)
        .into_iter()
        .collect();
    for p in [
        "landing.touchdown.drift_speed_mps",
        "landing.touchdown.drift_direction_deg",
        "landing.mounts[main].x_m",
        "landing.mounts[*].z_m",
        "landing.seats[pilot (front)].x_m",
        "landing.points[propeller tip].z_m",
        "criteria.max_pitch_deg",
    ] {
        assert!(paths.iter().any(|x| x == p), "{p} not in {paths:?}");
    }
    let vertical = preset("tl-stream.ron").unwrap().unwrap();
    assert!(
        !airbag_workbench::tools::sweep_candidates(&vertical)
            .iter()
            .any(|p| p.starts_with("landing.") || p == "criteria.max_pitch_deg")
    );
}
