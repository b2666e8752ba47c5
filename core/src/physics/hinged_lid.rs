//! A hinged lid with inertia: the paper's variable vent (section 1.4) as a flap on a torsion
//! spring, with the dynamics the static map of [`crate::physics::vent::Vent::Variable`] leaves
//! out.
//!
//! The flap is a rigid rectangular plate of area `A` (m², the orifice it covers), length `L`
//! (m) from the hinge to its free edge and width `b = A/L`, hinged along one edge. Its angle
//! `θ` (rad) from the seat obeys
//!
//! `I·θ̈ = (p − p_atm)·A·L/2 − M₀ − k·θ − c·θ̇`, `0 ≤ θ ≤ θ_max`,
//!
//! - `I = m·L²/3` (kg·m²), a uniform plate of mass `m` about its edge;
//! - `(p − p_atm)·A·L/2` (N·m), the gauge pressure on the flap's area acting at its centroid,
//!   half-way from the hinge. The full bag pressure is taken at every angle (assumption: once
//!   the flap lifts, the flow through the gap lowers the pressure on the flap's underside and
//!   the jet adds a momentum force; neither is modelled, and the first dominates near the seat);
//! - `M₀ = p_crack·A·L/2` (N·m), the spring's preload, set by the crack pressure `p_crack`
//!   at which the flap starts to lift;
//! - `k` (N·m/rad), the torsion spring; `c = 2·ζ·√(k·I)` (N·m·s/rad), viscous damping given as
//!   a fraction `ζ` of critical (hinge friction and the air the flap pushes);
//! - the seat (`θ = 0`) and the opening limit (`θ = θ_max`) are stops: the flap arrives with
//!   `θ̇ → −e·θ̇` (coefficient of restitution `e`, 0 = dead stop) and stays on a stop while the
//!   net moment presses it there.
//!
//! Gravity on the flap and the gas the flap's motion displaces are neglected (the flap's
//! weight moment `m·g·L/2` is folded into the preload if it matters; the swept volume is
//! `A·L·θ/2`, a fraction of a per cent of a bag's).
//!
//! Open area, two laws:
//! - **curtain** (default): the gap between flap and seat, the free edge's `b × 2L·sin(θ/2)`
//!   plus the two side triangles `½·L²·sin θ` each, capped at the orifice: `A_open(θ) =
//!   min(A, 2·b·L·sin(θ/2) + L²·sin θ)` (the usual flapper-valve curtain area);
//! - **proportional**: `A_open = A·min(θ/θ_full, 1)`, the law today's variable vent implies.
//!   With it, a flap of vanishing inertia, `p_crack = p_A-min` and `k = (p_A-max − p_A-min)·A·L/(2·θ_full)`
//!   is exactly the variable vent: quasi-statically `θ = (p − p_A-min)·A·L/(2k)`.

use serde::{Deserialize, Serialize};

/// How the flap's opening angle becomes an open area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum LidAreaLaw {
    /// The curtain area between flap and seat, capped at the orifice (module doc).
    #[default]
    Curtain,
    /// Area in proportion to the angle, full at `full_open_deg` (the static variable vent's
    /// implied law).
    Proportional {
        /// Angle at which the orifice is fully open (degrees).
        full_open_deg: f64,
    },
}

/// Where the flap is: on its seat, swinging, or against its opening limit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LidMode {
    /// On the seat (`θ = 0`, `θ̇ = 0`): shut. Also before its membrane bursts.
    #[default]
    Seated,
    /// Between the stops: `θ` and `θ̇` follow the equation of motion.
    Free,
    /// Against the opening limit (`θ = θ_max`, `θ̇ = 0`).
    AtLimit,
}

/// A flap's constants, compiled from the document (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flap {
    /// Orifice (and flap) area `A` (m²).
    pub area: f64,
    /// Hinge-to-free-edge length `L` (m).
    pub length: f64,
    /// Width along the hinge `b = A/L` (m).
    pub width: f64,
    /// Moment of inertia about the hinge `I = m·L²/3` (kg·m²).
    pub inertia: f64,
    /// Moment per pascal of gauge pressure, `A·L/2` (m³).
    pub arm: f64,
    /// Spring preload `M₀ = p_crack·A·L/2` (N·m).
    pub preload: f64,
    /// Torsion stiffness `k` (N·m/rad).
    pub stiffness: f64,
    /// Viscous damping `c = 2ζ√(kI)` (N·m·s/rad).
    pub damping: f64,
    /// Opening limit `θ_max` (rad).
    pub max_angle: f64,
    /// Coefficient of restitution at the stops (–).
    pub restitution: f64,
    /// The open-area law.
    pub law: LidAreaLaw,
}

impl Flap {
    /// Compiles a flap. Angles in degrees as in the document; `damping_ratio` is `ζ`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        area_m2: f64,
        length_m: f64,
        mass_kg: f64,
        stiffness_nm_per_rad: f64,
        crack_pressure_pa: f64,
        damping_ratio: f64,
        max_angle_deg: f64,
        restitution: f64,
        law: LidAreaLaw,
    ) -> Self {
        let inertia = mass_kg * length_m * length_m / 3.0;
        let arm = area_m2 * length_m / 2.0;
        Self {
            area: area_m2,
            length: length_m,
            width: area_m2 / length_m,
            inertia,
            arm,
            preload: crack_pressure_pa * arm,
            stiffness: stiffness_nm_per_rad,
            damping: 2.0 * damping_ratio * (stiffness_nm_per_rad * inertia).sqrt(),
            max_angle: max_angle_deg.to_radians(),
            restitution,
            law,
        }
    }

    /// Net moment opening the flap (N·m) at gauge pressure `p_gauge` (Pa), angle `θ` (rad)
    /// and rate `ω` (rad/s): `p_g·A·L/2 − M₀ − k·θ − c·ω`.
    #[inline]
    pub fn moment(&self, p_gauge: f64, theta: f64, omega: f64) -> f64 {
        p_gauge * self.arm - self.preload - self.stiffness * theta - self.damping * omega
    }

    /// Angular acceleration `θ̈` (rad/s²) of the free flap: the moment over `I`.
    #[inline]
    pub fn angular_accel(&self, p_gauge: f64, theta: f64, omega: f64) -> f64 {
        self.moment(p_gauge, theta, omega) / self.inertia
    }

    /// The gauge pressure (Pa) that just holds the flap at angle `θ`: `(M₀ + k·θ)/(A·L/2)`.
    pub fn holding_pressure(&self, theta: f64) -> f64 {
        (self.preload + self.stiffness * theta) / self.arm
    }

    /// The quasi-static angle (rad) at gauge pressure `p_gauge`: the spring's balance, between
    /// the stops.
    pub fn equilibrium_angle(&self, p_gauge: f64) -> f64 {
        ((p_gauge * self.arm - self.preload) / self.stiffness).clamp(0.0, self.max_angle)
    }

    /// Open area (m²) at angle `θ` (rad), `θ` clamped to the stops (module doc's laws).
    #[inline]
    pub fn open_area(&self, theta: f64) -> f64 {
        let th = theta.clamp(0.0, self.max_angle);
        match self.law {
            LidAreaLaw::Curtain => {
                let l = self.length;
                let curtain = 2.0 * self.width * l * (0.5 * th).sin() + l * l * th.sin();
                curtain.min(self.area)
            }
            LidAreaLaw::Proportional { full_open_deg } => {
                self.area * (th / full_open_deg.to_radians()).min(1.0)
            }
        }
    }

    /// The angle (rad) at which the orifice is fully uncovered, or `θ_max` if it never is.
    pub fn full_open_angle(&self) -> f64 {
        match self.law {
            LidAreaLaw::Proportional { full_open_deg } => {
                full_open_deg.to_radians().min(self.max_angle)
            }
            LidAreaLaw::Curtain => {
                if self.open_area(self.max_angle) < self.area {
                    return self.max_angle;
                }
                // The curtain grows monotonically up to its cap (θ ≤ 90°, or where it reaches
                // the cap before): bisect for the first angle at the cap.
                let (mut lo, mut hi) = (0.0, self.max_angle.min(std::f64::consts::FRAC_PI_2));
                if self.open_area(hi) < self.area {
                    hi = self.max_angle;
                }
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if self.open_area(mid) < self.area {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                hi
            }
        }
    }

    /// The static variable vent this flap becomes when its inertia vanishes, as `(p_A-min,
    /// p_A-max)` gauge (Pa): the crack pressure, and the pressure that holds the flap at its
    /// full-open angle. Exact for the proportional law; for the curtain law the area between
    /// them is not linear in the pressure.
    pub fn equivalent_pressures(&self) -> (f64, f64) {
        (
            self.holding_pressure(0.0),
            self.holding_pressure(self.full_open_angle()),
        )
    }

    /// Undamped natural frequency of the flap on its spring, `√(k/I)/2π` (Hz).
    pub fn natural_frequency_hz(&self) -> f64 {
        (self.stiffness / self.inertia).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// The torsion stiffness (N·m/rad) that makes a flap of area `A` and length `L` fully open
    /// at `p_A-max` when it cracks at `p_A-min`, full open at `θ_full` (rad):
    /// `k = (p_A-max − p_A-min)·A·L/(2·θ_full)`.
    pub fn matching_stiffness(
        area_m2: f64,
        length_m: f64,
        min_pressure_pa: f64,
        max_pressure_pa: f64,
        full_open_rad: f64,
    ) -> f64 {
        (max_pressure_pa - min_pressure_pa) * area_m2 * length_m / (2.0 * full_open_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(law: LidAreaLaw) -> Flap {
        // A 0.1 m² square flap, 0.5 kg, 100 N·m/rad, cracking at 8 kPa.
        Flap::new(0.1, 0.1f64.sqrt(), 0.5, 100.0, 8000.0, 0.2, 60.0, 0.0, law)
    }

    #[test]
    fn moments_balance_at_the_holding_pressure() {
        let f = square(LidAreaLaw::Curtain);
        for th in [0.0, 0.1, 0.5] {
            let p = f.holding_pressure(th);
            assert!(f.moment(p, th, 0.0).abs() < 1e-12 * p * f.arm);
            assert!((f.equilibrium_angle(p) - th).abs() < 1e-12);
        }
        assert_eq!(f.equilibrium_angle(0.0), 0.0);
        assert_eq!(f.equilibrium_angle(1e9), f.max_angle);
        // I = m·L²/3, c = 2ζ√(kI).
        assert!((f.inertia - 0.5 * 0.1 / 3.0).abs() < 1e-15);
        assert!((f.damping - 0.4 * (100.0 * f.inertia).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn curtain_area_grows_to_the_orifice() {
        let f = square(LidAreaLaw::Curtain);
        assert_eq!(f.open_area(0.0), 0.0);
        assert_eq!(f.open_area(-0.1), 0.0);
        // Small angles: (b + L)·L·θ = 2·A·θ for a square flap.
        let th = 1e-4;
        assert!((f.open_area(th) / (2.0 * f.area * th) - 1.0).abs() < 1e-6);
        let full = f.full_open_angle();
        // A square flap uncovers its orifice where 2·sin(θ/2) + sin θ = 1: θ ≈ 29.45°.
        assert!((2.0 * (full / 2.0).sin() + full.sin() - 1.0).abs() < 1e-12);
        assert!(
            (full.to_degrees() - 29.45).abs() < 0.01,
            "{}",
            full.to_degrees()
        );
        assert_eq!(f.open_area(full + 0.1), f.area);
        let mut last = 0.0;
        for k in 1..=100 {
            let a = f.open_area(full * k as f64 / 100.0);
            assert!(a >= last);
            last = a;
        }
    }

    #[test]
    fn proportional_flap_is_the_variable_vent_quasi_statically() {
        let (p_min, p_max, area, l, full) = (8000.0, 10200.0, 0.124, 0.35, 30f64.to_radians());
        let k = Flap::matching_stiffness(area, l, p_min, p_max, full);
        let f = Flap::new(
            area,
            l,
            1e-3,
            k,
            p_min,
            1.0,
            30.0,
            0.0,
            LidAreaLaw::Proportional {
                full_open_deg: 30.0,
            },
        );
        let vent = crate::physics::vent::Vent::variable("lid", area, 12e3, p_min, p_max);
        for p in [0.0, 7000.0, 8000.0, 8800.0, 9100.0, 10200.0, 12000.0] {
            let a = f.open_area(f.equilibrium_angle(p));
            assert!((a - vent.open_area(p)).abs() < 1e-14, "{p}: {a}");
        }
        let (lo, hi) = f.equivalent_pressures();
        assert!((lo - p_min).abs() < 1e-9 && (hi - p_max).abs() < 1e-9);
    }
}
