//! Vents: a fixed burst vent and a variable spring-lid vent (paper sections 1.4 and 1.11).
//!
//! Pressures here are **gauge** pressures `p − p_atm` (Pa), as in the paper's Table 2.

use crate::physics::discharge::DischargeModel;
use serde::{Deserialize, Serialize};

/// One vent in a bag's wall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Vent {
    /// A fixed-area vent of area `A_fix` that bursts open when the gauge pressure first reaches
    /// `p_fix-open` and then stays open (stitches break, section 1.11). `p_fix-open = 0` means
    /// open from the start.
    Fixed {
        /// A name, unique within the bag (used in plots and sweep paths). Default "fixed".
        #[serde(default = "default_fixed_name")]
        name: String,
        /// `A_fix`, open area (m²). No default.
        area_m2: f64,
        /// `p_fix-open`, gauge burst pressure (Pa). Default 0 (open from the start).
        #[serde(default)]
        open_pressure_pa: f64,
        /// Discharge coefficient model. Default Perry thin plate (fabric wall, section 1.5).
        #[serde(default)]
        discharge: DischargeModel,
    },
    /// A variable-area vent: a spring-loaded lid held shut by a membrane until the gauge
    /// pressure first reaches `p_A-open`; after that its open area follows the spring,
    /// 0 at or below `p_A-min`, `A_Amax` at or above `p_A-max`, linear between (NOTES.md).
    Variable {
        /// A name, unique within the bag. Default "lid".
        #[serde(default = "default_lid_name")]
        name: String,
        /// `A_Amax`, the area with the lid fully open (m²). No default.
        max_area_m2: f64,
        /// `p_A-open`, gauge pressure that bursts the membrane (Pa). Default 0.
        #[serde(default)]
        open_pressure_pa: f64,
        /// `p_A-min`, gauge pressure at or below which the lid is shut (Pa). No default.
        min_pressure_pa: f64,
        /// `p_A-max`, gauge pressure at or above which the lid is fully open (Pa). No default.
        max_pressure_pa: f64,
        /// Discharge coefficient model. Default Perry thin plate.
        #[serde(default)]
        discharge: DischargeModel,
    },
}

fn default_fixed_name() -> String {
    "fixed".into()
}

fn default_lid_name() -> String {
    "lid".into()
}

impl Vent {
    /// The vent's name.
    pub fn name(&self) -> &str {
        match self {
            Vent::Fixed { name, .. } | Vent::Variable { name, .. } => name,
        }
    }

    /// Mutable access to the vent's name.
    pub fn name_mut(&mut self) -> &mut String {
        match self {
            Vent::Fixed { name, .. } | Vent::Variable { name, .. } => name,
        }
    }

    /// Gauge pressure (Pa) at which the vent first opens (burst or membrane).
    pub fn open_pressure(&self) -> f64 {
        match self {
            Vent::Fixed {
                open_pressure_pa, ..
            }
            | Vent::Variable {
                open_pressure_pa, ..
            } => *open_pressure_pa,
        }
    }

    /// The discharge coefficient model.
    pub fn discharge(&self) -> &DischargeModel {
        match self {
            Vent::Fixed { discharge, .. } | Vent::Variable { discharge, .. } => discharge,
        }
    }

    /// The largest area this vent can open to (m²).
    pub fn max_area(&self) -> f64 {
        match self {
            Vent::Fixed { area_m2, .. } => *area_m2,
            Vent::Variable { max_area_m2, .. } => *max_area_m2,
        }
    }

    /// Open area (m²) at gauge pressure `p_gauge` (Pa), once the vent has burst open.
    ///
    /// Fixed: `A_fix`. Variable: `A_Amax·clamp((p − p_A-min)/(p_A-max − p_A-min), 0, 1)`.
    #[inline]
    pub fn open_area(&self, p_gauge: f64) -> f64 {
        match *self {
            Vent::Fixed { area_m2, .. } => area_m2,
            Vent::Variable {
                max_area_m2,
                min_pressure_pa,
                max_pressure_pa,
                ..
            } => {
                if p_gauge <= min_pressure_pa {
                    0.0
                } else if p_gauge >= max_pressure_pa {
                    max_area_m2
                } else {
                    max_area_m2 * (p_gauge - min_pressure_pa) / (max_pressure_pa - min_pressure_pa)
                }
            }
        }
    }

    /// `p_A-min` for a variable vent: the gauge pressure where the lid shuts. `None` if fixed.
    pub fn lid_close_pressure(&self) -> Option<f64> {
        match self {
            Vent::Fixed { .. } => None,
            Vent::Variable {
                min_pressure_pa, ..
            } => Some(*min_pressure_pa),
        }
    }

    /// `p_A-max` for a variable vent: the gauge pressure where the lid is fully open.
    pub fn lid_open_pressure(&self) -> Option<f64> {
        match self {
            Vent::Fixed { .. } => None,
            Vent::Variable {
                max_pressure_pa, ..
            } => Some(*max_pressure_pa),
        }
    }

    /// A fixed vent with Perry's thin-plate `c_D`.
    pub fn fixed(name: &str, area_m2: f64, open_pressure_pa: f64) -> Self {
        Vent::Fixed {
            name: name.into(),
            area_m2,
            open_pressure_pa,
            discharge: DischargeModel::default(),
        }
    }

    /// A variable lid vent with Perry's thin-plate `c_D`.
    pub fn variable(
        name: &str,
        max_area_m2: f64,
        open_pressure_pa: f64,
        min_pressure_pa: f64,
        max_pressure_pa: f64,
    ) -> Self {
        Vent::Variable {
            name: name.into(),
            max_area_m2,
            open_pressure_pa,
            min_pressure_pa,
            max_pressure_pa,
            discharge: DischargeModel::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lid_area_follows_the_spring() {
        let v = Vent::variable("lid", 0.3, 12_000.0, 8_000.0, 10_200.0);
        assert_eq!(v.open_area(7_000.0), 0.0);
        assert_eq!(v.open_area(8_000.0), 0.0);
        assert!((v.open_area(9_100.0) - 0.15).abs() < 1e-12);
        assert_eq!(v.open_area(10_200.0), 0.3);
        assert_eq!(v.open_area(20_000.0), 0.3);
        assert_eq!(Vent::fixed("f", 0.7, 1000.0).open_area(0.0), 0.7);
    }
}
