//! Discharge coefficient `c_D` models for vent orifices (paper sections 1.5 and 2.1).

use serde::{Deserialize, Serialize};

/// Thin-plate `c_D` against `r = p_down/p_up`, read approximately (±0.02) off Perry (1949),
/// *Critical flow through sharp-edged orifices*, Trans. ASME 71(7), Fig. of `c_D` vs pressure
/// ratio: the incompressible value ≈ 0.60 at `r → 1`, rising as the jet's vena contracta
/// widens towards ≈ 0.85 at low `r`. Linear interpolation between the points.
pub const PERRY_THIN_PLATE: [(f64, f64); 11] = [
    (0.0, 0.855),
    (0.1, 0.845),
    (0.2, 0.83),
    (0.3, 0.81),
    (0.4, 0.785),
    (0.5, 0.755),
    (0.6, 0.725),
    (0.7, 0.695),
    (0.8, 0.665),
    (0.9, 0.632),
    (1.0, 0.600),
];

/// Lower end of the paper's Eq. (10) fit in `p_kr/p_u` (–), section 2.1.
pub const EQ10_MIN_RATIO: f64 = 0.91;
/// Upper end of the paper's Eq. (10) fit in `p_kr/p_u` (–), section 2.1.
pub const EQ10_MAX_RATIO: f64 = 0.98;

/// How a vent's discharge coefficient is found.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum DischargeModel {
    /// A constant `c_D` (–).
    Constant(f64),
    /// `c_D = 0.9 − 0.3·p_atm/p` (Browning 1963, RAE), `p` absolute bag pressure.
    Browning,
    /// Thin sharp-edged plate, `c_D(r)` from [`PERRY_THIN_PLATE`] (Perry 1949). Default.
    #[default]
    PerryThinPlate,
    /// The paper's Eq. (10), a cubic in `x = p_kr/p_u` from CFD of a 20 mm plywood wall:
    /// `c_D = 27.87888·x³ − 79.69357·x² + 75.60716·x − 23.18063`, valid for
    /// `0.91 ≤ x ≤ 0.98` only; outside, `x` is held to that range and the run warns.
    /// `p_kr` is the throat pressure: `p_atm` unchoked, `r*·p` choked.
    PaperEq10,
}

impl DischargeModel {
    /// The model names, for menus.
    pub const NAMES: [&'static str; 4] = [
        "Constant",
        "Browning 1963",
        "Perry 1949 thin plate",
        "Paper Eq. (10), 20 mm wall",
    ];

    /// This model's index in [`Self::NAMES`].
    pub fn index(&self) -> usize {
        match self {
            DischargeModel::Constant(_) => 0,
            DischargeModel::Browning => 1,
            DischargeModel::PerryThinPlate => 2,
            DischargeModel::PaperEq10 => 3,
        }
    }

    /// `c_D` (–) for pressure ratio `r = p_atm/p` (–) at critical ratio `r_crit`.
    /// The flag is true when the model was used outside its valid range (Eq. 10 only).
    #[inline]
    pub fn coefficient(&self, r: f64, r_crit: f64) -> (f64, bool) {
        match *self {
            DischargeModel::Constant(c) => (c, false),
            DischargeModel::Browning => (0.9 - 0.3 * r.clamp(0.0, 1.0), false),
            DischargeModel::PerryThinPlate => (perry(r), false),
            DischargeModel::PaperEq10 => {
                let x = r.max(r_crit);
                let out = !(EQ10_MIN_RATIO..=EQ10_MAX_RATIO).contains(&x);
                (eq10(x.clamp(EQ10_MIN_RATIO, EQ10_MAX_RATIO)), out)
            }
        }
    }
}

/// The paper's Eq. (10): `c_D(x) = 27.87888·x³ − 79.69357·x² + 75.60716·x − 23.18063` (–).
pub fn eq10(x: f64) -> f64 {
    ((27.87888 * x - 79.69357) * x + 75.60716) * x - 23.18063
}

/// Perry (1949) thin-plate `c_D` at `r = p_down/p_up`, interpolated in [`PERRY_THIN_PLATE`].
pub fn perry(r: f64) -> f64 {
    let r = r.clamp(0.0, 1.0);
    let t = &PERRY_THIN_PLATE;
    let i = ((r * 10.0) as usize).min(t.len() - 2);
    let (x0, y0) = t[i];
    let (x1, y1) = t[i + 1];
    y0 + (y1 - y0) * (r - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq10_values_in_its_range() {
        assert!((eq10(0.91) - 0.63636).abs() < 1e-5, "{}", eq10(0.91));
        assert!((eq10(0.98) - 0.61606).abs() < 1e-5, "{}", eq10(0.98));
        let m = DischargeModel::PaperEq10;
        assert!(!m.coefficient(0.95, 0.528).1);
        let (c, out) = m.coefficient(0.5, 0.528);
        assert!(out);
        assert_eq!(c, eq10(0.91));
    }

    #[test]
    fn browning_and_perry_limits() {
        assert!((DischargeModel::Browning.coefficient(1.0, 0.5).0 - 0.6).abs() < 1e-12);
        assert!((DischargeModel::Browning.coefficient(0.0, 0.5).0 - 0.9).abs() < 1e-12);
        assert!((perry(1.0) - 0.6).abs() < 1e-12);
        assert!((perry(0.55) - 0.74).abs() < 1e-12);
        assert!(perry(0.0) > perry(0.5));
    }
}
