//! The Tools menu's windows: the sweep, weight budget and rescue envelope, crew tolerance,
//! validation report, drop-test comparison, landing dispersion and the landing envelope. Each
//! view is a self-contained widget that implements [`ToolWindow`]; [`Tools`] registers them
//! once, keeps their open flags, draws the open ones and gathers the app [`Command`]s they ask
//! for.

pub mod budget;
pub mod crew;
pub mod dispersion;
pub mod droptest;
pub mod envelope_plot;
pub mod landing_envelope;
pub(crate) mod sweep;
pub mod validation;
pub mod window;

use crate::state::{Command, Tool};
use crate::tools::budget::BudgetView;
use crate::tools::crew::CrewView;
use crate::tools::dispersion::DispersionView;
use crate::tools::droptest::DropTestView;
use crate::tools::landing_envelope::LandingEnvelopeView;
use crate::tools::sweep::SweepView;
use crate::tools::validation::ValidationView;
pub use crate::tools::window::{Registered, ToolInput, ToolWindow};
use airbag_core::Design;

/// Every parameter path the sweep window offers for `design` (from the parameter table).
pub fn sweep_candidates(design: &Design) -> Vec<String> {
    sweep::candidates(design)
        .into_iter()
        .map(|c| c.path)
        .collect()
}

/// A registered window and whether it is shown.
struct Entry {
    open: bool,
    window: Box<dyn Registered>,
}

/// The tool windows and what they hold.
pub struct Tools {
    entries: Vec<Entry>,
}

impl Default for Tools {
    /// Every tool window, in the Tools menu's order, closed. A new tool is registered here.
    fn default() -> Self {
        let windows: Vec<Box<dyn Registered>> = vec![
            Box::new(SweepView::default()),
            Box::new(BudgetView::default()),
            Box::new(CrewView::default()),
            Box::new(ValidationView::default()),
            Box::new(DropTestView::default()),
            Box::new(DispersionView::default()),
            Box::new(LandingEnvelopeView::default()),
        ];
        Self {
            entries: windows
                .into_iter()
                .map(|window| Entry {
                    open: false,
                    window,
                })
                .collect(),
        }
    }
}

impl Tools {
    /// The Tools menu: every tool with its entry's label, in order.
    pub fn menu(&self) -> Vec<(Tool, String)> {
        self.entries
            .iter()
            .map(|e| (e.window.tool(), e.window.menu_label()))
            .collect()
    }

    /// A tool window's title.
    pub fn title(&self, tool: Tool) -> Option<&'static str> {
        self.entries
            .iter()
            .find(|e| e.window.tool() == tool)
            .map(|e| e.window.title())
    }

    /// Opens a tool window.
    pub fn show(&mut self, tool: Tool) {
        if let Some(e) = self.entries.iter_mut().find(|e| e.window.tool() == tool) {
            e.open = true;
        }
    }

    /// Whether a tool window is open.
    pub fn is_open(&self, tool: Tool) -> bool {
        self.entries
            .iter()
            .any(|e| e.open && e.window.tool() == tool)
    }

    /// The registered view of type `T`, if there is one.
    pub fn view<T: ToolWindow>(&self) -> Option<&T> {
        self.entries
            .iter()
            .find_map(|e| e.window.as_any().downcast_ref())
    }

    /// The registered view of type `T`, if there is one, to change.
    pub fn view_mut<T: ToolWindow>(&mut self) -> Option<&mut T> {
        self.entries
            .iter_mut()
            .find_map(|e| e.window.as_any_mut().downcast_mut())
    }

    /// Does every window's background work and draws the open ones inside `area` (the
    /// screen between the menu bar and the status bar); returns what they ask of the app.
    #[must_use]
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        area: egui::Rect,
        input: &ToolInput<'_>,
    ) -> Vec<Command> {
        let mut commands = Vec::new();
        for e in &mut self.entries {
            commands.extend(e.window.show(ctx, area, &mut e.open, input));
        }
        commands
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_tool_is_registered_once_and_opens() {
        let mut tools = Tools::default();
        let menu = tools.menu();
        assert_eq!(menu[0], (Tool::Sweep, "Sweep…".to_owned()));
        for (k, (tool, label)) in menu.iter().enumerate() {
            assert!(label.ends_with('…'), "{label}");
            assert!(
                menu[k + 1..].iter().all(|(t, l)| t != tool && l != label),
                "{tool:?} is registered twice"
            );
            assert!(!tools.is_open(*tool));
            tools.show(*tool);
            assert!(tools.is_open(*tool));
        }
        assert_eq!(menu.len(), 7);
        assert!(tools.view::<SweepView>().is_some());
        assert!(tools.view_mut::<LandingEnvelopeView>().is_some());
    }
}
