//! Headless tests of the crew-tolerance view.

use airbag_core::{Design, Run, simulate};
use airbag_workbench::tools::crew::CrewView;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

struct Host {
    view: CrewView,
    design: Design,
    run: Run,
}

fn harness(design: Design) -> Harness<'static, Host> {
    let run = simulate(&design).unwrap();
    let host = Host {
        view: CrewView::new(),
        design,
        run,
    };
    let mut h = Harness::builder()
        .with_size([1000.0, 1400.0])
        .build_ui_state(
            |ui, host: &mut Host| {
                let _ = host.view.ui(ui, &host.design, Some(&host.run));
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

#[test]
fn shows_the_dri_and_time_above_the_limit_with_verdicts() {
    let d = airbag_core::document::presets::default_design();
    let h = harness(d.clone());
    let dri = value(&h, "DRI");
    let report = airbag_core::crew_tolerance(&d, &h.state().run);
    assert!(dri.contains("≤ 18"), "{dri}");
    assert_eq!(dri.contains("PASS"), report.dri_passed, "{dri}");
    let above = h
        .get_by(|n| {
            n.role() == Role::Label
                && n.label().is_some_and(|l| l.starts_with("Time above "))
                && n.value().is_some()
        })
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert!(above.contains("ms ≤ 40.0 ms"), "{above}");
    assert_eq!(above.contains("PASS"), report.time_above_limit_passed);
}

#[test]
fn a_tight_dri_limit_fails() {
    let mut d = airbag_core::document::presets::default_design();
    d.criteria.max_dri = Some(0.5);
    let h = harness(d);
    let dri = value(&h, "DRI");
    assert!(dri.contains("FAIL") && dri.contains("≤ 0.500"), "{dri}");
}
