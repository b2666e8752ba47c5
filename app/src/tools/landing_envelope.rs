//! Tools ▸ Landing envelope: for the current rigid-body design, the largest drift speed that
//! passes every criterion against the drift direction, computed on a worker thread (in the
//! browser: in slices across frames) by `airbag_core::study::landing_envelope` with progress
//! and Cancel, drawn as a polar diagram seen from above (or speed against direction) with the
//! limiting criterion in the hover text. Clicking a direction (in the plot or the table) sets
//! the design's drift to that boundary, as an undoable edit.

use crate::state::landing_worker::EnvelopeJob;
use crate::state::{Command, Tool};
use crate::tools::envelope_plot::{self, EnvelopeData};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::progress::{format_duration, job_row};
use airbag_core::Design;
use airbag_core::study::landing_envelope::{DirectionLimit, LandingEnvelope, LandingEnvelopeSpec};
use egui::{RichText, Ui};

/// What the window asks the app for.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum LandingEnvelopeCommand {
    /// Nothing.
    None,
    /// Make this design (the current one with its drift at a boundary) the current design.
    Edit(Box<Design>),
}

/// The window's state: the inputs, the job under way and the last envelope.
pub struct LandingEnvelopeView {
    /// Spacing of the drift directions from 0 to 360° (degrees).
    pub step_deg: f64,
    /// Largest drift speed searched (m/s).
    pub max_speed_mps: f64,
    /// Width of the final bracket (m/s).
    pub tolerance_mps: f64,
    /// Step of the coarse scan (m/s).
    pub scan_step_mps: f64,
    job: Option<EnvelopeJob>,
    /// Directions finished, in direction order.
    directions: Vec<DirectionLimit>,
    report: Option<LandingEnvelope>,
    error: Option<String>,
    /// Wall time of the last finished envelope.
    elapsed: Option<std::time::Duration>,
    /// Speed against direction on plain axes instead of the polar diagram.
    pub cartesian: bool,
}

impl Default for LandingEnvelopeView {
    fn default() -> Self {
        let spec = LandingEnvelopeSpec::default();
        Self {
            step_deg: 15.0,
            max_speed_mps: spec.max_speed_mps,
            tolerance_mps: spec.tolerance_mps,
            scan_step_mps: spec.scan_step_mps,
            job: None,
            directions: Vec::new(),
            report: None,
            error: None,
            elapsed: None,
            cartesian: false,
        }
    }
}

/// Tooltips.
mod tip {
    pub const STEP: &str = "Spacing of the drift directions, from 0° (nose first) round to 360°; 90° is sliding to the left, 180° tail first.";
    pub const MAX: &str = "The largest drift speed searched: a direction that passes up to it is drawn green at this speed.";
    pub const TOL: &str =
        "The search brackets each direction's limit to this width (bisection after the scan).";
    pub const SCAN: &str = "The coarse scan from zero: pass and fail need not be monotone in speed, so each direction is scanned at this step first and its first failure bisected.";
    pub const PLOT: &str = "The largest drift speed that passes every criterion, per drift direction (body frame: 0° nose first, 90° to the left). Green: passes up to the largest speed searched; orange: limited by the criterion named in the hover text; red at 0: fails without drift. Click a point to set the design's drift to that boundary (undoable).";
    pub const POLAR: &str = "Seen from above, nose up: each direction's largest passing drift speed is the distance from the centre (rings in m/s, the dashed green rim the largest speed searched); the shaded region is safe. Green: passes up to the rim; orange: limited by the criterion named in the hover text; red cross on the rim and dashed spoke: fails without drift. The white diamond is the design's drift now. Click a point to set the design's drift to that boundary (undoable).";
    pub const VIEW: &str =
        "The polar diagram seen from above the aircraft, or speed against direction on plain axes.";
}

/// The directions `0, step, 2·step, …` below 360° (at most 360 of them).
pub fn directions(step_deg: f64) -> Vec<f64> {
    let step = if step_deg.is_finite() {
        step_deg.clamp(1.0, 360.0)
    } else {
        15.0
    };
    (0..360)
        .map(|k| f64::from(k) * step)
        .take_while(|d| *d < 360.0 - 1e-9)
        .collect()
}

/// A direction's limit for people: `4.25 m/s (no_strike)`.
fn describe(d: &DirectionLimit, max_speed: f64) -> String {
    let criteria = if d.limiting.is_empty() {
        format!("passes up to {max_speed} m/s")
    } else {
        format!("limited by {}", d.limiting.join(", "))
    };
    match d.max_speed_mps {
        Some(v) => format!("{v:.2} m/s, {criteria}"),
        None => format!("fails without drift, {criteria}"),
    }
}

/// `design` with its drift set to `d`'s boundary (its largest passing speed).
fn at_boundary(design: &Design, d: &DirectionLimit) -> Option<Design> {
    let mut out = design.clone();
    let l = out.landing.as_mut()?;
    l.touchdown.drift_direction_deg = d.direction_deg;
    l.touchdown.drift_speed_mps = d.max_speed_mps.unwrap_or(0.0);
    Some(out)
}

impl LandingEnvelopeView {
    /// The spec the inputs describe.
    pub fn spec(&self) -> LandingEnvelopeSpec {
        LandingEnvelopeSpec {
            directions_deg: directions(self.step_deg),
            max_speed_mps: self.max_speed_mps,
            tolerance_mps: self.tolerance_mps,
            scan_step_mps: self.scan_step_mps,
        }
    }

    /// True while an envelope is being computed.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// Takes in the job's results (in the browser: runs its next slices); call once a frame,
    /// whether the window is open or not.
    pub fn poll(&mut self) {
        let Some(job) = &mut self.job else { return };
        let polled = job.poll();
        self.directions.extend(polled.parts);
        self.directions
            .sort_by(|a, b| a.direction_deg.total_cmp(&b.direction_deg));
        if let Some(done) = polled.done {
            self.elapsed = Some(job.elapsed());
            match done {
                Ok(report) => {
                    self.directions.clone_from(&report.directions);
                    self.directions
                        .sort_by(|a, b| a.direction_deg.total_cmp(&b.direction_deg));
                    self.report = Some(report);
                }
                Err(e) => self.error = Some(e),
            }
            self.job = None;
        }
    }

    /// Draws the window's contents for the current `design`.
    pub fn ui(&mut self, ui: &mut Ui, design: &Design) -> LandingEnvelopeCommand {
        let mut command = LandingEnvelopeCommand::None;
        if design.landing.is_none() {
            ui.label("The landing envelope needs the rigid-body landing model: tick \"Rigid-body landing\" in the editor's Landing attitude and wind section, or open tl-stream-drift.ron.");
            return command;
        }
        let running = self.running();
        let Self {
            step_deg,
            max_speed_mps,
            tolerance_mps,
            scan_step_mps,
            job,
            directions: found,
            report,
            error,
            elapsed,
            cartesian,
        } = self;
        egui::Grid::new("envelope_inputs")
            .num_columns(2)
            .show(ui, |ui| {
                let field = |ui: &mut Ui,
                             label: &str,
                             v: &mut f64,
                             range: std::ops::RangeInclusive<f64>,
                             unit: &str,
                             speed: f64,
                             hint: &str| {
                    ui.label(label).on_hover_text(hint);
                    ui.add_enabled(
                        !running,
                        egui::DragValue::new(v)
                            .range(range)
                            .speed(speed)
                            .suffix(unit)
                            .max_decimals(3),
                    )
                    .accessible_name(label)
                    .on_hover_text(hint);
                    ui.end_row();
                };
                field(
                    ui,
                    "Direction step",
                    step_deg,
                    1.0..=180.0,
                    " °",
                    0.5,
                    tip::STEP,
                );
                field(
                    ui,
                    "Largest drift speed",
                    max_speed_mps,
                    0.1..=100.0,
                    " m/s",
                    0.1,
                    tip::MAX,
                );
                field(
                    ui,
                    "Tolerance",
                    tolerance_mps,
                    0.001..=5.0,
                    " m/s",
                    0.005,
                    tip::TOL,
                );
                field(
                    ui,
                    "Scan step",
                    scan_step_mps,
                    0.01..=50.0,
                    " m/s",
                    0.05,
                    tip::SCAN,
                );
            });
        let n_dirs = directions(*step_deg).len();
        match job {
            Some(j) => {
                ui.horizontal(|ui| {
                    if job_row(ui, j) {
                        j.cancel();
                    }
                    ui.label(format!("{} runs", j.runs()));
                });
            }
            None => {
                let spec = LandingEnvelopeSpec {
                    directions_deg: self::directions(*step_deg),
                    max_speed_mps: *max_speed_mps,
                    tolerance_mps: *tolerance_mps,
                    scan_step_mps: *scan_step_mps,
                };
                ui.horizontal(|ui| {
                    let start = ui
                        .button("Run envelope")
                        .on_hover_text(if cfg!(target_arch = "wasm32") {
                            "Compute the envelope of the current design, a few runs per frame."
                        } else {
                            "Compute the envelope of the current design on a worker thread (all cores)."
                        })
                        .clicked();
                    ui.label(
                        RichText::new(format!(
                            "{n_dirs} directions, at most {} runs",
                            n_dirs * spec.runs_per_direction()
                        ))
                        .weak(),
                    );
                    if start {
                        found.clear();
                        *report = None;
                        *elapsed = None;
                        match EnvelopeJob::start(design, &spec, Some(ui.ctx().clone())) {
                            Ok(j) => {
                                *error = None;
                                *job = Some(j);
                            }
                            Err(e) => *error = Some(e),
                        }
                    }
                });
            }
        }
        if let Some(e) = error {
            ui.colored_label(crate::widgets::param::ERROR_COLOR, format!("⚠ {e}"));
        }
        if let Some(r) = report {
            let worst = r.worst().map_or(String::new(), |w| {
                format!(
                    "worst {}°: {}",
                    w.direction_deg,
                    describe(w, r.max_speed_mps)
                )
            });
            let time = elapsed.map_or(String::new(), |d| format!(" in {}", format_duration(d)));
            let status = format!(
                "{}{} directions, {} runs{time}; {worst}",
                if r.cancelled { "Cancelled: " } else { "Done: " },
                r.directions.len(),
                r.runs
            );
            let response = ui.label(RichText::new(&status).strong());
            ui.ctx().accesskit_node_builder(response.id, |node| {
                node.set_label("Landing envelope status");
                node.set_value(status.clone());
            });
        }
        if found.is_empty() {
            return command;
        }
        let v_max = *max_speed_mps;
        let current = design
            .landing
            .as_ref()
            .map(|l| (l.touchdown.drift_direction_deg, l.touchdown.drift_speed_mps));
        let describe_limit = |d: &DirectionLimit| describe(d, v_max);
        let data = EnvelopeData {
            directions: &found[..],
            max_speed_mps: v_max,
            closed: report.as_ref().is_some_and(|r| !r.cancelled) && found.len() > 2,
            current,
            describe: &describe_limit,
        };
        ui.horizontal(|ui| {
            ui.selectable_value(cartesian, false, "Polar")
                .on_hover_text(tip::VIEW);
            ui.selectable_value(cartesian, true, "Against direction")
                .on_hover_text(tip::VIEW);
        });
        let clicked = if *cartesian {
            envelope_plot::cartesian(ui, &data)
        } else {
            envelope_plot::polar(ui, &data)
        };
        let note = if *cartesian { tip::PLOT } else { tip::POLAR };
        ui.label(RichText::new(note).small().weak());
        if let Some(k) = clicked
            && let Some(d) = at_boundary(design, &found[k])
        {
            command = LandingEnvelopeCommand::Edit(Box::new(d));
        }
        egui::CollapsingHeader::new("Directions")
            .default_open(false)
            .show(ui, |ui| {
                egui::Grid::new("envelope_table")
                    .num_columns(3)
                    .striped(true)
                    .show(ui, |ui| {
                        for d in found.iter() {
                            ui.label(format!("{}°", d.direction_deg));
                            let text = describe(d, v_max);
                            let value = ui.label(&text);
                            ui.ctx().accesskit_node_builder(value.id, |node| {
                                node.set_label(format!("Envelope {}°", d.direction_deg));
                                node.set_value(text.clone());
                            });
                            if ui
                                .button("Use")
                                .on_hover_text("Set the design's drift direction and speed to this boundary (undoable).")
                                .clicked()
                                && let Some(x) = at_boundary(design, d)
                            {
                                command = LandingEnvelopeCommand::Edit(Box::new(x));
                            }
                            ui.end_row();
                        }
                    });
            });
        command
    }
}

impl ToolWindow for LandingEnvelopeView {
    type Command = LandingEnvelopeCommand;
    const TOOL: Tool = Tool::LandingEnvelope;

    fn name(&self) -> &'static str {
        "Landing envelope"
    }

    fn background(&mut self, _ctx: &egui::Context) {
        self.poll();
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> LandingEnvelopeCommand {
        LandingEnvelopeView::ui(self, ui, input.design)
    }

    fn commands(command: LandingEnvelopeCommand) -> Vec<Command> {
        match command {
            LandingEnvelopeCommand::Edit(d) => vec![Command::EditDesign(d)],
            LandingEnvelopeCommand::None => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_cover_the_circle_once() {
        assert_eq!(directions(15.0).len(), 24);
        assert_eq!(directions(90.0), vec![0.0, 90.0, 180.0, 270.0]);
        assert_eq!(directions(0.0).len(), 360);
        assert_eq!(directions(f64::NAN).len(), 24);
        assert_eq!(directions(1000.0), vec![0.0]);
    }
}
