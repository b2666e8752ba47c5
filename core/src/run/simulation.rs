//! Running a design: integration with event location, end of stroke, trace and summary.
//!
//! Events are located on the integrator's dense output (Illinois false position) and the step
//! is cut there, so discontinuities — a vent bursting open, the end of the stroke — fall on a
//! step boundary:
//! - **vent burst**: the bag's gauge pressure reaches the vent's opening pressure;
//! - **stop**: `v` reaches 0 (end of stroke, `EndReason::Stopped`);
//! - **bottom-out**: `h` reaches `solver.bottom_out_height_m` (`EndReason::BottomedOut`);
//! - in the optional rebound phase: the apex (`v` back to 0), lift-off from the bags
//!   (`h` reaches the initial height), bottom-out, or the time limit.
//!
//! Crossings that only need counting or timing — a lid shutting at `p_A-min` and reopening,
//! the deceleration crossing the g threshold — are located the same way without cutting the
//! step. Peaks of deceleration and pressure are refined between steps by Brent's method
//! on the dense output, so they do not depend on where the steps happen to fall.

use crate::document::design::Design;
use crate::document::validate::Problems;
use crate::physics::discharge::{DischargeModel, EQ10_MAX_RATIO, EQ10_MIN_RATIO};
use crate::physics::hinged_lid::LidMode;
use crate::run::model::{BOTTOM_MARGIN, H, Model, V};
use crate::run::peak::{Peak, locate, peak_max};
use crate::run::results::{
    BagSummary, BagTrace, Check, EndReason, EnergyBalance, Event, EventKind, Run, SolverStats,
    Summary, Trace, VentSummary, VentTrace,
};
use crate::solver::integrator::{DenseStep, IntegratorError, OdeSystem};
use crate::solver::stepper::Stepper;
use thiserror::Error;

/// Why a run produced no result.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SimError {
    /// The design failed validation.
    #[error(transparent)]
    Invalid(#[from] Problems),
    /// The integrator reached `solver.max_steps` accepted steps at simulated time `t` (s).
    #[error(
        "the solver reached its cap of {steps} steps at t = {t:.6} s before the stroke ended (raise solver.max_steps or loosen solver.rtol)"
    )]
    MaxStepsReached {
        /// Simulated time reached (s).
        t: f64,
        /// Steps taken.
        steps: usize,
    },
    /// The integrator failed.
    #[error(transparent)]
    Integrator(#[from] IntegratorError),
}

/// What a run should record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunOptions {
    /// Record the time series (`false` for sweeps: summary only, flat memory).
    pub trace: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self { trace: true }
    }
}

/// Simulates a design with a full trace.
pub fn simulate(design: &Design) -> Result<Run, SimError> {
    simulate_with(design, RunOptions::default())
}

/// Simulates a design. Bags that are scaled copies of each other are simulated as one and
/// split back afterwards ([`crate::run::symmetry`]); the result is the same as without.
pub fn simulate_with(design: &Design, options: RunOptions) -> Result<Run, SimError> {
    Simulator::new().run(design, options)
}

/// Simulates a design bag by bag, without the symmetry reduction (for checking it).
pub fn simulate_unreduced(design: &Design) -> Result<Run, SimError> {
    Simulator::new().run_unreduced(design, RunOptions::default())
}

/// A reusable simulator: it keeps the model, the integrators' stages and every per-run
/// buffer between runs, so that rerunning it (a sweep, an editor replotting on each edit)
/// allocates nothing per step and, in summary mode, only the returned summary per run.
/// Results are the same as [`simulate_with`]'s, bit for bit.
#[derive(Debug, Default)]
pub struct Simulator {
    scratch: Scratch,
    early_exit: bool,
}

impl Simulator {
    /// A simulator with empty buffers (they grow on the first run).
    pub fn new() -> Self {
        Self::default()
    }

    /// Opt-in early exit for searches: when on, a stroke ends as soon as a criterion that can
    /// only get worse has failed — `max_g` (a running maximum), `min_g` (a running minimum) or
    /// `max_time_above_threshold_s` (an accumulating time) — since such a design cannot pass.
    /// Its summary is then that of the stroke so far (`passes` false, a warning says when and
    /// why it stopped); runs that do not fail early are exactly as without. Default off.
    pub fn set_early_exit(&mut self, on: bool) {
        self.early_exit = on;
    }

    /// Validates and simulates a design, as [`simulate_with`].
    pub fn run(&mut self, design: &Design, options: RunOptions) -> Result<Run, SimError> {
        design.validate()?;
        match crate::run::symmetry::reduce(design) {
            Some(red) => {
                let run = self.run_validated(&red.design, options)?;
                Ok(crate::run::symmetry::expand(design, &red, run))
            }
            None => self.run_validated(design, options),
        }
    }

    /// Validates and simulates a design bag by bag, without the symmetry reduction, as
    /// [`simulate_unreduced`] but reusing this simulator's buffers (for checking the
    /// reduction, and for measuring what it saves).
    pub fn run_unreduced(&mut self, design: &Design, options: RunOptions) -> Result<Run, SimError> {
        design.validate()?;
        self.run_validated(design, options)
    }

    /// Simulates a design that has passed validation, bag by bag.
    fn run_validated(&mut self, design: &Design, options: RunOptions) -> Result<Run, SimError> {
        let scratch = std::mem::take(&mut self.scratch);
        let mut sim = Simulation::new(design, options, scratch);
        sim.early_exit = self.early_exit;
        let out = sim.run();
        let out = out.map(|()| sim.finish());
        self.scratch = sim.into_scratch();
        out
    }
}

/// The buffers a [`Simulation`] reuses from one run to the next.
#[derive(Debug, Default)]
struct Scratch {
    model: Model,
    integ: Stepper,
    events: Vec<Event>,
    burst_time: Vec<Option<f64>>,
    lids: Vec<LidState>,
    peak_p: Vec<Peak>,
    prev_dense: DenseStep,
    seg_start: Vec<f64>,
    y1: Vec<f64>,
    buf: Vec<f64>,
    pbuf: Vec<f64>,
    gend: Vec<f64>,
    atol: Vec<f64>,
    end_y: Vec<f64>,
}

/// Which part of the run the payload is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Stroke,
    Rebound,
    /// A rigid-body design after the stroke: followed until `landing_end` (s).
    Landing,
}

/// A discontinuity that cuts the step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Cut {
    Burst {
        bag: usize,
        vent: usize,
    },
    Stop,
    Bottom,
    Apex,
    LiftOff,
    /// Airframe point `k` touched the ground for the first time.
    Strike(usize),
    /// A bag strip of a rigid-body design touched or left the ground, or went flat: the
    /// force law has a kink there.
    Strip,
    /// Hinged lid `l` (in `Model::hinges` order) lifts off its seat, reaches its seat or its
    /// limit, or leaves its limit.
    Lid(usize),
    /// The riser release cuts the canopy away.
    Release,
}

/// Appends to `to` the last point of `from`'s columns (a bag's trace, its vents').
fn repeat_last(from: &BagTrace, to: &mut BagTrace) {
    let last = |v: &Vec<f64>| v.last().copied().unwrap_or(f64::NAN);
    to.gauge_pressure_pa.push(last(&from.gauge_pressure_pa));
    to.volume_m3.push(last(&from.volume_m3));
    to.gas_mass_kg.push(last(&from.gas_mass_kg));
    to.temperature_k.push(last(&from.temperature_k));
    to.mass_flow_kgps.push(last(&from.mass_flow_kgps));
    for (a, b) in from.vents.iter().zip(&mut to.vents) {
        b.area_m2.push(last(&a.area_m2));
        b.mass_flow_kgps.push(last(&a.mass_flow_kgps));
        let closed = crate::physics::orifice::FlowRegime::Closed;
        b.regime.push(a.regime.last().copied().unwrap_or(closed));
    }
}

/// Relative margin within which two bags' peak pressures count as the same peak.
const PEAK_TIE: f64 = 1e-9;

/// Per variable vent: is the lid above `p_A-min`, and has it ever been.
#[derive(Clone, Copy, Debug, Default)]
struct LidState {
    tracking: bool,
    open: bool,
    opened_once: bool,
    closings: u32,
    reopenings: u32,
    stroke_reopenings: u32,
}

struct Simulation<'a> {
    design: &'a Design,
    model: Model,
    options: RunOptions,
    integ: Stepper,
    phase: Phase,
    trace: Trace,
    events: Vec<Event>,
    burst_time: Vec<Option<f64>>,
    lids: Vec<LidState>,
    peak_g: Peak,
    min_g: Peak,
    peak_p: Vec<Peak>,
    peak_up: Peak,
    g_threshold: f64,
    time_above: f64,
    prev_dense: DenseStep,
    /// End of the previous segment (s): the dense step may reach past it if an event cut it.
    prev_end: f64,
    prev_valid: bool,
    seg_start: Vec<f64>,
    /// Scratch for the state at the end of the current segment.
    y1: Vec<f64>,
    buf: Vec<f64>,
    /// Gauge pressures (Pa) at the end of the last segment, the start of the next.
    pbuf: Vec<f64>,
    /// Gauge pressures (Pa) at the end of the step just taken, as the vents' bursts see them
    /// ([`Model::gauge`]), of the bags with a vent still shut (NaN for the others).
    gend: Vec<f64>,
    /// Acceleration (g) at the end of the last segment.
    n_prev: f64,
    atol: Vec<f64>,
    /// Index `k` of the next interval output point, at `k·output_interval_s` (a product, not
    /// a running sum, so the points fall on the grid to the last bit).
    next_output: u64,
    /// End of the stroke: time and reason; the state is in `end_y`.
    stroke_end: Option<(f64, EndReason)>,
    end_y: Vec<f64>,
    /// The state at the end of the run.
    last_y: Vec<f64>,
    eq10_range: Option<(f64, f64)>,
    uses_eq10: bool,
    /// End the stroke as soon as a monotone criterion has failed ([`Simulator::set_early_exit`]).
    early_exit: bool,
    /// The criterion that ended the stroke early, and when (s).
    failed_early: Option<(&'static str, f64)>,
    /// The rigid body's bookkeeping, for rigid-body designs.
    landing: Option<Box<crate::run::landing_watch::Watch>>,
    /// Each hinged lid's largest angle (rad), refined between steps.
    lid_peaks: Vec<Peak>,
}

impl<'a> Simulation<'a> {
    fn new(design: &'a Design, options: RunOptions, sc: Scratch) -> Self {
        let Scratch {
            mut model,
            mut integ,
            mut events,
            mut burst_time,
            mut lids,
            mut peak_p,
            prev_dense,
            seg_start: mut y0,
            mut y1,
            mut buf,
            mut pbuf,
            mut gend,
            mut atol,
            end_y,
        } = sc;
        model.assign(design);
        model.initial_state_into(&mut y0);
        let rtol = design.solver.rtol;
        model.state_scales_into(&mut atol);
        for a in &mut atol {
            *a *= rtol;
        }
        let mut h_max = (model.h0 / model.v1.max(1e-6)).min(design.solver.max_time_s);
        // A Table bag can have a steep segment between flat ones. Where the payload falls
        // freely the error estimate is zero and the step grows, so it could step over such a
        // wall unseen (the invariant tests found a 1 kg payload passing through a sealed bag,
        // its gas books 300 times the work). No step may cross more than half the thinnest
        // segment at the fastest possible speed sqrt(v1² + 2·g·h0).
        if let Some(finest) = design
            .bags
            .iter()
            .filter_map(|b| b.shape.finest_segment())
            .reduce(f64::min)
        {
            let v_top = (model.v1 * model.v1 + 2.0 * model.g * model.h0).sqrt();
            h_max = h_max.min(0.5 * finest / v_top.max(1e-6));
        }
        integ.reset(&model, 0.0, &y0, rtol, &atol, h_max);
        let n = model.dim();
        let nb = model.bags.len();
        pbuf.clear();
        pbuf.resize(nb, 0.0);
        gend.clear();
        gend.resize(nb, f64::NAN);
        let n0 = model.pressures_and_accel(&y0, &mut pbuf);
        peak_p.clear();
        peak_p.extend(pbuf.iter().map(|&p| Peak::new(0.0, p)));
        let uses_eq10 = design
            .bags
            .iter()
            .flat_map(|b| &b.vents)
            .any(|v| *v.discharge() == DischargeModel::PaperEq10);
        events.clear();
        burst_time.clear();
        burst_time.resize(model.vent_count(), None);
        lids.clear();
        lids.resize(model.vent_count(), LidState::default());
        y1.clear();
        y1.resize(n, 0.0);
        buf.clear();
        buf.resize(n, 0.0);
        Self {
            design,
            options,
            integ,
            phase: Phase::Stroke,
            trace: Trace::default(),
            events,
            burst_time,
            lids,
            peak_g: Peak::new(0.0, n0),
            min_g: Peak::new(0.0, -n0),
            peak_p,
            peak_up: Peak::new(0.0, f64::NEG_INFINITY),
            g_threshold: design.criteria.g_threshold,
            time_above: 0.0,
            prev_dense,
            prev_end: 0.0,
            prev_valid: false,
            seg_start: y0,
            y1,
            buf,
            pbuf,
            gend,
            n_prev: n0,
            atol,
            next_output: 0,
            stroke_end: None,
            end_y,
            last_y: Vec::new(),
            eq10_range: None,
            uses_eq10,
            early_exit: false,
            failed_early: None,
            landing: None,
            lid_peaks: vec![Peak::new(0.0, 0.0); model.hinges.len()],
            model,
        }
        .with_landing()
    }

    /// Starts the rigid body's bookkeeping for a rigid-body design.
    fn with_landing(mut self) -> Self {
        if let Some(body) = &self.model.body {
            self.landing = Some(Box::new(crate::run::landing_watch::Watch::new(
                &self.model,
                body,
                &self.seat_start_state(),
            )));
        }
        self
    }

    fn seat_start_state(&self) -> Vec<f64> {
        self.seg_start.clone()
    }

    /// The first criterion among those that can only get worse during the stroke (`max_g`,
    /// `min_g`, `max_time_above_threshold_s`) that has already failed, if any.
    fn failed_so_far(&self) -> Option<&'static str> {
        let k = &self.design.criteria;
        if k.max_g.is_some_and(|l| self.peak_g.best > l) {
            Some("max_g")
        } else if k.min_g.is_some_and(|l| -self.min_g.best < l) {
            Some("min_g")
        } else if k
            .max_time_above_threshold_s
            .is_some_and(|l| self.time_above > l)
        {
            Some("max_time_above_threshold_s")
        } else {
            None
        }
    }

    /// The buffers, for the next run.
    fn into_scratch(self) -> Scratch {
        let mut y1 = self.y1;
        if y1.is_empty() {
            y1 = self.last_y;
        }
        Scratch {
            model: self.model,
            integ: self.integ,
            events: self.events,
            burst_time: self.burst_time,
            lids: self.lids,
            peak_p: self.peak_p,
            prev_dense: self.prev_dense,
            seg_start: self.seg_start,
            y1,
            buf: self.buf,
            pbuf: self.pbuf,
            gend: self.gend,
            atol: self.atol,
            end_y: self.end_y,
        }
    }

    /// Integrates to the end of the run; [`Self::finish`] then makes the result.
    fn run(&mut self) -> Result<(), SimError> {
        let t_max = self.design.solver.max_time_s;
        let max_steps = self.design.solver.max_steps;
        // Vents whose opening pressure is already reached at touch-down open at t = 0.
        let mut y0 = std::mem::take(&mut self.y1);
        y0.copy_from_slice(&self.seg_start);
        self.open_reached_vents(0.0, &y0);
        self.record_trace(0.0, &y0);
        self.y1 = y0;
        if self.design.solver.output_interval_s.is_some() {
            self.next_output = 1;
        }
        loop {
            if self.integ.steps() >= max_steps {
                return Err(SimError::MaxStepsReached {
                    t: self.integ.t(),
                    steps: self.integ.steps(),
                });
            }
            let t0 = self.integ.t();
            let t_lim = self.t_limit(t_max);
            self.integ.step(&self.model, t_lim)?;
            if self.integ.y().iter().any(|v| !v.is_finite()) {
                return Err(IntegratorError::NonFinite { t: self.integ.t() }.into());
            }
            let (t1, cut) = self.find_cut(t0);
            let mut y1 = std::mem::take(&mut self.y1);
            if cut.is_some() {
                self.integ.dense().eval(t1, &mut y1);
            } else {
                y1.copy_from_slice(self.integ.y());
            }
            self.observe_segment(t0, t1, &y1);
            let mut done = false;
            match cut {
                Some(Cut::Burst { bag, vent }) => {
                    self.open_vent(bag, vent, t1, &y1);
                    // Other vents whose opening pressure was reached at the same instant.
                    self.open_reached_vents(t1, &y1);
                }
                Some(Cut::Stop) if self.landing.is_some() => {
                    self.end_stroke(t1, &y1, EndReason::Stopped);
                    self.start_landing_phase(t1, t_max);
                }
                Some(Cut::Bottom) if self.landing.is_some() && self.phase == Phase::Stroke => {
                    self.end_stroke(t1, &y1, EndReason::BottomedOut);
                    self.start_landing_phase(t1, t_max);
                }
                Some(Cut::Strip) => {}
                Some(Cut::Lid(l)) => {
                    self.lid_stop(l, t1, &mut y1);
                    // Other lids at an edge at the same instant (identical bags).
                    self.settle_lids(l, t1, &mut y1);
                }
                Some(Cut::Release) => {
                    y1[self.model.canopy_index()] = 0.0;
                    if let Some(w) = &mut self.landing {
                        w.released = Some(t1);
                    }
                    self.push_event(t1, EventKind::CanopyReleased, None, None);
                }
                Some(Cut::Strike(k)) => {
                    if let Some(w) = &mut self.landing {
                        w.strike(k, t1);
                    }
                    self.push_event(t1, EventKind::Strike(k), None, None);
                }
                Some(Cut::Stop) => {
                    self.end_stroke(t1, &y1, EndReason::Stopped);
                    if self.design.solver.run_past_stop {
                        self.phase = Phase::Rebound;
                        self.peak_up = Peak::new(t1, y1[V].max(0.0));
                    } else {
                        done = true;
                    }
                }
                Some(Cut::Bottom) => {
                    if self.phase == Phase::Stroke {
                        self.end_stroke(t1, &y1, EndReason::BottomedOut);
                    } else {
                        self.push_event(t1, EventKind::EndOfRebound, None, None);
                    }
                    done = true;
                }
                Some(Cut::Apex) | Some(Cut::LiftOff) => {
                    self.push_event(t1, EventKind::EndOfRebound, None, None);
                    done = true;
                }
                None => {}
            }
            if !done
                && self.early_exit
                && self.phase == Phase::Stroke
                && let Some(key) = self.failed_so_far()
            {
                self.failed_early = Some((key, t1));
                self.end_stroke(t1, &y1, EndReason::TimeLimit);
                done = true;
            }
            let over = self.landing.as_ref().is_some_and(|w| w.beyond_recovery());
            if !done && over && self.phase == Phase::Stroke {
                self.end_stroke(t1, &y1, EndReason::TippedOver);
                self.push_event(t1, EventKind::EndOfLanding, None, None);
                done = true;
            }
            if !done && self.phase == Phase::Landing {
                let settled = self.landing.as_ref().is_some_and(|w| w.settled());
                if over || settled || t1 >= t_lim {
                    self.push_event(t1, EventKind::EndOfLanding, None, None);
                    done = true;
                }
            }
            if !done && t1 >= t_max {
                if self.phase == Phase::Stroke {
                    self.end_stroke(t1, &y1, EndReason::TimeLimit);
                } else {
                    self.push_event(t1, EventKind::EndOfRebound, None, None);
                }
                done = true;
            }
            if done {
                // Extremes held by the run's last sample may lie inside its last segment.
                self.refine_landing_tail();
            }
            // A vent whose bag has reached its opening pressure by the step's end without a
            // crossing inside the step (the step ended within `BURST_TOLERANCE` below it, or
            // the loads' rounding of the pressure at the step's start was already at it) opens
            // here: rounding never keeps a vent shut.
            let opened = !done
                && match cut {
                    // `y1` is the step's end, where the cut search took the gauge pressures.
                    None => self.open_reached_at_step_end(t1, &y1),
                    Some(_) => self.open_reached_vents(t1, &y1),
                };
            let step_point = self.design.solver.output_interval_s.is_none();
            if step_point || cut.is_some() || done {
                self.record_trace(t1, &y1);
            }
            if cut.is_some() || opened {
                self.integ.restart(&self.model, t1, &y1);
            } else {
                self.integ.after_step(&self.model);
            }
            self.seg_start.copy_from_slice(&y1);
            if done {
                self.last_y = y1;
                return Ok(());
            }
            self.y1 = y1;
        }
    }

    /// The end of the current step's window: the landing's end in the landing phase.
    fn t_limit(&self, t_max: f64) -> f64 {
        match (&self.landing, self.phase) {
            (Some(w), Phase::Landing) => w
                .end_time
                .min(t_max)
                .min(w.rest_end().unwrap_or(f64::INFINITY)),
            _ => t_max,
        }
    }

    /// Enters the landing phase at the stroke's end `t` (s).
    fn start_landing_phase(&mut self, t: f64, t_max: f64) {
        self.phase = Phase::Landing;
        // After the stroke the bags are flat or nearly so and often out of play: let the
        // stepper hand back to the explicit method when the problem is no longer stiff.
        self.integ.set_switch_back(true);
        if let Some(w) = &mut self.landing {
            w.end_time = (t + w.settle_time).min(t_max);
        }
    }

    /// The earliest discontinuity inside the step just taken, `(time, what)`; the step's end
    /// time when there is none.
    fn find_cut(&mut self, t0: f64) -> (f64, Option<Cut>) {
        let t1 = self.integ.t();
        let y0 = &self.seg_start;
        let y1 = self.integ.y();
        let model = &self.model;
        let h_bot = bottom_out(self.design, model.h0);
        let mut best: Option<(f64, Cut)> = None;
        let dense = self.integ.dense();
        let buf = &mut self.buf;
        // A condition `g ≥ 0` that became true during the step.
        let mut consider =
            |best: &mut Option<(f64, Cut)>, g0: f64, g1: f64, g: &dyn Fn(&[f64]) -> f64, cut| {
                if g0 < 0.0 && g1 >= 0.0 {
                    let t = locate(dense, (t0, g0), (t1, g1), buf, &g);
                    if best.is_none_or(|(tb, _)| t < tb) {
                        *best = Some((t, cut));
                    }
                }
            };
        for (i, b) in model.bags.iter().enumerate() {
            let first = b.first_vent;
            self.gend[i] = f64::NAN;
            if model.open[first..first + b.vents.len()].iter().all(|&o| o) {
                continue;
            }
            // The gauge pressures at the segment start were computed at the end of the last one.
            let (ga, gb) = (self.pbuf[i], model.gauge(i, y1));
            self.gend[i] = gb;
            for (j, v) in b.vents.iter().enumerate() {
                if model.open[b.first_vent + j] {
                    continue;
                }
                let p_open = v.open_pressure();
                consider(
                    &mut best,
                    ga - p_open,
                    gb - p_open,
                    &|y| model.gauge(i, y) - p_open,
                    Cut::Burst { bag: i, vent: j },
                );
            }
        }
        if self.phase != Phase::Landing {
            consider(
                &mut best,
                h_bot - y0[H],
                h_bot - y1[H],
                &|y| h_bot - y[H],
                Cut::Bottom,
            );
        }
        // Hinged lids: lifting off the seat, reaching a stop, leaving the limit.
        for (l, &(i, k)) in model.hinges.iter().enumerate() {
            if !model.open[k] {
                continue;
            }
            let (f, s) = model.flap(l);
            match model.lid_mode[l] {
                LidMode::Seated => {
                    // The pressure moment beats the preload.
                    let p_lift = f.holding_pressure(0.0);
                    let (ga, gb) = (self.pbuf[i], model.gauge(i, y1));
                    consider(
                        &mut best,
                        ga - p_lift,
                        gb - p_lift,
                        &|y| model.gauge(i, y) - p_lift,
                        Cut::Lid(l),
                    );
                }
                LidMode::Free => {
                    // A stop is reached a hair (1e-12 of the travel) beyond it, so that a flap
                    // set free on a stop with a moment that turns against it (rounding) is
                    // still caught.
                    let top = f.max_angle;
                    let hair = 1e-12 * top;
                    let seat = |y: &[f64]| -y[s] - hair;
                    consider(&mut best, seat(y0), seat(y1), &seat, Cut::Lid(l));
                    let limit = |y: &[f64]| y[s] - top - hair;
                    consider(&mut best, limit(y0), limit(y1), &limit, Cut::Lid(l));
                }
                LidMode::AtLimit => {
                    // The spring at the limit beats the pressure moment.
                    let p_hold = f.holding_pressure(f.max_angle);
                    let (ga, gb) = (self.pbuf[i], model.gauge(i, y1));
                    consider(
                        &mut best,
                        p_hold - ga,
                        p_hold - gb,
                        &|y| p_hold - model.gauge(i, y),
                        Cut::Lid(l),
                    );
                }
            }
        }
        // Strip kinks, kept apart: one that falls with another event (a level landing's strips
        // go flat as the stroke bottoms out) gives way to it.
        let mut strip_best: Option<(f64, Cut)> = None;
        // The poses at both ends, once for every strip and airframe point.
        let poses = model
            .body
            .as_ref()
            .map(|b| (model.pose(b, y0), model.pose(b, y1)));
        if let (Some(body), Some((p0, p1))) = (&model.body, &poses) {
            for (i, b) in model.bags.iter().enumerate() {
                let ((a0, u0), (a1, u1)) =
                    (model.strip_line(body, p0, i), model.strip_line(body, p1, i));
                // A strip's height is monotone in ξ at either end of the step (so is its
                // rounding), so the end strips bound every strip's: a level outside their
                // range is crossed by no strip.
                let xs = &body.xi[i];
                let (Some(&x_lo), Some(&x_hi)) = (xs.first(), xs.last()) else {
                    continue;
                };
                let ends = [
                    y0[H] + (body.c_ref + (a0 + x_lo * u0)),
                    y0[H] + (body.c_ref + (a0 + x_hi * u0)),
                    y1[H] + (body.c_ref + (a1 + x_lo * u1)),
                    y1[H] + (body.c_ref + (a1 + x_hi * u1)),
                ];
                let lo = ends.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = ends.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                if [b.h0, body.h_flat].iter().all(|&l| l <= lo || l >= hi) {
                    continue;
                }
                for (k, &xi) in body.xi[i].iter().enumerate() {
                    let a = y0[H] + (body.c_ref + (a0 + xi * u0));
                    let z = y1[H] + (body.c_ref + (a1 + xi * u1));
                    for level in [b.h0, body.h_flat] {
                        if (a - level) * (z - level) < 0.0 {
                            let hs = |y: &[f64]| model.strip_height_at(body, y, i, k);
                            let up = |y: &[f64]| hs(y) - level;
                            let down = |y: &[f64]| level - hs(y);
                            consider(&mut strip_best, a - level, z - level, &up, Cut::Strip);
                            consider(&mut strip_best, level - a, level - z, &down, Cut::Strip);
                        }
                    }
                }
            }
        }
        if let (Some(w), Some(body), Some((p0, p1))) = (&self.landing, &model.body, &poses) {
            for (k, (_, r)) in body.points.iter().enumerate() {
                if w.struck(k) {
                    continue;
                }
                let clear = |y: &[f64]| -model.point_height(body, y, r);
                let (c0, c1) = (
                    -Model::point_height_in(p0, r),
                    -Model::point_height_in(p1, r),
                );
                consider(&mut best, c0, c1, &clear, Cut::Strike(k));
            }
            // The riser release, at its time.
            if let Some(tr) = body.canopy.as_ref().and_then(|c| c.release)
                && w.released.is_none()
                && t0 < tr
                && tr <= t1
                && best.is_none_or(|(tb, _)| tr < tb)
            {
                best = Some((tr, Cut::Release));
            }
        }
        match self.phase {
            Phase::Landing => {}
            Phase::Stroke => consider(&mut best, y0[V], y1[V], &|y| y[V], Cut::Stop),
            Phase::Rebound => {
                let h0 = model.h0;
                consider(
                    &mut best,
                    y0[H] - h0,
                    y1[H] - h0,
                    &|y| y[H] - h0,
                    Cut::LiftOff,
                );
                if y1[V] <= 0.0 {
                    // Back to zero speed: the apex, or no rebound at all.
                    let t = if y0[V] > 0.0 {
                        locate(dense, (t0, -y0[V]), (t1, -y1[V]), buf, &|y: &[f64]| -y[V])
                    } else {
                        t0
                    };
                    if best.is_none_or(|(tb, _)| t < tb) {
                        best = Some((t, Cut::Apex));
                    }
                }
            }
        }
        if let Some((ts, cut)) = strip_best
            && best.is_none_or(|(tb, _)| ts < tb - 1e-9 * (1.0 + tb.abs()))
        {
            best = Some((ts, cut));
        }
        match best {
            Some((t, cut)) => (t.clamp(t0, t1), Some(cut)),
            None => (t1, None),
        }
    }

    /// Bookkeeping over the accepted segment `[t0, t1]` ending in state `y1`: peaks, lid
    /// crossings, time above the g threshold, interval output.
    fn observe_segment(&mut self, t0: f64, t1: f64, y1: &[f64]) {
        let model = &self.model;
        let dense = self.integ.dense();
        let buf = &mut self.buf;
        let y0 = &self.seg_start;
        // Deceleration and pressures at the segment end (those at its start are the last
        // segment's end values).
        let n0 = self.n_prev;
        // A rigid body's pose and loads at the segment end serve the deceleration, the
        // pressures, the seats and the watch.
        let (n1, body_end) = match &model.body {
            Some(body) => {
                let (pose, l, accel) = model.body_observables(body, y1, &mut self.pbuf);
                (accel, Some((pose, l)))
            }
            None => (model.pressures_and_accel(y1, &mut self.pbuf), None),
        };
        self.n_prev = n1;
        let g_of = |y: &[f64]| model.acceleration(y) / model.g;
        let stroke = self.phase == Phase::Stroke;
        let prev = self.prev_valid.then_some((&self.prev_dense, self.prev_end));
        let mut refine = |peak: &mut Peak, q1: f64, f: &dyn Fn(&[f64]) -> f64| {
            let (ta, tb) = (peak.last_time(), t1);
            if peak.push(t1, q1) {
                let f = |y: &[f64]| f(y);
                if let Some((pd, pd_end)) = prev
                    && ta > pd.t0
                {
                    let (t, q) = peak_max(pd, pd.t0, ta.min(pd_end), buf, &f);
                    peak.offer(t, q);
                }
                if tb > ta {
                    let (t, q) = peak_max(dense, ta, tb, buf, &f);
                    peak.offer(t, q);
                }
            }
        };
        if let (Some(w), Some(body), Some((pose, l))) = (&mut self.landing, &model.body, &body_end)
        {
            if !body.seats.is_empty() {
                // The body's accelerations at the step's end serve every seat.
                let acc = model.accelerations_of(body, pose, l);
                for (k, (_, r)) in body.seats.iter().enumerate() {
                    let f = |y: &[f64]| model.point_accel_g(body, y, r);
                    let q = model.point_accel_g_at(pose, acc, r);
                    refine(&mut w.seat_peaks[k], q, &f);
                }
            }
            if let Some(peak) = &mut w.canopy_peak {
                let f = |y: &[f64]| model.canopy_force(body, y).norm();
                refine(peak, f(y1), &f);
            }
            w.observe(body, pose, t1);
            // The attitude's extremes and the least support margin, located on the dense
            // output like the peaks above.
            use crate::run::landing_watch::{cg_projection, pitch_of, roll_of};
            let (pitch, roll, margin) = (w.last_pitch, w.last_roll, w.last_margin);
            refine(&mut w.pitch_peak, pitch, &|y| {
                pitch_of(&model.pose(body, y))
            });
            refine(&mut w.roll_peak, roll, &|y| roll_of(&model.pose(body, y)));
            let probe = &w.probe;
            refine(&mut w.margin_peak, -margin, &|y| {
                let pose = model.pose(body, y);
                -probe
                    .borrow_mut()
                    .margin(body, &pose, cg_projection(body, &pose))
            });
        }
        for (l, peak) in self.lid_peaks.iter_mut().enumerate() {
            let (_, s) = model.flap(l);
            refine(peak, y1[s], &|y| y[s]);
        }
        if stroke {
            refine(&mut self.peak_g, n1, &g_of);
            refine(&mut self.min_g, -n1, &|y| -g_of(y));
            for i in 0..model.bags.len() {
                let q = self.pbuf[i];
                refine(&mut self.peak_p[i], q, &|y| model.gauge(i, y));
            }
            // Time above the g threshold, with the crossings located.
            let thr = self.g_threshold;

            let (a0, a1) = (n0 > thr, n1 > thr);
            self.time_above += match (a0, a1) {
                (true, true) => t1 - t0,
                (false, false) => 0.0,
                _ => {
                    let tc = locate(dense, (t0, n0 - thr), (t1, n1 - thr), buf, &|y| {
                        g_of(y) - thr
                    });
                    if a1 { t1 - tc } else { tc - t0 }
                }
            };
        } else if self.phase == Phase::Rebound {
            refine(&mut self.peak_up, y1[V], &|y| y[V]);
        }

        if let Some(w) = &mut self.landing
            && w.came_to_rest_at(t1)
            && t1 > t0
        {
            // Where in the step the body came to rest (it was moving at the step's start).
            let g = |y: &[f64]| crate::run::landing_watch::rest_measure(model, y);
            let (g0, g1) = (g(y0), g(y1));
            if g0 > 0.0 && g1 < 0.0 {
                w.set_rest_start(locate(dense, (t0, g0), (t1, g1), buf, &g));
            }
        }

        // Lid crossings of p_A-min. A shut lid counts as open again only once the pressure is
        // LID_HYSTERESIS of its travel above p_A-min, so that integration noise at the edge is
        // not taken for the oscillation of section 1.12.
        let mut lid_events = Vec::new();
        for (i, b) in model.bags.iter().enumerate() {
            for (j, v) in b.vents.iter().enumerate() {
                let k = b.first_vent + j;
                let (Some(p_min), true) = (v.lid_close_pressure(), self.lids[k].tracking) else {
                    continue;
                };
                let lid = &mut self.lids[k];
                // The threshold the pressure must cross to change the lid's state.
                let edge = if lid.open {
                    p_min
                } else {
                    p_min + LID_HYSTERESIS * (v.lid_open_pressure().unwrap_or(p_min) - p_min)
                };
                let g1 = self.pbuf[i] - edge;
                let above = g1 > 0.0;
                if above != lid.open {
                    let g0 = model.gauge(i, y0) - edge;
                    let t = locate(dense, (t0, g0), (t1, g1), buf, &|y| {
                        model.gauge(i, y) - edge
                    });
                    if above {
                        if lid.opened_once {
                            lid.reopenings += 1;
                            if stroke {
                                lid.stroke_reopenings += 1;
                            }
                            lid_events.push((t, EventKind::LidReopened, i, j));
                        }
                        lid.opened_once = true;
                    } else {
                        lid.closings += 1;
                        lid_events.push((t, EventKind::LidClosed, i, j));
                    }
                    lid.open = above;
                }
            }
        }
        for (t, kind, i, j) in lid_events {
            self.push_event(t, kind, Some(i), Some(j));
        }
        if self.uses_eq10 {
            self.track_eq10(y1);
        }
        // Interval output from the dense output.
        if let Some(dt) = self.design.solver.output_interval_s {
            loop {
                let t = self.next_output as f64 * dt;
                if t >= t1 {
                    break;
                }
                self.integ.dense().eval(t, &mut self.buf);
                let y = self.buf.clone();
                self.record_trace(t, &y);
                self.next_output += 1;
            }
        }
        self.prev_dense.copy_from(self.integ.dense());
        self.prev_end = t1;
        self.prev_valid = true;
    }

    fn track_eq10(&mut self, y: &[f64]) {
        for i in 0..self.model.bags.len() {
            let mut lo_hi = self.eq10_range;
            let bag = &self.model.bags[i];
            self.model.observe_bag(i, y, |j, vp| {
                if bag.vents[j].discharge() == &DischargeModel::PaperEq10 && vp.mass_flow_kgps > 0.0
                {
                    let x = vp.ratio.max(bag.orifice.critical_ratio);
                    lo_hi = Some(match lo_hi {
                        None => (x, x),
                        Some((a, b)) => (a.min(x), b.max(x)),
                    });
                }
            });
            self.eq10_range = lo_hi;
        }
    }

    /// Opens every closed vent whose opening pressure is reached at `(t, y)` ([`burst_reached`]:
    /// to within rounding, so that bags that burst together in exact arithmetic do so here
    /// too, and a vent that opens at 0 is open from the start whatever the rounding of its
    /// bag's pressure). Returns whether one opened.
    fn open_reached_vents(&mut self, t: f64, y: &[f64]) -> bool {
        let mut opened = false;
        for i in 0..self.model.bags.len() {
            let b = &self.model.bags[i];
            if self.model.open[b.first_vent..b.first_vent + b.vents.len()]
                .iter()
                .all(|&o| o)
            {
                continue;
            }
            let gauge = self.model.gauge(i, y);
            for j in 0..self.model.bags[i].vents.len() {
                let k = self.model.bags[i].first_vent + j;
                let p_open = self.model.bags[i].vents[j].open_pressure();
                if !self.model.open[k] && burst_reached(gauge, p_open, self.model.p_atm) {
                    self.open_vent(i, j, t, y);
                    opened = true;
                }
            }
        }
        opened
    }

    /// [`Self::open_reached_vents`] at the end `(t, y)` of a step that no event cut, with the
    /// gauge pressures the cut search took there (`gend`).
    fn open_reached_at_step_end(&mut self, t: f64, y: &[f64]) -> bool {
        let mut opened = false;
        for i in 0..self.model.bags.len() {
            let gauge = self.gend[i];
            if gauge.is_nan() {
                continue;
            }
            for j in 0..self.model.bags[i].vents.len() {
                let k = self.model.bags[i].first_vent + j;
                let p_open = self.model.bags[i].vents[j].open_pressure();
                if !self.model.open[k] && burst_reached(gauge, p_open, self.model.p_atm) {
                    self.open_vent(i, j, t, y);
                    opened = true;
                }
            }
        }
        opened
    }

    fn open_vent(&mut self, i: usize, j: usize, t: f64, y: &[f64]) {
        let k = self.model.bags[i].first_vent + j;
        self.model.open[k] = true;
        self.burst_time[k] = Some(t);
        if let Some(l) = self.model.hinges.iter().position(|&(_, v)| v == k) {
            // The membrane gave way: the flap swings if the pressure already beats its
            // preload (it starts from rest on its seat).
            let (f, _) = self.model.flap(l);
            if self.model.gauge(i, y) >= f.holding_pressure(0.0) {
                self.model.lid_mode[l] = LidMode::Free;
                self.lids[k].opened_once = true;
            }
            self.lids[k].tracking = true;
        }
        if let Some(p_min) = self.model.bags[i].vents[j].lid_close_pressure() {
            let above = self.model.gauge(i, y) > p_min;
            self.lids[k] = LidState {
                tracking: true,
                open: above,
                opened_once: above,
                ..LidState::default()
            };
        }
        self.push_event(t, EventKind::VentOpened, Some(i), Some(j));
    }

    /// Hinged lid `l` reached an edge of its travel at `(t, y)`: it lifts off its seat, stops
    /// on its seat or its limit (or bounces with its restitution), or leaves its limit. `y`'s
    /// angle and rate are set to the stop's.
    fn lid_stop(&mut self, l: usize, t: f64, y: &mut [f64]) {
        /// Below this rebound rate (rad/s) a bounce is a stop (no Zeno chatter).
        const STICK_RATE: f64 = 1e-3;
        let (f, s) = {
            let (f, s) = self.model.flap(l);
            (*f, s)
        };
        let (i, k) = self.model.hinges[l];
        let gauge = self.model.gauge(i, y);
        let j = k - self.model.bags[i].first_vent;
        let mode = &mut self.model.lid_mode[l];
        match *mode {
            LidMode::Seated => {
                *mode = LidMode::Free;
                y[s] = 0.0;
                y[s + 1] = 0.0;
                let lid = &mut self.lids[k];
                if lid.opened_once {
                    lid.reopenings += 1;
                    if self.phase == Phase::Stroke {
                        lid.stroke_reopenings += 1;
                    }
                    self.push_event(t, EventKind::LidReopened, Some(i), Some(j));
                }
                self.lids[k].opened_once = true;
            }
            LidMode::Free => {
                let at_seat = y[s] <= 0.5 * f.max_angle;
                let edge = if at_seat { 0.0 } else { f.max_angle };
                let rebound = -f.restitution * y[s + 1];
                y[s] = edge;
                if rebound.abs() > STICK_RATE {
                    y[s + 1] = rebound;
                } else {
                    y[s + 1] = 0.0;
                    // A dead stop, held while the net moment presses the flap against it.
                    let m = f.moment(gauge, edge, 0.0);
                    if at_seat && m < 0.0 {
                        *mode = LidMode::Seated;
                        self.lids[k].closings += 1;
                        self.push_event(t, EventKind::LidClosed, Some(i), Some(j));
                    } else if !at_seat && m > 0.0 {
                        *mode = LidMode::AtLimit;
                    }
                }
            }
            LidMode::AtLimit => {
                *mode = LidMode::Free;
                y[s] = f.max_angle;
                y[s + 1] = 0.0;
            }
        }
    }

    /// Applies [`Self::lid_stop`] to every hinged lid but `skip` that is at an edge of its
    /// travel at `(t, y)` to within [`BURST_TOLERANCE`]: lids of bags that reach it together in
    /// exact arithmetic do so here, whatever the rounding.
    fn settle_lids(&mut self, skip: usize, t: f64, y: &mut [f64]) {
        for l in 0..self.model.hinges.len() {
            let (i, k) = self.model.hinges[l];
            if l == skip || !self.model.open[k] {
                continue;
            }
            let (f, s) = {
                let (f, s) = self.model.flap(l);
                (*f, s)
            };
            let gauge = self.model.gauge(i, y);
            let tol = |p: f64| BURST_TOLERANCE * p.abs().max(1.0);
            let top = f.max_angle;
            let at_edge = match self.model.lid_mode[l] {
                LidMode::Seated => {
                    let p = f.holding_pressure(0.0);
                    gauge >= p - tol(p)
                }
                LidMode::Free => {
                    (y[s] <= 0.0 && y[s + 1] <= 0.0)
                        || (y[s] >= top - BURST_TOLERANCE * top && y[s + 1] >= 0.0)
                }
                LidMode::AtLimit => {
                    let p = f.holding_pressure(top);
                    gauge <= p + tol(p)
                }
            };
            if at_edge {
                self.lid_stop(l, t, y);
            }
        }
    }

    fn end_stroke(&mut self, t: f64, y: &[f64], reason: EndReason) {
        self.refine_last_segment();
        self.stroke_end = Some((t, reason));
        self.end_y.clear();
        self.end_y.extend_from_slice(y);
        self.push_event(t, EventKind::EndOfStroke(reason), None, None);
    }

    /// A peak held by the stroke's last sample may lie inside the last segment, and no later
    /// sample will show the fall that triggers its refinement: search that segment now. (The
    /// invariant tests found a vented box whose pressure peak, 1.6e-4 above its value at the
    /// stop, was missed this way, so that a 1 % larger vent appeared to raise the peak.)
    fn refine_last_segment(&mut self) {
        let model = &self.model;
        let dense = self.integ.dense();
        let buf = &mut self.buf;
        let g_of = |y: &[f64]| model.acceleration(y) / model.g;
        let mut last = |peak: &mut Peak, f: &dyn Fn(&[f64]) -> f64| {
            if let Some((ta, tb)) = peak.open_at_end() {
                let (t, q) = peak_max(dense, ta, tb, buf, &|y: &[f64]| f(y));
                peak.offer(t, q);
            }
        };
        last(&mut self.peak_g, &g_of);
        last(&mut self.min_g, &|y| -g_of(y));
        for i in 0..model.bags.len() {
            last(&mut self.peak_p[i], &|y| model.gauge(i, y));
        }
    }

    /// [`Self::refine_last_segment`] for the landing's extremes, at the end of the run: the
    /// seats' peaks, the largest pitch and roll, the least support margin, the canopy's
    /// largest pull.
    fn refine_landing_tail(&mut self) {
        use crate::run::landing_watch::{cg_projection, pitch_of, roll_of};
        let (Some(w), Some(body)) = (&mut self.landing, &self.model.body) else {
            return;
        };
        let model = &self.model;
        let dense = self.integ.dense();
        let buf = &mut self.buf;
        let mut last = |peak: &mut Peak, f: &dyn Fn(&[f64]) -> f64| {
            if let Some((ta, tb)) = peak.open_at_end()
                && ta >= dense.t0
            {
                let (t, q) = peak_max(dense, ta, tb, buf, &|y: &[f64]| f(y));
                peak.offer(t, q);
            }
        };
        for (k, (_, r)) in body.seats.iter().enumerate() {
            last(&mut w.seat_peaks[k], &|y| model.point_accel_g(body, y, r));
        }
        if let Some(peak) = &mut w.canopy_peak {
            last(peak, &|y| model.canopy_force(body, y).norm());
        }
        last(&mut w.pitch_peak, &|y| pitch_of(&model.pose(body, y)));
        last(&mut w.roll_peak, &|y| roll_of(&model.pose(body, y)));
        let probe = &w.probe;
        last(&mut w.margin_peak, &|y| {
            let pose = model.pose(body, y);
            -probe
                .borrow_mut()
                .margin(body, &pose, cg_projection(body, &pose))
        });
    }

    fn push_event(&mut self, t: f64, kind: EventKind, bag: Option<usize>, vent: Option<usize>) {
        self.events.push(Event { t, kind, bag, vent });
    }

    fn record_trace(&mut self, t: f64, y: &[f64]) {
        if !self.options.trace {
            return;
        }
        let model = &self.model;
        let tr = &mut self.trace;
        if tr.bags.is_empty() {
            tr.bags = model
                .bags
                .iter()
                .map(|b| BagTrace {
                    name: b.name.clone(),
                    vents: b
                        .vent_names
                        .iter()
                        .map(|name| VentTrace {
                            name: name.clone(),
                            ..VentTrace::default()
                        })
                        .collect(),
                    ..BagTrace::default()
                })
                .collect();
        }
        // A rigid body's pose and loads at `y`, once for every column.
        let body_at = model.body.as_ref().map(|body| {
            let pose = model.pose(body, y);
            (pose, model.body_loads_at_pose(body, &pose, y))
        });
        let acc = match (&model.body, &body_at) {
            (Some(body), Some((_, l))) => model.heave_acceleration(body, l),
            _ => model.acceleration(y),
        };
        tr.time_s.push(t);
        tr.height_m.push(y[H]);
        tr.velocity_mps.push(y[V]);
        tr.accel_g.push(acc / model.g);
        tr.force_n.push(model.mass * (acc + model.g));
        for i in 0..tr.bags.len() {
            // A copy of an earlier bag with the same strip heights, gas mass and burst vents
            // has the copy's point to the bit ([`crate::run::model::landing::copies`]).
            if let (Some(body), Some((pose, _))) = (&model.body, &body_at)
                && body.share_copies
                && let Some(j) = body.copies[i]
                && model.strip_line(body, pose, i) == model.strip_line(body, pose, j)
                && model.same_gas(y, i, j)
            {
                let (done, rest) = tr.bags.split_at_mut(i);
                repeat_last(&done[j], &mut rest[0]);
                continue;
            }
            let bt = &mut tr.bags[i];
            let vents = &mut bt.vents;
            let bag = &model.bags[i];
            let pose = body_at.as_ref().map(|(p, _)| p);
            let bp = model.observe_bag_at(i, y, pose, |j, vp| {
                vents[j].area_m2.push(vp.area_m2);
                vents[j].mass_flow_kgps.push(vp.mass_flow_kgps);
                vents[j].regime.push(vp.regime);
                if let Some((_, s)) = &bag.vents[j].flap {
                    vents[j].lid_angle_deg.push(y[*s].to_degrees());
                }
            });
            bt.gauge_pressure_pa.push(bp.gauge_pa);
            bt.volume_m3.push(bp.volume_m3);
            bt.gas_mass_kg.push(bp.mass_kg);
            bt.temperature_k.push(bp.temperature_k);
            bt.mass_flow_kgps.push(bp.mass_flow_kgps);
        }
        if let (Some(body), Some((pose, l))) = (&model.body, &body_at) {
            let tr = tr.landing.get_or_insert_default();
            crate::run::landing_watch::record(model, body, y, pose, l, tr);
        }
    }

    /// The run's result, once [`Self::run`] has ended it; the trace and events move into it.
    fn finish(&mut self) -> Run {
        let trace = std::mem::take(&mut self.trace);
        let events = std::mem::take(&mut self.events);
        let Self {
            design,
            model,
            integ,
            burst_time,
            lids,
            peak_g,
            min_g,
            peak_p,
            peak_up,
            g_threshold,
            time_above,
            stroke_end,
            eq10_range,
            end_y,
            last_y,
            lid_peaks,
            ..
        } = self;
        let (design, peak_g, min_g, peak_up, g_threshold, time_above, eq10_range) = (
            *design,
            *peak_g,
            *min_g,
            *peak_up,
            *g_threshold,
            *time_above,
            *eq10_range,
        );
        // A rigid-body run goes on past the stroke; its bags' vented masses are the stroke's.
        let y_last: &[f64] = match (&model.body, &*stroke_end) {
            (Some(_), Some(_)) => end_y,
            _ => last_y,
        };
        let (t_end, y_end, reason) = match *stroke_end {
            Some((t, reason)) => (t, &end_y[..], reason),
            None => (integ.t(), y_last, EndReason::TimeLimit),
        };
        let m = model.mass;
        let g = model.g;
        let h_end = y_end[H];
        let v_end = y_end[V];
        let stroke = model.h0 - h_end;
        let work = y_end[model.work_index()];
        let n_limit = design.criteria.max_g.unwrap_or(g_threshold);
        let ideal = m * g * n_limit * stroke;
        let mut gas_work = 0.0;
        let mut bags = Vec::with_capacity(model.bags.len());
        // A rigid-body design may start with its bags already pressed in.
        let y_init = model.body.as_ref().map(|_| model.initial_state());
        for (i, b) in model.bags.iter().enumerate() {
            let (p0, vol0, _, _) = match &y_init {
                Some(y0) => model.bag_state(i, y0),
                None => model.bag_pressure(i, model.h0, b.m0),
            };
            let (p1, vol1, _, _) = model.bag_state(i, y_end);
            gas_work += b.gas.internal_energy(p1, vol1) - b.gas.internal_energy(p0, vol0)
                + y_end[model.enthalpy_index(i)]
                + model.p_atm * (vol1 - vol0);
            if b.compliance > 0.0 {
                // The fabric's strain energy (module `physics::fabric`).
                gas_work += b.fabric_energy(p1 - model.p_atm) - b.fabric_energy(p0 - model.p_atm);
            }
            let vents = b
                .vents
                .iter()
                .enumerate()
                .map(|(j, _)| {
                    let k = b.first_vent + j;
                    VentSummary {
                        name: b.vent_names[j].clone(),
                        burst_time_s: burst_time[k],
                        lid_closings: lids[k].closings,
                        lid_reopenings: lids[k].reopenings,
                        vented_mass_kg: y_last[model.vent_mass_index(k)],
                        max_lid_angle_deg: model.hinges.iter().position(|&(_, v)| v == k).map(
                            |l| {
                                // The refined peak may sit a hair past a stop.
                                let top = model.flap(l).0.max_angle;
                                lid_peaks[l].best.min(top).to_degrees()
                            },
                        ),
                        max_lid_angle_time_s: model
                            .hinges
                            .iter()
                            .position(|&(_, v)| v == k)
                            .map(|l| lid_peaks[l].t_best),
                    }
                })
                .collect();
            bags.push(BagSummary {
                name: b.name.clone(),
                peak_pressure_pa: peak_p[i].best,
                peak_pressure_time_s: peak_p[i].t_best,
                initial_gas_mass_kg: b.m0,
                vented_mass_kg: b.m0 - y_last[model.mass_index(i)],
                vents,
            });
        }
        // The highest bag peak; bags that reach it to within PEAK_TIE (a plateau at a vent's
        // opening pressure that several bags touch) give the earliest of them, so rounding
        // does not pick among equal peaks.
        let top = peak_p
            .iter()
            .map(|p| p.best)
            .fold(f64::NEG_INFINITY, f64::max);
        let (peak_bag, peak) = peak_p
            .iter()
            .enumerate()
            .filter(|(_, p)| p.best >= top - PEAK_TIE * top.abs())
            .min_by(|a, b| a.1.t_best.total_cmp(&b.1.t_best))
            .map(|(i, p)| (i, *p))
            .unwrap_or((0, Peak::new(0.0, 0.0)));
        let stroke_reopenings: u32 = lids.iter().map(|l| l.stroke_reopenings).sum();
        let rebound = design
            .solver
            .run_past_stop
            .then_some(peak_up.best.max(0.0))
            .filter(|_| reason == EndReason::Stopped);
        let mut warnings = Vec::new();
        if let Some((lo, hi)) = eq10_range
            && (lo < EQ10_MIN_RATIO || hi > EQ10_MAX_RATIO)
        {
            warnings.push(format!(
                "the paper's Eq. (10) c_D fit is valid for p_kr/p_u in {EQ10_MIN_RATIO}–{EQ10_MAX_RATIO}; \
                 this run saw {lo:.3}–{hi:.3}, so c_D was held at the end of the range"
            ));
        }
        if let Some((key, t)) = self.failed_early {
            warnings.push(format!(
                "the stroke was stopped at t = {t:.6} s because `{key}` had already failed (early exit)"
            ));
        } else if reason == EndReason::TimeLimit {
            warnings.push(format!(
                "the stroke did not end within solver.max_time_s = {} s",
                design.solver.max_time_s
            ));
        }
        let mut s = Summary {
            peak_g: peak_g.best,
            peak_g_time_s: peak_g.t_best,
            min_g: -min_g.best,
            peak_pressure_pa: peak.best,
            peak_pressure_time_s: peak.t_best,
            peak_pressure_bag: peak_bag,
            work_j: work,
            ideal_work_j: ideal,
            work_ratio: if ideal > 0.0 { work / ideal } else { 0.0 },
            efficiency: if peak_g.best > 0.0 && stroke > 0.0 {
                work / (m * g * peak_g.best * stroke)
            } else {
                0.0
            },
            g_threshold,
            time_above_threshold_s: time_above,
            end_time_s: t_end,
            end_height_m: h_end,
            end_velocity_mps: v_end,
            end_reason: reason,
            stroke_m: stroke,
            rebound_speed_mps: rebound,
            lid_reopenings: stroke_reopenings,
            oscillating: stroke_reopenings > 0,
            bags,
            energy: EnergyBalance {
                work_j: work,
                payload_energy_lost_j: match (&model.body, &y_init) {
                    // A rigid body: its kinetic (with rotation) and potential energy lost,
                    // less what the contacts and friction took.
                    (Some(body), Some(y0)) => {
                        model.body_energy(body, y0)
                            - model.body_energy(body, y_end)
                            - y_end[model.contact_work_index()]
                            - y_end[model.friction_work_index()]
                            + model.canopy_work(body, y_end)
                    }
                    _ => 0.5 * m * (model.v1 * model.v1 - v_end * v_end) + m * g * stroke,
                },
                gas_work_j: gas_work,
            },
            warnings,
            checks: Vec::new(),
            passes: false,
            stats: SolverStats {
                steps: integ.steps(),
                rejected_steps: integ.rejected(),
                rhs_evals: integ.evals(),
                events: events.len(),
            },
            landing: None,
        };
        if let (Some(w), Some(body)) = (&self.landing, &model.body) {
            let l = w.summary(model, body, last_y, integ.t(), peak_g.best);
            // A landing cut off by its settling time while the body still moves: its slide
            // and extremes are not final.
            let pose = model.pose(body, last_y);
            let (speed, rate) = (pose.vel.norm(), pose.w.norm());
            if !w.settled()
                && !w.beyond_recovery()
                && self.phase == Phase::Landing
                && crate::run::landing_watch::rest_excess(speed, rate) >= 0.0
            {
                let f = model.canopy_force(body, last_y).norm();
                let pull = if f > 0.0 {
                    format!(", the canopy still pulling {f:.0} N")
                } else {
                    String::new()
                };
                s.warnings.push(format!(
                    "the landing was followed for landing.settle_time_s = {} s after the stroke \
                     and the body was still moving at its end ({speed:.3} m/s, {:.2}°/s{pull}): \
                     the slide and the attitude extremes may not be final; raise the settling \
                     time to follow it to rest",
                    body.settle_time,
                    rate.to_degrees()
                ));
            }
            s.landing = Some(l);
        }
        s.checks = checks(design, &s);
        s.passes = s.checks.iter().all(|c| c.passed) && reason != EndReason::TimeLimit;
        Run {
            summary: s,
            trace,
            events,
        }
    }
}

/// The height at which the stroke counts as bottomed out (m): `solver.bottom_out_height_m`,
/// but never below `BOTTOM_MARGIN·h0`. In the last hundredth of the height the bags' volume
/// vanishes and the one-degree-of-freedom model is singular (the vents cannot empty a bag of
/// zero volume), so it is not simulated.
pub fn bottom_out(design: &Design, h0: f64) -> f64 {
    design.solver.bottom_out_height_m.max(BOTTOM_MARGIN * h0)
}

/// Fraction of a lid's travel `p_A-max − p_A-min` that the gauge pressure must rise above
/// `p_A-min` before a shut lid counts as reopened (–).
pub const LID_HYSTERESIS: f64 = 0.01;

/// Shortfall of a bag's gauge pressure below a vent's opening pressure, relative to the
/// absolute opening pressure `p_open + p_atm`, within which the vent counts as reached (–):
/// [`burst_reached`]. Rounding of a pressure is relative to the absolute pressure (a bag's
/// volume summed over 16 strips rounds to a few 1e-16 of itself, its gauge pressure then to
/// ~1e-10 Pa of 0), and the pressures of bags that are alike differ by rounding (1e-10 of
/// the pressure in the TL Stream's three bags, whose bursts are then located 1e-12 s apart,
/// and a second cut would restart the integrator). 1e-9 of 101 kPa is 1e-4 Pa: far above
/// any rounding, far below anything a vent's opening pressure means.
pub const BURST_TOLERANCE: f64 = 1e-9;

/// Whether a bag at gauge pressure `gauge` (Pa) has reached the opening pressure `p_open`
/// (Pa, gauge) of a vent, at ambient pressure `p_atm` (Pa): `gauge ≥ p_open − ε`, `ε` =
/// [`BURST_TOLERANCE`] of the absolute opening pressure. A vent at 0 is open from the start
/// ([`crate::physics::vent::Vent::Fixed`]), though its bag's pressure at touch-down,
/// computed from its gas mass and volume, rounds to a hair either side of ambient.
#[inline]
pub fn burst_reached(gauge: f64, p_open: f64, p_atm: f64) -> bool {
    gauge >= p_open - BURST_TOLERANCE * (p_open + p_atm).abs()
}

/// The summary against the design's criteria, one check per criterion that is set.
pub fn checks(design: &Design, s: &Summary) -> Vec<Check> {
    let k = &design.criteria;
    let mut out = Vec::new();
    let mut at_most = |key: &str, label: &str, value: f64, limit: Option<f64>, unit: &str| {
        if let Some(limit) = limit {
            out.push(Check {
                key: key.into(),
                label: label.into(),
                value,
                limit,
                unit: unit.into(),
                passed: value <= limit,
            });
        }
    };
    at_most("max_g", "peak deceleration n_max", s.peak_g, k.max_g, "g");
    at_most(
        "max_end_speed_mps",
        "end-of-stroke speed |v_end|",
        s.end_velocity_mps.abs(),
        k.max_end_speed_mps,
        "m/s",
    );
    at_most(
        "max_end_height_m",
        "end-of-stroke height s_end",
        s.end_height_m,
        k.max_end_height_m,
        "m",
    );
    at_most(
        "max_rebound_speed_mps",
        "rebound speed",
        s.rebound_speed_mps.unwrap_or(0.0),
        k.max_rebound_speed_mps,
        "m/s",
    );
    at_most(
        "max_time_above_threshold_s",
        "time above the g threshold",
        s.time_above_threshold_s,
        k.max_time_above_threshold_s,
        "s",
    );
    if let Some(l) = &s.landing {
        at_most(
            "max_pitch_deg",
            "largest pitch from level",
            l.max_pitch_deg,
            k.max_pitch_deg,
            "°",
        );
        at_most(
            "max_roll_deg",
            "largest roll from level",
            l.max_roll_deg,
            k.max_roll_deg,
            "°",
        );
        at_most(
            "max_seat_g",
            "peak seat acceleration",
            l.seat_peak_g,
            k.max_seat_g,
            "g",
        );
        if !k.allow_strike {
            let label = match &l.strike {
                Some(st) => format!("no airframe strike ({} at {:.3} s)", st.point, st.time_s),
                None => "no airframe strike".to_owned(),
            };
            at_most(
                "no_strike",
                &label,
                f64::from(u8::from(l.strike.is_some())),
                Some(0.0),
                "",
            );
        }
        if !k.allow_tip_over {
            at_most(
                "no_tip_over",
                &format!("no tip-over (support margin {:.2} m)", l.tip_margin_m),
                f64::from(u8::from(l.tipped_over)),
                Some(0.0),
                "",
            );
        }
    }
    if let Some(limit) = k.min_g {
        out.push(Check {
            key: "min_g".into(),
            label: "lowest acceleration n_min".into(),
            value: s.min_g,
            limit,
            unit: "g".into(),
            passed: s.min_g >= limit,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::physics::vent::Vent;
    use crate::validation::problems::{sealed_box, sealed_box_stroke};

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// A sealed box stops where the closed-form adiabatic balance says, filled at ambient
    /// pressure, pre-pressurised, or under-filled: a bag below ambient at touch-down is slack
    /// and lets the payload fall freely until it has pressed the envelope down to the volume
    /// its gas fills at ambient pressure (none of the fabric's pull a rigid envelope would
    /// have: at −20 kPa, the box of 1.2 m is slack down to 1.026 m).
    #[test]
    fn sealed_box_reaches_the_closed_form_adiabatic_stroke() {
        for (area, h0, m, v, gauge) in [
            (2.88, 1.2, 630.0, 6.4, 0.0),
            (1.0, 0.5, 50.0, 8.0, 0.0),
            (9.0, 1.1, 600.0, 12.0, 0.0),
            (2.88, 1.2, 630.0, 6.4, 5_000.0),
            (2.88, 1.2, 630.0, 6.4, -20_000.0),
            (1.0, 0.5, 50.0, 8.0, -60_000.0),
        ] {
            let mut d = sealed_box(area, h0, m, v);
            d.bags[0].gas.initial_gauge_pressure_pa = gauge;
            d.solver.rtol = 1e-10;
            let run = simulate(&d).unwrap();
            let s = &run.summary;
            let h_star = sealed_box_stroke(&d);
            assert_eq!(s.end_reason, EndReason::Stopped);
            assert!(
                rel(s.end_height_m, h_star) < 1e-7,
                "{gauge} Pa: {} vs {h_star}",
                s.end_height_m
            );
            // The pressure peaks at the stop: p_s·(h_s/h*)^γ − p_atm, from where the bag
            // first bears (module `validation::problems`).
            let (p_atm, _) = d.environment.ambient.conditions();
            let p0 = p_atm + gauge;
            let (p_s, h_s) = if gauge >= 0.0 {
                (p0, h0)
            } else {
                (p_atm, h0 * (p0 / p_atm).powf(1.0 / 1.4))
            };
            let p_expect = p_s * (h_s / h_star).powf(1.4) - p_atm;
            assert!(
                rel(s.peak_pressure_pa, p_expect) < 1e-7,
                "{} vs {p_expect}",
                s.peak_pressure_pa
            );
            assert!(rel(s.peak_pressure_time_s, s.end_time_s) < 1e-6);
        }
    }

    #[test]
    fn work_equals_payload_energy_and_gas_work() {
        for (name, _) in crate::document::presets::PRESETS {
            let mut d = preset(name).unwrap().unwrap();
            d.solver.rtol = 1e-9;
            let e = simulate(&d).unwrap().summary.energy;
            assert!(
                rel(e.work_j, e.payload_energy_lost_j) < 1e-6,
                "{name}: {e:?}"
            );
            // A tilted landing's strips touch one by one, each a kink in the force that cuts
            // the step; the gas books close to 5e-6 there (docs/validation.md, "Rigid-body landing").
            let gas_tol = if d.landing.is_some() { 1e-5 } else { 1e-6 };
            assert!(rel(e.work_j, e.gas_work_j) < gas_tol, "{name}: {e:?}");
        }
        // At the default tolerance (1e-7) the books still balance to 1e-5.
        let e = simulate(&preset("tl-stream.ron").unwrap().unwrap())
            .unwrap()
            .summary
            .energy;
        assert!(rel(e.work_j, e.payload_energy_lost_j) < 1e-5, "{e:?}");
        assert!(rel(e.work_j, e.gas_work_j) < 1e-5, "{e:?}");
    }

    #[test]
    fn vented_mass_equals_the_integral_of_the_mass_flow() {
        let mut d = preset("tl-stream-2524.ron").unwrap().unwrap();
        d.solver.output_interval_s = Some(2e-5);
        let run = simulate(&d).unwrap();
        let tr = &run.trace;
        for (b, bs) in tr.bags.iter().zip(&run.summary.bags) {
            // Trapezoid rule over a dense trace against the gas the bag lost.
            let integral: f64 = (1..tr.len())
                .map(|k| {
                    0.5 * (b.mass_flow_kgps[k] + b.mass_flow_kgps[k - 1])
                        * (tr.time_s[k] - tr.time_s[k - 1])
                })
                .sum();
            let lost = bs.initial_gas_mass_kg - b.gas_mass_kg.last().unwrap();
            assert!(
                rel(integral, lost) < 2e-3,
                "{}: {integral} vs {lost}",
                b.name
            );
            // The per-vent integrals add up to it.
            let per_vent: f64 = bs.vents.iter().map(|v| v.vented_mass_kg).sum();
            assert!(
                rel(per_vent, bs.vented_mass_kg) < 1e-9,
                "{per_vent} vs {}",
                bs.vented_mass_kg
            );
        }
    }

    #[test]
    fn validation_box_peak_matches_the_published_traces() {
        let run = simulate(&preset("lee-1991-box.ron").unwrap().unwrap()).unwrap();
        let s = &run.summary;
        assert!(
            (17_000.0..19_000.0).contains(&s.peak_pressure_pa),
            "{}",
            s.peak_pressure_pa
        );
        assert!(
            (0.05..0.065).contains(&s.peak_pressure_time_s),
            "{}",
            s.peak_pressure_time_s
        );
    }

    #[test]
    fn a_reused_simulator_gives_the_same_results_bit_for_bit() {
        let mut sim = Simulator::new();
        for _ in 0..2 {
            for (name, _) in crate::document::presets::PRESETS {
                let d = preset(name).unwrap().unwrap();
                for trace in [false, true] {
                    let fresh = simulate_with(&d, RunOptions { trace }).unwrap();
                    assert_eq!(sim.run(&d, RunOptions { trace }).unwrap(), fresh, "{name}");
                }
            }
        }
    }

    #[test]
    fn early_exit_stops_a_failing_stroke_and_leaves_passing_ones_alone() {
        let mut sim = Simulator::new();
        sim.set_early_exit(true);
        // Set 2509, the paper's recommended one, exceeds its 15 g limit (docs/validation.md, "TL Stream against Table 2").
        let d = preset("tl-stream-2509.ron").unwrap().unwrap();
        let full = simulate(&d).unwrap().summary;
        let early = sim.run(&d, RunOptions { trace: false }).unwrap().summary;
        assert!(!full.passes && !early.passes);
        assert!(early.end_time_s < full.end_time_s);
        assert!(early.peak_g > 15.0 && early.peak_g <= full.peak_g);
        assert!(early.warnings.iter().any(|w| w.contains("early exit")));
        let d = preset("tl-stream-2524.ron").unwrap().unwrap();
        let full = simulate_with(&d, RunOptions { trace: false }).unwrap();
        assert!(full.summary.passes);
        assert_eq!(sim.run(&d, RunOptions { trace: false }).unwrap(), full);
    }

    #[test]
    fn runs_are_bit_identical() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        assert_eq!(simulate(&d).unwrap(), simulate(&d).unwrap());
    }

    #[test]
    fn peaks_do_not_depend_on_the_tolerance() {
        let mut d = preset("lee-1991-box.ron").unwrap().unwrap();
        d.solver.rtol = 1e-11;
        let fine = simulate(&d).unwrap().summary;
        for rtol in [1e-5, 1e-7] {
            d.solver.rtol = rtol;
            let s = simulate(&d).unwrap().summary;
            assert!(
                rel(s.peak_pressure_pa, fine.peak_pressure_pa) < 1e-3,
                "{rtol}"
            );
            assert!(rel(s.peak_g, fine.peak_g) < 1e-3, "{rtol}");
        }
    }

    #[test]
    fn vents_burst_at_their_opening_pressure_and_lids_are_counted() {
        let d = preset("tl-stream-2524.ron").unwrap().unwrap();
        let run = simulate(&d).unwrap();
        let opened: Vec<&Event> = run
            .events
            .iter()
            .filter(|e| e.kind == EventKind::VentOpened)
            .collect();
        assert_eq!(opened.len(), 6, "every vent of all three bags opens");
        // The main bag's burst vent opened when its gauge pressure was 1000 Pa.
        let main = &run.summary.bags[0];
        let t_burst = main.vents[0].burst_time_s.unwrap();
        let k = run.trace.time_s.iter().position(|&t| t == t_burst).unwrap();
        assert!((run.trace.bags[0].gauge_pressure_pa[k] - 1000.0).abs() < 1e-3);
        // A lid that shuts at p_A-min closes at least once as the bag empties.
        assert!(main.vents[1].lid_closings >= 1);
    }

    #[test]
    fn step_cap_is_a_typed_error() {
        let mut d = preset("tl-stream.ron").unwrap().unwrap();
        d.solver.max_steps = 5;
        match simulate(&d) {
            Err(SimError::MaxStepsReached { steps, t }) => {
                assert_eq!(steps, 5);
                assert!(t > 0.0);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn time_limit_ends_the_stroke() {
        let mut d = preset("lee-1991-box.ron").unwrap().unwrap();
        d.solver.max_time_s = 0.02;
        let s = simulate(&d).unwrap().summary;
        assert_eq!(s.end_reason, EndReason::TimeLimit);
        assert!((s.end_time_s - 0.02).abs() < 1e-12);
        assert!(!s.passes);
    }

    #[test]
    fn rebound_is_measured_past_the_stop() {
        let mut d = sealed_box(2.0, 1.0, 300.0, 6.0);
        d.solver.run_past_stop = true;
        d.criteria.max_rebound_speed_mps = Some(1.0);
        let s = simulate(&d).unwrap().summary;
        assert_eq!(s.end_reason, EndReason::Stopped);
        // A sealed (lossless) bag gives the energy back: the payload leaves the bag at v1, and
        // is fastest a little earlier, where the gas force equals its weight.
        let r = s.rebound_speed_mps.unwrap();
        assert!(r > 6.0 && r < 6.5, "{r}");
        assert!(!s.passes);
    }

    #[test]
    fn a_larger_open_vent_lowers_the_peak_pressure() {
        let mut last = f64::INFINITY;
        for area in [0.05, 0.1, 0.2, 0.4] {
            let mut d = sealed_box(2.88, 1.2, 630.0, 6.4);
            d.bags[0].vents.push(Vent::fixed("v", area, 0.0));
            let p = simulate(&d).unwrap().summary.peak_pressure_pa;
            assert!(p < last, "{area}: {p} !< {last}");
            last = p;
        }
    }

    #[test]
    fn invalid_designs_are_refused_with_their_problems() {
        let mut d = sealed_box(2.0, 1.0, 300.0, 6.0);
        d.payload.mass_kg = 0.0;
        match simulate(&d) {
            Err(SimError::Invalid(p)) => assert!(p.at("payload.mass_kg").is_some()),
            other => panic!("{other:?}"),
        }
    }

    /// Copies share their gas states and vent flows ([`crate::run::model::landing::copies`]) only
    /// where it changes nothing: every rigid-body preset's run, summary and trace, is the same
    /// to the bit with each bag computed on its own. The TL Stream's wing bags are copies;
    /// in the level and the drifting landings they share from touch-down, in the banked
    /// ones only where they happen to hold the same gas.
    #[test]
    fn copies_change_no_bit() {
        let run_with = |d: &Design, share: bool| {
            let mut sim = Simulation::new(d, RunOptions::default(), Scratch::default());
            sim.model.body.as_mut().unwrap().share_copies = share;
            sim.run().unwrap();
            sim.finish()
        };
        let bits = |r: &Run| format!("{r:?}");
        for name in crate::document::presets::RIGID_BODY_PRESETS {
            let d = preset(name).unwrap().unwrap();
            let m = Model::new(&d);
            assert_eq!(
                m.body.as_ref().unwrap().copies,
                vec![None, None, Some(1)],
                "{name}"
            );
            assert_eq!(
                bits(&run_with(&d, true)),
                bits(&run_with(&d, false)),
                "{name}"
            );
            // The main bag made a third copy of the wing bag (the aircraft's pitch and roll
            // then set which of them hold the same gas, and when).
            let mut d3 = d.clone();
            let name0 = d3.bags[0].name.clone();
            d3.bags[0] = d3.bags[1].clone();
            d3.bags[0].name = name0;
            let m = Model::new(&d3);
            let copies = &m.body.as_ref().unwrap().copies;
            assert_eq!(copies, &vec![None, Some(0), Some(0)], "{name}");
            let (shared, own) = (run_with(&d3, true), run_with(&d3, false));
            assert_eq!(bits(&shared), bits(&own), "{name}, three copies");
        }
    }
}
