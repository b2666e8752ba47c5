//! The progress row of a study running on a worker thread (or in slices in the browser): a
//! bar with the count and the estimated time left, and a Cancel button.

use crate::state::job::{Control, Job};
use egui::Ui;
use std::time::Duration;

/// [`progress_row`] of a job: its units done of its total, its time left and whether it is
/// cancelling. Returns true when Cancel was clicked.
#[must_use = "cancel the job when this is true"]
pub fn job_row<C: Control, P, D>(ui: &mut Ui, job: &Job<C, P, D>) -> bool {
    progress_row(
        ui,
        job.done() as u64,
        job.total() as u64,
        job.eta(),
        job.cancelling(),
    )
}

/// Shows `done / total` with the ETA and a Cancel button (reading "Cancelling…" once asked).
/// Returns true when Cancel was clicked.
#[must_use = "cancel the job when this is true"]
pub fn progress_row(
    ui: &mut Ui,
    done: u64,
    total: u64,
    eta: Option<Duration>,
    cancelling: bool,
) -> bool {
    let frac = done as f32 / total.max(1) as f32;
    let eta = eta.map_or("…".to_owned(), format_duration);
    ui.add(
        egui::ProgressBar::new(frac)
            .desired_width(360.0)
            .text(format!("{done} / {total} — ETA {eta}")),
    );
    let label = if cancelling {
        "Cancelling…"
    } else {
        "Cancel"
    };
    ui.button(label).clicked()
}

/// A duration as a person reads an ETA: `12.3 s`, `4m05s`, `2h10m`.
pub fn format_duration(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{:.1} s", d.as_secs_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_seconds_minutes_or_hours() {
        assert_eq!(format_duration(Duration::from_millis(12_340)), "12.3 s");
        assert_eq!(format_duration(Duration::from_secs(245)), "4m05s");
        assert_eq!(format_duration(Duration::from_secs(7800)), "2h10m");
    }
}
