//! The landing envelope of a rigid-body design: for each drift direction, the largest drift
//! speed at touch-down at which the design still passes every criterion, and the criterion
//! that stops it.
//!
//! Pass and fail need not be monotone in the drift speed (a little drift can pitch the body
//! back to level; a lid may shut at one speed and not at the next), so each direction is first
//! scanned from zero in steps of [`LandingEnvelopeSpec::scan_step_mps`] and the first failing
//! step is then bisected against the last passing one to
//! [`LandingEnvelopeSpec::tolerance_mps`]. The result is the largest speed below the *first*
//! failure: a pass window above a failure is not reported. Directions are independent and run
//! in parallel on the rayon pool; every run is a summary-only simulation with early exit
//! ([`Simulator::set_early_exit`]), which changes no passing run.
//!
//! Where there are no threads (the browser), [`LandingEnvelopeSteps`] runs the same search one
//! simulation at a time on the caller's thread, directions in order ([`DirectionSearch`] is
//! one direction's search as a state machine, shared by both): the same envelope.

use crate::document::design::Design;
use crate::run::results::Summary;
use crate::run::simulation::{RunOptions, SimError, Simulator};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use thiserror::Error;

/// Largest number of directions an envelope may have.
pub const MAX_DIRECTIONS: usize = 3600;

/// What to compute.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LandingEnvelopeSpec {
    /// Drift directions (degrees, body frame: 0 nose-first, 90 to the left). Default 0, 15, …,
    /// 345.
    pub directions_deg: Vec<f64>,
    /// Largest drift speed searched (m/s). Default 12 (a rescue descent in a strong wind).
    pub max_speed_mps: f64,
    /// Width of the final bracket (m/s). Default 0.05.
    pub tolerance_mps: f64,
    /// Step of the coarse scan from zero (m/s). Default 1.
    pub scan_step_mps: f64,
}

impl Default for LandingEnvelopeSpec {
    fn default() -> Self {
        Self {
            directions_deg: (0..24).map(|k| f64::from(k) * 15.0).collect(),
            max_speed_mps: 12.0,
            tolerance_mps: 0.05,
            scan_step_mps: 1.0,
        }
    }
}

impl LandingEnvelopeSpec {
    /// Simulations needed at most per direction: the zero-drift run, the scan and the
    /// bisection.
    pub fn runs_per_direction(&self) -> usize {
        let scan = (self.max_speed_mps / self.scan_step_mps).ceil().max(1.0);
        let bisect = (self.scan_step_mps.min(self.max_speed_mps) / self.tolerance_mps)
            .log2()
            .ceil()
            .max(0.0);
        1 + scan as usize + bisect as usize
    }
}

/// The envelope in one direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DirectionLimit {
    /// Drift direction (degrees).
    pub direction_deg: f64,
    /// Largest drift speed found to pass (m/s): the passing end of the final bracket,
    /// `max_speed_mps` when every speed passed; `None` when the design fails without drift.
    pub max_speed_mps: Option<f64>,
    /// The smallest speed found to fail (m/s), the other end of the bracket; `None` when every
    /// speed up to `max_speed_mps` passed.
    pub failing_speed_mps: Option<f64>,
    /// The criteria that failed at `failing_speed_mps` (or at zero drift): check keys
    /// (`max_pitch_deg`, `no_strike`, `max_g`, …) or `run_failed`. Empty when nothing failed.
    pub limiting: Vec<String>,
    /// Simulations run for this direction.
    pub runs: usize,
}

/// The whole envelope.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LandingEnvelope {
    /// One per direction, in the spec's order (only the finished ones when cancelled).
    pub directions: Vec<DirectionLimit>,
    /// The spec's largest speed (m/s).
    pub max_speed_mps: f64,
    /// The spec's tolerance (m/s).
    pub tolerance_mps: f64,
    /// Simulations run in all.
    pub runs: usize,
    /// True when the run was cancelled before every direction finished.
    pub cancelled: bool,
}

impl LandingEnvelope {
    /// The direction with the smallest passing speed (a failure at zero drift counts as 0).
    pub fn worst(&self) -> Option<&DirectionLimit> {
        self.directions.iter().min_by(|a, b| {
            let (x, y) = (
                a.max_speed_mps.unwrap_or(-1.0),
                b.max_speed_mps.unwrap_or(-1.0),
            );
            x.total_cmp(&y)
        })
    }
}

/// Progress and cancel, shared with the thread that runs the envelope.
#[derive(Debug, Default)]
pub struct EnvelopeControl {
    /// Directions finished.
    pub done: AtomicUsize,
    /// Simulations run so far.
    pub runs: AtomicUsize,
    /// Set to stop: directions under way stop at their next simulation.
    pub cancel: AtomicBool,
}

/// Why an envelope cannot be computed.
#[derive(Debug, Error)]
pub enum LandingEnvelopeError {
    /// The design uses the vertical model.
    #[error(
        "the design has no landing section: the landing envelope needs the rigid-body model (tick \"Rigid-body landing\" in the editor)"
    )]
    NoLanding,
    /// The spec is unusable.
    #[error("landing envelope: {0}")]
    Spec(String),
    /// The design (at zero drift) does not validate.
    #[error(transparent)]
    Design(#[from] SimError),
}

/// Checks the spec: directions finite and at most [`MAX_DIRECTIONS`], speeds positive, the
/// tolerance below the scan step and at most 10⁴ steps.
pub(crate) fn check_spec(spec: &LandingEnvelopeSpec) -> Result<(), LandingEnvelopeError> {
    let bad = |s: String| Err(LandingEnvelopeError::Spec(s));
    if spec.directions_deg.is_empty() || spec.directions_deg.len() > MAX_DIRECTIONS {
        return bad(format!(
            "needs 1 to {MAX_DIRECTIONS} directions, got {}",
            spec.directions_deg.len()
        ));
    }
    if let Some(d) = spec.directions_deg.iter().find(|d| !d.is_finite()) {
        return bad(format!("direction {d} is not a finite angle"));
    }
    if !(spec.max_speed_mps.is_finite() && spec.max_speed_mps > 0.0 && spec.max_speed_mps <= 100.0)
    {
        return bad(format!(
            "max_speed_mps must be in (0, 100] m/s (the drift-speed validation limit), got {}",
            spec.max_speed_mps
        ));
    }
    let step = spec.scan_step_mps;
    if !(step.is_finite() && step > 0.0 && spec.max_speed_mps / step <= 1e4) {
        return bad(format!(
            "scan_step_mps must be positive and give at most 10000 steps, got {step}"
        ));
    }
    let tol = spec.tolerance_mps;
    if !(tol.is_finite() && tol > 0.0 && tol <= step) {
        return bad(format!(
            "tolerance_mps must be positive and at most scan_step_mps ({step}), got {tol}"
        ));
    }
    Ok(())
}

/// The keys of the criteria `s` fails: its failed checks, and the landing criteria of the
/// design judged on the landing summary when the summary has no check of that key.
pub fn failed_criteria(design: &Design, s: &Summary) -> Vec<String> {
    let mut out: Vec<String> = s
        .checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| c.key.clone())
        .collect();
    if let Some(l) = &s.landing {
        let k = &design.criteria;
        let has = |key: &str| s.checks.iter().any(|c| c.key == key);
        let mut judge = |key: &str, failed: bool| {
            if failed && !has(key) {
                out.push(key.to_owned());
            }
        };
        judge(
            "max_pitch_deg",
            k.max_pitch_deg.is_some_and(|m| l.max_pitch_deg > m),
        );
        judge(
            "max_roll_deg",
            k.max_roll_deg.is_some_and(|m| l.max_roll_deg > m),
        );
        judge(
            "max_seat_g",
            k.max_seat_g.is_some_and(|m| l.seat_peak_g > m),
        );
        judge("no_strike", !k.allow_strike && l.strike.is_some());
        judge("no_tip_over", !k.allow_tip_over && l.tipped_over);
    }
    if out.is_empty() && !s.passes {
        out.push("criteria".into());
    }
    out
}

/// Where a [`DirectionSearch`] is.
#[derive(Clone, Debug)]
enum Phase {
    /// The zero-drift run is next.
    Zero,
    /// The coarse scan: step `k` (from 1) is next.
    Scan(f64),
    /// Bisecting between the last passing speed and the first failing one.
    Bisect { hi: f64, limiting: Vec<String> },
    /// Finished.
    Done(DirectionLimit),
}

/// The search of one direction, one simulation at a time: [`DirectionSearch::next_speed`]
/// names the drift speed to run next, [`DirectionSearch::record`] takes in the criteria that
/// run failed, until the search is finished. The same speeds, in the same order, as the
/// one-shot [`run_landing_envelope`].
#[derive(Clone, Debug)]
pub struct DirectionSearch {
    direction_deg: f64,
    max_speed_mps: f64,
    scan_step_mps: f64,
    tolerance_mps: f64,
    /// The largest speed found to pass so far.
    pass: f64,
    runs: usize,
    phase: Phase,
}

impl DirectionSearch {
    /// A search of `direction_deg` under `spec` (checked by the caller).
    pub fn new(direction_deg: f64, spec: &LandingEnvelopeSpec) -> Self {
        Self {
            direction_deg,
            max_speed_mps: spec.max_speed_mps,
            scan_step_mps: spec.scan_step_mps,
            tolerance_mps: spec.tolerance_mps,
            pass: 0.0,
            runs: 0,
            phase: Phase::Zero,
        }
    }

    /// The drift direction searched (degrees).
    pub fn direction_deg(&self) -> f64 {
        self.direction_deg
    }

    /// The drift speed to run next (m/s); `None` once the search is finished.
    pub fn next_speed(&self) -> Option<f64> {
        match &self.phase {
            Phase::Zero => Some(0.0),
            Phase::Scan(k) => Some((k * self.scan_step_mps).min(self.max_speed_mps)),
            Phase::Bisect { hi, .. } => Some(0.5 * (self.pass + hi)),
            Phase::Done(_) => None,
        }
    }

    /// Takes in the criteria failed at [`DirectionSearch::next_speed`] (empty: it passed).
    /// Does nothing once the search is finished.
    pub fn record(&mut self, failed: Vec<String>) {
        let Some(v) = self.next_speed() else { return };
        self.runs += 1;
        let direction_deg = self.direction_deg;
        let done = |max_speed_mps, failing_speed_mps, limiting, runs| {
            Phase::Done(DirectionLimit {
                direction_deg,
                max_speed_mps,
                failing_speed_mps,
                limiting,
                runs,
            })
        };
        let phase = std::mem::replace(&mut self.phase, Phase::Zero);
        self.phase = match phase {
            Phase::Zero if !failed.is_empty() => done(None, Some(0.0), failed, self.runs),
            Phase::Zero => Phase::Scan(1.0),
            Phase::Scan(k) if failed.is_empty() => {
                self.pass = v;
                if self.pass < self.max_speed_mps {
                    Phase::Scan(k + 1.0)
                } else {
                    done(Some(self.max_speed_mps), None, Vec::new(), self.runs)
                }
            }
            Phase::Scan(_) => self.bisect(v, failed),
            Phase::Bisect { hi, limiting } => {
                if failed.is_empty() {
                    self.pass = v;
                    self.bisect(hi, limiting)
                } else {
                    self.bisect(v, failed)
                }
            }
            Phase::Done(d) => Phase::Done(d),
        };
    }

    /// Bisects between the passing speed and `hi` (failing `limiting`), or ends the search
    /// once the bracket is within the tolerance.
    fn bisect(&self, hi: f64, limiting: Vec<String>) -> Phase {
        if hi - self.pass > self.tolerance_mps {
            Phase::Bisect { hi, limiting }
        } else {
            Phase::Done(DirectionLimit {
                direction_deg: self.direction_deg,
                max_speed_mps: Some(self.pass),
                failing_speed_mps: Some(hi),
                limiting,
                runs: self.runs,
            })
        }
    }

    /// The direction's limit, once the search is finished.
    pub fn result(&self) -> Option<&DirectionLimit> {
        match &self.phase {
            Phase::Done(d) => Some(d),
            _ => None,
        }
    }
}

/// The criteria `zero` (the checked zero-drift design) fails drifting at `speed_mps` towards
/// `direction_deg`: one summary-only simulation (`run_failed` when it does not run).
fn failed_at(
    sim: &mut Simulator,
    zero: &Design,
    direction_deg: f64,
    speed_mps: f64,
) -> Vec<String> {
    let mut design = zero.clone();
    if let Some(l) = &mut design.landing {
        l.touchdown.drift_speed_mps = speed_mps;
        l.touchdown.drift_direction_deg = direction_deg;
    }
    match sim.run(&design, RunOptions { trace: false }) {
        Ok(run) => failed_criteria(&design, &run.summary),
        Err(_) => vec!["run_failed".into()],
    }
}

/// One direction's search; `None` when cancelled.
fn search(
    sim: &mut Simulator,
    zero: &Design,
    direction_deg: f64,
    spec: &LandingEnvelopeSpec,
    control: &EnvelopeControl,
) -> Option<DirectionLimit> {
    let mut s = DirectionSearch::new(direction_deg, spec);
    while let Some(v) = s.next_speed() {
        if control.cancel.load(Ordering::Relaxed) {
            return None;
        }
        control.runs.fetch_add(1, Ordering::Relaxed);
        s.record(failed_at(sim, zero, direction_deg, v));
    }
    s.result().cloned()
}

/// Checks `base` and `spec` and gives the design at zero drift that every run starts from.
fn zero_drift(base: &Design, spec: &LandingEnvelopeSpec) -> Result<Design, LandingEnvelopeError> {
    if base.landing.is_none() {
        return Err(LandingEnvelopeError::NoLanding);
    }
    check_spec(spec)?;
    let mut zero = base.clone();
    if let Some(l) = &mut zero.landing {
        l.touchdown.drift_speed_mps = 0.0;
    }
    zero.validate().map_err(SimError::from)?;
    Ok(zero)
}

/// The envelope of the directions found (in the spec's order), `cancelled` when some are
/// missing.
fn envelope(
    directions: Vec<DirectionLimit>,
    spec: &LandingEnvelopeSpec,
    cancelled: bool,
) -> LandingEnvelope {
    LandingEnvelope {
        runs: directions.iter().map(|d| d.runs).sum(),
        directions,
        max_speed_mps: spec.max_speed_mps,
        tolerance_mps: spec.tolerance_mps,
        cancelled,
    }
}

/// Computes the landing envelope of `base` (its drift speed and direction are replaced).
/// `on_direction` is called (from the pool's threads) as each direction finishes;
/// `control` counts directions and runs and is read for cancel before every simulation.
pub fn run_landing_envelope(
    base: &Design,
    spec: &LandingEnvelopeSpec,
    control: &EnvelopeControl,
    on_direction: impl Fn(&DirectionLimit) + Sync,
) -> Result<LandingEnvelope, LandingEnvelopeError> {
    let zero = zero_drift(base, spec)?;
    let found: Vec<Option<DirectionLimit>> = spec
        .directions_deg
        .par_iter()
        .map_init(Simulator::new, |sim, &dir| {
            sim.set_early_exit(true);
            let r = search(sim, &zero, dir, spec, control);
            if let Some(r) = &r {
                control.done.fetch_add(1, Ordering::Relaxed);
                on_direction(r);
            }
            r
        })
        .collect();
    let cancelled = found.iter().any(Option::is_none);
    Ok(envelope(
        found.into_iter().flatten().collect(),
        spec,
        cancelled,
    ))
}

/// The landing envelope one simulation at a time on the caller's thread, directions in the
/// spec's order (for the browser, which has no threads: a frame runs a few steps). The same
/// envelope as [`run_landing_envelope`] for the same inputs.
pub struct LandingEnvelopeSteps {
    zero: Design,
    spec: LandingEnvelopeSpec,
    sim: Simulator,
    /// The direction under way (`None` once every direction is finished).
    search: Option<DirectionSearch>,
    directions: Vec<DirectionLimit>,
}

impl LandingEnvelopeSteps {
    /// Checks `base` and `spec` (the errors of [`run_landing_envelope`]) and gets ready to
    /// step.
    pub fn new(base: &Design, spec: &LandingEnvelopeSpec) -> Result<Self, LandingEnvelopeError> {
        let zero = zero_drift(base, spec)?;
        let mut sim = Simulator::new();
        sim.set_early_exit(true);
        Ok(Self {
            search: Some(DirectionSearch::new(spec.directions_deg[0], spec)),
            zero,
            spec: spec.clone(),
            sim,
            directions: Vec::new(),
        })
    }

    /// True once every direction is finished.
    pub fn finished(&self) -> bool {
        self.search.is_none()
    }

    /// Runs the next simulation, counting it (and a finished direction) in `control`;
    /// gives the direction it finished, if it did. Does nothing once finished (cancel is
    /// the caller's: stop stepping and take [`LandingEnvelopeSteps::envelope`]).
    pub fn step(&mut self, control: &EnvelopeControl) -> Option<DirectionLimit> {
        let s = self.search.as_mut()?;
        let v = s.next_speed()?;
        control.runs.fetch_add(1, Ordering::Relaxed);
        s.record(failed_at(&mut self.sim, &self.zero, s.direction_deg(), v));
        let done = s.result()?.clone();
        self.directions.push(done.clone());
        control.done.fetch_add(1, Ordering::Relaxed);
        self.search = self
            .spec
            .directions_deg
            .get(self.directions.len())
            .map(|&dir| DirectionSearch::new(dir, &self.spec));
        Some(done)
    }

    /// The envelope of the directions finished so far (cancelled when some are not).
    pub fn envelope(&self) -> LandingEnvelope {
        envelope(self.directions.clone(), &self.spec, !self.finished())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    fn level() -> Design {
        preset("tl-stream-level.ron").unwrap().unwrap()
    }

    fn quick(dirs: &[f64]) -> LandingEnvelopeSpec {
        LandingEnvelopeSpec {
            directions_deg: dirs.to_vec(),
            max_speed_mps: 8.0,
            tolerance_mps: 0.1,
            scan_step_mps: 2.0,
        }
    }

    #[test]
    fn a_symmetric_design_has_a_symmetric_envelope() {
        // The level TL Stream is mirror-symmetric about its x–z plane: drifting left and
        // right, or 30° off the nose either way, give the same limit.
        let d = level();
        let spec = quick(&[90.0, 270.0]);
        let env = run_landing_envelope(&d, &spec, &EnvelopeControl::default(), |_| {}).unwrap();
        assert_eq!(env.directions.len(), 2);
        assert!(!env.cancelled);
        for pair in env.directions.chunks(2) {
            let (a, b) = (&pair[0], &pair[1]);
            match (a.max_speed_mps, b.max_speed_mps) {
                (Some(x), Some(y)) => assert!((x - y).abs() <= spec.tolerance_mps, "{a:?} {b:?}"),
                (x, y) => assert_eq!(x, y, "{a:?} {b:?}"),
            }
            assert_eq!(a.limiting, b.limiting);
        }
        assert_eq!(
            env.runs,
            env.directions.iter().map(|d| d.runs).sum::<usize>()
        );
    }

    #[test]
    fn a_design_that_fails_without_drift_has_no_envelope() {
        let mut d = level();
        d.criteria.max_g = Some(1.0);
        let env = run_landing_envelope(
            &d,
            &quick(&[0.0, 90.0, 180.0]),
            &EnvelopeControl::default(),
            |_| {},
        )
        .unwrap();
        for r in &env.directions {
            assert_eq!(r.max_speed_mps, None);
            assert_eq!(r.failing_speed_mps, Some(0.0));
            assert!(r.limiting.contains(&"max_g".to_owned()), "{r:?}");
            assert_eq!(r.runs, 1);
        }
        assert_eq!(env.worst().map(|w| w.max_speed_mps), Some(None));
    }

    #[test]
    fn the_boundary_is_bracketed_to_the_tolerance() {
        // A tight pitch limit makes the nose-first drift fail somewhere below 8 m/s.
        let mut d = level();
        d.criteria.max_pitch_deg = Some(4.0);
        let spec = quick(&[0.0]);
        let env = run_landing_envelope(&d, &spec, &EnvelopeControl::default(), |_| {}).unwrap();
        let r = &env.directions[0];
        if let (Some(pass), Some(fail)) = (r.max_speed_mps, r.failing_speed_mps) {
            assert!(fail > pass && fail - pass <= spec.tolerance_mps, "{r:?}");
            assert!(!r.limiting.is_empty());
            for (v, passes) in [(pass, true), (fail, false)] {
                let mut x = d.clone();
                let l = x.landing.as_mut().unwrap();
                l.touchdown.drift_speed_mps = v;
                l.touchdown.drift_direction_deg = 0.0;
                let s = crate::run::simulation::simulate_with(&x, RunOptions { trace: false })
                    .unwrap()
                    .summary;
                assert_eq!(failed_criteria(&x, &s).is_empty(), passes, "{v}: {r:?}");
            }
        } else {
            assert_eq!(r.max_speed_mps, Some(8.0), "{r:?}");
        }
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let vertical = preset("tl-stream.ron").unwrap().unwrap();
        let c = EnvelopeControl::default();
        assert!(matches!(
            run_landing_envelope(&vertical, &LandingEnvelopeSpec::default(), &c, |_| {}),
            Err(LandingEnvelopeError::NoLanding)
        ));
        for spec in [
            LandingEnvelopeSpec {
                directions_deg: vec![],
                ..quick(&[0.0])
            },
            LandingEnvelopeSpec {
                directions_deg: vec![f64::NAN],
                ..quick(&[0.0])
            },
            LandingEnvelopeSpec {
                tolerance_mps: 0.0,
                ..quick(&[0.0])
            },
            LandingEnvelopeSpec {
                max_speed_mps: -1.0,
                ..quick(&[0.0])
            },
            LandingEnvelopeSpec {
                scan_step_mps: 1e-9,
                ..quick(&[0.0])
            },
        ] {
            assert!(matches!(
                run_landing_envelope(&level(), &spec, &c, |_| {}),
                Err(LandingEnvelopeError::Spec(_))
            ));
        }
        let mut broken = level();
        broken.payload.mass_kg = -1.0;
        assert!(matches!(
            run_landing_envelope(&broken, &quick(&[0.0]), &c, |_| {}),
            Err(LandingEnvelopeError::Design(_))
        ));
    }

    #[test]
    fn cancel_stops_early_and_says_so() {
        let c = EnvelopeControl::default();
        c.cancel.store(true, Ordering::Relaxed);
        let env = run_landing_envelope(&level(), &quick(&[0.0, 90.0]), &c, |_| {}).unwrap();
        assert!(env.cancelled);
        assert!(env.directions.is_empty());
        assert_eq!(c.runs.load(Ordering::Relaxed), 0);
    }

    /// Steps `base` through `spec` to the end, as the browser does.
    fn stepped(base: &Design, spec: &LandingEnvelopeSpec, c: &EnvelopeControl) -> LandingEnvelope {
        let mut steps = LandingEnvelopeSteps::new(base, spec).unwrap();
        let mut finished = Vec::new();
        while !steps.finished() {
            finished.extend(steps.step(c));
        }
        assert!(steps.step(c).is_none());
        let env = steps.envelope();
        assert_eq!(finished, env.directions);
        env
    }

    #[test]
    fn stepping_gives_the_envelope_of_the_one_shot_run() {
        // The level design strikes nose first and a tight pitch limit stops more directions (both
        // bisected); a tight g limit fails them all at zero.
        let mut tight = level();
        tight.criteria.max_pitch_deg = Some(4.0);
        let mut failing = level();
        failing.criteria.max_g = Some(1.0);
        let spec = quick(&[0.0, 45.0, 90.0, 180.0, 300.0]);
        let mut bisected = false;
        for d in [level(), tight, failing] {
            let (a, b) = (EnvelopeControl::default(), EnvelopeControl::default());
            let one_shot = run_landing_envelope(&d, &spec, &a, |_| {}).unwrap();
            let steps = stepped(&d, &spec, &b);
            assert_eq!(one_shot, steps);
            assert!(!steps.cancelled);
            assert_eq!(b.runs.load(Ordering::Relaxed), steps.runs);
            assert_eq!(b.done.load(Ordering::Relaxed), 5);
            assert_eq!(
                a.runs.load(Ordering::Relaxed),
                b.runs.load(Ordering::Relaxed)
            );
            bisected |= steps
                .directions
                .iter()
                .any(|r| r.max_speed_mps.is_some() && r.failing_speed_mps.is_some());
        }
        assert!(bisected, "some direction is bisected to a criterion");
        // Stopped part-way, the finished directions make a cancelled envelope.
        let c = EnvelopeControl::default();
        let mut steps = LandingEnvelopeSteps::new(&level(), &spec).unwrap();
        while c.done.load(Ordering::Relaxed) < 2 {
            steps.step(&c);
        }
        let part = steps.envelope();
        assert!(part.cancelled);
        assert_eq!(part.directions.len(), 2);
        // The checks are those of the one-shot run.
        let vertical = preset("tl-stream.ron").unwrap().unwrap();
        assert!(matches!(
            LandingEnvelopeSteps::new(&vertical, &spec),
            Err(LandingEnvelopeError::NoLanding)
        ));
        assert!(matches!(
            LandingEnvelopeSteps::new(&level(), &quick(&[])),
            Err(LandingEnvelopeError::Spec(_))
        ));
    }

    #[test]
    fn the_default_spec_bounds_its_runs() {
        let s = LandingEnvelopeSpec::default();
        assert_eq!(s.directions_deg.len(), 24);
        assert_eq!(s.directions_deg[23], 345.0);
        // 1 at zero drift, 12 scan steps, 5 halvings of 1 m/s down to 0.05.
        assert_eq!(s.runs_per_direction(), 18);
    }
}
