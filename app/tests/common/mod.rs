//! Helpers shared by the workbench's kittest files (`mod common;` in each; each file uses
//! the ones it needs).
#![allow(dead_code)]

use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

/// The whole app in a tall headless window, run until it settles.
pub fn harness(app: WorkbenchApp) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 3200.0])
        .build_ui_state(|ui, app: &mut WorkbenchApp| app.ui(ui), app);
    h.run();
    h
}

/// The text shown for a results row (its accessible value), if the row is there.
pub fn result(h: &Harness<'_, WorkbenchApp>, name: &str) -> Option<String> {
    h.query_by(|n| n.role() == Role::Label && n.label().as_deref() == Some(name))
        .map(|n| n.accesskit_node().value().unwrap_or_default())
}

/// Steps the app until the run on screen is of the design being edited, for at most 60 s (a
/// rigid-body run on the worker thread of a loaded 2-core machine). Each wait steps one frame,
/// so a worker's repaints cannot make it fail; the final `run` comes when the worker is idle.
pub fn settle(h: &mut Harness<'_, WorkbenchApp>) {
    let start = Instant::now();
    loop {
        let done = {
            let app = h.state();
            app.current().is_some_and(|(d, _)| d == app.design())
        };
        if done {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "timed out");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run();
}

/// Opens Tools ▸ Landing envelope and sets a coarse, quick search: a direction every
/// `direction_step_deg`, drift speeds up to 4 m/s in steps of 2 m/s, bisected to 0.5 m/s.
pub fn open_coarse_envelope(h: &mut Harness<'_, WorkbenchApp>, direction_step_deg: f64) {
    h.get_by_label("Tools").click();
    h.run();
    h.get_by_label("Landing envelope…").click();
    h.run();
    for (name, v) in [
        ("Direction step", direction_step_deg),
        ("Largest drift speed", 4.0),
        ("Scan step", 2.0),
        ("Tolerance", 0.5),
    ] {
        // The number field, not its row's label.
        h.get_by(|n| n.label().as_deref() == Some(name) && n.role() != Role::Label)
            .set_value_accesskit(v);
        h.run();
    }
}
