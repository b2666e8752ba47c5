//! The hinged lid in the real app, headless through AccessKit: adding one with the
//! editor's button, editing its mass through its row, converting a variable vent, and the
//! lid-angle plot and results that follow.

use airbag_core::Vent;
use airbag_core::physics::hinged_lid::LidAreaLaw;
use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

mod common;
use common::{harness, result, settle};

fn slider_value(h: &Harness<'_, WorkbenchApp>, name: &str) -> f64 {
    h.get_by_role_and_label(Role::Slider, name)
        .accesskit_node()
        .numeric_value()
        .unwrap_or(f64::NAN)
}

#[test]
fn adding_a_hinged_lid_and_changing_its_mass_reruns_with_its_angle_plotted() {
    let mut h = harness(WorkbenchApp::default());
    // The default design has no hinged lid: no lid-angle plot, no max-angle row.
    assert!(h.query_by_label("Lid angle (hinged lids)").is_none());
    assert!(result(&h, "Max lid angle main/flap").is_none());
    let vents_before = h.state().design().bags[0].vents.len();

    // One "➕ Hinged lid" button per bag; the first is the first bag's.
    h.query_all_by_label("➕ Hinged lid")
        .next()
        .expect("a ➕ Hinged lid button")
        .click();
    h.run();
    settle(&mut h);
    let vents = &h.state().design().bags[0].vents;
    assert_eq!(vents.len(), vents_before + 1);
    let Some(Vent::Hinged {
        name,
        area_m2,
        crack_pressure_pa,
        ..
    }) = vents.last()
    else {
        panic!("the new vent is not a hinged lid: {:?}", vents.last());
    };
    assert_eq!(name, "flap");
    // Its defaults are the twin of the bag's variable vent.
    let Some(Vent::Variable {
        max_area_m2,
        min_pressure_pa,
        ..
    }) = vents.iter().find(|v| matches!(v, Vent::Variable { .. }))
    else {
        panic!("the default design's bag has a variable vent");
    };
    assert_eq!(area_m2, max_area_m2);
    assert_eq!(crack_pressure_pa, min_pressure_pa);
    h.state()
        .design()
        .validate()
        .expect("the new flap is valid");

    // The editor shows it with its kind, its rows and its derived figures.
    assert!(
        h.query_by(
            |n| n.role() == Role::Label && n.value().as_deref() == Some("Hinged lid (dynamic)")
        )
        .is_some()
    );
    let figures = result(&h, "main/flap: flap figures").expect("the flap's figures");
    assert!(figures.contains(" Hz"), "{figures}");
    assert!(figures.contains("p_A-max"), "{figures}");
    // The lid-angle plot and the max-angle row appear.
    assert!(h.query_by_label("Lid angle (hinged lids)").is_some());
    let angle = result(&h, "Max lid angle main/flap").expect("a max lid angle row");
    assert!(angle.contains("° at "), "{angle}");

    // A heavier flap through its row: the run reruns and the lid opens differently.
    let mass = "main/flap: Flap mass";
    let m0 = slider_value(&h, mass);
    assert!(m0 > 0.0, "{m0}");
    h.get_by_role_and_label(Role::Slider, mass)
        .set_value_accesskit(10.0);
    h.run();
    settle(&mut h);
    let Some(Vent::Hinged { mass_kg, .. }) = h.state().design().bags[0].vents.last() else {
        panic!("still a hinged lid");
    };
    assert_eq!(*mass_kg, 10.0);
    assert_eq!(slider_value(&h, mass), 10.0);
    let heavier = result(&h, "Max lid angle main/flap").expect("a max lid angle row");
    assert_ne!(
        angle, heavier,
        "the max lid angle did not change with the mass"
    );
    let figures_heavier = result(&h, "main/flap: flap figures").expect("the flap's figures");
    assert_ne!(figures, figures_heavier, "f_n follows the mass");

    // One undo step each: the mass, then the added lid.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(slider_value(&h, mass), m0);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    settle(&mut h);
    assert_eq!(h.state().design().bags[0].vents.len(), vents_before);
    assert!(h.query_by_label("Lid angle (hinged lids)").is_none());
}

#[test]
fn converting_a_variable_vent_is_one_undo_step_and_the_area_law_can_change() {
    let mut h = harness(WorkbenchApp::default());
    let before = h.state().design().clone();
    let j = before.bags[0]
        .vents
        .iter()
        .position(|v| matches!(v, Vent::Variable { .. }))
        .expect("a variable vent");
    // One "Convert" button per variable vent; the first is the first bag's.
    h.query_all_by_label("Convert to hinged lid")
        .next()
        .expect("a Convert to hinged lid button")
        .click();
    h.run();
    settle(&mut h);
    let converted = h.state().design().bags[0].vents[j].clone();
    let Vent::Hinged {
        ref name,
        area_law,
        max_angle_deg,
        ..
    } = converted
    else {
        panic!("not converted: {converted:?}");
    };
    assert_eq!(name, before.bags[0].vents[j].name());
    assert_eq!(
        area_law,
        LidAreaLaw::Proportional {
            full_open_deg: max_angle_deg
        }
    );
    let lid = format!("main/{name}");
    assert!(result(&h, &format!("Max lid angle {lid}")).is_some());
    // The proportional law has its full-open angle row.
    let full_open = format!("{lid}: Full-open angle");
    assert_eq!(slider_value(&h, &full_open), max_angle_deg);

    // The area-law combo switches it to the curtain law (the row goes).
    let law = format!("{lid}: Area law");
    let combo = h.get_by_role_and_label(Role::ComboBox, &law);
    assert_eq!(
        combo.accesskit_node().value().as_deref(),
        Some("Proportional")
    );
    combo.click();
    h.run();
    h.query_all_by_label("Curtain")
        .last()
        .expect("the curtain choice")
        .click();
    h.run();
    settle(&mut h);
    let Vent::Hinged { area_law, .. } = &h.state().design().bags[0].vents[j] else {
        panic!("still hinged");
    };
    assert_eq!(*area_law, LidAreaLaw::Curtain);
    assert!(
        h.query_by_role_and_label(Role::Slider, &full_open)
            .is_none()
    );

    // Undo: the proportional law, then the variable vent again, one step each.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    settle(&mut h);
    assert_eq!(*h.state().design(), before);
    assert!(h.query_by_label("Lid angle (hinged lids)").is_none());
}

#[test]
fn a_dynamic_lid_preset_shows_its_lids_and_the_side_view_follows_the_cursor() {
    let design = airbag_core::document::presets::preset("tl-stream-2509-dynamic-lid.ron")
        .expect("the preset exists")
        .expect("the preset loads");
    let mut h = harness(WorkbenchApp::with_design(design));
    settle(&mut h);
    assert!(h.query_by_label("Lid angle (hinged lids)").is_some());
    let hinged = h
        .query_all_by(|n| {
            n.role() == Role::Label && n.value().as_deref() == Some("Hinged lid (dynamic)")
        })
        .count();
    assert!(hinged >= 3, "{hinged} hinged lids in the editor");
    let (design, run) = h.state().current().expect("a run");
    for (b, bag) in run.summary.bags.iter().enumerate() {
        for (v, vent) in bag.vents.iter().enumerate() {
            let row = result(&h, &format!("Max lid angle {}/{}", bag.name, vent.name));
            let hinged = matches!(design.bags[b].vents[v], Vent::Hinged { .. });
            assert_eq!(row.is_some(), hinged, "{}/{}", bag.name, vent.name);
        }
    }
    let t_end = run.summary.end_time_s;
    // Scrub through the stroke: the side view draws the flaps at every angle.
    for k in 0..=10 {
        let t_ms = t_end * 1e3 * f64::from(k) / 10.0;
        h.get_by_role_and_label(Role::Slider, "Time cursor")
            .set_value_accesskit(t_ms);
        h.run();
    }
}

#[test]
fn a_rigid_body_design_with_a_hinged_lid_draws_it_in_its_side_and_front_views() {
    let mut design = airbag_core::document::presets::preset("tl-stream-level.ron")
        .expect("the preset exists")
        .expect("the preset loads");
    let j = design.bags[0]
        .vents
        .iter()
        .position(|v| matches!(v, Vent::Variable { .. }))
        .expect("a variable vent");
    let flap = design.bags[0].vents[j]
        .hinged_like(0.6, 0.8, 0.2, 30.0)
        .expect("a variable vent");
    design.bags[0].vents[j] = flap;
    let mut h = harness(WorkbenchApp::with_design(design));
    settle(&mut h);
    assert!(h.query_by_label("Lid angle (hinged lids)").is_some());
    let t_end = h.state().current().expect("a run").1.summary.end_time_s;
    for k in 0..=5 {
        let t_ms = t_end * 1e3 * f64::from(k) / 5.0;
        h.get_by_role_and_label(Role::Slider, "Time cursor")
            .set_value_accesskit(t_ms);
        h.run();
    }
}
