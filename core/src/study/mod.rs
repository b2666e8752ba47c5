//! Design studies over many runs: the grid sweep of the paper's section 1.12 and the optimiser
//! that continues from its best point.
//!
//! Uses [`crate::run`] and [`crate::document`] (parameter paths).

pub mod optimize;
pub mod sweep;
