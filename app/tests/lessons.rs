//! Help ▸ Lessons driven through AccessKit: open the window from the menu, start a lesson,
//! step through it (each step an undoable edit that reruns the simulation), presentation mode.

use airbag_workbench::{LESSONS, PRESENTATION_ZOOM, WorkbenchApp};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

fn harness() -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size([1600.0, 2400.0])
        .build_ui_state(
            |ui, app: &mut WorkbenchApp| app.ui(ui),
            WorkbenchApp::default(),
        );
    h.run();
    h
}

fn open_lessons(h: &mut Harness<'_, WorkbenchApp>) {
    h.get_by_label("Help").click();
    h.run();
    h.get_by_label("Lessons…").click();
    h.run();
}

/// Clicks a button through AccessKit (it may be scrolled out of the lessons window's view).
fn click(h: &mut Harness<'_, WorkbenchApp>, label: &str) {
    h.get_by_role_and_label(Role::Button, label)
        .click_accesskit();
    h.run();
}

/// The first vent's area of the first bag.
fn vent_area(app: &WorkbenchApp) -> f64 {
    app.design().bags[0].vents[0].max_area()
}

/// The design of the run on screen equals the design edited: the results reran.
fn assert_reran(app: &WorkbenchApp) {
    let (design, _) = app.current().expect("a run on screen");
    assert_eq!(design, app.design(), "the results did not rerun");
}

#[test]
fn a_lesson_steps_one_parameter_and_the_results_follow() {
    let mut h = harness();
    open_lessons(&mut h);
    let title = "A vent turns the bounce into work";
    click(&mut h, &format!("2. {title}"));
    assert_eq!(h.state().design().name, "Lesson: a vent absorbs");
    assert_eq!(vent_area(h.state()), 0.005);
    assert!(h.state().design().solver.run_past_stop);
    assert_reran(h.state());
    assert!(
        h.get_all_by_label(title).next().is_some(),
        "the lesson's heading"
    );
    let rebound = |app: &WorkbenchApp| app.current().unwrap().1.summary.rebound_speed_mps;
    let sealed = rebound(h.state()).expect("a bounce");
    assert!(sealed > 5.0, "{sealed}");

    // Step 1 sets the pin-hole (as set up), step 2 opens the vent to 0.02 m².
    click(&mut h, "Next step");
    click(&mut h, "Next step");
    assert_eq!(vent_area(h.state()), LESSONS[1].steps[1].value);
    assert_reran(h.state());
    let vented = rebound(h.state()).expect("a smaller bounce");
    assert!(vented < sealed - 0.5, "{vented} vs {sealed}");
    assert_eq!(h.state_mut().lessons_view().position(), Some((1, 2)));

    // Every step is an ordinary edit: Ctrl+Z goes back to the pin-hole, and reruns.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(vent_area(h.state()), 0.005);
    assert_reran(h.state());

    // To the end of the lesson: Next step is then disabled.
    click(&mut h, "Next step");
    click(&mut h, "Next step");
    click(&mut h, "Next step");
    let last = LESSONS[1].steps.last().unwrap().value;
    assert_eq!(vent_area(h.state()), last);
    assert!(
        h.get_by_role_and_label(Role::Button, "Next step")
            .accesskit_node()
            .is_disabled()
    );
    click(&mut h, "Previous step");
    assert_eq!(vent_area(h.state()), LESSONS[1].steps[2].value);
    assert_reran(h.state());
}

#[test]
fn every_lesson_opens_and_its_steps_run() {
    let mut h = harness();
    open_lessons(&mut h);
    for (i, lesson) in LESSONS.iter().enumerate() {
        if i == 0 {
            click(&mut h, &format!("1. {}", lesson.title));
        } else {
            click(&mut h, "Next lesson");
        }
        assert_eq!(h.state().design().name, lesson.name);
        for _ in lesson.steps {
            click(&mut h, "Next step");
            assert_reran(h.state());
            assert!(h.state().error().is_none(), "{}", lesson.title);
        }
    }
    // The rescue-envelope lesson opened its tool window.
    assert!(
        h.get_all_by_label("Weight budget and rescue envelope")
            .next()
            .is_some()
            || h.query_by_label_contains("rescue envelope").is_some()
    );
}

#[test]
fn presentation_mode_zooms_everything() {
    let mut h = harness();
    assert_eq!(h.ctx.zoom_factor(), 1.0);
    open_lessons(&mut h);
    // A zoom change relayouts for a few frames.
    h.get_by_label("Presentation mode (large)").click();
    h.run_steps(8);
    assert_eq!(h.ctx.zoom_factor(), PRESENTATION_ZOOM);
    h.get_by_label("Presentation mode (large)").click();
    h.run_steps(8);
    assert_eq!(h.ctx.zoom_factor(), 1.0);
}
