//! Headless tests of the validation view: the reference cases run on a worker thread.

use airbag_core::Design;
use airbag_workbench::tools::validation::{ValidationCommand, ValidationView};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use std::time::{Duration, Instant};

struct Host {
    view: ValidationView,
    design: Design,
    commands: Vec<ValidationCommand>,
}

#[test]
fn runs_every_case_in_the_background_and_loads_one() {
    let host = Host {
        view: ValidationView::new(),
        design: airbag_core::document::presets::default_design(),
        commands: Vec::new(),
    };
    let mut h = Harness::builder()
        .with_size([1400.0, 6000.0])
        .build_ui_state(
            |ui, host: &mut Host| {
                let c = host.view.ui(ui, &host.design, None);
                if c != ValidationCommand::None {
                    host.commands.push(c);
                }
            },
            host,
        );
    h.step();
    assert!(
        h.state().view.is_running() || h.state().view.report().is_some(),
        "started on the first frame"
    );
    if h.state().view.is_running() {
        h.get_by_label("Running the reference cases…");
    }
    let start = Instant::now();
    while h.state().view.is_running() {
        assert!(start.elapsed() < Duration::from_secs(60), "took too long");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run();
    let report = h.state().view.report().expect("a report").clone();
    assert!(!report.cases.is_empty());
    let summary = h
        .get_by(|n| n.role() == Role::Label && n.label().as_deref() == Some("Validation"))
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert!(
        summary.contains(&format!("{} passed", report.passed))
            && summary.contains(&format!("of {} cases", report.cases.len())),
        "{summary}"
    );
    // Every row has its verdict, named by case and quantity.
    let case = &report.cases[0];
    let row = &case.rows[0];
    let verdict = h
        .get_by(|n| n.label().as_deref() == Some(&format!("{}: {}", case.name, row.label)))
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert_eq!(verdict.contains("PASS"), row.passed, "{verdict}");
    // The source citation is shown.
    h.get_by_label(&case.source);
    let buttons: Vec<_> = h.query_all_by_label("Load this case").collect();
    assert!(!buttons.is_empty());
    buttons[0].click();
    h.run();
    assert_eq!(h.state().commands.len(), 1);
    assert!(matches!(
        h.state().commands[0],
        ValidationCommand::OpenPreset(_) | ValidationCommand::Edit(_)
    ));
}
