//! What the batch commands (`airbag sweep`, `airbag dispersion`) share: the thread pool, the
//! progress line, the CSV streamed to a temporary file, the shard of a SLURM array task, and
//! `airbag merge` of the shards' parts.

use crate::failure::Failure;
use airbag_core::study::sweep::SweepControl;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A rayon pool of `threads` workers (default: all cores).
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(Failure::usage("--threads must be at least 1"));
        }
        b = b.num_threads(n);
    }
    b.build()
        .map_err(|e| Failure::usage(format!("cannot start threads: {e}")))
}

/// A CSV written to a temporary file and renamed over the target when complete: memory stays
/// flat however many rows stream in, and a failed run leaves any previous file as it was.
pub struct CsvOut {
    path: PathBuf,
    tmp: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    error: Option<std::io::Error>,
}

impl CsvOut {
    /// Starts the temporary file beside `path`.
    pub fn create(path: &Path) -> Result<Self, Failure> {
        let name = path
            .file_name()
            .map_or("out.csv".into(), |n| n.to_string_lossy());
        let tmp = path
            .parent()
            .unwrap_or(Path::new("."))
            .join(format!(".{name}.tmp-{}", std::process::id()));
        let file = std::fs::File::create(&tmp)
            .map_err(|e| Failure::invalid(vec![format!("cannot write {}: {e}", path.display())]))?;
        Ok(Self {
            path: path.to_owned(),
            tmp,
            out: std::io::BufWriter::new(file),
            error: None,
        })
    }

    /// Appends text; the first write error is kept for [`Self::finish`].
    pub fn write(&mut self, text: &str) {
        if self.error.is_none()
            && let Err(e) = self.out.write_all(text.as_bytes())
        {
            self.error = Some(e);
        }
    }

    /// Flushes, syncs and renames the file over the target.
    pub fn finish(mut self) -> Result<(), Failure> {
        let result = match self.error.take() {
            Some(e) => Err(e),
            None => self
                .out
                .flush()
                .and_then(|()| self.out.get_ref().sync_all())
                .and_then(|()| std::fs::rename(&self.tmp, &self.path)),
        };
        result.map_err(|e| {
            let _ = std::fs::remove_file(&self.tmp);
            Failure::invalid(vec![format!("cannot write {}: {e}", self.path.display())])
        })
    }
}

/// A [`CsvOut`] for `--csv PATH`, when given.
pub fn csv_out(path: Option<&Path>) -> Result<Option<CsvOut>, Failure> {
    path.map(CsvOut::create).transpose()
}

/// Prints `evaluated/total, rate, ETA` to stderr twice a second until `done` is set; `what`
/// names the items (`designs`, `samples`).
pub fn progress_loop(
    control: &SweepControl,
    done: &std::sync::atomic::AtomicBool,
    total: usize,
    started: Instant,
    what: &str,
) {
    use std::sync::atomic::Ordering;
    let mut last = 0;
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(500));
        let n = control.done.load(Ordering::Relaxed);
        if n == last {
            continue;
        }
        last = n;
        let t = started.elapsed().as_secs_f64();
        let rate = n as f64 / t.max(1e-9);
        let eta = (total.saturating_sub(n)) as f64 / rate.max(1e-9);
        eprint!(
            "\r  {n}/{total} ({:.1} %), {rate:.0} {what}/s, ETA {eta:.0} s   ",
            100.0 * n as f64 / total.max(1) as f64
        );
    }
    if last > 0 {
        eprintln!();
    }
}

/// Runs `work` with the progress line on stderr (when `show`) over `total` items.
pub fn with_progress<T>(
    control: &SweepControl,
    show: bool,
    total: usize,
    what: &str,
    work: impl FnOnce() -> T,
) -> T {
    let started = Instant::now();
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        if show {
            let done = &done;
            scope.spawn(move || progress_loop(control, done, total, started, what));
        }
        let r = work();
        done.store(true, std::sync::atomic::Ordering::Relaxed);
        r
    })
}

/// `I/N` from the argument, or from SLURM's array variables, or none.
pub fn shard_of(arg: Option<&str>) -> Result<Option<(u64, u64)>, Failure> {
    let parse = |s: &str, what: &str| {
        s.trim()
            .parse::<u64>()
            .map_err(|_| Failure::usage(format!("{what}: `{s}` is not a whole number")))
    };
    if let Some(a) = arg {
        let (i, n) = a
            .split_once('/')
            .ok_or_else(|| Failure::usage(format!("--shard `{a}`: expected I/N, e.g. 3/64")))?;
        let (i, n) = (parse(i, "--shard")?, parse(n, "--shard")?);
        if n == 0 || i >= n {
            return Err(Failure::usage(format!("--shard {i}/{n}: need 0 <= I < N")));
        }
        return Ok(Some((i, n)));
    }
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(id), Ok(count)) => {
            let min = match std::env::var("SLURM_ARRAY_TASK_MIN") {
                Ok(m) => parse(&m, "SLURM_ARRAY_TASK_MIN")?,
                Err(_) => 0,
            };
            let (id, n) = (
                parse(&id, "SLURM_ARRAY_TASK_ID")?,
                parse(&count, "SLURM_ARRAY_TASK_COUNT")?,
            );
            let i = id.checked_sub(min).filter(|i| *i < n).ok_or_else(|| {
                Failure::usage(format!(
                    "SLURM array task {id} (min {min}) is not one of {n} shards; use --array=0-{}",
                    n.saturating_sub(1)
                ))
            })?;
            Ok(Some((i, n)))
        }
        _ => Ok(None),
    }
}

/// Arguments of `airbag merge`.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shards' `--json` outputs (dispersion or sweep parts), in any order.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
}

/// One part file read for a merge: its path and text.
pub type PartText<'a> = (&'a PathBuf, String);

/// How the parts of one kind merge: the files (of that kind) and their summed run time.
pub type Merger = fn(Vec<PartText<'_>>, f64) -> Result<(), Failure>;

/// `airbag merge`: reads the parts, checks that they are of one kind (their `kind` key) and
/// hands them to that kind's merger, one of `(kind, merger)`.
pub fn run_merge(args: MergeArgs, mergers: &[(&str, Merger)]) -> Result<(), Failure> {
    // Each file is parsed twice: for its `kind` (the rest skipped), then by the merger, as
    // what it is, straight into typed columns (a `serde_json::Value` of 10^7 samples would
    // take gigabytes).
    #[derive(serde::Deserialize)]
    struct Kind {
        kind: Option<String>,
        elapsed_s: Option<f64>,
    }
    let mut texts = Vec::new();
    let mut kinds = Vec::new();
    let mut elapsed = 0.0;
    for p in &args.parts {
        let text = std::fs::read_to_string(p)
            .map_err(|e| Failure::usage(format!("cannot read {}: {e}", p.display())))?;
        let k: Kind = serde_json::from_str(&text)
            .map_err(|e| Failure::usage(format!("{}: {e}", p.display())))?;
        elapsed += k.elapsed_s.unwrap_or(0.0);
        kinds.push(k.kind.unwrap_or_default());
        texts.push((p, text));
    }
    let kind = kinds.first().cloned().unwrap_or_default();
    if kinds.iter().any(|k| *k != kind) {
        return Err(Failure::usage("merge: the parts are of different kinds"));
    }
    match mergers.iter().find(|(k, _)| *k == kind) {
        Some((_, merge)) => merge(texts, elapsed),
        None => Err(Failure::usage(format!(
            "merge: `{kind}` is not a part (run with --shard I/N --json)"
        ))),
    }
}
