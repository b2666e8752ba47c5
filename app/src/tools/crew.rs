//! The crew-tolerance view: the Dynamic Response Index and the time above the g limit of the
//! current run, each against its limit in green or red, and the crew worksheet.

use crate::state::{Command, Tool};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::param::ERROR_COLOR;
use crate::widgets::units::format_sig;
use crate::widgets::worksheet;
use airbag_core::{CrewReport, Design, Run, crew_tolerance};
use egui::{Color32, Grid, RichText, Ui};

/// Colour of a passed check.
const PASS: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);

/// What the crew view asks the host application to do.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum CrewCommand {
    /// Nothing.
    None,
    /// Move the time cursor to this time (s), e.g. the DRI peak.
    SetCursor(f64),
}

/// The crew-tolerance view, with its report cached for the design and run it was made of.
#[derive(Default)]
pub struct CrewView {
    cache: Option<(Design, Run, CrewReport)>,
}

impl CrewView {
    /// A view with nothing computed yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The report of `run` of `design`, recomputed only when either changed.
    fn report(&mut self, design: &Design, run: &Run) -> &CrewReport {
        let Self { cache } = self;
        let fresh = cache
            .as_ref()
            .is_some_and(|(d, r, _)| d == design && r == run);
        if !fresh {
            *cache = Some((design.clone(), run.clone(), crew_tolerance(design, run)));
        }
        &cache.as_ref().expect("just filled").2
    }

    /// Shows the DRI and the time above the g limit of `run`, with their limits.
    pub fn ui(&mut self, ui: &mut Ui, design: &Design, run: Option<&Run>) -> CrewCommand {
        let mut command = CrewCommand::None;
        let Some(run) = run else {
            ui.label("No run yet.");
            return command;
        };
        let report = self.report(design, run).clone();
        Grid::new("crew_grid")
            .num_columns(2)
            .striped(true)
            .show(ui, |ui| {
                check_row(
                    ui,
                    "DRI",
                    format!(
                        "{} ≤ {}",
                        format_sig(report.dri, 3),
                        format_sig(report.dri_limit, 3)
                    ),
                    report.dri_passed,
                    "Dynamic Response Index of the lumped spine model (Stech & Payne 1969), \
                     driven by the bag force per unit mass; limit criteria.max_dri, else 18 \
                     (MIL-S-9479).",
                );
                check_row(
                    ui,
                    &format!("Time above {} g", format_sig(report.g_threshold, 3)),
                    format!(
                        "{} ms ≤ {} ms",
                        format_sig(report.time_above_limit_s * 1e3, 3),
                        format_sig(report.max_time_above_limit_s * 1e3, 3)
                    ),
                    report.time_above_limit_passed,
                    "Time the deceleration spent above the g threshold during the stroke; \
                     limit criteria.max_time_above_threshold_s, else the paper's 0.04 s \
                     (section 1.10).",
                );
            });
        if report.dri > 0.0
            && ui
                .link(format!(
                    "Spine compression peak {} mm at {} ms",
                    format_sig(report.max_spine_compression_m * 1e3, 3),
                    format_sig(report.dri_peak_time_s * 1e3, 4)
                ))
                .on_hover_text("Move the time cursor to the DRI peak")
                .clicked()
        {
            command = CrewCommand::SetCursor(report.dri_peak_time_s);
        }
        ui.label(RichText::new(report.dri_input.describe()).small().weak());
        ui.add_space(4.0);
        worksheet::show(ui, &report.sheet, "crew_sheet");
        command
    }
}

/// A check row: name, and the value against its limit in green (passed) or red; the value
/// label is named by the name label, its text is the node's accessible value.
fn check_row(ui: &mut Ui, name: &str, value: String, passed: bool, tooltip: &str) {
    let name_response = ui.label(name).on_hover_text(tooltip);
    let (mark, color) = if passed {
        ("✔ PASS", PASS)
    } else {
        ("✖ FAIL", ERROR_COLOR)
    };
    let text = format!("{value}  {mark}");
    let response = ui
        .label(RichText::new(&text).color(color).strong())
        .on_hover_text(tooltip)
        .labelled_by(name_response.id);
    ui.ctx()
        .accesskit_node_builder(response.id, |node| node.set_value(text));
    ui.end_row();
}

impl ToolWindow for CrewView {
    type Command = CrewCommand;
    const TOOL: Tool = Tool::Crew;

    fn name(&self) -> &'static str {
        "Crew tolerance"
    }

    fn menu_label(&self) -> String {
        "Crew tolerance (DRI)…".into()
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> CrewCommand {
        match input.good {
            Some((design, run)) => CrewView::ui(self, ui, design, Some(run)),
            None => {
                ui.label("No run yet: fix the design's problems to see its crew loads.");
                CrewCommand::None
            }
        }
    }

    fn commands(command: CrewCommand) -> Vec<Command> {
        match command {
            CrewCommand::SetCursor(t) => vec![Command::SetCursor(t)],
            CrewCommand::None => Vec::new(),
        }
    }
}
