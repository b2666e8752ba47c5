//! Native file dialogs on a helper thread (the window keeps painting while one is open), and
//! the recent-files list. In the browser, Open is `rfd`'s async dialog (the picked file is
//! read and opened from its text) and the other purposes go straight to a download.

use crate::state::Command;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use web_time::{Duration, Instant};

/// Most recent files remembered.
const MAX_RECENT: usize = 10;

/// A dialog answering faster than this was probably not shown at all (no portal).
const TOO_FAST: Duration = Duration::from_millis(250);

/// What a file dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// Open a design.
    Open,
    /// Save the design.
    SaveAs,
    /// Export the trace as CSV.
    ExportCsv,
    /// Export the plots as PNG.
    ExportPng,
}

impl Purpose {
    /// The command that uses the chosen path.
    pub fn command(self, path: PathBuf) -> Command {
        match self {
            Purpose::Open => Command::OpenPath(path),
            Purpose::SaveAs => Command::SaveTo(path),
            Purpose::ExportCsv => Command::ExportCsvTo(path),
            Purpose::ExportPng => Command::ExportPngTo(path),
        }
    }

    /// A verb for the fallback path prompt.
    pub fn verb(self) -> &'static str {
        match self {
            Purpose::Open => "Open design",
            Purpose::SaveAs => "Save design as",
            Purpose::ExportCsv => "Export trace CSV to",
            Purpose::ExportPng => "Export plots PNG to",
        }
    }
}

/// The file dialog under way, if any.
#[derive(Default)]
pub struct FileDialogs {
    pending: Option<(Purpose, Instant, Receiver<Option<Command>>)>,
}

/// What polling the dialog produced.
pub enum DialogOutcome {
    /// Nothing yet (or no dialog).
    None,
    /// A path was chosen.
    Chosen(Command),
    /// The dialog closed at once without a path: probably no file dialog is available.
    Unavailable(Purpose),
}

impl FileDialogs {
    /// True while a dialog is open.
    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }

    /// Opens a native dialog for `purpose` on a helper thread.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn start(&mut self, purpose: Purpose, suggested: Option<&Path>, ctx: &egui::Context) {
        if self.pending.is_some() {
            return;
        }
        let (tx, rx) = channel();
        let ctx = ctx.clone();
        let dir = suggested.and_then(Path::parent).map(Path::to_owned);
        let name = suggested
            .and_then(Path::file_name)
            .map(|n| n.to_string_lossy().into_owned());
        let spawned = std::thread::Builder::new()
            .name("file-dialog".into())
            .spawn(move || {
                let mut dialog = rfd::FileDialog::new();
                if let Some(dir) = &dir {
                    dialog = dialog.set_directory(dir);
                }
                dialog = match purpose {
                    Purpose::Open => dialog
                        .add_filter("Airbag design (RON)", &["ron"])
                        .add_filter("Airbag design (JSON)", &["json"])
                        .set_title("Open design"),
                    Purpose::SaveAs => dialog
                        .add_filter("Airbag design (RON)", &["ron"])
                        .add_filter("Airbag design (JSON)", &["json"])
                        .set_file_name(name.as_deref().unwrap_or("design.ron"))
                        .set_title("Save design as"),
                    Purpose::ExportCsv => dialog
                        .add_filter("CSV", &["csv"])
                        .set_file_name(
                            name.as_deref()
                                .map_or("trace.csv".to_owned(), |n| with_ext(n, "csv")),
                        )
                        .set_title("Export trace as CSV"),
                    Purpose::ExportPng => dialog
                        .add_filter("PNG image", &["png"])
                        .set_file_name(
                            name.as_deref()
                                .map_or("plots.png".to_owned(), |n| with_ext(n, "png")),
                        )
                        .set_title("Export plots as PNG"),
                };
                let path = match purpose {
                    Purpose::Open => dialog.pick_file(),
                    _ => dialog.save_file(),
                };
                let _ = tx.send(path.map(|p| purpose.command(p)));
                ctx.request_repaint();
            });
        if spawned.is_ok() {
            self.pending = Some((purpose, Instant::now(), rx));
        }
    }

    /// In the browser: Open shows `rfd`'s file picker and opens the picked file's text; the
    /// others save (download) under the suggested file name at once.
    #[cfg(target_arch = "wasm32")]
    pub fn start(&mut self, purpose: Purpose, suggested: Option<&Path>, ctx: &egui::Context) {
        if self.pending.is_some() {
            return;
        }
        let (tx, rx) = channel();
        let name = suggested
            .and_then(Path::file_name)
            .map(|n| n.to_string_lossy().into_owned());
        match purpose {
            Purpose::Open => {
                let ctx = ctx.clone();
                crate::state::platform::spawn(async move {
                    let picked = rfd::AsyncFileDialog::new()
                        .add_filter("Airbag design (RON or JSON)", &["ron", "json"])
                        .set_title("Open design")
                        .pick_file()
                        .await;
                    let command = match picked {
                        Some(file) => {
                            let bytes = file.read().await;
                            Some(Command::OpenText(
                                file.file_name(),
                                String::from_utf8_lossy(&bytes).into_owned(),
                            ))
                        }
                        None => None,
                    };
                    let _ = tx.send(command);
                    ctx.request_repaint();
                });
            }
            _ => {
                let fallback = match purpose {
                    Purpose::ExportCsv => "trace.csv",
                    Purpose::ExportPng => "plots.png",
                    _ => "design.ron",
                };
                let ext = Path::new(fallback)
                    .extension()
                    .and_then(|e| e.to_str())
                    .unwrap_or("ron");
                let name = name.map_or(fallback.to_owned(), |n| with_ext(&n, ext));
                let _ = tx.send(Some(purpose.command(PathBuf::from(name))));
                ctx.request_repaint();
            }
        }
        self.pending = Some((purpose, Instant::now(), rx));
    }

    /// Checks the dialog under way.
    pub fn poll(&mut self) -> DialogOutcome {
        let Some((purpose, started, rx)) = &self.pending else {
            return DialogOutcome::None;
        };
        let (purpose, started) = (*purpose, *started);
        match rx.try_recv() {
            Ok(Some(command)) => {
                self.pending = None;
                DialogOutcome::Chosen(command)
            }
            Ok(None) => {
                self.pending = None;
                // In the browser a quick cancel is only a cancel: there is no portal to miss.
                if started.elapsed() < TOO_FAST && !crate::state::platform::WEB {
                    DialogOutcome::Unavailable(purpose)
                } else {
                    DialogOutcome::None
                }
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => DialogOutcome::None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.pending = None;
                DialogOutcome::Unavailable(purpose)
            }
        }
    }
}

/// `name` with its extension replaced by `ext`.
fn with_ext(name: &str, ext: &str) -> String {
    Path::new(name)
        .with_extension(ext)
        .to_string_lossy()
        .into_owned()
}

/// Puts `path` first in `recent`, without duplicates, keeping at most [`MAX_RECENT`].
pub fn remember(recent: &mut Vec<PathBuf>, path: &Path) {
    if crate::state::platform::WEB {
        // A download is not a file the browser build can open again.
        return;
    }
    let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
    recent.retain(|p| *p != path);
    recent.insert(0, path);
    recent.truncate(MAX_RECENT);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recent_list_is_most_recent_first_without_duplicates() {
        let mut r = Vec::new();
        for p in ["/x/a.ron", "/x/b.ron", "/x/a.ron"] {
            remember(&mut r, Path::new(p));
        }
        assert_eq!(
            r,
            vec![PathBuf::from("/x/a.ron"), PathBuf::from("/x/b.ron")]
        );
        assert_eq!(with_ext("tl.ron", "csv"), "tl.csv");
    }
}
