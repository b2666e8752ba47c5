//! Modal dialogs: confirm discarding unsaved edits, show an error, type a path when no native
//! file dialog is available, paste a share link; and the Help windows.

use crate::help;
use crate::state::Command;
use crate::state::files::Purpose;
use egui::{Context, Id, Modal, RichText};
use std::path::PathBuf;

/// The answer to the unsaved-edits question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Answer {
    /// Save first, then go on.
    Save,
    /// Go on without saving.
    DontSave,
    /// Do not go on.
    Cancel,
}

/// Dialog state.
#[derive(Default)]
pub struct Dialogs {
    /// A command waiting for the user to confirm discarding unsaved edits.
    pub confirm: Option<Command>,
    /// An error to show: `(title, full text)`.
    pub error: Option<(String, String)>,
    /// A path prompt (no native dialog): what for, and the text typed.
    pub prompt: Option<(Purpose, String)>,
    /// The model notes window is open.
    pub notes: bool,
    /// The About window is open.
    pub about: bool,
    /// The Open link dialog, with the text pasted so far.
    pub link: Option<String>,
}

impl Dialogs {
    /// Shows whatever is open; returns commands and the answer to a pending confirmation.
    pub fn ui(
        &mut self,
        ctx: &Context,
        file_name: &str,
    ) -> (Vec<Command>, Option<(Answer, Command)>) {
        let Self {
            confirm,
            error,
            prompt,
            notes,
            about,
            link,
        } = self;
        let mut commands = Vec::new();
        let mut answer = None;
        if let Some(pending) = confirm.clone() {
            let what = match &pending {
                Command::Quit => "quitting",
                Command::New => "starting a new design",
                _ => "opening another design",
            };
            let mut choice = None;
            Modal::new(Id::unique("confirm_discard")).show(ctx, |ui| {
                ui.set_max_width(420.0);
                ui.heading("Unsaved changes");
                ui.label(format!(
                    "{file_name} has unsaved edits. Save them before {what}?"
                ));
                ui.add_space(8.0);
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        choice = Some(Answer::Save);
                    }
                    if ui.button("Discard changes").clicked() {
                        choice = Some(Answer::DontSave);
                    }
                    if ui.button("Cancel").clicked()
                        || ui.input(|i| i.key_pressed(egui::Key::Escape))
                    {
                        choice = Some(Answer::Cancel);
                    }
                });
            });
            if let Some(c) = choice {
                *confirm = None;
                answer = Some((c, pending));
            }
        }
        if let Some((title, text)) = error.clone() {
            let mut close = false;
            Modal::new(Id::unique("error_modal")).show(ctx, |ui| {
                ui.set_max_width(640.0);
                ui.heading(
                    RichText::new(format!("⚠ {title}")).color(crate::widgets::param::ERROR_COLOR),
                );
                ui.add_space(4.0);
                egui::ScrollArea::vertical()
                    .max_height(360.0)
                    .show(ui, |ui| {
                        ui.add(egui::Label::new(RichText::new(&text).monospace()).selectable(true));
                    });
                ui.label(RichText::new("The current design is unchanged.").weak());
                ui.add_space(6.0);
                if ui.button("OK").clicked() || ui.input(|i| i.key_pressed(egui::Key::Escape)) {
                    close = true;
                }
            });
            if close {
                *error = None;
            }
        }
        if let Some((purpose, text)) = prompt {
            let mut done = None;
            Modal::new(Id::unique("path_prompt")).show(ctx, |ui| {
                ui.set_min_width(480.0);
                ui.heading(purpose.verb());
                ui.label("No system file dialog answered (is xdg-desktop-portal running?). Type a path, or drop a .ron file on the window:");
                let r = ui.add(egui::TextEdit::singleline(text).desired_width(f32::INFINITY)).accessible_name("File path");
                r.request_focus();
                ui.horizontal(|ui| {
                    let enter = ui.input(|i| i.key_pressed(egui::Key::Enter));
                    if (ui.button("OK").clicked() || enter) && !text.trim().is_empty() {
                        done = Some(true);
                    }
                    if ui.button("Cancel").clicked() || ui.input(|i| i.key_pressed(egui::Key::Escape)) {
                        done = Some(false);
                    }
                });
            });
            match done {
                Some(true) => {
                    let path = PathBuf::from(text.trim());
                    commands.push(purpose.command(path));
                    *prompt = None;
                }
                Some(false) => *prompt = None,
                None => {}
            }
        }
        if let Some(text) = link {
            let mut done = None;
            Modal::new(Id::unique("open_link")).show(ctx, |ui| {
                ui.set_min_width(520.0);
                ui.heading("Open a design link");
                ui.label("Paste a link made with File > Copy share link or `airbag share` (the design is in the part after #d=):");
                let r = ui
                    .add(
                        egui::TextEdit::multiline(text)
                            .desired_rows(3)
                            .desired_width(f32::INFINITY),
                    )
                    .accessible_name("Share link");
                r.request_focus();
                ui.horizontal(|ui| {
                    if ui.button("Open").clicked() && !text.trim().is_empty() {
                        done = Some(true);
                    }
                    if ui.button("Cancel").clicked()
                        || ui.input(|i| i.key_pressed(egui::Key::Escape))
                    {
                        done = Some(false);
                    }
                });
            });
            match done {
                Some(true) => {
                    commands.push(Command::OpenLink(text.trim().to_owned()));
                    *link = None;
                }
                Some(false) => *link = None,
                None => {}
            }
        }
        egui::Window::new("Model notes")
            .open(notes)
            .default_width(560.0)
            .show(ctx, help::notes_ui);
        egui::Window::new("About")
            .open(about)
            .collapsible(false)
            .resizable(false)
            .show(ctx, help::about_ui);
        (commands, answer)
    }
}
