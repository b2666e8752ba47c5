//! The status bar: the solver's steps and run time, the frame time, and the file.

use crate::state::runner::{RunRecord, Runner};
use crate::widgets::param::ERROR_COLOR;
use egui::{RichText, Ui};
use std::time::Duration;

/// What the status bar shows.
pub struct StatusInput<'a> {
    /// The runner.
    pub runner: &'a Runner,
    /// Validation problems of the edited design.
    pub problems: usize,
    /// CPU time of the previous frame.
    pub frame_time: Duration,
    /// A transient message (saved, exported, …).
    pub message: Option<&'a str>,
    /// The file shown.
    pub file: &'a str,
}

fn micros(d: Duration) -> String {
    let us = d.as_secs_f64() * 1e6;
    if us < 1000.0 {
        format!("{us:.0} µs")
    } else {
        format!("{:.2} ms", us / 1e3)
    }
}

/// Shows the status bar.
pub fn ui(ui: &mut Ui, input: &StatusInput<'_>) {
    ui.horizontal(|ui| {
        let record: Option<&RunRecord> = input.runner.latest();
        match record {
            Some(r) => match &r.outcome {
                Ok(run) => {
                    let st = &run.summary.stats;
                    ui.label(format!(
                        "Solver: {} steps ({} rejected), {} evaluations, {} events · {} trace points · run {}{}",
                        st.steps,
                        st.rejected_steps,
                        st.rhs_evals,
                        st.events,
                        run.trace.len(),
                        micros(r.elapsed),
                        if r.on_worker { " (worker)" } else { "" }
                    ))
                    .on_hover_text("Accepted and rejected integrator steps, right-hand-side evaluations and located events of the latest run, and its wall-clock time.");
                }
                Err(e) => {
                    ui.colored_label(ERROR_COLOR, format!("Run failed: {e}"));
                }
            },
            None => {
                ui.label("No run yet");
            }
        }
        if input.runner.busy() {
            ui.spinner();
            ui.label("running…");
        }
        if input.problems > 0 {
            ui.colored_label(ERROR_COLOR, format!("⚠ {} problem(s) in the design", input.problems));
        }
        ui.separator();
        ui.label(RichText::new(format!("frame {}", micros(input.frame_time))).weak())
            .on_hover_text("CPU time of the last frame: edit, simulation, plots and layout.");
        if let Some(m) = input.message {
            ui.separator();
            ui.label(m);
        }
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            ui.label(RichText::new(input.file).weak());
        });
    });
}
