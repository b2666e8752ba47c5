//! Design studies over many runs: the grid sweep of the paper's section 1.12, the optimiser
//! that continues from its best point, and landing dispersions (Monte Carlo over dispersed
//! inputs, with their sampling and statistics), and the landing envelope of a rigid-body
//! design (the largest passing drift speed per direction); the measures and constraints the
//! sweep and the optimiser rank and bound designs by (any run output, the envelope's least
//! limiting drift speed, the weight budget).
//!
//! Uses [`crate::sizing`] (the weight budget of a design), [`crate::run`],
//! [`crate::document`] (parameter paths) and [`crate::physics`] (the spine model of the DRI).

pub mod dispersion;
pub mod dispersion_defaults;
pub mod landing_envelope;
pub mod measure;
pub mod optimize;
pub mod sampling;
pub mod stats;
pub mod sweep;
pub mod sweep_csv;
pub mod sweep_shard;
