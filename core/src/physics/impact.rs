//! The payload and how it meets the ground (paper sections 1.6, 1.7 and 1.10).

use serde::{Deserialize, Serialize};

/// The decelerated mass: the aircraft (or the drop rig's plate and weights).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Payload {
    /// What the payload is, e.g. the aircraft type. Default empty.
    pub name: String,
    /// Decelerated mass `m` (kg). Default 600 (the TL Stream's MTOW, section 1.9).
    pub mass_kg: f64,
}

impl Default for Payload {
    fn default() -> Self {
        Self {
            name: String::new(),
            mass_kg: 600.0,
        }
    }
}

/// The payload's state when the bags first touch the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Impact {
    /// Downward impact speed `v1` (m/s, a positive number).
    Velocity {
        /// `v1` (m/s). The TL Stream design speed is 12 (section 1.10; docs/model.md, 'Impact speed, mass and initial height').
        speed_mps: f64,
    },
    /// Free fall from rest through `height_m` before touch-down: `v1 = sqrt(2·g·H)`.
    DropHeight {
        /// Free-fall height `H` (m).
        height_m: f64,
    },
}

impl Default for Impact {
    fn default() -> Self {
        Self::Velocity { speed_mps: 12.0 }
    }
}

impl Impact {
    /// Downward impact speed `v1` (m/s) under gravity `g` (m/s²).
    pub fn speed(&self, g: f64) -> f64 {
        match *self {
            Impact::Velocity { speed_mps } => speed_mps,
            Impact::DropHeight { height_m } => (2.0 * g * height_m.max(0.0)).sqrt(),
        }
    }
}
