//! The rescue envelope: how low the parachute rescue system (PRS) can be fired, with and
//! without the airbag. The paper claims a 10 % lower minimum activation height (110 m for the
//! TL Stream, section 1.9 and Figure 1b) but shows no model; this is one.
//!
//! # Model
//!
//! A point mass `m` in a vertical plane (height `z` up, horizontal `x`), integrated in time with
//! the classical fourth-order Runge–Kutta method at a fixed step, from the moment the handle is
//! pulled:
//!
//! 1. **Activation**: the aircraft flies at `activation.airspeed_mps` on a flight path
//!    `activation.flight_path_angle_deg` below or above the horizon (0 is level flight, −90 a
//!    vertical dive, airspeed 0 a free fall from rest). From then on it has **no lift** (it is
//!    out of control, or the pilot has let go) and only its own drag area `(C_D·S)_ac`.
//! 2. **Extraction**: the rocket pulls the pack out; the lines are stretched after
//!    `activation.extraction_time_s`. The canopy gives no drag before line stretch.
//! 3. **Inflation**: the canopy fills in Knacke's time `t_f = n·D0/v_ls` (paper Eq. 1; Knacke
//!    1992, *Parachute Recovery Systems Design Manual*, NWC TP 6575, p. 5-43), `v_ls` the
//!    airspeed at line stretch, `D0 = √(4·S0/π)` the nominal diameter, `n` the canopy fill
//!    constant (Knacke Table 5-6, unreefed). Its drag area grows as
//!    `C_D·S(t) = C_D0·S0·[f0 + (1 − f0)·((t − t_ls)/t_f)^j]` (Pflanz's growth law as Knacke
//!    gives it, Figure 5-51: `j = 2` for solid cloth, 1 for slotted canopies).
//! 4. **Steady descent**: full drag area, descent speed
//!    `v_d = √(2·m·g/(ρ·(C_D0·S0 + (C_D·S)_ac)))` (Knacke p. 5-128, with the airframe's drag
//!    area added).
//!
//! Forces: weight and the drag of airframe and canopy along the air-relative velocity,
//! `F = −½·ρ·C_D·S(t)·|v|·v`; still air, constant density over the fall (ISA density changes by
//! about 1 % per 100 m). The impact speed is the **vertical** speed at the ground, because the
//! airbag model is vertical; the horizontal speed is reported beside it.
//!
//! With constant density and no ground effect, the motion relative to the activation point does
//! not depend on the activation height `H`: one trajectory, integrated until it has lost
//! `max_height_m`, gives the impact speed for every `H` (the speed when the height lost equals
//! `H`). The minimum activation height is the largest `H` from which the impact is not
//! survivable; it is located by bisection in time on the cubic-Hermite interpolant of the
//! integrated trajectory.
//!
//! **Survivable** means, without the airbag, a vertical impact speed of at most
//! `(1 + stabilised_margin)·v_d` (the canopy has stabilised: a rescue parachute is certified
//! for its steady descent speed, and the descent speed is approached from above, so a margin is
//! needed to make the crossing finite); with the airbag, at most the design's impact speed (12
//! m/s for the TL Stream, section 1.10) **and** the airbag must be full when the aircraft hits
//! (section 1.15: airbag and parachute are fired by the same handle; the fill time is the weight
//! budget's longest, Eq. 9), otherwise the speed must be survivable without it.
//!
//! # Calibration
//!
//! The defaults are the TL Stream's: 600 kg, activation in level flight at 65 km/h (18.06 m/s,
//! the speed at which German UL rescue systems must prove their opening time; aerokurier
//! 2018-03, "Schirme für dicke Brummer"), a solid flat circular canopy (`C_D0` = 0.8, the top of
//! Knacke's 0.75–0.80 for flat circular canopies, Table 5-1; `n` = 8; `j` = 2) of 245 m², so
//! that `v_d` ≈ 7.0 m/s (typical of light-aircraft rescue systems: BRS aims at under 7.6 m/s,
//! Flight International 2007), and an airframe drag area of 0.5 m² (assumed: `C_D0` ≈ 0.04 on
//! about 12 m² of wing). The one fitted number is the extraction time to line stretch,
//! 1.15 s, chosen so that the TL Stream without the airbag needs 110 m (Figure 1b; 1.0 s gives
//! 109.1 m). See
//! [`Rescue`] for every field.

use crate::document::design::Design;
pub use crate::document::rescue_section::{Activation, AirbagReady, MAX_STEPS, Rescue};
use crate::document::validate::Problems;
pub use crate::physics::parachute::{Canopy, MIN_LINE_STRETCH_SPEED_MPS, descent_speed};
use crate::sizing::budget;
use crate::sizing::worksheet::{Item, Limit, Worksheet};
use serde::{Deserialize, Serialize};

/// The paper's minimum activation height of the TL Stream's rescue system without the airbag
/// (m) (section 1.9, Figure 1b).
pub const PAPER_MIN_HEIGHT_M: f64 = 110.0;
/// The paper's claimed reduction of the minimum activation height with the airbag (–)
/// (Discussion, Conclusions).
pub const PAPER_REDUCTION_FRACTION: f64 = 0.10;
/// Knacke's range of validity of `t_f = n·D0/v`, "about 150 to 500 ft/s" (m/s).
pub const FILL_LAW_RANGE_MPS: (f64, f64) = (45.72, 152.4);

/// The state of the fall at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhasePoint {
    /// Time since activation (s).
    pub time_s: f64,
    /// Height lost since activation (m).
    pub height_lost_m: f64,
    /// Vertical speed, downward positive (m/s).
    pub vertical_speed_mps: f64,
    /// Horizontal speed (m/s).
    pub horizontal_speed_mps: f64,
}

/// One point of the envelope curve: the impact if the system is fired at `height_m`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnvelopePoint {
    /// Activation height (m).
    pub height_m: f64,
    /// Vertical impact speed (m/s).
    pub vertical_speed_mps: f64,
    /// Horizontal speed at impact (m/s).
    pub horizontal_speed_mps: f64,
    /// Time from activation to impact (s).
    pub time_s: f64,
    /// Canopy open fraction at impact (–).
    pub open_fraction: f64,
}

/// One integrated sample of the trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    t: f64,
    z: f64,
    vx: f64,
    vz: f64,
    /// Acceleration at `t` on the side of the step that ends here (left limit).
    ax_left: f64,
    az_left: f64,
    /// Acceleration at `t` on the side of the step that starts here (right limit).
    ax_right: f64,
    az_right: f64,
    open: f64,
    /// Aerodynamic force over weight (g).
    load_g: f64,
}

/// The integrated fall, from activation until the height lost reaches a depth.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    samples: Vec<Sample>,
    /// Line stretch.
    pub line_stretch: PhasePoint,
    /// Airspeed at line stretch `v_ls` (m/s).
    pub line_stretch_speed_mps: f64,
    /// Filling time `t_f` (s).
    pub fill_time_s: f64,
    /// End of filling (full drag area), if reached.
    pub full_open: Option<PhasePoint>,
    /// Largest aerodynamic load (drag over weight) during the fall (g).
    pub peak_load_g: f64,
    /// When it occurs (s).
    pub peak_load_time_s: f64,
    /// True when the step or time cap stopped the integration before the depth was reached.
    pub truncated: bool,
}

/// The physical constants of one fall.
#[derive(Clone, Copy, Debug)]
struct Fall {
    m: f64,
    g: f64,
    rho: f64,
    cds_ac: f64,
    cds_canopy: f64,
}

impl Fall {
    /// `(a_x, a_z, load_g)` at velocity `(vx, vz)` with canopy open fraction `open`:
    /// `a = −(½·ρ·C_D·S·|v|/m)·v − g·ẑ` (m/s²).
    fn accel(&self, vx: f64, vz: f64, open: f64) -> (f64, f64, f64) {
        let v = vx.hypot(vz);
        let cds = self.cds_ac + self.cds_canopy * open;
        let k = 0.5 * self.rho * cds * v / self.m;
        (-k * vx, -self.g - k * vz, k * v / self.g)
    }
}

/// Which part of the deployment a step is in.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Extraction,
    Filling { t_ls: f64, t_f: f64 },
    Open,
}

impl Phase {
    fn open_fraction(self, canopy: &Canopy, t: f64) -> f64 {
        match self {
            Phase::Extraction => 0.0,
            Phase::Filling { t_ls, t_f } => canopy.open_fraction(t - t_ls, t_f),
            Phase::Open => 1.0,
        }
    }
}

/// Integrates the fall of a design's rescue from activation until the height lost reaches
/// `depth_m` (m). Does not validate: call [`Design::validate_rescue`] first, or use
/// [`rescue_envelope`].
pub fn trajectory(d: &Design, depth_m: f64) -> Trajectory {
    let r = &d.rescue;
    let fall = fall_of(d);
    let canopy = &r.canopy;
    // Validation keeps the step in [1e-5, 0.1] s; an unvalidated one falls back to the default.
    let dt = if r.time_step_s.is_finite() && r.time_step_s >= 1e-5 {
        r.time_step_s
    } else {
        Rescue::default().time_step_s
    };
    let gamma = r.activation.flight_path_angle_deg.to_radians();
    let v0 = r.activation.airspeed_mps;
    let (mut vx, mut vz, mut z, mut t) = (v0 * gamma.cos(), v0 * gamma.sin(), 0.0, 0.0);
    let t_ls = r.activation.extraction_time_s;
    let mut phase = Phase::Extraction;
    let mut line_stretch = None;
    let mut v_ls = 0.0;
    let mut t_f = 0.0;
    let mut full_open = None;
    let point = |t: f64, z: f64, vx: f64, vz: f64| PhasePoint {
        time_s: t,
        height_lost_m: -z,
        vertical_speed_mps: -vz,
        horizontal_speed_mps: vx.abs(),
    };
    // Line stretch at t = 0 happens before the first step.
    let mut handle_events = |t: f64,
                             z: f64,
                             vx: f64,
                             vz: f64,
                             phase: &mut Phase,
                             line_stretch: &mut Option<PhasePoint>,
                             full_open: &mut Option<PhasePoint>| {
        if *phase == Phase::Extraction && t >= t_ls {
            v_ls = vx.hypot(vz);
            t_f = canopy.fill_time_s(v_ls);
            *line_stretch = Some(point(t, z, vx, vz));
            *phase = Phase::Filling { t_ls: t, t_f };
        }
        if let Phase::Filling { t_ls: ts, t_f: tf } = *phase
            && t >= ts + tf
        {
            *full_open = Some(point(t, z, vx, vz));
            *phase = Phase::Open;
        }
    };
    handle_events(t, z, vx, vz, &mut phase, &mut line_stretch, &mut full_open);
    let sample = |t: f64, z: f64, vx: f64, vz: f64, left: Phase, right: Phase| {
        let (axl, azl, _) = fall.accel(vx, vz, left.open_fraction(canopy, t));
        let open = right.open_fraction(canopy, t);
        let (axr, azr, load) = fall.accel(vx, vz, open);
        Sample {
            t,
            z,
            vx,
            vz,
            ax_left: axl,
            az_left: azl,
            ax_right: axr,
            az_right: azr,
            open,
            load_g: load,
        }
    };
    let mut samples = vec![sample(t, z, vx, vz, phase, phase)];
    let mut truncated = false;
    let mut steps = 0usize;
    while -z < depth_m {
        if steps >= MAX_STEPS || t > 3.6e3 {
            truncated = true;
            break;
        }
        steps += 1;
        let next_event = match phase {
            Phase::Extraction => t_ls,
            Phase::Filling { t_ls, t_f } => t_ls + t_f,
            Phase::Open => f64::INFINITY,
        };
        let (h, lands_on_event) = if next_event - t <= dt {
            (next_event - t, true)
        } else {
            (dt, false)
        };
        let h = h.max(0.0);
        let f = |tt: f64, vx: f64, vz: f64| {
            let (ax, az, _) = fall.accel(vx, vz, phase.open_fraction(canopy, tt));
            (vx, vz, ax, az)
        };
        // Classical RK4 on (x, z, vx, vz); x is not needed, only its rate.
        let k1 = f(t, vx, vz);
        let k2 = f(t + h / 2.0, vx + h / 2.0 * k1.2, vz + h / 2.0 * k1.3);
        let k3 = f(t + h / 2.0, vx + h / 2.0 * k2.2, vz + h / 2.0 * k2.3);
        let k4 = f(t + h, vx + h * k3.2, vz + h * k3.3);
        z += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        vx += h / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2);
        vz += h / 6.0 * (k1.3 + 2.0 * k2.3 + 2.0 * k3.3 + k4.3);
        t = if lands_on_event { next_event } else { t + h };
        let left = phase;
        handle_events(t, z, vx, vz, &mut phase, &mut line_stretch, &mut full_open);
        samples.push(sample(t, z, vx, vz, left, phase));
    }
    let (peak_load_g, peak_load_time_s) = samples.iter().fold((0.0, 0.0), |acc, s| {
        if s.load_g > acc.0 {
            (s.load_g, s.t)
        } else {
            acc
        }
    });
    let line_stretch = line_stretch.unwrap_or(PhasePoint {
        time_s: t_ls,
        height_lost_m: f64::NAN,
        vertical_speed_mps: f64::NAN,
        horizontal_speed_mps: f64::NAN,
    });
    Trajectory {
        samples,
        line_stretch,
        line_stretch_speed_mps: v_ls,
        fill_time_s: t_f,
        full_open,
        peak_load_g,
        peak_load_time_s,
        truncated,
    }
}

fn fall_of(d: &Design) -> Fall {
    let r = &d.rescue;
    let (m, rho) = d.rescue_mass_and_density();
    Fall {
        m,
        g: d.environment.gravity_mps2,
        rho,
        cds_ac: r.aircraft_drag_area_m2,
        cds_canopy: r.canopy.drag_area_m2(),
    }
}

impl Trajectory {
    /// The integrated time span (s).
    pub fn duration_s(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// Height lost by the end of the integration (m).
    pub fn depth_m(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| -s.z)
    }

    /// Interpolated state `(z, vx, vz)` at time `t` (s) inside step `k` (between samples `k`
    /// and `k + 1`): cubic Hermite with the accelerations of that step.
    fn hermite(&self, k: usize, t: f64) -> (f64, f64, f64) {
        let (a, b) = (&self.samples[k], &self.samples[k + 1]);
        let h = b.t - a.t;
        if h <= 0.0 {
            return (b.z, b.vx, b.vz);
        }
        let s = ((t - a.t) / h).clamp(0.0, 1.0);
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let z = h00 * a.z + h10 * h * a.vz + h01 * b.z + h11 * h * b.vz;
        let vx = h00 * a.vx + h10 * h * a.ax_right + h01 * b.vx + h11 * h * b.ax_left;
        let vz = h00 * a.vz + h10 * h * a.az_right + h01 * b.vz + h11 * h * b.az_left;
        (z, vx, vz)
    }

    /// The step containing time `t`.
    fn step_at(&self, t: f64) -> Option<usize> {
        let n = self.samples.len();
        if n < 2 || t < self.samples[0].t || t > self.samples[n - 1].t {
            return None;
        }
        let i = self.samples.partition_point(|s| s.t <= t);
        Some(i.saturating_sub(1).min(n - 2))
    }

    /// The state at time `t` (s) since activation, when integrated.
    pub fn at_time(&self, t: f64) -> Option<PhasePoint> {
        let k = self.step_at(t)?;
        let (z, vx, vz) = self.hermite(k, t);
        Some(PhasePoint {
            time_s: t,
            height_lost_m: -z,
            vertical_speed_mps: -vz,
            horizontal_speed_mps: vx.abs(),
        })
    }

    /// The first time the height lost reaches `h` (m): when the aircraft hits the ground if
    /// fired at `h`. Bisection on the interpolant.
    pub fn time_to_fall(&self, h: f64) -> Option<f64> {
        let k = self
            .samples
            .windows(2)
            .position(|w| -w[0].z < h && -w[1].z >= h)?;
        let (mut lo, mut hi) = (self.samples[k].t, self.samples[k + 1].t);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if -self.hermite(k, mid).0 >= h {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The impact if the system is fired at height `h` (m).
    pub fn impact_at(&self, h: f64) -> Option<EnvelopePoint> {
        if h <= 0.0 {
            let s = self.samples.first()?;
            return Some(EnvelopePoint {
                height_m: 0.0,
                vertical_speed_mps: -s.vz,
                horizontal_speed_mps: s.vx.abs(),
                time_s: 0.0,
                open_fraction: s.open,
            });
        }
        let t = self.time_to_fall(h)?;
        let k = self.step_at(t)?;
        let (_, vx, vz) = self.hermite(k, t);
        let (a, b) = (&self.samples[k], &self.samples[k + 1]);
        let w = if b.t > a.t {
            (t - a.t) / (b.t - a.t)
        } else {
            1.0
        };
        Some(EnvelopePoint {
            height_m: h,
            vertical_speed_mps: -vz,
            horizontal_speed_mps: vx.abs(),
            time_s: t,
            open_fraction: a.open + w * (b.open - a.open),
        })
    }

    /// The lowest activation height from which every higher one (up to the integrated depth)
    /// is survivable, where `unsurvivable(t, v)` says whether hitting the ground at time `t` (s)
    /// with vertical speed `v` (m/s) is not. A crossing at height 0 when every height is
    /// survivable, `None` when the deepest integrated point is still not. The crossing is
    /// located by bisection in time on the interpolant.
    pub fn min_height(&self, unsurvivable: impl Fn(f64, f64) -> bool) -> Option<Crossing> {
        let n = self.samples.len();
        let bad = |s: &Sample| s.z < 0.0 && unsurvivable(s.t, -s.vz);
        let last_bad = (0..n).rev().find(|&k| bad(&self.samples[k]));
        let Some(k) = last_bad else {
            let s = self.samples.first()?;
            return Some(Crossing {
                height_m: 0.0,
                time_s: 0.0,
                vertical_speed_mps: -s.vz,
            });
        };
        if k + 1 >= n {
            return None;
        }
        let (mut lo, mut hi) = (self.samples[k].t, self.samples[k + 1].t);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let (_, _, vz) = self.hermite(k, mid);
            if unsurvivable(mid, -vz) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let t = 0.5 * (lo + hi);
        let (z, _, vz) = self.hermite(k, t);
        Some(Crossing {
            height_m: -z,
            time_s: t,
            vertical_speed_mps: -vz,
        })
    }

    /// The first time after full opening at which the vertical speed is at most `v` (m/s).
    pub fn first_below_after_open(&self, v: f64) -> Option<PhasePoint> {
        let t0 = self.full_open?.time_s;
        let k = self
            .samples
            .windows(2)
            .position(|w| w[1].t > t0 && -w[1].vz <= v)?;
        let (mut lo, mut hi) = (self.samples[k].t.max(t0), self.samples[k + 1].t);
        if -self.hermite(k, lo).2 <= v {
            return self.at_time(lo);
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if -self.hermite(k, mid).2 <= v {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.at_time(0.5 * (lo + hi))
    }
}

/// Where the impact stops being survivable: the minimum activation height.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// Activation height (m).
    pub height_m: f64,
    /// Time from activation to impact (s).
    pub time_s: f64,
    /// Vertical impact speed (m/s).
    pub vertical_speed_mps: f64,
}

/// What limits the minimum activation height with the airbag.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Limiter {
    /// The vertical impact speed reaches the airbag's survivable speed.
    ImpactSpeed,
    /// The aircraft would hit before the airbag is full.
    AirbagInflation,
    /// The airbag is full only after the parachute alone has made the impact survivable.
    ParachuteAlone,
    /// Every height is survivable.
    Nothing,
}

/// The computed rescue envelope.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeReport {
    /// Design name.
    pub name: String,
    /// Every row, for display.
    pub sheet: Worksheet,
    /// Mass under the canopy (kg).
    pub mass_kg: f64,
    /// Air density used (kg/m³).
    pub air_density_kg_m3: f64,
    /// Nominal diameter `D0` (m).
    pub nominal_diameter_m: f64,
    /// Steady descent speed `v_d` (m/s).
    pub descent_speed_mps: f64,
    /// Line stretch.
    pub line_stretch: PhasePoint,
    /// Airspeed at line stretch (m/s).
    pub line_stretch_speed_mps: f64,
    /// Filling time `t_f` (s).
    pub fill_time_s: f64,
    /// End of filling.
    pub full_open: Option<PhasePoint>,
    /// First point after full opening within the survivable speed without the airbag.
    pub stabilised: Option<PhasePoint>,
    /// Largest aerodynamic load during the deployment (g).
    pub peak_opening_load_g: f64,
    /// When it occurs (s).
    pub peak_opening_load_time_s: f64,
    /// Survivable vertical impact speed without the airbag (m/s).
    pub survivable_speed_without_airbag_mps: f64,
    /// Survivable vertical impact speed with the airbag (m/s).
    pub survivable_speed_with_airbag_mps: f64,
    /// Time from activation until the airbag is full (s), when considered.
    pub airbag_ready_time_s: Option<f64>,
    /// Height lost by then (m).
    pub height_lost_until_airbag_ready_m: Option<f64>,
    /// Minimum activation height without the airbag (m); `None` when not reached within
    /// `max_height_m`.
    pub min_activation_height_without_airbag_m: Option<f64>,
    /// Minimum activation height with the airbag (m).
    pub min_activation_height_with_airbag_m: Option<f64>,
    /// What sets the height with the airbag.
    pub with_airbag_limited_by: Limiter,
    /// `H_without − H_with` (m).
    pub reduction_m: Option<f64>,
    /// `(H_without − H_with)/H_without` (–).
    pub reduction_fraction: Option<f64>,
    /// Impact if fired at the minimum height without the airbag.
    pub impact_at_min_without: Option<EnvelopePoint>,
    /// Impact if fired at the minimum height with the airbag.
    pub impact_at_min_with: Option<EnvelopePoint>,
    /// Impact speed against activation height, for plotting.
    pub curve: Vec<EnvelopePoint>,
    /// Remarks on this result (e.g. a line-stretch speed outside Knacke's range).
    pub warnings: Vec<String>,
}

impl EnvelopeReport {
    /// The report as one JSON object: every field above (`sheet` as `items` and `notes`), plus
    /// `min_activation_height_m: {with_airbag, without_airbag}`.
    pub fn to_json(&self) -> serde_json::Value {
        let mut v = serde_json::to_value(self).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            o.insert(
                "min_activation_height_m".into(),
                serde_json::json!({
                    "with_airbag": self.min_activation_height_with_airbag_m,
                    "without_airbag": self.min_activation_height_without_airbag_m,
                }),
            );
            if let Some(sheet) = o.remove("sheet") {
                o.insert("items".into(), sheet["items"].clone());
                o.insert("notes".into(), sheet["notes"].clone());
            }
        }
        v
    }
}

/// The assumptions of the model, one sentence each, for reports.
pub fn assumptions() -> Vec<String> {
    [
        "Point mass in a vertical plane, RK4 at a fixed step; still air of constant density.",
        "No lift after activation (the aircraft is out of control); the airframe keeps its drag area (C_D·S)_ac.",
        "No canopy drag before line stretch; the rocket's and the pack's mass and drag are neglected.",
        "Inflation time t_f = n·D0/v_ls (paper Eq. 1, Knacke 1992 p. 5-43); drag area grows as (t/t_f)^j (Pflanz, Knacke Fig. 5-51), without overinflation or added mass.",
        "Steady descent v_d = √(2mg/(ρ(C_D0·S0 + (C_D·S)_ac))) (Knacke p. 5-128).",
        "Impact speed is the vertical speed at the ground (the airbag model is vertical); the horizontal speed is reported.",
        "Without the airbag the impact is survivable at up to (1 + margin)·v_d; with it, at up to the design's impact speed once every bag is full (one handle fires both, section 1.15).",
        "The trajectory relative to the activation point does not depend on the activation height, so one integration gives the whole envelope; the minimum height is found by bisection on its interpolant.",
        "Defaults are the TL Stream's; the extraction time to line stretch is fitted so that the TL Stream without the airbag needs 110 m (Figure 1b).",
    ]
    .into_iter()
    .map(String::from)
    .collect()
}

/// Computes the rescue envelope of a design. The design is validated first (its own checks,
/// [`Design::validate_rescue`], and [`Design::validate_budget`] when the airbag's fill time comes from
/// the budget); every problem is returned rather than a wrong number.
pub fn rescue_envelope(d: &Design) -> Result<EnvelopeReport, Problems> {
    let mut problems = match d.validate() {
        Ok(()) => Vec::new(),
        Err(p) => p.0,
    };
    d.validate_rescue(&mut problems);
    if d.rescue.airbag_ready == AirbagReady::Budget {
        d.validate_budget(&mut problems);
    }
    budget::dedup_problems(&mut problems);
    if !problems.is_empty() {
        return Err(Problems(problems));
    }
    let r = &d.rescue;
    let ready = match r.airbag_ready {
        AirbagReady::Budget => Some(budget::weight_budget(d)?.fill_time_max_s),
        AirbagReady::Fixed { time_s } => Some(time_s),
        AirbagReady::Ignored => None,
    };
    Ok(compute(d, ready))
}

fn compute(d: &Design, ready: Option<f64>) -> EnvelopeReport {
    let r = &d.rescue;
    let fall = fall_of(d);
    let canopy = &r.canopy;
    let d0 = canopy.nominal_diameter_m();
    let v_d = descent_speed(fall.m, fall.g, fall.rho, fall.cds_canopy, fall.cds_ac);
    let v_without = r
        .survivable_speed_without_airbag_mps
        .unwrap_or((1.0 + r.stabilised_margin) * v_d);
    let v_with = r
        .survivable_speed_with_airbag_mps
        .unwrap_or_else(|| d.impact_speed());
    let tr = trajectory(d, r.max_height_m);
    let c_without = tr.min_height(|_, v| v > v_without);
    let t_ready = ready.unwrap_or(0.0);
    let c_with = tr.min_height(|t, v| v > v_with || (t < t_ready && v > v_without));
    let h_without = c_without.map(|c| c.height_m);
    let h_with = c_with.map(|c| c.height_m);
    let h_ready = ready.and_then(|t| tr.at_time(t)).map(|p| p.height_lost_m);
    let limited_by = match c_with {
        Some(c) if c.height_m <= 0.0 => Limiter::Nothing,
        Some(c) if (c.vertical_speed_mps - v_with).abs() <= 1e-6 * v_with => Limiter::ImpactSpeed,
        Some(c) if ready.is_some_and(|t| (c.time_s - t).abs() <= 1e-6) => Limiter::AirbagInflation,
        Some(_) => Limiter::ParachuteAlone,
        None => Limiter::ImpactSpeed,
    };
    let reduction = match (h_without, h_with) {
        (Some(a), Some(b)) => Some(a - b),
        _ => None,
    };
    let reduction_fraction = match (h_without, reduction) {
        (Some(a), Some(dr)) if a > 0.0 => Some(dr / a),
        _ => None,
    };
    let stabilised = tr.first_below_after_open(v_without);
    let mut warnings = Vec::new();
    let v_ls = tr.line_stretch_speed_mps;
    if v_ls < MIN_LINE_STRETCH_SPEED_MPS {
        warnings.push(format!(
            "the line-stretch airspeed {v_ls:.2} m/s is below {MIN_LINE_STRETCH_SPEED_MPS} m/s: t_f = n·D0/v was evaluated at {MIN_LINE_STRETCH_SPEED_MPS} m/s"
        ));
    }
    if !(FILL_LAW_RANGE_MPS.0..=FILL_LAW_RANGE_MPS.1).contains(&v_ls) {
        warnings.push(format!(
            "the line-stretch airspeed {v_ls:.1} m/s is outside Knacke's range for t_f = n·D0/v ({:.0}–{:.0} m/s): the filling time is an extrapolation",
            FILL_LAW_RANGE_MPS.0, FILL_LAW_RANGE_MPS.1
        ));
    }
    if tr.truncated {
        warnings.push(format!(
            "the integration stopped after {:.0} s and {:.1} m of height before reaching max_height_m",
            tr.duration_s(),
            tr.depth_m()
        ));
    }
    if h_without.is_none() || h_with.is_none() {
        warnings.push(format!(
            "the impact is not survivable from {:.0} m (rescue.max_height_m): raise it",
            r.max_height_m
        ));
    }
    if v_with <= v_without {
        warnings.push(format!(
            "the airbag's survivable speed {v_with:.2} m/s is not above the parachute's {v_without:.2} m/s: the airbag cannot lower the activation height"
        ));
    }

    // Worksheet.
    let mut items = Vec::new();
    let g_canopy = "Canopy and descent";
    items.push(
        Item::new(
            "nominal_diameter_m",
            g_canopy,
            "nominal diameter",
            "D0 = √(4·S0/π)",
            "Knacke 1992 p. 5-2",
            d0,
            "m",
        )
        .input("S0", "nominal area", canopy.nominal_area_m2, "m²"),
    );
    items.push(
        Item::new(
            "descent_speed_mps",
            g_canopy,
            "steady descent speed",
            "v_d = √(2·m·g/(ρ·(C_D0·S0 + (C_D·S)_ac)))",
            "Knacke 1992 p. 5-128",
            v_d,
            "m/s",
        )
        .input("m", "mass", fall.m, "kg")
        .input("g", "gravity", fall.g, "m/s²")
        .input("ρ", "air density", fall.rho, "kg/m³")
        .input(
            "C_D0",
            "canopy drag coefficient",
            canopy.drag_coefficient,
            "–",
        )
        .input("S0", "nominal area", canopy.nominal_area_m2, "m²")
        .input("(C_D·S)_ac", "airframe drag area", fall.cds_ac, "m²"),
    );
    let g_dep = "Deployment";
    items.push(
        Item::new(
            "line_stretch_height_lost_m",
            g_dep,
            "height lost by line stretch",
            "∫ free flight without lift, t ≤ t_ls",
            "this model",
            tr.line_stretch.height_lost_m,
            "m",
        )
        .input(
            "t_ls",
            "extraction time",
            r.activation.extraction_time_s,
            "s",
        )
        .input(
            "V0",
            "airspeed at activation",
            r.activation.airspeed_mps,
            "m/s",
        )
        .input(
            "γ0",
            "flight-path angle",
            r.activation.flight_path_angle_deg,
            "°",
        ),
    );
    items.push(Item::new(
        "line_stretch_speed_mps",
        g_dep,
        "airspeed at line stretch",
        "v_ls = |v(t_ls)|",
        "this model",
        v_ls,
        "m/s",
    ));
    items.push(
        Item::new(
            "fill_time_s",
            g_dep,
            "canopy filling time",
            "t_f = n·D0/v_ls",
            "paper Eq. (1); Knacke 1992 p. 5-43, Table 5-6",
            tr.fill_time_s,
            "s",
        )
        .input("n", "fill constant", canopy.fill_constant, "–")
        .input("D0", "nominal diameter", d0, "m")
        .input("v_ls", "line-stretch airspeed", v_ls, "m/s"),
    );
    if let Some(p) = tr.full_open {
        items.push(
            Item::new(
                "full_open_height_lost_m",
                g_dep,
                "height lost by full opening",
                "∫ with C_D·S(t) = C_D0·S0·(f0 + (1 − f0)·(τ/t_f)^j)",
                "Pflanz growth law, Knacke 1992 Fig. 5-51",
                p.height_lost_m,
                "m",
            )
            .input("t", "time since activation", p.time_s, "s")
            .input("j", "growth exponent", canopy.growth_exponent, "–")
            .input(
                "f0",
                "drag area at line stretch",
                canopy.initial_drag_area_fraction,
                "–",
            )
            .note(format!(
                "vertical speed {:.2} m/s, horizontal {:.2} m/s at full opening",
                p.vertical_speed_mps, p.horizontal_speed_mps
            )),
        );
    }
    if let Some(p) = stabilised {
        items.push(
            Item::new(
                "stabilised_height_lost_m",
                g_dep,
                "height lost until stabilised",
                "first v_z ≤ (1 + margin)·v_d after full opening",
                "this model",
                p.height_lost_m,
                "m",
            )
            .input("t", "time since activation", p.time_s, "s"),
        );
    }
    items.push(
        Item::new(
            "peak_opening_load_g",
            g_dep,
            "peak aerodynamic load during deployment",
            "n = ½·ρ·C_D·S(t)·v²/(m·g)",
            "this model (no overinflation: a lower bound)",
            tr.peak_load_g,
            "g",
        )
        .input("t", "time since activation", tr.peak_load_time_s, "s"),
    );
    let g_env = "Minimum activation height";
    items.push(
        Item::new(
            "survivable_speed_without_airbag_mps",
            g_env,
            "survivable impact speed, parachute alone",
            if r.survivable_speed_without_airbag_mps.is_some() {
                "v_s (input)"
            } else {
                "v_s = (1 + margin)·v_d"
            },
            "this model",
            v_without,
            "m/s",
        )
        .input("v_d", "descent speed", v_d, "m/s")
        .input("margin", "stabilised margin", r.stabilised_margin, "–"),
    );
    items.push(Item::new(
        "survivable_speed_with_airbag_mps",
        g_env,
        "survivable impact speed, with the airbag",
        if r.survivable_speed_with_airbag_mps.is_some() {
            "v_a (input)"
        } else {
            "v_a = v1 (the design's impact speed)"
        },
        "section 1.10",
        v_with,
        "m/s",
    ));
    if let (Some(t), Some(h)) = (ready, h_ready) {
        items.push(
            Item::new(
                "height_lost_until_airbag_ready_m",
                g_env,
                "height lost until the airbag is full",
                "Δz(t_ready)",
                "sections 1.14–1.15",
                h,
                "m",
            )
            .input("t_ready", "airbag fill time from activation", t, "s"),
        );
    }
    let nan = f64::NAN;
    items.push(
        Item::new(
            "min_activation_height_without_airbag_m",
            g_env,
            "minimum activation height, parachute alone",
            "largest H with v_z(H) > v_s (bisection)",
            "this model; paper section 1.9, Figure 1b",
            h_without.unwrap_or(nan),
            "m",
        )
        .limit(Some(Limit::at_most(
            r.max_height_m,
            "rescue.max_height_m (search range)",
        )))
        .paper(PAPER_MIN_HEIGHT_M),
    );
    items.push(
        Item::new(
            "min_activation_height_with_airbag_m",
            g_env,
            "minimum activation height, with the airbag",
            "largest H with v_z(H) > v_a, or hitting before the airbag is full at v_z > v_s",
            "this model; paper Discussion (10 % lower)",
            h_with.unwrap_or(nan),
            "m",
        )
        .limit(Some(Limit::at_most(
            r.max_height_m,
            "rescue.max_height_m (search range)",
        )))
        .paper(PAPER_MIN_HEIGHT_M * (1.0 - PAPER_REDUCTION_FRACTION))
        .note(match limited_by {
            Limiter::ImpactSpeed => "set by the impact speed",
            Limiter::AirbagInflation => "set by the airbag's fill time",
            Limiter::ParachuteAlone => {
                "the airbag is full too late to help: the parachute alone sets it"
            }
            Limiter::Nothing => "every height is survivable",
        }),
    );
    items.push(
        Item::new(
            "reduction_m",
            g_env,
            "reduction by the airbag",
            "ΔH = H_without − H_with",
            "this model",
            reduction.unwrap_or(nan),
            "m",
        )
        .paper(PAPER_MIN_HEIGHT_M * PAPER_REDUCTION_FRACTION),
    );
    items.push(
        Item::new(
            "reduction_fraction",
            g_env,
            "relative reduction",
            "ΔH/H_without",
            "this model; paper Discussion and Conclusions",
            reduction_fraction.unwrap_or(nan),
            "–",
        )
        .paper(PAPER_REDUCTION_FRACTION),
    );

    // Curve for plotting: every 1/200 of the searched height.
    let n_curve = 200;
    let curve: Vec<EnvelopePoint> = (1..=n_curve)
        .filter_map(|i| tr.impact_at(r.max_height_m * f64::from(i) / f64::from(n_curve)))
        .collect();
    let mut notes = assumptions();
    if !r.description.is_empty() {
        notes.push(r.description.clone());
    }
    EnvelopeReport {
        name: d.name.clone(),
        sheet: Worksheet {
            title: format!("Rescue envelope — {}", d.name),
            items,
            notes,
        },
        mass_kg: fall.m,
        air_density_kg_m3: fall.rho,
        nominal_diameter_m: d0,
        descent_speed_mps: v_d,
        line_stretch: tr.line_stretch,
        line_stretch_speed_mps: v_ls,
        fill_time_s: tr.fill_time_s,
        full_open: tr.full_open,
        stabilised,
        peak_opening_load_g: tr.peak_load_g,
        peak_opening_load_time_s: tr.peak_load_time_s,
        survivable_speed_without_airbag_mps: v_without,
        survivable_speed_with_airbag_mps: v_with,
        airbag_ready_time_s: ready,
        height_lost_until_airbag_ready_m: h_ready,
        min_activation_height_without_airbag_m: h_without,
        min_activation_height_with_airbag_m: h_with,
        with_airbag_limited_by: limited_by,
        reduction_m: reduction,
        reduction_fraction,
        impact_at_min_without: h_without.and_then(|h| tr.impact_at(h)),
        impact_at_min_with: h_with.and_then(|h| tr.impact_at(h)),
        curve,
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    fn tl_stream() -> Design {
        preset("tl-stream.ron").unwrap().unwrap()
    }

    #[test]
    fn free_fall_without_drag_matches_the_closed_form() {
        let mut d = tl_stream();
        d.rescue.aircraft_drag_area_m2 = 0.0;
        d.rescue.activation.airspeed_mps = 0.0;
        d.rescue.activation.extraction_time_s = 60.0;
        let tr = trajectory(&d, 200.0);
        let g = d.environment.gravity_mps2;
        for h in [1.0, 10.0, 50.0, 150.0] {
            let p = tr.impact_at(h).unwrap();
            let v = (2.0 * g * h).sqrt();
            assert!((p.vertical_speed_mps - v).abs() < 1e-6 * v, "{h}: {p:?}");
            assert!((p.time_s - (2.0 * h / g).sqrt()).abs() < 1e-6);
        }
    }

    #[test]
    fn vertical_fall_under_an_open_canopy_matches_the_closed_form() {
        // Open at once (f0 = 1) from rest: v(t) = v_d·tanh(g·t/v_d), z = −(v_d²/g)·ln cosh(g·t/v_d).
        let mut d = tl_stream();
        d.rescue.activation.airspeed_mps = 0.0;
        d.rescue.activation.extraction_time_s = 0.0;
        d.rescue.canopy.initial_drag_area_fraction = 1.0;
        let tr = trajectory(&d, 100.0);
        let f = fall_of(&d);
        let vd = descent_speed(f.m, f.g, f.rho, f.cds_canopy, f.cds_ac);
        for t in [0.3, 1.0, 2.5, 6.0] {
            let p = tr.at_time(t).unwrap();
            let v = vd * (f.g * t / vd).tanh();
            let z = vd * vd / f.g * (f.g * t / vd).cosh().ln();
            assert!(
                (p.vertical_speed_mps - v).abs() < 1e-7,
                "{t}: {} vs {v}",
                p.vertical_speed_mps
            );
            assert!(
                (p.height_lost_m - z).abs() < 1e-6,
                "{t}: {} vs {z}",
                p.height_lost_m
            );
        }
    }

    #[test]
    fn knacke_fill_time_and_growth_law() {
        let c = Canopy::default();
        let d0 = c.nominal_diameter_m();
        assert!((d0 - (4.0 * 245.0 / std::f64::consts::PI).sqrt()).abs() < 1e-12);
        assert!((c.fill_time_s(20.0) - 8.0 * d0 / 20.0).abs() < 1e-12);
        assert!((c.fill_time_s(0.0) - 8.0 * d0).abs() < 1e-12);
        assert_eq!(c.open_fraction(-1.0, 2.0), 0.0);
        assert!((c.open_fraction(1.0, 2.0) - 0.25).abs() < 1e-12);
        assert_eq!(c.open_fraction(5.0, 2.0), 1.0);
    }

    #[test]
    fn tl_stream_needs_about_110_m_without_the_airbag() {
        let e = rescue_envelope(&tl_stream()).unwrap();
        let without = e.min_activation_height_without_airbag_m.unwrap();
        let with = e.min_activation_height_with_airbag_m.unwrap();
        assert!((without - 110.0).abs() < 1.0, "{without}");
        assert!(with < without, "{with} vs {without}");
        assert!(
            (e.descent_speed_mps - 7.0).abs() < 0.1,
            "{}",
            e.descent_speed_mps
        );
        assert_eq!(e.with_airbag_limited_by, Limiter::ImpactSpeed);
        // At the minimum heights the impact speeds are the survivable ones.
        let i = e.impact_at_min_without.unwrap();
        assert!((i.vertical_speed_mps - e.survivable_speed_without_airbag_mps).abs() < 1e-6);
        let i = e.impact_at_min_with.unwrap();
        assert!((i.vertical_speed_mps - 12.0).abs() < 1e-6, "{i:?}");
        // Just above each minimum, the impact is survivable; just below, not.
        let tr = trajectory(&tl_stream(), 300.0);
        assert!(
            tr.impact_at(without + 0.5).unwrap().vertical_speed_mps
                <= e.survivable_speed_without_airbag_mps
        );
        assert!(
            tr.impact_at(without - 0.5).unwrap().vertical_speed_mps
                > e.survivable_speed_without_airbag_mps
        );
        assert!(tr.impact_at(with + 0.5).unwrap().vertical_speed_mps <= 12.0);
        assert!(tr.impact_at(with - 0.5).unwrap().vertical_speed_mps > 12.0);
        let r = e.reduction_fraction.unwrap();
        assert!((0.0..1.0).contains(&r));
    }

    #[test]
    fn a_slow_airbag_sets_the_height() {
        let mut d = tl_stream();
        let e0 = rescue_envelope(&d).unwrap();
        let t_speed = e0.impact_at_min_with.unwrap().time_s;
        let t_stable = e0.stabilised.unwrap().time_s;
        assert!(e0.airbag_ready_time_s.unwrap() < t_speed);
        // Full between the 12 m/s crossing and the stabilised descent: it sets the height.
        d.rescue.airbag_ready = AirbagReady::Fixed {
            time_s: 0.5 * (t_speed + t_stable),
        };
        let e = rescue_envelope(&d).unwrap();
        assert_eq!(e.with_airbag_limited_by, Limiter::AirbagInflation);
        let h = e.min_activation_height_with_airbag_m.unwrap();
        assert!((h - e.height_lost_until_airbag_ready_m.unwrap()).abs() < 1e-6);
        d.rescue.airbag_ready = AirbagReady::Ignored;
        let e2 = rescue_envelope(&d).unwrap();
        assert!(e2.min_activation_height_with_airbag_m.unwrap() < h);
        // Full only after the canopy has stabilised: no gain.
        d.rescue.airbag_ready = AirbagReady::Fixed { time_s: 60.0 };
        let e3 = rescue_envelope(&d).unwrap();
        assert_eq!(e3.with_airbag_limited_by, Limiter::ParachuteAlone);
        let (a, b) = (
            e3.min_activation_height_with_airbag_m.unwrap(),
            e3.min_activation_height_without_airbag_m.unwrap(),
        );
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }

    #[test]
    fn step_size_does_not_move_the_result() {
        let mut d = tl_stream();
        let a = rescue_envelope(&d).unwrap();
        d.rescue.time_step_s = 0.001;
        let b = rescue_envelope(&d).unwrap();
        let (x, y) = (
            a.min_activation_height_without_airbag_m.unwrap(),
            b.min_activation_height_without_airbag_m.unwrap(),
        );
        assert!((x - y).abs() < 1e-3, "{x} vs {y}");
    }

    #[test]
    fn json_has_the_documented_keys() {
        let v = rescue_envelope(&tl_stream()).unwrap().to_json();
        assert!(
            v["min_activation_height_m"]["with_airbag"]
                .as_f64()
                .is_some()
        );
        assert!(
            v["min_activation_height_m"]["without_airbag"]
                .as_f64()
                .is_some()
        );
        assert!(v["reduction_m"].as_f64().is_some());
        assert!(v["reduction_fraction"].as_f64().is_some());
        assert!(v["items"].as_array().is_some_and(|a| !a.is_empty()));
    }

    #[test]
    fn bad_inputs_are_problems_and_unreachable_heights_are_none() {
        // A step too small for the height searched is refused before it integrates.
        let mut d = tl_stream();
        d.rescue.time_step_s = 1e-5;
        d.rescue.max_height_m = 1e4;
        assert!(
            rescue_envelope(&d)
                .unwrap_err()
                .at("rescue.time_step_s")
                .is_some()
        );
        // A climbing start and a dive both give finite heights; the dive needs more.
        let mut d = tl_stream();
        d.rescue.activation.flight_path_angle_deg = 30.0;
        let climb = rescue_envelope(&d).unwrap();
        d.rescue.activation.flight_path_angle_deg = -60.0;
        let dive = rescue_envelope(&d).unwrap();
        let (c, v) = (
            climb.min_activation_height_without_airbag_m.unwrap(),
            dive.min_activation_height_without_airbag_m.unwrap(),
        );
        assert!(c > 50.0 && v > c, "{c} {v}");
        let mut d = tl_stream();
        d.rescue.canopy.nominal_area_m2 = -3.0;
        d.rescue.time_step_s = 0.0;
        d.rescue.activation.flight_path_angle_deg = f64::NAN;
        let e = rescue_envelope(&d).unwrap_err();
        for p in [
            "rescue.canopy.nominal_area_m2",
            "rescue.time_step_s",
            "rescue.activation.flight_path_angle_deg",
        ] {
            assert!(e.at(p).is_some(), "missing {p} in {e}");
        }
        let mut d = tl_stream();
        d.rescue.max_height_m = 40.0;
        let e = rescue_envelope(&d).unwrap();
        assert!(e.min_activation_height_without_airbag_m.is_none());
        assert!(e.reduction_m.is_none());
        assert!(!e.warnings.is_empty());
        assert!(
            e.sheet
                .get("min_activation_height_without_airbag_m")
                .unwrap()
                .over_limit
        );
    }
}
