//! The design document: everything a simulation needs, saved and shared as RON (or JSON).

use crate::document::budget_section::{Budget, validate_budget};
use crate::document::landing_section::Landing;
use crate::document::problem::Problem;
use crate::document::rescue_section::{Rescue, validate_rescue};
use crate::physics::atmosphere::{Ambient, STANDARD_GRAVITY};
use crate::physics::bag::Bag;
use crate::physics::impact::{Impact, Payload};
use serde::{Deserialize, Serialize};

/// The file format version this build writes. Files with a newer version are refused.
pub const FORMAT_VERSION: u32 = 1;

/// A whole airbag design: payload, impact, environment, bags with their vents, solver settings
/// and pass/fail criteria. Omitted fields take the defaults documented on each field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Design {
    /// File format version. Default [`FORMAT_VERSION`].
    pub format_version: u32,
    /// Short name. Default "Untitled".
    pub name: String,
    /// Where the numbers come from and what was chosen. Default empty.
    pub description: String,
    /// The decelerated mass.
    pub payload: Payload,
    /// Impact speed or drop height.
    pub impact: Impact,
    /// Ambient air and gravity.
    pub environment: Environment,
    /// The airbags under the payload; at least one.
    pub bags: Vec<Bag>,
    /// Integrator and end-of-stroke settings.
    pub solver: SolverSettings,
    /// Pass/fail limits.
    pub criteria: Criteria,
    /// Weight-budget inputs (sections 1.13–1.14). Default: the paper's components.
    pub budget: Budget,
    /// Rescue-parachute data for the activation-height envelope. Default: the TL Stream's.
    pub rescue: Rescue,
    /// The rigid-body landing model (attitude, drift, bag positions, friction, seats, airframe
    /// points). Default `None`: the vertical model, a payload falling straight down.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<Landing>,
}

impl Default for Design {
    fn default() -> Self {
        Self {
            format_version: FORMAT_VERSION,
            name: "Untitled".into(),
            description: String::new(),
            payload: Payload::default(),
            impact: Impact::default(),
            environment: Environment::default(),
            bags: vec![Bag::default()],
            solver: SolverSettings::default(),
            criteria: Criteria::default(),
            budget: Budget::default(),
            rescue: Rescue::default(),
            landing: None,
        }
    }
}

impl Design {
    /// Checks the `budget` section against this design's bags (`budget.…`), appending every
    /// problem to `out` ([`validate_budget`]).
    pub fn validate_budget(&self, out: &mut Vec<Problem>) {
        validate_budget(&self.budget, &self.bags, out);
    }

    /// Checks the `rescue` section with this design's payload, air and gravity (`rescue.…`),
    /// appending every problem to `out` ([`validate_rescue`]).
    pub fn validate_rescue(&self, out: &mut Vec<Problem>) {
        validate_rescue(
            &self.rescue,
            self.payload.mass_kg,
            &self.environment.ambient,
            self.environment.gravity_mps2,
            out,
        );
    }

    /// The mass under the rescue canopy `m` (kg) and the air density `ρ` (kg/m³): the rescue
    /// section's own values where set, else the payload mass and the ambient air.
    pub fn rescue_mass_and_density(&self) -> (f64, f64) {
        self.rescue
            .mass_and_density(self.payload.mass_kg, &self.environment.ambient)
    }
}

impl Landing {
    /// A landing section for `d`'s payload and bags ([`Landing::for_bags`]): a start for
    /// editing, not data.
    pub fn for_design(d: &Design) -> Self {
        Self::for_bags(d.payload.mass_kg, &d.bags)
    }
}

/// Ambient air and gravity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Environment {
    /// Ambient pressure and temperature. Default ISA at sea level (101 325 Pa, 288.15 K).
    pub ambient: Ambient,
    /// Gravitational acceleration `g` (m/s²). Default 9.806 65.
    pub gravity_mps2: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            ambient: Ambient::default(),
            gravity_mps2: STANDARD_GRAVITY,
        }
    }
}

/// Integrator and end-of-stroke settings (after rapier's `IntegrationParameters`: every field
/// says its unit and default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Relative error tolerance of the Dormand–Prince 5(4) integrator (–). Absolute tolerances
    /// are this times each state's natural scale (initial height, impact speed, gas mass,
    /// impact energy). Default 1e-7.
    pub rtol: f64,
    /// Hard cap on accepted integrator steps; reaching it is an error. Default 100 000.
    pub max_steps: usize,
    /// Simulated-time limit (s); reaching it ends the run with `end_reason = TimeLimit`.
    /// Default 5.
    pub max_time_s: f64,
    /// Bottom-out height (m): the stroke ends when the payload reaches it. Default 0.
    pub bottom_out_height_m: f64,
    /// Run on past the first stop to measure rebound (the largest upward speed). The stroke's
    /// end values stay those of the first stop. Default false.
    pub run_past_stop: bool,
    /// Trace spacing (s): `None` records each integrator step (and every event); a value adds
    /// points interpolated by the dense output at that spacing, for smooth plots. Default `None`.
    pub output_interval_s: Option<f64>,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-7,
            max_steps: 100_000,
            max_time_s: 5.0,
            bottom_out_height_m: 0.0,
            run_past_stop: false,
            output_interval_s: None,
        }
    }
}

/// Pass/fail limits, each optional (docs/model.md, 'End-of-stroke criteria' says how the paper's list is read).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Criteria {
    /// Largest allowed peak deceleration `n_max` (g). Default 15 (section 1.10).
    pub max_g: Option<f64>,
    /// Largest allowed end-of-stroke speed `|v_end|` (m/s). Default 2 (note 7: `|v| < 2`).
    pub max_end_speed_mps: Option<f64>,
    /// Largest allowed end-of-stroke height `s_end` (m). Default 0.1 (section 1.12).
    pub max_end_height_m: Option<f64>,
    /// Largest allowed rebound (upward) speed after the stop (m/s); needs `run_past_stop`.
    /// Default `None`.
    pub max_rebound_speed_mps: Option<f64>,
    /// Lowest allowed `n_min` (g); printed by the paper as −1.5 g but it cannot bind in a
    /// pressure-only model (note 7). Default `None`.
    pub min_g: Option<f64>,
    /// The g level for "time above limit" (g). Default 15.
    pub g_threshold: f64,
    /// Longest allowed time above `g_threshold` (s), e.g. 0.04 for the paper's 15 g / 0.04 s
    /// (Pesman & Eiband 1956). Default `None`.
    pub max_time_above_threshold_s: Option<f64>,
    /// Largest allowed Dynamic Response Index (–), checked by `crew::append_dri_check`;
    /// 18 is the usual limit (MIL-S-9479; see `crew`). Default `None`: the paper's criteria
    /// do not include it, so it is opt-in (the DRI is always reported).
    pub max_dri: Option<f64>,
    /// Largest allowed pitch from level during the landing (degrees); rigid-body designs only.
    /// Default `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_pitch_deg: Option<f64>,
    /// Largest allowed roll from level during the landing (degrees); rigid-body designs only.
    /// Default `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_roll_deg: Option<f64>,
    /// Largest allowed peak acceleration at any crew seat along the seat's spine axis (g);
    /// rigid-body designs only. Default `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_seat_g: Option<f64>,
    /// Let an airframe point touch the ground without failing; rigid-body designs only.
    /// Default false: a strike fails.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_strike: bool,
    /// Let the body tip over without failing; rigid-body designs only. Default false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_tip_over: bool,
}

impl Default for Criteria {
    fn default() -> Self {
        Self {
            max_g: Some(15.0),
            max_end_speed_mps: Some(2.0),
            max_end_height_m: Some(0.1),
            max_rebound_speed_mps: None,
            min_g: None,
            g_threshold: 15.0,
            max_time_above_threshold_s: None,
            max_dri: None,
            max_pitch_deg: None,
            max_roll_deg: None,
            max_seat_g: None,
            allow_strike: false,
            allow_tip_over: false,
        }
    }
}

impl Design {
    /// Initial payload height `h0` (m): the tallest bag's inflated height.
    pub fn initial_height(&self) -> f64 {
        self.bags
            .iter()
            .map(|b| b.shape.initial_height())
            .fold(0.0, f64::max)
    }

    /// Impact speed `v1` (m/s, positive downward).
    pub fn impact_speed(&self) -> f64 {
        self.impact.speed(self.environment.gravity_mps2)
    }

    /// Total inflated volume of all bags (m³).
    pub fn total_volume(&self) -> f64 {
        self.bags.iter().map(|b| b.shape.initial_volume()).sum()
    }

    /// Total fabric area of all bags (m²).
    pub fn total_fabric_area(&self) -> f64 {
        self.bags.iter().map(|b| b.shape.fabric_area()).sum()
    }
}
