//! The design's `rescue` section: the rescue parachute, the flight state at activation, the
//! survivable impact speeds and the integration settings of the activation-height envelope,
//! with their defaults (the TL Stream's; sources in `sizing::envelope`) and
//! validation. `sizing::envelope` computes the envelope from them.

use crate::document::problem::{Checker, Problem, fmt_value};
use crate::physics::atmosphere::Ambient;
use crate::physics::parachute::{Canopy, descent_speed};
use serde::{Deserialize, Serialize};

/// Largest number of integration steps of one trajectory.
pub const MAX_STEPS: usize = 1_000_000;

/// Rescue-parachute data, saved in the design file as `rescue: (...)`. Omitted fields take the
/// defaults below, which are the TL Stream's (see the module docs for their sources).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rescue {
    /// Where the numbers come from. Default empty.
    pub description: String,
    /// Mass under the canopy `m` (kg). Default `None`: the payload mass.
    pub mass_kg: Option<f64>,
    /// The canopy. Default: [`Canopy::default`].
    pub canopy: Canopy,
    /// The flight state when the handle is pulled, and the extraction. Default:
    /// [`Activation::default`].
    pub activation: Activation,
    /// Airframe drag area `(C_D·S)_ac` (m²), on the air-relative velocity at every phase.
    /// Default 0.5 (assumed: `C_D0` ≈ 0.04 on ≈ 12 m² of wing).
    pub aircraft_drag_area_m2: f64,
    /// Air density `ρ` (kg/m³). Default `None`: the design's ambient air (1.225 at ISA sea
    /// level).
    pub air_density_kg_m3: Option<f64>,
    /// Without the airbag the impact is survivable at up to `(1 + margin)·v_d` (–): the canopy
    /// counts as stabilised within this fraction of its descent speed. Default 0.05.
    pub stabilised_margin: f64,
    /// Survivable vertical impact speed without the airbag (m/s). Default `None`:
    /// `(1 + stabilised_margin)·v_d`.
    pub survivable_speed_without_airbag_mps: Option<f64>,
    /// Survivable vertical impact speed with the airbag (m/s). Default `None`: the design's
    /// impact speed `v1` (12 m/s for the TL Stream, section 1.10).
    pub survivable_speed_with_airbag_mps: Option<f64>,
    /// When the airbag is full after activation. Default [`AirbagReady::Budget`].
    pub airbag_ready: AirbagReady,
    /// Integration step (s). Default 0.005 (the fastest time scale, `v_d/g`, is 0.7 s).
    pub time_step_s: f64,
    /// Largest activation height searched (m). Default 300.
    pub max_height_m: f64,
}

impl Default for Rescue {
    fn default() -> Self {
        Self {
            description: String::new(),
            mass_kg: None,
            canopy: Canopy::default(),
            activation: Activation::default(),
            aircraft_drag_area_m2: 0.5,
            air_density_kg_m3: None,
            stabilised_margin: 0.05,
            survivable_speed_without_airbag_mps: None,
            survivable_speed_with_airbag_mps: None,
            airbag_ready: AirbagReady::Budget,
            time_step_s: 0.005,
            max_height_m: 300.0,
        }
    }
}

/// The flight state when the handle is pulled, and the extraction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Activation {
    /// Airspeed at activation `V0` (m/s). Default 18.06 (65 km/h, the speed of the opening-time
    /// test of German UL rescue systems; the TL Stream flies slowly before an emergency
    /// landing).
    pub airspeed_mps: f64,
    /// Flight-path angle `γ0` (degrees, positive up): 0 level flight, −90 a vertical dive.
    /// Default 0.
    pub flight_path_angle_deg: f64,
    /// Time from the handle to line stretch `t_ls` (s): rocket ignition and extraction.
    /// Default 1.15, fitted so that the TL Stream without the airbag needs 110 m (Figure 1b);
    /// the result is insensitive to it (1.0 s gives 109.1 m).
    pub extraction_time_s: f64,
}

impl Default for Activation {
    fn default() -> Self {
        Self {
            airspeed_mps: 65.0 / 3.6,
            flight_path_angle_deg: 0.0,
            extraction_time_s: 1.15,
        }
    }
}

/// When the airbag is ready after activation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AirbagReady {
    /// The weight budget's longest bag fill time (Eq. 9), counted from activation (section
    /// 1.15: one handle fires both).
    Budget,
    /// A given time after activation.
    Fixed {
        /// Time from activation until every bag is full (s).
        time_s: f64,
    },
    /// Not considered: the airbag is taken as full at any impact.
    Ignored,
}

impl Rescue {
    /// The mass under the canopy `m` (kg) and the air density `ρ` (kg/m³): the section's own
    /// values where set, else the payload mass `payload_mass_kg` and the design's `ambient`
    /// air.
    pub fn mass_and_density(&self, payload_mass_kg: f64, ambient: &Ambient) -> (f64, f64) {
        (
            self.mass_kg.unwrap_or(payload_mass_kg),
            self.air_density_kg_m3
                .unwrap_or_else(|| ambient.density_kg_m3()),
        )
    }
}

/// Checks a design's `rescue` section `r` and appends every problem with its field path
/// (`rescue.…`); the design's payload mass, ambient air and gravity set the fall it checks.
/// [`crate::document::design::Design::validate`] calls it.
pub fn validate_rescue(
    r: &Rescue,
    payload_mass_kg: f64,
    ambient: &Ambient,
    gravity_mps2: f64,
    out: &mut Vec<Problem>,
) {
    let mut ck = Checker(std::mem::take(out));
    if let Some(m) = r.mass_kg {
        ck.positive_max("rescue.mass_kg", m, 1e6, "kg");
    }
    let c = &r.canopy;
    ck.positive_max(
        "rescue.canopy.nominal_area_m2",
        c.nominal_area_m2,
        1e5,
        "m²",
    );
    ck.positive_max(
        "rescue.canopy.drag_coefficient",
        c.drag_coefficient,
        3.0,
        "",
    );
    ck.positive_max("rescue.canopy.fill_constant", c.fill_constant, 100.0, "");
    ck.range(
        "rescue.canopy.growth_exponent",
        c.growth_exponent,
        0.1,
        10.0,
        "",
    );
    ck.range(
        "rescue.canopy.initial_drag_area_fraction",
        c.initial_drag_area_fraction,
        0.0,
        1.0,
        "",
    );
    let a = &r.activation;
    ck.range(
        "rescue.activation.airspeed_mps",
        a.airspeed_mps,
        0.0,
        1000.0,
        "m/s",
    );
    ck.range(
        "rescue.activation.flight_path_angle_deg",
        a.flight_path_angle_deg,
        -90.0,
        90.0,
        "degrees",
    );
    ck.range(
        "rescue.activation.extraction_time_s",
        a.extraction_time_s,
        0.0,
        60.0,
        "s",
    );
    ck.range(
        "rescue.aircraft_drag_area_m2",
        r.aircraft_drag_area_m2,
        0.0,
        1e4,
        "m²",
    );
    if let Some(rho) = r.air_density_kg_m3 {
        ck.positive_max("rescue.air_density_kg_m3", rho, 100.0, "kg/m³");
    }
    if r.survivable_speed_without_airbag_mps.is_none() {
        ck.positive_max("rescue.stabilised_margin", r.stabilised_margin, 10.0, "");
    } else {
        ck.range(
            "rescue.stabilised_margin",
            r.stabilised_margin,
            0.0,
            10.0,
            "",
        );
    }
    for (path, v) in [
        (
            "rescue.survivable_speed_without_airbag_mps",
            r.survivable_speed_without_airbag_mps,
        ),
        (
            "rescue.survivable_speed_with_airbag_mps",
            r.survivable_speed_with_airbag_mps,
        ),
    ] {
        if let Some(v) = v {
            ck.positive_max(path, v, 1000.0, "m/s");
        }
    }
    if let AirbagReady::Fixed { time_s } = r.airbag_ready {
        ck.range("rescue.airbag_ready.time_s", time_s, 0.0, 3600.0, "s");
    }
    ck.range("rescue.time_step_s", r.time_step_s, 1e-5, 0.1, "s");
    // The fall takes about max_height/v_d after the opening: keep it under the step cap.
    let (m, rho) = r.mass_and_density(payload_mass_kg, ambient);
    let v_d = descent_speed(
        m,
        gravity_mps2,
        rho,
        r.canopy.drag_area_m2(),
        r.aircraft_drag_area_m2,
    );
    let steps = (r.max_height_m / v_d + 30.0) / r.time_step_s;
    if steps.is_finite() && steps > MAX_STEPS as f64 {
        ck.push("rescue.time_step_s",
            format!(
                "would need about {} steps to fall {} m (at most {MAX_STEPS}): use a larger step or a smaller max_height_m",
                fmt_value(steps.round()),
                fmt_value(r.max_height_m)
            ),
        );
    }
    ck.positive_max("rescue.max_height_m", r.max_height_m, 1e4, "m");
    *out = ck.0;
}
