//! One airbag: a shape, its gas and its vents.

use crate::physics::gas::Gas;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use serde::{Deserialize, Serialize};

/// One airbag under the payload. Several bags' forces add (the TL Stream has three).
///
/// A bag touches the payload while the payload height is at or below the bag's initial height;
/// above it, the bag keeps its inflated volume and exerts no force. The payload starts at the
/// tallest bag's initial height.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Bag {
    /// A name, unique within the design (used in plots and sweep paths). Default "bag".
    pub name: String,
    /// Shape and inflated dimensions. Default: horizontal cylinder, D 1 m, L 2 m.
    pub shape: Shape,
    /// Gas properties and initial state. Default: air at ambient.
    pub gas: Gas,
    /// Vents, any number. Default none (a sealed bag).
    pub vents: Vec<Vent>,
}

impl Default for Bag {
    fn default() -> Self {
        Self {
            name: "bag".into(),
            shape: Shape::default(),
            gas: Gas::default(),
            vents: Vec::new(),
        }
    }
}
