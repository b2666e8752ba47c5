//! The drop-test view: import a measured drop test from CSV (a path field or a file dialog),
//! map its columns to quantities and units, align the measured clock to the simulated
//! touch-down (a threshold or a manual offset), optionally filter the acceleration (SAE J211
//! CFC), and compare it with the current run: peak error, time-of-peak error and RMSE per
//! channel, and a plot of measured against simulated. The overlays go to the host's plots.

use crate::state::{Command, Tool};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::param::ERROR_COLOR;
use crate::widgets::units::format_sig;
use airbag_core::physics::atmosphere::STANDARD_GRAVITY;
use airbag_core::validation::cfc::Cfc;
use airbag_core::validation::droptest::{
    Alignment, ColumnMapping, ColumnSelector, CsvPreview, DropTest, ImportOptions,
    PressureReference, Quantity, Unit, parse_csv, preview_csv,
};
use airbag_core::validation::metrics::{CompareOptions, Comparison, Overlay, compare, compare_run};
use airbag_core::{Design, Run};
use egui::{ComboBox, DragValue, Grid, RichText, TextEdit, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use std::sync::mpsc::{Receiver, channel};

/// What the drop-test view asks the host application to do.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum DropTestCommand {
    /// Nothing.
    None,
    /// Draw these measured curves (on the simulation's clock, SI units) on the live plots
    /// from now on, replacing any earlier ones. Sent once per new comparison.
    Overlay(Vec<Overlay>),
    /// Remove the measured curves from the plots.
    ClearOverlay,
}

/// How the measured clock is aligned, as the view edits it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum AlignKind {
    None,
    Offset,
    Acceleration,
    Pressure,
}

impl AlignKind {
    const ALL: [AlignKind; 4] = [
        AlignKind::None,
        AlignKind::Offset,
        AlignKind::Acceleration,
        AlignKind::Pressure,
    ];

    fn label(self) -> &'static str {
        match self {
            AlignKind::None => "none (t = 0 is touch-down)",
            AlignKind::Offset => "manual offset",
            AlignKind::Acceleration => "acceleration threshold",
            AlignKind::Pressure => "pressure threshold",
        }
    }

    /// The unit of its value field.
    fn unit(self) -> &'static str {
        match self {
            AlignKind::None => "",
            AlignKind::Offset => "ms",
            AlignKind::Acceleration => "g",
            AlignKind::Pressure => "kPa",
        }
    }
}

/// The column-mapping choice of one CSV column.
#[derive(Clone, Debug, PartialEq)]
struct ColumnChoice {
    header: String,
    quantity: Option<Quantity>,
    unit: Option<Unit>,
}

/// A loaded file: its text and the mapping step.
struct Loaded {
    path: String,
    text: String,
    preview: CsvPreview,
    columns: Vec<ColumnChoice>,
    /// Ambient pressure to subtract from an absolute pressure column (Pa), when it is one.
    absolute_ambient_pa: Option<f64>,
    /// The accelerometer is mounted the other way up.
    negate_acceleration: bool,
    /// The accelerometer reads +1 g at rest (specific force).
    acceleration_includes_gravity: bool,
}

/// The inputs a comparison was made of, to redo it only when they change.
struct Key {
    options: ImportOptions,
    compare: CompareOptions,
    design: Design,
    run: Option<Run>,
}

/// The drop-test import and comparison view.
pub struct DropTestView {
    path: String,
    /// The file picker under way: it sends the picked file's path, or in the browser its name
    /// and text.
    picker: Option<Receiver<Picked>>,
    loaded: Option<Loaded>,
    load_error: Option<String>,
    align: AlignKind,
    align_value: f64,
    cfc: Option<Cfc>,
    channel: Quantity,
    key: Option<Key>,
    result: Option<Result<(DropTest, Comparison), String>>,
    sent: bool,
}

impl Default for DropTestView {
    fn default() -> Self {
        Self::new()
    }
}

impl DropTestView {
    /// An empty view: no file loaded, aligned on an acceleration of 5 g, no filter.
    pub fn new() -> Self {
        Self {
            path: String::new(),
            picker: None,
            loaded: None,
            load_error: None,
            align: AlignKind::Acceleration,
            align_value: 5.0,
            cfc: None,
            channel: Quantity::Acceleration,
            key: None,
            result: None,
            sent: false,
        }
    }

    /// The current comparison, when a file is loaded and compares.
    pub fn comparison(&self) -> Option<&Comparison> {
        match &self.result {
            Some(Ok((_, c))) => Some(c),
            _ => None,
        }
    }

    /// Reads `path` and prepares the mapping step from its header (units and suggested
    /// quantities). Errors are kept for display.
    pub fn load(&mut self, path: &str) {
        self.path = path.to_owned();
        self.loaded = None;
        self.key = None;
        self.result = None;
        self.load_error = None;
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                self.load_error = Some(format!("cannot read {path}: {e}"));
                return;
            }
        };
        self.load_text(path, text);
    }

    /// Prepares the mapping step from a drop test's CSV `text` (named `path` in messages; a
    /// file picked in the browser comes this way).
    pub fn load_text(&mut self, path: &str, text: String) {
        self.path = path.to_owned();
        self.loaded = None;
        self.key = None;
        self.result = None;
        self.load_error = None;
        match preview_csv(&text, path, &ImportOptions::default(), 5) {
            Ok(preview) => {
                let columns = preview
                    .headers
                    .iter()
                    .map(|h| ColumnChoice {
                        header: h.header.clone(),
                        quantity: h.suggested,
                        unit: h.unit.or_else(|| h.suggested.and_then(default_unit)),
                    })
                    .collect();
                self.loaded = Some(Loaded {
                    path: path.to_owned(),
                    text,
                    preview,
                    columns,
                    absolute_ambient_pa: None,
                    negate_acceleration: false,
                    acceleration_includes_gravity: false,
                });
            }
            Err(e) => self.load_error = Some(e.to_string()),
        }
    }

    /// The import options of the mapping step: each mapped column selected by its header
    /// with its unit; unmapped columns are ignored.
    fn import_options(loaded: &Loaded) -> ImportOptions {
        let mut mapping = ColumnMapping {
            auto_detect: false,
            pressure_reference: match loaded.absolute_ambient_pa {
                Some(ambient_pa) => PressureReference::Absolute { ambient_pa },
                None => PressureReference::Gauge,
            },
            negate_acceleration: loaded.negate_acceleration,
            acceleration_includes_gravity: loaded.acceleration_includes_gravity,
            ..ColumnMapping::default()
        };
        for c in &loaded.columns {
            let selector = Some(ColumnSelector {
                name: c.header.clone(),
                unit: c.unit,
            });
            match c.quantity {
                Some(Quantity::Time) => mapping.time = selector,
                Some(Quantity::Pressure) => mapping.pressure = selector,
                Some(Quantity::Acceleration) => mapping.acceleration = selector,
                Some(Quantity::Displacement) => mapping.displacement = selector,
                Some(Quantity::LidPosition) => mapping.lid_position = selector,
                None => {}
            }
        }
        ImportOptions {
            delimiter: Some(loaded.preview.format.delimiter),
            decimal_comma: Some(loaded.preview.format.decimal_comma),
            mapping,
        }
    }

    /// The comparison options of the alignment and filter steps.
    fn compare_options(&self) -> CompareOptions {
        let v = self.align_value;
        CompareOptions {
            alignment: match self.align {
                AlignKind::None => Alignment::None,
                AlignKind::Offset => Alignment::Offset { offset_s: v * 1e-3 },
                AlignKind::Acceleration => Alignment::Acceleration {
                    threshold_mps2: v * STANDARD_GRAVITY,
                },
                AlignKind::Pressure => Alignment::Pressure {
                    threshold_pa: v * 1e3,
                },
            },
            filter: self.cfc,
            ..CompareOptions::default()
        }
    }

    /// Imports and compares again when the file, the mapping, the options, the design or the
    /// run changed. True when a new comparison was made.
    fn refresh(&mut self, design: &Design, run: Option<&Run>) -> bool {
        let Some(loaded) = &self.loaded else {
            return false;
        };
        let options = Self::import_options(loaded);
        let compare_options = self.compare_options();
        if self.key.as_ref().is_some_and(|k| {
            k.options == options
                && k.compare == compare_options
                && k.design == *design
                && k.run.as_ref() == run
        }) {
            return false;
        }
        let key = Key {
            options,
            compare: compare_options,
            design: design.clone(),
            run: run.cloned(),
        };
        let result = parse_csv(&loaded.text, &loaded.path, &key.options)
            .map_err(|e| e.to_string())
            .and_then(|test| {
                let c = match run {
                    Some(run) => compare_run(design, run, &test, &key.compare),
                    None => compare(design, &test, &key.compare),
                };
                c.map(|c| (test, c)).map_err(|e| e.to_string())
            });
        self.result = Some(result);
        self.key = Some(key);
        self.sent = false;
        true
    }

    /// Shows the import steps, the metrics and the plot for the current `design` and `run`
    /// (without a run, the design is simulated for the comparison).
    pub fn ui(&mut self, ui: &mut Ui, design: &Design, run: Option<&Run>) -> DropTestCommand {
        let mut command = DropTestCommand::None;
        let picked = self.picker.as_ref().map(Receiver::try_recv);
        match picked {
            Some(Ok(picked)) => {
                self.picker = None;
                match picked {
                    Some((path, None)) => self.load(&path),
                    Some((name, Some(text))) => self.load_text(&name, text),
                    None => {}
                }
            }
            Some(Err(std::sync::mpsc::TryRecvError::Disconnected)) => self.picker = None,
            _ => {}
        }
        if self.picker.is_some() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
        ui.horizontal(|ui| {
            ui.label("CSV file");
            let field = ui
                .add(TextEdit::singleline(&mut self.path).desired_width(320.0))
                .accessible_name("Drop-test CSV path");
            let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if ui.button("Load").clicked() || enter {
                let p = self.path.clone();
                self.load(&p);
            }
            if ui
                .add_enabled(self.picker.is_none(), egui::Button::new("Browse…"))
                .clicked()
            {
                self.picker = Some(pick_csv(ui.ctx()));
            }
            if self.loaded.is_some() && ui.button("Close").clicked() {
                self.loaded = None;
                self.result = None;
                self.key = None;
                command = DropTestCommand::ClearOverlay;
            }
        });
        if let Some(e) = &self.load_error {
            ui.colored_label(ERROR_COLOR, format!("⚠ {e}"));
        }
        if self.loaded.is_none() {
            return command;
        }
        self.mapping_ui(ui);
        self.options_ui(ui);
        if self.refresh(design, run) && self.result.as_ref().is_some_and(|r| r.is_err()) {
            command = DropTestCommand::ClearOverlay;
        }
        match &self.result {
            Some(Err(e)) => {
                let label = ui.label(RichText::new("Import").strong());
                let r = ui
                    .colored_label(ERROR_COLOR, format!("⚠ {e}"))
                    .labelled_by(label.id);
                let e = e.clone();
                ui.ctx()
                    .accesskit_node_builder(r.id, |node| node.set_value(e));
            }
            Some(Ok((test, c))) => {
                ui.label(
                    RichText::new(format!(
                        "{} samples; touch-down at {} ms measured ({}){}",
                        test.len(),
                        format_sig(c.offset_s * 1e3, 4),
                        c.alignment.describe(),
                        c.filter_cfc
                            .map_or(String::new(), |f| format!("; CFC {f} on the acceleration"))
                    ))
                    .small(),
                );
                for n in test.notes.iter().chain(&c.notes) {
                    ui.label(RichText::new(n).small().weak());
                }
                metrics_table(ui, c);
                let channel = &mut self.channel;
                channel_plot(ui, c, channel);
                if !self.sent {
                    self.sent = true;
                    command = DropTestCommand::Overlay(c.overlays.clone());
                }
            }
            None => {}
        }
        command
    }

    /// The mapping step: for each column, its quantity and unit.
    fn mapping_ui(&mut self, ui: &mut Ui) {
        let Some(loaded) = &mut self.loaded else {
            return;
        };
        let format = loaded.preview.format;
        ui.label(
            RichText::new(format!(
                "Delimiter `{}`, decimal {}",
                if format.delimiter == '\t' {
                    "tab".to_owned()
                } else {
                    format.delimiter.to_string()
                },
                if format.decimal_comma {
                    "comma"
                } else {
                    "point"
                }
            ))
            .small(),
        );
        Grid::new("droptest_mapping")
            .num_columns(4)
            .striped(true)
            .show(ui, |ui| {
                ui.strong("Column");
                ui.strong("Quantity");
                ui.strong("Unit");
                ui.strong("First value");
                ui.end_row();
                for (i, c) in loaded.columns.iter_mut().enumerate() {
                    ui.label(&c.header);
                    let before = c.quantity;
                    ComboBox::from_id_salt(("droptest_quantity", i))
                        .selected_text(c.quantity.map_or("ignore", Quantity::label))
                        .show_ui(ui, |ui| {
                            ui.selectable_value(&mut c.quantity, None, "ignore");
                            for q in std::iter::once(Quantity::Time).chain(Quantity::CHANNELS) {
                                ui.selectable_value(&mut c.quantity, Some(q), q.label());
                            }
                        })
                        .response
                        .accessible_name(format!("{}: quantity", c.header));
                    if c.quantity != before {
                        c.unit = c.quantity.and_then(default_unit);
                    }
                    match c.quantity {
                        Some(q) => {
                            ComboBox::from_id_salt(("droptest_unit", i))
                                .selected_text(c.unit.map_or("?".to_owned(), |u| u.to_string()))
                                .show_ui(ui, |ui| {
                                    for u in Unit::ALL.into_iter().filter(|u| u.quantity() == q) {
                                        ui.selectable_value(&mut c.unit, Some(u), u.to_string());
                                    }
                                })
                                .response
                                .accessible_name(format!("{}: unit", c.header));
                        }
                        None => {
                            ui.label("");
                        }
                    }
                    let first = loaded
                        .preview
                        .rows
                        .first()
                        .and_then(|r| r.get(i))
                        .cloned()
                        .unwrap_or_default();
                    ui.label(RichText::new(first).monospace().weak());
                    ui.end_row();
                }
            });
        ui.horizontal(|ui| {
            let mut absolute = loaded.absolute_ambient_pa.is_some();
            if ui
                .checkbox(&mut absolute, "Absolute pressure")
                .on_hover_text(
                    "The pressure column is absolute; the ambient pressure is subtracted on import",
                )
                .changed()
            {
                loaded.absolute_ambient_pa = absolute.then_some(101_325.0);
            }
            if let Some(p) = &mut loaded.absolute_ambient_pa {
                ui.add(DragValue::new(p).speed(10.0).suffix(" Pa"))
                    .accessible_name("Ambient pressure");
            }
            ui.checkbox(&mut loaded.negate_acceleration, "Flip acceleration sign")
                .on_hover_text("The accelerometer is mounted the other way up");
            ui.checkbox(
                &mut loaded.acceleration_includes_gravity,
                "Acceleration reads +1 g at rest",
            )
            .on_hover_text("An accelerometer's specific force: 1 g is subtracted (a = f − g)");
        });
    }

    /// The alignment and filter steps.
    fn options_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.label("Align");
            let before = self.align;
            ComboBox::from_id_salt("droptest_align")
                .selected_text(self.align.label())
                .show_ui(ui, |ui| {
                    for k in AlignKind::ALL {
                        ui.selectable_value(&mut self.align, k, k.label());
                    }
                })
                .response
                .accessible_name("Alignment");
            if self.align != before {
                self.align_value = match self.align {
                    AlignKind::None | AlignKind::Offset => 0.0,
                    AlignKind::Acceleration => 5.0,
                    AlignKind::Pressure => 1.0,
                };
            }
            if self.align != AlignKind::None {
                ui.add(
                    DragValue::new(&mut self.align_value)
                        .speed(0.1)
                        .suffix(format!(" {}", self.align.unit())),
                )
                .accessible_name("Alignment value");
            }
            ui.separator();
            ui.label("Filter");
            ComboBox::from_id_salt("droptest_cfc")
                .selected_text(
                    self.cfc
                        .map_or("none".to_owned(), |c| format!("CFC {}", c.class())),
                )
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.cfc, None, "none");
                    for c in Cfc::ALL {
                        ui.selectable_value(&mut self.cfc, Some(c), format!("CFC {}", c.class()));
                    }
                })
                .response
                .accessible_name("Filter")
                .on_hover_text(
                    "SAE J211 channel frequency class low-pass filter on the measured acceleration",
                );
        });
    }
}

/// The unit a quantity is usually logged in, for a column whose header names none.
fn default_unit(q: Quantity) -> Option<Unit> {
    Some(match q {
        Quantity::Time => Unit::Second,
        Quantity::Pressure => Unit::Pascal,
        Quantity::Acceleration => Unit::MetrePerSecondSquared,
        Quantity::Displacement => Unit::Metre,
        Quantity::LidPosition => Unit::Fraction,
    })
}

/// A value with its unit.
fn with_unit(x: f64, unit: &str) -> String {
    format!("{} {unit}", format_sig(x, 4))
}

/// The error metrics, one row per channel. The peak error cell's accessible name is
/// `Peak error: <quantity>`, its value the text shown.
fn metrics_table(ui: &mut Ui, c: &Comparison) {
    Grid::new("droptest_metrics")
        .num_columns(6)
        .striped(true)
        .show(ui, |ui| {
            for h in [
                "Channel",
                "Measured peak",
                "Simulated peak",
                "Peak error",
                "Time of peak error",
                "RMSE",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for m in &c.metrics {
                ui.label(m.quantity.label());
                ui.label(format!(
                    "{} at {} ms",
                    with_unit(m.measured_peak, &m.unit),
                    format_sig(m.measured_peak_time_s * 1e3, 4)
                ));
                ui.label(format!(
                    "{} at {} ms",
                    with_unit(m.simulated_peak, &m.unit),
                    format_sig(m.simulated_peak_time_s * 1e3, 4)
                ));
                let peak = m
                    .peak_error_pct
                    .map_or("—".to_owned(), |p| format!("{p:+.2} %"));
                labelled_cell(ui, format!("Peak error: {}", m.quantity.label()), peak);
                labelled_cell(
                    ui,
                    format!("Time of peak error: {}", m.quantity.label()),
                    format!("{:+.2} ms", m.peak_time_error_s * 1e3),
                );
                let rmse = match m.nrmse_pct {
                    Some(n) => format!("{} ({n:.2} %)", with_unit(m.rmse, &m.unit)),
                    None => with_unit(m.rmse, &m.unit),
                };
                labelled_cell(ui, format!("RMSE: {}", m.quantity.label()), rmse);
                ui.end_row();
            }
        });
    ui.label(
        RichText::new(format!(
            "Over {} – {} ms (the stroke, bag {}); RMSE relative to the measured peak.",
            format_sig(c.window_s.0 * 1e3, 4),
            format_sig(c.window_s.1 * 1e3, 4),
            c.bag
        ))
        .small()
        .weak(),
    );
}

/// A label whose accessible name is `name` and value its text.
fn labelled_cell(ui: &mut Ui, name: String, text: String) {
    let r = ui.label(&text);
    ui.ctx().accesskit_node_builder(r.id, |node| {
        node.set_label(name);
        node.set_value(text);
    });
}

/// Measured against simulated for one channel, on the simulation's clock (ms).
fn channel_plot(ui: &mut Ui, c: &Comparison, channel: &mut Quantity) {
    if !c.overlays.iter().any(|o| o.quantity == *channel)
        && let Some(o) = c.overlays.first()
    {
        *channel = o.quantity;
    }
    ui.horizontal(|ui| {
        ui.label("Plot");
        ComboBox::from_id_salt("droptest_channel")
            .selected_text(channel.label())
            .show_ui(ui, |ui| {
                for o in &c.overlays {
                    ui.selectable_value(channel, o.quantity, o.quantity.label());
                }
            })
            .response
            .accessible_name("Plotted channel");
    });
    let Some(o) = c.overlays.iter().find(|o| o.quantity == *channel) else {
        return;
    };
    let points = |s: &airbag_core::validation::metrics::Series| -> PlotPoints<'static> {
        s.time_s
            .iter()
            .zip(&s.values)
            .map(|(t, v)| [t * 1e3, *v])
            .collect()
    };
    let (lo, hi) = c.window_s;
    let margin = 0.1 * (hi - lo);
    Plot::new("droptest_plot")
        .height(220.0)
        .legend(Legend::default())
        .x_axis_label("time since touch-down (ms)")
        .y_axis_label(format!("{} ({})", o.quantity.label(), o.unit))
        .include_x((lo - margin) * 1e3)
        .include_x((hi + margin) * 1e3)
        .show(ui, |plot| {
            if let Some(u) = &o.measured_unfiltered {
                plot.line(
                    Line::new("measured (unfiltered)", points(u))
                        .color(egui::Color32::from_gray(110)),
                );
            }
            plot.line(Line::new("measured", points(&o.measured)).width(1.5));
            plot.line(Line::new("simulated", points(&o.simulated)).width(2.0));
        });
}

/// What the file picker sends: the picked file's path, or in the browser its name and text;
/// `None` when cancelled.
type Picked = Option<(String, Option<String>)>;

/// Starts the drop test's file picker: a native dialog on a helper thread, or in the browser
/// `rfd`'s async picker, which reads the file.
fn pick_csv(ctx: &egui::Context) -> Receiver<Picked> {
    let (tx, rx) = channel();
    let ctx = ctx.clone();
    #[cfg(not(target_arch = "wasm32"))]
    {
        let spawned = std::thread::Builder::new()
            .name("droptest-file-dialog".into())
            .spawn(move || {
                let picked = rfd::FileDialog::new()
                    .add_filter("CSV", &["csv", "txt", "tsv"])
                    .set_title("Import a drop test")
                    .pick_file();
                let _ = tx.send(picked.map(|p| (p.display().to_string(), None)));
                ctx.request_repaint();
            });
        // Without a thread the channel closes and the picker is dropped at the next poll.
        let _ = spawned;
    }
    #[cfg(target_arch = "wasm32")]
    crate::state::platform::spawn(async move {
        let picked = rfd::AsyncFileDialog::new()
            .add_filter("CSV", &["csv", "txt", "tsv"])
            .set_title("Import a drop test")
            .pick_file()
            .await;
        let picked = match picked {
            Some(file) => {
                let bytes = file.read().await;
                Some((
                    file.file_name(),
                    Some(String::from_utf8_lossy(&bytes).into_owned()),
                ))
            }
            None => None,
        };
        let _ = tx.send(picked);
        ctx.request_repaint();
    });
    rx
}

impl ToolWindow for DropTestView {
    type Command = DropTestCommand;
    const TOOL: Tool = Tool::DropTest;

    fn name(&self) -> &'static str {
        "Compare with a drop test"
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> DropTestCommand {
        match input.good {
            Some((design, run)) => DropTestView::ui(self, ui, design, Some(run)),
            None => DropTestView::ui(self, ui, input.design, None),
        }
    }

    fn commands(command: DropTestCommand) -> Vec<Command> {
        match command {
            DropTestCommand::Overlay(v) => vec![Command::ShowMeasured(v)],
            DropTestCommand::ClearOverlay => vec![Command::ShowMeasured(Vec::new())],
            DropTestCommand::None => Vec::new(),
        }
    }
}
