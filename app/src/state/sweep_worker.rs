//! A design-space sweep on a worker thread: `airbag_core::study::sweep::run_sweep` (itself parallel on
//! the rayon pool) streams its rows back over a channel while the window keeps painting.
//!
//! In the browser there are no threads: the sweep runs in slices of the grid at each poll (a
//! few milliseconds per frame), the slices' reports merged as the shards of a cluster sweep are
//! (`sweep_shard::merge_sweep_reports`, which gives exactly the whole sweep's report), with the
//! same progress, rows and cancel.

use crate::state::job::Job;
use airbag_core::Design;
use airbag_core::study::sweep::{
    SweepControl, SweepError, SweepReport, SweepRow, SweepSpec, run_sweep, run_sweep_range,
};
use airbag_core::study::sweep_shard::merge_sweep_reports;
use std::sync::atomic::Ordering;

/// Most rows kept for the table; a bigger grid keeps only the report's best rows.
pub const MAX_ROWS: usize = 100_000;

/// Grid points per slice in the browser (a slice is repeated until
/// [`SLICE_TIME`](crate::state::job::SLICE_TIME) is spent).
const SLICE_POINTS: usize = 8;

/// A sweep under way: its parts are the rows finished (empty when the rows are not kept),
/// its end the report.
pub type SweepJob = Job<SweepControl, Vec<SweepRow>, Result<SweepReport, SweepError>>;

/// True when every row of a grid of `total` points is streamed back (at most [`MAX_ROWS`]).
pub fn keeps_rows(total: usize) -> bool {
    total <= MAX_ROWS
}

impl SweepJob {
    /// Starts `spec` over `base` on a new thread (in the browser: in slices at each
    /// [`Job::poll`]); `ctx` is asked to repaint as rows arrive.
    pub fn start(
        base: &Design,
        spec: &SweepSpec,
        total: usize,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        if cfg!(target_arch = "wasm32") {
            return Ok(Self::start_sliced(base, spec, total, ctx));
        }
        let keep_rows = keeps_rows(total);
        let (base, spec) = (base.clone(), spec.clone());
        Self::thread(
            "airbag-sweep",
            total,
            ctx,
            || Err(SweepError::Grid("the sweep thread stopped".into())),
            move |control, out| {
                run_sweep(&base, &spec, control, |rows| {
                    if keep_rows {
                        out.send(rows.to_vec());
                    }
                    out.repaint_now_and_then();
                })
            },
        )
        .map_err(|e| format!("cannot start the sweep thread: {e}"))
    }

    /// Starts `spec` over `base` to run in slices of the grid at each [`Job::poll`] on the
    /// caller's thread (the browser's way; the same rows and report as [`Self::start`]): the slices'
    /// reports are merged as a cluster sweep's shards are.
    pub fn start_sliced(
        base: &Design,
        spec: &SweepSpec,
        total: usize,
        ctx: Option<egui::Context>,
    ) -> Self {
        let (base, spec) = (base.clone(), spec.clone());
        let keep_rows = keeps_rows(total);
        let mut next = 0;
        let mut report: Option<SweepReport> = None;
        Self::sliced(total, ctx, move |control, parts| {
            let so_far = match report.take() {
                Some(r) => r,
                // The empty range checks the grid and gives the report's frame.
                None => match run_sweep_range(&base, &spec, 0..0, control, |_| {}) {
                    Ok(r) => r,
                    Err(e) => return Some(Err(e)),
                },
            };
            if control.cancel.load(Ordering::Relaxed) || next >= so_far.total {
                let mut so_far = so_far;
                so_far.cancelled |= next < so_far.total;
                return Some(Ok(so_far));
            }
            let end = (next + SLICE_POINTS).min(so_far.total);
            let mut rows = Vec::new();
            let part = run_sweep_range(&base, &spec, next..end, &SweepControl::default(), |r| {
                if keep_rows {
                    rows.extend_from_slice(r);
                }
            });
            let part = match part {
                Ok(p) => p,
                Err(e) => return Some(Err(e)),
            };
            if !rows.is_empty() {
                parts.push(rows);
            }
            report = merge_sweep_reports(&[so_far, part], spec.keep_best);
            next = end;
            control.done.store(end, Ordering::Relaxed);
            None
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::param::Split;
    use airbag_core::document::presets::default_design;
    use airbag_core::study::sweep::{SweepParameter, Values};
    use web_time::{Duration, Instant};

    fn finish(job: &mut SweepJob) -> (Vec<SweepRow>, SweepReport) {
        let started = Instant::now();
        let mut rows = Vec::new();
        loop {
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "the sweep hangs"
            );
            let polled = job.poll();
            rows.extend(polled.parts.into_iter().flatten());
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
