//! The physics of a round rescue parachute: nominal diameter, drag area, Knacke's filling time,
//! Pflanz's drag-area growth and the steady descent speed. `sizing::envelope` flies a
//! deployment with them; the design's `rescue` section holds a [`Canopy`].

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Lowest line-stretch airspeed used in `t_f = n·D0/v` (m/s): the law diverges at rest.
pub const MIN_LINE_STRETCH_SPEED_MPS: f64 = 1.0;

/// The rescue canopy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Canopy {
    /// What it is. Default "solid flat circular canopy (assumed)".
    pub name: String,
    /// Nominal area `S0` (m²), Knacke's reference area (vent and openings included).
    /// Default 245, which with `C_D0` = 0.8 gives a 7.0 m/s descent at 600 kg (assumed; enter
    /// the rescue system's data sheet).
    pub nominal_area_m2: f64,
    /// Drag coefficient on the nominal area `C_D0` (–). Default 0.8 (Knacke Table 5-1: flat
    /// circular 0.75–0.80).
    pub drag_coefficient: f64,
    /// Canopy fill constant `n` of `t_f = n·D0/v` (–). Default 8 (Knacke Table 5-6, solid flat
    /// circular, unreefed).
    pub fill_constant: f64,
    /// Drag-area growth exponent `j` during inflation (–). Default 2 (Pflanz's law for solid
    /// cloth, Knacke Figure 5-51).
    pub growth_exponent: f64,
    /// Drag area at line stretch as a fraction of the full canopy's `f0` (–). Default 0.
    pub initial_drag_area_fraction: f64,
}

impl Default for Canopy {
    fn default() -> Self {
        Self {
            name: "solid flat circular canopy (assumed)".into(),
            nominal_area_m2: 245.0,
            drag_coefficient: 0.8,
            fill_constant: 8.0,
            growth_exponent: 2.0,
            initial_drag_area_fraction: 0.0,
        }
    }
}

impl Canopy {
    /// Nominal diameter `D0 = √(4·S0/π)` (m) (Knacke p. 5-2).
    pub fn nominal_diameter_m(&self) -> f64 {
        (4.0 * self.nominal_area_m2 / PI).sqrt()
    }

    /// Full drag area `C_D0·S0` (m²).
    pub fn drag_area_m2(&self) -> f64 {
        self.drag_coefficient * self.nominal_area_m2
    }

    /// Filling time `t_f = n·D0/v` (s) at line-stretch airspeed `v` (m/s) (paper Eq. 1; Knacke
    /// p. 5-43); `v` is floored at [`MIN_LINE_STRETCH_SPEED_MPS`].
    pub fn fill_time_s(&self, line_stretch_speed_mps: f64) -> f64 {
        self.fill_constant * self.nominal_diameter_m()
            / line_stretch_speed_mps.max(MIN_LINE_STRETCH_SPEED_MPS)
    }

    /// Fraction of the full drag area `τ` (s) after line stretch, filling time `t_f` (s):
    /// `f0 + (1 − f0)·min(1, τ/t_f)^j` (–) (Pflanz, Knacke Figure 5-51).
    pub fn open_fraction(&self, tau_s: f64, fill_time_s: f64) -> f64 {
        if tau_s < 0.0 {
            return 0.0;
        }
        let x = if fill_time_s > 0.0 {
            (tau_s / fill_time_s).min(1.0)
        } else {
            1.0
        };
        let f0 = self.initial_drag_area_fraction;
        f0 + (1.0 - f0) * x.powf(self.growth_exponent)
    }
}

/// Steady descent speed under the full canopy `v_d = √(2·m·g/(ρ·(C_D0·S0 + (C_D·S)_ac)))`
/// (m/s) (Knacke p. 5-128): `m` in kg, `g` in m/s², `rho` in kg/m³, drag areas in m².
pub fn descent_speed(
    m: f64,
    g: f64,
    rho: f64,
    canopy_drag_area_m2: f64,
    aircraft_drag_area_m2: f64,
) -> f64 {
    (2.0 * m * g / (rho * (canopy_drag_area_m2 + aircraft_drag_area_m2))).sqrt()
}

/// Horizontal pull of a canopy still inflated after touch-down (N, ground frame): the
/// quasi-steady drag of the wind relative to the riser attachment, `F = k·φ·|u|·u` with
/// `k = ½·ρ·C_D·S` (kg/m), `φ` the share of the drag area not yet collapsed (–) and
/// `u = w − v_p` the ground wind less the attachment's horizontal velocity (m/s) (the drag
/// equation, Knacke p. 5-1, with the canopy trailing in the relative wind on taut risers: its
/// own mass, the risers' stretch and its swing round the aircraft are left out).
pub fn canopy_pull(k: f64, phi: f64, u: nalgebra::Vector2<f64>) -> nalgebra::Vector2<f64> {
    u * (k * phi * u.norm())
}
