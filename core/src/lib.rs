//! `airbag_core`: the physics, design document and simulation of vented impact-attenuation
//! airbags, after Hájek, Grim & Popela (2023), *Implementation study of a passive safety
//! feature in the rescue systems of small aircraft*, with the corrections of
//! docs/model.md. No GUI dependency: everything a test or a script needs.
//!
//! ```
//! let design = airbag_core::Design::default();
//! let run = airbag_core::simulate(&design).unwrap();
//! assert!(run.summary.peak_g > 0.0);
//! ```
//!
//! SI units throughout; pressures called "gauge" are relative to ambient.

#![warn(missing_docs)]
// Numerical kernels index several arrays in step; indexed loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod physics;
pub mod solver;

pub mod document;
pub mod run;

pub mod sizing;
pub mod study;
pub mod validation;

pub use document::design::{Criteria, Design, Environment, FORMAT_VERSION, SolverSettings};
pub use document::validate::{Problem, Problems};
pub use physics::bag::Bag;
pub use physics::discharge::DischargeModel;
pub use physics::gas::Gas;
pub use physics::impact::{Impact, Payload};
pub use physics::shape::Shape;
pub use physics::vent::Vent;
pub use run::results::{EndReason, Run, Summary, Trace};
pub use run::simulation::{RunOptions, SimError, simulate, simulate_with};
pub use sizing::budget::{Budget, BudgetReport, weight_budget};
pub use sizing::crew::{CrewReport, crew_tolerance, dri};
pub use sizing::envelope::{EnvelopeReport, Rescue, rescue_envelope};
pub use sizing::worksheet::{Item, Worksheet};
