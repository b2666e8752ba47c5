//! Running the simulation for the editor: in the same frame when it is fast, on a worker
//! thread when it may not be, so the window never stops responding (in the browser, which has
//! no threads, always in the frame).

use airbag_core::{Design, Run, SimError, simulate};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Condvar, Mutex};
use web_time::{Duration, Instant};

/// Trace spacing used for plotting (s): smooth curves at any zoom a stroke needs.
pub const PLOT_INTERVAL_S: f64 = 0.5e-3;

/// A run longer than this (by the last measurement) goes to the worker thread.
const INLINE_BUDGET: Duration = Duration::from_millis(6);

/// A step cap above which a run may take longer than a frame, whatever the last one took.
const INLINE_MAX_STEPS: usize = 200_000;

/// One finished simulation of one design.
#[derive(Clone, Debug)]
pub struct RunRecord {
    /// Increasing number of the request that produced it.
    pub generation: u64,
    /// The design as edited (without the plotting trace spacing).
    pub design: Design,
    /// The run, or why there is none.
    pub outcome: Result<Arc<Run>, SimError>,
    /// Wall-clock time of the simulation.
    pub elapsed: Duration,
    /// True when it ran on the worker thread.
    pub on_worker: bool,
}

impl RunRecord {
    /// The run, if it succeeded.
    pub fn run(&self) -> Option<&Arc<Run>> {
        self.outcome.as_ref().ok()
    }
}

/// The design as simulated for plots: a trace point at least every [`PLOT_INTERVAL_S`].
pub fn plot_design(design: &Design) -> Design {
    let mut d = design.clone();
    let dt = d
        .solver
        .output_interval_s
        .filter(|dt| dt.is_finite() && *dt > 0.0)
        .map_or(PLOT_INTERVAL_S, |dt| dt.min(PLOT_INTERVAL_S));
    // Keep within the core's million-point validation limit.
    let dt = dt.max(d.solver.max_time_s / 5e5);
    d.solver.output_interval_s = Some(dt);
    d
}

/// Simulates `design` for the workbench, timing it.
pub fn run_now(generation: u64, design: &Design, on_worker: bool) -> RunRecord {
    let start = Instant::now();
    let outcome = simulate(&plot_design(design)).map(Arc::new);
    RunRecord {
        generation,
        design: design.clone(),
        outcome,
        elapsed: start.elapsed(),
        on_worker,
    }
}

/// The job slot shared with the worker: only the newest request waits.
type Slot = Arc<(Mutex<Option<(u64, Design)>>, Condvar)>;

struct Worker {
    slot: Slot,
    results: Receiver<RunRecord>,
}

impl Worker {
    fn spawn(ctx: Option<egui::Context>) -> Option<Self> {
        // The browser has no threads: a slow run is simulated in its frame instead (one run
        // cannot be cut into slices; the presets take well under a millisecond there).
        if cfg!(target_arch = "wasm32") {
            return None;
        }
        let slot: Slot = Arc::new((Mutex::new(None), Condvar::new()));
        let (tx, results): (Sender<RunRecord>, _) = channel();
        let thread_slot = Arc::clone(&slot);
        std::thread::Builder::new()
            .name("airbag-sim".into())
            .spawn(move || {
                loop {
                    let job = {
                        let (lock, cv) = &*thread_slot;
                        let Ok(mut guard) = lock.lock() else { return };
                        loop {
                            if let Some(job) = guard.take() {
                                break job;
                            }
                            match cv.wait(guard) {
                                Ok(g) => guard = g,
                                Err(_) => return,
                            }
                        }
                    };
                    let record = run_now(job.0, &job.1, true);
                    if tx.send(record).is_err() {
                        return;
                    }
                    if let Some(ctx) = &ctx {
                        ctx.request_repaint();
                    }
                }
            })
            .ok()?;
        Some(Self { slot, results })
    }

    fn submit(&self, generation: u64, design: Design) {
        let (lock, cv) = &*self.slot;
        if let Ok(mut guard) = lock.lock() {
            *guard = Some((generation, design));
            cv.notify_one();
        }
    }
}

/// Runs designs and keeps the latest record and the latest successful one.
pub struct Runner {
    generation: u64,
    /// Newest record received (may be an error).
    latest: Option<RunRecord>,
    /// Newest successful record: what the plots and results show.
    good: Option<RunRecord>,
    /// The generation last submitted to the worker and not yet received.
    waiting: Option<u64>,
    last_elapsed: Duration,
    /// The last run failed (e.g. hit its step cap): the next may be as slow, so it goes to
    /// the worker whatever it took.
    last_failed: bool,
    worker: Option<Worker>,
    ctx: Option<egui::Context>,
}

impl Default for Runner {
    fn default() -> Self {
        Self::new(None)
    }
}

impl Runner {
    /// A runner; `ctx` is asked to repaint when a worker result arrives.
    pub fn new(ctx: Option<egui::Context>) -> Self {
        Self {
            generation: 0,
            latest: None,
            good: None,
            waiting: None,
            last_elapsed: Duration::ZERO,
            last_failed: false,
            worker: None,
            ctx,
        }
    }

    /// Runs a (valid) design: now if it is expected to fit in a frame, else on the worker.
    pub fn submit(&mut self, design: &Design) {
        self.generation += 1;
        let fast = self.last_elapsed < INLINE_BUDGET
            && !self.last_failed
            && design.solver.max_steps <= INLINE_MAX_STEPS;
        if fast && self.waiting.is_none() {
            let record = run_now(self.generation, design, false);
            self.accept(record);
            return;
        }
        if self.worker.is_none() {
            self.worker = Worker::spawn(self.ctx.clone());
        }
        match &self.worker {
            Some(worker) => {
                worker.submit(self.generation, design.clone());
                self.waiting = Some(self.generation);
            }
            None => {
                let record = run_now(self.generation, design, false);
                self.accept(record);
            }
        }
    }

    /// Takes in finished worker results; returns true when something new arrived.
    pub fn poll(&mut self) -> bool {
        let mut got = Vec::new();
        if let Some(worker) = &self.worker {
            while let Ok(record) = worker.results.try_recv() {
                got.push(record);
            }
        }
        let any = !got.is_empty();
        for record in got {
            if self.waiting == Some(record.generation) {
                self.waiting = None;
            }
            self.accept(record);
        }
        any
    }

    fn accept(&mut self, record: RunRecord) {
        if self
            .latest
            .as_ref()
            .is_some_and(|l| l.generation > record.generation)
        {
            return;
        }
        self.last_elapsed = record.elapsed;
        self.last_failed = record.outcome.is_err();
        if record.outcome.is_ok() {
            self.good = Some(record.clone());
        }
        self.latest = Some(record);
    }

    /// The newest record, which may be a failed run.
    pub fn latest(&self) -> Option<&RunRecord> {
        self.latest.as_ref()
    }

    /// The newest successful run: what is on screen.
    pub fn good(&self) -> Option<&RunRecord> {
        self.good.as_ref()
    }

    /// True while a worker run is under way.
    pub fn busy(&self) -> bool {
        self.waiting.is_some()
    }
}
