//! Sizing past one stroke (paper sections 1.13–1.14 and beyond): the weight budget, the rescue
//! envelope (minimum activation height), crew tolerance (DRI, time above the g limit), and the
//! worksheet that lists every formula with its inputs and source.
//!
//! Uses [`crate::run`] (crew tolerance reads a run), [`crate::document`] and [`crate::physics`].

pub mod budget;
pub mod crew;
pub mod envelope;
pub mod worksheet;
