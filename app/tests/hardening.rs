//! Crash recovery and extreme values: the workbench under abuse.

use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::path::PathBuf;
use std::time::Duration;

fn harness(app: WorkbenchApp) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 3200.0])
        .build_ui_state(|ui, app: &mut WorkbenchApp| app.ui(ui), app);
    h.run();
    h
}

fn slider_value(h: &Harness<'_, WorkbenchApp>, name: &str) -> f64 {
    h.get_by_role_and_label(Role::Slider, name)
        .accesskit_node()
        .numeric_value()
        .unwrap_or(f64::NAN)
}

fn result(h: &Harness<'_, WorkbenchApp>, name: &str) -> String {
    h.get_by(|n| n.role() == Role::Label && n.label().as_deref() == Some(name))
        .accesskit_node()
        .value()
        .unwrap_or_default()
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airbag-hard-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Edits the mass to `mass` with autosave in `dir`, then "crashes" (drops without exiting).
fn crash_with_unsaved_mass(dir: &std::path::Path, mass: f64) -> PathBuf {
    let mut app = WorkbenchApp::with_recovery_dir(
        airbag_core::document::presets::default_design(),
        dir.to_owned(),
    );
    app.set_autosave_interval(Duration::ZERO);
    let mut h = harness(app);
    let file = h.state().recovery_file().unwrap();
    assert!(!file.exists(), "no recovery file while nothing is unsaved");
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(mass);
    h.run();
    assert!(file.exists(), "unsaved edits are autosaved");
    drop(h);
    file
}

#[test]
fn an_unsaved_design_is_offered_for_restoring_at_the_next_start() {
    let dir = temp_dir("restore");
    let file = crash_with_unsaved_mass(&dir, 777.0);
    let mut h = harness(WorkbenchApp::with_recovery_dir(
        airbag_core::document::presets::default_design(),
        dir.clone(),
    ));
    let asked = h
        .query_all_by(|n| {
            n.role() == Role::Label
                && (n
                    .label()
                    .is_some_and(|l| l.starts_with("Restore unsaved design from"))
                    || n.value()
                        .is_some_and(|v| v.starts_with("Restore unsaved design from")))
        })
        .count();
    assert_eq!(asked, 1, "the restore question is shown");
    assert!(file.exists(), "the file stays until answered");
    h.get_by_label("Restore").click();
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 777.0);
    assert!(
        h.state().document().is_dirty(),
        "a restored design is unsaved"
    );
    // Saving removes the recovery file.
    let saved = dir.join("saved.ron");
    h.state_mut().save_to(&saved).unwrap();
    h.run();
    assert!(!file.exists(), "saving removes the recovery file");
}

#[test]
fn discarding_the_recovered_design_removes_the_file() {
    let dir = temp_dir("discard");
    let file = crash_with_unsaved_mass(&dir, 640.0);
    let mut h = harness(WorkbenchApp::with_recovery_dir(
        airbag_core::document::presets::default_design(),
        dir,
    ));
    h.get_by_label("Discard").click();
    h.run();
    assert!(!file.exists());
    assert_eq!(slider_value(&h, "Mass"), 600.0);
    assert!(h.query_by_label("Restore").is_none());
}

#[test]
fn a_run_that_hits_its_cap_shows_the_error_and_the_last_good_run_stays() {
    let mut h = harness(WorkbenchApp::default());
    let first = result(&h, "Peak deceleration");
    // Extreme but valid: 5000 kg on a 1 mm² vent. It runs (and fails the criteria).
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(5000.0);
    h.run();
    h.get_by_role_and_label(Role::Slider, "main/burst: Area")
        .set_value_accesskit(1e-6);
    h.run();
    settle(&mut h, |h| result(h, "Peak deceleration") != first);
    let peak = result(&h, "Peak deceleration");
    assert_ne!(peak, first, "the extreme design ran");
    assert!(
        h.state().frame_time() < Duration::from_secs(1),
        "the window kept painting: {:?}",
        h.state().frame_time()
    );
    assert_eq!(h.state().current().unwrap().0.payload.mass_kg, 5000.0);
    // Now a step cap it cannot finish within. (The solver settings are folded away in the
    // editor: a scripted edit, undoable like any other.)
    h.state_mut().design_mut().solver.max_steps = 10;
    h.run();
    settle(&mut h, |h| !failures(h).is_empty());
    let errors = failures(&h);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("cap of 10 steps"), "{}", errors[0]);
    assert_eq!(
        result(&h, "Peak deceleration"),
        peak,
        "the last good run stays on screen"
    );
    // Raising the cap again clears the error.
    h.state_mut().design_mut().solver.max_steps = 100_000;
    h.run();
    settle(&mut h, |h| failures(h).is_empty());
    assert!(failures(&h).is_empty());
}

/// The "run failed" messages on screen.
fn failures(h: &Harness<'_, WorkbenchApp>) -> Vec<String> {
    h.query_all_by(|n| {
        n.role() == Role::Label && n.value().is_some_and(|v| v.contains("The run failed"))
    })
    .filter_map(|n| n.accesskit_node().value())
    .collect()
}

/// Steps frames (a worker run may be under way) until `done` or 10 s.
fn settle(h: &mut Harness<'_, WorkbenchApp>, done: impl Fn(&Harness<'_, WorkbenchApp>) -> bool) {
    let start = std::time::Instant::now();
    while !done(h) && start.elapsed() < Duration::from_secs(10) {
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
}
