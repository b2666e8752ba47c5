//! Chambers beyond one gas volume per bag: an inner (anti-bottoming) bag inside a bag, and links,
//! orifices between two chambers (docs/model.md, 'Chambers and links').
//!
//! An [`InnerBag`] stands on the ground inside its bag, sealed or with its own vents. It is
//! shorter than the bag: while the payload is above its inflated height it keeps its inflated
//! volume and the outer chamber holds the bag's volume less that; once the stroke reaches it,
//! its own volume law applies and it pushes on the payload with its own pressure. The outer
//! chamber's volume is always the bag's law less the inner bag's volume.
//!
//! A [`Link`] is an orifice between two chambers (two bags, or a bag and its inner bag, in any
//! combination): the compressible orifice law of the vents
//! ([`crate::physics::orifice::Orifice::flow`]), either way, from the side of the higher
//! pressure, choked or not, optionally shut by a diaphragm until the pressure difference across
//! it reaches its burst pressure.

use crate::physics::discharge::DischargeModel;
use crate::physics::gas::Gas;
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use serde::{Deserialize, Serialize};

/// An anti-bottoming bag inside a bag: its own shape, gas and vents.
///
/// Its vents let gas out to the atmosphere (ducted through the outer bag's wall); an opening
/// into the outer chamber is a [`Link`] between the two.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InnerBag {
    /// A name, unique among the design's bags and inner bags (used in plots, the summary and
    /// sweep paths). Default "inner".
    pub name: String,
    /// Shape and inflated dimensions; its inflated height is where the stroke reaches it and
    /// must be below the outer bag's. Default: a vertical cylinder, D 0.5 m, H 0.3 m.
    pub shape: Shape,
    /// Gas properties and initial state; the initial gauge pressure must not be negative
    /// (usually above the outer bag's). Default: air at 5 kPa gauge.
    pub gas: Gas,
    /// Vents to the atmosphere, any number. Default none (a sealed inner bag).
    pub vents: Vec<Vent>,
}

impl Default for InnerBag {
    fn default() -> Self {
        Self {
            name: "inner".into(),
            shape: Shape::VerticalCylinder {
                diameter_m: 0.5,
                height_m: 0.3,
            },
            gas: Gas {
                initial_gauge_pressure_pa: 5000.0,
                ..Gas::default()
            },
            vents: Vec::new(),
        }
    }
}

/// One side of a [`Link`]: a bag's main chamber, or its inner bag.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ChamberRef {
    /// The bag's name.
    pub bag: String,
    /// The bag's inner bag rather than its main chamber. Default false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub inner: bool,
}

impl ChamberRef {
    /// The main chamber of bag `bag`.
    pub fn main(bag: &str) -> Self {
        Self {
            bag: bag.into(),
            inner: false,
        }
    }

    /// The inner bag of bag `bag`.
    pub fn inner(bag: &str) -> Self {
        Self {
            bag: bag.into(),
            inner: true,
        }
    }
}

impl std::fmt::Display for ChamberRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.inner {
            write!(f, "{} (inner)", self.bag)
        } else {
            write!(f, "{}", self.bag)
        }
    }
}

/// An orifice between two chambers, flowing either way by the vents' compressible law.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Link {
    /// A name, unique among the design's links. Default "link".
    pub name: String,
    /// One side.
    pub a: ChamberRef,
    /// The other side.
    pub b: ChamberRef,
    /// Open area `A` (m²). Default 0.01.
    pub area_m2: f64,
    /// How its discharge coefficient is found, with `r` the lower pressure over the higher.
    /// Default Perry's thin plate.
    pub discharge: DischargeModel,
    /// A diaphragm that holds the link shut until the pressure difference across it reaches
    /// this (Pa); it then stays open. Default `None`: open from the start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub burst_pressure_pa: Option<f64>,
}

impl Default for Link {
    fn default() -> Self {
        Self {
            name: "link".into(),
            a: ChamberRef::default(),
            b: ChamberRef::default(),
            area_m2: 0.01,
            discharge: DischargeModel::default(),
            burst_pressure_pa: None,
        }
    }
}
