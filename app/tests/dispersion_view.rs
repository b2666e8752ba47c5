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
            // Set 2509, the paper's recommended one (the default design is set 2524).
            WorkbenchApp::with_design(
                airbag_core::document::presets::preset("tl-stream-2509.ron")
                    .unwrap()
                    .unwrap(),
            ),
        );
    h.run();
    h
}

/// The first label or button whose text (AccessKit label or value) starts with `prefix`.
fn find_label(h: &Harness<'_, WorkbenchApp>, prefix: &str) -> Option<String> {
    h.query_all_by(|n| {
        n.label().is_some_and(|l| l.starts_with(prefix))
            || n.value().is_some_and(|v| v.starts_with(prefix))
    })
    .next()
    .and_then(|n| {
        let n = n.accesskit_node();
        n.label()
            .filter(|l| l.starts_with(prefix))
            .or_else(|| n.value())
    })
}

#[test]
fn a_dispersion_runs_on_the_worker_and_a_worst_sample_loads_as_an_undoable_edit() {
    let mut h = harness();
    h.get_by_label("Tools").click();
    h.run();
    h.get_by_label("Dispersion…").click();
    h.run();
    // Defined from the current design (the TL Stream): speed, mass, c_D, elevation.
    let first = h
        .get_by_label("Dispersed parameter 0: path")
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert_eq!(first, "impact.speed_mps");
    assert!(h.query_by_label("Dispersed parameter 3: path").is_some());
    h.get_by_label("▶ Run dispersion").click();
    h.step();
    let start = Instant::now();
    let summary = loop {
        std::thread::sleep(Duration::from_millis(50));
        // The window repaints while the worker runs: step, don't wait to settle.
        h.step();
        if let Some(s) = find_label(&h, "P(fail, all criteria)") {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let labels: Vec<String> = h
                .query_all(egui_kittest::kittest::by())
                .filter_map(|n| n.accesskit_node().label())
                .collect();
            panic!("the study did not finish: {labels:?}");
        }
    };
    assert!(summary.contains("Wilson 95 %"), "{summary}");
    // Set 2509 exceeds 15 g at its nominal point, so most samples fail.
    let p: f64 = summary
        .split('=')
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!(p > 0.5 && p <= 1.0, "{summary}");
    let before = h.state().design().clone();
    let button = find_label(&h, "Load sample ").unwrap();
    // The button sits below the window's fold: click it through AccessKit.
    h.get_by_label(&button).click_accesskit();
    h.run();
    let after = h.state().design().clone();
    assert_ne!(after.payload.mass_kg, before.payload.mass_kg);
    assert!(h.state().document().is_dirty());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design().payload.mass_kg, before.payload.mass_kg);
}
