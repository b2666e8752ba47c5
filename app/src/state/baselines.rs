//! Pinned baselines: earlier runs kept on the plots (dashed) to compare a change against.

use airbag_core::{Design, Run};
use egui::Color32;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Colours given to baselines in turn.
pub const PALETTE: [Color32; 6] = [
    Color32::from_rgb(0xb0, 0xb0, 0xb0),
    Color32::from_rgb(0xe0, 0xa0, 0x60),
    Color32::from_rgb(0x9a, 0xc8, 0x70),
    Color32::from_rgb(0xc0, 0x90, 0xe0),
    Color32::from_rgb(0x70, 0xc0, 0xd0),
    Color32::from_rgb(0xe0, 0x80, 0xa0),
];

/// One pinned run.
#[derive(Clone, Debug)]
pub struct Baseline {
    /// Shown in the legend and the list; editable.
    pub name: String,
    /// The design that produced it.
    pub design: Design,
    /// Its run.
    pub run: Arc<Run>,
    /// Drawn on the plots.
    pub visible: bool,
    /// Index into [`PALETTE`].
    pub color: usize,
}

impl Baseline {
    /// The baseline's colour.
    pub fn color(&self) -> Color32 {
        PALETTE[self.color % PALETTE.len()]
    }
}

/// A baseline as saved with the session: the run is recomputed on restore.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SavedBaseline {
    /// Name.
    pub name: String,
    /// Design.
    pub design: Design,
    /// Drawn on the plots.
    pub visible: bool,
    /// Colour index.
    pub color: usize,
}

impl From<&Baseline> for SavedBaseline {
    fn from(b: &Baseline) -> Self {
        Self {
            name: b.name.clone(),
            design: b.design.clone(),
            visible: b.visible,
            color: b.color,
        }
    }
}
