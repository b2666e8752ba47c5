//! The Airbag Workbench: an egui application over [`airbag_core`], on the desktop and (the
//! same crate built for `wasm32`, see `app/web/`) in a browser.
//!
//! The app is a design session around one [`airbag_core::Design`]: a left editor, stacked plots
//! of the live run, a side-view animation, a results panel and a status bar. Every edit reruns
//! the simulation (in the same frame when it is fast, on a worker thread when it is not).
//!
//! The UI functions return [`Command`]s; [`WorkbenchApp::execute`] carries them out at the end
//! of the frame, and tests drive the same paths headless with `egui_kittest`.

#![warn(missing_docs)]

// The shell: the app, its menu, status bar and dialogs, and its start from the command line.
mod app;
mod dialogs;
mod help;
#[cfg(not(target_arch = "wasm32"))]
pub mod launch;
mod lessons;
mod menu;
mod status;

// Below it, in layers that import one way, down: tool windows, then widgets, then state.
mod state;
pub mod tools;
mod widgets;

pub use app::{PRESENTATION_ZOOM, WorkbenchApp};
pub use lessons::LessonsView;
pub use state::command::{Command, Tool};
pub use state::document::Document;
pub use state::lessons::{LESSONS, Lesson, Step};
pub use state::platform::hook as web_hook;
pub use state::runner::{RunRecord, Runner, run_now};
pub use state::undo::History;
pub use state::view::{Curve, ViewSettings};
