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
fn check_spec(spec: &LandingEnvelopeSpec) -> Result<(), LandingEnvelopeError> {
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

/// One direction's search; `None` when cancelled.
fn search(
    sim: &mut Simulator,
    base: &Design,
    direction_deg: f64,
    spec: &LandingEnvelopeSpec,
    control: &EnvelopeControl,
) -> Option<DirectionLimit> {
    let mut design = base.clone();
    let mut runs = 0;
    // The failed criteria at drift speed `v` (empty: it passes).
    let mut eval = |v: f64| -> Option<Vec<String>> {
        if control.cancel.load(Ordering::Relaxed) {
            return None;
        }
        if let Some(l) = &mut design.landing {
            l.touchdown.drift_speed_mps = v;
            l.touchdown.drift_direction_deg = direction_deg;
        }
        runs += 1;
        control.runs.fetch_add(1, Ordering::Relaxed);
        Some(match sim.run(&design, RunOptions { trace: false }) {
            Ok(run) => failed_criteria(&design, &run.summary),
            Err(_) => vec!["run_failed".into()],
        })
    };
    let at_zero = eval(0.0)?;
    if !at_zero.is_empty() {
        return Some(DirectionLimit {
            direction_deg,
            max_speed_mps: None,
            failing_speed_mps: Some(0.0),
            limiting: at_zero,
            runs,
        });
    }
    let v_max = spec.max_speed_mps;
    let mut pass = 0.0;
    let mut fail: Option<(f64, Vec<String>)> = None;
    let mut k = 1.0;
    while fail.is_none() && pass < v_max {
        let v = (k * spec.scan_step_mps).min(v_max);
        let failed = eval(v)?;
        if failed.is_empty() {
            pass = v;
        } else {
            fail = Some((v, failed));
        }
        k += 1.0;
    }
    let Some((mut hi, mut limiting)) = fail else {
        return Some(DirectionLimit {
            direction_deg,
            max_speed_mps: Some(v_max),
            failing_speed_mps: None,
            limiting: Vec::new(),
            runs,
        });
    };
    while hi - pass > spec.tolerance_mps {
        let mid = 0.5 * (pass + hi);
        let failed = eval(mid)?;
        if failed.is_empty() {
            pass = mid;
        } else {
            hi = mid;
            limiting = failed;
        }
    }
    Some(DirectionLimit {
        direction_deg,
        max_speed_mps: Some(pass),
        failing_speed_mps: Some(hi),
        limiting,
        runs,
    })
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
    if base.landing.is_none() {
        return Err(LandingEnvelopeError::NoLanding);
    }
    check_spec(spec)?;
    let mut zero = base.clone();
    if let Some(l) = &mut zero.landing {
        l.touchdown.drift_speed_mps = 0.0;
    }
    zero.validate().map_err(SimError::from)?;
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
    let directions: Vec<DirectionLimit> = found.into_iter().flatten().collect();
    Ok(LandingEnvelope {
        runs: directions.iter().map(|d| d.runs).sum(),
        directions,
        max_speed_mps: spec.max_speed_mps,
        tolerance_mps: spec.tolerance_mps,
        cancelled,
    })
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

    #[test]
    fn the_default_spec_bounds_its_runs() {
        let s = LandingEnvelopeSpec::default();
        assert_eq!(s.directions_deg.len(), 24);
        assert_eq!(s.directions_deg[23], 345.0);
        // 1 at zero drift, 12 scan steps, 5 halvings of 1 m/s down to 0.05.
        assert_eq!(s.runs_per_direction(), 18);
    }
}
