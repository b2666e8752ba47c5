//! The tool windows reached from the app's Tools menu, headless through AccessKit.

use airbag_workbench::WorkbenchApp;
use airbag_workbench::tools::Tools;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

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

fn open_tool(h: &mut Harness<'_, WorkbenchApp>, label: &str) {
    h.get_by_label("Tools").click();
    h.run();
    h.get_by_label(label).click();
    h.run();
}

#[test]
fn the_budget_window_edits_the_design_as_an_undoable_edit() {
    let mut h = harness();
    open_tool(&mut h, "Weight budget and rescue envelope…");
    let name = "Budget: JP Hobby 120 mm power";
    let before = h
        .get_by_role_and_label(Role::Slider, name)
        .accesskit_node()
        .numeric_value()
        .unwrap();
    h.get_by_role_and_label(Role::Slider, name)
        .set_value_accesskit(before * 1.5);
    h.run();
    let fan = &h.state().design().budget.inflation.fans[0];
    assert!((fan.power_w - before * 1.5).abs() < 1e-9, "{}", fan.power_w);
    assert!(
        h.state().document().is_dirty(),
        "a budget edit marks the design unsaved"
    );
}

#[test]
fn the_crew_validation_and_drop_test_windows_open_from_the_menu() {
    for (item, shows) in [
        ("Crew tolerance (DRI)…", "Crew tolerance"),
        ("Validation report…", "Validation report"),
        ("Compare with a drop test…", "Drop-test CSV path"),
    ] {
        let mut h = harness();
        open_tool(&mut h, item);
        assert!(h.query_by_label(shows).is_some(), "{item} did not open");
    }
}

#[test]
fn every_registered_tool_opens_its_window_from_the_menu() {
    let tools = Tools::default();
    let menu = tools.menu();
    assert_eq!(menu.len(), 7, "the sweep and the six other tools");
    let mut h = harness();
    for (tool, label) in &menu {
        let title = tools.title(*tool).unwrap();
        assert!(
            h.query_by_label(title).is_none(),
            "{title} is open before its menu entry is clicked"
        );
        open_tool(&mut h, label);
        let window = h
            .query_by_label(title)
            .unwrap_or_else(|| panic!("{label} did not open {title}"))
            .rect();
        // Every window stays below the menu bar, so the next menu entry can be reached.
        let menu = h.get_by_label("Tools").rect();
        assert!(window.top() >= menu.bottom(), "{title} covers the menu bar");
    }
}
