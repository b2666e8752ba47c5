//! One airbag: a shape, its gas and its vents.

use crate::physics::chamber::InnerBag;
use crate::physics::fabric::Fabric;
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
    /// A compliant fabric whose stretch adds volume with pressure (module
    /// [`crate::physics::fabric`]). Default `None`: inextensible, as in the paper.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fabric: Option<Fabric>,
    /// An anti-bottoming bag inside this one, with its own gas and vents (module
    /// [`crate::physics::chamber`]). Default `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner: Option<InnerBag>,
}

impl Bag {
    /// The membrane radius of this bag's fabric (m): the fabric's own, else the shape's
    /// radius (semicylinder `r`, cylinders `d/2`, box and pillow half their height); `None`
    /// for a table bag without one or a bag without a fabric.
    pub fn membrane_radius(&self) -> Option<f64> {
        let f = self.fabric.as_ref()?;
        f.radius_m.or(match self.shape {
            crate::physics::shape::Shape::Semicylinder { radius_m, .. } => Some(radius_m),
            crate::physics::shape::Shape::HorizontalCylinder { diameter_m, .. }
            | crate::physics::shape::Shape::VerticalCylinder { diameter_m, .. } => {
                Some(diameter_m / 2.0)
            }
            crate::physics::shape::Shape::Box { height_m, .. }
            | crate::physics::shape::Shape::Pillow { height_m, .. } => Some(height_m / 2.0),
            crate::physics::shape::Shape::Table { .. } => None,
        })
    }

    /// The bag's compliance `C = V₀/K` (m³/Pa); 0 for an inextensible bag.
    pub fn compliance(&self) -> f64 {
        match (&self.fabric, self.membrane_radius()) {
            (Some(f), Some(r)) => f.compliance(self.shape.initial_volume(), r),
            _ => 0.0,
        }
    }
}

impl Default for Bag {
    fn default() -> Self {
        Self {
            name: "bag".into(),
            shape: Shape::default(),
            gas: Gas::default(),
            vents: Vec::new(),
            fabric: None,
            inner: None,
        }
    }
}
