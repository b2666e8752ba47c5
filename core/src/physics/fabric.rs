//! Fabric compliance: a bag whose volume grows with its gauge pressure.
//!
//! The paper's model treats the fabric as inextensible; its section 1.7 (after Do 2011) names
//! that as the model's largest simplification. Here the fabric is a thin linear-elastic
//! membrane of membrane stiffness `E·t` (N/m: Young's modulus times thickness; fabric data
//! sheets give it as the slope of the load–strain curve per unit width) and Poisson's ratio
//! `ν`, stretched by the gauge pressure like a thin closed cylinder of radius `r`:
//! hoop strain `ε_θ = p·r·(1 − ν/2)/(E·t)`, axial strain `ε_z = p·r·(1/2 − ν)/(E·t)`
//! (Roark's Formulas for Stress and Strain, thin-walled cylinder with closed ends), so the
//! volume grows by `ΔV/V = 2ε_θ + ε_z = p·r·(5/2 − 2ν)/(E·t) = p/K`, with the bag's bulk
//! stiffness `K = E·t/(r·(5/2 − 2ν))` (Pa).
//!
//! The bag's volume is then `V = V_geom(h) + C·max(p − p_atm, 0)` with the compliance
//! `C = V₀/K` (m³/Pa) taken at the inflated volume `V₀` (the stretch is small: a few per cent),
//! and the fabric does not take compression: below ambient the bag goes slack
//! ([`slack_state`]), compliant or not.
//! The force on the payload stays `(p − p_atm)·dV_geom/dh` (the stretch is the membrane's own
//! equilibrium, not the payload's), and the fabric stores `½·C·(p − p_atm)²` of strain
//! energy, which the energy books count. With `E·t → ∞` the bag is today's bag exactly.

use serde::{Deserialize, Serialize};

/// The state of gas of mass `m` (kg) in a bag whose envelope it would fill below ambient
/// pressure, with `rho_ambient` the density of the bag's gas on its isentrope at the ambient
/// pressure `p_atm` (kg/m³, `(p_atm/K)^(1/γ)`, module [`crate::physics::gas`]): `(p, V, ρ)` =
/// `(p_atm, m/ρ_a, ρ_a)` (Pa, m³, kg/m³).
///
/// Fabric carries tension, not compression, and holds no vacuum: where the envelope `V(h)`
/// of the volume law is larger than the gas fills at ambient pressure, the outside air
/// presses the fabric in (it folds and wrinkles; the envelope's top and bottom stay where
/// the body and the ground put them) until the gas is at ambient pressure. The bag is then
/// slack: its gauge pressure is 0, so it pushes nothing (`(p − p_atm)·∂V/∂q = 0`) and its
/// vents carry nothing (no pressure difference across them: nothing draws the outside air
/// in), and its gas keeps its isentrope. It takes up load again once the envelope has been
/// pressed down to `m/ρ_a`. The paper's model has no slack state: its bags are rigid
/// envelopes, at whatever pressure.
#[inline]
pub fn slack_state(m: f64, rho_ambient: f64, p_atm: f64) -> (f64, f64, f64) {
    (p_atm, m / rho_ambient, rho_ambient)
}

/// A compliant fabric (module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fabric {
    /// `E·t`, the fabric's membrane stiffness (N/m). No default.
    pub membrane_stiffness_n_per_m: f64,
    /// `ν`, Poisson's ratio of the fabric (–). Default 0.3 (an assumption: woven fabrics range
    /// widely with the weave and the bias angle).
    #[serde(default = "default_poisson")]
    pub poisson: f64,
    /// `r`, the membrane radius of curvature (m). Default the shape's radius (semicylinder
    /// `r`, cylinders `d/2`, box and pillow half their height); a table bag needs it given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
}

fn default_poisson() -> f64 {
    0.3
}

impl Fabric {
    /// The bag's bulk stiffness `K = E·t/(r·(5/2 − 2ν))` (Pa) at membrane radius `r` (m).
    pub fn bulk_stiffness(&self, radius_m: f64) -> f64 {
        self.membrane_stiffness_n_per_m / (radius_m * (2.5 - 2.0 * self.poisson))
    }

    /// The compliance `C = V₀/K` (m³/Pa) of a bag of inflated volume `v0` (m³) and membrane
    /// radius `r` (m).
    pub fn compliance(&self, v0: f64, radius_m: f64) -> f64 {
        v0 / self.bulk_stiffness(radius_m)
    }
}

/// The pressure `p` (Pa) of gas of mass `m` (kg) in a bag of geometric volume `vg` (m³) and
/// compliance `c` (m³/Pa), on the isentrope `p = isentrope(ρ)` of exponent `γ`: the root of
/// `f(p) = p − isentrope(m/(vg + c·(p − p_atm)))` between `p_atm` and the rigid bag's
/// pressure `p_rigid > p_atm` (`f` is negative at the one and positive at the other, and
/// increasing between), by Newton's method kept inside the bracket (a bisection step when an
/// iterate would leave it), to 1e-15 relative or 100 iterations. Returns `(p, volume)`.
pub fn compliant_pressure(
    vg: f64,
    m: f64,
    c: f64,
    p_atm: f64,
    gamma: f64,
    p_rigid: f64,
    isentrope: impl Fn(f64) -> f64,
) -> (f64, f64) {
    let (mut lo, mut hi) = (p_atm, p_rigid);
    let mut p = p_rigid;
    for _ in 0..100 {
        let vol = vg + c * (p - p_atm);
        let p_iso = isentrope(m / vol);
        let f = p - p_iso;
        if f > 0.0 {
            hi = p;
        } else {
            lo = p;
        }
        let df = 1.0 + gamma * p_iso * c / vol;
        let mut next = p - f / df;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - p).abs() <= 1e-15 * p || hi - lo <= 1e-15 * hi;
        p = next;
        if done {
            break;
        }
    }
    (p, vg + c * (p - p_atm))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slack bag holds its gas at ambient pressure on the gas's isentrope.
    #[test]
    fn a_slack_bag_holds_its_gas_at_ambient_pressure() {
        let (p_atm, gamma) = (101_325.0, 1.4);
        // Gas filled to 120 kPa, 300 K, then vented to 0.9 kg.
        let k = 120e3 / (120e3f64 / (287.05 * 300.0)).powf(gamma);
        let rho_a = (p_atm / k).powf(1.0 / gamma);
        let (p, v, rho) = slack_state(0.9, rho_a, p_atm);
        assert_eq!(p, p_atm);
        assert!((k * rho.powf(gamma) - p_atm).abs() < 1e-9 * p_atm);
        assert!((v * rho - 0.9).abs() < 1e-15);
        // Colder than at the fill: T = T0·(p_atm/p0)^((γ−1)/γ).
        let t = p / (rho * 287.05);
        assert!((t - 300.0 * (p_atm / 120e3).powf(0.4 / 1.4)).abs() < 1e-9);
    }

    #[test]
    fn bulk_stiffness_is_the_thin_cylinders() {
        let f = Fabric {
            membrane_stiffness_n_per_m: 100e3,
            poisson: 0.25,
            radius_m: None,
        };
        // ΔV/V = p·r·(5/2 − 2ν)/(E·t): 1 kPa on r = 0.5 m gives 1000·0.5·2/1e5 = 1 %.
        let k = f.bulk_stiffness(0.5);
        assert!((1000.0 / k - 0.01).abs() < 1e-15);
        assert!((f.compliance(2.0, 0.5) - 2.0 / k).abs() < 1e-18);
    }

    #[test]
    fn the_pressure_solves_the_isentrope_in_the_stretched_volume() {
        let (p_atm, k, gamma) = (101_325.0, 101_325.0 / 1.225f64.powf(1.4), 1.4);
        let (vg, m): (f64, f64) = (0.8, 1.225);
        let rigid = k * (m / vg).powf(gamma);
        for c in [0.0, 1e-7, 1e-6, 1e-5] {
            let iso = |rho: f64| k * rho.powf(gamma);
            let (p, vol) = compliant_pressure(vg, m, c, p_atm, gamma, rigid, iso);
            assert!((p - k * (m / vol).powf(gamma)).abs() < 1e-9 * p);
            assert!((vol - (vg + c * (p - p_atm))).abs() < 1e-15);
            assert!(p <= rigid && p > p_atm);
        }
        let iso = |rho: f64| k * rho.powf(gamma);
        let (p, _) = compliant_pressure(vg, m, 0.0, p_atm, gamma, rigid, iso);
        assert!((p - rigid).abs() <= 1e-15 * rigid);
        // A bag so soft that it doubles its volume at a few kPa: still the root.
        let (p, vol) =
            compliant_pressure(1e-3, m, 1e-3, p_atm, gamma, k * (m / 1e-3).powf(gamma), iso);
        assert!((p - k * (m / vol).powf(gamma)).abs() < 1e-9 * p, "{p}");
    }
}
