//! A landing envelope on a worker thread: `airbag_core::study::landing_envelope` (itself
//! parallel over directions on the rayon pool) sends each finished direction back over a
//! channel while the window keeps painting; Cancel stops it at the next simulation. The
//! browser has no threads: there starting one fails and the window says why.

use airbag_core::Design;
use airbag_core::study::landing_envelope::{
    DirectionLimit, EnvelopeControl, LandingEnvelope, LandingEnvelopeSpec, run_landing_envelope,
};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use web_time::{Duration, Instant};

/// What the worker sends back.
enum Message {
    Direction(DirectionLimit),
    Done(Result<LandingEnvelope, String>),
}

/// A landing envelope under way.
pub struct EnvelopeJob {
    control: Arc<EnvelopeControl>,
    results: Receiver<Message>,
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
    /// Starts the envelope of `base` on a new thread; `ctx` is asked to repaint as directions
    /// finish.
    pub fn start(
        base: &Design,
        spec: &LandingEnvelopeSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        let control = Arc::new(EnvelopeControl::default());
        let (tx, results) = channel();
        let total = spec.directions_deg.len();
        let (base, spec, thread_control) = (base.clone(), spec.clone(), Arc::clone(&control));
        std::thread::Builder::new()
            .name("airbag-landing-envelope".into())
            .spawn(move || {
                let report = run_landing_envelope(&base, &spec, &thread_control, |d| {
                    let _ = tx.send(Message::Direction(d.clone()));
                    if let Some(ctx) = &ctx {
                        ctx.request_repaint();
                    }
                })
                .map_err(|e| e.to_string());
                let _ = tx.send(Message::Done(report));
                if let Some(ctx) = &ctx {
                    ctx.request_repaint();
                }
            })
            .map_err(|e| format!("cannot start the landing-envelope thread: {e}"))?;
        Ok(Self {
            control,
            results,
            total,
            started: Instant::now(),
        })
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
        let done = self.done();
        if done == 0 {
            return None;
        }
        let per = self.elapsed().as_secs_f64() / done as f64;
        Some(Duration::from_secs_f64(
            per * self.total.saturating_sub(done) as f64,
        ))
    }

    /// Takes in what the worker sent.
    pub fn poll(&self) -> Polled {
        let mut out = Polled::default();
        loop {
            match self.results.try_recv() {
                Ok(Message::Direction(d)) => out.directions.push(d),
                Ok(Message::Done(r)) => {
                    out.done = Some(r);
                    break;
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    out.done = Some(Err("the landing-envelope thread stopped".into()));
                    break;
                }
            }
        }
        out
    }
}

impl Drop for EnvelopeJob {
    fn drop(&mut self) {
        // A job dropped (window closed, a new run) stops its thread at the next simulation.
        self.cancel();
    }
}
