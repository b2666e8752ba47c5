//! Headless tests of the drop-test view: a synthetic measurement (made from a simulation, as
//! in `tests/droptest.rs`) loaded through the path field, and a malformed fixture.

use airbag_core::document::presets::preset;
use airbag_core::physics::atmosphere::STANDARD_GRAVITY;
use airbag_core::validation::droptest::DropTest;
use airbag_core::validation::metrics::{
    COMPARE_TRACE_INTERVAL_S, SimulatedChannels, SyntheticSpec, synthetic_test,
};
use airbag_core::{Design, Run, simulate};
use airbag_workbench::tools::droptest::{DropTestCommand, DropTestView};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::path::PathBuf;

struct Host {
    view: DropTestView,
    design: Design,
    run: Run,
    overlays: Option<usize>,
}

/// The drop rig with a dense trace, and its run.
fn rig() -> (Design, Run) {
    let mut d = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
    d.solver.output_interval_s = Some(COMPARE_TRACE_INTERVAL_S);
    let run = simulate(&d).unwrap();
    (d, run)
}

fn harness(design: Design, run: Run) -> Harness<'static, Host> {
    let host = Host {
        view: DropTestView::new(),
        design,
        run,
        overlays: None,
    };
    let mut h = Harness::builder()
        .with_size([1400.0, 1600.0])
        .build_ui_state(
            |ui, host: &mut Host| match host.view.ui(ui, &host.design, Some(&host.run)) {
                DropTestCommand::Overlay(o) => host.overlays = Some(o.len()),
                DropTestCommand::ClearOverlay => host.overlays = None,
                DropTestCommand::None => {}
            },
            host,
        );
    h.run();
    h
}

/// Types `path` into the path field and presses Load.
fn load(h: &mut Harness<'_, Host>, path: &str) {
    let field = h.get_by_label("Drop-test CSV path");
    field.focus();
    h.run();
    h.get_by_label("Drop-test CSV path").type_text(path);
    h.run();
    h.get_by_role_and_label(Role::Button, "Load").click();
    h.run();
    h.run();
}

fn value(h: &Harness<'_, Host>, name: &str) -> String {
    h.get_by(|n| n.label().as_deref() == Some(name) && n.value().is_some())
        .accesskit_node()
        .value()
        .unwrap_or_default()
}

fn percent(text: &str) -> f64 {
    text.trim_end_matches(" %")
        .trim_start_matches('+')
        .parse()
        .unwrap()
}

#[test]
fn a_synthetic_drop_loaded_by_path_compares_with_a_small_peak_error() {
    let (d, run) = rig();
    let sim = SimulatedChannels::from_run(&d, &run, None).unwrap();
    let spec = SyntheticSpec {
        sample_rate_hz: 5000.0,
        offset_s: 0.0123,
        duration_s: 0.5,
        pressure_noise_pa: 100.0,
        accel_noise_mps2: 0.5 * STANDARD_GRAVITY,
        seed: 11,
    };
    let text = DropTest::to_logger_csv(&synthetic_test(&sim, &spec));
    let dir = std::env::temp_dir().join(format!("airbag-droptest-view-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("synthetic.csv");
    std::fs::write(&path, text).unwrap();

    let mut h = harness(d, run);
    load(&mut h, &path.display().to_string());
    // The mapping step shows every column.
    h.get_by_label("time [ms]");
    h.get_by_label("pressure [kPa]");
    let c = h.state().view.comparison().expect("a comparison").clone();
    assert!((c.offset_s - 0.0123).abs() < 3e-4, "{}", c.offset_s);
    for q in ["gauge pressure", "acceleration", "displacement (stroke)"] {
        let peak = value(&h, &format!("Peak error: {q}"));
        assert!(percent(&peak).abs() < 3.0, "{q}: {peak}");
        value(&h, &format!("Time of peak error: {q}"));
        value(&h, &format!("RMSE: {q}"));
    }
    assert_eq!(h.state().overlays, Some(c.overlays.len()), "overlays sent");
    // A mapping option re-imports: the flipped accelerometer no longer matches.
    h.get_by_label("Flip acceleration sign").click();
    h.run();
    let flipped = h.state().view.comparison().map(|c| c.offset_s);
    let peak = h.query_by(|n| {
        n.label().as_deref() == Some("Peak error: acceleration") && n.value().is_some()
    });
    let matches = peak
        .and_then(|n| n.accesskit_node().value())
        .is_some_and(|v| percent(&v).abs() < 3.0);
    assert!(
        !matches || flipped != Some(c.offset_s),
        "flipping the sign changed nothing"
    );
}

#[test]
fn a_malformed_file_shows_its_row_error() {
    let (d, run) = rig();
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/droptest/bad-number.csv");
    let mut h = harness(d, run);
    load(&mut h, &path.display().to_string());
    let e = value(&h, "Import");
    assert!(e.contains("line 4") && e.contains("`0.2O`"), "{e}");
    assert!(h.state().view.comparison().is_none());
    assert_eq!(h.state().overlays, None);
}
