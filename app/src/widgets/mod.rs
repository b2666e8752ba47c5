//! The pieces of the main window: the parameter row and the editor built from it (with its
//! landing section and the top view of the bags), the stacked plots, the side-view animation
//! and the rigid body's side and front views with the bag painting they share, the results
//! panel and the worksheet table, with the unit conversions of the UI edge and trace sampling.
//!
//! Each returns [`crate::state::Command`]s rather than acting; uses [`crate::state`].

pub mod animation;
pub mod bag_paint;
pub mod discharge_row;
pub mod editor;
pub mod landing_editor;
pub mod landing_view;
pub mod link_editor;
pub mod param;
pub mod pick;
pub mod plots;
pub mod progress;
pub mod results;
pub mod sample;
pub mod top_view;
pub mod units;
pub mod worksheet;
