//! A landing dispersion on a worker thread: `airbag_core::study::dispersion::run_range`
//! (itself parallel on the rayon pool) runs every sample, then the statistics are computed
//! there too, while the window keeps painting.
//!
//! In the browser there are no threads: the samples run in slices at each poll (a few
//! milliseconds per frame) and the slices' parts are joined with `dispersion::merge`, as a
//! cluster's shards are, with the same progress and cancel.

use crate::state::job::{self, Inbox};
use airbag_core::Design;
use airbag_core::study::dispersion::{
    DispersionError, DispersionPart, DispersionReport, DispersionSpec, Study, analyse, merge,
    run_range,
};
use airbag_core::study::sweep::SweepControl;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use web_time::{Duration, Instant};

/// A finished study: the checked study (to redraw inputs and rebuild samples as designs), the
/// raw per-sample results and their statistics.
pub struct DispersionResult {
    /// The study, for inputs and sample designs.
    pub study: Study,
    /// Per-sample outputs and failed criteria.
    pub part: DispersionPart,
    /// The statistics.
    pub report: DispersionReport,
}

/// Samples per slice in the browser (a slice is repeated until [`job::SLICE_TIME`] is spent).
const SLICE_SAMPLES: u64 = 8;

/// Where a study runs.
enum Engine {
    /// On its own thread, sending the result.
    Thread(Inbox<(), Result<DispersionResult, String>>),
    /// In slices at each poll, on the caller's thread.
    Slices(Box<Slices>),
}

/// A study run in slices: the samples done so far.
struct Slices {
    study: Study,
    part: Option<DispersionPart>,
    next: u64,
    ctx: Option<egui::Context>,
}

/// A study under way.
pub struct DispersionJob {
    control: Arc<SweepControl>,
    engine: Engine,
    /// Samples in the study.
    pub total: u64,
    started: Instant,
}

impl DispersionJob {
    /// Checks `spec` against `base` and starts it on a new thread; `ctx` is asked to repaint
    /// while it runs.
    pub fn start(
        base: &Design,
        spec: &DispersionSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        if cfg!(target_arch = "wasm32") {
            return Self::start_sliced(base, spec, ctx);
        }
        let study = Study::new(base, spec).map_err(|e| e.to_string())?;
        let total = study.len();
        let control = Arc::new(SweepControl::default());
        let thread_control = Arc::clone(&control);
        let inbox = job::spawn("airbag-dispersion", ctx, move |out| {
            let part = run_range(&study, 0..study.len(), &thread_control, |_| {
                out.repaint_now_and_then();
            });
            analyse(&part)
                .map(|report| DispersionResult {
                    study,
                    part,
                    report,
                })
                .map_err(|e| e.to_string())
        })
        .map_err(|e| format!("cannot start the dispersion thread: {e}"))?;
        Ok(Self {
            control,
            engine: Engine::Thread(inbox),
            total,
            started: Instant::now(),
        })
    }

    /// Checks `spec` against `base` and starts it to run in slices at each
    /// [`DispersionJob::poll`] on the caller's thread (the browser's way; the same result as
    /// [`DispersionJob::start`]).
    pub fn start_sliced(
        base: &Design,
        spec: &DispersionSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        let study = Study::new(base, spec).map_err(|e| e.to_string())?;
        Ok(Self {
            control: Arc::new(SweepControl::default()),
            total: study.len(),
            engine: Engine::Slices(Box::new(Slices {
                study,
                part: None,
                next: 0,
                ctx,
            })),
            started: Instant::now(),
        })
    }

    /// Samples done so far.
    pub fn done(&self) -> u64 {
        self.control.done.load(Ordering::Relaxed) as u64
    }

    /// Asks the study to stop after its current chunk (the samples done are analysed).
    pub fn cancel(&self) {
        self.control.cancel.store(true, Ordering::Relaxed);
    }

    /// True once cancelling was asked for.
    pub fn cancelling(&self) -> bool {
        self.control.cancel.load(Ordering::Relaxed)
    }

    /// Estimated time left, from the rate so far.
    pub fn eta(&self) -> Option<Duration> {
        job::eta(
            self.started.elapsed(),
            self.done() as usize,
            self.total as usize,
        )
    }

    /// The result, once the study has ended (in slices: runs the next slices first).
    pub fn poll(&mut self) -> Option<Result<DispersionResult, String>> {
        match &mut self.engine {
            Engine::Thread(inbox) => {
                inbox.drain(|()| {}, || Err("the dispersion thread stopped".into()))
            }
            Engine::Slices(slices) => slices
                .run(&self.control)
                .map(|r| r.map_err(|e| e.to_string())),
        }
    }
}

impl Slices {
    /// Runs slices for [`job::SLICE_TIME`] (at least one), or ends the study.
    fn run(&mut self, control: &SweepControl) -> Option<Result<DispersionResult, DispersionError>> {
        let total = self.study.len();
        job::run_slices(self.ctx.as_ref(), || {
            let cancel = control.cancel.load(Ordering::Relaxed);
            if cancel || self.next >= total {
                let mut part = match self.part.take() {
                    Some(p) => p,
                    None => run_range(&self.study, 0..0, &SweepControl::default(), |_| {}),
                };
                part.cancelled |= self.next < total;
                let study = self.study.clone();
                return Some(analyse(&part).map(|report| DispersionResult {
                    study,
                    part,
                    report,
                }));
            }
            let end = (self.next + SLICE_SAMPLES).min(total);
            let slice = run_range(
                &self.study,
                self.next..end,
                &SweepControl::default(),
                |_| {},
            );
            self.part = Some(match self.part.take() {
                Some(p) => match merge(vec![p, slice]) {
                    Ok(p) => p,
                    Err(e) => return Some(Err(e)),
                },
                None => slice,
            });
            self.next = end;
            control.done.store(end as usize, Ordering::Relaxed);
            None
        })
    }
}

impl Drop for DispersionJob {
    fn drop(&mut self) {
        // A job dropped (window closed, new study) stops its thread after the current chunk.
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::io::{Format, parse};
    use airbag_core::document::presets::default_design;

    fn spec() -> DispersionSpec {
        let text = include_str!("../../../presets/tl-stream-dispersion.ron");
        let mut spec: DispersionSpec = parse(text, Format::Ron, None).unwrap();
        spec.samples = 30;
        spec.rtol = Some(1e-4);
        spec
    }

    fn finish(job: &mut DispersionJob) -> DispersionResult {
        let started = Instant::now();
        loop {
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "the study hangs"
            );
            if let Some(r) = job.poll() {
                return r.unwrap();
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    #[test]
    fn slices_give_the_result_of_the_thread() {
        let base = default_design();
        let a = finish(&mut DispersionJob::start(&base, &spec(), None).unwrap());
        let mut sliced = DispersionJob::start_sliced(&base, &spec(), None).unwrap();
        let b = finish(&mut sliced);
        assert_eq!(a.part, b.part);
        assert_eq!(a.report, b.report);
        assert_eq!(b.part.evaluated, 30);
        assert_eq!(sliced.done(), 30);
    }

    #[test]
    fn a_sliced_study_cancels_with_the_samples_done() {
        let base = default_design();
        let mut job = DispersionJob::start_sliced(&base, &spec(), None).unwrap();
        if job.poll().is_none() {
            job.cancel();
            let r = finish(&mut job);
            // (The first poll may have run the last slice without ending the study yet.)
            assert_eq!(r.part.cancelled, r.part.evaluated < 30);
            assert_eq!(r.part.evaluated, job.done());
        }
    }
}
