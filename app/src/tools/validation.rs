//! The validation view: every built-in reference case run, its computed values beside the
//! published ones, each with its tolerance, deviation and verdict, and the source citation.
//! The cases run on a worker thread; the view polls it each frame and shows a spinner.

use crate::state::{Command, Tool};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::param::ERROR_COLOR;
use crate::widgets::units::format_sig;
use airbag_core::Design;
use airbag_core::document::presets::PRESETS;
use airbag_core::validation::reference::{
    CaseDesign, CaseReport, CaseStatus, LoadedCase, RowReport, ValidationReport, builtin_cases,
    run_cases,
};
use egui::{CollapsingHeader, Color32, Grid, RichText, Ui};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::Duration;

/// Colour of a passed row or case.
const PASS: Color32 = Color32::from_rgb(0x5c, 0xd6, 0x7a);
/// Colour of a known discrepancy.
const KNOWN: Color32 = Color32::from_rgb(0xff, 0xc0, 0x40);

/// What the validation view asks the host application to do.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum ValidationCommand {
    /// Nothing.
    None,
    /// Open the built-in preset at this index of `airbag_core::document::presets::PRESETS` (after
    /// confirming unsaved edits), as `Command::OpenPreset` does.
    OpenPreset(usize),
    /// Make this design (a case written out in its file) the current design, as an undoable
    /// edit.
    Edit(Box<Design>),
}

/// Where a case's design comes from, as the "Load this case" button needs it.
enum CaseSource {
    Preset(usize),
    Design(Box<Design>),
    Unavailable(String),
}

/// What the worker sends back: the report and each case's design source, by case file.
type Outcome = (ValidationReport, Vec<(String, CaseSource)>);

/// The state of the background run.
enum State {
    Idle,
    Running(Receiver<Outcome>),
    Done(Outcome),
    Failed(String),
}

/// The validation view.
pub struct ValidationView {
    state: State,
}

impl Default for ValidationView {
    fn default() -> Self {
        Self::new()
    }
}

impl ValidationView {
    /// A view that starts the cases the first time it is shown.
    pub fn new() -> Self {
        Self { state: State::Idle }
    }

    /// True while the cases are running.
    pub fn is_running(&self) -> bool {
        matches!(self.state, State::Running(_))
    }

    /// The report, once the cases have run.
    pub fn report(&self) -> Option<&ValidationReport> {
        match &self.state {
            State::Done((report, _)) => Some(report),
            _ => None,
        }
    }

    /// Starts (or restarts) the cases on a worker thread.
    pub fn start(&mut self) {
        if crate::state::platform::WEB {
            // No threads in the browser: the cases (well under a second) run in this frame.
            let cases = builtin_cases();
            let report = run_cases(&cases);
            let sources = cases.iter().map(source_of).collect();
            self.state = State::Done((report, sources));
            return;
        }
        let (tx, rx) = channel();
        let spawned = std::thread::Builder::new()
            .name("validation".into())
            .spawn(move || {
                let cases = builtin_cases();
                let report = run_cases(&cases);
                let sources = cases.iter().map(source_of).collect();
                let _ = tx.send((report, sources));
            });
        self.state = match spawned {
            Ok(_) => State::Running(rx),
            Err(e) => State::Failed(format!("cannot start the validation thread: {e}")),
        };
    }

    /// Takes the worker's result when it is there.
    fn poll(&mut self) {
        if let State::Running(rx) = &self.state {
            match rx.try_recv() {
                Ok(outcome) => self.state = State::Done(outcome),
                Err(TryRecvError::Empty) => {}
                Err(TryRecvError::Disconnected) => {
                    self.state = State::Failed("the validation thread stopped".into());
                }
            }
        }
    }

    /// Shows the report (the design and run are not used: the cases bring their own).
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        _design: &Design,
        _run: Option<&airbag_core::Run>,
    ) -> ValidationCommand {
        if matches!(self.state, State::Idle) {
            self.start();
        }
        self.poll();
        let mut command = ValidationCommand::None;
        let mut rerun = false;
        let Self { state } = self;
        match state {
            State::Idle => {}
            State::Running(_) => {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label("Running the reference cases…");
                });
                ui.ctx().request_repaint_after(Duration::from_millis(50));
            }
            State::Failed(message) => {
                ui.colored_label(ERROR_COLOR, format!("⚠ {message}"));
                rerun = ui.button("Run again").clicked();
            }
            State::Done((report, sources)) => {
                ui.horizontal(|ui| {
                    let summary = format!(
                        "{} passed, {} failed, {} known discrepancies of {} cases",
                        report.passed,
                        report.failed,
                        report.known_discrepancies,
                        report.cases.len()
                    );
                    let color = if report.ok() { PASS } else { ERROR_COLOR };
                    let label = ui.label(RichText::new("Validation").strong());
                    let value = ui
                        .label(RichText::new(&summary).color(color).strong())
                        .labelled_by(label.id);
                    ui.ctx()
                        .accesskit_node_builder(value.id, |node| node.set_value(summary));
                    rerun = ui
                        .button("Run again")
                        .on_hover_text("Run every built-in reference case again")
                        .clicked();
                });
                for (i, case) in report.cases.iter().enumerate() {
                    let source = sources.iter().find(|(f, _)| *f == case.file).map(|s| &s.1);
                    if let Some(c) = case_ui(ui, i, case, source) {
                        command = c;
                    }
                }
            }
        }
        if rerun {
            self.start();
        }
        command
    }
}

/// Where the design of a loaded case comes from.
fn source_of((file, case): &LoadedCase) -> (String, CaseSource) {
    let source = match case {
        Err(e) => CaseSource::Unavailable(e.to_string()),
        Ok(c) => match &c.design {
            CaseDesign::Preset(name) => match PRESETS.iter().position(|(n, _)| n == name) {
                Some(i) => CaseSource::Preset(i),
                None => CaseSource::Unavailable(format!("no built-in preset `{name}`")),
            },
            CaseDesign::Inline(d) => CaseSource::Design(d.clone()),
        },
    };
    (file.clone(), source)
}

/// The colour and text of a status.
fn status_look(status: CaseStatus) -> (Color32, &'static str) {
    match status {
        CaseStatus::Pass => (PASS, "✔ PASS"),
        CaseStatus::Fail => (ERROR_COLOR, "✖ FAIL"),
        CaseStatus::KnownDiscrepancy => (KNOWN, "⚠ KNOWN"),
        CaseStatus::Error => (ERROR_COLOR, "✖ ERROR"),
    }
}

/// One case: a header with its verdict, the citation, the table and the load button.
fn case_ui(
    ui: &mut Ui,
    index: usize,
    case: &CaseReport,
    source: Option<&CaseSource>,
) -> Option<ValidationCommand> {
    let mut command = None;
    let (color, mark) = status_look(case.status);
    let header = RichText::new(format!("{mark}  {}", case.name)).color(color);
    CollapsingHeader::new(header)
        .id_salt(("validation_case", index))
        .default_open(true)
        .show(ui, |ui| {
            ui.label(RichText::new(&case.source).italics())
                .on_hover_text(format!("Case file reference/{}", case.file));
            ui.label(RichText::new(format!("Design: {}", case.design)).small());
            if let Some(k) = &case.known_discrepancy {
                ui.colored_label(KNOWN, format!("Known discrepancy: {k}"));
            }
            if let Some(e) = &case.error {
                ui.colored_label(ERROR_COLOR, format!("⚠ {e}"));
            }
            if let Some(r) = &case.end_reason {
                ui.label(RichText::new(format!("Stroke end: {}", r.describe())).small());
            }
            Grid::new(("validation_rows", index))
                .num_columns(6)
                .striped(true)
                .show(ui, |ui| {
                    for h in [
                        "Quantity",
                        "Computed",
                        "Published",
                        "Tolerance",
                        "Deviation",
                        "",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for row in &case.rows {
                        row_ui(ui, &case.name, row, case.status);
                    }
                });
            let load = match source {
                Some(CaseSource::Preset(i)) => Some((
                    format!("Open the preset {}", PRESETS[*i].0),
                    ValidationCommand::OpenPreset(*i),
                )),
                Some(CaseSource::Design(d)) => Some((
                    "Make the case's design the current design (undoable)".to_owned(),
                    ValidationCommand::Edit(d.clone()),
                )),
                Some(CaseSource::Unavailable(why)) => {
                    ui.label(RichText::new(format!("Cannot load: {why}")).weak());
                    None
                }
                None => None,
            };
            if let Some((hover, c)) = load
                && ui.button("Load this case").on_hover_text(hover).clicked()
            {
                command = Some(c);
            }
        });
    command
}

/// A number with its unit, or a dash.
fn number(x: Option<f64>, unit: &str) -> String {
    x.map_or("—".to_owned(), |v| format!("{} {unit}", format_sig(v, 4)))
}

/// A number with its sign always shown.
fn signed(x: f64) -> String {
    if x > 0.0 {
        format!("+{}", format_sig(x, 3))
    } else {
        format_sig(x, 3)
    }
}

/// One expected quantity: computed, published, tolerance, deviation, verdict. The verdict
/// label's accessible name is `case: quantity`, its value the verdict.
fn row_ui(ui: &mut Ui, case: &str, row: &RowReport, case_status: CaseStatus) {
    let name = ui.label(&row.label).on_hover_text(&row.source);
    ui.label(number(row.computed, &row.unit));
    let published = match (row.published, row.published_high) {
        (Some(lo), Some(hi)) => {
            format!("{} – {} {}", format_sig(lo, 4), format_sig(hi, 4), row.unit)
        }
        (p, _) => number(p, &row.unit),
    };
    let published = if row.closed_form {
        format!("{published} (closed form)")
    } else {
        published
    };
    ui.label(published).on_hover_text(&row.source);
    ui.label(row.tolerance.describe(&row.unit));
    let deviation = match (row.deviation, row.relative_deviation) {
        (Some(d), Some(r)) => format!("{} {} ({:+.2} %)", signed(d), row.unit, r * 100.0),
        (Some(d), None) => format!("{} {}", signed(d), row.unit),
        _ => "—".to_owned(),
    };
    ui.label(deviation);
    let status = if row.passed {
        CaseStatus::Pass
    } else if case_status == CaseStatus::KnownDiscrepancy {
        CaseStatus::KnownDiscrepancy
    } else {
        CaseStatus::Fail
    };
    let (color, mark) = status_look(status);
    let verdict = ui
        .label(RichText::new(mark).color(color).strong())
        .on_hover_text(row.error.as_deref().unwrap_or(&row.source))
        .labelled_by(name.id);
    let label = format!("{case}: {}", row.label);
    ui.ctx().accesskit_node_builder(verdict.id, |node| {
        node.set_label(label);
        node.set_value(mark);
    });
    ui.end_row();
}

impl ToolWindow for ValidationView {
    type Command = ValidationCommand;
    const TOOL: Tool = Tool::Validation;

    fn name(&self) -> &'static str {
        "Validation report"
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> ValidationCommand {
        ValidationView::ui(self, ui, input.design, None)
    }

    fn commands(command: ValidationCommand) -> Vec<Command> {
        match command {
            ValidationCommand::OpenPreset(i) => vec![Command::OpenPreset(i)],
            ValidationCommand::Edit(d) => vec![Command::EditDesign(d)],
            ValidationCommand::None => Vec::new(),
        }
    }
}
