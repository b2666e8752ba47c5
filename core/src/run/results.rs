//! What a run produces: a trace for plotting, events, and a summary with pass/fail checks.

use crate::physics::orifice::FlowRegime;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// Why the stroke ended (docs/model.md, 'End of the stroke': the paper never defines "end"; this is our
/// definition, reported with every result).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum EndReason {
    /// The payload stopped: its velocity reached 0 (`v ≥ 0`).
    Stopped,
    /// The payload reached the bottom-out height (`h ≤ solver.bottom_out_height_m`).
    BottomedOut,
    /// The simulated-time limit `solver.max_time_s` was reached first.
    TimeLimit,
    /// A rigid-body design tilted past 90° before the stroke ended.
    TippedOver,
}

impl EndReason {
    /// The snake-case name used in JSON and CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            EndReason::Stopped => "stopped",
            EndReason::BottomedOut => "bottomed_out",
            EndReason::TimeLimit => "time_limit",
            EndReason::TippedOver => "tipped_over",
        }
    }

    /// A sentence for people.
    pub fn describe(self) -> &'static str {
        match self {
            EndReason::Stopped => "payload stopped (v reached 0)",
            EndReason::BottomedOut => "bag reached the bottom-out height",
            EndReason::TimeLimit => "simulated-time limit reached",
            EndReason::TippedOver => "the body tilted past 90° (tipped over)",
        }
    }
}

/// What happened, when.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum EventKind {
    /// A vent burst open (fixed vent at `p_fix-open`, lid membrane at `p_A-open`).
    VentOpened,
    /// A lid shut: the gauge pressure fell to `p_A-min`.
    LidClosed,
    /// A shut lid reopened: the gauge pressure rose past `p_A-min` again.
    LidReopened,
    /// The stroke ended.
    EndOfStroke(EndReason),
    /// The rebound phase ended (apex, lift-off from the bags, bottom-out or time limit).
    EndOfRebound,
    /// An airframe point of a rigid-body design touched the ground (its index in
    /// `landing.points`).
    Strike(usize),
    /// The landing of a rigid-body design ended (settling time over, or tipped over).
    EndOfLanding,
    /// The riser release of a rigid-body design's canopy fired.
    CanopyReleased,
}

/// One event of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time (s).
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
    /// Bag index, for vent events.
    pub bag: Option<usize>,
    /// Vent index within the bag, for vent events.
    pub vent: Option<usize>,
}

/// One vent's time series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VentTrace {
    /// Vent name.
    pub name: String,
    /// Open area (m²).
    pub area_m2: Vec<f64>,
    /// Mass flow out (kg/s).
    pub mass_flow_kgps: Vec<f64>,
    /// Flow regime.
    pub regime: Vec<FlowRegime>,
    /// A hinged lid's opening angle (degrees); empty for the other vents.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lid_angle_deg: Vec<f64>,
}

/// One bag's time series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BagTrace {
    /// Bag name.
    pub name: String,
    /// Gauge pressure (Pa).
    pub gauge_pressure_pa: Vec<f64>,
    /// Volume (m³).
    pub volume_m3: Vec<f64>,
    /// Gas mass (kg).
    pub gas_mass_kg: Vec<f64>,
    /// Gas temperature (K).
    pub temperature_k: Vec<f64>,
    /// Total mass flow out (kg/s).
    pub mass_flow_kgps: Vec<f64>,
    /// Per vent.
    pub vents: Vec<VentTrace>,
}

/// The time series of a run, column by column, for plotting and CSV.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Time since touch-down (s).
    pub time_s: Vec<f64>,
    /// Payload height = bag height (m).
    pub height_m: Vec<f64>,
    /// Payload velocity (m/s, up positive).
    pub velocity_mps: Vec<f64>,
    /// Payload acceleration (g, up positive: deceleration of the fall).
    pub accel_g: Vec<f64>,
    /// Total bag force on the payload (N).
    pub force_n: Vec<f64>,
    /// Per bag.
    pub bags: Vec<BagTrace>,
    /// The rigid body's motion, for rigid-body designs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing: Option<LandingTrace>,
}

/// A named time series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NamedSeries {
    /// Name (a seat, an airframe point, a bag).
    pub name: String,
    /// Values, one per trace point.
    pub values: Vec<f64>,
}

/// The rigid body's time series, on the trace's time points.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LandingTrace {
    /// Pitch, nose-up positive (degrees).
    pub pitch_deg: Vec<f64>,
    /// Roll, right wing down positive (degrees).
    pub roll_deg: Vec<f64>,
    /// Yaw, nose-left positive (degrees).
    pub yaw_deg: Vec<f64>,
    /// Pitch rate about the body `y` axis, nose-up positive (degrees/s).
    pub pitch_rate_dps: Vec<f64>,
    /// Roll rate about the body `x` axis, right wing down positive (degrees/s).
    pub roll_rate_dps: Vec<f64>,
    /// CG forward travel over the ground since touch-down (m).
    pub x_m: Vec<f64>,
    /// CG leftward travel (m).
    pub y_m: Vec<f64>,
    /// CG height above the ground (m).
    pub z_m: Vec<f64>,
    /// Horizontal speed of the CG (m/s).
    pub ground_speed_mps: Vec<f64>,
    /// Acceleration at each seat along its spine axis (g, up positive).
    pub seat_g: Vec<NamedSeries>,
    /// Height of each airframe point above the ground (m).
    pub clearance_m: Vec<NamedSeries>,
    /// Each bag's mean stroke, `h0 − mean of the strips' heights` over its strips (m).
    pub bag_stroke_m: Vec<NamedSeries>,
    /// The canopy's horizontal pull at the risers (N); empty without a canopy.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub canopy_force_n: Vec<f64>,
    /// Its component along the ground frame's `x` (the heading at touch-down) (N); empty
    /// without a canopy.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub canopy_force_x_n: Vec<f64>,
    /// Its component along the ground frame's `y` (to the left of that heading) (N).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub canopy_force_y_n: Vec<f64>,
}

impl Trace {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The trace as CSV: a header row of `name [unit]` columns, then one row per point.
    /// Regimes are coded 0 closed, 1 no flow, 2 subsonic, 3 choked; a hinged lid adds its
    /// angle. A rigid-body run adds the landing's columns after the bags' ([`LandingTrace`]:
    /// attitude, rates, CG travel and speed, each seat's acceleration, each airframe point's
    /// clearance, each bag's mean stroke, the canopy's pull when there is one).
    pub fn to_csv(&self) -> String {
        self.to_csv_rows(0..self.len())
    }

    /// The indices of the points at `t = k·dt`, `k = 0, 1, 2, …`, one per `k` (the first):
    /// with `solver.output_interval_s = dt` the trace holds these points, interpolated by the
    /// dense output, plus one at each event; this picks the uniformly spaced ones. A time
    /// counts as on the grid within 1e-9·dt.
    pub fn interval_rows(&self, dt: f64) -> Vec<usize> {
        let mut rows = Vec::new();
        if !(dt.is_finite() && dt > 0.0) {
            return rows;
        }
        let mut next = 0.0_f64;
        for (i, &t) in self.time_s.iter().enumerate() {
            let k = (t / dt).round();
            if k >= next && (t - k * dt).abs() <= 1e-9 * dt {
                rows.push(i);
                next = k + 1.0;
            }
        }
        rows
    }

    /// Like [`Self::to_csv`], with only the points `rows` (in the order given; indices past
    /// the end are skipped).
    pub fn to_csv_rows(&self, rows: impl IntoIterator<Item = usize>) -> String {
        let mut s = String::from("time [s],height [m],velocity [m/s],acceleration [g],force [N]");
        for b in &self.bags {
            let n = &b.name;
            let _ = write!(
                s,
                ",{n} gauge pressure [Pa],{n} volume [m^3],{n} gas mass [kg],{n} temperature [K],{n} mass flow [kg/s]"
            );
            for v in &b.vents {
                let vn = &v.name;
                let _ = write!(
                    s,
                    ",{n}/{vn} area [m^2],{n}/{vn} mass flow [kg/s],{n}/{vn} regime [0 closed|1 no flow|2 subsonic|3 choked]"
                );
                if !v.lid_angle_deg.is_empty() {
                    let _ = write!(s, ",{n}/{vn} lid angle [deg]");
                }
            }
        }
        if let Some(l) = &self.landing {
            s.push_str(
                ",pitch [deg],roll [deg],yaw [deg],pitch rate [deg/s],roll rate [deg/s],\
                 CG x [m],CG y [m],CG height [m],ground speed [m/s]",
            );
            for q in &l.seat_g {
                let _ = write!(s, ",seat {} acceleration [g]", q.name);
            }
            for q in &l.clearance_m {
                let _ = write!(s, ",{} clearance [m]", q.name);
            }
            for q in &l.bag_stroke_m {
                let _ = write!(s, ",{} mean stroke [m]", q.name);
            }
            if !l.canopy_force_n.is_empty() {
                s.push_str(",canopy pull [N],canopy pull x [N],canopy pull y [N]");
            }
        }
        s.push('\n');
        for k in rows.into_iter().filter(|&k| k < self.len()) {
            let _ = write!(
                s,
                "{},{},{},{},{}",
                self.time_s[k],
                self.height_m[k],
                self.velocity_mps[k],
                self.accel_g[k],
                self.force_n[k]
            );
            for b in &self.bags {
                let _ = write!(
                    s,
                    ",{},{},{},{},{}",
                    b.gauge_pressure_pa[k],
                    b.volume_m3[k],
                    b.gas_mass_kg[k],
                    b.temperature_k[k],
                    b.mass_flow_kgps[k]
                );
                for v in &b.vents {
                    let _ = write!(
                        s,
                        ",{},{},{}",
                        v.area_m2[k],
                        v.mass_flow_kgps[k],
                        v.regime[k].code()
                    );
                    if let Some(angle) = v.lid_angle_deg.get(k) {
                        let _ = write!(s, ",{angle}");
                    }
                }
            }
            if let Some(l) = &self.landing {
                l.write_csv_row(&mut s, k);
            }
            s.push('\n');
        }
        s
    }
}

impl LandingTrace {
    /// Appends point `k`'s landing columns to a CSV row, in [`Trace::to_csv`]'s order; a
    /// series shorter than the trace leaves its field empty.
    fn write_csv_row(&self, s: &mut String, k: usize) {
        let mut field = |v: Option<&f64>| {
            s.push(',');
            if let Some(v) = v {
                let _ = write!(s, "{v}");
            }
        };
        for series in [
            &self.pitch_deg,
            &self.roll_deg,
            &self.yaw_deg,
            &self.pitch_rate_dps,
            &self.roll_rate_dps,
            &self.x_m,
            &self.y_m,
            &self.z_m,
            &self.ground_speed_mps,
        ] {
            field(series.get(k));
        }
        for q in self
            .seat_g
            .iter()
            .chain(&self.clearance_m)
            .chain(&self.bag_stroke_m)
        {
            field(q.values.get(k));
        }
        if !self.canopy_force_n.is_empty() {
            for series in [
                &self.canopy_force_n,
                &self.canopy_force_x_n,
                &self.canopy_force_y_n,
            ] {
                field(series.get(k));
            }
        }
    }
}

/// One vent's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VentSummary {
    /// Vent name.
    pub name: String,
    /// When it burst open (s), `None` if it never did.
    pub burst_time_s: Option<f64>,
    /// Lid closings (`p` falling to `p_A-min`); 0 for fixed vents.
    pub lid_closings: u32,
    /// Lid reopenings (`p` rising past `p_A-min` again); 0 for fixed vents.
    pub lid_reopenings: u32,
    /// Gas vented through this vent by the end of the run (kg).
    pub vented_mass_kg: f64,
    /// A hinged lid's largest opening angle (degrees); `None` for the other vents.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_lid_angle_deg: Option<f64>,
    /// When the hinged lid was open widest (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_lid_angle_time_s: Option<f64>,
}

/// One bag's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BagSummary {
    /// Bag name.
    pub name: String,
    /// Peak gauge pressure (Pa).
    pub peak_pressure_pa: f64,
    /// Time of the peak (s).
    pub peak_pressure_time_s: f64,
    /// Gas mass at touch-down (kg).
    pub initial_gas_mass_kg: f64,
    /// Gas mass vented by the end of the run (kg).
    pub vented_mass_kg: f64,
    /// Per vent.
    pub vents: Vec<VentSummary>,
}

/// One pass/fail check against a design criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Short key, e.g. `max_g`.
    pub key: String,
    /// What is checked, for people.
    pub label: String,
    /// The run's value.
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// Unit of both.
    pub unit: String,
    /// Whether the value is within the limit.
    pub passed: bool,
}

/// Energy bookkeeping of the stroke (J), for checking the model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    /// `W = −∫F·v dt`, integrated alongside the motion.
    pub work_j: f64,
    /// `ΔKE + ΔPE` lost by the payload: `½·m·(v1² − v_end²) + m·g·(h0 − h_end)`.
    pub payload_energy_lost_j: f64,
    /// Gas-side work `Σ ∫(p − p_atm)·(−dV) = Σ [ΔU + H_vented + p_atm·ΔV]`.
    pub gas_work_j: f64,
}

/// Solver statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Events located.
    pub events: usize,
}

/// The summary of a run. "End" means the end of the stroke (see [`EndReason`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Peak payload deceleration `n_max` (g, up positive).
    pub peak_g: f64,
    /// Time of `n_max` (s).
    pub peak_g_time_s: f64,
    /// Lowest payload acceleration `n_min` during the stroke (g); −1 is free fall.
    pub min_g: f64,
    /// Largest gauge pressure in any bag (Pa).
    pub peak_pressure_pa: f64,
    /// Time of that peak (s).
    pub peak_pressure_time_s: f64,
    /// Index of the bag with the largest peak.
    pub peak_pressure_bag: usize,
    /// Work done by the bags on the payload over the stroke `W` (J).
    pub work_j: f64,
    /// Work of the ideal absorber at the g limit over the same stroke,
    /// `W_ideal = m·g·n_limit·(h0 − h_end)` (J) (section 2.4, `W_TMAX`).
    pub ideal_work_j: f64,
    /// `W / W_ideal` (–).
    pub work_ratio: f64,
    /// Absorber efficiency against the run's own peak, `W/(m·g·n_max·(h0 − h_end))` (–).
    pub efficiency: f64,
    /// The g level used for `time_above_threshold_s` (g).
    pub g_threshold: f64,
    /// Time spent above `g_threshold` during the stroke (s).
    pub time_above_threshold_s: f64,
    /// Stroke end time (s).
    pub end_time_s: f64,
    /// Payload height at the end of the stroke, `s_end` (m).
    pub end_height_m: f64,
    /// Velocity at the end of the stroke, `v_end` (m/s, negative is downward).
    pub end_velocity_mps: f64,
    /// Why the stroke ended.
    pub end_reason: EndReason,
    /// Stroke `h0 − h_end` (m).
    pub stroke_m: f64,
    /// Largest upward speed after the stop (m/s), when the run went on past it.
    pub rebound_speed_mps: Option<f64>,
    /// Lid reopenings during the stroke, all vents (the paper's oscillation).
    pub lid_reopenings: u32,
    /// True when a lid closed and reopened while the bag still stroked (section 1.12 filter).
    pub oscillating: bool,
    /// Per bag.
    pub bags: Vec<BagSummary>,
    /// Energy bookkeeping.
    pub energy: EnergyBalance,
    /// Model warnings (e.g. a discharge fit used outside its valid range).
    pub warnings: Vec<String>,
    /// Checks against the design's criteria.
    pub checks: Vec<Check>,
    /// True when every check passed.
    pub passes: bool,
    /// Solver statistics.
    pub stats: SolverStats,
    /// The landing's attitude, slide, strikes, tip-over and seat loads, for rigid-body
    /// designs (its fields appear at the top level of the summary's JSON).
    #[serde(default, flatten, skip_serializing_if = "Option::is_none")]
    pub landing: Option<LandingSummary>,
}

/// The first airframe point to touch the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Strike {
    /// The point's name.
    pub point: String,
    /// When (s).
    pub time_s: f64,
}

/// One seat's loads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeatSummary {
    /// Seat name.
    pub name: String,
    /// Peak acceleration along the spine axis (g, up positive).
    pub peak_g: f64,
    /// When (s).
    pub peak_time_s: f64,
}

/// Energy bookkeeping of the whole landing (J): with exact integration
/// `kinetic + potential + gas work + contact work + friction = initial + canopy work`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LandingEnergy {
    /// Kinetic plus potential energy at touch-down (J).
    pub initial_j: f64,
    /// Kinetic (translation and rotation) plus potential energy at the end (J).
    pub final_j: f64,
    /// Work done by the bags' gas on the body, `−∫Σ F_s·v_s dt` (J).
    pub gas_work_j: f64,
    /// Work done by the contacts' normal forces (J).
    pub contact_work_j: f64,
    /// Energy dissipated by friction (J, ≥ 0).
    pub friction_j: f64,
    /// Work done on the body by the canopy's pull after touch-down (J, either sign; 0
    /// without a canopy).
    #[serde(default)]
    pub canopy_work_j: f64,
    /// `initial + canopy − (final + gas + contact + friction)`, relative to `initial` (–).
    pub residual: f64,
}

/// The landing's results (rigid-body designs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LandingSummary {
    /// Largest pitch from level, either way (degrees).
    pub max_pitch_deg: f64,
    /// When (s).
    pub max_pitch_time_s: f64,
    /// Largest roll from level, either way (degrees).
    pub max_roll_deg: f64,
    /// When (s).
    pub max_roll_time_s: f64,
    /// True when the CG passed outside the support polygon and the body kept going over (it
    /// ended beyond it, or tilted past 90°).
    pub tipped_over: bool,
    /// Smallest signed distance of the CG's projection (along gravity) inside the support
    /// polygon of every bag strip and airframe point (m); negative: it went outside.
    pub tip_margin_m: f64,
    /// The first airframe point to strike the ground, and when; `None`: no strike.
    pub strike: Option<Strike>,
    /// Horizontal CG travel from touch-down to the end of the landing (m).
    pub slide_m: f64,
    /// Horizontal speed of the CG at the end of the landing (m/s).
    pub end_ground_speed_mps: f64,
    /// Largest peak over the seats (g); the CG's peak when there is no seat.
    pub seat_peak_g: f64,
    /// Per seat.
    pub seats: Vec<SeatSummary>,
    /// End of the landing (s): the stroke's end plus the settling time, or the tip-over.
    pub landing_end_time_s: f64,
    /// Energy bookkeeping.
    pub landing_energy: LandingEnergy,
    /// The canopy's pull after touch-down, for designs with `landing.canopy`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub canopy: Option<CanopySummary>,
}

/// The rescue canopy's pull on the body after touch-down.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CanopySummary {
    /// Largest horizontal pull at the risers (N).
    pub peak_force_n: f64,
    /// When (s).
    pub peak_force_time_s: f64,
    /// Work done on the body by the pull (J, either sign).
    pub work_j: f64,
    /// When the riser release fired (s); `None`: it did not (none set, or after the end).
    pub released_time_s: Option<f64>,
}

/// A complete run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Summary values and checks.
    pub summary: Summary,
    /// Time series (empty when the run was asked for a summary only).
    pub trace: Trace,
    /// Events in time order.
    pub events: Vec<Event>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_rows_pick_the_uniform_points_once_each() {
        let trace = Trace {
            // Grid points at k·0.1 with events at 0.15 and 0.2 (twice: an event on the grid).
            time_s: vec![0.0, 0.1, 0.15, 0.2, 0.2, 0.30000000000000004, 0.31],
            ..Trace::default()
        };
        assert_eq!(trace.interval_rows(0.1), vec![0, 1, 3, 5]);
        assert!(trace.interval_rows(0.0).is_empty());
        assert!(trace.interval_rows(f64::NAN).is_empty());
        // Rows past the end are skipped: the header only.
        assert_eq!(trace.to_csv_rows([99]).lines().count(), 1);
    }
}
