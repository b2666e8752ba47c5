//! What the study workers (sweep, dispersion, landing envelope) share: a job runs either on
//! its own thread, streaming parts of its result back over a channel while the window keeps
//! painting, or (in the browser, which has no threads) in time-boxed slices at each poll on
//! the caller's thread.

use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use web_time::{Duration, Instant};

/// Time spent on slices per poll in the browser, so that the window keeps painting.
pub const SLICE_TIME: Duration = Duration::from_millis(25);

/// Least time between the repaints a worker thread asks for as it goes.
const REPAINT_EVERY: Duration = Duration::from_millis(50);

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
pub struct Inbox<P, D> {
    rx: Receiver<Message<P, D>>,
}

/// Starts `work` on a new thread called `name`; what it returns is sent back as the end, and
/// `ctx` is asked to repaint then (and whenever `work` asks through its [`Outbox`]).
pub fn spawn<P, D>(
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
    /// Takes in what the thread sent since the last call: its parts into `part`, then its end
    /// if it has ended (`lost()` when the thread stopped without one).
    pub fn drain(&self, mut part: impl FnMut(P), lost: impl FnOnce() -> D) -> Option<D> {
        loop {
            match self.rx.try_recv() {
                Ok(Message::Part(p)) => part(p),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thread_streams_its_parts_then_its_end() {
        let inbox = spawn("airbag-test-job", None, |out: &mut Outbox<u32, &str>| {
            for k in 0..5 {
                out.send(k);
                out.repaint_now_and_then();
            }
            "done"
        })
        .unwrap();
        let (mut parts, started) = (Vec::new(), Instant::now());
        let done = loop {
            assert!(started.elapsed() < Duration::from_secs(10), "the job hangs");
            if let Some(d) = inbox.drain(|p| parts.push(p), || "lost") {
                break d;
            }
        };
        assert_eq!(done, "done");
        assert_eq!(parts, [0, 1, 2, 3, 4]);
        // The thread is gone with its sender, once it has finished returning (it may still be
        // dropping its sender right after it sent the end).
        let gone = loop {
            assert!(
                started.elapsed() < Duration::from_secs(10),
                "the sender lingers"
            );
            if let Some(d) = inbox.drain(|_| {}, || "lost") {
                break d;
            }
            std::thread::yield_now();
        };
        assert_eq!(gone, "lost");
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
