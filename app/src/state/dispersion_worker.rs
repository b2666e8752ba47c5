//! A landing dispersion on a worker thread: `airbag_core::study::dispersion::run_range`
//! (itself parallel on the rayon pool) runs every sample, then the statistics are computed
//! there too, while the window keeps painting.

use airbag_core::Design;
use airbag_core::study::dispersion::{
    DispersionError, DispersionPart, DispersionReport, DispersionSpec, Study, analyse, run_range,
};
use airbag_core::study::sweep::SweepControl;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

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

/// A study under way.
pub struct DispersionJob {
    control: Arc<SweepControl>,
    result: Receiver<Result<DispersionResult, DispersionError>>,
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
        let study = Study::new(base, spec).map_err(|e| e.to_string())?;
        let total = study.len();
        let control = Arc::new(SweepControl::default());
        let (tx, result) = channel();
        let thread_control = Arc::clone(&control);
        std::thread::Builder::new()
            .name("airbag-dispersion".into())
            .spawn(move || {
                let mut last_repaint = Instant::now();
                let part = run_range(&study, 0..study.len(), &thread_control, |_| {
                    if let Some(ctx) = &ctx
                        && last_repaint.elapsed() > Duration::from_millis(50)
                    {
                        last_repaint = Instant::now();
                        ctx.request_repaint();
                    }
                });
                let out = analyse(&part).map(|report| DispersionResult {
                    study,
                    part,
                    report,
                });
                let _ = tx.send(out);
                if let Some(ctx) = &ctx {
                    ctx.request_repaint();
                }
            })
            .map_err(|e| format!("cannot start the dispersion thread: {e}"))?;
        Ok(Self {
            control,
            result,
            total,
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
        let done = self.done();
        if done == 0 {
            return None;
        }
        let per = self.started.elapsed().as_secs_f64() / done as f64;
        Some(Duration::from_secs_f64(
            per * self.total.saturating_sub(done) as f64,
        ))
    }

    /// The result, once the study has ended.
    pub fn poll(&self) -> Option<Result<DispersionResult, String>> {
        match self.result.try_recv() {
            Ok(r) => Some(r.map_err(|e| e.to_string())),
            Err(std::sync::mpsc::TryRecvError::Empty) => None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                Some(Err("the dispersion thread stopped".into()))
            }
        }
    }
}

impl Drop for DispersionJob {
    fn drop(&mut self) {
        // A job dropped (window closed, new study) stops its thread after the current chunk.
        self.cancel();
    }
}
