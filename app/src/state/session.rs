//! The session saved on exit and restored on start (eframe persistence): the design with its
//! file and saved state, the view, the recent files and the pinned baselines.

use crate::state::baselines::SavedBaseline;
use crate::state::view::ViewSettings;
use airbag_core::Design;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The storage key of the session.
pub const KEY: &str = "airbag_workbench_session";

/// Everything restored on the next start.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Session {
    /// The design as edited.
    pub design: Option<Design>,
    /// The design as last saved or loaded.
    pub saved: Option<Design>,
    /// Its file.
    pub path: Option<PathBuf>,
    /// Its origin when it has no file (a preset's name).
    pub origin: Option<String>,
    /// Panels and plots.
    pub view: ViewSettings,
    /// Recent files, most recent first.
    pub recent: Vec<PathBuf>,
    /// Pinned baselines (their runs are recomputed).
    pub baselines: Vec<SavedBaseline>,
    /// Time cursor (s).
    pub cursor_s: f64,
}

impl Session {
    /// Reads the session from eframe's storage; `None` if there is none or it does not parse.
    pub fn load(storage: &dyn eframe::Storage) -> Option<Self> {
        eframe::get_value(storage, KEY)
    }

    /// Writes the session to eframe's storage.
    pub fn store(&self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, KEY, self);
    }
}
