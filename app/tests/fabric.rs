//! The compliant fabric in the real app, headless through AccessKit:
//! switching it on in a bag's Fabric section, editing its stiffness, and undoing it.

use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;

mod common;
use common::{harness, result, settle};

#[test]
fn a_compliant_fabric_is_switched_on_edited_and_undone_in_one_step_each() {
    let mut h = harness(WorkbenchApp::default());
    let rigid = result(&h, "Peak deceleration").expect("the peak row");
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
    let stiff = result(&h, "Peak deceleration").expect("the peak row");
    assert_ne!(rigid, stiff, "the stretch changed nothing");
    // A softer fabric through its row.
    let row = "main: membrane stiffness";
    h.get_by_role_and_label(Role::Slider, row)
        .set_value_accesskit(1e4);
    h.run();
    settle(&mut h);
    let soft = h.state().design().bags[0].fabric.clone().expect("a fabric");
    assert_eq!(soft.membrane_stiffness_n_per_m, 1e4);
    assert_ne!(
        result(&h, "Peak deceleration").expect("the peak row"),
        stiff
    );
    // Undo the stiffness, then the fabric.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design().bags[0].fabric, Some(fabric));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    settle(&mut h);
    assert!(h.state().design().bags[0].fabric.is_none());
    assert_eq!(
        result(&h, "Peak deceleration").expect("the peak row"),
        rigid
    );
}
