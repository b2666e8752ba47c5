//! The app's state machinery, with no drawing of its own beyond small dialogs: the commands UI
//! code returns, the open document with its undo history, the session saved between starts,
//! crash recovery, the simulation runner and the sweep, dispersion and landing-envelope workers
//! (off the UI thread, or in slices across frames in the browser: the shared `job`), file
//! dialogs, baselines, view settings, exports, the lessons' data and what differs in the
//! browser (`platform`).
//!
//! The bottom layer of the app: uses `airbag_core` only.

pub mod baselines;
pub mod command;
pub mod dispersion_worker;
pub mod document;
pub mod export;
pub mod files;
pub mod job;
pub mod landing_worker;
pub mod lessons;
pub mod platform;
pub mod recovery;
pub mod runner;
pub mod session;
pub mod sweep_worker;
pub mod undo;
pub mod view;

pub use command::{Command, Tool};
