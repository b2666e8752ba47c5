//! One simulation: the ODE model built from a design, the run loop with its events and end of
//! stroke, the exact symmetry reduction of scaled-copy bags, and the results (trace, summary,
//! checks).
//!
//! Uses [`crate::document`], [`crate::solver`] and [`crate::physics`].

pub mod landing;
pub mod landing_jacobian;
pub mod landing_watch;
pub mod model;
pub mod outputs;
pub mod results;
pub mod simulation;
pub mod symmetry;
