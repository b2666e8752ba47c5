//! The physics of one vented bag, after the paper's sections 1.2–1.6: volume laws, the gas on
//! its isentrope, orifice flow and discharge coefficients, vents, the bag that holds them, the
//! payload and its impact, and the atmosphere.
//!
//! The bottom layer: it owns the formulas (each with its source and units) and uses nothing
//! else of this crate.

pub mod atmosphere;
pub mod bag;
pub mod chamber;
pub mod discharge;
pub mod fabric;
pub mod gas;
pub mod hinged_lid;
pub mod impact;
pub mod orifice;
pub mod parachute;
pub mod rigid_body;
pub mod shape;
pub mod spine;
pub mod vent;
