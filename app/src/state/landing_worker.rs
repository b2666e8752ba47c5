//! A landing envelope on a worker thread: `airbag_core::study::landing_envelope` (itself
//! parallel over directions on the rayon pool) sends each finished direction back over a
//! channel while the window keeps painting; Cancel stops it at the next simulation.
//!
//! In the browser there are no threads: the envelope runs a simulation at a time
//! (`LandingEnvelopeSteps`, directions in order) in slices at each poll (a few milliseconds
//! per frame), with the same directions, envelope, progress and cancel.

use crate::state::job::Job;
use airbag_core::Design;
use airbag_core::study::landing_envelope::{
    DirectionLimit, EnvelopeControl, LandingEnvelope, LandingEnvelopeSpec, LandingEnvelopeSteps,
    run_landing_envelope,
};
use std::sync::atomic::Ordering;

/// A landing envelope under way: its parts are the directions finished (in the order they
/// finish), its end the envelope (or why there is none).
pub type EnvelopeJob = Job<EnvelopeControl, DirectionLimit, Result<LandingEnvelope, String>>;

impl EnvelopeJob {
    /// Starts the envelope of `base` on a new thread (in the browser: in slices at each
    /// [`Job::poll`]); `ctx` is asked to repaint as directions finish.
    pub fn start(
        base: &Design,
        spec: &LandingEnvelopeSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        if cfg!(target_arch = "wasm32") {
            return Ok(Self::start_sliced(base, spec, ctx));
        }
        let (base, spec) = (base.clone(), spec.clone());
        Self::thread(
            "airbag-landing-envelope",
            spec.directions_deg.len(),
            ctx,
            || Err("the landing-envelope thread stopped".into()),
            move |control, out| {
                let out = &*out;
                run_landing_envelope(&base, &spec, control, |d| {
                    out.send(d.clone());
                    out.repaint();
                })
                .map_err(|e| e.to_string())
            },
        )
        .map_err(|e| format!("cannot start the landing-envelope thread: {e}"))
    }

    /// Starts the envelope of `base` to run in slices at each [`Job::poll`] on the caller's
    /// thread (the browser's way; the same envelope as [`Self::start`]): a simulation at a time,
    /// directions in order. Inputs that do not check are the end at the first poll, as the
    /// thread's would be.
    pub fn start_sliced(
        base: &Design,
        spec: &LandingEnvelopeSpec,
        ctx: Option<egui::Context>,
    ) -> Self {
        let mut steps = LandingEnvelopeSteps::new(base, spec).map_err(|e| e.to_string());
        Self::sliced(
            spec.directions_deg.len(),
            ctx,
            move |control, parts| match &mut steps {
                Err(e) => Some(Err(e.clone())),
                Ok(steps) => {
                    if control.cancel.load(Ordering::Relaxed) || steps.finished() {
                        return Some(Ok(steps.envelope()));
                    }
                    parts.extend(steps.step(control));
                    None
                }
            },
        )
    }

    /// Simulations run so far.
    pub fn runs(&self) -> usize {
        self.control().runs.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::presets::preset;
    use web_time::{Duration, Instant};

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
            directions.extend(polled.parts);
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
