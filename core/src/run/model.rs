//! The payload-on-airbags system as an ODE (paper section 1.1, with NOTES.md's corrections).
//!
//! State vector, SI units. The first `2 + n_bags` states feed back into the motion (the
//! "core" a stiff solver linearises); the rest are quadratures that only accumulate:
//! - `y[0] = h`, payload height above the ground (m);
//! - `y[1] = v`, payload vertical velocity (m/s, up positive; negative while falling);
//! - per bag `i`: `y[2+i] = m_i`, gas mass (kg);
//! - `y[2+n_bags] = W`, work done by the bags on the payload so far, `W = −∫F·v dt` (J);
//! - per bag `i`: `y[3+n_bags+i] = H_i`, enthalpy vented so far, `∫c_p·T·ṁ dt` (J);
//! - per vent `j` (all bags, in order): `y[3+2·n_bags+j]`, mass vented through it (kg).
//!
//! Equations: `dh/dt = v`; `m·dv/dt = Σ_i (p_i − p_atm)·dV_i/dh − m·g` (virtual-work force,
//! NOTES.md note 3); `dm_i/dt = −Σ ṁ_j` over the bag's open vents (orifice law, module
//! [`crate::physics::orifice`]); `p_i = K_i·(m_i/V_i(h))^γ` (isentrope, [`crate::physics::gas`]).
//! Which vents have burst open is discrete state held here, changed by the simulation's events.

use crate::document::design::Design;
use crate::physics::gas::Isentrope;
use crate::physics::orifice::{FlowRegime, Orifice};
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use crate::solver::integrator::OdeSystem;

/// Index of the height in the state vector.
pub const H: usize = 0;
/// Index of the velocity in the state vector.
pub const V: usize = 1;

/// One bag, compiled for fast evaluation.
#[derive(Clone, Debug)]
pub struct BagModel {
    /// Bag name.
    pub name: String,
    /// Shape.
    pub shape: Shape,
    /// Inflated height `h0_i` (m): the bag touches the payload for `h ≤ h0_i`.
    pub h0: f64,
    /// Inflated volume (m³).
    pub v0: f64,
    /// Initial gas mass (kg).
    pub m0: f64,
    /// The gas isentrope.
    pub gas: Isentrope,
    /// Orifice constants for this gas.
    pub orifice: Orifice,
    /// The vents.
    pub vents: Vec<Vent>,
    /// Global index of this bag's first vent.
    pub first_vent: usize,
    /// `c_p/R = γ/(γ − 1)` (–).
    pub cp_over_r: f64,
    /// `(p_atm/K)^(1/γ)` (kg/m³): on the isentrope `(p_atm/p)^(1/γ)` is this over `ρ`.
    pub root_coeff: f64,
}

/// Per-vent values at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VentPoint {
    /// Open area (m²).
    pub area_m2: f64,
    /// Mass flow out (kg/s).
    pub mass_flow_kgps: f64,
    /// Flow regime.
    pub regime: FlowRegime,
    /// Pressure ratio the discharge model saw, `p_atm/p` (–).
    pub ratio: f64,
    /// True when the discharge model was used outside its valid range.
    pub cd_out_of_range: bool,
}

/// Per-bag values at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BagPoint {
    /// Gauge pressure `p − p_atm` (Pa).
    pub gauge_pa: f64,
    /// Volume (m³).
    pub volume_m3: f64,
    /// `dV/dh` (m²).
    pub dvdh_m2: f64,
    /// Gas mass (kg).
    pub mass_kg: f64,
    /// Gas temperature (K).
    pub temperature_k: f64,
    /// Total mass flow out (kg/s).
    pub mass_flow_kgps: f64,
}

/// The compiled system: constants, bags and the discrete vent state.
#[derive(Clone, Debug)]
pub struct Model {
    /// Payload mass `m` (kg).
    pub mass: f64,
    /// Gravity `g` (m/s²).
    pub g: f64,
    /// Ambient pressure (Pa).
    pub p_atm: f64,
    /// Ambient temperature (K).
    pub t_atm: f64,
    /// Payload height at touch-down (m).
    pub h0: f64,
    /// Impact speed (m/s, positive).
    pub v1: f64,
    /// The bags.
    pub bags: Vec<BagModel>,
    /// Whether each vent (global index) has burst open.
    pub open: Vec<bool>,
}

impl Model {
    /// Compiles a (validated) design.
    pub fn new(d: &Design) -> Self {
        let (p_atm, t_atm) = d.environment.ambient.conditions();
        let mut first_vent = 0;
        let bags: Vec<BagModel> = d
            .bags
            .iter()
            .map(|b| {
                let p0 = p_atm + b.gas.initial_gauge_pressure_pa;
                let t0 = b.gas.initial_temperature_k.unwrap_or(t_atm);
                let gas = Isentrope::through(b.gas.gamma, b.gas.gas_constant, p0, t0);
                let v0 = b.shape.initial_volume();
                let bm = BagModel {
                    name: b.name.clone(),
                    shape: b.shape.clone(),
                    h0: b.shape.initial_height(),
                    v0,
                    m0: p0 / (b.gas.gas_constant * t0) * v0,
                    gas,
                    orifice: Orifice::new(b.gas.gamma),
                    vents: b.vents.clone(),
                    first_vent,
                    cp_over_r: b.gas.gamma / (b.gas.gamma - 1.0),
                    root_coeff: (p_atm / gas.k).powf(1.0 / b.gas.gamma),
                };
                first_vent += b.vents.len();
                bm
            })
            .collect();
        Self {
            mass: d.payload.mass_kg,
            g: d.environment.gravity_mps2,
            p_atm,
            t_atm,
            h0: d.initial_height(),
            v1: d.impact_speed(),
            open: vec![false; first_vent],
            bags,
        }
    }

    /// Number of vents in all bags.
    pub fn vent_count(&self) -> usize {
        self.open.len()
    }

    /// Index of bag `i`'s gas mass in the state vector.
    pub fn mass_index(&self, i: usize) -> usize {
        2 + i
    }

    /// Index of the work integral `W` in the state vector.
    pub fn work_index(&self) -> usize {
        2 + self.bags.len()
    }

    /// Index of bag `i`'s vented enthalpy in the state vector.
    pub fn enthalpy_index(&self, i: usize) -> usize {
        3 + self.bags.len() + i
    }

    /// Index of vent `j`'s vented mass in the state vector.
    pub fn vent_mass_index(&self, j: usize) -> usize {
        3 + 2 * self.bags.len() + j
    }

    /// The state at touch-down.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.dim()];
        y[H] = self.h0;
        y[V] = -self.v1;
        for (i, b) in self.bags.iter().enumerate() {
            y[self.mass_index(i)] = b.m0;
        }
        y
    }

    /// Natural scale of each state, for absolute tolerances: `h0`, `v1`, `½·m·v1² + m·g·h0`,
    /// and each bag's initial gas mass and internal energy.
    pub fn state_scales(&self) -> Vec<f64> {
        let e0 = 0.5 * self.mass * self.v1 * self.v1 + self.mass * self.g * self.h0;
        let mut s = vec![0.0; self.dim()];
        s[H] = self.h0;
        s[V] = self.v1.max(1e-3);
        s[self.work_index()] = e0.max(1e-9);
        for (i, b) in self.bags.iter().enumerate() {
            s[self.mass_index(i)] = b.m0.max(1e-12);
            s[self.enthalpy_index(i)] = (b.gas.cp() * self.t_atm * b.m0).max(1e-9);
            for j in 0..b.vents.len() {
                s[self.vent_mass_index(b.first_vent + j)] = b.m0.max(1e-12);
            }
        }
        s
    }

    /// Bag `i`'s state at payload height `h` with gas mass `m`: pressure, volume and `dV/dh`.
    /// Above its inflated height the bag keeps its inflated volume and pushes nothing; its
    /// volume is floored at a millionth of the inflated one so the pressure stays finite.
    #[inline]
    pub fn bag_pressure(&self, i: usize, h: f64, m: f64) -> (f64, f64, f64, f64) {
        let b = &self.bags[i];
        let (vol, dvdh) = if h >= b.h0 {
            (b.v0, 0.0)
        } else {
            let s = b.shape.state(h);
            (s.volume_m3, s.dvdh_m2)
        };
        let vol = vol.max(1e-6 * b.v0);
        let rho = m.max(0.0) / vol;
        let p = b.gas.pressure(rho);
        (p, vol, dvdh, rho)
    }

    /// Gauge pressures of every bag into `out` and the payload acceleration in g (up
    /// positive), from the state alone (no vent flows needed).
    pub fn pressures_and_accel(&self, y: &[f64], out: &mut [f64]) -> f64 {
        let mut force = 0.0;
        for i in 0..self.bags.len() {
            let (p, _, dvdh, _) = self.bag_pressure(i, y[H], y[self.mass_index(i)]);
            out[i] = p - self.p_atm;
            force += (p - self.p_atm) * dvdh;
        }
        (force / self.mass - self.g) / self.g
    }

    /// Gauge pressure of bag `i` (Pa).
    pub fn gauge(&self, i: usize, y: &[f64]) -> f64 {
        self.bag_pressure(i, y[H], y[self.mass_index(i)]).0 - self.p_atm
    }

    /// Vent `j` of bag `i` at bag pressure `p` (Pa), given the bag's ideal mass flux per unit
    /// effective area and regime (from [`Orifice::mass_flux_rho`], shared by its vents).
    #[inline]
    fn vent_point(&self, i: usize, j: usize, p: f64, flux: (f64, FlowRegime)) -> VentPoint {
        let b = &self.bags[i];
        let vent = &b.vents[j];
        let ratio = self.p_atm / p.max(1e-300);
        let area = if self.open[b.first_vent + j] {
            vent.open_area(p - self.p_atm)
        } else {
            0.0
        };
        if area <= 0.0 {
            return VentPoint {
                area_m2: 0.0,
                mass_flow_kgps: 0.0,
                regime: FlowRegime::Closed,
                ratio,
                cd_out_of_range: false,
            };
        }
        let (flux, regime) = flux;
        let (cd, out) = if regime == FlowRegime::NoFlow {
            (0.0, false)
        } else {
            vent.discharge()
                .coefficient(ratio, b.orifice.critical_ratio)
        };
        VentPoint {
            area_m2: area,
            mass_flow_kgps: cd * area * flux,
            regime,
            ratio,
            cd_out_of_range: out,
        }
    }

    /// Everything about bag `i` at state `y`, calling `each_vent(j, point)` for its vents.
    pub fn observe_bag(
        &self,
        i: usize,
        y: &[f64],
        mut each_vent: impl FnMut(usize, VentPoint),
    ) -> BagPoint {
        let m = y[self.mass_index(i)];
        let (p, vol, dvdh, rho) = self.bag_pressure(i, y[H], m);
        let flux = self.flux(i, p, rho);
        let mut flow = 0.0;
        for j in 0..self.bags[i].vents.len() {
            let vp = self.vent_point(i, j, p, flux);
            flow += vp.mass_flow_kgps;
            each_vent(j, vp);
        }
        BagPoint {
            gauge_pa: p - self.p_atm,
            volume_m3: vol,
            dvdh_m2: dvdh,
            mass_kg: m,
            temperature_k: self.bags[i].gas.temperature(p, rho),
            mass_flow_kgps: flow,
        }
    }

    /// Ideal mass flux per unit effective area out of bag `i` at `(p, ρ)`, with
    /// `(p_atm/p)^(1/γ)` taken from the isentrope (no transcendental).
    #[inline]
    fn flux(&self, i: usize, p: f64, rho: f64) -> (f64, FlowRegime) {
        let b = &self.bags[i];
        let q = if rho > 0.0 { b.root_coeff / rho } else { 1.0 };
        b.orifice.mass_flux_q(p, rho, self.p_atm, q)
    }

    /// Payload acceleration (m/s², up positive) at state `y`.
    pub fn acceleration(&self, y: &[f64]) -> f64 {
        let mut force = 0.0;
        for i in 0..self.bags.len() {
            let (p, _, dvdh, _) = self.bag_pressure(i, y[H], y[self.mass_index(i)]);
            force += (p - self.p_atm) * dvdh;
        }
        force / self.mass - self.g
    }
}

impl OdeSystem for Model {
    fn dim(&self) -> usize {
        3 + 2 * self.bags.len() + self.open.len()
    }

    fn stiff_dim(&self) -> usize {
        2 + self.bags.len()
    }

    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let (h, v) = (y[H], y[V]);
        let mut force = 0.0;
        for (i, b) in self.bags.iter().enumerate() {
            let m = y[self.mass_index(i)];
            let (p, _, dvdh, rho) = self.bag_pressure(i, h, m);
            force += (p - self.p_atm) * dvdh;
            let mut out = 0.0;
            let flux = self.flux(i, p, rho);
            for j in 0..b.vents.len() {
                let mdot = self.vent_point(i, j, p, flux).mass_flow_kgps;
                dy[self.vent_mass_index(b.first_vent + j)] = mdot;
                out += mdot;
            }
            dy[self.mass_index(i)] = -out;
            // c_p·T = γ/(γ − 1)·p/ρ.
            dy[self.enthalpy_index(i)] = if rho > 0.0 {
                b.cp_over_r * (p / rho) * out
            } else {
                0.0
            };
        }
        dy[H] = v;
        dy[V] = force / self.mass - self.g;
        dy[self.work_index()] = -force * v;
    }
}
