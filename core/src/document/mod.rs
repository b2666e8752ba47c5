//! The design document: the [`design::Design`] a user edits, saves and shares, its validation
//! with field paths, reading and atomic writing (RON/JSON), the built-in presets, parameter
//! paths into a design and share links (a design in a URL fragment).
//!
//! Uses [`crate::physics`] (the parts a design is made of); nothing above it.

pub mod bag_checks;
pub mod budget_section;
pub mod catalog;
pub mod chambers;
pub mod design;
pub mod io;
pub mod landing_section;
pub mod param;
pub mod presets;
pub mod problem;
pub mod rescue_section;
pub mod share;
pub mod validate;
