//! Headless tests of the real app, driven through AccessKit queries with egui_kittest.

use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::path::PathBuf;

fn harness(app: WorkbenchApp) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 3200.0])
        .build_ui_state(|ui, app: &mut WorkbenchApp| app.ui(ui), app);
    h.run();
    h
}

/// The text shown for a results row, read through its accessible value.
fn result(h: &Harness<'_, WorkbenchApp>, name: &str) -> String {
    // The value label is named by its row's name label (labelled-by), so its accessible
    // label is the name and its value the text shown.
    h.get_by(|n| n.role() == Role::Label && n.label().as_deref() == Some(name))
        .accesskit_node()
        .value()
        .unwrap_or_default()
}

fn slider_value(h: &Harness<'_, WorkbenchApp>, name: &str) -> f64 {
    h.get_by_role_and_label(Role::Slider, name)
        .accesskit_node()
        .numeric_value()
        .unwrap_or(f64::NAN)
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airbag-app-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn changing_the_mass_changes_the_peak_g() {
    let mut h = harness(WorkbenchApp::default());
    let before = result(&h, "Peak deceleration");
    assert!(before.ends_with(" ms"), "{before}");
    assert_eq!(slider_value(&h, "Mass"), 600.0);
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(800.0);
    h.run();
    assert_eq!(h.state().design().payload.mass_kg, 800.0);
    let after = result(&h, "Peak deceleration");
    assert_ne!(before, after, "peak g did not change with the mass");
}

#[test]
fn changing_a_vent_area_changes_the_peak_g() {
    let mut h = harness(WorkbenchApp::default());
    let before = result(&h, "Peak deceleration");
    let name = "main/burst: Area";
    let area = slider_value(&h, name);
    let preset = airbag_core::document::presets::default_design();
    assert_eq!(area, preset.bags[0].vents[0].max_area());
    h.get_by_role_and_label(Role::Slider, name)
        .set_value_accesskit(0.1);
    h.run();
    let after = result(&h, "Peak deceleration");
    assert_ne!(before, after);
    assert_eq!(slider_value(&h, name), 0.1);
}

#[test]
fn undo_restores_the_previous_value_and_redo_reapplies_it() {
    let mut h = harness(WorkbenchApp::default());
    let peak = result(&h, "Peak deceleration");
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(750.0);
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 750.0);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 600.0);
    assert_eq!(result(&h, "Peak deceleration"), peak);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Y);
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 750.0);
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 750.0, "nothing more to redo");
    // The Edit menu's Undo goes through the same command.
    h.get_by_label("Edit").click();
    h.run();
    h.get_by(|n| n.role() == Role::Button && n.label().is_some_and(|l| l.starts_with("Undo")))
        .click();
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 600.0);
}

#[test]
fn loading_a_preset_through_the_open_path_updates_the_editor() {
    let mut h = harness(WorkbenchApp::default());
    assert_eq!(slider_value(&h, "Mass"), 600.0);
    let dir = temp_dir("open");
    let path = dir.join("rig.ron");
    let text = airbag_core::document::presets::PRESETS
        .iter()
        .find(|(n, _)| *n == "drop-rig-variable-vent.ron")
        .unwrap()
        .1;
    std::fs::write(&path, text).unwrap();
    h.state_mut().open_path(&path).unwrap();
    h.run();
    let rig = airbag_core::document::io::load_design(&path).unwrap();
    assert_eq!(slider_value(&h, "Mass"), rig.payload.mass_kg);
    assert_ne!(rig.payload.mass_kg, 600.0);
    assert_eq!(h.state().document().file_name(), "rig.ron");
    // The built-in presets menu takes the same way.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Built-in presets").click();
    h.run();
    h.get_by_label("tl-stream.ron").click();
    h.run();
    assert_eq!(slider_value(&h, "Mass"), 600.0);
}

#[test]
fn an_invalid_file_shows_the_error_and_keeps_the_design() {
    let mut h = harness(WorkbenchApp::default());
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(650.0);
    h.run();
    let dir = temp_dir("bad");
    let path = dir.join("bad.ron");
    std::fs::write(&path, "(\n  name: \"x\",\n  colour: 3,\n)").unwrap();
    let err = h.state_mut().open_path(&path).unwrap_err();
    h.run();
    assert!(err.contains("bad.ron:3:"), "{err}");
    assert!(err.contains("colour"), "{err}");
    // The full located error is on screen, and the design is untouched.
    let shown: Vec<String> = h
        .query_all_by(|n| {
            n.role() == Role::Label && n.value().is_some_and(|v| v.contains("bad.ron:3:"))
        })
        .filter_map(|n| n.accesskit_node().value())
        .collect();
    assert!(shown.iter().any(|v| v.contains("colour")), "{shown:?}");
    assert_eq!(h.state().design().payload.mass_kg, 650.0);
    h.get_by_label("OK").click();
    h.run();
    assert!(h.state().error().is_none());
    assert_eq!(slider_value(&h, "Mass"), 650.0);
}

#[test]
fn pinning_a_run_adds_a_baseline() {
    let mut h = harness(WorkbenchApp::default());
    assert!(h.state().baseline_names().is_empty());
    h.get_by_label("📌 Pin as baseline").click();
    h.run();
    assert_eq!(h.state().baseline_names().len(), 1);
    assert!(h.query_by_label("Baseline 1 name").is_some());
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(700.0);
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::B);
    h.run();
    let names = h.state().baseline_names();
    assert_eq!(names.len(), 2);
    assert_ne!(names[0], names[1]);
}

#[test]
fn an_invalid_value_is_shown_in_place_and_the_last_run_stays() {
    let mut h = harness(WorkbenchApp::default());
    let peak = result(&h, "Peak deceleration");
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(-5.0);
    h.run();
    // In place under the field, and in the editor's list of problems.
    let shown = h
        .query_all_by(|n| {
            n.value()
                .is_some_and(|v| v.contains("must be positive, got -5"))
                && n.role() == Role::Label
        })
        .count();
    assert!(shown >= 2, "{shown}");
    assert_eq!(
        result(&h, "Peak deceleration"),
        peak,
        "the last valid run stays"
    );
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(600.0);
    h.run();
    assert_eq!(
        h.query_all_by(|n| n.value().is_some_and(|v| v.contains("must be positive")))
            .count(),
        0
    );
}

#[test]
fn saving_is_atomic_and_clears_the_unsaved_mark() {
    let mut h = harness(WorkbenchApp::default());
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(610.0);
    h.run();
    assert!(h.state().document().title().starts_with("● "));
    let dir = temp_dir("save");
    let path = dir.join("mine.ron");
    h.state_mut().save_to(&path).unwrap();
    h.run();
    assert!(!h.state().document().title().starts_with("● "));
    assert_eq!(
        airbag_core::document::io::load_design(&path)
            .unwrap()
            .payload
            .mass_kg,
        610.0
    );
}

#[test]
fn the_dri_criterion_is_switched_on_and_set_in_the_criteria_section() {
    let mut h = harness(WorkbenchApp::default());
    assert_eq!(h.state().design().criteria.max_dri, None);
    assert!(
        h.query_by_role_and_label(Role::Slider, "DRI limit")
            .is_none()
    );
    h.get_by_label("DRI limit enabled").click();
    h.run();
    // Switched on at MIL-S-9479's limit.
    assert_eq!(
        h.state().design().criteria.max_dri,
        Some(airbag_core::sizing::crew::DRI_LIMIT)
    );
    h.get_by_role_and_label(Role::Slider, "DRI limit")
        .set_value_accesskit(12.5);
    h.run();
    assert_eq!(h.state().design().criteria.max_dri, Some(12.5));
    assert_eq!(slider_value(&h, "DRI limit"), 12.5);
    h.get_by_label("DRI limit enabled").click();
    h.run();
    assert_eq!(h.state().design().criteria.max_dri, None);
}

/// The published value the results panel should show for `key` of the case `file`.
fn published(file: &str, key: &str) -> String {
    let (_, text) = airbag_core::validation::reference::BUILTIN
        .iter()
        .find(|(f, _)| *f == file)
        .unwrap();
    let case = airbag_core::validation::reference::ReferenceCase::parse(text, file).unwrap();
    let e = case.expected.iter().find(|e| e.key == key).unwrap();
    match e.published {
        airbag_core::validation::reference::Published::Value(v) => {
            airbag_core::validation::reference::fmt_num(v)
        }
        ref other => panic!("{file}: {key} is {other:?}"),
    }
}

#[test]
fn the_results_show_table_2s_published_values_for_a_table_2_preset() {
    // The default design is Table 2's set 2524: the paper's n_max beside ours.
    let mut h = harness(WorkbenchApp::default());
    let shown = result(&h, "Published Peak deceleration n_max");
    let peak = airbag_core::simulate(&airbag_core::document::presets::default_design())
        .unwrap()
        .summary
        .peak_g;
    let want = format!(
        "{} g · here {} g",
        published("tl-stream-2524.ron", "peak_g"),
        airbag_core::validation::reference::fmt_num(peak)
    );
    assert_eq!(shown, want);
    // The case's own discussion line, whatever it cites.
    let (_, text) = airbag_core::validation::reference::BUILTIN
        .iter()
        .find(|(f, _)| *f == "tl-stream-2524.ron")
        .unwrap();
    let case = airbag_core::validation::reference::ReferenceCase::parse(text, "tl-stream-2524.ron")
        .unwrap();
    let why = format!("Why they differ: {}", case.discussion);
    assert!(
        h.query_all_by(|n| n.value().is_some_and(|l| l == why))
            .next()
            .is_some(),
        "no {why:?}"
    );
    // The paper's recommended set 2509, through the built-in presets menu.
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Built-in presets").click();
    h.run();
    h.get_by_label("tl-stream-2509.ron").click();
    h.run();
    let shown = result(&h, "Published Peak deceleration n_max");
    assert!(
        shown.starts_with(&format!(
            "{} g · here ",
            published("tl-stream-2509.ron", "peak_g")
        )),
        "{shown}"
    );
    let w = result(&h, "Published Work W");
    assert!(
        w.starts_with(&published("tl-stream-2509.ron", "work_j")),
        "{w}"
    );
    // An edited design is no longer the published one.
    h.get_by_role_and_label(Role::Slider, "Mass")
        .set_value_accesskit(700.0);
    h.run();
    assert!(
        h.query_by(|n| n.label().as_deref() == Some("Published Peak deceleration n_max"))
            .is_none()
    );
}
