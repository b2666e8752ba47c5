//! Crash recovery: while the design has unsaved edits it is written, every few seconds, to a
//! recovery file in the app's data folder; the file goes when the design is saved, discarded
//! or the app exits cleanly. A recovery file found at start-up means the last session ended
//! without saving (killed, crashed), and the app offers to restore it.

use crate::state::Command;
use crate::state::document::Document;
use airbag_core::Design;
use airbag_core::document::io::{self, Format};
use egui::{Context, Id, Modal};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use web_time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// How often unsaved edits are written at most.
pub const AUTOSAVE_INTERVAL: Duration = Duration::from_secs(3);

/// The recovery file's name in the data folder.
pub const FILE_NAME: &str = "recovery.ron";

/// What the recovery file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recovered {
    /// When it was written (seconds since 1970, UTC).
    pub written_unix_s: u64,
    /// The document's file, if it had one.
    pub path: Option<PathBuf>,
    /// The document's origin name (a preset), if any.
    pub origin: Option<String>,
    /// The unsaved design.
    pub design: Design,
}

/// The autosave state.
pub struct Recovery {
    dir: Option<PathBuf>,
    interval: Duration,
    last_write: Instant,
    written: Option<Design>,
    /// A recovery file found at start-up, waiting for Restore or Discard.
    pub pending: Option<Recovered>,
    /// The last autosave error, shown once.
    pub error: Option<String>,
}

impl Recovery {
    /// Autosave into `dir` (none: no autosave), picking up a recovery file already there.
    pub fn new(dir: Option<PathBuf>) -> Self {
        let pending = dir
            .as_deref()
            .map(|d| d.join(FILE_NAME))
            .and_then(|f| io::read_text(&f).ok())
            .and_then(|t| io::parse::<Recovered>(&t, Format::Ron, Some(FILE_NAME)).ok());
        Self {
            dir,
            interval: AUTOSAVE_INTERVAL,
            last_write: Instant::now(),
            written: None,
            pending,
            error: None,
        }
    }

    /// The default data folder: eframe's storage folder, or one under the temp folder.
    pub fn default_dir() -> PathBuf {
        #[cfg(not(target_arch = "wasm32"))]
        {
            eframe::storage_dir("airbag-workbench")
                .unwrap_or_else(|| std::env::temp_dir().join("airbag-workbench"))
        }
        // The browser has no folders (and `temp_dir` panics there): the app does not autosave
        // to a file there, the session in local storage is written on every edit instead.
        #[cfg(target_arch = "wasm32")]
        {
            PathBuf::from("airbag-workbench")
        }
    }

    /// Sets the autosave interval (tests use zero).
    pub fn set_interval(&mut self, interval: Duration) {
        self.interval = interval;
    }

    /// The recovery file, if autosave is on.
    pub fn file(&self) -> Option<PathBuf> {
        self.dir.as_deref().map(|d| d.join(FILE_NAME))
    }

    /// Once a frame: writes unsaved edits when due, removes the file once there are none.
    /// Returns how long until the next write is due, if one is waiting.
    pub fn tick(&mut self, doc: &Document) -> Option<Duration> {
        let file = self.file()?;
        if self.pending.is_some() {
            // Leave the old file alone until the user has answered.
            return None;
        }
        if !doc.is_dirty() {
            if self.written.take().is_some() || file.exists() {
                let _ = std::fs::remove_file(&file);
            }
            return None;
        }
        if self.written.as_ref() == Some(&doc.design) {
            return None;
        }
        let since = self.last_write.elapsed();
        if since < self.interval {
            return Some(self.interval - since);
        }
        self.last_write = Instant::now();
        let record = Recovered {
            written_unix_s: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
            path: doc.path.clone(),
            origin: doc.origin.clone(),
            design: doc.design.clone(),
        };
        let text = io::to_string(&record, Format::Ron);
        let result = std::fs::create_dir_all(file.parent().unwrap_or(Path::new(".")))
            .map_err(|e| e.to_string())
            .and_then(|()| io::write_atomic(&file, text.as_bytes()).map_err(|e| e.to_string()));
        match result {
            Ok(()) => self.written = Some(doc.design.clone()),
            Err(e) => {
                // Do not retry every frame: the next edit or interval tries again.
                self.written = Some(doc.design.clone());
                self.error = Some(format!("Autosave failed: {e}"));
            }
        }
        None
    }

    /// Removes the recovery file (a clean exit, or Discard).
    pub fn clear(&mut self) {
        self.pending = None;
        self.written = None;
        if let Some(f) = self.file() {
            let _ = std::fs::remove_file(f);
        }
    }

    /// The restore question, while a recovery file waits for an answer.
    pub fn ui(&self, ctx: &Context) -> Option<Command> {
        let pending = self.pending.as_ref()?;
        let mut command = None;
        Modal::new(Id::unique("recovery_modal")).show(ctx, |ui| {
            ui.set_max_width(480.0);
            ui.heading("Unsaved design found");
            ui.label(format!(
                "Restore unsaved design from {}?",
                format_utc(pending.written_unix_s)
            ));
            let what = pending
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .or_else(|| pending.origin.clone())
                .unwrap_or_else(|| "untitled".into());
            ui.label(
                egui::RichText::new(format!(
                    "“{}” ({what}): the workbench ended without saving it.",
                    pending.design.name
                ))
                .weak(),
            );
            ui.add_space(8.0);
            ui.horizontal(|ui| {
                if ui.button("Restore").clicked() {
                    command = Some(Command::RestoreRecovery);
                }
                if ui.button("Discard").clicked() {
                    command = Some(Command::DiscardRecovery);
                }
            });
        });
        command
    }
}

/// `YYYY-MM-DD HH:MM:SS UTC` for seconds since 1970.
pub fn format_utc(unix_s: u64) -> String {
    let days = (unix_s / 86_400) as i64;
    let secs = unix_s % 86_400;
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        secs / 3600,
        (secs % 3600) / 60,
        secs % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn autosave_waits_for_its_interval_and_goes_when_clean() {
        let dir = std::env::temp_dir().join(format!("airbag-recovery-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut doc = Document::new(Design::default(), None, None);
        let mut r = Recovery::new(Some(dir.clone()));
        assert!(r.pending.is_none());
        let file = r.file().unwrap();
        assert_eq!(r.tick(&doc), None, "nothing unsaved");
        doc.design.payload.mass_kg += 1.0;
        assert!(r.tick(&doc).is_some(), "not before the interval");
        assert!(!file.exists());
        r.set_interval(Duration::ZERO);
        r.tick(&doc);
        assert!(file.exists());
        // Unchanged since the last write: no rewrite; a new start finds it.
        assert_eq!(r.tick(&doc), None);
        let again = Recovery::new(Some(dir.clone()));
        assert_eq!(again.pending.as_ref().unwrap().design, doc.design);
        doc.design = Design::default();
        r.tick(&doc);
        assert!(!file.exists(), "back to the saved state: the file goes");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn utc_dates() {
        assert_eq!(format_utc(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(format_utc(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(format_utc(1_765_522_800), "2025-12-12 07:00:00 UTC");
    }
}
