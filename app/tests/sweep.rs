//! Headless tests of the sweep window: run, cancel, sort/filter, load a row, pin, export.

use airbag_core::document::param::Split;
use airbag_core::study::sweep::{SweepParameter, SweepSpec, Values};
use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

fn harness(app: WorkbenchApp) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1800.0, 3200.0])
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

/// Every label text shown that starts with `prefix`.
fn labels(h: &Harness<'_, WorkbenchApp>, prefix: &str) -> Vec<String> {
    h.query_all_by(|n| {
        n.role() == Role::Label
            && (n.label().is_some_and(|l| l.starts_with(prefix))
                || n.value().is_some_and(|v| v.starts_with(prefix)))
    })
    .filter_map(|n| {
        let n = n.accesskit_node();
        n.value().or_else(|| n.label())
    })
    .collect()
}

/// 3 masses × 2 lid minimum pressures, the second above the lid's maximum (invalid designs).
fn small_spec() -> SweepSpec {
    SweepSpec {
        parameters: vec![
            SweepParameter {
                path: "payload.mass_kg".into(),
                values: Values::List(vec![550.0, 600.0, 650.0]),
                split: Split::Each,
            },
            SweepParameter {
                path: "bags[*].vents[lid].min_pressure_pa".into(),
                values: Values::List(vec![8000.0, 99_999.0]),
                split: Split::Each,
            },
        ],
        rtol: Some(1e-5),
        ..SweepSpec::default()
    }
}

fn open_sweep_window(h: &mut Harness<'_, WorkbenchApp>) {
    h.get_by_label("Tools").click();
    h.run();
    h.get_by_label("Sweep…").click();
    h.run();
    assert!(h.query_by_label("▶ Run sweep").is_some());
}

/// The default app with the sweep window open and `label` clicked in it.
fn sweep_window_after_clicking(label: &str) -> Harness<'static, WorkbenchApp> {
    let mut h = harness(WorkbenchApp::default());
    open_sweep_window(&mut h);
    h.get_by_label(label).click();
    h.run();
    h
}

/// Steps frames until the sweep ends.
fn wait_done(h: &mut Harness<'_, WorkbenchApp>, limit: Duration) {
    let start = Instant::now();
    while h.state_mut().sweep_view().running() {
        assert!(
            start.elapsed() < limit,
            "the sweep did not finish in {limit:?}"
        );
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    h.run();
}

fn run_small(h: &mut Harness<'_, WorkbenchApp>) {
    h.state_mut().sweep_view().set_spec(small_spec(), None);
    open_sweep_window(h);
    h.get_by_label("▶ Run sweep").click();
    h.run();
    wait_done(h, Duration::from_secs(120));
}

#[test]
fn a_small_sweep_fills_the_table_and_the_valid_only_filter_hides_rows() {
    let mut h = harness(WorkbenchApp::default());
    run_small(&mut h);
    let report = h.state_mut().sweep_view().report().cloned().unwrap();
    assert_eq!(report.evaluated, 6);
    assert_eq!(report.invalid_designs, 3);
    assert!(report.valid < 6);
    assert_eq!(h.state_mut().sweep_view().rows().len(), 6);
    let counts = labels(&h, "Valid: ");
    assert_eq!(
        counts,
        vec![format!(
            "Valid: {} of 6 evaluated (3 invalid designs, 0 failed runs)",
            report.valid
        )]
    );
    assert_eq!(labels(&h, "Rows: "), vec!["Rows: 6 shown of 6".to_owned()]);
    assert!(
        h.query_by_label("#5").is_some(),
        "the rows are in the table"
    );
    h.get_by_label("Valid only").click();
    h.run();
    assert_eq!(
        labels(&h, "Rows: "),
        vec![format!("Rows: {} shown of 6", report.valid)]
    );
    assert!(
        h.query_by_label("#1").is_none(),
        "an invalid design is hidden"
    );
    // Sorting by a column keeps every row.
    h.get_by_label("Valid only").click();
    h.run();
    // The column of the output table's peak deceleration, by its symbol and display unit.
    h.get_by_label("n_max (g)").click();
    h.run();
    assert_eq!(labels(&h, "Rows: "), vec!["Rows: 6 shown of 6".to_owned()]);
}

#[test]
fn clicking_a_row_loads_its_design_into_the_editor_as_an_undoable_edit() {
    let mut h = harness(WorkbenchApp::default());
    assert_eq!(slider_value(&h, "Mass"), 600.0);
    run_small(&mut h);
    // Grid index 4: the third mass (650 kg), the first lid minimum.
    h.get_by_label("#4").click();
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 650.0);
    assert_eq!(h.state().design().payload.mass_kg, 650.0);
    assert!(h.state().document().is_dirty());
    // The live plots and results follow the editor.
    let (design, _) = h.state().current().unwrap();
    assert_eq!(design.payload.mass_kg, 650.0);
    // Pinning the selected row adds a baseline.
    h.get_by_label("📌 Pin selected").click();
    h.run();
    assert_eq!(h.state().baseline_names().len(), 1);
    assert!(h.state().baseline_names()[0].starts_with("sweep #4"));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 600.0);
}

#[test]
fn cancel_stops_a_large_sweep_early() {
    let mut h = sweep_window_after_clicking("TL Stream Table 1 (2592)");
    assert_eq!(h.state_mut().sweep_view().spec().parameters.len(), 6);
    // 2592 designs take a second or two: make it 20 times larger (51 840 designs).
    let mut spec = h.state_mut().sweep_view().spec().clone();
    spec.parameters[1].values = Values::Range {
        lower: 500.0,
        upper: 2400.0,
        points: 20,
    };
    let base = airbag_core::document::presets::preset("tl-stream.ron")
        .unwrap()
        .unwrap();
    h.state_mut()
        .sweep_view()
        .set_spec(spec, Some(("tl-stream.ron".into(), base)));
    h.run();
    assert!(
        h.query_by_label("51840 grid points").is_some(),
        "the grid size is shown"
    );
    h.get_by_label("▶ Run sweep").click();
    h.step();
    h.step();
    assert!(h.state_mut().sweep_view().running());
    // The window stays interactive while it runs: the Cancel button answers.
    h.get_by_label("Cancel").click();
    h.step();
    h.step();
    assert!(
        h.query_by_label("Cancelling…").is_some() || !h.state_mut().sweep_view().running(),
        "the Cancel button answers"
    );
    wait_done(&mut h, Duration::from_secs(120));
    let report = h.state_mut().sweep_view().report().cloned().unwrap();
    assert!(report.cancelled, "{} of {}", report.evaluated, report.total);
    assert_eq!(report.total, 51_840);
    assert!(report.evaluated < 51_840, "{}", report.evaluated);
    assert!(
        !labels(&h, "Cancelled after").is_empty(),
        "the cancellation is reported"
    );
}

#[test]
fn the_csv_export_and_the_saved_spec_round_trip() {
    let mut h = harness(WorkbenchApp::default());
    run_small(&mut h);
    let dir = std::env::temp_dir().join(format!("airbag-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("sweep.csv");
    h.state_mut().sweep_view().export_csv_path(&csv).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 7, "{text}");
    assert!(
        lines[0].starts_with("index,payload.mass_kg,bags[*].vents[lid].min_pressure_pa,status")
    );
    assert!(lines[2].contains("invalid"), "{}", lines[2]);
    let spec = dir.join("spec.ron");
    h.state_mut().sweep_view().save_spec_path(&spec).unwrap();
    h.state_mut()
        .sweep_view()
        .set_spec(SweepSpec::default(), None);
    h.state_mut().sweep_view().load_spec_path(&spec).unwrap();
    assert_eq!(h.state_mut().sweep_view().spec(), &small_spec());
}

#[test]
fn a_spec_is_built_from_the_current_design_through_the_window() {
    let mut h = harness(WorkbenchApp::default());
    open_sweep_window(&mut h);
    h.get_by_label("New from current design").click();
    h.run();
    assert!(h.query_by_label("Add a parameter to sweep").is_some());
    // The first path offered is the payload mass, shown with its current value.
    h.get_by_label("➕ Add").click();
    h.run();
    let spec = h.state_mut().sweep_view().spec().clone();
    assert_eq!(spec.parameters.len(), 1);
    assert_eq!(spec.parameters[0].path, "payload.mass_kg");
    assert_eq!(
        spec.parameters[0].values,
        Values::Range {
            lower: 300.0,
            upper: 900.0,
            points: 5
        }
    );
    assert_eq!(spec.rtol, Some(1e-6));
    assert!(h.query_by_label("5 grid points").is_some());
    h.get_by_label("payload.mass_kg: points")
        .set_value_accesskit(3.0);
    h.run();
    assert!(h.query_by_label("3 grid points").is_some());
    h.get_by_label("▶ Run sweep").click();
    h.run();
    wait_done(&mut h, Duration::from_secs(120));
    assert_eq!(labels(&h, "Rows: "), vec!["Rows: 3 shown of 3".to_owned()]);
    let masses: Vec<f64> = h
        .state_mut()
        .sweep_view()
        .rows()
        .iter()
        .map(|r| r.values[0])
        .collect();
    assert_eq!(masses, vec![300.0, 600.0, 900.0]);
}

#[test]
fn the_criteria_override_is_edited_from_the_parameter_table() {
    let mut h = harness(WorkbenchApp::default());
    open_sweep_window(&mut h);
    assert_eq!(h.state_mut().sweep_view().spec().criteria, None);
    assert!(
        h.query_by_role_and_label(Role::Slider, "Sweep criteria: Peak g limit")
            .is_none()
    );
    h.get_by_label("Override the design's criteria").click();
    h.run();
    let design_criteria = h.state().design().criteria.clone();
    assert_eq!(
        h.state_mut().sweep_view().spec().criteria.as_ref(),
        Some(&design_criteria),
        "the override starts from the design's criteria"
    );
    h.get_by_role_and_label(Role::Slider, "Sweep criteria: Peak g limit")
        .set_value_accesskit(12.0);
    h.run();
    h.get_by_label("Sweep criteria: DRI limit enabled").click();
    h.run();
    let spec = h.state_mut().sweep_view().spec().clone();
    let c = spec.criteria.unwrap();
    assert_eq!(c.max_g, Some(12.0));
    assert_eq!(c.max_dri, Some(airbag_core::sizing::crew::DRI_LIMIT));
    // The design's own criteria are untouched.
    assert_eq!(h.state().design().criteria, design_criteria);
    h.get_by_label("Override the design's criteria").click();
    h.run();
    assert_eq!(h.state_mut().sweep_view().spec().criteria, None);
}

#[test]
fn the_parameter_picker_shows_labels_units_and_paths() {
    let h = sweep_window_after_clicking("Parameter to add");
    // Each entry of the open list: the table's label, the path, the value with its unit.
    let items: Vec<String> = h
        .query_all_by(|n| n.label().is_some_and(|l| l.contains(" — ")))
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    assert!(
        items
            .iter()
            .any(|l| l == "Mass — payload.mass_kg = 600.0 kg"),
        "{items:?}"
    );
    assert!(
        items.iter().any(|l| l
            .starts_with("Shut at p_A-min — bags[*].vents[lid].min_pressure_pa = ")
            && l.ends_with(" Pa")),
        "{items:?}"
    );
    assert!(
        items
            .iter()
            .any(|l| l.starts_with("Radius R = h0 — bags[main].shape.radius_m = 1.100 m")),
        "{items:?}"
    );
}
