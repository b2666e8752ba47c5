//! Ambient conditions: the International Standard Atmosphere (ISO 2533:1975) troposphere.

use serde::{Deserialize, Serialize};

/// Sea-level standard pressure `p0` (Pa), ISO 2533.
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;
/// Sea-level standard temperature `T0` (K), ISO 2533.
pub const SEA_LEVEL_TEMPERATURE_K: f64 = 288.15;
/// Tropospheric temperature lapse rate `L` (K/m), ISO 2533.
pub const LAPSE_RATE_K_PER_M: f64 = 0.0065;
/// Standard gravity `g0` (m/s²), CGPM 1901.
pub const STANDARD_GRAVITY: f64 = 9.806_65;
/// Specific gas constant of dry air `R` (J/(kg·K)), ISO 2533.
pub const AIR_GAS_CONSTANT: f64 = 287.052_87;
/// Upper limit of the troposphere formula (m).
pub const TROPOPAUSE_M: f64 = 11_000.0;

/// Where the ambient pressure and temperature come from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Ambient {
    /// The ISA troposphere at a geopotential altitude (m), −500 m to 11 000 m.
    Isa {
        /// Geopotential altitude above mean sea level (m). Default 0.
        altitude_m: f64,
    },
    /// Explicit ambient pressure (Pa) and temperature (K).
    Explicit {
        /// Ambient absolute pressure `p_atm` (Pa).
        pressure_pa: f64,
        /// Ambient temperature `T_atm` (K).
        temperature_k: f64,
    },
}

impl Default for Ambient {
    fn default() -> Self {
        Self::Isa { altitude_m: 0.0 }
    }
}

impl Ambient {
    /// Ambient `(pressure Pa, temperature K)`.
    ///
    /// ISA troposphere: `T = T0 − L·z`, `p = p0·(T/T0)^(g0/(R·L))` (ISO 2533).
    pub fn conditions(&self) -> (f64, f64) {
        match *self {
            Ambient::Isa { altitude_m } => isa(altitude_m),
            Ambient::Explicit {
                pressure_pa,
                temperature_k,
            } => (pressure_pa, temperature_k),
        }
    }

    /// Ambient air density `ρ = p/(R·T)` (kg/m³) (ideal gas, dry air, `R` =
    /// [`AIR_GAS_CONSTANT`]).
    pub fn density_kg_m3(&self) -> f64 {
        let (p, t) = self.conditions();
        p / (AIR_GAS_CONSTANT * t)
    }
}

/// ISA troposphere `(pressure Pa, temperature K)` at geopotential altitude `z` (m).
pub fn isa(z: f64) -> (f64, f64) {
    let t = SEA_LEVEL_TEMPERATURE_K - LAPSE_RATE_K_PER_M * z;
    let exponent = STANDARD_GRAVITY / (AIR_GAS_CONSTANT * LAPSE_RATE_K_PER_M);
    (
        SEA_LEVEL_PRESSURE_PA * (t / SEA_LEVEL_TEMPERATURE_K).powf(exponent),
        t,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isa_reference_values() {
        // ISO 2533 table: 1000 m → 89 874.6 Pa, 281.65 K; 5000 m → 54 019.9 Pa, 255.65 K.
        let (p, t) = isa(1000.0);
        assert!((p - 89_874.6).abs() < 2.0, "{p}");
        assert!((t - 281.65).abs() < 1e-9);
        let (p, _) = isa(5000.0);
        assert!((p - 54_019.9).abs() < 5.0, "{p}");
        assert_eq!(isa(0.0), (SEA_LEVEL_PRESSURE_PA, SEA_LEVEL_TEMPERATURE_K));
    }
}
