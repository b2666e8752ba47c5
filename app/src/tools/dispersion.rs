//! The dispersion window (Tools ▸ Dispersion): distributions defined from the current design
//! (or the built-in TL Stream study), run on a worker thread with progress, ETA and cancel;
//! the failure probability of every criterion with its interval, histograms of the outputs
//! with their limit lines, the convergence of the failure probability, and a scatter of any
//! input against any output coloured pass/fail, where a click loads that sample as an
//! undoable edit.

use crate::state::dispersion_worker::{DispersionJob, DispersionResult};
use crate::state::{Command, Tool};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::param::ERROR_COLOR;
use crate::widgets::pick::clicked_point;
use crate::widgets::progress::job_row;
use airbag_core::Design;
use airbag_core::document::io::{self, Format};
use airbag_core::document::param::{ParamPath, Split};
use airbag_core::study::dispersion::{DispersedParameter, DispersionSpec, Output, Status};
use airbag_core::study::dispersion_defaults::default_parameters;
use airbag_core::study::sampling::{Distribution, Sampling};
use egui::{Color32, RichText, Ui};
use egui_plot::{Bar, BarChart, Legend, Line, Plot, PlotPoint, PlotPoints, Points, VLine};

/// The TL Stream study, built in.
const TL_STREAM_SPEC: &str = include_str!("../../../presets/tl-stream-dispersion.ron");

/// Colour of samples that meet every criterion.
const PASS: Color32 = Color32::from_rgb(0x4c, 0xc0, 0x5a);
/// Colour of samples that fail one.
const FAIL: Color32 = Color32::from_rgb(0xd0, 0x60, 0x58);

/// Most points drawn in the scatter (the first samples).
pub const MAX_SCATTER: usize = 20_000;

/// Histogram bins.
const BINS: usize = 40;

/// What the window asks the app to do.
#[must_use]
#[derive(Debug, PartialEq)]
pub enum DispersionCommand {
    /// Nothing.
    None,
    /// Load this sample's design as an undoable edit.
    Edit(Box<Design>),
}

/// The distribution kinds offered in the editor.
const KINDS: [&str; 6] = [
    "normal",
    "truncated normal",
    "uniform",
    "log-normal",
    "triangular",
    "Weibull",
];

fn kind_of(d: &Distribution) -> &'static str {
    match d {
        Distribution::Normal { .. } => KINDS[0],
        Distribution::TruncatedNormal { .. } => KINDS[1],
        Distribution::Uniform { .. } => KINDS[2],
        Distribution::LogNormal { .. } => KINDS[3],
        Distribution::Triangular { .. } => KINDS[4],
        Distribution::Weibull { .. } => KINDS[5],
        Distribution::List(_) => "list",
    }
}

/// `(mean, standard deviation)` of a distribution, for converting between kinds (the
/// triangular's and log-normal's are the usual closed forms).
fn mean_spread(d: &Distribution) -> (f64, f64) {
    match d {
        Distribution::Normal { mean, std_dev } => (*mean, *std_dev),
        Distribution::TruncatedNormal { mean, std_dev, .. } => (*mean, *std_dev),
        Distribution::Uniform { lower, upper } => {
            (0.5 * (lower + upper), (upper - lower) / 12f64.sqrt())
        }
        Distribution::LogNormal { sigma, .. } => {
            let m = d.mean();
            (m, m * ((sigma * sigma).exp() - 1.0).sqrt())
        }
        Distribution::Triangular { lower, mode, upper } => {
            let (a, b, c) = (*lower, *upper, *mode);
            let var = (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0;
            (d.mean(), var.sqrt())
        }
        Distribution::Weibull { scale, shape } => {
            (d.mean(), Distribution::weibull_std_dev(*scale, *shape))
        }
        Distribution::List(v) => {
            let m = d.mean();
            let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len().max(1) as f64;
            (m, var.sqrt())
        }
    }
}

/// A distribution of `kind` with the same mean and spread (`σ` at least 1e-9·|m|).
fn convert(d: &Distribution, kind: &str) -> Distribution {
    let (m, s) = mean_spread(d);
    let s = s.max(1e-9 * m.abs().max(1e-9));
    match kind {
        "normal" => Distribution::Normal {
            mean: m,
            std_dev: s,
        },
        "truncated normal" => Distribution::TruncatedNormal {
            mean: m,
            std_dev: s,
            lower: m - 3.0 * s,
            upper: m + 3.0 * s,
        },
        "uniform" => Distribution::Uniform {
            lower: m - 3f64.sqrt() * s,
            upper: m + 3f64.sqrt() * s,
        },
        "log-normal" if m > 0.0 => {
            let sigma = (1.0 + (s / m).powi(2)).ln().sqrt();
            Distribution::LogNormal {
                mu: m.ln() - sigma * sigma / 2.0,
                sigma,
            }
        }
        "triangular" => Distribution::Triangular {
            lower: m - 6f64.sqrt() * s,
            mode: m,
            upper: m + 6f64.sqrt() * s,
        },
        "Weibull" => Distribution::weibull_with(m, s).unwrap_or_else(|| d.clone()),
        _ => d.clone(),
    }
}

/// The dispersion window's state.
pub struct DispersionView {
    /// The study being edited (its `design` is ignored: the window runs the current design).
    pub spec: DispersionSpec,
    job: Option<DispersionJob>,
    result: Option<DispersionResult>,
    error: Option<String>,
    histogram: Output,
    scatter_x: usize,
    scatter_y: Output,
    initialised: bool,
}

impl Default for DispersionView {
    fn default() -> Self {
        Self {
            spec: DispersionSpec {
                samples: 1000,
                ..DispersionSpec::default()
            },
            job: None,
            result: None,
            error: None,
            histogram: Output::PeakG,
            scatter_x: 0,
            scatter_y: Output::PeakG,
            initialised: false,
        }
    }
}

/// The last two segments of a path, for compact labels.
fn short(path: &str) -> String {
    let parts: Vec<&str> = path.split('.').collect();
    parts[parts.len().saturating_sub(2)..].join(".")
}

impl DispersionView {
    /// True while a study runs.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// Starts the study on `design`.
    pub fn start(&mut self, design: &Design, ctx: Option<egui::Context>) {
        self.error = None;
        match DispersionJob::start(design, &self.spec, ctx) {
            Ok(job) => self.job = Some(job),
            Err(e) => self.error = Some(e),
        }
    }

    /// Takes in the study's result once it has ended (in the browser: runs its next slices);
    /// call once a frame, whether the window is open or not.
    pub fn poll(&mut self, ctx: &egui::Context) {
        if let Some(r) = self.job.as_mut().and_then(|job| job.poll().done) {
            self.job = None;
            match r {
                Ok(r) => self.result = Some(r),
                Err(e) => self.error = Some(e),
            }
        }
        if self.job.is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    /// Draws the window's contents.
    pub fn ui(&mut self, ui: &mut Ui, design: &Design) -> DispersionCommand {
        if !self.initialised {
            self.spec.parameters = default_parameters(design);
            self.initialised = true;
        }
        let mut command = DispersionCommand::None;
        self.spec_ui(ui, design);
        ui.separator();
        self.run_ui(ui, design);
        if let Some(e) = &self.error {
            ui.colored_label(ERROR_COLOR, e);
        }
        if self.result.is_some() {
            ui.separator();
            self.results_ui(ui, design, &mut command);
        }
        command
    }

    fn spec_ui(&mut self, ui: &mut Ui, design: &Design) {
        ui.horizontal_wrapped(|ui| {
            if ui.button("From current design").clicked() {
                self.spec.parameters = default_parameters(design);
            }
            if ui.button("TL Stream study (preset)").clicked() {
                match io::parse::<DispersionSpec>(
                    TL_STREAM_SPEC,
                    Format::Ron,
                    Some("tl-stream-dispersion.ron"),
                ) {
                    Ok(s) => self.spec = s,
                    Err(e) => self.error = Some(e.to_string()),
                }
            }
        });
        let mut remove = None;
        egui::Grid::new("dispersion_params")
            .striped(true)
            .show(ui, |ui| {
                ui.label(RichText::new("parameter path").strong());
                ui.label(RichText::new("distribution").strong());
                ui.label(RichText::new("parameters").strong());
                ui.label("");
                ui.end_row();
                for (k, p) in self.spec.parameters.iter_mut().enumerate() {
                    let ok = ParamPath::parse(&p.path)
                        .map(|q| !q.values(design).is_empty())
                        .unwrap_or(false);
                    let edit = ui
                        .add(egui::TextEdit::singleline(&mut p.path).desired_width(260.0))
                        .accessible_name(format!("Dispersed parameter {k}: path"));
                    if !ok {
                        edit.on_hover_text("selects no field of this design");
                    }
                    let current = kind_of(&p.distribution);
                    egui::ComboBox::from_id_salt(("dispersion_kind", k))
                        .selected_text(current)
                        .show_ui(ui, |ui| {
                            for kind in KINDS {
                                if ui.selectable_label(kind == current, kind).clicked() {
                                    p.distribution = convert(&p.distribution, kind);
                                }
                            }
                        })
                        .response
                        .accessible_name(format!("Dispersed parameter {k}: distribution"));
                    let name = p.path.clone();
                    ui.horizontal(|ui| distribution_fields(ui, &name, &mut p.distribution));
                    if ui
                        .small_button("🗑")
                        .on_hover_text("Remove")
                        .accessible_name(format!("Remove dispersed parameter {k}"))
                        .clicked()
                    {
                        remove = Some(k);
                    }
                    ui.end_row();
                    if !p.description.is_empty() {
                        ui.label(RichText::new(&p.description).small().weak());
                        ui.end_row();
                    }
                }
            });
        if let Some(k) = remove {
            self.spec.parameters.remove(k);
        }
        if ui.button("➕ Add parameter").clicked() {
            self.spec.parameters.push(DispersedParameter {
                path: "payload.mass_kg".into(),
                distribution: Distribution::Uniform {
                    lower: 0.95 * design.payload.mass_kg,
                    upper: design.payload.mass_kg,
                },
                split: Split::Each,
                description: String::new(),
            });
        }
        ui.horizontal(|ui| {
            ui.label("samples");
            ui.add(egui::DragValue::new(&mut self.spec.samples).range(1..=10_000_000))
                .on_hover_text("Number of samples")
                .accessible_name("Samples");
            ui.label("seed");
            ui.add(egui::DragValue::new(&mut self.spec.seed))
                .accessible_name("Seed");
            egui::ComboBox::from_id_salt("dispersion_sampling")
                .selected_text(match self.spec.sampling {
                    Sampling::MonteCarlo => "Monte Carlo",
                    Sampling::LatinHypercube => "Latin hypercube",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(
                        &mut self.spec.sampling,
                        Sampling::MonteCarlo,
                        "Monte Carlo",
                    );
                    ui.selectable_value(
                        &mut self.spec.sampling,
                        Sampling::LatinHypercube,
                        "Latin hypercube",
                    );
                })
                .response
                .accessible_name("Sampling");
        });
    }

    fn run_ui(&mut self, ui: &mut Ui, design: &Design) {
        ui.horizontal(|ui| match &self.job {
            Some(job) => {
                if job_row(ui, job) {
                    job.cancel();
                }
            }
            None => {
                if ui.button("▶ Run dispersion").clicked() {
                    self.start(design, Some(ui.ctx().clone()));
                }
            }
        });
    }

    fn results_ui(&mut self, ui: &mut Ui, design: &Design, command: &mut DispersionCommand) {
        let Some(res) = &self.result else { return };
        let r = &res.report;
        ui.label(format!(
            "{} of {} samples{}: {} ran, {} invalid designs, {} failed runs",
            r.samples,
            r.planned,
            if r.cancelled { " (cancelled)" } else { "" },
            r.ran,
            r.invalid_designs,
            r.failed_runs
        ));
        if let Some(all) = r.criteria.last() {
            ui.label(
                RichText::new(format!(
                    "P(fail, all criteria) = {:.4} [{:.4}, {:.4}] (Wilson 95 %); reliability at 90 % confidence {:.5}",
                    all.probability, all.interval[0], all.interval[1], all.reliability_90
                ))
                .strong(),
            );
        }
        egui::Grid::new("dispersion_criteria")
            .striped(true)
            .show(ui, |ui| {
                for h in [
                    "criterion",
                    "failures",
                    "P(fail)",
                    "Wilson 95 %",
                    "R at 90 %",
                ] {
                    ui.label(RichText::new(h).strong());
                }
                ui.end_row();
                for c in &r.criteria {
                    let colour = if c.failures == 0 { PASS } else { FAIL };
                    ui.colored_label(colour, &c.key);
                    ui.label(c.failures.to_string());
                    ui.label(format!("{:.5}", c.probability));
                    ui.label(format!("[{:.5}, {:.5}]", c.interval[0], c.interval[1]));
                    ui.label(format!("{:.6}", c.reliability_90));
                    ui.end_row();
                }
            });
        // Histogram with the limit line.
        ui.horizontal(|ui| {
            ui.label("histogram of");
            output_combo(
                ui,
                "dispersion_hist",
                "Histogram output",
                &mut self.histogram,
            );
        });
        let col = &res.part.outputs[self.histogram.index()];
        let finite: Vec<f64> = col.iter().copied().filter(|v| v.is_finite()).collect();
        let (lo, hi) = finite
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let width = if hi > lo {
            (hi - lo) / BINS as f64
        } else {
            1.0
        };
        let mut counts = vec![0u64; BINS];
        for v in &finite {
            let k = (((v - lo) / width) as usize).min(BINS - 1);
            counts[k] += 1;
        }
        let bars: Vec<Bar> = counts
            .iter()
            .enumerate()
            .map(|(k, n)| Bar::new(lo + (k as f64 + 0.5) * width, *n as f64).width(width))
            .collect();
        let limit = self.histogram.limit(&design.criteria);
        Plot::new("dispersion_histogram")
            .height(200.0)
            .legend(Legend::default())
            .x_axis_label(format!(
                "{} ({})",
                self.histogram.key(),
                self.histogram.unit()
            ))
            .y_axis_label("samples")
            .show(ui, |p| {
                p.bar_chart(BarChart::new("samples", bars).color(Color32::LIGHT_BLUE));
                if let Some(l) = limit {
                    p.vline(VLine::new("limit", l).color(ERROR_COLOR));
                }
            });
        // Convergence of P(fail, all).
        let pts = |f: &dyn Fn(&airbag_core::study::dispersion::ConvergencePoint) -> f64| {
            PlotPoints::new(
                r.convergence
                    .iter()
                    .map(|c| [(c.n as f64).log10(), f(c)])
                    .collect(),
            )
        };
        Plot::new("dispersion_convergence")
            .height(160.0)
            .legend(Legend::default())
            .x_axis_label("log10 N")
            .y_axis_label("P(fail)")
            .show(ui, |p| {
                p.line(Line::new("P(fail)", pts(&|c| c.probability)));
                p.line(Line::new("Wilson 95 % low", pts(&|c| c.interval[0])).color(Color32::GRAY));
                p.line(Line::new("Wilson 95 % high", pts(&|c| c.interval[1])).color(Color32::GRAY));
            });
        // Scatter of an input against an output.
        let paths: Vec<String> = res
            .study
            .spec()
            .parameters
            .iter()
            .map(|p| p.path.clone())
            .collect();
        if paths.is_empty() {
            return;
        }
        self.scatter_x = self.scatter_x.min(paths.len() - 1);
        ui.horizontal(|ui| {
            output_combo(
                ui,
                "dispersion_scatter_y",
                "Scatter output",
                &mut self.scatter_y,
            );
            ui.label("against");
            egui::ComboBox::from_id_salt("dispersion_scatter_x")
                .selected_text(short(&paths[self.scatter_x]))
                .show_ui(ui, |ui| {
                    for (k, p) in paths.iter().enumerate() {
                        ui.selectable_value(&mut self.scatter_x, k, p);
                    }
                })
                .response
                .accessible_name("Scatter input");
        });
        let ycol = &res.part.outputs[self.scatter_y.index()];
        let (mut pass, mut fail, mut all) = (Vec::new(), Vec::new(), Vec::new());
        let n = (res.part.evaluated as usize).min(MAX_SCATTER);
        for (i, &y) in ycol.iter().enumerate().take(n) {
            let index = res.part.start + i as u64;
            let x = res.study.inputs(index)[self.scatter_x];
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            if res.part.status[i] == Status::Ran && res.part.failed[i] == 0 {
                pass.push([x, y]);
            } else {
                fail.push([x, y]);
            }
            all.push((index, PlotPoint::new(x, y)));
        }
        let response = Plot::new("dispersion_scatter")
            .height(300.0)
            .legend(Legend::default())
            .x_axis_label(short(&paths[self.scatter_x]))
            .y_axis_label(self.scatter_y.key())
            .show(ui, |p| {
                p.points(
                    Points::new("fails", PlotPoints::new(fail))
                        .color(FAIL)
                        .radius(2.0),
                );
                p.points(
                    Points::new("passes", PlotPoints::new(pass))
                        .color(PASS)
                        .radius(2.0),
                );
            });
        if let Some(i) = clicked_point(&response, &all) {
            *command = DispersionCommand::Edit(Box::new(res.study.design(i)));
        }
        ui.label(format!("Worst samples by {}:", r.worst_by));
        for w in r.worst.iter().take(5) {
            ui.horizontal(|ui| {
                ui.label(format!(
                    "#{}: {} = {:.4}{}",
                    w.index,
                    r.worst_by,
                    w.outputs.get(&r.worst_by).copied().unwrap_or(f64::NAN),
                    if w.failed.is_empty() {
                        String::new()
                    } else {
                        format!(", fails {}", w.failed.join(", "))
                    }
                ));
                if ui
                    .button(format!("Load sample {}", w.index))
                    .on_hover_text("Load this sample into the editor (undoable)")
                    .clicked()
                {
                    *command = DispersionCommand::Edit(Box::new(res.study.design(w.index)));
                }
            });
        }
    }
}

fn output_combo(ui: &mut Ui, id: &str, name: &str, o: &mut Output) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(o.key())
        .show_ui(ui, |ui| {
            for k in Output::ALL {
                ui.selectable_value(o, k, k.key());
            }
        })
        .response
        .accessible_name(name);
}

/// The number fields of one distribution.
fn distribution_fields(ui: &mut Ui, path: &str, d: &mut Distribution) {
    let field = |ui: &mut Ui, label: &str, v: &mut f64| {
        ui.label(label);
        let speed = (v.abs() * 0.005).max(1e-6);
        ui.add(egui::DragValue::new(v).speed(speed).max_decimals(6))
            .accessible_name(format!("{path}: {label}"));
    };
    match d {
        Distribution::Normal { mean, std_dev } => {
            field(ui, "mean", mean);
            field(ui, "σ", std_dev);
        }
        Distribution::TruncatedNormal {
            mean,
            std_dev,
            lower,
            upper,
        } => {
            field(ui, "mean", mean);
            field(ui, "σ", std_dev);
            field(ui, "from", lower);
            field(ui, "to", upper);
        }
        Distribution::Uniform { lower, upper } => {
            field(ui, "from", lower);
            field(ui, "to", upper);
        }
        Distribution::LogNormal { mu, sigma } => {
            field(ui, "μ of ln", mu);
            field(ui, "σ of ln", sigma);
        }
        Distribution::Triangular { lower, mode, upper } => {
            field(ui, "from", lower);
            field(ui, "mode", mode);
            field(ui, "to", upper);
        }
        Distribution::Weibull { scale, shape } => {
            field(ui, "scale", scale);
            field(ui, "shape", shape);
        }
        Distribution::List(v) => {
            ui.label(format!("{} values (edit the spec file)", v.len()));
        }
    }
    if let Err((f, why)) = d.check() {
        ui.colored_label(ERROR_COLOR, format!("{f}: {why}"));
    }
}

impl ToolWindow for DispersionView {
    type Command = DispersionCommand;
    const TOOL: Tool = Tool::Dispersion;

    fn name(&self) -> &'static str {
        "Dispersion"
    }

    fn background(&mut self, ctx: &egui::Context) {
        self.poll(ctx);
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> DispersionCommand {
        DispersionView::ui(self, ui, input.design)
    }

    fn commands(command: DispersionCommand) -> Vec<Command> {
        match command {
            DispersionCommand::Edit(d) => vec![Command::EditDesign(d)],
            DispersionCommand::None => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_keep_the_mean_and_spread() {
        let n = Distribution::Normal {
            mean: 10.0,
            std_dev: 1.0,
        };
        for k in KINDS {
            let c = convert(&n, k);
            c.check().unwrap();
            let (m, s) = mean_spread(&c);
            assert!(
                (m - 10.0).abs() < 1e-9 && (s - 1.0).abs() < 1e-9,
                "{k}: {m} {s}"
            );
        }
    }
}
