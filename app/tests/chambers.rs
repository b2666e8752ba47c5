//! Chambers in the real app, headless through AccessKit: an inner bag added to the default
//! design and its gauge pressure edited (the run follows and the summary shows the inner
//! chamber), a link between the bag and its inner bag, both kept by a share link, and both
//! removed again.

use airbag_core::physics::chamber::ChamberRef;
use airbag_workbench::WorkbenchApp;
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;

mod common;
use common::{harness, result, settle};

#[test]
fn an_inner_bag_and_a_link_are_added_edited_shared_and_removed() {
    let mut h = harness(WorkbenchApp::default());
    let bag = h.state().design().bags[0].name.clone();
    let plain = result(&h, "Peak deceleration").expect("the peak row");
    // Add the inner bag from its (folded) section.
    h.query_all_by_label("Inner bag")
        .next()
        .expect("the first bag's Inner bag section")
        .click();
    h.run();
    h.get_by_label("➕ Inner bag").click();
    h.run();
    settle(&mut h);
    let inner = h.state().design().bags[0]
        .inner
        .clone()
        .expect("an inner bag");
    assert_eq!(inner.name, format!("{bag} inner"));
    h.state()
        .design()
        .validate()
        .expect("the new inner bag fits");
    {
        let (_, run) = h.state().current().expect("a run");
        let n = h.state().design().bags.len();
        assert_eq!(run.summary.bags.len(), n + 1, "a summary per chamber");
        assert_eq!(run.trace.bags[n].name, inner.name, "a trace per chamber");
    }
    // The results show the inner chamber.
    h.get_by_label("Bags and vents").click();
    h.run();
    let row = format!("{} peak", inner.name);
    let first = result(&h, &row).expect("the inner chamber's peak row");
    // A higher gauge pressure in the inner bag (the slider carries SI; the field shows kPa).
    let gauge = format!("{}: Inner bag initial gauge pressure", inner.name);
    h.get_by_role_and_label(Role::Slider, &gauge)
        .set_value_accesskit(20_000.0);
    h.run();
    settle(&mut h);
    let edited = h.state().design().bags[0].inner.clone().expect("inner");
    assert_eq!(edited.gas.initial_gauge_pressure_pa, 20_000.0);
    let second = result(&h, &row).expect("the inner chamber's peak row");
    assert_ne!(first, second, "the run followed the gauge pressure");
    assert_ne!(
        result(&h, "Peak deceleration").expect("the peak row"),
        plain
    );
    // A link between the bag and its inner bag.
    h.get_by_label("Links between chambers (0)").click();
    h.run();
    h.get_by_label("➕ Link").click();
    h.run();
    settle(&mut h);
    let links = h.state().design().links.clone();
    assert_eq!(links.len(), 1);
    assert_eq!(
        (&links[0].a, &links[0].b),
        (&ChamberRef::main(&bag), &ChamberRef::inner(&bag))
    );
    {
        let (_, run) = h.state().current().expect("a run");
        assert_eq!(run.summary.links.len(), 1, "a summary per link");
    }
    let link_row = format!("link link ({bag} – {bag} (inner))");
    let link_text = result(&h, &link_row).expect("the link's row");
    assert!(link_text.contains("open throughout"), "{link_text}");
    // Its area through its row.
    h.get_by_role_and_label(Role::Slider, "link: Link area")
        .set_value_accesskit(0.002);
    h.run();
    settle(&mut h);
    assert_eq!(h.state().design().links[0].area_m2, 0.002);
    // A share link keeps both.
    let shared = h.state().share_link();
    let design = h.state().design().clone();
    let mut other = harness(WorkbenchApp::default());
    other
        .state_mut()
        .open_link(&shared)
        .expect("the link opens");
    other.run();
    assert_eq!(other.state().design(), &design);
    // Remove the link, then the inner bag.
    h.get_by_label("Remove link link").click();
    h.run();
    settle(&mut h);
    assert!(h.state().design().links.is_empty());
    assert!(result(&h, &link_row).is_none());
    h.get_by_label(&format!("Remove {bag}'s inner bag")).click();
    h.run();
    settle(&mut h);
    assert!(h.state().design().bags[0].inner.is_none());
    assert!(result(&h, &row).is_none());
    assert_eq!(
        result(&h, "Peak deceleration").expect("the peak row"),
        plain,
        "back to the plain bag"
    );
}

#[test]
fn removing_an_inner_bag_removes_its_links_and_undo_brings_both_back() {
    let mut h = harness(WorkbenchApp::default());
    let bag = h.state().design().bags[0].name.clone();
    h.query_all_by_label("Inner bag")
        .next()
        .expect("the first bag's Inner bag section")
        .click();
    h.run();
    h.get_by_label("➕ Inner bag").click();
    h.run();
    h.get_by_label("Links between chambers (0)").click();
    h.run();
    h.get_by_label("➕ Link").click();
    h.run();
    settle(&mut h);
    let with = h.state().design().clone();
    assert_eq!(with.links.len(), 1);
    h.get_by_label(&format!("Remove {bag}'s inner bag")).click();
    h.run();
    settle(&mut h);
    assert!(h.state().design().links.is_empty(), "no link to nothing");
    h.state().design().validate().expect("still valid");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().design(), &with);
}

#[test]
fn an_inner_bag_taller_than_its_bag_shows_the_problem_at_its_field() {
    let mut h = harness(WorkbenchApp::default());
    h.query_all_by_label("Inner bag")
        .next()
        .expect("the first bag's Inner bag section")
        .click();
    h.run();
    h.get_by_label("➕ Inner bag").click();
    h.run();
    settle(&mut h);
    let name = h.state().design().bags[0].inner.clone().unwrap().name;
    let h0 = h.state().design().bags[0].shape.initial_height();
    h.get_by_role_and_label(Role::Slider, &format!("{name}: Inner bag height"))
        .set_value_accesskit(h0 * 1.5);
    h.run();
    let problems = h.state().design().validate().expect_err("too tall");
    assert!(
        problems.0.iter().any(|p| p.path == "bags[0].inner.shape"),
        "{problems:?}"
    );
    // In the list of problems and at the inner bag's shape.
    assert_eq!(
        h.query_all_by_label_contains("must be below its bag's")
            .count(),
        2,
        "the message is shown in the editor"
    );
}
