//! A landing envelope on a worker thread: `airbag_core::study::landing_envelope` (itself
//! parallel over directions on the rayon pool) sends each finished direction back over a
//! channel while the window keeps painting; Cancel stops it at the next simulation.
//!
//! In the browser there are no threads: the envelope runs a simulation at a time
//! (`LandingEnvelopeSteps`, directions in order) in slices at each poll (a few milliseconds
//! per frame), with the same directions, envelope, progress and cancel.

use crate::state::job::{self, Inbox};
use airbag_core::Design;
use airbag_core::study::landing_envelope::{
    DirectionLimit, EnvelopeControl, LandingEnvelope, LandingEnvelopeSpec, LandingEnvelopeSteps,
    run_landing_envelope,
};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use web_time::{Duration, Instant};

/// Where an envelope runs.
enum Engine {
    /// On its own thread, sending each direction as it finishes.
    Thread(Inbox<DirectionLimit, Result<LandingEnvelope, String>>),
    /// In slices at each poll, on the caller's thread (`Err`: the inputs do not check, said at
    /// the first poll as the thread would).
    Slices(
        Box<Result<LandingEnvelopeSteps, String>>,
        Option<egui::Context>,
    ),
}

/// A landing envelope under way.
pub struct EnvelopeJob {
    control: Arc<EnvelopeControl>,
    engine: Engine,
    /// Directions in the envelope.
    pub total: usize,
    started: Instant,
}

/// What polling a job produced.
#[derive(Default)]
pub struct Polled {
    /// Directions finished since the last poll, in the order they finished.
    pub directions: Vec<DirectionLimit>,
    /// The envelope (or why there is none), once the job has ended.
    pub done: Option<Result<LandingEnvelope, String>>,
}

impl EnvelopeJob {
    /// Starts the envelope of `base` on a new thread (in the browser: in slices at each
    /// [`EnvelopeJob::poll`]); `ctx` is asked to repaint as directions finish.
    pub fn start(
        base: &Design,
        spec: &LandingEnvelopeSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        if cfg!(target_arch = "wasm32") {
            return Ok(Self::start_sliced(base, spec, ctx));
        }
        let control = Arc::new(EnvelopeControl::default());
        let (base, spec, thread_control) = (base.clone(), spec.clone(), Arc::clone(&control));
        let total = spec.directions_deg.len();
        let inbox = job::spawn("airbag-landing-envelope", ctx, move |out| {
            let out = &*out;
            run_landing_envelope(&base, &spec, &thread_control, |d| {
                out.send(d.clone());
                out.repaint();
            })
            .map_err(|e| e.to_string())
        })
        .map_err(|e| format!("cannot start the landing-envelope thread: {e}"))?;
        Ok(Self {
            control,
            engine: Engine::Thread(inbox),
            total,
            started: Instant::now(),
        })
    }

    /// Starts the envelope of `base` to run in slices at each [`EnvelopeJob::poll`] on the
    /// caller's thread (the browser's way; the same envelope as [`EnvelopeJob::start`]).
    pub fn start_sliced(
        base: &Design,
        spec: &LandingEnvelopeSpec,
        ctx: Option<egui::Context>,
    ) -> Self {
        let steps = LandingEnvelopeSteps::new(base, spec).map_err(|e| e.to_string());
        Self {
            control: Arc::new(EnvelopeControl::default()),
            engine: Engine::Slices(Box::new(steps), ctx),
            total: spec.directions_deg.len(),
            started: Instant::now(),
        }
    }

    /// Directions finished so far.
    pub fn done(&self) -> usize {
        self.control.done.load(Ordering::Relaxed)
    }

    /// Simulations run so far.
    pub fn runs(&self) -> usize {
        self.control.runs.load(Ordering::Relaxed)
    }

    /// Asks the job to stop at its next simulation.
    pub fn cancel(&self) {
        self.control.cancel.store(true, Ordering::Relaxed);
    }

    /// True once cancelling was asked for.
    pub fn cancelling(&self) -> bool {
        self.control.cancel.load(Ordering::Relaxed)
    }

    /// Time since the start.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// Estimated time left, from the directions finished so far.
    pub fn eta(&self) -> Option<Duration> {
        job::eta(self.elapsed(), self.done(), self.total)
    }

    /// Takes in what the worker sent (in slices: runs the next simulations first).
    pub fn poll(&mut self) -> Polled {
        let mut out = Polled::default();
        out.done = match &mut self.engine {
            Engine::Thread(inbox) => inbox.drain(
                |d| out.directions.push(d),
                || Err("the landing-envelope thread stopped".into()),
            ),
            Engine::Slices(steps, ctx) => match steps.as_mut() {
                Err(e) => Some(Err(e.clone())),
                Ok(steps) => job::run_slices(ctx.as_ref(), || {
                    if self.control.cancel.load(Ordering::Relaxed) || steps.finished() {
                        return Some(Ok(steps.envelope()));
                    }
                    out.directions.extend(steps.step(&self.control));
                    None
                }),
            },
        };
        out
    }
}

impl Drop for EnvelopeJob {
    fn drop(&mut self) {
        // A job dropped (window closed, a new run) stops its thread at the next simulation.
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::presets::preset;

    fn level() -> Design {
        preset("tl-stream-level.ron").unwrap().unwrap()
    }

    fn spec() -> LandingEnvelopeSpec {
        LandingEnvelopeSpec {
            directions_deg: vec![0.0, 90.0, 180.0, 270.0],
            max_speed_mps: 6.0,
            tolerance_mps: 0.25,
            scan_step_mps: 2.0,
        }
    }

    fn finish(job: &mut EnvelopeJob) -> (Vec<DirectionLimit>, Result<LandingEnvelope, String>) {
        let started = Instant::now();
        let mut directions = Vec::new();
        loop {
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "the envelope hangs"
            );
            let polled = job.poll();
            directions.extend(polled.directions);
            if let Some(done) = polled.done {
                return (directions, done);
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    #[test]
    fn slices_give_the_directions_and_envelope_of_the_thread() {
        // A tight pitch limit makes some directions bisect to a criterion.
        let mut base = level();
        base.criteria.max_pitch_deg = Some(4.0);
        let mut thread = EnvelopeJob::start(&base, &spec(), None).unwrap();
        let mut sliced = EnvelopeJob::start_sliced(&base, &spec(), None);
        let (mut a_dirs, a) = finish(&mut thread);
        let (b_dirs, b) = finish(&mut sliced);
        let (a, b) = (a.unwrap(), b.unwrap());
        assert_eq!(a, b);
        assert!(!b.cancelled);
        assert_eq!(b.directions.len(), 4);
        // The thread finishes directions in any order, the slices in the spec's.
        a_dirs.sort_by(|x, y| x.direction_deg.total_cmp(&y.direction_deg));
        assert_eq!(a_dirs, b_dirs);
        assert_eq!(b_dirs, b.directions);
        assert_eq!((sliced.done(), sliced.runs()), (4, b.runs));
        assert_eq!(thread.runs(), sliced.runs());
    }

    #[test]
    fn a_sliced_envelope_cancels_and_reports_a_bad_design() {
        let mut job = EnvelopeJob::start_sliced(&level(), &spec(), None);
        if job.poll().done.is_none() {
            job.cancel();
            assert!(job.cancelling());
            let (_, env) = finish(&mut job);
            let env = env.unwrap();
            // (The first poll may have run the last simulation without ending the job yet.)
            assert_eq!(env.cancelled, env.directions.len() < 4);
            assert_eq!(env.directions.len(), job.done());
        }
        let vertical = preset("tl-stream.ron").unwrap().unwrap();
        let mut job = EnvelopeJob::start_sliced(&vertical, &spec(), None);
        let done = job.poll().done;
        assert!(
            done.as_ref()
                .is_some_and(|d| d.as_ref().is_err_and(|e| e.contains("rigid-body"))),
            "{:?}",
            done.map(|d| d.err())
        );
    }
}
