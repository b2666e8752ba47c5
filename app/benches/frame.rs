//! Frame time of one edit → rerun → replot of `tl-stream-2509` (the three-bag TL Stream with
//! the paper's recommended vent set, the design docs/performance.md's frame figures are measured on): the mass
//! slider is moved through AccessKit and one frame of the real app (layout, simulation, plots)
//! is run headless.

use airbag_workbench::WorkbenchApp;
use criterion::{Criterion, criterion_group, criterion_main};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

fn frame(c: &mut Criterion) {
    let mut h = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(
            |ui, app: &mut WorkbenchApp| app.ui(ui),
            WorkbenchApp::with_design(
                airbag_core::document::presets::preset("tl-stream-2509.ron")
                    .expect("preset exists")
                    .expect("preset parses"),
            ),
        );
    h.run();
    let mut mass = 600.0;
    c.bench_function("edit mass, rerun, replot (tl-stream-2509)", |b| {
        b.iter(|| {
            mass = if mass == 600.0 { 610.0 } else { 600.0 };
            h.get_by_role_and_label(Role::Slider, "Mass")
                .set_value_accesskit(mass);
            h.step();
        });
    });
    c.bench_function("idle frame (tl-stream-2509)", |b| b.iter(|| h.step()));
    eprintln!(
        "app-measured CPU time of the last frame: {:?}",
        h.state().frame_time()
    );
}

/// The same for a rigid-body design (`tl-stream-level`): the drift-speed slider moves, the
/// run (longer than a frame) goes to the worker thread, and the frame replots the last run.
/// What the UI thread spends per slider move; the run's own time is in the status bar.
fn landing_frame(c: &mut Criterion) {
    let mut h = Harness::builder()
        .with_size([1440.0, 900.0])
        .build_ui_state(
            |ui, app: &mut WorkbenchApp| app.ui(ui),
            WorkbenchApp::with_design(
                airbag_core::document::presets::preset("tl-stream-level.ron")
                    .expect("preset exists")
                    .expect("preset parses"),
            ),
        );
    h.run_steps(4);
    let mut drift = 2.0;
    c.bench_function(
        "edit drift, rerun off-thread, replot (tl-stream-level)",
        |b| {
            b.iter(|| {
                drift = if drift == 2.0 { 2.1 } else { 2.0 };
                h.get_by_role_and_label(Role::Slider, "Drift speed")
                    .set_value_accesskit(drift);
                h.step();
            });
        },
    );
    // How long one rigid-body run of it takes (the plotting trace included).
    let design = h.state().design().clone();
    c.bench_function("rigid-body run with plot trace (tl-stream-level)", |b| {
        b.iter(|| airbag_workbench::run_now(0, &design, false));
    });
    eprintln!(
        "app-measured CPU time of the last frame: {:?}",
        h.state().frame_time()
    );
}

criterion_group!(benches, frame, landing_frame);
criterion_main!(benches);
