//! The output table: every number a run reports, once, with its key, label, symbol, unit,
//! description, source, display resolution and the getter that reads it from a run. The
//! mirror of the parameter table ([`crate::document::catalog`]) on the results side.
//!
//! The results panel, the sweep (its kept metrics, table columns and CSV), the dispersion's
//! outputs, the reference cases' expected quantities, `airbag simulate --json`'s top-level
//! numbers, Dakota's and `airbag eval`'s responses, `airbag outputs` and `docs/outputs.md` all
//! read it.
//!
//! # Keys
//!
//! An output of the whole run has a plain key (`peak_g`, `energy.work_j`, `canopy.work_j`);
//! one per bag, vent, seat or criterion is written with its owner in brackets, by index or by
//! name: `bags[0].peak_pressure_pa`, `bags[main].vents[lid].burst_time_s`,
//! `seats[pilot].peak_g`, `checks[max_g].value`. [`TABLE`] lists the outputs with the generic
//! keys (`bags[B].peak_pressure_pa`); [`expand`] gives the instances a run has, [`parse`]
//! reads a key, [`values`] every value of a run with its key.
//!
//! ```
//! use airbag_core::run::outputs::{self, PEAK_G};
//! let run = airbag_core::simulate(&airbag_core::Design::default()).unwrap();
//! assert_eq!(PEAK_G.read(&run.summary), Some(run.summary.peak_g));
//! let q = outputs::parse("bags[0].peak_pressure_pa").unwrap();
//! assert_eq!(q.value(&run.summary, Some(&run.trace)), Some(run.summary.bags[0].peak_pressure_pa));
//! ```
//!
//! # For scripts and bindings
//!
//! The public API, for a caller that lists outputs and reads them from runs (the Python
//! bindings among them):
//!
//! - [`TABLE`]: every [`Output`] with its [`Output::generic_key`], [`Output::name`], unit,
//!   description, source, [`Output::scope`] and whether it needs a landing section
//!   ([`Output::landing_only`]) or the trace ([`Output::needs_trace`]);
//! - [`value`]: one value of a run by key; [`parse`] checks a key once and
//!   [`Query::value_of`] reads it from each run;
//! - [`values`]: every value a run has, with its key; [`expand`] and [`instances`] the
//!   instances without their values;
//! - [`Output::shown`]: a value as displays show it (the resolution rule below).
//!
//! # Resolution
//!
//! Each output has a resolution (in its unit): the finest value worth showing. A value whose
//! magnitude is below it is rounding noise of a quantity that is zero (the roll of a symmetric
//! design, a stroke at touch-down) and is shown as 0 ([`Output::shown`]). The rule: 10⁻⁹ of the
//! unit's everyday magnitude in these runs (1 m, 10 g, 100 kPa, 100 kJ, 100°, 10 kg, 10 kN,
//! 1 s, 10 m/s, 1), which is about 10⁷ times the rounding error of a double at that magnitude
//! (2.2·10⁻¹⁶ of it) and far below the last digit any report prints. Data (JSON, CSV, the
//! reference cases) always carry the exact values; only displays apply the resolution.

use crate::physics::spine::{DriResponse, SpineModel, dri_response};
use crate::run::results::{
    BagSummary, Check, LandingSummary, Run, SeatSummary, Summary, Trace, VentSummary,
};
use std::fmt::Write as _;
use thiserror::Error;

/// Where an output lives, which sets how its key is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// Once per run: the key is the field, e.g. `peak_g`.
    Run,
    /// Once per bag: `bags[B].FIELD`, `B` the bag's index or name.
    Bag,
    /// Once per vent: `bags[B].vents[V].FIELD`.
    Vent,
    /// Once per crew seat of a rigid-body design: `seats[S].FIELD`.
    Seat,
    /// Once per criterion checked: `checks[K].FIELD`, `K` the check's key (`max_g`, ...).
    Check,
}

/// How an output is read from a run; `None` where the run has no such value (a vent that
/// never opened has no burst time, a run without a trace no DRI).
#[derive(Clone, Copy)]
pub enum Read {
    /// A number of the summary.
    Summary(fn(&Summary) -> Option<f64>),
    /// A number of the landing's summary (rigid-body designs only).
    Landing(fn(&LandingSummary) -> Option<f64>),
    /// A number computed from the trace (nothing for a run without one).
    Trace(fn(&Trace) -> Option<f64>),
    /// A number of each bag's summary.
    Bag(fn(&BagSummary) -> Option<f64>),
    /// A number of each vent's summary.
    Vent(fn(&VentSummary) -> Option<f64>),
    /// A number of each seat's summary (rigid-body designs only).
    Seat(fn(&SeatSummary) -> Option<f64>),
    /// A number of each check.
    Check(fn(&Check) -> f64),
}

impl std::fmt::Debug for Read {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Read::Summary(_) => "Summary(..)",
            Read::Landing(_) => "Landing(..)",
            Read::Trace(_) => "Trace(..)",
            Read::Bag(_) => "Bag(..)",
            Read::Vent(_) => "Vent(..)",
            Read::Seat(_) => "Seat(..)",
            Read::Check(_) => "Check(..)",
        })
    }
}

/// One output quantity: what it is, and how to read it.
#[derive(Clone, Copy, Debug)]
pub struct Output {
    /// The key (a field under its owner for per-bag, per-vent, per-seat and per-check outputs:
    /// `peak_pressure_pa` of `bags[B].peak_pressure_pa`).
    pub key: &'static str,
    /// Short label for people, as the results panel names the row.
    pub label: &'static str,
    /// The symbol, as the paper writes it ("" when none).
    pub symbol: &'static str,
    /// SI unit (`–` for a pure number).
    pub unit: &'static str,
    /// What it is, how it is defined.
    pub description: &'static str,
    /// Where its definition comes from.
    pub source: &'static str,
    /// The finest value worth showing, in `unit` (see the module's "Resolution").
    pub resolution: f64,
    /// A whole number (a count): JSON writes it without a decimal point.
    pub count: bool,
    /// A top-level key of `airbag simulate --json`.
    pub json: bool,
    /// The output that says when this one happened (the peak's time), if there is one.
    pub at: Option<&'static Output>,
    /// How it is read.
    pub read: Read,
}

/// The resolution of each unit (the module's "Resolution" rule), in that unit.
pub mod resolution {
    /// g (everyday 10 g).
    pub const G: f64 = 1e-8;
    /// Pa (100 kPa).
    pub const PA: f64 = 1e-4;
    /// s (1 s).
    pub const S: f64 = 1e-9;
    /// J (100 kJ).
    pub const J: f64 = 1e-4;
    /// m (1 m).
    pub const M: f64 = 1e-9;
    /// m/s (10 m/s).
    pub const MPS: f64 = 1e-8;
    /// A pure number (1).
    pub const ONE: f64 = 1e-9;
    /// kg (10 kg).
    pub const KG: f64 = 1e-8;
    /// Degrees (100°).
    pub const DEG: f64 = 1e-7;
    /// N (10 kN).
    pub const N: f64 = 1e-5;

    /// The resolution of a quantity in the SI unit `unit` as the table writes it (`m`, `°`,
    /// `–`, ...), for displays of values that are not outputs (a trace at the time cursor);
    /// 0 for a unit the table has no rule for.
    pub fn of(unit: &str) -> f64 {
        match unit {
            "g" => G,
            "Pa" => PA,
            "s" => S,
            "J" => J,
            "m" => M,
            "m/s" => MPS,
            "–" | "-" | "" => ONE,
            "kg" => KG,
            "°" => DEG,
            "N" => N,
            _ => 0.0,
        }
    }
}

use resolution as res;

/// A row of the run's summary, in its unit with the unit's resolution.
macro_rules! row {
    ($key:expr, $label:expr, $symbol:expr, $unit:expr, $res:expr, $read:expr, $desc:expr, $src:expr) => {
        Output {
            key: $key,
            label: $label,
            symbol: $symbol,
            unit: $unit,
            description: $desc,
            source: $src,
            resolution: $res,
            count: false,
            json: false,
            at: None,
            read: $read,
        }
    };
}

/// The paper the model follows.
const PAPER: &str = "Hájek, Grim & Popela (2023)";
/// The workbench's own definition.
const WORKBENCH: &str = "workbench definition";

/// Peak payload deceleration `n_max`.
pub const PEAK_G: Output = Output {
    json: true,
    at: Some(&PEAK_G_TIME),
    ..row!(
        "peak_g",
        "Peak deceleration",
        "n_max",
        "g",
        res::G,
        Read::Summary(|s| Some(s.peak_g)),
        "The largest upward acceleration of the payload over the stroke, in g (up positive): what the occupants feel.",
        "paper section 1.10 (criterion 15 g)"
    )
};

/// When `n_max` happened.
pub const PEAK_G_TIME: Output = Output {
    json: true,
    ..row!(
        "peak_g_time_s",
        "Time of the peak deceleration",
        "",
        "s",
        res::S,
        Read::Summary(|s| Some(s.peak_g_time_s)),
        "When the peak deceleration n_max happened, from touch-down.",
        PAPER
    )
};

/// Lowest payload acceleration during the stroke `n_min`.
pub const MIN_G: Output = Output {
    json: true,
    ..row!(
        "min_g",
        "Lowest acceleration",
        "n_min",
        "g",
        res::G,
        Read::Summary(|s| Some(s.min_g)),
        "The lowest payload acceleration during the stroke (g); −1 is free fall.",
        "paper section 1.12 (criterion n_min)"
    )
};

/// Largest gauge pressure in any bag `p_max`.
pub const PEAK_PRESSURE: Output = Output {
    json: true,
    at: Some(&PEAK_PRESSURE_TIME),
    ..row!(
        "peak_pressure_pa",
        "Peak pressure",
        "p_max",
        "Pa",
        res::PA,
        Read::Summary(|s| Some(s.peak_pressure_pa)),
        "The largest gauge pressure in any bag over the run (the JSON's peak_pressure_bag names the bag).",
        PAPER
    )
};

/// When `p_max` happened.
pub const PEAK_PRESSURE_TIME: Output = Output {
    json: true,
    ..row!(
        "peak_pressure_time_s",
        "Time of the peak pressure",
        "",
        "s",
        res::S,
        Read::Summary(|s| Some(s.peak_pressure_time_s)),
        "When the largest gauge pressure happened, from touch-down.",
        PAPER
    )
};

/// Work done by the bags on the payload over the stroke `W`.
pub const WORK: Output = Output {
    json: true,
    ..row!(
        "work_j",
        "Work W",
        "W",
        "J",
        res::J,
        Read::Summary(|s| Some(s.work_j)),
        "W: the work the airbags did on the payload over the stroke, W = −∫F·v dt. The paper's sweep ranks designs by it.",
        "paper section 1.12"
    )
};

/// The ideal absorber's work at the g limit over the same stroke.
pub const IDEAL_WORK: Output = Output {
    json: true,
    ..row!(
        "ideal_work_j",
        "Ideal absorber's work",
        "W_ideal",
        "J",
        res::J,
        Read::Summary(|s| Some(s.ideal_work_j)),
        "The work of an ideal absorber holding exactly the g limit over the same stroke: W_ideal = m·g·n_limit·(h0 − h_end).",
        "paper section 2.4 (W_TMAX)"
    )
};

/// `W / W_ideal`.
pub const WORK_RATIO: Output = Output {
    json: true,
    ..row!(
        "work_ratio",
        "W / ideal absorber",
        "",
        "–",
        res::ONE,
        Read::Summary(|s| Some(s.work_ratio)),
        "W relative to an ideal absorber holding exactly the g limit over the same stroke, W / W_ideal.",
        "paper section 2.4 (W_TMAX)"
    )
};

/// Absorber efficiency against the run's own peak.
pub const EFFICIENCY: Output = Output {
    json: true,
    ..row!(
        "efficiency",
        "Efficiency",
        "",
        "–",
        res::ONE,
        Read::Summary(|s| Some(s.efficiency)),
        "W / (m·g·n_max·(h0 − h_end)): how square the deceleration pulse is against its own peak (1 is a square pulse).",
        WORKBENCH
    )
};

/// The g level of the time above the threshold.
pub const G_THRESHOLD: Output = Output {
    json: true,
    ..row!(
        "g_threshold",
        "g threshold",
        "",
        "g",
        res::G,
        Read::Summary(|s| Some(s.g_threshold)),
        "The g level the time above the threshold is counted against (the design's criteria.g_threshold).",
        "paper section 1.10: 15 g"
    )
};

/// Time spent above the g threshold during the stroke.
pub const TIME_ABOVE_THRESHOLD: Output = Output {
    json: true,
    ..row!(
        "time_above_threshold_s",
        "Time above the g threshold",
        "",
        "s",
        res::S,
        Read::Summary(|s| Some(s.time_above_threshold_s)),
        "Time the deceleration spent above the g threshold during the stroke.",
        "paper section 1.10 after Pesman & Eiband (1956): at most 0.04 s above 15 g"
    )
};

/// Stroke end time.
pub const END_TIME: Output = Output {
    json: true,
    ..row!(
        "end_time_s",
        "End time",
        "",
        "s",
        res::S,
        Read::Summary(|s| Some(s.end_time_s)),
        "When the stroke ended: the payload stopped (v = 0), reached the bottom-out height, or the time limit was reached.",
        "workbench definition of the end of the stroke (the paper gives none)"
    )
};

/// Payload height at the end of the stroke `s_end`.
pub const END_HEIGHT: Output = Output {
    json: true,
    ..row!(
        "end_height_m",
        "End height s_end",
        "s_end",
        "m",
        res::M,
        Read::Summary(|s| Some(s.end_height_m)),
        "Payload height (the bags' height) when the stroke ended.",
        "paper section 1.12 (criterion s_end < 0.1 m)"
    )
};

/// Payload velocity at the end of the stroke `v_end`.
pub const END_VELOCITY: Output = Output {
    json: true,
    ..row!(
        "end_velocity_mps",
        "End velocity v_end",
        "v_end",
        "m/s",
        res::MPS,
        Read::Summary(|s| Some(s.end_velocity_mps)),
        "Payload velocity when the stroke ended (up positive; negative: still falling).",
        "paper section 1.12"
    )
};

/// End-of-stroke speed `|v_end|`.
pub const END_SPEED: Output = row!(
    "end_speed_mps",
    "End speed |v_end|",
    "|v_end|",
    "m/s",
    res::MPS,
    Read::Summary(|s| Some(s.end_velocity_mps.abs())),
    "The payload's speed when the stroke ended, |v_end|: what the end-speed criterion limits (a secondary impact).",
    "paper section 1.12 (criterion |v_end| < 2 m/s)"
);

/// Stroke `h0 − h_end`.
pub const STROKE: Output = Output {
    json: true,
    ..row!(
        "stroke_m",
        "Stroke",
        "",
        "m",
        res::M,
        Read::Summary(|s| Some(s.stroke_m)),
        "How far the payload travelled down over the stroke, h0 − h_end.",
        PAPER
    )
};

/// Largest upward speed after the stop.
pub const REBOUND_SPEED: Output = Output {
    json: true,
    ..row!(
        "rebound_speed_mps",
        "Rebound speed",
        "",
        "m/s",
        res::MPS,
        Read::Summary(|s| s.rebound_speed_mps),
        "The largest upward speed after the stop, when the run went on past it (solver.run_past_stop).",
        WORKBENCH
    )
};

/// Lid reopenings during the stroke.
pub const LID_REOPENINGS: Output = Output {
    json: true,
    count: true,
    ..row!(
        "lid_reopenings",
        "Lid reopenings",
        "",
        "–",
        res::ONE,
        Read::Summary(|s| Some(f64::from(s.lid_reopenings))),
        "How often a lid shut and reopened while the bag still stroked, over all vents: the oscillation the paper's sweep filters out.",
        "paper section 1.12"
    )
};

/// `W` as the energy book integrates it.
pub const ENERGY_WORK: Output = row!(
    "energy.work_j",
    "Energy book: work",
    "",
    "J",
    res::J,
    Read::Summary(|s| Some(s.energy.work_j)),
    "W = −∫F·v dt, integrated alongside the motion (the energy book's copy of the work).",
    WORKBENCH
);

/// The payload's kinetic and potential energy lost over the stroke.
pub const ENERGY_PAYLOAD: Output = row!(
    "energy.payload_energy_lost_j",
    "Energy book: payload's loss",
    "",
    "J",
    res::J,
    Read::Summary(|s| Some(s.energy.payload_energy_lost_j)),
    "ΔKE + ΔPE lost by the payload: ½·m·(v1² − v_end²) + m·g·(h0 − h_end). Equals the work when the integration is exact.",
    WORKBENCH
);

/// The gas-side work.
pub const ENERGY_GAS: Output = row!(
    "energy.gas_work_j",
    "Energy book: gas-side work",
    "",
    "J",
    res::J,
    Read::Summary(|s| Some(s.energy.gas_work_j)),
    "Σ ∫(p − p_atm)·(−dV) = Σ [ΔU + H_vented + p_atm·ΔV] over the bags: the work from the gas's side.",
    WORKBENCH
);

/// The spine's response to the run's trace: the default spine model driven by the bag force
/// per unit mass `(n + 1)·g`, held for one damped period after the trace ends (the input of
/// `sizing::crew`'s DRI). `None` for a run without a trace.
pub fn trace_dri(trace: &Trace) -> Option<DriResponse> {
    if trace.is_empty() {
        return None;
    }
    let spine = SpineModel::default();
    let a: Vec<f64> = trace.accel_g.iter().map(|n| n + 1.0).collect();
    Some(dri_response(
        &trace.time_s,
        &a,
        spine,
        spine.damped_period_s(),
    ))
}

/// Dynamic Response Index of the spine.
pub const DRI: Output = Output {
    json: true,
    ..row!(
        "dri",
        "Dynamic Response Index",
        "DRI",
        "–",
        res::ONE,
        Read::Trace(|t| trace_dri(t).map(|r| r.dri)),
        "DRI = ω²·δ_max/g of the lumped spine model (ω = 52.9 rad/s, ζ = 0.224) driven by the bag force per unit mass (n + 1)·g, held one damped period after the trace. Needs the trace.",
        "Stech & Payne (1969); limit 18 after MIL-S-9479"
    )
};

/// Largest spinal compression of the DRI's model.
pub const SPINE_COMPRESSION: Output = Output {
    json: true,
    ..row!(
        "max_spine_compression_m",
        "Largest spinal compression",
        "δ_max",
        "m",
        res::M,
        Read::Trace(|t| trace_dri(t).map(|r| r.max_compression_m)),
        "δ_max of the DRI's spine model. Needs the trace.",
        "Stech & Payne (1969)"
    )
};

/// Largest pitch from level.
pub const MAX_PITCH: Output = Output {
    json: true,
    at: Some(&MAX_PITCH_TIME),
    ..row!(
        "max_pitch_deg",
        "Max pitch",
        "θ_max",
        "°",
        res::DEG,
        Read::Landing(|l| Some(l.max_pitch_deg)),
        "The largest pitch from level, nose up or down, over the stroke and the settling time.",
        WORKBENCH
    )
};

/// When the pitch was largest.
pub const MAX_PITCH_TIME: Output = Output {
    json: true,
    ..row!(
        "max_pitch_time_s",
        "Time of the max pitch",
        "",
        "s",
        res::S,
        Read::Landing(|l| Some(l.max_pitch_time_s)),
        "When the pitch from level was largest.",
        WORKBENCH
    )
};

/// Largest roll from level.
pub const MAX_ROLL: Output = Output {
    json: true,
    at: Some(&MAX_ROLL_TIME),
    ..row!(
        "max_roll_deg",
        "Max roll",
        "φ_max",
        "°",
        res::DEG,
        Read::Landing(|l| Some(l.max_roll_deg)),
        "The largest roll (bank) from level, either wing down.",
        WORKBENCH
    )
};

/// When the roll was largest.
pub const MAX_ROLL_TIME: Output = Output {
    json: true,
    ..row!(
        "max_roll_time_s",
        "Time of the max roll",
        "",
        "s",
        res::S,
        Read::Landing(|l| Some(l.max_roll_time_s)),
        "When the roll from level was largest.",
        WORKBENCH
    )
};

/// Smallest margin of the CG inside the support polygon.
pub const TIP_MARGIN: Output = Output {
    json: true,
    ..row!(
        "tip_margin_m",
        "Tip-over margin",
        "",
        "m",
        res::M,
        Read::Landing(|l| Some(l.tip_margin_m)),
        "The smallest distance of the CG's ground projection inside the support polygon of the bags and airframe points (negative: it went outside).",
        WORKBENCH
    )
};

/// Horizontal CG travel.
pub const SLIDE: Output = Output {
    json: true,
    ..row!(
        "slide_m",
        "Slide",
        "",
        "m",
        res::M,
        Read::Landing(|l| Some(l.slide_m)),
        "How far the CG travelled over the ground from touch-down to the end of the landing.",
        WORKBENCH
    )
};

/// Ground speed at the end of the landing.
pub const END_GROUND_SPEED: Output = Output {
    json: true,
    ..row!(
        "end_ground_speed_mps",
        "End ground speed",
        "",
        "m/s",
        res::MPS,
        Read::Landing(|l| Some(l.end_ground_speed_mps)),
        "The CG's horizontal speed at the end of the landing.",
        WORKBENCH
    )
};

/// Largest peak over the seats.
pub const SEAT_PEAK_G: Output = Output {
    json: true,
    ..row!(
        "seat_peak_g",
        "Seat peak",
        "",
        "g",
        res::G,
        Read::Landing(|l| Some(l.seat_peak_g)),
        "The largest peak acceleration over the crew seats, along the seat's spine axis (the CG's peak when there is no seat).",
        WORKBENCH
    )
};

/// End of the landing.
pub const LANDING_END_TIME: Output = Output {
    json: true,
    ..row!(
        "landing_end_time_s",
        "Landing end",
        "",
        "s",
        res::S,
        Read::Landing(|l| Some(l.landing_end_time_s)),
        "End of the landing: the stroke's end plus the settling time, or the tip-over.",
        WORKBENCH
    )
};

/// When the first airframe point struck the ground.
pub const STRIKE_TIME: Output = row!(
    "strike.time_s",
    "Airframe strike",
    "",
    "s",
    res::S,
    Read::Landing(|l| l.strike.as_ref().map(|s| s.time_s)),
    "When the first airframe point (propeller tip, tail, wing tip …) touched the ground; none: no strike.",
    WORKBENCH
);

/// The canopy's largest pull after touch-down.
pub const CANOPY_PEAK_FORCE: Output = Output {
    at: Some(&CANOPY_PEAK_FORCE_TIME),
    ..row!(
        "canopy.peak_force_n",
        "Canopy peak pull",
        "",
        "N",
        res::N,
        Read::Landing(|l| l.canopy.as_ref().map(|c| c.peak_force_n)),
        "The largest horizontal pull of the rescue canopy at the risers after touch-down (designs with landing.canopy).",
        WORKBENCH
    )
};

/// When the canopy pulled hardest.
pub const CANOPY_PEAK_FORCE_TIME: Output = row!(
    "canopy.peak_force_time_s",
    "Time of the canopy's peak pull",
    "",
    "s",
    res::S,
    Read::Landing(|l| l.canopy.as_ref().map(|c| c.peak_force_time_s)),
    "When the canopy's pull was largest.",
    WORKBENCH
);

/// The canopy's work on the body.
pub const CANOPY_WORK: Output = row!(
    "canopy.work_j",
    "Canopy work",
    "",
    "J",
    res::J,
    Read::Landing(|l| l.canopy.as_ref().map(|c| c.work_j)),
    "Work the canopy's pull did on the body over the landing: positive when it dragged the body along, negative when it held back a body sliding faster than the wind.",
    WORKBENCH
);

/// When the riser release fired.
pub const CANOPY_RELEASED_TIME: Output = row!(
    "canopy.released_time_s",
    "Canopy release",
    "",
    "s",
    res::S,
    Read::Landing(|l| l.canopy.as_ref().and_then(|c| c.released_time_s)),
    "When the riser release cut the canopy away; none: no release set, or set after the end of the landing.",
    WORKBENCH
);

/// The landing energy book's entries, one row each.
macro_rules! landing_energy {
    ($name:ident, $key:expr, $label:expr, $unit:expr, $res:expr, $field:ident, $desc:expr) => {
        #[doc = $desc]
        pub const $name: Output = row!(
            $key,
            $label,
            "",
            $unit,
            $res,
            Read::Landing(|l| Some(l.landing_energy.$field)),
            $desc,
            WORKBENCH
        );
    };
}

landing_energy!(
    LANDING_ENERGY_INITIAL,
    "landing_energy.initial_j",
    "Landing energy at touch-down",
    "J",
    res::J,
    initial_j,
    "Kinetic plus potential energy of the body at touch-down."
);
landing_energy!(
    LANDING_ENERGY_FINAL,
    "landing_energy.final_j",
    "Landing energy left",
    "J",
    res::J,
    final_j,
    "Kinetic (translation and rotation) plus potential energy at the end of the landing."
);
landing_energy!(
    LANDING_ENERGY_GAS,
    "landing_energy.gas_work_j",
    "Landing gas work",
    "J",
    res::J,
    gas_work_j,
    "Work done by the bags' gas on the body over the landing, −∫Σ F_s·v_s dt."
);
landing_energy!(
    LANDING_ENERGY_CONTACT,
    "landing_energy.contact_work_j",
    "Landing contact work",
    "J",
    res::J,
    contact_work_j,
    "Work done by the ground contacts' normal forces over the landing."
);
landing_energy!(
    LANDING_ENERGY_FRICTION,
    "landing_energy.friction_j",
    "Landing friction loss",
    "J",
    res::J,
    friction_j,
    "Energy dissipated by friction over the landing (≥ 0)."
);
landing_energy!(
    LANDING_ENERGY_CANOPY,
    "landing_energy.canopy_work_j",
    "Landing canopy work",
    "J",
    res::J,
    canopy_work_j,
    "Work done on the body by the canopy's pull after touch-down (0 without a canopy)."
);
landing_energy!(
    LANDING_ENERGY_RESIDUAL,
    "landing_energy.residual",
    "Landing energy residual",
    "–",
    0.0,
    residual,
    "(initial + canopy − (final + gas + contact + friction)) / initial: 0 for exact integration; its small size is the point, so it has no resolution."
);

/// A bag's peak gauge pressure.
pub const BAG_PEAK_PRESSURE: Output = Output {
    at: Some(&BAG_PEAK_PRESSURE_TIME),
    ..row!(
        "peak_pressure_pa",
        "Peak pressure",
        "",
        "Pa",
        res::PA,
        Read::Bag(|b| Some(b.peak_pressure_pa)),
        "The bag's largest gauge pressure over the run.",
        PAPER
    )
};

/// When a bag's pressure peaked.
pub const BAG_PEAK_PRESSURE_TIME: Output = row!(
    "peak_pressure_time_s",
    "Time of the peak pressure",
    "",
    "s",
    res::S,
    Read::Bag(|b| Some(b.peak_pressure_time_s)),
    "When the bag's gauge pressure peaked.",
    PAPER
);

/// A bag's gas mass at touch-down.
pub const BAG_INITIAL_GAS: Output = row!(
    "initial_gas_mass_kg",
    "Gas at touch-down",
    "",
    "kg",
    res::KG,
    Read::Bag(|b| Some(b.initial_gas_mass_kg)),
    "The bag's gas mass at touch-down.",
    PAPER
);

/// A bag's vented gas.
pub const BAG_VENTED: Output = row!(
    "vented_mass_kg",
    "Vented",
    "",
    "kg",
    res::KG,
    Read::Bag(|b| Some(b.vented_mass_kg)),
    "Gas mass the bag vented by the end of the run.",
    PAPER
);

/// When a vent burst open.
pub const VENT_BURST_TIME: Output = row!(
    "burst_time_s",
    "Opened",
    "",
    "s",
    res::S,
    Read::Vent(|v| v.burst_time_s),
    "When the vent burst open (a fixed vent at p_fix-open, a lid's membrane at p_A-open); none: it never opened.",
    "paper section 1.4"
);

/// A vent's vented gas.
pub const VENT_VENTED: Output = row!(
    "vented_mass_kg",
    "Vented",
    "",
    "kg",
    res::KG,
    Read::Vent(|v| Some(v.vented_mass_kg)),
    "Gas mass this vent let out by the end of the run.",
    PAPER
);

/// How often a lid shut.
pub const VENT_LID_CLOSINGS: Output = Output {
    count: true,
    ..row!(
        "lid_closings",
        "Lid closings",
        "",
        "–",
        res::ONE,
        Read::Vent(|v| Some(f64::from(v.lid_closings))),
        "How often the lid shut (the gauge pressure fell to p_A-min); 0 for fixed vents.",
        "paper section 1.4"
    )
};

/// How often a shut lid reopened.
pub const VENT_LID_REOPENINGS: Output = Output {
    count: true,
    ..row!(
        "lid_reopenings",
        "Lid reopenings",
        "",
        "–",
        res::ONE,
        Read::Vent(|v| Some(f64::from(v.lid_reopenings))),
        "How often the shut lid reopened (the gauge pressure rose past p_A-min again); 0 for fixed vents.",
        "paper section 1.12"
    )
};

/// A hinged lid's widest angle.
pub const VENT_MAX_LID_ANGLE: Output = Output {
    at: Some(&VENT_MAX_LID_ANGLE_TIME),
    ..row!(
        "max_lid_angle_deg",
        "Max lid angle",
        "",
        "°",
        res::DEG,
        Read::Vent(|v| v.max_lid_angle_deg),
        "A hinged lid's widest opening angle over the run (its limit θ_max is a stop); none for the other vents.",
        WORKBENCH
    )
};

/// When a hinged lid was open widest.
pub const VENT_MAX_LID_ANGLE_TIME: Output = row!(
    "max_lid_angle_time_s",
    "Time of the max lid angle",
    "",
    "s",
    res::S,
    Read::Vent(|v| v.max_lid_angle_time_s),
    "When the hinged lid was open widest.",
    WORKBENCH
);

/// A seat's peak acceleration.
pub const SEAT_PEAK: Output = Output {
    at: Some(&SEAT_PEAK_TIME),
    ..row!(
        "peak_g",
        "Seat peak",
        "",
        "g",
        res::G,
        Read::Seat(|s| Some(s.peak_g)),
        "This seat's peak acceleration along its spine axis (up positive).",
        WORKBENCH
    )
};

/// When a seat's acceleration peaked.
pub const SEAT_PEAK_TIME: Output = row!(
    "peak_time_s",
    "Time of the seat peak",
    "",
    "s",
    res::S,
    Read::Seat(|s| Some(s.peak_time_s)),
    "When this seat's acceleration peaked.",
    WORKBENCH
);

/// A criterion's value in the run.
pub const CHECK_VALUE: Output = row!(
    "value",
    "Criterion value",
    "",
    "(the check's)",
    0.0,
    Read::Check(|c| c.value),
    "The run's value of the criterion K (max_g, max_end_speed_mps, ... as the design sets them), in the check's unit.",
    "the design's criteria"
);

/// A criterion's limit.
pub const CHECK_LIMIT: Output = row!(
    "limit",
    "Criterion limit",
    "",
    "(the check's)",
    0.0,
    Read::Check(|c| c.limit),
    "The limit of the criterion K, in the check's unit.",
    "the design's criteria"
);

/// Every output, in the order reports list them.
pub const TABLE: &[&Output] = &[
    &PEAK_G,
    &PEAK_G_TIME,
    &MIN_G,
    &PEAK_PRESSURE,
    &PEAK_PRESSURE_TIME,
    &WORK,
    &IDEAL_WORK,
    &WORK_RATIO,
    &EFFICIENCY,
    &G_THRESHOLD,
    &TIME_ABOVE_THRESHOLD,
    &END_TIME,
    &END_HEIGHT,
    &END_VELOCITY,
    &END_SPEED,
    &STROKE,
    &REBOUND_SPEED,
    &LID_REOPENINGS,
    &ENERGY_WORK,
    &ENERGY_PAYLOAD,
    &ENERGY_GAS,
    &DRI,
    &SPINE_COMPRESSION,
    &MAX_PITCH,
    &MAX_PITCH_TIME,
    &MAX_ROLL,
    &MAX_ROLL_TIME,
    &TIP_MARGIN,
    &SLIDE,
    &END_GROUND_SPEED,
    &SEAT_PEAK_G,
    &LANDING_END_TIME,
    &STRIKE_TIME,
    &CANOPY_PEAK_FORCE,
    &CANOPY_PEAK_FORCE_TIME,
    &CANOPY_WORK,
    &CANOPY_RELEASED_TIME,
    &LANDING_ENERGY_INITIAL,
    &LANDING_ENERGY_FINAL,
    &LANDING_ENERGY_GAS,
    &LANDING_ENERGY_CONTACT,
    &LANDING_ENERGY_FRICTION,
    &LANDING_ENERGY_CANOPY,
    &LANDING_ENERGY_RESIDUAL,
    &BAG_PEAK_PRESSURE,
    &BAG_PEAK_PRESSURE_TIME,
    &BAG_INITIAL_GAS,
    &BAG_VENTED,
    &VENT_BURST_TIME,
    &VENT_VENTED,
    &VENT_LID_CLOSINGS,
    &VENT_LID_REOPENINGS,
    &VENT_MAX_LID_ANGLE,
    &VENT_MAX_LID_ANGLE_TIME,
    &SEAT_PEAK,
    &SEAT_PEAK_TIME,
    &CHECK_VALUE,
    &CHECK_LIMIT,
];

impl Output {
    /// Where it lives.
    pub fn scope(&self) -> Scope {
        match self.read {
            Read::Summary(_) | Read::Landing(_) | Read::Trace(_) => Scope::Run,
            Read::Bag(_) => Scope::Bag,
            Read::Vent(_) => Scope::Vent,
            Read::Seat(_) => Scope::Seat,
            Read::Check(_) => Scope::Check,
        }
    }

    /// True for the outputs of the rigid-body landing model: a run of the vertical model has
    /// no value for them.
    pub fn landing_only(&self) -> bool {
        matches!(self.read, Read::Landing(_) | Read::Seat(_))
    }

    /// True when it is computed from the trace (a run without one has no value).
    pub fn needs_trace(&self) -> bool {
        matches!(self.read, Read::Trace(_))
    }

    /// The key with placeholders for its owner, as the docs write it: `peak_g`,
    /// `bags[B].peak_pressure_pa`, `bags[B].vents[V].burst_time_s`, `seats[S].peak_g`,
    /// `checks[K].value`.
    pub fn generic_key(&self) -> String {
        match self.scope() {
            Scope::Run => self.key.to_owned(),
            Scope::Bag => format!("bags[B].{}", self.key),
            Scope::Vent => format!("bags[B].vents[V].{}", self.key),
            Scope::Seat => format!("seats[S].{}", self.key),
            Scope::Check => format!("checks[K].{}", self.key),
        }
    }

    /// The label with its symbol, when the label does not already end with it:
    /// `Peak deceleration n_max`, `Work W`.
    pub fn name(&self) -> String {
        if self.symbol.is_empty() || self.label.ends_with(self.symbol) {
            self.label.to_owned()
        } else {
            format!("{} {}", self.label, self.symbol)
        }
    }

    /// The value of an output of the whole run in `s` (`None` for a per-bag, per-vent,
    /// per-seat or per-check output, for one that needs the trace, and where the run has no
    /// value).
    pub fn read(&self, s: &Summary) -> Option<f64> {
        self.read_run(s, None)
    }

    /// [`Self::read`] with the run's trace, for the outputs computed from it.
    pub fn read_run(&self, s: &Summary, trace: Option<&Trace>) -> Option<f64> {
        match self.read {
            Read::Summary(f) => f(s),
            Read::Landing(f) => s.landing.as_ref().and_then(f),
            Read::Trace(f) => trace.and_then(f),
            _ => None,
        }
    }

    /// `v` as displays show it: 0 when its magnitude is below the resolution (rounding
    /// noise), else `v`.
    pub fn shown(&self, v: f64) -> f64 {
        if v.abs() < self.resolution { 0.0 } else { v }
    }

    /// True when `v` shows as 0 ([`Self::shown`]).
    pub fn is_zero(&self, v: f64) -> bool {
        self.shown(v) == 0.0
    }
}

/// The output whose generic key is `generic` (`peak_g`, `bags[B].vented_mass_kg`).
pub fn by_generic_key(generic: &str) -> Option<&'static Output> {
    TABLE.iter().copied().find(|o| o.generic_key() == generic)
}

/// One output of one owner in a run: what [`expand`] lists and a [`Query`] resolves to.
#[derive(Clone, Copy, Debug)]
pub struct Instance {
    /// The output.
    pub output: &'static Output,
    /// Its owner: bag, vent (bag, vent), seat or check index; `None` for the whole run.
    pub owner: Owner,
}

/// The owner of an [`Instance`], by index into the summary's lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// The whole run.
    Run,
    /// `bags[B]`.
    Bag(usize),
    /// `bags[B].vents[V]`.
    Vent(usize, usize),
    /// `seats[S]` of the landing summary.
    Seat(usize),
    /// `checks[K]`, by position in the summary's checks.
    Check(usize),
}

impl Instance {
    /// The key in `s`, by index (`bags[0].peak_pressure_pa`; a check by its key,
    /// `checks[max_g].value`).
    pub fn key(&self, s: &Summary) -> String {
        let k = self.output.key;
        match self.owner {
            Owner::Run => k.to_owned(),
            Owner::Bag(b) => format!("bags[{b}].{k}"),
            Owner::Vent(b, v) => format!("bags[{b}].vents[{v}].{k}"),
            Owner::Seat(i) => format!("seats[{i}].{k}"),
            Owner::Check(i) => format!(
                "checks[{}].{k}",
                s.checks.get(i).map_or("?", |c| c.key.as_str())
            ),
        }
    }

    /// The owner's name for people: `main`, `main/lid`, the seat's name or the check's label;
    /// empty for the whole run.
    pub fn owner_name(&self, s: &Summary) -> String {
        match self.owner {
            Owner::Run => String::new(),
            Owner::Bag(b) => s.bags.get(b).map_or_else(String::new, |x| x.name.clone()),
            Owner::Vent(b, v) => s
                .bags
                .get(b)
                .and_then(|bag| bag.vents.get(v).map(|x| format!("{}/{}", bag.name, x.name)))
                .unwrap_or_default(),
            Owner::Seat(i) => s
                .landing
                .as_ref()
                .and_then(|l| l.seats.get(i))
                .map_or_else(String::new, |x| x.name.clone()),
            Owner::Check(i) => s.checks.get(i).map_or_else(String::new, |c| c.key.clone()),
        }
    }

    /// Its value in the run (`trace`: the run's trace, for the outputs computed from it).
    pub fn value(&self, s: &Summary, trace: Option<&Trace>) -> Option<f64> {
        match (self.output.read, self.owner) {
            (_, Owner::Run) => self.output.read_run(s, trace),
            (Read::Bag(f), Owner::Bag(b)) => s.bags.get(b).and_then(f),
            (Read::Vent(f), Owner::Vent(b, v)) => s.bags.get(b)?.vents.get(v).and_then(f),
            (Read::Seat(f), Owner::Seat(i)) => s.landing.as_ref()?.seats.get(i).and_then(f),
            (Read::Check(f), Owner::Check(i)) => s.checks.get(i).map(f),
            _ => None,
        }
    }

    /// The value at the time this one happened (its peak's time), when the output has one.
    pub fn at(&self, s: &Summary, trace: Option<&Trace>) -> Option<f64> {
        let at = self.output.at?;
        Instance {
            output: at,
            owner: self.owner,
        }
        .value(s, trace)
    }
}

/// Every instance of `output` in `s`: one for an output of the run (of the vertical model's
/// runs none for a landing output), one per bag, vent, seat or check.
pub fn instances(output: &'static Output, s: &Summary) -> Vec<Instance> {
    let one = |owner| Instance { output, owner };
    match output.scope() {
        Scope::Run if output.landing_only() && s.landing.is_none() => Vec::new(),
        Scope::Run => vec![one(Owner::Run)],
        Scope::Bag => (0..s.bags.len()).map(|b| one(Owner::Bag(b))).collect(),
        Scope::Vent => s
            .bags
            .iter()
            .enumerate()
            .flat_map(|(b, bag)| (0..bag.vents.len()).map(move |v| (b, v)))
            .map(|(b, v)| one(Owner::Vent(b, v)))
            .collect(),
        Scope::Seat => (0..s.landing.as_ref().map_or(0, |l| l.seats.len()))
            .map(|i| one(Owner::Seat(i)))
            .collect(),
        Scope::Check => (0..s.checks.len()).map(|i| one(Owner::Check(i))).collect(),
    }
}

/// Every instance of every output in `s`, in table order.
pub fn expand(s: &Summary) -> Vec<Instance> {
    TABLE.iter().flat_map(|o| instances(o, s)).collect()
}

/// Every value of the run with its key (`peak_g`, `bags[0].vented_mass_kg`,
/// `checks[max_g].value`, ...), in table order; only the values the run has (optional values
/// when present, the trace's with a trace).
pub fn values(s: &Summary, trace: Option<&Trace>) -> Vec<(String, f64)> {
    expand(s)
        .into_iter()
        .filter_map(|i| i.value(s, trace).map(|v| (i.key(s), v)))
        .collect()
}

impl Summary {
    /// Every number of the summary with its key in the output table (`peak_g`,
    /// `bags[0].vented_mass_kg`, `checks[max_g].value`, ...), in table order; optional values
    /// only when present; none of those computed from the trace. For properties over all of
    /// them ("every number is finite") and for comparing runs.
    pub fn numbers(&self) -> Vec<(String, f64)> {
        values(self, None)
    }
}

/// How an owner is selected in a key: by index or by name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selector {
    /// By position.
    Index(usize),
    /// By name (a bag's, vent's or seat's name; a check's key).
    Name(String),
}

impl Selector {
    fn parse(s: &str) -> Self {
        s.parse()
            .map_or_else(|_| Selector::Name(s.to_owned()), Selector::Index)
    }

    fn find<'a, T: 'a>(
        &self,
        items: impl IntoIterator<Item = &'a T>,
        name: impl Fn(&T) -> &str,
    ) -> Option<usize> {
        let mut items = items.into_iter();
        match self {
            Selector::Index(i) => items.nth(*i).map(|_| *i),
            Selector::Name(n) => items.position(|x| name(x) == n),
        }
    }
}

/// A parsed key: an output and how its owner is selected.
#[derive(Clone, Debug)]
pub struct Query {
    /// The output.
    pub output: &'static Output,
    /// The owner's selectors: none for an output of the run, `[bag]`, `[bag, vent]`,
    /// `[seat]` or `[check]`.
    pub owner: Vec<Selector>,
}

/// A key that names no output.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("`{key}` is not an output (`airbag outputs` lists them): {reason}")]
pub struct KeyError {
    /// The key.
    pub key: String,
    /// Why.
    pub reason: String,
}

/// Reads a key: `peak_g`, `bags[0].peak_pressure_pa`, `bags[main].vents[lid].burst_time_s`,
/// `seats[pilot].peak_g`, `checks[max_g].value`.
pub fn parse(key: &str) -> Result<Query, KeyError> {
    let bad = |reason: &str| KeyError {
        key: key.to_owned(),
        reason: reason.to_owned(),
    };
    // `NAME[SEL].` prefixes, each with its selector.
    let mut rest = key.trim();
    let mut owners = Vec::new();
    let mut generic = String::new();
    for (prefix, placeholder) in [
        ("bags[", "bags[B]."),
        ("vents[", "vents[V]."),
        ("seats[", "seats[S]."),
        ("checks[", "checks[K]."),
    ] {
        if let Some(tail) = rest.strip_prefix(prefix) {
            let (sel, after) = tail
                .split_once("].")
                .ok_or_else(|| bad(&format!("`{prefix}` needs a closing `].FIELD`")))?;
            if sel.is_empty() {
                return Err(bad("an empty selector"));
            }
            owners.push(Selector::parse(sel));
            generic.push_str(placeholder);
            rest = after;
        }
    }
    generic.push_str(rest);
    let output = by_generic_key(&generic).ok_or_else(|| bad("no such output"))?;
    Ok(Query {
        output,
        owner: owners,
    })
}

impl Query {
    /// The instance it selects in `s`, if the run has that owner.
    pub fn resolve(&self, s: &Summary) -> Option<Instance> {
        let owner = match (self.output.scope(), self.owner.as_slice()) {
            (Scope::Run, []) => Owner::Run,
            (Scope::Bag, [b]) => Owner::Bag(b.find(&s.bags, |x| x.name.as_str())?),
            (Scope::Vent, [b, v]) => {
                let bi = b.find(&s.bags, |x| x.name.as_str())?;
                Owner::Vent(bi, v.find(&s.bags[bi].vents, |x| x.name.as_str())?)
            }
            (Scope::Seat, [i]) => {
                Owner::Seat(i.find(&s.landing.as_ref()?.seats, |x| x.name.as_str())?)
            }
            (Scope::Check, [i]) => Owner::Check(i.find(&s.checks, |c| c.key.as_str())?),
            _ => return None,
        };
        Some(Instance {
            output: self.output,
            owner,
        })
    }

    /// Its value in the run (`None`: no such owner, or no value).
    pub fn value(&self, s: &Summary, trace: Option<&Trace>) -> Option<f64> {
        self.resolve(s)?.value(s, trace)
    }

    /// [`Self::value`] of a whole run.
    pub fn value_of(&self, run: &Run) -> Option<f64> {
        self.value(&run.summary, Some(&run.trace))
    }
}

/// The value of the output `key` in `run`: `Err` when the key names no output, `Ok(None)`
/// when the run has no such owner (a bag it does not have) or no value (a vent that never
/// opened has no burst time).
pub fn value(run: &Run, key: &str) -> Result<Option<f64>, KeyError> {
    Ok(parse(key)?.value_of(run))
}

/// The table as Markdown: what `docs/outputs.md` holds (`airbag outputs --markdown`).
pub fn markdown() -> String {
    let cell = |s: &str| s.replace('|', "\\|").replace('\n', " ");
    let mut out = String::from(
        "# Outputs\n\n\
         Generated from the output table (`core/src/run/outputs.rs`) by \
         `airbag outputs --markdown > docs/outputs.md`; do not edit (a test fails when this \
         file and the table differ).\n\n\
         Every number a run reports: the results panel, the sweep's metrics and CSV, the \
         dispersion's outputs, the reference cases' expected quantities, the top-level numbers \
         of `airbag simulate --json` and the responses of `airbag dakota` and `airbag eval` \
         read this table. In a key, `B` is a bag, `V` a vent and `S` a seat, each by index or \
         by name (`bags[main].vents[lid].burst_time_s`); `K` is a criterion's key \
         (`checks[max_g].value`). *Landing* outputs exist for designs with a `landing` \
         section (the rigid-body model); *trace* outputs need the run's trace (every run of \
         `simulate`, `dakota`, `eval` and the dispersion has one; the sweep's runs do not). \
         Units are SI; displays show a value below the *resolution* as 0 (rounding noise of a \
         zero), data carry it exactly. *JSON* marks the top-level keys of \
         `airbag simulate --json`; the others are in its nested objects under the same names \
         (`bags`, `vents`, `seats`, `checks`, `energy`, `strike`, `canopy`, \
         `landing_energy`), except `end_speed_mps`, which is `|end_velocity_mps|`.\n\n\
         | key | label | symbol | unit | resolution | needs | JSON | meaning | source |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for o in TABLE {
        let needs = match (o.landing_only(), o.needs_trace()) {
            (true, _) => "landing",
            (_, true) => "trace",
            _ => "",
        };
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} |",
            o.generic_key(),
            cell(o.label),
            cell(o.symbol),
            o.unit,
            if o.resolution > 0.0 {
                format!("{:e}", o.resolution)
            } else {
                String::new()
            },
            needs,
            if o.json { "yes" } else { "" },
            cell(o.description),
            cell(o.source),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::run::simulation::simulate;

    #[test]
    fn keys_are_unique_and_every_row_is_described() {
        let mut seen = std::collections::BTreeSet::new();
        for o in TABLE {
            assert!(seen.insert(o.generic_key()), "{} twice", o.generic_key());
            assert!(!o.label.is_empty() && o.description.len() > 20, "{}", o.key);
            assert!(!o.source.is_empty() && !o.unit.is_empty(), "{}", o.key);
            assert!(o.resolution >= 0.0 && o.resolution < 1e-3, "{}", o.key);
            if o.resolution > 0.0 {
                assert_eq!(
                    o.resolution,
                    resolution::of(o.unit),
                    "{}: its unit's rule",
                    o.key
                );
            }
            if let Some(at) = o.at {
                assert_eq!(at.unit, "s", "{}: its time", o.key);
                assert_eq!(at.scope(), o.scope(), "{}", o.key);
            }
            // Every generic key reads back as itself.
            let q = parse(&o.generic_key().replace("[B]", "[0]").replace("[V]", "[0]"));
            if o.scope() != Scope::Seat && o.scope() != Scope::Check {
                assert_eq!(q.unwrap().output.generic_key(), o.generic_key());
            }
        }
    }

    #[test]
    fn every_instance_reads_back_through_its_key_by_index_and_by_name() {
        for name in [
            "tl-stream.ron",
            "tl-stream-canopy-drag.ron",
            "drop-rig-dynamic-lid.ron",
        ] {
            let d = preset(name).unwrap().unwrap();
            let mut run = simulate(&d).unwrap();
            crate::sizing::crew::append_dri_check(&d, &mut run);
            let s = &run.summary;
            let all = values(s, Some(&run.trace));
            assert!(all.len() > 30, "{name}: {}", all.len());
            for (k, v) in &all {
                assert_eq!(parse(k).unwrap().value_of(&run), Some(*v), "{name}: {k}");
            }
            // By name.
            let bag = &s.bags[0];
            let q = parse(&format!("bags[{}].vented_mass_kg", bag.name)).unwrap();
            assert_eq!(q.value(s, None), Some(bag.vented_mass_kg));
            if let Some(c) = s.checks.first() {
                let q = parse(&format!("checks[{}].limit", c.key)).unwrap();
                assert_eq!(q.value(s, None), Some(c.limit));
            }
            // The trace's outputs need the trace; numbers() has none of them.
            assert_eq!(DRI.read(s), None);
            assert_eq!(
                DRI.read_run(s, Some(&run.trace)),
                Some(crate::sizing::crew::dri(&run))
            );
            assert!(s.numbers().iter().all(|(k, _)| k != "dri"));
            // Landing outputs only for rigid-body designs.
            assert_eq!(MAX_PITCH.read(s).is_some(), d.landing.is_some(), "{name}");
        }
    }

    #[test]
    fn bad_keys_say_why() {
        for k in [
            "colour",
            "bags[0]",
            "bags[].peak_pressure_pa",
            "bags[0].colour",
            "energy",
        ] {
            assert!(parse(k).is_err(), "{k}");
        }
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let run = simulate(&d).unwrap();
        assert_eq!(value(&run, "peak_g"), Ok(Some(run.summary.peak_g)));
        assert!(value(&run, "peak_psi").is_err());
        // A bag the run does not have selects nothing.
        let q = parse("bags[7].peak_pressure_pa").unwrap();
        assert_eq!(q.value(&run.summary, None), None);
        let q = parse("bags[nose].peak_pressure_pa").unwrap();
        assert_eq!(q.value(&run.summary, None), None);
    }

    #[test]
    fn rounding_noise_shows_as_zero() {
        assert_eq!(MAX_ROLL.shown(7.64e-18), 0.0);
        assert_eq!(STROKE.shown(2.220e-16), 0.0);
        assert_eq!(STROKE.shown(-2.220e-16), 0.0);
        assert_eq!(MAX_ROLL.shown(0.5), 0.5);
        // A millimetre stroke and a thousandth of a degree are values, not noise.
        assert_eq!(STROKE.shown(1e-3), 1e-3);
        assert_eq!(MAX_ROLL.shown(1e-3), 1e-3);
        assert!(MAX_ROLL.is_zero(-1e-12));
        // The residual has no floor: its smallness is what it reports.
        assert_eq!(LANDING_ENERGY_RESIDUAL.shown(1e-14), 1e-14);
    }
}
