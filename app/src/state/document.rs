//! The open design document: the design being edited, where it lives and what was last saved.

use airbag_core::Design;
use std::path::{Path, PathBuf};

/// The design being edited, its file (if any) and the state last saved or loaded.
#[derive(Clone, Debug)]
pub struct Document {
    /// The design as edited.
    pub design: Design,
    /// The file it was loaded from or saved to; `None` for a new design or a built-in preset.
    pub path: Option<PathBuf>,
    /// A name to show when there is no path (e.g. the preset's file name).
    pub origin: Option<String>,
    /// The design as last saved or loaded, to tell unsaved edits.
    saved: Design,
}

impl Document {
    /// A document for a design that is not yet modified.
    pub fn new(design: Design, path: Option<PathBuf>, origin: Option<String>) -> Self {
        Self {
            saved: design.clone(),
            design,
            path,
            origin,
        }
    }

    /// A document restored from a session, with its own saved state.
    pub fn restored(
        design: Design,
        saved: Design,
        path: Option<PathBuf>,
        origin: Option<String>,
    ) -> Self {
        Self {
            design,
            path,
            origin,
            saved,
        }
    }

    /// The state last saved or loaded.
    pub fn saved(&self) -> &Design {
        &self.saved
    }

    /// True when the design differs from the last saved state.
    pub fn is_dirty(&self) -> bool {
        self.design != self.saved
    }

    /// Records that the design was saved to `path`.
    pub fn mark_saved(&mut self, path: &Path) {
        self.saved = self.design.clone();
        self.path = Some(path.to_owned());
        self.origin = None;
    }

    /// The file name to show: the path's file name, the origin, or "untitled".
    pub fn file_name(&self) -> String {
        if let Some(name) = self.path.as_deref().and_then(Path::file_name) {
            name.to_string_lossy().into_owned()
        } else if let Some(origin) = &self.origin {
            origin.clone()
        } else {
            "untitled.ron".into()
        }
    }

    /// The window title: file name, a mark when unsaved, the app name.
    pub fn title(&self) -> String {
        let mark = if self.is_dirty() { "● " } else { "" };
        format!("{mark}{} — Airbag Workbench", self.file_name())
    }
}
