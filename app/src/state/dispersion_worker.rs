//! A landing dispersion on a worker thread: `airbag_core::study::dispersion::run_range`
//! (itself parallel on the rayon pool) runs every sample, then the statistics are computed
//! there too, while the window keeps painting.
//!
//! In the browser there are no threads: the samples run in slices at each poll (a few
//! milliseconds per frame) and the slices' parts are joined with `dispersion::merge`, as a
//! cluster's shards are, with the same progress and cancel.

use crate::state::job::Job;
use airbag_core::Design;
use airbag_core::study::dispersion::{
    DispersionPart, DispersionReport, DispersionSpec, Study, analyse, merge, run_range,
};
use airbag_core::study::sweep::SweepControl;
use std::sync::atomic::Ordering;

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

/// Samples per slice in the browser (a slice is repeated until
/// [`SLICE_TIME`](crate::state::job::SLICE_TIME) is spent).
const SLICE_SAMPLES: u64 = 8;

/// A study under way: no parts, its end the result (or why there is none).
pub type DispersionJob = Job<SweepControl, (), Result<DispersionResult, String>>;

impl DispersionJob {
    /// Checks `spec` against `base` and starts it on a new thread (in the browser: in slices at
    /// each [`Job::poll`]); `ctx` is asked to repaint while it runs.
    pub fn start(
        base: &Design,
        spec: &DispersionSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        if cfg!(target_arch = "wasm32") {
            return Self::start_sliced(base, spec, ctx);
        }
        let study = Study::new(base, spec).map_err(|e| e.to_string())?;
        Self::thread(
            "airbag-dispersion",
            samples(&study),
            ctx,
            || Err("the dispersion thread stopped".into()),
            move |control, out| {
                let part = run_range(&study, 0..study.len(), control, |_| {
                    out.repaint_now_and_then();
                });
                analyse(&part)
                    .map(|report| DispersionResult {
                        study,
                        part,
                        report,
                    })
                    .map_err(|e| e.to_string())
            },
        )
        .map_err(|e| format!("cannot start the dispersion thread: {e}"))
    }

    /// Checks `spec` against `base` and starts it to run in slices at each [`Job::poll`] on the
    /// caller's thread (the browser's way; the same result as [`Self::start`]): the slices' parts are
    /// joined with `dispersion::merge`, as a cluster's shards are.
    pub fn start_sliced(
        base: &Design,
        spec: &DispersionSpec,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        let study = Study::new(base, spec).map_err(|e| e.to_string())?;
        let total = study.len();
        let mut part: Option<DispersionPart> = None;
        let mut next = 0;
        Ok(Self::sliced(samples(&study), ctx, move |control, _| {
            let cancel = control.cancel.load(Ordering::Relaxed);
            if cancel || next >= total {
                let mut part = match part.take() {
                    Some(p) => p,
                    None => run_range(&study, 0..0, &SweepControl::default(), |_| {}),
                };
                part.cancelled |= next < total;
                return Some(
                    analyse(&part)
                        .map(|report| DispersionResult {
                            study: study.clone(),
                            part,
                            report,
                        })
                        .map_err(|e| e.to_string()),
                );
            }
            let end = (next + SLICE_SAMPLES).min(total);
            let slice = run_range(&study, next..end, &SweepControl::default(), |_| {});
            part = Some(match part.take() {
                Some(p) => match merge(vec![p, slice]) {
                    Ok(p) => p,
                    Err(e) => return Some(Err(e.to_string())),
                },
                None => slice,
            });
            next = end;
            control.done.store(end as usize, Ordering::Relaxed);
            None
        }))
    }
}

/// The study's samples, as units of work.
fn samples(study: &Study) -> usize {
    usize::try_from(study.len()).unwrap_or(usize::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::io::{Format, parse};
    use airbag_core::document::presets::default_design;
    use web_time::{Duration, Instant};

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
            if let Some(r) = job.poll().done {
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
        assert_eq!(sliced.total(), 30);
    }

    #[test]
    fn a_sliced_study_cancels_with_the_samples_done() {
        let base = default_design();
        let mut job = DispersionJob::start_sliced(&base, &spec(), None).unwrap();
        if job.poll().done.is_none() {
            job.cancel();
            let r = finish(&mut job);
            // (The first poll may have run the last slice without ending the study yet.)
            assert_eq!(r.part.cancelled, r.part.evaluated < 30);
            assert_eq!(r.part.evaluated, job.done() as u64);
        }
    }
}
