//! The menu bar: File, Edit, View, Tools, Help.

use crate::state::view::{Curve, ViewSettings};
use crate::state::{Command, Tool};
use airbag_core::document::presets::PRESETS;
use egui::{Button, Ui};
use std::path::PathBuf;

/// What the menus need to know.
pub struct MenuInput<'a> {
    /// Undo is possible.
    pub can_undo: bool,
    /// Redo is possible.
    pub can_redo: bool,
    /// Recent files.
    pub recent: &'a [PathBuf],
    /// There is a run to export or pin.
    pub has_run: bool,
    /// The Tools menu's entries: each tool and its label.
    pub tools: &'a [(Tool, String)],
}

/// Shows the menu bar; view toggles change `view` directly.
pub fn ui(ui: &mut Ui, input: &MenuInput<'_>, view: &mut ViewSettings) -> Vec<Command> {
    let mut commands = Vec::new();
    let item = |ui: &mut Ui,
                label: &str,
                shortcut: &str,
                enabled: bool,
                command: Command,
                commands: &mut Vec<Command>| {
        let button = Button::new(label).shortcut_text(shortcut);
        if ui.add_enabled(enabled, button).clicked() {
            commands.push(command);
        }
    };
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            item(ui, "New", "Ctrl+N", true, Command::New, &mut commands);
            item(ui, "Open…", "Ctrl+O", true, Command::Open, &mut commands);
            ui.menu_button("Built-in presets", |ui| {
                for (i, (name, _)) in PRESETS.iter().enumerate() {
                    if ui.button(*name).clicked() {
                        commands.push(Command::OpenPreset(i));
                    }
                }
            });
            item(
                ui,
                "Open link…",
                "",
                true,
                Command::ShowOpenLink,
                &mut commands,
            );
            item(
                ui,
                "Copy share link",
                "",
                true,
                Command::CopyShareLink,
                &mut commands,
            );
            // The browser build opens no files by path: it has no recent files.
            #[cfg(target_arch = "wasm32")]
            let _ = input.recent;
            #[cfg(not(target_arch = "wasm32"))]
            ui.menu_button("Open recent", |ui| {
                if input.recent.is_empty() {
                    ui.label("No recent files");
                }
                for path in input.recent {
                    let label = path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned(),
                    );
                    let exists = path.exists();
                    let r = ui
                        .add_enabled(exists, Button::new(label))
                        .on_hover_text(path.display().to_string());
                    let r = r.on_disabled_hover_text(format!("{} (missing)", path.display()));
                    if r.clicked() {
                        commands.push(Command::OpenPath(path.clone()));
                    }
                    if !exists && ui.small_button("forget").clicked() {
                        commands.push(Command::ForgetRecent(path.clone()));
                    }
                }
            });
            ui.separator();
            item(ui, "Save", "Ctrl+S", true, Command::Save, &mut commands);
            item(
                ui,
                "Save As…",
                "Ctrl+Shift+S",
                true,
                Command::SaveAs,
                &mut commands,
            );
            ui.separator();
            item(
                ui,
                "Export trace CSV…",
                "",
                input.has_run,
                Command::ExportCsv,
                &mut commands,
            );
            item(
                ui,
                "Export plots PNG…",
                "",
                input.has_run,
                Command::ExportPng,
                &mut commands,
            );
            // A browser tab is closed by the browser.
            #[cfg(not(target_arch = "wasm32"))]
            {
                ui.separator();
                item(ui, "Quit", "Ctrl+Q", true, Command::Quit, &mut commands);
            }
        });
        ui.menu_button("Edit", |ui| {
            item(
                ui,
                "Undo",
                "Ctrl+Z",
                input.can_undo,
                Command::Undo,
                &mut commands,
            );
            item(
                ui,
                "Redo",
                "Ctrl+Shift+Z / Ctrl+Y",
                input.can_redo,
                Command::Redo,
                &mut commands,
            );
            ui.separator();
            item(
                ui,
                "Pin run as baseline",
                "Ctrl+B",
                input.has_run,
                Command::PinBaseline,
                &mut commands,
            );
        });
        ui.menu_button("View", |ui| {
            ui.checkbox(&mut view.editor, "Editor panel");
            ui.checkbox(&mut view.results, "Results panel");
            ui.checkbox(&mut view.animation, "Side-view animation");
            ui.separator();
            ui.menu_button("Plots", |ui| {
                for curve in Curve::ALL {
                    let mut on = view.shows(curve);
                    if ui.checkbox(&mut on, curve.title()).changed() {
                        view.set_shown(curve, on);
                    }
                }
            });
            ui.checkbox(&mut view.baselines, "Baselines on plots");
            ui.checkbox(&mut view.event_markers, "Event markers");
            ui.checkbox(&mut view.limit_lines, "Limits and vent pressures");
            ui.checkbox(&mut view.legend, "Legends");
            ui.separator();
            ui.checkbox(&mut view.dark, "Dark theme");
            ui.checkbox(&mut view.presentation, "Presentation mode (large)");
            if ui.button("Reset view").clicked() {
                *view = ViewSettings::default();
            }
        });
        ui.menu_button("Tools", |ui| {
            for (tool, label) in input.tools {
                if ui.button(label).clicked() {
                    commands.push(Command::ShowTool(*tool));
                }
            }
        });
        ui.menu_button("Help", |ui| {
            if ui.button("Lessons…").clicked() {
                commands.push(Command::ShowLessons);
            }
            if ui.button("Model notes").clicked() {
                commands.push(Command::ShowNotes);
            }
            if ui.button("About").clicked() {
                commands.push(Command::ShowAbout);
            }
        });
    });
    commands
}
