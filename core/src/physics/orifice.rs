//! Compressible flow of gas through an orifice: from a bag into the atmosphere, and in general
//! between any two sides, either way.
//!
//! Standard isentropic nozzle relations (e.g. Anderson, *Modern Compressible Flow*, §5.4),
//! the corrected forms of the paper's Eqs. (3)–(5) given in docs/model.md, 'Orifice flow':
//! - critical ratio `r* = (2/(γ+1))^(γ/(γ−1))` (0.528 for air, not the printed 0.582);
//! - unchoked, `r = p_d/p_u > r*`:
//!   `ṁ = c_D·A·p_u·sqrt( 2γ/((γ−1)·R·T_u) · (r^(2/γ) − r^((γ+1)/γ)) )`;
//! - choked, `r ≤ r*`: `ṁ = c_D·A·p_u·sqrt(γ/(R·T_u)) · (2/(γ+1))^((γ+1)/(2(γ−1)))`.
//!
//! `p_u` and `T_u` are the upstream side's stagnation (gas at rest) absolute pressure (Pa) and
//! temperature (K), `p_d` the downstream side's pressure (Pa), `A` the open area (m²), `ṁ` in
//! kg/s. Which side is upstream is the side of the higher stagnation pressure
//! ([`Orifice::flow`]): the law is the same both ways, with the upstream side's state, and the
//! flow carries the upstream side's stagnation enthalpy `c_p·T_u` ([`Orifice::enthalpy`]).
//! Equal pressures: no flow.
//!
//! A bag's vent is this orifice between the bag and the atmosphere. In the run's models the
//! bag's pressure never falls below ambient (a fabric bag goes slack instead, module
//! [`crate::physics::fabric`]), so the bag is always the upstream side and its vents only
//! ever let gas out; [`Orifice::mass_flux`] and its variants are that direction's law.

use serde::{Deserialize, Serialize};

/// Which branch of the orifice equation a vent is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FlowRegime {
    /// The vent is shut (not yet burst, or a lid at or below `p_A-min`).
    Closed,
    /// Open, but both sides are at the same pressure: no flow.
    NoFlow,
    /// Open and unchoked: `p_d/p_u > r*`.
    Subsonic,
    /// Open and choked: `p_d/p_u ≤ r*`.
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

/// The stagnation state of the gas on one side of an orifice (a bag, a chamber, the
/// atmosphere): the gas at rest there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stagnation {
    /// Absolute stagnation pressure `p₀` (Pa).
    pub pressure_pa: f64,
    /// Stagnation density `ρ₀` (kg/m³); `T₀ = p₀/(ρ₀·R)`.
    pub density_kg_m3: f64,
}

/// The ideal flow through an orifice between two sides `a` and `b` ([`Orifice::flow`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrificeFlow {
    /// Ideal mass flux per unit effective area, `ṁ/(c_D·A)` (kg/(s·m²)): positive from `a`
    /// to `b`, negative from `b` to `a`, zero at equal pressures.
    pub flux: f64,
    /// The branch of the law (choked or not), `NoFlow` at equal pressures.
    pub regime: FlowRegime,
    /// The lower pressure over the higher, `r = p_d/p_u` (–), in `(0, 1]`: what a `c_D` model
    /// reads; 1 at equal pressures.
    pub ratio: f64,
}

impl OrificeFlow {
    /// No flow (equal pressures, or an empty upstream side).
    const NONE: Self = Self {
        flux: 0.0,
        regime: FlowRegime::NoFlow,
        ratio: 1.0,
    };

    /// Whether side `a` is upstream (the flow runs from `a` to `b`).
    pub fn from_a(&self) -> bool {
        self.flux > 0.0
    }
}

impl Orifice {
    /// The ideal flow between sides `a` and `b` that both hold this orifice's gas (its `γ`):
    /// the module's law with the upstream side, the one of the higher stagnation pressure,
    /// and its sign (positive from `a` to `b`). Choked or not, either way; no flow at equal
    /// pressures or from an empty side. The flow carries the upstream side's stagnation
    /// enthalpy, [`Self::enthalpy`].
    #[inline]
    pub fn flow(&self, a: Stagnation, b: Stagnation) -> OrificeFlow {
        let (pa, pb) = (a.pressure_pa, b.pressure_pa);
        let q = if pa > pb {
            (self.inv_gamma * (pb / pa).ln()).exp()
        } else {
            1.0
        };
        self.flow_with(a, b, q)
    }

    /// [`Self::flow`] given `q_ab = (p_b/p_a)^(1/γ)`, the root the law needs when `a` is
    /// upstream (on a bag's isentrope it costs no transcendental, [`Self::mass_flux_q`]); when
    /// `b` is upstream the root is computed here. The same bits as [`Self::mass_flux_q`] for
    /// `a` upstream.
    #[inline]
    pub fn flow_with(&self, a: Stagnation, b: Stagnation, q_ab: f64) -> OrificeFlow {
        let (pa, pb) = (a.pressure_pa, b.pressure_pa);
        if pb > pa {
            return self.reverse_flow(a, b);
        }
        // `a` upstream, or no flow (equal pressures, or not a number): the one-way law.
        let (flux, regime) = self.mass_flux_q(pa, a.density_kg_m3, pb, q_ab);
        OrificeFlow {
            flux,
            regime,
            ratio: pb / pa,
        }
    }

    /// [`Self::flow_with`] when `b` is upstream, out of line (a bag's vents never take it).
    #[cold]
    #[inline(never)]
    fn reverse_flow(&self, a: Stagnation, b: Stagnation) -> OrificeFlow {
        let (pa, pb) = (a.pressure_pa, b.pressure_pa);
        let q = (self.inv_gamma * (pa / pb).ln()).exp();
        let (flux, regime) = self.mass_flux_q(pb, b.density_kg_m3, pa, q);
        if regime == FlowRegime::NoFlow {
            return OrificeFlow::NONE;
        }
        OrificeFlow {
            flux: -flux,
            regime,
            ratio: pa / pb,
        }
    }

    /// Stagnation enthalpy per unit mass of gas in the state `s` (J/kg):
    /// `c_p·T₀ = γ/(γ − 1)·p₀/ρ₀` (ideal gas, `c_p = γ·R/(γ − 1)`); 0 for an empty side. A
    /// flow `ṁ` carries `c_p·T₀·ṁ` of its upstream side (the energy equation of a control
    /// volume, e.g. Anderson §2.8).
    #[inline]
    pub fn enthalpy(&self, s: Stagnation) -> f64 {
        if s.density_kg_m3 > 0.0 {
            self.gamma / (self.gamma - 1.0) * (s.pressure_pa / s.density_kg_m3)
        } else {
            0.0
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

    fn side(p: f64, t: f64) -> Stagnation {
        Stagnation {
            pressure_pa: p,
            density_kg_m3: p / (287.05 * t),
        }
    }

    /// With `a` upstream the two-way law is the one-way law to the bit; swapped, its sign
    /// turns; equal pressures, or an empty upstream side, carry nothing.
    #[test]
    fn the_two_way_law_is_the_one_way_law_with_a_sign() {
        let o = Orifice::new(1.4);
        let atm = side(101_325.0, 288.15);
        for (p, t) in [(110_000.0, 290.0), (300_000.0, 300.0), (101_325.5, 288.0)] {
            let (f, reg) = o.mass_flux(p, t, 287.05, 101_325.0);
            let bag = side(p, t);
            let out = o.flow(bag, atm);
            assert_eq!(out.flux.to_bits(), f.to_bits(), "{p}");
            assert_eq!(out.regime, reg);
            assert!(out.from_a());
            assert_eq!(out.ratio, 101_325.0 / p);
            let back = o.flow(atm, bag);
            assert_eq!(back.flux.to_bits(), (-f).to_bits(), "{p}");
            assert_eq!((back.regime, back.ratio), (reg, out.ratio));
            // The isentrope's root supplied: the same bits.
            let q = (101_325.0f64 / p).powf(1.0 / 1.4);
            let with = o.flow_with(bag, atm, q);
            assert!((with.flux - f).abs() <= 1e-12 * f);
        }
        for (a, b) in [
            (atm, atm),
            (side(101_325.0, 350.0), atm),
            (
                Stagnation {
                    pressure_pa: 2e5,
                    density_kg_m3: 0.0,
                },
                atm,
            ),
        ] {
            let f = o.flow(a, b);
            assert_eq!((f.flux, f.regime), (0.0, FlowRegime::NoFlow));
            assert!(!f.from_a() && f.ratio <= 1.0);
        }
    }

    /// Flow from `b` into `a` takes `b`'s stagnation state: the hand-computed values of the
    /// one-way test with the sides swapped and the downstream side at another temperature
    /// (which the law does not see), both branches, and no jump through equal pressures.
    #[test]
    fn reverse_flow_takes_the_upstream_sides_state() {
        let o = Orifice::new(1.4);
        // Subsonic: b at 110 kPa, 290 K into a at 101 325 Pa (and 400 K): 144.877 kg/(s·m²).
        let f = o.flow(side(101_325.0, 400.0), side(110_000.0, 290.0));
        assert_eq!(f.regime, FlowRegime::Subsonic);
        assert!((f.flux + 144.877).abs() < 0.01, "{}", f.flux);
        assert!((f.ratio - 101_325.0 / 110_000.0).abs() < 1e-15);
        // Choked: b at 300 kPa, 300 K: 700.00 kg/(s·m²).
        let f = o.flow(side(101_325.0, 200.0), side(300_000.0, 300.0));
        assert_eq!(f.regime, FlowRegime::Choked);
        assert!((f.flux + 700.0).abs() < 0.1, "{}", f.flux);
        // Through equal pressures the flux passes 0 continuously, either way, as Bernoulli's
        // incompressible `√(2·ρ_u·Δp)`.
        let atm = side(101_325.0, 288.15);
        for dp in [1e-3, 1e-6] {
            let hi = side(101_325.0 + dp, 288.15);
            let up = o.flow(hi, atm).flux;
            let down = o.flow(side(101_325.0 - dp, 288.15), atm).flux;
            let bernoulli = |s: Stagnation| (2.0 * s.density_kg_m3 * dp).sqrt();
            assert!((up - bernoulli(hi)).abs() < 1e-4 * up, "{dp}: {up}");
            assert!((-down - bernoulli(atm)).abs() < 1e-4 * up, "{dp}: {down}");
        }
        // The enthalpy it carries is the upstream side's c_p·T.
        assert!((o.enthalpy(side(110_000.0, 290.0)) - 1004.675 * 290.0).abs() < 1e-6);
    }
}
