//! Share links in the app: File ▸ Copy share link, File ▸ Open link… (an undoable load), and
//! a bad link shown as an error with the design kept.

use airbag_core::document::presets;
use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

fn harness(app: WorkbenchApp) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 2400.0])
        .build_ui_state(|ui, app: &mut WorkbenchApp| app.ui(ui), app);
    h.run();
    h
}

/// Clicks the menu item whose label starts with `label` (its shortcut text follows it).
fn menu_item(h: &mut Harness<'_, WorkbenchApp>, label: &str) {
    h.get_by(|n| n.role() == Role::Button && n.label().is_some_and(|l| l.starts_with(label)))
        .click();
}

fn lee() -> airbag_core::Design {
    presets::preset("lee-1991-box.ron").unwrap().unwrap()
}

#[test]
fn a_pasted_link_opens_its_design_as_an_undoable_edit() {
    let mut h = harness(WorkbenchApp::default());
    let default_name = h.state().design().name.clone();
    let link = airbag_core::document::share::link("http://127.0.0.1:8080/", &lee());
    h.get_by_label("File").click();
    h.run();
    menu_item(&mut h, "Open link…");
    h.run();
    let field = h.get_by_label("Share link");
    field.focus();
    field.type_text(&link);
    h.run();
    h.get_by_role_and_label(Role::Button, "Open").click();
    h.run();
    assert_eq!(h.state().design(), &lee());
    assert_eq!(h.state().document().file_name(), "shared link");
    let (ran, _) = h.state().current().unwrap();
    assert_eq!(ran, &lee(), "the link's design was simulated");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design().name, default_name);
}

#[test]
fn a_bad_link_is_an_error_and_the_design_stays() {
    let mut h = harness(WorkbenchApp::default());
    let before = h.state().design().clone();
    let good = h.state().share_link();
    for bad in [
        format!("{}X!", &good[..good.len() - 40]),
        "http://127.0.0.1:8080/#d=9abc".to_owned(),
        "http://127.0.0.1:8080/#d=1AAAA".to_owned(),
        "no link at all".to_owned(),
    ] {
        assert!(h.state_mut().open_link(&bad).is_err(), "{bad}");
        h.run();
        assert_eq!(h.state().design(), &before);
        let error = h.state().error().unwrap_or_default().to_owned();
        assert!(!error.is_empty(), "{bad}");
        assert!(h.query_by_label_contains("Cannot open the link").is_some());
        h.get_by_label("OK").click();
        h.run();
        assert!(h.state().error().is_none());
    }
}

#[test]
fn copy_share_link_makes_a_link_of_the_design() {
    let mut h = harness(WorkbenchApp::default());
    let link = h.state().share_link();
    assert!(link.starts_with(airbag_core::document::share::DEFAULT_BASE));
    assert_eq!(
        &airbag_core::document::share::decode(&link).unwrap(),
        h.state().design()
    );
    h.get_by_label("File").click();
    h.run();
    menu_item(&mut h, "Copy share link");
    h.step();
    let copied = h
        .output()
        .platform_output
        .commands
        .iter()
        .any(|c| matches!(c, egui::OutputCommand::CopyText(t) if *t == link));
    h.run();
    assert!(
        copied || h.query_by_label_contains("Copied a link").is_some(),
        "the link was not copied"
    );
    assert!(h.query_by_label_contains("Copied a link").is_some());
}
