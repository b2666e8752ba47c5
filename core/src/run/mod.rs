//! One simulation: the ODE model built from a design (`model`: the vertical model and, below it,
//! its rigid-body landing), the run loop with its events and end of stroke (`simulation`, with
//! the landing's watch and the location of peaks and crossings on the dense output, `peak`),
//! the exact symmetry reduction of scaled-copy bags, and the results (trace, summary, checks,
//! the output table).
//!
//! Uses [`crate::document`], [`crate::solver`] and [`crate::physics`].

pub mod landing_watch;
pub mod model;
pub mod outputs;
pub(crate) mod peak;
pub mod results;
pub mod simulation;
pub mod symmetry;
