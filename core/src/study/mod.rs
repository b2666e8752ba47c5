//! Design studies over many runs: the grid sweep of the paper's section 1.12, the optimiser
//! that continues from its best point, and landing dispersions (Monte Carlo over dispersed
//! inputs, with their sampling and statistics), and the landing envelope of a rigid-body
//! design (the largest passing drift speed per direction).
//!
//! Uses [`crate::run`], [`crate::document`] (parameter paths) and [`crate::physics`] (the
//! spine model of the DRI).

pub mod dispersion;
pub mod dispersion_defaults;
pub mod landing_envelope;
pub mod optimize;
pub mod sampling;
pub mod stats;
pub mod sweep;
pub mod sweep_csv;
pub mod sweep_shard;
