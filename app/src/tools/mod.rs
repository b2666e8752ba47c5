//! The tool windows beside the sweep: weight budget and rescue envelope, crew tolerance,
//! validation report, drop-test comparison, landing dispersion and the landing envelope. Each view is a self-contained widget; this
//! file owns their windows and turns what they ask for into app [`Command`]s.

pub mod budget;
pub mod crew;
pub mod dispersion;
pub mod droptest;
pub mod envelope_plot;
pub mod landing_envelope;
pub(crate) mod sweep;
pub mod validation;

use crate::state::{Command, Tool};
use crate::tools::budget::{BudgetCommand, BudgetView};
use crate::tools::crew::{CrewCommand, CrewView};
use crate::tools::dispersion::{DispersionCommand, DispersionView};
use crate::tools::droptest::{DropTestCommand, DropTestView};
use crate::tools::landing_envelope::{LandingEnvelopeCommand, LandingEnvelopeView};
use crate::tools::validation::{ValidationCommand, ValidationView};
use airbag_core::validation::metrics::Overlay;
use airbag_core::{Design, Run};

/// Every parameter path the sweep window offers for `design` (from the parameter table).
pub fn sweep_candidates(design: &Design) -> Vec<String> {
    sweep::candidates(design)
        .into_iter()
        .map(|c| c.path)
        .collect()
}

/// The tool windows and what they hold.
#[derive(Default)]
pub struct Tools {
    budget: BudgetView,
    crew: CrewView,
    validation: ValidationView,
    droptest: DropTestView,
    dispersion: DispersionView,
    landing_envelope: LandingEnvelopeView,
    open: [bool; 6],
    /// Measured curves from the drop-test view, overlaid on the live plots.
    pub measured: Vec<Overlay>,
}

impl Tools {
    fn index(tool: Tool) -> usize {
        match tool {
            Tool::Budget => 0,
            Tool::Crew => 1,
            Tool::Validation => 2,
            Tool::DropTest => 3,
            Tool::Dispersion => 4,
            Tool::LandingEnvelope => 5,
        }
    }

    /// Opens a tool window.
    pub fn show(&mut self, tool: Tool) {
        self.open[Self::index(tool)] = true;
    }

    /// Whether a tool window is open.
    pub fn is_open(&self, tool: Tool) -> bool {
        self.open[Self::index(tool)]
    }

    /// Draws the open windows. `design` is the design being edited, `good` the last good run
    /// and the design that made it.
    #[must_use]
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        design: &Design,
        good: Option<(&Design, &Run)>,
    ) -> Vec<Command> {
        let Self {
            budget,
            crew,
            validation,
            droptest,
            dispersion,
            landing_envelope,
            open,
            measured,
        } = self;
        let mut commands = Vec::new();
        let window = |title: &'static str| {
            egui::Window::new(title)
                .vscroll(true)
                .default_size([760.0, 720.0])
        };
        if open[0] {
            let mut c = BudgetCommand::None;
            window("Weight budget and rescue envelope")
                .open(&mut open[0])
                .show(ctx, |ui| c = budget.ui(ui, design, None));
            if let BudgetCommand::Edit(d) = c {
                commands.push(Command::EditDesign(d));
            }
        }
        if open[1] {
            let mut c = CrewCommand::None;
            window("Crew tolerance")
                .open(&mut open[1])
                .show(ctx, |ui| match good {
                    Some((d, run)) => c = crew.ui(ui, d, Some(run)),
                    None => {
                        ui.label("No run yet: fix the design's problems to see its crew loads.");
                    }
                });
            if let CrewCommand::SetCursor(t) = c {
                commands.push(Command::SetCursor(t));
            }
        }
        if open[2] {
            let mut c = ValidationCommand::None;
            window("Validation report")
                .open(&mut open[2])
                .show(ctx, |ui| c = validation.ui(ui, design, None));
            match c {
                ValidationCommand::OpenPreset(i) => commands.push(Command::OpenPreset(i)),
                ValidationCommand::Edit(d) => commands.push(Command::EditDesign(d)),
                ValidationCommand::None => {}
            }
        }
        if open[3] {
            let mut c = DropTestCommand::None;
            window("Compare with a drop test")
                .open(&mut open[3])
                .show(ctx, |ui| match good {
                    Some((d, run)) => c = droptest.ui(ui, d, Some(run)),
                    None => c = droptest.ui(ui, design, None),
                });
            match c {
                DropTestCommand::Overlay(v) => *measured = v,
                DropTestCommand::ClearOverlay => measured.clear(),
                DropTestCommand::None => {}
            }
        }
        if open[4] {
            let mut c = DispersionCommand::None;
            window("Dispersion")
                .open(&mut open[4])
                .show(ctx, |ui| c = dispersion.ui(ui, design));
            if let DispersionCommand::Edit(d) = c {
                commands.push(Command::EditDesign(d));
            }
        }
        if open[5] {
            let mut c = LandingEnvelopeCommand::None;
            window("Landing envelope")
                .open(&mut open[5])
                .show(ctx, |ui| c = landing_envelope.ui(ui, design));
            if let LandingEnvelopeCommand::Edit(d) = c {
                commands.push(Command::EditDesign(d));
            }
        }
        commands
    }
}
