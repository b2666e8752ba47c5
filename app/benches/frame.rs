//! Frame time of one edit → rerun → replot of `tl-stream-2509` (the three-bag TL Stream with
//! the paper's recommended vent set, the design the README's figure was measured on): the mass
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

criterion_group!(benches, frame);
criterion_main!(benches);
