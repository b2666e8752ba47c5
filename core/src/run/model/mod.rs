//! The payload-on-airbags system as an ODE (paper section 1.1, with the corrections of docs/model.md).
//!
//! State vector, SI units. The first `2 + n_bags` states feed back into the motion (the
//! "core" a stiff solver linearises); the rest are quadratures that only accumulate:
//! - `y[0] = h`, payload height above the ground (m);
//! - `y[1] = v`, payload vertical velocity (m/s, up positive; negative while falling);
//! - per bag `i`: `y[2+i] = m_i`, gas mass (kg);
//! - the rigid body's states, for a landing design (module `landing`);
//! - per hinged lid `l` (all bags, in vent order): its angle `θ_l` (rad) and rate `θ̇_l`
//!   (rad/s) (module [`crate::physics::hinged_lid`]);
//! - `y[2+n_bags] = W`, work done by the bags on the payload so far, `W = −∫F·v dt` (J);
//! - per bag `i`: `y[3+n_bags+i] = H_i`, enthalpy vented so far, `∫c_p·T·ṁ dt` (J);
//! - per vent `j` (all bags, in order): `y[3+2·n_bags+j]`, mass vented through it (kg).
//!
//! Equations: `dh/dt = v`; `m·dv/dt = Σ_i (p_i − p_atm)·dV_i/dh − m·g` (virtual-work force,
//! docs/model.md, 'Shape laws'); `dm_i/dt = −Σ ṁ_j` over the bag's open vents (orifice law between the bag
//! and the atmosphere, module [`crate::physics::orifice`]); `p_i = K_i·(m_i/V_i(h))^γ`
//! (isentrope, [`crate::physics::gas`]) while that is at least ambient, else the bag is slack:
//! `p_i = p_atm` in the gas's own volume `m_i/ρ_a,i`, no push and no vent flow
//! ([`crate::physics::fabric::slack_state`]). So no bag is ever below ambient, no outside air
//! enters, and each bag's `K_i` holds for the whole run (module [`crate::physics::gas`]).
//! Which vents have burst open, and whether each hinged lid sits on its seat, swings or rests
//! against its limit, is discrete state held here, changed by the simulation's events.

use crate::document::design::Design;
use crate::physics::discharge::DischargeModel;
use crate::physics::gas::Isentrope;
use crate::physics::hinged_lid::{Flap, LidMode};
use crate::physics::orifice::{FlowRegime, Orifice, Stagnation};
use crate::physics::shape::Shape;
use crate::physics::vent::Vent;
use crate::solver::integrator::OdeSystem;
use body::{BodyModel, Pose, with_bag_states};

pub mod body;
pub mod landing;

/// Index of the height in the state vector.
pub const H: usize = 0;
/// Index of the velocity in the state vector.
pub const V: usize = 1;

/// Fraction of the initial height treated as the ground (–). In the last hundredth of the
/// height a bag's volume vanishes and its gas law is singular (the vents cannot empty a bag of
/// zero volume), so the model goes no lower: the vertical stroke bottoms out there at the
/// latest (`run::simulation::bottom_out`), and a rigid-body strip below it lies flat
/// ([`body::BodyModel::h_flat`]).
pub const BOTTOM_MARGIN: f64 = 1e-2;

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
    /// The vents, compiled.
    pub vents: Vec<VentModel>,
    /// The vents' names, in order.
    pub vent_names: Vec<String>,
    /// Global index of this bag's first vent.
    pub first_vent: usize,
    /// `c_p/R = γ/(γ − 1)` (–).
    pub cp_over_r: f64,
    /// `ρ_a = (p_atm/K)^(1/γ)` (kg/m³): the gas's density at ambient pressure, a slack bag's
    /// ([`crate::physics::fabric::slack_state`]); on the isentrope `(p_atm/p)^(1/γ)` is this
    /// over `ρ`.
    pub root_coeff: f64,
    /// The volume law, compiled.
    pub kernel: Kernel,
    /// Smallest volume used for the pressure, a millionth of the inflated one (m³).
    pub v_floor: f64,
    /// Fabric compliance `C` (m³/Pa): the stretch adds `C·(p − p_atm)` to the volume
    /// (module [`crate::physics::fabric`]); 0 for the paper's inextensible bag.
    pub compliance: f64,
}

/// A bag's volume law `V(h)`, `dV/dh` with its constants precomputed, for `0 ≤ h < h0`; the
/// formulas are [`Shape::state`]'s (module [`crate::physics::shape`]), evaluated in the same
/// order so the results are the same to the last bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// Box and vertical cylinder: `V = B·h`, `dV/dh = B` (B in m²).
    Prism {
        /// Base area `B` (m²).
        base: f64,
    },
    /// Horizontal cylinder of diameter `d` and length `l`: `V = π·l·h·(2d − h)/4`,
    /// `dV/dh = π·l·(d − h)/2`.
    HorizontalCylinder {
        /// `π·l` (m).
        pi_l: f64,
        /// `d` (m).
        d: f64,
    },
    /// Constant-perimeter semicylinder of radius `r`, length `l`: `V = l·(r·h·k − h²)`,
    /// `dV/dh = l·(r·k − 2h)`, `k = 1 + π/2`.
    Semicylinder {
        /// `l` (m).
        l: f64,
        /// `r` (m).
        r: f64,
        /// `r·k` (m).
        rk: f64,
    },
    /// Pillow or table: [`Shape::state`] itself.
    General,
}

impl Kernel {
    /// The compiled form of `shape`.
    pub fn of(shape: &Shape) -> Self {
        match *shape {
            Shape::Box {
                length_m, width_m, ..
            } => Kernel::Prism {
                base: length_m * width_m,
            },
            Shape::VerticalCylinder { diameter_m, .. } => Kernel::Prism {
                base: std::f64::consts::PI * diameter_m * diameter_m / 4.0,
            },
            Shape::HorizontalCylinder {
                diameter_m,
                length_m,
            } => Kernel::HorizontalCylinder {
                pi_l: std::f64::consts::PI * length_m,
                d: diameter_m,
            },
            Shape::Semicylinder { radius_m, length_m } => Kernel::Semicylinder {
                l: length_m,
                r: radius_m,
                rk: radius_m * (1.0 + std::f64::consts::PI / 2.0),
            },
            Shape::Pillow { .. } | Shape::Table { .. } => Kernel::General,
        }
    }
}

/// One vent, compiled: the numbers of a [`Vent`] without its name.
#[derive(Clone, Debug, PartialEq)]
pub struct VentModel {
    /// Gauge pressure at which it first opens (Pa).
    pub open_pressure: f64,
    /// `A_fix`, or `A_Amax` for a lid (m²).
    pub max_area: f64,
    /// `(p_A-min, p_A-max)` gauge (Pa) for a variable lid; `None` for a fixed vent.
    pub lid: Option<(f64, f64)>,
    /// The discharge model.
    pub discharge: DischargeModel,
    /// A hinged lid's flap and the index of its angle in the state vector (its rate follows).
    pub flap: Option<(Flap, usize)>,
}

impl VentModel {
    /// The compiled form of `v`.
    pub fn of(v: &Vent) -> Self {
        Self {
            open_pressure: v.open_pressure(),
            max_area: v.max_area(),
            lid: v.lid_close_pressure().zip(v.lid_open_pressure()),
            discharge: v.discharge().clone(),
            flap: v.flap().map(|f| (f, 0)),
        }
    }

    /// Open area (m²) at gauge pressure `p_gauge` (Pa) and state `y` once burst:
    /// [`Vent::open_area`], or a hinged lid's area at its angle in `y`.
    #[inline]
    pub fn open_area(&self, p_gauge: f64, y: &[f64]) -> f64 {
        if let Some((flap, k)) = &self.flap {
            return flap.open_area(y[*k]);
        }
        match self.lid {
            None => self.max_area,
            Some((p_min, p_max)) => {
                if p_gauge <= p_min {
                    0.0
                } else if p_gauge >= p_max {
                    self.max_area
                } else {
                    self.max_area * (p_gauge - p_min) / (p_max - p_min)
                }
            }
        }
    }

    /// Gauge pressure (Pa) at which the vent first opens.
    pub fn open_pressure(&self) -> f64 {
        self.open_pressure
    }

    /// `p_A-min` of a lid (Pa); `None` if fixed.
    pub fn lid_close_pressure(&self) -> Option<f64> {
        self.lid.map(|l| l.0)
    }

    /// `p_A-max` of a lid (Pa); `None` if fixed.
    pub fn lid_open_pressure(&self) -> Option<f64> {
        self.lid.map(|l| l.1)
    }

    /// The discharge model.
    pub fn discharge(&self) -> &DischargeModel {
        &self.discharge
    }
}

impl BagModel {
    /// Volume (m³) and `dV/dh` (m²) at payload height `h` (m): the shape's law below the
    /// inflated height, the inflated volume and no push above it.
    #[inline(always)]
    pub fn volume(&self, h: f64) -> (f64, f64) {
        if h >= self.h0 {
            return (self.v0, 0.0);
        }
        let h = h.clamp(0.0, self.h0);
        match self.kernel {
            Kernel::Prism { base } => (base * h, base),
            Kernel::HorizontalCylinder { pi_l, d } => {
                (pi_l * h * (2.0 * d - h) / 4.0, pi_l * (d - h) / 2.0)
            }
            Kernel::Semicylinder { l, r, rk } => {
                let k = 1.0 + std::f64::consts::PI / 2.0;
                (l * (r * h * k - h * h), l * (rk - 2.0 * h))
            }
            Kernel::General => self.general_volume(h),
        }
    }

    /// The coefficients `(c₁, c₂)` of the volume law `V = c₁·h + c₂·h²` (m², m) below the
    /// inflated height, for the shapes whose law is that polynomial (box and vertical
    /// cylinder `(B, 0)`, horizontal cylinder `(π·l·d/2, −π·l/4)`, semicylinder
    /// `(l·r·k, −l)`; [`Kernel`]); `None` for pillows and tables. The rigid-body model sums
    /// a tilted bag's strips in closed form with them (`Model::tilted_bag_loads`).
    #[inline]
    pub fn volume_poly(&self) -> Option<(f64, f64)> {
        match self.kernel {
            Kernel::Prism { base } => Some((base, 0.0)),
            Kernel::HorizontalCylinder { pi_l, d } => Some((pi_l * d / 2.0, -pi_l / 4.0)),
            Kernel::Semicylinder { l, rk, .. } => Some((l * rk, -l)),
            Kernel::General => None,
        }
    }

    /// `d²V/dh²` (m) at height `h` (m), for the rigid-body model's Jacobian: the polynomial
    /// laws' constant, zero above the inflated height, central differences of
    /// [`Self::volume`] for pillows and tables (one-sided within a step of the top).
    #[inline]
    pub fn volume_curvature(&self, h: f64) -> f64 {
        if h >= self.h0 {
            return 0.0;
        }
        match self.kernel {
            Kernel::Prism { .. } => 0.0,
            Kernel::HorizontalCylinder { pi_l, .. } => -pi_l / 2.0,
            Kernel::Semicylinder { l, .. } => -2.0 * l,
            Kernel::General => {
                let step = 1e-6 * self.h0;
                if h + step < self.h0 {
                    (self.volume(h + step).1 - self.volume(h - step).1) / (2.0 * step)
                } else {
                    (self.volume(h).1 - self.volume(h - step).1) / step
                }
            }
        }
    }

    /// Pressure (Pa), volume (m³) and density (kg/m³) of gas mass `m` (kg) in geometric
    /// volume `vg` (m³): the isentrope at `m/vg` (the volume floored at [`Self::v_floor`]);
    /// below ambient the slack bag, the gas at ambient pressure in its own volume
    /// ([`crate::physics::fabric::slack_state`]); for a compliant fabric above ambient, the
    /// stretched volume `vg + C·(p − p_atm)` ([`crate::physics::fabric::compliant_pressure`]).
    #[inline(always)]
    pub fn gas_state(&self, vg: f64, m: f64, p_atm: f64) -> (f64, f64, f64) {
        let vol = vg.max(self.v_floor);
        let rho = m.max(0.0) / vol;
        let p = self.gas.pressure(rho);
        if p < p_atm {
            return crate::physics::fabric::slack_state(m.max(0.0), self.root_coeff, p_atm);
        }
        if self.compliance == 0.0 || p <= p_atm {
            return (p, vol, rho);
        }
        self.stretched_state(vol, m, p_atm, p)
    }

    /// [`Self::gas_state`] of a compliant bag, out of line.
    #[cold]
    #[inline(never)]
    fn stretched_state(&self, vol: f64, m: f64, p_atm: f64, p_rigid: f64) -> (f64, f64, f64) {
        let (p, v) = crate::physics::fabric::compliant_pressure(
            vol,
            m.max(0.0),
            self.compliance,
            p_atm,
            self.gas.gamma,
            p_rigid,
            |rho| self.gas.pressure(rho),
        );
        (p, v, m.max(0.0) / v)
    }

    /// Strain energy (J) stored in a compliant fabric at gauge pressure `gauge` (Pa):
    /// `½·C·max(gauge, 0)²`.
    pub fn fabric_energy(&self, gauge: f64) -> f64 {
        0.5 * self.compliance * gauge.max(0.0).powi(2)
    }

    /// [`Self::volume`] for pillows and tables, out of line so that the common laws inline.
    #[cold]
    #[inline(never)]
    fn general_volume(&self, h: f64) -> (f64, f64) {
        let s = self.shape.state(h);
        (s.volume_m3, s.dvdh_m2)
    }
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
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// Payload mass `m` (kg).
    pub mass: f64,
    /// Gravity `g` (m/s²).
    pub g: f64,
    /// Ambient pressure (Pa).
    pub p_atm: f64,
    /// Ambient temperature (K).
    pub t_atm: f64,
    /// The atmosphere as the far side of every vent: ambient pressure and air density.
    pub ambient: Stagnation,
    /// Payload height at touch-down (m).
    pub h0: f64,
    /// Impact speed (m/s, positive).
    pub v1: f64,
    /// The bags.
    pub bags: Vec<BagModel>,
    /// Whether each vent (global index) has burst open.
    pub open: Vec<bool>,
    /// The rigid body of a landing design (module `landing`); `None`: the vertical model.
    pub body: Option<Box<BodyModel>>,
    /// The hinged lids, in vent order: `(bag, global vent index)`.
    pub hinges: Vec<(usize, usize)>,
    /// Where each hinged lid is (same order as [`Self::hinges`]).
    pub lid_mode: Vec<LidMode>,
}

impl Model {
    /// Compiles a (validated) design.
    pub fn new(d: &Design) -> Self {
        let mut m = Self {
            mass: 0.0,
            g: 0.0,
            p_atm: 0.0,
            t_atm: 0.0,
            ambient: Stagnation::default(),
            h0: 0.0,
            v1: 0.0,
            bags: Vec::new(),
            open: Vec::new(),
            body: None,
            hinges: Vec::new(),
            lid_mode: Vec::new(),
        };
        m.assign(d);
        m
    }

    /// Compiles a (validated) design into this model, reusing its buffers: no allocation when
    /// the bags and vents are as many as before, their names no longer and the shapes not
    /// tables.
    pub fn assign(&mut self, d: &Design) {
        let (p_atm, t_atm) = d.environment.ambient.conditions();
        let mut first_vent = 0;
        self.bags.truncate(d.bags.len());
        for (i, b) in d.bags.iter().enumerate() {
            let p0 = p_atm + b.gas.initial_gauge_pressure_pa;
            let t0 = b.gas.initial_temperature_k.unwrap_or(t_atm);
            let gas = Isentrope::through(b.gas.gamma, b.gas.gas_constant, p0, t0);
            let v0 = b.shape.initial_volume();
            let fill = |bm: &mut BagModel| {
                bm.name.clone_from(&b.name);
                bm.shape.clone_from(&b.shape);
                bm.h0 = b.shape.initial_height();
                bm.v0 = v0;
                bm.m0 = p0 / (b.gas.gas_constant * t0) * v0;
                bm.gas = gas;
                bm.orifice = Orifice::new(b.gas.gamma);
                bm.vents.clear();
                bm.vents.extend(b.vents.iter().map(VentModel::of));
                bm.vent_names.truncate(b.vents.len());
                for (j, v) in b.vents.iter().enumerate() {
                    match bm.vent_names.get_mut(j) {
                        Some(name) => {
                            name.clear();
                            name.push_str(v.name());
                        }
                        None => bm.vent_names.push(v.name().to_owned()),
                    }
                }
                bm.first_vent = first_vent;
                bm.cp_over_r = b.gas.gamma / (b.gas.gamma - 1.0);
                bm.root_coeff = (p_atm / gas.k).powf(1.0 / b.gas.gamma);
                bm.kernel = Kernel::of(&b.shape);
                bm.v_floor = 1e-6 * v0;
                bm.compliance = b.compliance();
            };
            if i < self.bags.len() {
                fill(&mut self.bags[i]);
            } else {
                let mut bm = BagModel {
                    name: String::new(),
                    shape: b.shape.clone(),
                    h0: 0.0,
                    v0: 0.0,
                    m0: 0.0,
                    gas,
                    orifice: Orifice::new(b.gas.gamma),
                    vents: Vec::new(),
                    vent_names: Vec::new(),
                    first_vent: 0,
                    cp_over_r: 0.0,
                    root_coeff: 0.0,
                    kernel: Kernel::General,
                    v_floor: 0.0,
                    compliance: 0.0,
                };
                fill(&mut bm);
                self.bags.push(bm);
            }
            first_vent += b.vents.len();
        }
        self.mass = d.payload.mass_kg;
        self.g = d.environment.gravity_mps2;
        self.p_atm = p_atm;
        self.t_atm = t_atm;
        self.ambient = Stagnation {
            pressure_pa: p_atm,
            density_kg_m3: d.environment.ambient.density_kg_m3(),
        };
        self.h0 = d.initial_height();
        self.v1 = d.impact_speed();
        self.open.clear();
        self.open.resize(first_vent, false);
        self.body = d
            .landing
            .as_ref()
            .map(|l| Box::new(BodyModel::new(d, l, self.h0)));
        // Hinged lids' states follow the gas masses and the rigid body's.
        self.hinges.clear();
        let mut next = 2 + self.bags.len() + self.body_extra();
        for (i, b) in self.bags.iter_mut().enumerate() {
            for (j, v) in b.vents.iter_mut().enumerate() {
                if let Some((_, k)) = &mut v.flap {
                    *k = next;
                    next += 2;
                    self.hinges.push((i, b.first_vent + j));
                }
            }
        }
        self.lid_mode.clear();
        self.lid_mode.resize(self.hinges.len(), LidMode::Seated);
    }

    /// Number of rigid-body states after the gas masses: 0 for the vertical model.
    #[inline]
    fn body_extra(&self) -> usize {
        self.body.as_ref().map_or(0, |b| b.extra())
    }

    /// Number of states between the gas masses and the quadratures: the rigid body's and
    /// two per hinged lid.
    #[inline]
    pub(crate) fn extra(&self) -> usize {
        self.body_extra() + 2 * self.hinges.len()
    }

    /// The flap of hinged lid `l` (in [`Self::hinges`] order) and the index of its angle.
    pub fn flap(&self, l: usize) -> (&Flap, usize) {
        let (i, k) = self.hinges[l];
        let b = &self.bags[i];
        let (f, s) = b.vents[k - b.first_vent]
            .flap
            .as_ref()
            .expect("hinges lists hinged vents");
        (f, *s)
    }

    /// Hinged lids' equations into `dy`, for the lids of bag `i` at gauge pressure `gauge`
    /// (Pa): `θ̇ = ω`, `ω̇` from [`Flap::angular_accel`] while the lid swings; both zero while
    /// it sits on a stop or its membrane holds.
    #[inline]
    pub(crate) fn lid_rhs(&self, i: usize, gauge: f64, y: &[f64], dy: &mut [f64]) {
        for (l, &(bag, _)) in self.hinges.iter().enumerate() {
            if bag != i {
                continue;
            }
            let (f, s) = self.flap(l);
            if self.lid_mode[l] == LidMode::Free {
                dy[s] = y[s + 1];
                dy[s + 1] = f.angular_accel(gauge, y[s], y[s + 1]);
            } else {
                dy[s] = 0.0;
                dy[s + 1] = 0.0;
            }
        }
    }

    /// Length of the state vector.
    pub fn dim_total(&self) -> usize {
        let vertical = 3 + 2 * self.bags.len() + self.open.len() + 2 * self.hinges.len();
        match &self.body {
            // The body's states, then x, y, contact work, friction (and canopy work).
            Some(b) => vertical + b.extra() + 4 + usize::from(b.canopy.is_some()),
            None => vertical,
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
        2 + self.bags.len() + self.extra()
    }

    /// Index of bag `i`'s vented enthalpy in the state vector.
    pub fn enthalpy_index(&self, i: usize) -> usize {
        3 + self.bags.len() + self.extra() + i
    }

    /// Index of vent `j`'s vented mass in the state vector.
    pub fn vent_mass_index(&self, j: usize) -> usize {
        3 + 2 * self.bags.len() + self.extra() + j
    }

    /// The state at touch-down.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut y = Vec::new();
        self.initial_state_into(&mut y);
        y
    }

    /// The state at touch-down, into `y` (resized).
    pub fn initial_state_into(&self, y: &mut Vec<f64>) {
        y.clear();
        y.resize(self.dim(), 0.0);
        y[H] = self.h0;
        y[V] = -self.v1;
        for (i, b) in self.bags.iter().enumerate() {
            y[self.mass_index(i)] = b.m0;
        }
        if let Some(body) = &self.body {
            let e = self.body_index();
            y[H] = body.h_init;
            y[V] = body.v0.z;
            y[e] = body.v0.x;
            y[e + 1] = body.v0.y;
            y[e + 2..e + 6].copy_from_slice(&body.q0);
            y[e + 6] = body.w0.x;
            y[e + 7] = body.w0.y;
            y[e + 8] = body.w0.z;
            if body.canopy.is_some() {
                y[self.canopy_index()] = 1.0;
            }
        }
    }

    /// Natural scale of each state, for absolute tolerances: `h0`, `v1`, `½·m·v1² + m·g·h0`,
    /// and each bag's initial gas mass and internal energy.
    pub fn state_scales(&self) -> Vec<f64> {
        let mut s = Vec::new();
        self.state_scales_into(&mut s);
        s
    }

    /// [`Self::state_scales`] into `s` (resized).
    pub fn state_scales_into(&self, s: &mut Vec<f64>) {
        let e0 = 0.5 * self.mass * self.v1 * self.v1 + self.mass * self.g * self.h0;
        s.clear();
        s.resize(self.dim(), 0.0);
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
        for l in 0..self.hinges.len() {
            let (f, k) = self.flap(l);
            s[k] = f.max_angle;
            // The faster of the flap's own swing and the stroke.
            let rate = (f.stiffness / f.inertia)
                .sqrt()
                .max(self.v1 / self.h0.max(1e-3));
            s[k + 1] = f.max_angle * rate;
        }
        if let Some(body) = &self.body {
            let e = self.body_index();
            let v = self.v1.max(body.v0.xy().norm()).max(1e-3);
            s[e] = v;
            s[e + 1] = v;
            s[e + 2..e + 6].fill(1.0);
            // Rates: the speed over the height, the scale of a tip-over.
            s[e + 6..e + 9].fill(v / self.h0.max(1e-3));
            let x = self.position_index();
            s[x] = self.h0;
            s[x + 1] = self.h0;
            s[x + 2] = e0.max(1e-9);
            s[x + 3] = e0.max(1e-9);
            if body.canopy.is_some() {
                s[self.canopy_index()] = 1.0;
                s[self.canopy_work_index()] = e0.max(1e-9);
            }
        }
    }

    /// Bag `i`'s state at payload height `h` with gas mass `m`: pressure, volume and `dV/dh`.
    /// Above its inflated height the bag keeps its inflated volume and pushes nothing; its
    /// volume is floored at a millionth of the inflated one so the pressure stays finite.
    #[inline]
    pub fn bag_pressure(&self, i: usize, h: f64, m: f64) -> (f64, f64, f64, f64) {
        let b = &self.bags[i];
        let (vol, dvdh) = b.volume(h);
        let (p, vol, rho) = b.gas_state(vol, m, self.p_atm);
        (p, vol, dvdh, rho)
    }

    /// Bag `i`'s pressure, volume, `dV/dh` and density at state `y`: [`Self::bag_pressure`]
    /// at the payload height, or under the rigid body.
    #[inline]
    pub fn bag_state(&self, i: usize, y: &[f64]) -> (f64, f64, f64, f64) {
        self.bag_state_at(i, y, None)
    }

    /// [`Self::bag_state`] with a rigid body's pose at `y` at hand (`None`: computed).
    #[inline]
    pub fn bag_state_at(&self, i: usize, y: &[f64], pose: Option<&Pose>) -> (f64, f64, f64, f64) {
        match &self.body {
            None => self.bag_pressure(i, y[H], y[self.mass_index(i)]),
            Some(body) => {
                let b = &self.bags[i];
                let pose = pose.copied().unwrap_or_else(|| self.pose(body, y));
                let (vol, dvdh) = self.body_bag_volume(body, &pose, i, y[H]);
                let (p, vol, rho) = b.gas_state(vol, y[self.mass_index(i)], self.p_atm);
                (p, vol, dvdh, rho)
            }
        }
    }

    /// Gauge pressures of every bag into `out` and the payload acceleration in g (up
    /// positive), from the state alone (no vent flows needed).
    pub fn pressures_and_accel(&self, y: &[f64], out: &mut [f64]) -> f64 {
        if let Some(body) = &self.body {
            return with_bag_states(self.bags.len(), |st| {
                let l = self.body_loads(body, y, st);
                for (o, (g, _)) in out.iter_mut().zip(st.iter()) {
                    *o = *g;
                }
                self.heave_acceleration(body, &l) / self.g
            });
        }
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
        self.bag_state(i, y).0 - self.p_atm
    }

    /// Vent `j` of bag `i` at bag pressure `p` (Pa), given the bag's ideal mass flux per unit
    /// effective area and regime (from [`Self::flux`], shared by its vents).
    #[inline]
    pub(crate) fn vent_point(
        &self,
        i: usize,
        j: usize,
        p: f64,
        flux: (f64, FlowRegime),
        y: &[f64],
    ) -> VentPoint {
        let b = &self.bags[i];
        let vent = &b.vents[j];
        let ratio = self.p_atm / p.max(1e-300);
        let area = if self.open[b.first_vent + j] {
            vent.open_area(p - self.p_atm, y)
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
        each_vent: impl FnMut(usize, VentPoint),
    ) -> BagPoint {
        self.observe_bag_at(i, y, None, each_vent)
    }

    /// [`Self::observe_bag`] with a rigid body's pose at `y` at hand (`None`: computed).
    pub fn observe_bag_at(
        &self,
        i: usize,
        y: &[f64],
        pose: Option<&Pose>,
        mut each_vent: impl FnMut(usize, VentPoint),
    ) -> BagPoint {
        let m = y[self.mass_index(i)];
        let (p, vol, dvdh, rho) = self.bag_state_at(i, y, pose);
        let flux = self.flux(i, p, rho);
        let mut flow = 0.0;
        for j in 0..self.bags[i].vents.len() {
            let vp = self.vent_point(i, j, p, flux, y);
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

    /// Ideal mass flux per unit effective area out of bag `i` at `(p, ρ)` (kg/(s·m²)), the
    /// orifice law between the bag and the atmosphere ([`Orifice::flow_with`]), with
    /// `(p_atm/p)^(1/γ)` taken from the isentrope (no transcendental). The bag is never below
    /// ambient ([`BagModel::gas_state`]), so it is the upstream side and the flux is never
    /// negative: no outside air enters, which the isentrope needs (module
    /// [`crate::physics::gas`]).
    #[inline]
    pub(crate) fn flux(&self, i: usize, p: f64, rho: f64) -> (f64, FlowRegime) {
        let b = &self.bags[i];
        let q = if rho > 0.0 { b.root_coeff / rho } else { 1.0 };
        let bag = Stagnation {
            pressure_pa: p,
            density_kg_m3: rho,
        };
        let f = b.orifice.flow_with(bag, self.ambient, q);
        debug_assert!(f.flux >= 0.0, "bag {i} below ambient: {p} Pa");
        (f.flux, f.regime)
    }

    /// Bag `i`'s vents at pressure `p` (Pa) and gas density `rho` (kg/m³), the outflow of
    /// both models' right-hand sides: each vent's mass flow [`Self::vent_point`] into `vents`
    /// (kg/s, zero while closed), and the total outflow (kg/s) and the vented enthalpy rate
    /// `c_p·T·ṁ = γ/(γ − 1)·(p/ρ)·ṁ` (W). The flux per unit area is computed once per bag
    /// ([`Self::flux`]) and only when a vent is open.
    #[inline]
    pub(crate) fn bag_outflow(
        &self,
        i: usize,
        p: f64,
        rho: f64,
        y: &[f64],
        vents: &mut [f64],
    ) -> (f64, f64) {
        let b = &self.bags[i];
        let first = b.first_vent;
        let mut out = 0.0;
        if self.open[first..first + vents.len()].iter().any(|&o| o) {
            let flux = self.flux(i, p, rho);
            for (j, v) in vents.iter_mut().enumerate() {
                let mdot = self.vent_point(i, j, p, flux, y).mass_flow_kgps;
                *v = mdot;
                out += mdot;
            }
        } else {
            vents.fill(0.0);
        }
        let enthalpy = if rho > 0.0 {
            b.cp_over_r * (p / rho) * out
        } else {
            0.0
        };
        (out, enthalpy)
    }

    /// Payload acceleration (m/s², up positive) at state `y`.
    pub fn acceleration(&self, y: &[f64]) -> f64 {
        if let Some(body) = &self.body {
            let l = self.body_loads_only(body, y);
            return self.heave_acceleration(body, &l);
        }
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
        self.dim_total()
    }

    fn stiff_dim(&self) -> usize {
        2 + self.bags.len() + self.extra()
    }

    /// A sealed bag's gas mass under a rigid body: its row of the Jacobian is zero, but the
    /// body's equations depend on it, and a pivot on one of their rows would round its zero
    /// increment off zero. (The closed-form Jacobian zeroes the column itself; in the vertical
    /// model no row below a bag's mass depends on it, so its pivot is always its own.)
    fn is_constant(&self, j: usize) -> bool {
        self.body.is_some() && j >= 2 && self.bags.get(j - 2).is_some_and(|b| b.vents.is_empty())
    }

    /// The vertical model's count: a level rigid-body landing, whose extra states stay at
    /// rest, takes exactly the vertical model's steps.
    fn norm_dim(&self) -> usize {
        3 + 2 * self.bags.len() + self.open.len() + 2 * self.hinges.len()
    }

    fn first_step_skip(&self) -> std::ops::Range<usize> {
        let e = 2 + self.bags.len();
        e..e + self.body_extra()
    }

    /// The rigid-body model's closed-form Jacobian ([`landing::jacobian`]); the
    /// vertical model and hinged lids keep forward differences.
    fn jacobian(
        &self,
        _t: f64,
        y: &[f64],
        steps: &[f64],
        jac: &mut [f64],
    ) -> std::ops::Range<usize> {
        if self.body_jacobian(y, steps, jac) {
            0..self.stiff_dim()
        } else {
            0..0
        }
    }

    /// The equations of the module doc, bag by bag. The flux per unit area is computed once per
    /// bag and only when a vent is open and the bag above ambient; a vent's `c_D` and area
    /// only when it is open.
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        if let Some(body) = &self.body {
            self.rhs_body(body, y, dy);
            return;
        }
        let nb = self.bags.len();
        // Hinged lids' states sit between the gas masses and the quadratures.
        let x = 2 * self.hinges.len();
        let n = 3 + 2 * nb + self.open.len() + x;
        let (y, dy) = (&y[..n], &mut dy[..n]);
        let (h, v) = (y[H], y[V]);
        let p_atm = self.p_atm;
        let mut force = 0.0;
        for (i, b) in self.bags.iter().enumerate() {
            let m = y[2 + i];
            let (vol, dvdh) = b.volume(h);
            let (p, _, rho) = b.gas_state(vol, m, p_atm);
            let gauge = p - p_atm;
            force += gauge * dvdh;
            let nv = b.vents.len();
            let dm = &mut dy[3 + 2 * nb + x + b.first_vent..][..nv];
            let (out, enthalpy) = self.bag_outflow(i, p, rho, y, dm);
            dy[2 + i] = -out;
            dy[3 + nb + x + i] = enthalpy;
            if x > 0 {
                self.lid_rhs(i, gauge, y, dy);
            }
        }
        dy[H] = v;
        dy[V] = force / self.mass - self.g;
        dy[2 + nb + x] = -force * v;
    }
}
