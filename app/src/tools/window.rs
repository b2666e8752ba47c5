//! The shape of a tool window (egui demo's `Demo` and `View` in one trait): a name, the
//! contents drawn by `ui`, which returns the tool's own `#[must_use]` command, and how that
//! command becomes app [`Command`]s. `Tools` (`tools/mod.rs`) keeps every registered window
//! with its open flag and shows it from the Tools menu.

use crate::state::{Command, Tool};
use airbag_core::{Design, Run};
use egui::{Context, Rect, Ui, Vec2, vec2};
use std::any::Any;

/// What every tool window is given each frame.
#[derive(Clone, Copy)]
pub struct ToolInput<'a> {
    /// The design being edited.
    pub design: &'a Design,
    /// The last good run and the design that made it (`None` while the design does not
    /// validate or has not run yet).
    pub good: Option<(&'a Design, &'a Run)>,
}

/// One window of the Tools menu. Implement it and register the view once in
/// `Tools` (`tools/mod.rs`): the menu entry, the window (title, size, close button, scrolling)
/// and the translation of its commands follow.
pub trait ToolWindow: Any {
    /// What the tool's `ui` asks for (its own `#[must_use]` command).
    type Command;

    /// Which tool this is: what [`Command::ShowTool`] and the lessons name it by.
    const TOOL: Tool;

    /// The window's title.
    fn name(&self) -> &'static str;

    /// The Tools menu's entry: the title and an ellipsis unless said otherwise.
    fn menu_label(&self) -> String {
        format!("{}…", self.name())
    }

    /// The window's size when it first opens (points).
    fn default_size(&self) -> Vec2 {
        vec2(760.0, 720.0)
    }

    /// Work done every frame whether the window is open or not, before it is drawn: taking in
    /// a worker's results, a file dialog's answer.
    fn background(&mut self, _ctx: &Context) {}

    /// Draws the window's contents.
    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> Self::Command;

    /// What the tool's command asks of the app.
    fn commands(command: Self::Command) -> Vec<Command>;
}

/// A registered tool window as `Tools` (`tools/mod.rs`) keeps it: every [`ToolWindow`] is one.
pub trait Registered {
    /// Which tool.
    fn tool(&self) -> Tool;

    /// Its window's title.
    fn title(&self) -> &'static str;

    /// Its Tools menu entry.
    fn menu_label(&self) -> String;

    /// The view itself, to be looked at as its own type.
    fn as_any(&self) -> &dyn Any;

    /// The view itself, to be changed as its own type.
    fn as_any_mut(&mut self) -> &mut dyn Any;

    /// Its background work, then its window when `open` (the close button clears `open`),
    /// kept inside `area` (below the menu bar, above the status bar); returns the app
    /// commands its contents asked for.
    fn show(
        &mut self,
        ctx: &Context,
        area: Rect,
        open: &mut bool,
        input: &ToolInput<'_>,
    ) -> Vec<Command>;
}

impl<T: ToolWindow> Registered for T {
    fn tool(&self) -> Tool {
        T::TOOL
    }

    fn title(&self) -> &'static str {
        self.name()
    }

    fn menu_label(&self) -> String {
        ToolWindow::menu_label(self)
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }

    fn show(
        &mut self,
        ctx: &Context,
        area: Rect,
        open: &mut bool,
        input: &ToolInput<'_>,
    ) -> Vec<Command> {
        self.background(ctx);
        if !*open {
            return Vec::new();
        }
        let mut command = None;
        let mut window = egui::Window::new(self.name()).open(open);
        if area.is_positive() {
            window = window.constrain_to(area);
        }
        window
            .vscroll(true)
            .default_size(self.default_size())
            .show(ctx, |ui| command = Some(self.ui(ui, input)));
        command.map(T::commands).unwrap_or_default()
    }
}
