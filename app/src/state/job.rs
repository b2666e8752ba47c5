//! The job handle of the study workers (sweep, dispersion, landing envelope): a [`Job`] runs
//! either on its own thread, streaming parts of its result back over a channel while the
//! window keeps painting, or (in the browser, which has no threads) in time-boxed slices at
//! each poll on the caller's thread. Either way it has the same progress, time left, cancel
//! and poll; a worker only says how to run its study both ways.

use airbag_core::study::landing_envelope::EnvelopeControl;
use airbag_core::study::sweep::SweepControl;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use web_time::{Duration, Instant};

/// Time spent on slices per poll in the browser, so that the window keeps painting.
pub const SLICE_TIME: Duration = Duration::from_millis(25);

/// Least time between the repaints a worker thread asks for as it goes.
const REPAINT_EVERY: Duration = Duration::from_millis(50);

/// The counters a study shares with its job: units of work done and the cancel flag (the
/// control structs the core's studies take).
pub trait Control: Default + Send + Sync + 'static {
    /// Units of work done so far.
    fn done(&self) -> usize;
    /// Asks the study to stop at its next check.
    fn cancel(&self);
    /// True once cancelling was asked for.
    fn cancelling(&self) -> bool;
}

impl Control for SweepControl {
    fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    fn cancelling(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

impl Control for EnvelopeControl {
    fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    fn cancelling(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// What a worker thread sends back: parts as it goes, then the end.
enum Message<P, D> {
    Part(P),
    Done(D),
}

/// The worker thread's end of the channel, with the window to repaint.
pub struct Outbox<P, D> {
    tx: Sender<Message<P, D>>,
    ctx: Option<egui::Context>,
    last_repaint: Instant,
}

impl<P, D> Outbox<P, D> {
    /// Sends a part of the result.
    pub fn send(&self, part: P) {
        let _ = self.tx.send(Message::Part(part));
    }

    /// Asks the window to repaint now.
    pub fn repaint(&self) {
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
    }

    /// Asks the window to repaint, at most every 50 ms.
    pub fn repaint_now_and_then(&mut self) {
        if self.ctx.is_some() && self.last_repaint.elapsed() > REPAINT_EVERY {
            self.last_repaint = Instant::now();
            self.repaint();
        }
    }
}

/// The window's end of a worker thread's channel.
struct Inbox<P, D> {
    rx: Receiver<Message<P, D>>,
}

/// Starts `work` on a new thread called `name`; what it returns is sent back as the end, and
/// `ctx` is asked to repaint then (and whenever `work` asks through its [`Outbox`]).
fn spawn<P, D>(
    name: &str,
    ctx: Option<egui::Context>,
    work: impl FnOnce(&mut Outbox<P, D>) -> D + Send + 'static,
) -> std::io::Result<Inbox<P, D>>
where
    P: Send + 'static,
    D: Send + 'static,
{
    let (tx, rx) = channel();
    let mut outbox = Outbox {
        tx,
        ctx,
        last_repaint: Instant::now(),
    };
    std::thread::Builder::new()
        .name(name.into())
        .spawn(move || {
            let done = work(&mut outbox);
            let _ = outbox.tx.send(Message::Done(done));
            outbox.repaint();
        })?;
    Ok(Inbox { rx })
}

impl<P, D> Inbox<P, D> {
    /// Takes in what the thread sent since the last call: its parts into `parts`, then its
    /// end if it has ended (`lost()` when the thread stopped without one).
    fn drain(&self, parts: &mut Vec<P>, lost: fn() -> D) -> Option<D> {
        loop {
            match self.rx.try_recv() {
                Ok(Message::Part(p)) => parts.push(p),
                Ok(Message::Done(d)) => return Some(d),
                Err(TryRecvError::Empty) => return None,
                Err(TryRecvError::Disconnected) => return Some(lost()),
            }
        }
    }
}

/// Runs `slice` again and again for [`SLICE_TIME`] (at least once) until it gives the end,
/// which is returned; when the time is spent first, `ctx` is asked to repaint (for the next
/// slices) and the answer is `None`.
pub fn run_slices<D>(
    ctx: Option<&egui::Context>,
    mut slice: impl FnMut() -> Option<D>,
) -> Option<D> {
    let started = Instant::now();
    loop {
        if let Some(done) = slice() {
            return Some(done);
        }
        if started.elapsed() >= SLICE_TIME {
            break;
        }
    }
    if let Some(ctx) = ctx {
        ctx.request_repaint();
    }
    None
}

/// Estimated time left of `total` units of work, `done` of them in `elapsed`.
pub fn eta(elapsed: Duration, done: usize, total: usize) -> Option<Duration> {
    if done == 0 {
        return None;
    }
    let per = elapsed.as_secs_f64() / done as f64;
    Some(Duration::from_secs_f64(
        per * total.saturating_sub(done) as f64,
    ))
}

/// One slice of a sliced job: given the control, it does a little work (its parts into the
/// vector) and gives the end once there is one.
type Slice<C, P, D> = Box<dyn FnMut(&C, &mut Vec<P>) -> Option<D> + Send>;

/// Where a job runs.
enum Engine<C, P, D> {
    /// On its own thread; `lost` is the end when the thread stops without one.
    Thread { inbox: Inbox<P, D>, lost: fn() -> D },
    /// In slices at each poll, on the caller's thread.
    Slices {
        slice: Slice<C, P, D>,
        ctx: Option<egui::Context>,
    },
}

/// What polling a job produced.
pub struct Polled<P, D> {
    /// Parts of the result that arrived since the last poll, in order.
    pub parts: Vec<P>,
    /// The end, once the job has ended.
    pub done: Option<D>,
}

/// A study under way, on a thread or in slices: `C` its control (progress and cancel), `P`
/// the parts it streams back as it goes, `D` its end. Dropping it cancels it.
pub struct Job<C: Control, P, D> {
    control: Arc<C>,
    engine: Engine<C, P, D>,
    total: usize,
    started: Instant,
}

impl<C: Control, P: Send + 'static, D: Send + 'static> Job<C, P, D> {
    /// Starts `work` on a new thread called `name`, with its control and the channel back;
    /// `total` units of work are to be done, `ctx` is asked to repaint when the end arrives,
    /// and `lost` is the end if the thread stops without one (a panic).
    pub fn thread(
        name: &str,
        total: usize,
        ctx: Option<egui::Context>,
        lost: fn() -> D,
        work: impl FnOnce(&C, &mut Outbox<P, D>) -> D + Send + 'static,
    ) -> std::io::Result<Self> {
        let control = Arc::new(C::default());
        let thread_control = Arc::clone(&control);
        let inbox = spawn(name, ctx, move |out| work(&thread_control, out))?;
        Ok(Self {
            control,
            engine: Engine::Thread { inbox, lost },
            total,
            started: Instant::now(),
        })
    }

    /// A job that runs `slice` again and again at each [`Job::poll`], for [`SLICE_TIME`]
    /// per poll, on the caller's thread (the browser's way); `ctx` is asked to repaint while
    /// slices are left.
    pub fn sliced(
        total: usize,
        ctx: Option<egui::Context>,
        slice: impl FnMut(&C, &mut Vec<P>) -> Option<D> + Send + 'static,
    ) -> Self {
        Self {
            control: Arc::new(C::default()),
            engine: Engine::Slices {
                slice: Box::new(slice),
                ctx,
            },
            total,
            started: Instant::now(),
        }
    }

    /// Takes in what the worker sent (in slices: runs the next slices first).
    pub fn poll(&mut self) -> Polled<P, D> {
        let mut parts = Vec::new();
        let done = match &mut self.engine {
            Engine::Thread { inbox, lost } => inbox.drain(&mut parts, *lost),
            Engine::Slices { slice, ctx } => {
                let control = &*self.control;
                run_slices(ctx.as_ref(), || slice(control, &mut parts))
            }
        };
        Polled { parts, done }
    }
}

impl<C: Control, P, D> Job<C, P, D> {
    /// The control the study updates (for counters beyond `done`).
    pub fn control(&self) -> &C {
        &self.control
    }

    /// Units of work in the job.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Units of work done so far.
    pub fn done(&self) -> usize {
        self.control.done()
    }

    /// Asks the job to stop at the study's next check.
    pub fn cancel(&self) {
        self.control.cancel();
    }

    /// True once cancelling was asked for.
    pub fn cancelling(&self) -> bool {
        self.control.cancelling()
    }

    /// Time since the start.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// Estimated time left, from the rate so far.
    pub fn eta(&self) -> Option<Duration> {
        eta(self.elapsed(), self.done(), self.total)
    }
}

impl<C: Control, P, D> Drop for Job<C, P, D> {
    fn drop(&mut self) {
        // A job dropped (window closed, a new run) stops its thread at the next check.
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Counting = Job<SweepControl, u32, &'static str>;

    fn finish(job: &mut Counting) -> (Vec<u32>, &'static str) {
        let (mut parts, started) = (Vec::new(), Instant::now());
        loop {
            assert!(started.elapsed() < Duration::from_secs(10), "the job hangs");
            let polled = job.poll();
            parts.extend(polled.parts);
            if let Some(d) = polled.done {
                return (parts, d);
            }
            std::thread::yield_now();
        }
    }

    #[test]
    fn a_thread_and_slices_stream_the_same_parts_then_the_end() {
        let mut thread = Counting::thread(
            "airbag-test-job",
            5,
            None,
            || "lost",
            |control, out| {
                for k in 0..5 {
                    out.send(k);
                    control.done.store(k as usize + 1, Ordering::Relaxed);
                    out.repaint_now_and_then();
                }
                "done"
            },
        )
        .unwrap();
        let mut next = 0;
        let mut sliced = Counting::sliced(5, None, move |control, parts| {
            if next == 5 {
                return Some("done");
            }
            parts.push(next);
            next += 1;
            control.done.store(next as usize, Ordering::Relaxed);
            None
        });
        assert_eq!(finish(&mut thread), (vec![0, 1, 2, 3, 4], "done"));
        assert_eq!(finish(&mut sliced), (vec![0, 1, 2, 3, 4], "done"));
        assert_eq!((thread.done(), sliced.done()), (5, 5));
        assert_eq!(sliced.total(), 5);
        assert_eq!(sliced.eta(), Some(Duration::ZERO));
    }

    #[test]
    fn a_thread_that_stops_without_an_end_is_lost() {
        let mut job = Counting::thread(
            "airbag-test-job",
            1,
            None,
            || "lost",
            |_, _| panic!("the study failed"),
        )
        .unwrap();
        assert_eq!(finish(&mut job), (Vec::new(), "lost"));
    }

    #[test]
    fn cancelling_reaches_the_work_and_dropping_cancels() {
        let mut job = Counting::sliced(3, None, |control, _| {
            control.cancelling().then_some("cancelled")
        });
        assert!(job.poll().done.is_none());
        job.cancel();
        assert!(job.cancelling());
        assert_eq!(job.poll().done, Some("cancelled"));
        // A thread that waits for its cancel ends once its job is dropped.
        let (tx, rx) = channel();
        let job = Counting::thread(
            "airbag-test-job",
            1,
            None,
            || "lost",
            move |control, _| {
                while !control.cancelling() {
                    std::thread::yield_now();
                }
                let _ = tx.send(());
                "cancelled"
            },
        )
        .unwrap();
        drop(job);
        assert!(rx.recv_timeout(std::time::Duration::from_secs(10)).is_ok());
    }

    #[test]
    fn slices_run_until_the_end_or_the_time_is_spent() {
        let mut n = 0;
        assert_eq!(
            run_slices(None, || {
                n += 1;
                (n == 3).then_some(n)
            }),
            Some(3)
        );
        let mut runs = 0;
        assert_eq!(
            run_slices(None, || -> Option<()> {
                runs += 1;
                std::thread::sleep(SLICE_TIME);
                None
            }),
            None
        );
        assert_eq!(runs, 1);
        assert_eq!(eta(Duration::from_secs(2), 0, 4), None);
        assert_eq!(
            eta(Duration::from_secs(2), 1, 4),
            Some(Duration::from_secs(6))
        );
    }
}
