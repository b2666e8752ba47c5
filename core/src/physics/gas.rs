//! The gas in a bag: an ideal gas whose remaining mass follows the isentrope `p/ρ^γ = const`.
//!
//! Source: the paper, section 1.3 (ideal gas, isentropic process), with the standard forms of
//! docs/model.md. Outflow through a vent carries the enthalpy of the bag gas, so the gas
//! left behind expands or compresses isentropically; this is exactly the adiabatic energy
//! balance `dU = −p·dV − c_p·T·ṁ·dt` (checked in the tests of `simulation`).
//!
//! The isentrope needs the gas only to leave. Gas flowing in would break it: outside air
//! entering at its own stagnation enthalpy `c_p·T_atm` mixes with gas of another entropy
//! (irreversibly), and the mixture's `p/ρ^γ` is no longer the bag's `K`; a bag that took air in
//! would need its internal energy as a state of its own. None does: a fabric bag cannot be
//! below ambient pressure (it goes slack instead, [`crate::physics::fabric::slack_state`]), so
//! nothing ever pushes air in through its vents, and `K` stays each bag's constant.

use crate::physics::atmosphere::AIR_GAS_CONSTANT;
use serde::{Deserialize, Serialize};

/// Gas properties and initial state of one bag.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Gas {
    /// Ratio of specific heats `γ` (–). Default 1.4 (air).
    pub gamma: f64,
    /// Specific gas constant `R` (J/(kg·K)). Default 287.05 (dry air, ISO 2533).
    pub gas_constant: f64,
    /// Gauge pressure at impact `p0 − p_atm` (Pa). Default 0: the paper's rig equalises to
    /// ambient before the drop (section 1.7). The bag holds the gas that fills its inflated
    /// volume at `p0`; below ambient (a negative value) that gas cannot hold the fabric out,
    /// and the bag starts slack, at ambient pressure in a smaller volume
    /// ([`crate::physics::fabric::slack_state`]).
    pub initial_gauge_pressure_pa: f64,
    /// Gas temperature at impact (K). Default `None`: the ambient temperature.
    pub initial_temperature_k: Option<f64>,
}

impl Default for Gas {
    fn default() -> Self {
        Self {
            gamma: 1.4,
            gas_constant: AIR_GAS_CONSTANT,
            initial_gauge_pressure_pa: 0.0,
            initial_temperature_k: None,
        }
    }
}

/// The isentrope of one bag's gas: `p = K·ρ^γ`, fixed by the initial state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isentrope {
    /// `γ` (–).
    pub gamma: f64,
    /// `R` (J/(kg·K)).
    pub gas_constant: f64,
    /// `K = p0/ρ0^γ` (Pa·(m³/kg)^γ).
    pub k: f64,
}

impl Isentrope {
    /// The isentrope through `(p0 Pa, T0 K)`; `ρ0 = p0/(R·T0)` (ideal gas).
    pub fn through(gamma: f64, gas_constant: f64, p0: f64, t0: f64) -> Self {
        let rho0 = p0 / (gas_constant * t0);
        Self {
            gamma,
            gas_constant,
            k: p0 / rho0.powf(gamma),
        }
    }

    /// Absolute pressure (Pa) at density `ρ` (kg/m³): `p = K·ρ^γ`, evaluated as
    /// `K·exp(γ·ln ρ)` (a third of the cost of `powf` here, same accuracy to a few ulp).
    #[inline]
    pub fn pressure(&self, rho: f64) -> f64 {
        if rho <= 0.0 {
            0.0
        } else {
            self.k * (self.gamma * rho.ln()).exp()
        }
    }

    /// Density (kg/m³) at pressure `p` (Pa): `ρ = (p/K)^(1/γ)`; at the ambient pressure, the
    /// density of a slack bag's gas ([`crate::physics::fabric::slack_state`]).
    pub fn density_at(&self, p: f64) -> f64 {
        (p / self.k).powf(1.0 / self.gamma)
    }

    /// Temperature (K) at pressure `p` (Pa) and density `ρ`: `T = p/(ρ·R)`.
    #[inline]
    pub fn temperature(&self, p: f64, rho: f64) -> f64 {
        if rho <= 0.0 {
            0.0
        } else {
            p / (rho * self.gas_constant)
        }
    }

    /// Specific heat at constant pressure `c_p = γ·R/(γ − 1)` (J/(kg·K)).
    pub fn cp(&self) -> f64 {
        self.gamma * self.gas_constant / (self.gamma - 1.0)
    }

    /// Internal energy `U = p·V/(γ − 1)` (J) of gas at pressure `p` (Pa) in volume `V` (m³).
    pub fn internal_energy(&self, p: f64, v: f64) -> f64 {
        p * v / (self.gamma - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isentrope_passes_through_its_initial_state() {
        let s = Isentrope::through(1.4, 287.05, 101_325.0, 288.15);
        let rho0 = 101_325.0 / (287.05 * 288.15);
        assert!((s.pressure(rho0) - 101_325.0).abs() < 1e-6);
        assert!((s.temperature(101_325.0, rho0) - 288.15).abs() < 1e-9);
        // Halving the volume: p rises by 2^γ.
        assert!((s.pressure(2.0 * rho0) / 101_325.0 - 2f64.powf(1.4)).abs() < 1e-12);
        assert!((s.cp() - 1004.675).abs() < 1e-3);
        assert!((s.density_at(101_325.0) - rho0).abs() < 1e-15);
        assert!((s.density_at(2f64.powf(1.4) * 101_325.0) - 2.0 * rho0).abs() < 1e-14);
    }
}
