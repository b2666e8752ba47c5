//! Help ▸ Lessons: the guided demonstrations of `state::lessons`, one at a time: its text,
//! then its steps, each an undoable edit of one parameter while the plots and the side view
//! show the rerun. A presentation-mode switch makes everything large for a projector.

use crate::state::Command;
use crate::state::lessons::{self, LESSONS};
use crate::state::view::ViewSettings;
use crate::widgets::units::format_sig;
use airbag_core::Design;
use egui::{Context, RichText};

/// The lessons window.
#[derive(Debug, Default)]
pub struct LessonsView {
    /// The window is open.
    pub open: bool,
    /// The lesson being taught, and how many of its steps were applied.
    current: Option<(usize, usize)>,
}

impl LessonsView {
    /// The lesson being taught and how many of its steps were applied.
    pub fn position(&self) -> Option<(usize, usize)> {
        self.current
    }

    /// Shows the window (when open); `view` carries the presentation-mode switch.
    pub fn ui(&mut self, ctx: &Context, design: &Design, view: &mut ViewSettings) -> Vec<Command> {
        let mut commands = Vec::new();
        if !self.open {
            return commands;
        }
        let mut open = true;
        egui::Window::new("Lessons")
            .open(&mut open)
            .default_width(460.0)
            .default_pos(ctx.content_rect().right_top() + egui::vec2(-480.0, 40.0))
            .vscroll(true)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    ui.checkbox(&mut view.presentation, "Presentation mode (large)");
                    if self.current.is_some() && ui.button("All lessons").clicked() {
                        self.current = None;
                    }
                });
                ui.separator();
                match self.current {
                    None => {
                        ui.label("Guided demonstrations for a class: each loads a design, then moves one parameter a step at a time while the plots, the side view and the results respond. Every step is an edit: Ctrl+Z takes it back.");
                        ui.add_space(6.0);
                        for (i, lesson) in LESSONS.iter().enumerate() {
                            ui.horizontal(|ui| {
                                if ui.button(format!("{}. {}", i + 1, lesson.title)).clicked() {
                                    self.current = Some((i, 0));
                                    commands.push(Command::StartLesson(i));
                                }
                            });
                        }
                    }
                    Some((i, done)) => {
                        let Some(lesson) = LESSONS.get(i) else {
                            self.current = None;
                            return;
                        };
                        ui.heading(lesson.title);
                        ui.label(lesson.text);
                        ui.add_space(6.0);
                        for (k, step) in lesson.steps.iter().enumerate() {
                            let text = format!(
                                "Step {}: {} = {}",
                                k + 1,
                                step.path,
                                format_sig(step.value, 4)
                            );
                            if k < done {
                                ui.label(RichText::new(format!("✔ {text}")).strong());
                                ui.label(step.caption);
                            } else {
                                ui.label(RichText::new(text).weak());
                            }
                        }
                        if let Some(step) = lesson.steps.get(done.saturating_sub(1))
                            && done > 0
                            && lessons::get(design, step.path) != Some(step.value)
                        {
                            ui.label(
                                RichText::new("(the design was edited since this step)").weak(),
                            );
                        }
                        ui.add_space(6.0);
                        ui.horizontal(|ui| {
                            if ui
                                .add_enabled(done < lesson.steps.len(), egui::Button::new("Next step"))
                                .clicked()
                            {
                                commands.push(Command::LessonStep(i, done));
                                self.current = Some((i, done + 1));
                            }
                            if ui
                                .add_enabled(done > 1, egui::Button::new("Previous step"))
                                .clicked()
                            {
                                commands.push(Command::LessonStep(i, done - 2));
                                self.current = Some((i, done - 1));
                            }
                            if ui.button("Restart").clicked() {
                                commands.push(Command::StartLesson(i));
                                self.current = Some((i, 0));
                            }
                            if i + 1 < LESSONS.len() && ui.button("Next lesson").clicked() {
                                commands.push(Command::StartLesson(i + 1));
                                self.current = Some((i + 1, 0));
                            }
                        });
                    }
                }
            });
        self.open = open;
        commands
    }
}
