//! Headless tests of the budget and envelope view, driven through AccessKit queries.

use airbag_core::Design;
use airbag_workbench::tools::budget::{BudgetCommand, BudgetView};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

/// The view and the design it shows, with the host's handling of its commands.
struct Host {
    view: BudgetView,
    design: Design,
    edits: usize,
}

fn harness(design: Design) -> Harness<'static, Host> {
    let host = Host {
        view: BudgetView::new(),
        design,
        edits: 0,
    };
    let mut h = Harness::builder()
        .with_size([1400.0, 4000.0])
        .build_ui_state(
            |ui, host: &mut Host| {
                if let BudgetCommand::Edit(d) = host.view.ui(ui, &host.design, None) {
                    host.design = *d;
                    host.edits += 1;
                }
            },
            host,
        );
    h.run();
    h
}

fn value(h: &Harness<'_, Host>, name: &str) -> String {
    h.get_by(|n| n.role() == Role::Label && n.label().as_deref() == Some(name))
        .accesskit_node()
        .value()
        .unwrap_or_default()
}

fn fill_times(h: &Harness<'_, Host>) -> Vec<String> {
    h.query_all_by(|n| {
        n.role() == Role::Label
            && n.label().is_some_and(|l| l.starts_with("Fill time "))
            && n.value().is_some()
    })
    .map(|n| n.accesskit_node().value().unwrap_or_default())
    .collect()
}

#[test]
fn shows_masses_fill_times_totals_and_the_envelope() {
    let h = harness(airbag_core::document::presets::default_design());
    let total = value(&h, "Airbag system mass");
    assert!(total.ends_with(" kg"), "{total}");
    let fills = fill_times(&h);
    assert!(!fills.is_empty());
    assert!(fills.iter().all(|f| f.contains("≤ 3.00 s")), "{fills:?}");
    assert!(value(&h, "MTOW fraction after").ends_with('%'));
    let without = value(&h, "Minimum height without the airbag");
    let with = value(&h, "Minimum height with the airbag");
    assert!(without.ends_with(" m"), "{without}");
    assert!(with.ends_with(" m") || with == "not reached", "{with}");
    assert_eq!(h.state().view.computations(), 1, "computed once");
}

#[test]
fn editing_the_fan_power_returns_an_edit_and_recomputes() {
    let mut h = harness(airbag_core::document::presets::default_design());
    let before = fill_times(&h);
    h.get_by_role_and_label(Role::Slider, "Budget: JP Hobby 120 mm power")
        .set_value_accesskit(5000.0);
    h.run();
    assert_eq!(h.state().edits, 1);
    assert_eq!(h.state().design.budget.inflation.fans[0].power_w, 5000.0);
    let after = fill_times(&h);
    assert_ne!(before, after, "the fill times follow the edit");
    let n = h.state().view.computations();
    h.run();
    assert_eq!(
        h.state().view.computations(),
        n,
        "no recompute without a change"
    );
}

#[test]
fn an_over_limit_mtow_fraction_is_marked() {
    let mut d = airbag_core::document::presets::default_design();
    d.budget.covers_mass_kg = 200.0;
    let h = harness(d);
    let after = value(&h, "MTOW fraction after");
    assert!(after.contains("over"), "{after}");
    let marked = h
        .query_all_by(|n| {
            n.value()
                .is_some_and(|v| v.starts_with("⚠ Over limit: rescue system / MTOW"))
        })
        .count();
    assert!(marked > 0, "the over-limit item is listed");
}

#[test]
fn problems_are_shown_as_text() {
    let mut d = airbag_core::document::presets::default_design();
    d.budget.fabric.areal_density_kg_m2 = -1.0;
    let h = harness(d);
    let shown = |text: &str| {
        h.query_all_by(|n| n.value().is_some_and(|v| v.contains(text)))
            .count()
            > 0
    };
    assert!(shown("The weight budget cannot be computed"));
    assert!(shown("budget.fabric.areal_density_kg_m2: must be positive"));
}

#[test]
fn each_bags_fan_count_is_labelled_with_its_bag() {
    let d = airbag_core::document::presets::default_design();
    let h = harness(d.clone());
    // One "Fans (<bag>)" row per bag of the inflation plan, shown as the row's label.
    for plan in &d.budget.inflation.bags {
        let label = format!("Fans ({})", plan.bag);
        let shown = h
            .query_all_by(|n| n.role() == Role::Label && n.value().as_deref() == Some(&label))
            .count();
        assert_eq!(shown, 1, "{label}");
    }
    assert_eq!(
        h.query_all_by(|n| n.role() == Role::Label && n.value().as_deref() == Some("Fans"))
            .count(),
        0,
        "no anonymous Fans row"
    );
}
