//! Tools ▸ Dispersion headless: run a study on the worker, read the failure probability, load
//! a worst sample as an undoable edit.

use airbag_workbench::WorkbenchApp;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

fn harness() -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 3200.0])
        .build_ui_state(
            |ui, app: &mut WorkbenchApp| app.ui(ui),
            WorkbenchApp::default(),
        );
    h.run();
    h
}

fn find_label(h: &Harness<'_, WorkbenchApp>, prefix: &str) -> Option<String> {
    h.query_by(|n| n.label().is_some_and(|l| l.starts_with(prefix)))
        .and_then(|n| n.accesskit_node().label())
}

#[test]
fn a_dispersion_runs_on_the_worker_and_a_worst_sample_loads_as_an_undoable_edit() {
    let mut h = harness();
    h.get_by_label("Tools").click();
    h.run();
    h.get_by_label("Dispersion…").click();
    h.run();
    // Defined from the current design (the TL Stream): speed, mass, c_D, elevation.
    assert!(
        h.query_by_label("impact.speed_mps").is_some()
            || find_label(&h, "Assumption: 5 % scatter of the impact").is_some()
    );
    h.get_by_label("▶ Run dispersion").click();
    h.run();
    let start = Instant::now();
    let summary = loop {
        std::thread::sleep(Duration::from_millis(50));
        h.run();
        if let Some(s) = find_label(&h, "P(fail, all criteria)") {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the study did not finish"
        );
    };
    assert!(summary.contains("Wilson 95 %"), "{summary}");
    // The TL Stream exceeds 15 g at its nominal point, so most samples fail.
    let p: f64 = summary
        .split('=')
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!(p > 0.5 && p <= 1.0, "{summary}");
    let before = h.state().design().clone();
    let button = find_label(&h, "Load sample ").unwrap();
    h.get_by_label(&button).click();
    h.run();
    let after = h.state().design().clone();
    assert_ne!(after.payload.mass_kg, before.payload.mass_kg);
    assert!(h.state().document().is_dirty());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design().payload.mass_kg, before.payload.mass_kg);
}
