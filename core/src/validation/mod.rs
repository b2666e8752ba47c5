//! Checking the model against what is known: test problems with known answers (shared by tests
//! and benchmarks), the reference cases with their published values, measured drop tests, the
//! SAE J211 CFC filter and the comparison metrics.
//!
//! The top layer: uses [`crate::run`], [`crate::document`] and [`crate::physics`].

pub mod cfc;
pub mod droptest;
pub mod metrics;
pub mod problems;
pub mod reference;
