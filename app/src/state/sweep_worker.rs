//! A design-space sweep on a worker thread: `airbag_core::study::sweep::run_sweep` (itself parallel on
//! the rayon pool) streams its rows back over a channel while the window keeps painting.
//!
//! In the browser there are no threads: the sweep runs in slices of the grid at each poll (a
//! few milliseconds per frame), the slices' reports merged as the shards of a cluster sweep are
//! (`sweep_shard::merge_sweep_reports`, which gives exactly the whole sweep's report), with the
//! same progress, rows and cancel.

use crate::state::job::{self, Inbox};
use airbag_core::Design;
use airbag_core::study::sweep::{
    SweepControl, SweepError, SweepReport, SweepRow, SweepSpec, run_sweep, run_sweep_range,
};
use airbag_core::study::sweep_shard::merge_sweep_reports;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use web_time::{Duration, Instant};

/// Most rows kept for the table; a bigger grid keeps only the report's best rows.
pub const MAX_ROWS: usize = 100_000;

/// Grid points per slice in the browser (a slice is repeated until [`job::SLICE_TIME`] is
/// spent).
const SLICE_POINTS: usize = 8;

/// Where a sweep runs.
enum Engine {
    /// On its own thread, sending rows.
    Thread(Inbox<Vec<SweepRow>, Result<SweepReport, SweepError>>),
    /// In slices at each poll, on the caller's thread.
    Slices(Box<Slices>),
}

/// A sweep run in slices: what is left and the report so far.
struct Slices {
    base: Design,
    spec: SweepSpec,
    next: usize,
    report: Option<SweepReport>,
    ctx: Option<egui::Context>,
}

/// A sweep under way.
pub struct SweepJob {
    control: Arc<SweepControl>,
    engine: Engine,
    /// Grid points in the sweep.
    pub total: usize,
    started: Instant,
    /// True when every row is streamed back (the grid has at most [`MAX_ROWS`] points).
    pub keep_rows: bool,
}

/// What polling a job produced.
#[derive(Default)]
pub struct Polled {
    /// Rows finished since the last poll (empty when the rows are not kept).
    pub rows: Vec<SweepRow>,
    /// The report, once the sweep has ended.
    pub done: Option<Result<SweepReport, SweepError>>,
}

impl SweepJob {
    /// Starts `spec` over `base` on a new thread (in the browser: in slices at each
    /// [`SweepJob::poll`]); `ctx` is asked to repaint as rows arrive.
    pub fn start(
        base: &Design,
        spec: &SweepSpec,
        total: usize,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        if cfg!(target_arch = "wasm32") {
            return Ok(Self::start_sliced(base, spec, total, ctx));
        }
        let control = Arc::new(SweepControl::default());
        let keep_rows = total <= MAX_ROWS;
        let (base, spec, thread_control) = (base.clone(), spec.clone(), Arc::clone(&control));
        let inbox = job::spawn("airbag-sweep", ctx, move |out| {
            run_sweep(&base, &spec, &thread_control, |rows| {
                if keep_rows {
                    out.send(rows.to_vec());
                }
                out.repaint_now_and_then();
            })
        })
        .map_err(|e| format!("cannot start the sweep thread: {e}"))?;
        Ok(Self {
            control,
            engine: Engine::Thread(inbox),
            total,
            started: Instant::now(),
            keep_rows,
        })
    }

    /// Starts `spec` over `base` to run in slices of the grid at each [`SweepJob::poll`] on
    /// the caller's thread (the browser's way; the same rows and report as [`SweepJob::start`]).
    pub fn start_sliced(
        base: &Design,
        spec: &SweepSpec,
        total: usize,
        ctx: Option<egui::Context>,
    ) -> Self {
        Self {
            control: Arc::new(SweepControl::default()),
            engine: Engine::Slices(Box::new(Slices {
                base: base.clone(),
                spec: spec.clone(),
                next: 0,
                report: None,
                ctx,
            })),
            total,
            started: Instant::now(),
            keep_rows: total <= MAX_ROWS,
        }
    }

    /// Grid points evaluated so far.
    pub fn done(&self) -> usize {
        self.control.done.load(Ordering::Relaxed)
    }

    /// Asks the sweep to stop after its current chunk (slice).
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

    /// Estimated time left, from the rate so far.
    pub fn eta(&self) -> Option<Duration> {
        job::eta(self.elapsed(), self.done(), self.total)
    }

    /// Takes in what the worker sent (in slices: runs the next slices first).
    pub fn poll(&mut self) -> Polled {
        let mut out = Polled::default();
        out.done = match &mut self.engine {
            Engine::Thread(inbox) => inbox.drain(
                |rows| out.rows.extend(rows),
                || Err(SweepError::Grid("the sweep thread stopped".into())),
            ),
            Engine::Slices(slices) => slices.run(&self.control, self.keep_rows, &mut out.rows),
        };
        out
    }
}

impl Slices {
    /// Runs slices for [`job::SLICE_TIME`] (at least one), their rows into `rows`; gives the
    /// report once the sweep has ended.
    fn run(
        &mut self,
        control: &SweepControl,
        keep_rows: bool,
        rows: &mut Vec<SweepRow>,
    ) -> Option<Result<SweepReport, SweepError>> {
        let keep_best = self.spec.keep_best;
        job::run_slices(self.ctx.as_ref(), || {
            let report = match self.report.take() {
                Some(r) => r,
                // The empty range checks the grid and gives the report's frame.
                None => match run_sweep_range(&self.base, &self.spec, 0..0, control, |_| {}) {
                    Ok(r) => r,
                    Err(e) => return Some(Err(e)),
                },
            };
            if control.cancel.load(Ordering::Relaxed) || self.next >= report.total {
                let mut report = report;
                report.cancelled |= self.next < report.total;
                return Some(Ok(report));
            }
            let end = (self.next + SLICE_POINTS).min(report.total);
            let part = run_sweep_range(
                &self.base,
                &self.spec,
                self.next..end,
                &SweepControl::default(),
                |r| {
                    if keep_rows {
                        rows.extend_from_slice(r);
                    }
                },
            );
            let part = match part {
                Ok(p) => p,
                Err(e) => return Some(Err(e)),
            };
            self.report = merge_sweep_reports(&[report, part], keep_best);
            self.next = end;
            control.done.store(end, Ordering::Relaxed);
            None
        })
    }
}

impl Drop for SweepJob {
    fn drop(&mut self) {
        // A job dropped (window closed, new sweep) stops its thread after the current chunk.
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::param::Split;
    use airbag_core::document::presets::default_design;
    use airbag_core::study::sweep::{SweepParameter, Values};

    fn finish(job: &mut SweepJob) -> (Vec<SweepRow>, SweepReport) {
        let started = Instant::now();
        let mut rows = Vec::new();
        loop {
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "the sweep hangs"
            );
            let polled = job.poll();
            rows.extend(polled.rows);
            if let Some(done) = polled.done {
                return (rows, done.unwrap());
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    fn spec() -> SweepSpec {
        SweepSpec {
            parameters: vec![
                SweepParameter {
                    path: "payload.mass_kg".into(),
                    values: Values::List(vec![500.0, 600.0, 700.0]),
                    split: Split::Each,
                },
                SweepParameter {
                    path: "impact.speed_mps".into(),
                    values: Values::Range {
                        lower: 10.0,
                        upper: 14.0,
                        points: 7,
                    },
                    split: Split::Each,
                },
            ],
            rtol: Some(1e-4),
            keep_best: 5,
            ..SweepSpec::default()
        }
    }

    #[test]
    fn slices_give_the_rows_and_report_of_the_thread() {
        let base = default_design();
        let mut thread = SweepJob::start(&base, &spec(), 21, None).unwrap();
        let mut sliced = SweepJob::start_sliced(&base, &spec(), 21, None);
        let (a_rows, a) = finish(&mut thread);
        let (b_rows, b) = finish(&mut sliced);
        assert_eq!(a_rows, b_rows);
        assert_eq!(a, b);
        assert_eq!(b.evaluated, 21);
        assert!(!b.cancelled);
        assert_eq!(sliced.done(), 21);
    }

    #[test]
    fn a_sliced_sweep_cancels_and_reports_a_bad_spec() {
        let base = default_design();
        let mut job = SweepJob::start_sliced(&base, &spec(), 21, None);
        // One slice (8 points) per poll at most when each poll's time is spent at once.
        if job.poll().done.is_none() {
            job.cancel();
            assert!(job.cancelling());
            let (_, report) = finish(&mut job);
            // (The first poll may have run the last slice without ending the sweep yet.)
            assert_eq!(report.cancelled, report.evaluated < 21);
            assert_eq!(report.evaluated, job.done());
        }
        let mut bad = spec();
        bad.parameters[0].path = "payload.nothing".into();
        let mut job = SweepJob::start_sliced(&base, &bad, 3, None);
        assert!(job.poll().done.is_some_and(|d| d.is_err()));
    }
}
