//! What the UI asks for. UI functions return commands; the app carries them out at the end of
//! the frame, so nothing changes under a widget while it is being drawn.

use std::path::PathBuf;

/// Something the user asked the application to do.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Start a new design (the default design), after confirming unsaved edits.
    New,
    /// Show the open dialog.
    Open,
    /// Open a design file, after confirming unsaved edits.
    OpenPath(PathBuf),
    /// Open a built-in preset by its index in `airbag_core::document::presets::PRESETS`.
    OpenPreset(usize),
    /// Save to the current file, or ask where if there is none.
    Save,
    /// Show the save dialog.
    SaveAs,
    /// Save to this file.
    SaveTo(PathBuf),
    /// Show the dialog to export the current trace as CSV.
    ExportCsv,
    /// Write the current trace as CSV to this file.
    ExportCsvTo(PathBuf),
    /// Show the dialog to export the plots as PNG.
    ExportPng,
    /// Take a screenshot of the plots and save it as PNG to this file.
    ExportPngTo(PathBuf),
    /// Close the window, after confirming unsaved edits.
    Quit,
    /// Undo the last design edit.
    Undo,
    /// Redo the last undone edit.
    Redo,
    /// Keep the current run as a named baseline overlaid on the plots.
    PinBaseline,
    /// Remove the baseline at this index.
    RemoveBaseline(usize),
    /// Remove every baseline.
    ClearBaselines,
    /// Make the baseline's design the current design again (an undoable edit).
    RestoreBaseline(usize),
    /// Remove a path from the recent-files list.
    ForgetRecent(PathBuf),
    /// Show the model notes window.
    ShowNotes,
    /// Show the About window.
    ShowAbout,
    /// Start or pause the animation.
    TogglePlay,
    /// Move the time cursor (s).
    SetCursor(f64),
    /// Show one of the tool windows (sweep, budget, crew, validation, drop test, dispersion,
    /// landing envelope).
    ShowTool(Tool),
    /// Draw these measured drop-test curves (SI units, on the simulation's clock) on the live
    /// plots from now on, replacing any earlier ones; none clears them.
    ShowMeasured(Vec<airbag_core::validation::metrics::Overlay>),
    /// Make this design the current design (an undoable edit, e.g. a sweep row).
    EditDesign(Box<airbag_core::Design>),
    /// Simulate this design and pin it as a baseline with this name.
    PinDesign(Box<airbag_core::Design>, String),
    /// Restore the design of the crash-recovery file (an undoable edit).
    RestoreRecovery,
    /// Delete the crash-recovery file without restoring it.
    DiscardRecovery,
    /// Put a link to the current design (its RON in the URL fragment) on the clipboard.
    CopyShareLink,
    /// Show the dialog to paste a share link.
    ShowOpenLink,
    /// Load the design in a share link (an undoable edit; a bad link is an error message).
    OpenLink(String),
    /// Open a design from its text (a file picked or dropped in the browser): `(file name,
    /// text)`, after confirming unsaved edits.
    OpenText(String, String),
    /// Show the lessons window.
    ShowLessons,
    /// Load a lesson's design (an undoable edit): its index in `state::lessons::LESSONS`.
    StartLesson(usize),
    /// Apply a step of a lesson to the current design (an undoable edit): `(lesson, step)`.
    LessonStep(usize, usize),
}

impl Command {
    /// True for commands that replace or close the design, so unsaved edits must be confirmed.
    pub fn discards_design(&self) -> bool {
        matches!(
            self,
            Command::New
                | Command::OpenPath(_)
                | Command::OpenPreset(_)
                | Command::OpenText(..)
                | Command::Quit
        )
    }
}

/// Which tool window: the name commands and lessons give it. The window itself, its title
/// and menu entry are its `ToolWindow` implementation (`app/src/tools/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// A design-space sweep (grid search) over parameters of the design.
    Sweep,
    /// Weight budget and rescue envelope.
    Budget,
    /// DRI and time above the g limit.
    Crew,
    /// The reference cases against published values.
    Validation,
    /// A measured drop test against the simulation.
    DropTest,
    /// Landing dispersion: the probability that the design meets its criteria.
    Dispersion,
    /// The landing envelope of a rigid-body design: the largest passing drift speed per
    /// direction.
    LandingEnvelope,
}
