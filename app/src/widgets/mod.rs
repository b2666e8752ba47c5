//! The pieces of the main window: the parameter row and the editor built from it, the stacked
//! plots, the side-view animation, the results panel and the worksheet table, with the unit
//! conversions of the UI edge and trace sampling.
//!
//! Each returns [`crate::state::Command`]s rather than acting; uses [`crate::state`].

pub mod animation;
pub mod editor;
pub mod param;
pub mod pick;
pub mod plots;
pub mod progress;
pub mod results;
pub mod sample;
pub mod units;
pub mod worksheet;
