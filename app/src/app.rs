//! The application: owns the document, history, runs and view, lays out the window and
//! carries out [`Command`]s at the end of each frame.

use crate::dialogs::{Answer, Dialogs};
use crate::lessons::LessonsView;
use crate::menu::{self, MenuInput};
use crate::state::baselines::{Baseline, PALETTE, SavedBaseline};
use crate::state::document::Document;
use crate::state::files::{DialogOutcome, FileDialogs, Purpose, remember};
use crate::state::lessons::LESSONS;
use crate::state::platform;
use crate::state::recovery::Recovery;
use crate::state::runner::{RunRecord, Runner, run_now};
use crate::state::session::Session;
use crate::state::undo::History;
use crate::state::view::ViewSettings;
use crate::state::{Command, export};
use crate::status::{self, StatusInput};
use crate::tools::sweep::SweepView;
use crate::tools::{ToolInput, Tools};
use crate::widgets::animation::Animation;
use crate::widgets::editor::Editor;
use crate::widgets::plots::{PlotInput, Plots};
use crate::widgets::results::{self, ResultsInput};
use airbag_core::document::presets::{self, PRESETS};
use airbag_core::document::share;
use airbag_core::validation::metrics::Overlay;
use airbag_core::{Design, Problems, Run};
use egui::{ColorImage, Context, Key, KeyboardShortcut, Modifiers, Rect, Ui, ViewportCommand};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use web_time::{Duration, Instant};

/// How long a status message stays.
const MESSAGE_TIME: Duration = Duration::from_secs(6);

/// A screenshot delivered by the integration for a pending PNG export.
type ScreenshotSlot = Arc<Mutex<Option<Arc<ColorImage>>>>;

/// The Airbag Workbench application.
pub struct WorkbenchApp {
    doc: Document,
    history: History,
    runner: Runner,
    /// Validation problems of the edited design (`None` when valid).
    problems: Option<Problems>,
    /// The design last validated and submitted, to run only on change.
    requested: Option<Design>,
    editor: Editor,
    plots: Plots,
    animation: Animation,
    view: ViewSettings,
    baselines: Vec<Baseline>,
    next_color: usize,
    recent: Vec<PathBuf>,
    cursor_s: f64,
    dialogs: Dialogs,
    files: FileDialogs,
    message: Option<(String, Instant)>,
    plots_rect: Rect,
    /// The screen between the menu bar and the status bar, where tool windows stay.
    work_area: Rect,
    screenshot: ScreenshotSlot,
    pending_png: Option<PathBuf>,
    frame_time: Duration,
    title: String,
    dark: Option<bool>,
    allow_close: bool,
    /// A command to go on with once the design has been saved (after "Save" in the
    /// unsaved-edits question).
    after_save: Option<Command>,
    /// The Tools menu's windows (the sweep, budget, crew, validation, drop test, dispersion
    /// and landing envelope).
    tools: Tools,
    /// Measured curves from the drop-test window, overlaid on the live plots.
    measured: Vec<Overlay>,
    /// Autosave of unsaved edits for crash recovery.
    recovery: Recovery,
    /// The lessons window.
    lessons: LessonsView,
    /// The presentation mode last applied (to change the zoom only on a toggle).
    presented: Option<bool>,
    /// The design last written to storage on a change (browser: every settled edit).
    persisted: Option<Design>,
    /// What the page's test hooks were last told.
    hooked: Hooked,
    /// Commands that asynchronous work (a file dropped in the browser) sends back.
    inbox: (Sender<Command>, Receiver<Command>),
}

/// What the page's test hooks were last told (see `platform::hook`).
#[derive(Default)]
struct Hooked {
    ready: bool,
    name: Option<String>,
    error: Option<String>,
}

/// The zoom of presentation mode (text and controls 1.6× for a projector).
pub const PRESENTATION_ZOOM: f32 = 1.6;

impl Default for WorkbenchApp {
    fn default() -> Self {
        Self::with_design(presets::default_design())
    }
}

impl WorkbenchApp {
    /// The app on `design`, with no file, no session and no repaint context (for tests).
    pub fn with_design(design: Design) -> Self {
        Self::from_parts(Document::new(design, None, None), None, Session::default())
    }

    /// The app as eframe starts it: the last session if there is one, else the default design.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let session = cc.storage.and_then(Session::load).unwrap_or_default();
        let mut app = Self::from_session(session, Some(cc.egui_ctx.clone()));
        if platform::WEB {
            // The session in local storage is written on every edit: nothing to recover.
            platform::watch_links(&cc.egui_ctx);
        } else {
            app.recovery = Recovery::new(Some(Recovery::default_dir()));
        }
        app
    }

    /// The app as `session` left it (no crash recovery): its design, file, view, baselines and
    /// sweep window; the default design when the session has none.
    pub(crate) fn from_session(session: Session, ctx: Option<Context>) -> Self {
        let doc = match session.design.clone() {
            Some(design) => {
                let saved = session.saved.clone().unwrap_or_else(|| design.clone());
                Document::restored(design, saved, session.path.clone(), session.origin.clone())
            }
            None => Document::new(
                presets::default_design(),
                None,
                Some(PRESETS[0].0.to_owned()),
            ),
        };
        Self::from_parts(doc, ctx, session)
    }

    /// The app on `design` with crash recovery in `dir`: unsaved edits are autosaved there,
    /// and a recovery file already there is offered for restoring.
    pub fn with_recovery_dir(design: Design, dir: PathBuf) -> Self {
        let mut app = Self::with_design(design);
        app.recovery = Recovery::new(Some(dir));
        app
    }

    /// Sets how often unsaved edits are autosaved at most (tests use zero).
    pub fn set_autosave_interval(&mut self, interval: Duration) {
        self.recovery.set_interval(interval);
    }

    /// The crash-recovery file, when autosave is on.
    pub fn recovery_file(&self) -> Option<PathBuf> {
        self.recovery.file()
    }

    fn from_parts(doc: Document, ctx: Option<Context>, session: Session) -> Self {
        let baselines: Vec<Baseline> = session
            .baselines
            .iter()
            .filter_map(|b| {
                let run = run_now(0, &b.design, false).outcome.ok()?;
                Some(Baseline {
                    name: b.name.clone(),
                    design: b.design.clone(),
                    run,
                    visible: b.visible,
                    color: b.color,
                })
            })
            .collect();
        let next_color = baselines.iter().map(|b| b.color + 1).max().unwrap_or(0);
        Self {
            history: History::new(&doc.design),
            doc,
            runner: Runner::new(ctx),
            problems: None,
            requested: None,
            editor: Editor::default(),
            plots: Plots::default(),
            animation: Animation::default(),
            view: session.view.upgraded(),
            baselines,
            next_color,
            recent: session.recent,
            cursor_s: session.cursor_s.max(0.0),
            dialogs: Dialogs::default(),
            files: FileDialogs::default(),
            message: None,
            plots_rect: Rect::NOTHING,
            work_area: Rect::NOTHING,
            screenshot: Arc::default(),
            pending_png: None,
            frame_time: Duration::ZERO,
            title: String::new(),
            dark: None,
            allow_close: false,
            after_save: None,
            tools: tools_from(session.sweep),
            measured: Vec::new(),
            recovery: Recovery::new(None),
            lessons: LessonsView::default(),
            presented: None,
            persisted: None,
            hooked: Hooked::default(),
            inbox: channel(),
        }
    }

    /// The session to save.
    pub fn session(&self) -> Session {
        Session {
            design: Some(self.doc.design.clone()),
            saved: Some(self.doc.saved().clone()),
            path: self.doc.path.clone(),
            origin: self.doc.origin.clone(),
            view: self.view.clone(),
            recent: self.recent.clone(),
            baselines: self.baselines.iter().map(SavedBaseline::from).collect(),
            cursor_s: self.cursor_s,
            sweep: self.tools.view::<SweepView>().map(SweepView::saved),
        }
    }

    /// The document being edited.
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// The design being edited.
    pub fn design(&self) -> &Design {
        &self.doc.design
    }

    /// The design being edited, for scripted edits (they are undoable like any other).
    pub fn design_mut(&mut self) -> &mut Design {
        &mut self.doc.design
    }

    /// The run on screen (the newest successful one) and its design.
    pub fn current(&self) -> Option<(&Design, &Run)> {
        self.runner
            .good()
            .and_then(|r| r.run().map(|run| (&r.design, run.as_ref())))
    }

    /// The pinned baselines' names.
    pub fn baseline_names(&self) -> Vec<String> {
        self.baselines.iter().map(|b| b.name.clone()).collect()
    }

    /// The error shown in the error dialog, if any.
    pub fn error(&self) -> Option<&str> {
        self.dialogs.error.as_ref().map(|(_, text)| text.as_str())
    }

    /// The view settings.
    pub fn view_mut(&mut self) -> &mut ViewSettings {
        &mut self.view
    }

    /// CPU time of the last frame.
    pub fn frame_time(&self) -> Duration {
        self.frame_time
    }

    /// Opens a design file, replacing the current design (unsaved edits are not asked about:
    /// [`Command::OpenPath`] asks). On failure the error is shown and the design stays.
    pub fn open_path(&mut self, path: &Path) -> Result<(), String> {
        match airbag_core::document::io::load_design(path) {
            Ok(design) => {
                self.replace(Document::new(design, Some(path.to_owned()), None));
                remember(&mut self.recent, path);
                self.say(format!("Opened {}", path.display()));
                Ok(())
            }
            Err(e) => {
                let text = format!("{e}");
                self.dialogs.error =
                    Some((format!("Cannot open {}", file_label(path)), text.clone()));
                Err(text)
            }
        }
    }

    /// Opens the built-in preset with this index in [`PRESETS`].
    pub fn open_preset(&mut self, index: usize) -> Result<(), String> {
        let Some((name, _)) = PRESETS.get(index) else {
            return Err(format!("no preset {index}"));
        };
        match presets::preset(name) {
            Some(Ok(design)) => {
                self.replace(Document::new(design, None, Some((*name).to_owned())));
                self.say(format!("Opened preset {name}"));
                Ok(())
            }
            Some(Err(e)) => {
                let text = e.to_string();
                self.dialogs.error = Some((format!("Cannot open preset {name}"), text.clone()));
                Err(text)
            }
            None => Err(format!("no preset {name}")),
        }
    }

    /// Opens a design from its text, as the file `name` (a file picked or dropped in the
    /// browser): it replaces the current design, with no file to save back to.
    pub fn open_text(&mut self, name: &str, text: &str) -> Result<(), String> {
        let format = airbag_core::document::io::Format::from_path(Path::new(name));
        match airbag_core::document::io::parse_design(text, format, Some(name)) {
            Ok(design) => {
                self.replace(Document::new(design, None, Some(name.to_owned())));
                self.say(format!("Opened {name}"));
                Ok(())
            }
            Err(e) => {
                let text = e.to_string();
                self.dialogs.error = Some((format!("Cannot open {name}"), text.clone()));
                Err(text)
            }
        }
    }

    /// Loads the design in a share link as an undoable edit (the document keeps no file, so
    /// Save asks where). A link that does not decode is an error message; the design stays.
    pub fn open_link(&mut self, link: &str) -> Result<(), String> {
        match share::decode(link) {
            Ok(design) => {
                let name = design.name.clone();
                self.doc.design = design;
                self.doc.path = None;
                self.doc.origin = Some("shared link".into());
                self.cursor_s = 0.0;
                self.animation.playing = false;
                self.plots.reset_zoom();
                self.say(format!("Opened “{name}” from a link (Ctrl+Z goes back)"));
                // The page hears the name again even when it is the design already open.
                self.hooked.name = None;
                Ok(())
            }
            Err(e) => {
                let text = e.to_string();
                self.dialogs.error = Some(("Cannot open the link".into(), text.clone()));
                Err(text)
            }
        }
    }

    /// A link to the current design under [`platform::share_base`].
    pub fn share_link(&self) -> String {
        share::link(&platform::share_base(), &self.doc.design)
    }

    /// The lessons window's state.
    pub fn lessons_view(&mut self) -> &mut LessonsView {
        &mut self.lessons
    }

    /// Saves the design to `path` atomically and makes it the document's file.
    pub fn save_to(&mut self, path: &Path) -> Result<(), String> {
        let saved = if platform::WEB {
            let text = airbag_core::document::io::to_string(
                &self.doc.design,
                airbag_core::document::io::Format::from_path(path),
            );
            platform::save_bytes(path, text.into_bytes())
        } else {
            airbag_core::document::io::save_design(path, &self.doc.design)
                .map_err(|e| e.to_string())
        };
        match saved {
            Ok(()) => {
                self.doc.mark_saved(path);
                remember(&mut self.recent, path);
                self.say(format!("Saved {}", path.display()));
                Ok(())
            }
            Err(text) => {
                self.dialogs.error = Some(("Cannot save".into(), text.clone()));
                Err(text)
            }
        }
    }

    /// Pins the run on screen as a baseline.
    pub fn pin_baseline(&mut self) {
        let Some(record) = self.runner.good() else {
            return;
        };
        let Some(run) = record.run() else { return };
        let name = format!(
            "{} #{} ({:.1} g)",
            record.design.name,
            self.baselines.len() + 1,
            run.summary.peak_g
        );
        self.baselines.push(Baseline {
            name,
            design: record.design.clone(),
            run: Arc::clone(run),
            visible: true,
            color: self.next_color % PALETTE.len(),
        });
        self.next_color += 1;
    }

    /// Simulates `design` and pins it as a baseline named `name`.
    pub fn pin_design(&mut self, design: &Design, name: String) {
        match run_now(0, design, false).outcome {
            Ok(run) => {
                let name = format!("{name} ({:.1} g)", run.summary.peak_g);
                self.baselines.push(Baseline {
                    name,
                    design: design.clone(),
                    run,
                    visible: true,
                    color: self.next_color % PALETTE.len(),
                });
                self.next_color += 1;
            }
            Err(e) => self.dialogs.error = Some(("Cannot pin the design".into(), e.to_string())),
        }
    }

    /// The sweep window's state.
    pub fn sweep_view(&mut self) -> &mut SweepView {
        self.tools
            .view_mut::<SweepView>()
            .expect("`Tools::default` registers the sweep window")
    }

    fn replace(&mut self, doc: Document) {
        self.history.reset(&doc.design);
        self.doc = doc;
        self.cursor_s = 0.0;
        self.animation.playing = false;
        self.plots.reset_zoom();
    }

    fn say(&mut self, message: String) {
        self.message = Some((message, Instant::now()));
    }

    fn suggested_path(&self, ext: &str) -> PathBuf {
        let name = self.doc.file_name();
        let name = Path::new(&name).with_extension(ext);
        match &self.doc.path {
            Some(p) => p.with_file_name(name),
            None => std::env::current_dir().unwrap_or_default().join(name),
        }
    }

    /// Carries out a command.
    pub fn execute(&mut self, ctx: &Context, command: Command) {
        if command.discards_design() && self.doc.is_dirty() {
            self.dialogs.confirm = Some(command);
            return;
        }
        self.execute_confirmed(ctx, command);
    }

    fn execute_confirmed(&mut self, ctx: &Context, command: Command) {
        match command {
            Command::New => {
                self.replace(Document::new(presets::default_design(), None, None));
            }
            Command::Open => {
                let suggested = self.doc.path.clone();
                self.files.start(Purpose::Open, suggested.as_deref(), ctx);
            }
            Command::OpenPath(path) => {
                let _ = self.open_path(&path);
            }
            Command::OpenPreset(i) => {
                let _ = self.open_preset(i);
            }
            Command::Save => match self.doc.path.clone() {
                Some(path) => {
                    let _ = self.save_to(&path);
                }
                None => self.execute_confirmed(ctx, Command::SaveAs),
            },
            Command::SaveAs => {
                let suggested = self.suggested_path("ron");
                self.files.start(Purpose::SaveAs, Some(&suggested), ctx);
            }
            Command::SaveTo(path) => {
                if self.save_to(&path).is_ok()
                    && let Some(next) = self.after_save.take()
                {
                    self.execute_confirmed(ctx, next);
                }
            }
            Command::ExportCsv => {
                let suggested = self.suggested_path("csv");
                self.files.start(Purpose::ExportCsv, Some(&suggested), ctx);
            }
            Command::ExportCsvTo(path) => {
                let result = match self.runner.good().and_then(RunRecord::run) {
                    Some(run) => export::write_csv(&path, run),
                    None => Err("there is no run to export".into()),
                };
                match result {
                    Ok(()) => self.say(format!("Exported the trace to {}", path.display())),
                    Err(e) => self.dialogs.error = Some(("Cannot export CSV".into(), e)),
                }
            }
            Command::ExportPng => {
                let suggested = self.suggested_path("png");
                self.files.start(Purpose::ExportPng, Some(&suggested), ctx);
            }
            Command::ExportPngTo(path) => {
                self.pending_png = Some(path);
                let slot = Arc::clone(&self.screenshot);
                let repaint = ctx.clone();
                ctx.request_screenshot(move |image| {
                    if let Ok(mut s) = slot.lock() {
                        *s = Some(image);
                    }
                    repaint.request_repaint();
                });
            }
            Command::Quit => {
                self.allow_close = true;
                ctx.send_viewport_cmd(ViewportCommand::Close);
            }
            Command::Undo => {
                if !self.history.undo(&mut self.doc.design) {
                    self.say("Nothing to undo".into());
                }
            }
            Command::Redo => {
                if !self.history.redo(&mut self.doc.design) {
                    self.say("Nothing to redo".into());
                }
            }
            Command::PinBaseline => self.pin_baseline(),
            Command::RemoveBaseline(i) => {
                if i < self.baselines.len() {
                    self.baselines.remove(i);
                }
            }
            Command::ClearBaselines => self.baselines.clear(),
            Command::RestoreBaseline(i) => {
                if let Some(b) = self.baselines.get(i) {
                    self.doc.design = b.design.clone();
                }
            }
            Command::ForgetRecent(path) => self.recent.retain(|p| *p != path),
            Command::ShowNotes => self.dialogs.notes = true,
            Command::ShowAbout => self.dialogs.about = true,
            Command::TogglePlay => {
                self.animation.playing = !self.animation.playing;
                if self.animation.playing {
                    let end = self.current().map_or(0.0, |(_, r)| r.summary.end_time_s);
                    if self.cursor_s >= end {
                        self.cursor_s = 0.0;
                    }
                }
            }
            Command::SetCursor(t) => {
                self.cursor_s = if t.is_finite() { t.max(0.0) } else { 0.0 };
            }
            Command::ShowTool(tool) => self.tools.show(tool),
            Command::ShowMeasured(curves) => self.measured = curves,
            Command::EditDesign(design) => {
                self.doc.design = *design;
            }
            Command::PinDesign(design, name) => self.pin_design(&design, name),
            Command::RestoreRecovery => {
                if let Some(r) = self.recovery.pending.take() {
                    self.doc.design = r.design;
                    self.doc.path = r.path;
                    self.doc.origin = r.origin;
                    self.say("Restored the unsaved design".into());
                }
            }
            Command::DiscardRecovery => self.recovery.clear(),
            Command::CopyShareLink => {
                let link = self.share_link();
                let n = link.chars().count();
                ctx.copy_text(link);
                self.say(format!(
                    "Copied a link to “{}” ({n} characters)",
                    self.doc.design.name
                ));
            }
            Command::ShowOpenLink => self.dialogs.link = Some(String::new()),
            Command::OpenLink(link) => {
                let _ = self.open_link(&link);
            }
            Command::OpenText(name, text) => {
                let _ = self.open_text(&name, &text);
            }
            Command::ShowLessons => self.lessons.open = true,
            Command::StartLesson(i) => {
                if let Some(lesson) = LESSONS.get(i) {
                    self.doc.design = lesson.design();
                    self.cursor_s = 0.0;
                    self.plots.reset_zoom();
                    if let Some(tool) = lesson.tool {
                        self.tools.show(tool);
                    }
                    self.say(format!("Lesson: {}", lesson.title));
                }
            }
            Command::LessonStep(i, k) => {
                if let Some(lesson) = LESSONS.get(i) {
                    self.doc.design = lesson.apply(k, &self.doc.design);
                    self.cursor_s = 0.0;
                    self.plots.reset_zoom();
                }
            }
        }
    }

    fn answer(&mut self, ctx: &Context, choice: Answer, pending: Command) {
        match choice {
            Answer::Cancel => {}
            Answer::DontSave => self.execute_confirmed(ctx, pending),
            Answer::Save => match self.doc.path.clone() {
                Some(path) => {
                    if self.save_to(&path).is_ok() {
                        self.execute_confirmed(ctx, pending);
                    }
                }
                None => {
                    self.after_save = Some(pending);
                    self.execute_confirmed(ctx, Command::SaveAs);
                }
            },
        }
    }

    /// Keyboard shortcuts, dropped files and the window's close button.
    fn input(&mut self, ctx: &Context, commands: &mut Vec<Command>) {
        let typing = ctx.text_edit_focused();
        let shortcut = |m: Modifiers, k: Key| KeyboardShortcut::new(m, k);
        let cmd_shift = Modifiers::COMMAND | Modifiers::SHIFT;
        ctx.input_mut(|i| {
            if !typing {
                if i.consume_shortcut(&shortcut(cmd_shift, Key::Z))
                    || i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::Y))
                {
                    commands.push(Command::Redo);
                }
                if i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::Z)) {
                    commands.push(Command::Undo);
                }
                if i.consume_shortcut(&shortcut(Modifiers::NONE, Key::Space)) {
                    commands.push(Command::TogglePlay);
                }
            }
            if i.consume_shortcut(&shortcut(cmd_shift, Key::S)) {
                commands.push(Command::SaveAs);
            }
            for (m, k, c) in [
                (Modifiers::COMMAND, Key::S, Command::Save),
                (Modifiers::COMMAND, Key::O, Command::Open),
                (Modifiers::COMMAND, Key::N, Command::New),
                (Modifiers::COMMAND, Key::Q, Command::Quit),
                (Modifiers::COMMAND, Key::B, Command::PinBaseline),
            ] {
                if i.consume_shortcut(&shortcut(m, k)) {
                    commands.push(c);
                }
            }
        });
        // In the browser a dropped file's path is only its name: it is read asynchronously
        // and comes back as its text.
        #[cfg(target_arch = "wasm32")]
        {
            let files: Vec<egui::DroppedFileHandle> =
                ctx.input(|i| i.raw.dropped_files.iter().take(1).cloned().collect());
            for file in files {
                let (tx, ctx) = (self.inbox.0.clone(), ctx.clone());
                platform::spawn(async move {
                    let name = file.path().display().to_string();
                    let command = match file.bytes_async().await {
                        Ok(bytes) => {
                            Command::OpenText(name, String::from_utf8_lossy(&bytes).into_owned())
                        }
                        Err(e) => Command::OpenText(name, format!("<{e}>")),
                    };
                    let _ = tx.send(command);
                    ctx.request_repaint();
                });
            }
        }
        let dropped: Vec<PathBuf> = if platform::WEB {
            Vec::new()
        } else {
            ctx.input(|i| {
                i.raw
                    .dropped_files
                    .iter()
                    .map(|f| f.path().to_owned())
                    .collect()
            })
        };
        if let Some(path) = dropped.into_iter().next() {
            let ext = path
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_ascii_lowercase();
            if ext == "ron" || ext == "json" {
                commands.push(Command::OpenPath(path));
            } else {
                self.dialogs.error = Some((
                    format!("Cannot open {}", file_label(&path)),
                    format!(
                        "{}: not a design file (expected .ron or .json)",
                        path.display()
                    ),
                ));
            }
        }
        if ctx.input(|i| i.viewport().close_requested()) && self.doc.is_dirty() && !self.allow_close
        {
            ctx.send_viewport_cmd(ViewportCommand::CancelClose);
            self.dialogs.confirm = Some(Command::Quit);
        }
    }

    /// Takes in worker results, dialog answers and screenshots.
    fn background(&mut self, ctx: &Context, commands: &mut Vec<Command>) {
        self.runner.poll();
        commands.extend(self.inbox.1.try_iter());
        match self.files.poll() {
            DialogOutcome::None => {}
            DialogOutcome::Chosen(c) => commands.push(c),
            DialogOutcome::Unavailable(purpose) => {
                let text = match purpose {
                    Purpose::Open => self
                        .doc
                        .path
                        .as_ref()
                        .and_then(|p| p.parent())
                        .map(|p| format!("{}/", p.display()))
                        .unwrap_or_default(),
                    Purpose::SaveAs => self.suggested_path("ron").display().to_string(),
                    Purpose::ExportCsv => self.suggested_path("csv").display().to_string(),
                    Purpose::ExportPng => self.suggested_path("png").display().to_string(),
                };
                self.dialogs.prompt = Some((purpose, text));
            }
        }
        let shot = self.screenshot.lock().ok().and_then(|mut s| s.take());
        if let Some(image) = shot
            && let Some(path) = self.pending_png.take()
        {
            match export::write_png(&path, &image, self.plots_rect, ctx.pixels_per_point()) {
                Ok(()) => self.say(format!("Exported the plots to {}", path.display())),
                Err(e) => self.dialogs.error = Some(("Cannot export PNG".into(), e)),
            }
        }
        if self.files.busy() || self.runner.busy() {
            ctx.request_repaint_after(Duration::from_millis(100));
        }
    }

    /// Lays out the whole window and handles this frame's commands.
    pub fn ui(&mut self, ui: &mut Ui) {
        let start = Instant::now();
        let ctx = ui.ctx().clone();
        let mut commands = Vec::new();
        if self.dark != Some(self.view.dark) {
            self.dark = Some(self.view.dark);
            ctx.set_theme(if self.view.dark {
                egui::Theme::Dark
            } else {
                egui::Theme::Light
            });
        }
        if self.presented != Some(self.view.presentation) {
            self.presented = Some(self.view.presentation);
            ctx.set_zoom_factor(if self.view.presentation {
                PRESENTATION_ZOOM
            } else {
                1.0
            });
        }
        if let Some(link) = platform::take_link() {
            commands.push(Command::OpenLink(link));
        }
        self.background(&ctx, &mut commands);
        self.input(&ctx, &mut commands);
        if let Some((_, run)) = self.current() {
            let end = run.summary.end_time_s;
            let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.1);
            if let Some(t) = self.animation.advance(dt, self.cursor_s, end) {
                self.cursor_s = t;
                ctx.request_repaint();
            }
        }
        if self
            .message
            .as_ref()
            .is_some_and(|(_, at)| at.elapsed() > MESSAGE_TIME)
        {
            self.message = None;
        }
        self.layout(ui, &mut commands);
        let (dialog_commands, answer) = self.dialogs.ui(&ctx, &self.doc.file_name());
        commands.extend(dialog_commands);
        let input = ToolInput {
            design: &self.doc.design,
            good: self
                .runner
                .good()
                .and_then(|r| r.run().map(|run| (&r.design, run.as_ref()))),
        };
        commands.extend(self.tools.ui(&ctx, self.work_area, &input));
        commands.extend(self.recovery.ui(&ctx));
        commands.extend(self.lessons.ui(&ctx, &self.doc.design, &mut self.view));
        if let Some((choice, pending)) = answer {
            self.answer(&ctx, choice, pending);
        }
        let editing = ctx.egui_is_using_pointer() || ctx.text_edit_focused();
        self.history.observe(&self.doc.design, editing);
        let any = !commands.is_empty();
        for c in commands {
            self.execute(&ctx, c);
        }
        if any {
            sync_run(
                &self.doc.design,
                &mut self.runner,
                &mut self.problems,
                &mut self.requested,
            );
            self.history.observe(&self.doc.design, false);
            ctx.request_repaint();
        }
        if let Some(due) = self.recovery.tick(&self.doc) {
            ctx.request_repaint_after(due);
        }
        if let Some(e) = self.recovery.error.take() {
            self.say(e);
        }
        let title = self.doc.title();
        if title != self.title {
            ctx.send_viewport_cmd(ViewportCommand::Title(title.clone()));
            self.title = title;
        }
        self.tell_page();
        self.frame_time = start.elapsed();
    }

    /// The page's test hooks (browser only): the design's name and the error on screen
    /// when they change, and `ready` after the first frame.
    fn tell_page(&mut self) {
        if !platform::WEB {
            return;
        }
        let name = &self.doc.design.name;
        if self.hooked.name.as_ref() != Some(name) {
            platform::hook("design", name);
            self.hooked.name = Some(name.clone());
        }
        let error = self
            .dialogs
            .error
            .as_ref()
            .map(|(title, text)| format!("{title}: {text}"));
        if error.is_some() && error != self.hooked.error {
            platform::hook("error", error.as_deref().unwrap_or_default());
        }
        self.hooked.error = error;
        if !self.hooked.ready {
            self.hooked.ready = true;
            platform::hook("ready", "");
        }
    }

    fn layout(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        let Self {
            doc,
            history,
            runner,
            problems,
            requested,
            editor,
            plots,
            animation,
            view,
            baselines,
            recent,
            cursor_s,
            message,
            plots_rect,
            work_area,
            frame_time,
            tools,
            measured,
            ..
        } = self;
        let has_run = runner.good().is_some();
        let menu_bar = egui::Panel::top("menu_bar").show(ui, |ui| {
            let input = MenuInput {
                can_undo: history.can_undo(&doc.design),
                can_redo: history.can_redo(),
                recent,
                has_run,
                tools: &tools.menu(),
            };
            commands.extend(menu::ui(ui, &input, view));
        });
        let status_bar = egui::Panel::bottom("status_bar").show(ui, |ui| {
            let file = doc
                .path
                .as_ref()
                .map_or_else(|| doc.file_name(), |p| p.display().to_string());
            let dirty = if doc.is_dirty() { " (unsaved)" } else { "" };
            status::ui(
                ui,
                &StatusInput {
                    runner,
                    problems: problems.as_ref().map_or(0, |p| p.0.len()),
                    frame_time: *frame_time,
                    message: message.as_ref().map(|(m, _)| m.as_str()),
                    file: &format!("{file}{dirty}"),
                },
            );
        });
        let screen = ui.ctx().content_rect();
        *work_area = Rect::from_x_y_ranges(
            screen.x_range(),
            menu_bar.response.rect.bottom()..=status_bar.response.rect.top(),
        );
        if view.editor {
            egui::Panel::left("editor_panel")
                .resizable(true)
                .default_size(400.0)
                .size_range(280.0..=760.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .id_salt("editor_scroll")
                        .show(ui, |ui| {
                            editor.ui(ui, &mut doc.design, problems.as_ref());
                        });
                });
        }
        // The edit of this frame is simulated now, so the results and plots below show it.
        sync_run(&doc.design, runner, problems, requested);
        let good = runner.good();
        let stale = good.is_none_or(|g| g.design != doc.design) || runner.busy();
        let current = good.and_then(|g| g.run().map(|r| (&g.design, r.as_ref())));
        let error = runner.latest().and_then(|l| l.outcome.as_ref().err());
        if let Some((_, run)) = current {
            let end = run
                .summary
                .end_time_s
                .max(run.trace.time_s.last().copied().unwrap_or(0.0));
            *cursor_s = cursor_s.min(end);
        }
        if view.results {
            egui::Panel::right("results_panel")
                .resizable(true)
                .default_size(360.0)
                .size_range(260.0..=640.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .id_salt("results_scroll")
                        .show(ui, |ui| {
                            if view.animation
                                && let Some((design, run)) = current
                            {
                                ui.strong(if run.trace.landing.is_some() {
                                    "Side and front views (attitude at the cursor, bags coloured by pressure)"
                                } else {
                                    "Side view (bag sections to scale, coloured by pressure)"
                                });
                                commands.extend(animation.ui(ui, design, run, *cursor_s));
                                ui.separator();
                            }
                            ui.strong("Results");
                            let input = ResultsInput {
                                current,
                                stale,
                                error,
                                problems: problems.as_ref().map_or(0, |p| p.0.len()),
                            };
                            commands.extend(results::ui(ui, &input, baselines));
                        });
                });
        }
        let central = egui::CentralPanel::default().show(ui, |ui| {
            let input = PlotInput {
                current,
                baselines,
                cursor_s: *cursor_s,
                stale,
                measured,
            };
            let (c, rect) = plots.ui(ui, view, &input);
            commands.extend(c);
            rect
        });
        // The exported PNG: the plots with their axes (the central panel's width).
        let plots_area = central.inner;
        *plots_rect = if plots_area.is_positive() {
            let full = central.response.rect;
            // The last plot's time axis and label hang below its frame.
            let bottom = (plots_area.bottom() + 40.0).min(full.bottom());
            Rect::from_x_y_ranges(full.x_range(), plots_area.top()..=bottom)
        } else {
            central.response.rect
        };
        let hovering = ui.ctx().input(|i| !i.raw.hovered_files.is_empty());
        if hovering {
            let screen = ui.ctx().content_rect();
            let painter = ui.ctx().layer_painter(egui::LayerId::new(
                egui::Order::Foreground,
                egui::Id::unique("drop_overlay"),
            ));
            painter.rect_filled(screen, 0.0, egui::Color32::from_black_alpha(160));
            painter.text(
                screen.center(),
                egui::Align2::CENTER_CENTER,
                "Drop a .ron design to open it",
                egui::FontId::proportional(24.0),
                egui::Color32::WHITE,
            );
        }
    }
}

/// Validates and, when valid, runs the design if it changed since the last call.
fn sync_run(
    design: &Design,
    runner: &mut Runner,
    problems: &mut Option<Problems>,
    requested: &mut Option<Design>,
) {
    if requested.as_ref() == Some(design) {
        return;
    }
    *requested = Some(design.clone());
    match design.validate() {
        Ok(()) => {
            *problems = None;
            runner.submit(design);
        }
        Err(p) => *problems = Some(p),
    }
}

/// The tool windows, the sweep's as `saved` in the last session (if it was).
fn tools_from(saved: Option<crate::state::session::SavedSweep>) -> Tools {
    let mut tools = Tools::default();
    if let (Some(saved), Some(sweep)) = (saved, tools.view_mut::<SweepView>()) {
        *sweep = SweepView::restored(saved);
    }
    tools
}

/// A path's file name for titles.
fn file_label(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

impl eframe::App for WorkbenchApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        WorkbenchApp::ui(self, ui);
        // In the browser the session is written to local storage after every settled edit,
        // not only on eframe's timer: a closed tab loses nothing.
        if platform::WEB
            && self.persisted.as_ref() != Some(&self.doc.design)
            && !ui.ctx().egui_is_using_pointer()
            && let Some(storage) = frame.storage_mut()
        {
            self.session().store(storage);
            storage.flush();
            self.persisted = Some(self.doc.design.clone());
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.session().store(storage);
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        // A clean exit: the session keeps the design; no recovery is needed.
        self.recovery.clear();
    }
}
