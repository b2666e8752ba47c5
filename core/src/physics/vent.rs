//! Vents: a fixed burst vent, a variable spring-lid vent (paper sections 1.4 and 1.11) and a
//! hinged lid with inertia (module [`crate::physics::hinged_lid`]).
//!
//! Pressures here are **gauge** pressures `p − p_atm` (Pa), as in the paper's Table 2.
//!
//! An open vent is an orifice between the bag and the atmosphere, and the orifice law runs
//! either way with the upstream side's state ([`crate::physics::orifice::Orifice::flow`]): a
//! burst fixed vent is a hole. A lid held shut by its spring or its membrane (no open area)
//! admits nothing. A fabric bag is never below ambient (it goes slack instead,
//! [`crate::physics::fabric::slack_state`]), so its open vents only ever let gas out.

use crate::physics::discharge::DischargeModel;
use crate::physics::hinged_lid::{Flap, LidAreaLaw};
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
    /// 0 at or below `p_A-min`, `A_Amax` at or above `p_A-max`, linear between (docs/model.md, 'Vents').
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
    /// A hinged lid with inertia: a flap on a torsion spring over an orifice, whose angle is
    /// part of the ODE (module [`crate::physics::hinged_lid`]). Held shut until the gauge
    /// pressure first reaches `open_pressure_pa` (membrane or O-ring), it lifts where the
    /// pressure moment beats the spring's preload, lags, overshoots and can flutter.
    Hinged {
        /// A name, unique within the bag. Default "flap".
        #[serde(default = "default_flap_name")]
        name: String,
        /// `A`, the orifice the flap covers, also the flap's area (m²). No default.
        area_m2: f64,
        /// `L`, flap length from the hinge to its free edge (m); its width is `A/L`. No default.
        length_m: f64,
        /// `m`, flap mass (kg); `I = m·L²/3` about the hinge. No default.
        mass_kg: f64,
        /// `k`, torsion spring stiffness (N·m/rad). No default.
        stiffness_nm_per_rad: f64,
        /// `p_crack`, gauge pressure at which the flap starts to lift off its seat (Pa): sets
        /// the spring's preload `M₀ = p_crack·A·L/2`. No default.
        crack_pressure_pa: f64,
        /// Gauge pressure that bursts the membrane holding the flap (Pa). Default 0 (none).
        #[serde(default)]
        open_pressure_pa: f64,
        /// `ζ`, viscous damping as a fraction of critical, `c = 2ζ√(k·I)` (–). Default 0.2
        /// (an assumption: hinge friction and the air around the flap, not measured).
        #[serde(default = "default_damping_ratio")]
        damping_ratio: f64,
        /// `θ_max`, the opening limit (degrees). Default 90.
        #[serde(default = "default_max_angle")]
        max_angle_deg: f64,
        /// `e`, coefficient of restitution at the seat and the limit (–). Default 0 (dead stop).
        #[serde(default)]
        restitution: f64,
        /// How the angle becomes an open area. Default the curtain area.
        #[serde(default)]
        area_law: LidAreaLaw,
        /// Discharge coefficient model. Default Perry thin plate.
        #[serde(default)]
        discharge: DischargeModel,
    },
}

fn default_flap_name() -> String {
    "flap".into()
}

fn default_damping_ratio() -> f64 {
    0.2
}

fn default_max_angle() -> f64 {
    90.0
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
            Vent::Fixed { name, .. } | Vent::Variable { name, .. } | Vent::Hinged { name, .. } => {
                name
            }
        }
    }

    /// Mutable access to the vent's name.
    pub fn name_mut(&mut self) -> &mut String {
        match self {
            Vent::Fixed { name, .. } | Vent::Variable { name, .. } | Vent::Hinged { name, .. } => {
                name
            }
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
            }
            | Vent::Hinged {
                open_pressure_pa, ..
            } => *open_pressure_pa,
        }
    }

    /// The discharge coefficient model.
    pub fn discharge(&self) -> &DischargeModel {
        match self {
            Vent::Fixed { discharge, .. }
            | Vent::Variable { discharge, .. }
            | Vent::Hinged { discharge, .. } => discharge,
        }
    }

    /// The largest area this vent can open to (m²).
    pub fn max_area(&self) -> f64 {
        match self {
            Vent::Fixed { area_m2, .. } => *area_m2,
            Vent::Variable { max_area_m2, .. } => *max_area_m2,
            Vent::Hinged { area_m2, .. } => *area_m2,
        }
    }

    /// Open area (m²) at gauge pressure `p_gauge` (Pa), once the vent has burst open.
    ///
    /// Fixed: `A_fix`. Variable: `A_Amax·clamp((p − p_A-min)/(p_A-max − p_A-min), 0, 1)`.
    /// Hinged: the area at the flap's quasi-static angle (its area in a run follows its
    /// dynamics, [`crate::physics::hinged_lid`]).
    #[inline]
    pub fn open_area(&self, p_gauge: f64) -> f64 {
        match *self {
            Vent::Fixed { area_m2, .. } => area_m2,
            Vent::Hinged { .. } => self
                .flap()
                .map_or(0.0, |f| f.open_area(f.equilibrium_angle(p_gauge))),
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

    /// The flap of a hinged lid, compiled; `None` for the other vents.
    pub fn flap(&self) -> Option<Flap> {
        match *self {
            Vent::Hinged {
                area_m2,
                length_m,
                mass_kg,
                stiffness_nm_per_rad,
                crack_pressure_pa,
                damping_ratio,
                max_angle_deg,
                restitution,
                area_law,
                ..
            } => Some(Flap::new(
                area_m2,
                length_m,
                mass_kg,
                stiffness_nm_per_rad,
                crack_pressure_pa,
                damping_ratio,
                max_angle_deg,
                restitution,
                area_law,
            )),
            _ => None,
        }
    }

    /// `p_A-min` for a variable vent: the gauge pressure where the lid shuts. `None` if fixed
    /// or hinged (a hinged lid's closing is its own event).
    pub fn lid_close_pressure(&self) -> Option<f64> {
        match self {
            Vent::Fixed { .. } | Vent::Hinged { .. } => None,
            Vent::Variable {
                min_pressure_pa, ..
            } => Some(*min_pressure_pa),
        }
    }

    /// `p_A-max` for a variable vent: the gauge pressure where the lid is fully open.
    pub fn lid_open_pressure(&self) -> Option<f64> {
        match self {
            Vent::Fixed { .. } | Vent::Hinged { .. } => None,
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

impl Vent {
    /// A square hinged flap (`L = √A`) with the curtain area law over an orifice of area
    /// `area_m2`: mass `mass_kg`, cracking at `crack_pressure_pa`, on the spring that holds
    /// the orifice just uncovered (29.45° for a square flap) at `full_open_pressure_pa`
    /// ([`Flap::matching_stiffness`]), behind a membrane bursting at `open_pressure_pa`,
    /// damped at `damping_ratio` of critical, limited at 90°, dead stops, Perry's `c_D`. The
    /// rule of the dynamic-lid presets (docs/validation.md, "Hinged lid").
    pub fn square_flap(
        name: &str,
        area_m2: f64,
        mass_kg: f64,
        crack_pressure_pa: f64,
        full_open_pressure_pa: f64,
        open_pressure_pa: f64,
        damping_ratio: f64,
    ) -> Vent {
        let l = area_m2.sqrt();
        let shape = Flap::new(
            area_m2,
            l,
            1.0,
            1.0,
            0.0,
            0.0,
            90.0,
            0.0,
            LidAreaLaw::Curtain,
        );
        Vent::Hinged {
            name: name.into(),
            area_m2,
            length_m: l,
            mass_kg,
            stiffness_nm_per_rad: Flap::matching_stiffness(
                area_m2,
                l,
                crack_pressure_pa,
                full_open_pressure_pa,
                shape.full_open_angle(),
            ),
            crack_pressure_pa,
            open_pressure_pa,
            damping_ratio,
            max_angle_deg: 90.0,
            restitution: 0.0,
            area_law: LidAreaLaw::Curtain,
            discharge: DischargeModel::default(),
        }
    }

    /// The hinged lid that a variable vent describes: a flap of length `length_m` and mass
    /// `mass_kg` over the same orifice, with the proportional area law full open at
    /// `full_open_deg` (also its limit), cracking at `p_A-min` on the spring that holds it at
    /// full open at `p_A-max` ([`Flap::matching_stiffness`]), the same membrane and discharge
    /// model, damped at `damping_ratio` of critical. As its mass vanishes it becomes the
    /// variable vent (module [`crate::physics::hinged_lid`]). `None` unless `self` is variable.
    pub fn hinged_like(
        &self,
        length_m: f64,
        mass_kg: f64,
        damping_ratio: f64,
        full_open_deg: f64,
    ) -> Option<Vent> {
        let Vent::Variable {
            name,
            max_area_m2,
            open_pressure_pa,
            min_pressure_pa,
            max_pressure_pa,
            discharge,
        } = self
        else {
            return None;
        };
        Some(Vent::Hinged {
            name: name.clone(),
            area_m2: *max_area_m2,
            length_m,
            mass_kg,
            stiffness_nm_per_rad: Flap::matching_stiffness(
                *max_area_m2,
                length_m,
                *min_pressure_pa,
                *max_pressure_pa,
                full_open_deg.to_radians(),
            ),
            crack_pressure_pa: *min_pressure_pa,
            open_pressure_pa: *open_pressure_pa,
            damping_ratio,
            max_angle_deg: full_open_deg,
            restitution: 0.0,
            area_law: LidAreaLaw::Proportional { full_open_deg },
            discharge: discharge.clone(),
        })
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
