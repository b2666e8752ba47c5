//! A design-space sweep on a worker thread: `airbag_core::study::sweep::run_sweep` (itself parallel on
//! the rayon pool) streams its rows back over a channel while the window keeps painting.

use airbag_core::Design;
use airbag_core::study::sweep::{
    SweepControl, SweepError, SweepReport, SweepRow, SweepSpec, run_sweep,
};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

/// Most rows kept for the table; a bigger grid keeps only the report's best rows.
pub const MAX_ROWS: usize = 100_000;

/// What the worker sends back.
enum Message {
    Rows(Vec<SweepRow>),
    Done(Result<SweepReport, SweepError>),
}

/// A sweep under way.
pub struct SweepJob {
    control: Arc<SweepControl>,
    results: Receiver<Message>,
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
    /// Starts `spec` over `base` on a new thread; `ctx` is asked to repaint as rows arrive.
    pub fn start(
        base: &Design,
        spec: &SweepSpec,
        total: usize,
        ctx: Option<egui::Context>,
    ) -> Result<Self, String> {
        let control = Arc::new(SweepControl::default());
        let (tx, results) = channel();
        let keep_rows = total <= MAX_ROWS;
        let (base, spec, thread_control) = (base.clone(), spec.clone(), Arc::clone(&control));
        std::thread::Builder::new()
            .name("airbag-sweep".into())
            .spawn(move || {
                let mut last_repaint = Instant::now();
                let report = run_sweep(&base, &spec, &thread_control, |rows| {
                    if keep_rows {
                        let _ = tx.send(Message::Rows(rows.to_vec()));
                    }
                    if let Some(ctx) = &ctx
                        && last_repaint.elapsed() > Duration::from_millis(50)
                    {
                        last_repaint = Instant::now();
                        ctx.request_repaint();
                    }
                });
                let _ = tx.send(Message::Done(report));
                if let Some(ctx) = &ctx {
                    ctx.request_repaint();
                }
            })
            .map_err(|e| format!("cannot start the sweep thread: {e}"))?;
        Ok(Self {
            control,
            results,
            total,
            started: Instant::now(),
            keep_rows,
        })
    }

    /// Grid points evaluated so far.
    pub fn done(&self) -> usize {
        self.control.done.load(Ordering::Relaxed)
    }

    /// Asks the sweep to stop after its current chunk.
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
                Ok(Message::Rows(rows)) => out.rows.extend(rows),
                Ok(Message::Done(report)) => {
                    out.done = Some(report);
                    break;
                }
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    out.done = Some(Err(SweepError::Grid("the sweep thread stopped".into())));
                    break;
                }
            }
        }
        out
    }
}

impl Drop for SweepJob {
    fn drop(&mut self) {
        // A job dropped (window closed, new sweep) stops its thread after the current chunk.
        self.cancel();
    }
}
