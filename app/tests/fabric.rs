//! The compliant fabric (issue 15 item 3) in the real app, headless through AccessKit:
//! switching it on in a bag's Fabric section, editing its stiffness, and undoing it.

use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

fn harness(app: WorkbenchApp) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 3200.0])
        .build_ui_state(|ui, app: &mut WorkbenchApp| app.ui(ui), app);
    h.run();
    h
}

/// The text shown for a results row (its accessible value).
fn result(h: &Harness<'_, WorkbenchApp>, name: &str) -> String {
    h.get_by(|n| n.role() == Role::Label && n.label().as_deref() == Some(name))
        .accesskit_node()
        .value()
        .unwrap_or_default()
}

/// Steps the app until the run on screen is of the design being edited, for at most 20 s.
fn settle(h: &mut Harness<'_, WorkbenchApp>) {
    let start = Instant::now();
    loop {
        let done = {
            let app = h.state();
            app.current().is_some_and(|(d, _)| d == app.design())
        };
        if done {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(20), "timed out");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run();
}

#[test]
fn a_compliant_fabric_is_switched_on_edited_and_undone_in_one_step_each() {
    let mut h = harness(WorkbenchApp::default());
    let rigid = result(&h, "Peak deceleration");
    // The section is folded: open it, then tick the box.
    h.query_all_by_label("Fabric")
        .next()
        .expect("the first bag's Fabric section")
        .click();
    h.run();
    h.get_by_label("main: compliant fabric").click();
    h.run();
    settle(&mut h);
    let fabric = h.state().design().bags[0].fabric.clone().expect("a fabric");
    assert_eq!(fabric.membrane_stiffness_n_per_m, 1e6);
    let stiff = result(&h, "Peak deceleration");
    assert_ne!(rigid, stiff, "the stretch changed nothing");
    // A softer fabric through its row.
    let row = "main: membrane stiffness";
    h.get_by_role_and_label(Role::Slider, row)
        .set_value_accesskit(1e4);
    h.run();
    settle(&mut h);
    let soft = h.state().design().bags[0].fabric.clone().expect("a fabric");
    assert_eq!(soft.membrane_stiffness_n_per_m, 1e4);
    assert_ne!(result(&h, "Peak deceleration"), stiff);
    // Undo the stiffness, then the fabric.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design().bags[0].fabric, Some(fabric));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    settle(&mut h);
    assert!(h.state().design().bags[0].fabric.is_none());
    assert_eq!(result(&h, "Peak deceleration"), rigid);
}
