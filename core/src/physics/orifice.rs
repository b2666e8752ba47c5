//! Compressible flow of the bag gas through a vent orifice into the atmosphere.
//!
//! Standard isentropic nozzle relations (e.g. Anderson, *Modern Compressible Flow*, §5.4),
//! the corrected forms of the paper's Eqs. (3)–(5) given in NOTES.md notes 1–2:
//! - critical ratio `r* = (2/(γ+1))^(γ/(γ−1))` (0.528 for air, not the printed 0.582);
//! - unchoked, `r = p_atm/p > r*`:
//!   `ṁ = c_D·A·p·sqrt( 2γ/((γ−1)·R·T) · (r^(2/γ) − r^((γ+1)/γ)) )`;
//! - choked, `r ≤ r*`: `ṁ = c_D·A·p·sqrt(γ/(R·T)) · (2/(γ+1))^((γ+1)/(2(γ−1)))`.
//!
//! `p` and `T` are the bag's (upstream stagnation) absolute pressure (Pa) and temperature (K),
//! `A` the open area (m²), `ṁ` in kg/s. There is no flow when `p ≤ p_atm` (no inflow: the
//! paper's model, section 1.3).

use serde::{Deserialize, Serialize};

/// Which branch of the orifice equation a vent is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FlowRegime {
    /// The vent is shut (not yet burst, or a lid at or below `p_A-min`).
    Closed,
    /// Open, but the bag is at or below ambient pressure: no flow.
    NoFlow,
    /// Open and unchoked: `p_atm/p > r*`.
    Subsonic,
    /// Open and choked: `p_atm/p ≤ r*`.
    Choked,
}

impl FlowRegime {
    /// A number for traces and CSV: 0 closed, 1 no flow, 2 subsonic, 3 choked.
    pub fn code(self) -> u8 {
        match self {
            FlowRegime::Closed => 0,
            FlowRegime::NoFlow => 1,
            FlowRegime::Subsonic => 2,
            FlowRegime::Choked => 3,
        }
    }
}

/// Constants of the orifice equation for one `γ`, computed once per bag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orifice {
    /// `γ` (–).
    pub gamma: f64,
    /// Critical pressure ratio `r* = (2/(γ+1))^(γ/(γ−1))` (–).
    pub critical_ratio: f64,
    /// `1/γ`.
    inv_gamma: f64,
    /// `2γ/(γ−1)`.
    subsonic_factor: f64,
    /// `sqrt(γ)·(2/(γ+1))^((γ+1)/(2(γ−1)))`.
    choked_factor: f64,
}

impl Orifice {
    /// The orifice constants for ratio of specific heats `γ`.
    pub fn new(gamma: f64) -> Self {
        Self {
            gamma,
            critical_ratio: critical_ratio(gamma),
            inv_gamma: 1.0 / gamma,
            subsonic_factor: 2.0 * gamma / (gamma - 1.0),
            choked_factor: gamma.sqrt()
                * (2.0 / (gamma + 1.0)).powf((gamma + 1.0) / (2.0 * (gamma - 1.0))),
        }
    }

    /// Ideal mass flux per unit effective area, `ṁ/(c_D·A)` (kg/(s·m²)), and the regime, for
    /// bag pressure `p` (Pa), bag temperature `t` (K), gas constant `r_gas` (J/(kg·K)) and
    /// ambient pressure `p_atm` (Pa). Returns `(0, NoFlow)` when `p ≤ p_atm`.
    #[inline]
    pub fn mass_flux(&self, p: f64, t: f64, r_gas: f64, p_atm: f64) -> (f64, FlowRegime) {
        self.mass_flux_rho(p, p / (r_gas * t), p_atm)
    }

    /// [`Self::mass_flux`] from the bag pressure `p` (Pa) and density `ρ` (kg/m³), using
    /// `p/sqrt(R·T) = sqrt(p·ρ)` and, with `q = r^(1/γ)`,
    /// `r^(2/γ) − r^((γ+1)/γ) = q² − r·q`: one `ln` and one `exp`.
    #[inline]
    pub fn mass_flux_rho(&self, p: f64, rho: f64, p_atm: f64) -> (f64, FlowRegime) {
        let q = if p > p_atm {
            (self.inv_gamma * (p_atm / p).ln()).exp()
        } else {
            1.0
        };
        self.mass_flux_q(p, rho, p_atm, q)
    }

    /// [`Self::mass_flux_rho`] given `q = (p_atm/p)^(1/γ)`. On an isentrope `p = K·ρ^γ`,
    /// `q = (p_atm/K)^(1/γ)/ρ`, so the caller can supply it without a transcendental.
    #[inline]
    pub fn mass_flux_q(&self, p: f64, rho: f64, p_atm: f64, q: f64) -> (f64, FlowRegime) {
        if p <= p_atm || rho <= 0.0 || !p.is_finite() {
            return (0.0, FlowRegime::NoFlow);
        }
        let r = p_atm / p;
        let p_rho = p * rho;
        if r > self.critical_ratio {
            let bracket = q * q - r * q;
            (
                (self.subsonic_factor * p_rho * bracket.max(0.0)).sqrt(),
                FlowRegime::Subsonic,
            )
        } else {
            (self.choked_factor * p_rho.sqrt(), FlowRegime::Choked)
        }
    }
}

/// Critical pressure ratio `r* = (2/(γ+1))^(γ/(γ−1))` (–); 0.5283 for `γ = 1.4`.
pub fn critical_ratio(gamma: f64) -> f64 {
    (2.0 / (gamma + 1.0)).powf(gamma / (gamma - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_ratio_for_air_is_0_528() {
        assert!((critical_ratio(1.4) - 0.528_28).abs() < 1e-5);
    }

    #[test]
    fn flow_is_continuous_at_the_critical_ratio() {
        let o = Orifice::new(1.4);
        let p_atm = 101_325.0;
        let p_star = p_atm / o.critical_ratio;
        let (below, r1) = o.mass_flux(p_star * (1.0 - 1e-9), 300.0, 287.05, p_atm);
        let (above, r2) = o.mass_flux(p_star * (1.0 + 1e-9), 300.0, 287.05, p_atm);
        assert_eq!(r1, FlowRegime::Subsonic);
        assert_eq!(r2, FlowRegime::Choked);
        assert!((below - above).abs() / above < 1e-7, "{below} vs {above}");
    }

    #[test]
    fn both_branches_against_hand_computed_values() {
        let o = Orifice::new(1.4);
        // Choked: p = 300 kPa, T = 300 K, R = 287.05.
        // sqrt(1.4)·(2/2.4)^3 = 1.183216·0.578704 = 0.684731; /sqrt(86115) = 293.4535
        // → 300000·0.684731/293.4535 = 700.00 kg/(s·m²).
        let (f, reg) = o.mass_flux(300_000.0, 300.0, 287.05, 101_325.0);
        assert_eq!(reg, FlowRegime::Choked);
        assert!((f - 700.0).abs() < 0.1, "{f}");
        // Subsonic: p = 110 kPa, T = 290 K, r = 0.921136.
        // r^(2/1.4) = 0.889271, r^(2.4/1.4) = 0.868642, bracket 0.0206287;
        // 7/(287.05·290)·0.0206287 = 1.734656e-6, sqrt = 1.317063e-3 → ·110000 = 144.877.
        let (f, reg) = o.mass_flux(110_000.0, 290.0, 287.05, 101_325.0);
        assert_eq!(reg, FlowRegime::Subsonic);
        assert!((f - 144.877).abs() < 0.01, "{f}");
        assert_eq!(
            o.mass_flux(100_000.0, 290.0, 287.05, 101_325.0).1,
            FlowRegime::NoFlow
        );
    }
}
