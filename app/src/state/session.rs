//! The session saved on exit and restored on start (eframe persistence): the design with its
//! file and saved state, the view, the recent files, the pinned baselines, and the sweep
//! window's spec and last results.

use crate::state::baselines::SavedBaseline;
use crate::state::view::ViewSettings;
use airbag_core::Design;
use airbag_core::study::sweep::{SweepReport, SweepRow, SweepSpec};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The storage key of the session.
pub const KEY: &str = "airbag_workbench_session";
/// The storage key of the sweep window, kept apart so that a sweep that does not read back
/// (a newer format) costs only the sweep, not the design.
pub const SWEEP_KEY: &str = "airbag_workbench_sweep";

/// Everything restored on the next start.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Session {
    /// The design as edited.
    pub design: Option<Design>,
    /// The design as last saved or loaded.
    pub saved: Option<Design>,
    /// Its file.
    pub path: Option<PathBuf>,
    /// Its origin when it has no file (a preset's name).
    pub origin: Option<String>,
    /// Panels and plots.
    pub view: ViewSettings,
    /// Recent files, most recent first.
    pub recent: Vec<PathBuf>,
    /// Pinned baselines (their runs are recomputed).
    pub baselines: Vec<SavedBaseline>,
    /// Time cursor (s).
    pub cursor_s: f64,
    /// The sweep window's spec and last results (stored under [`SWEEP_KEY`]).
    #[serde(skip)]
    pub sweep: Option<SavedSweep>,
}

/// The sweep window as the session keeps it between starts: the spec as edited and its base
/// design, and the last finished sweep's results.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SavedSweep {
    /// The spec being edited.
    pub spec: SweepSpec,
    /// The text of each parameter's explicit list.
    pub lists: Vec<String>,
    /// The spec's own base design, and whether to use it.
    pub spec_base: Option<(String, Design)>,
    /// Run the spec over `spec_base` rather than the edited design.
    pub use_spec_base: bool,
    /// The last finished sweep.
    pub results: Option<SavedResults>,
}

/// A finished sweep as the session keeps it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SavedResults {
    /// The design the grid was built on.
    pub base: Design,
    /// The spec it ran (the spec being edited may have changed since).
    pub spec: SweepSpec,
    /// Every row in grid order, or none when only the report's best rows are kept.
    pub rows: Vec<SweepRow>,
    /// Its report.
    pub report: Option<SweepReport>,
    /// Only the best rows are kept: the grid was larger than the app keeps, or than the
    /// session keeps (the sweep window's `MAX_SAVED_ROWS`).
    pub best_only: bool,
}

impl Session {
    /// Reads the session from eframe's storage; `None` if there is none or it does not parse.
    pub fn load(storage: &dyn eframe::Storage) -> Option<Self> {
        let mut session: Self = eframe::get_value(storage, KEY)?;
        session.sweep = eframe::get_value(storage, SWEEP_KEY);
        Some(session)
    }

    /// Writes the session to eframe's storage.
    pub fn store(&self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, KEY, self);
        if let Some(sweep) = &self.sweep {
            eframe::set_value(storage, SWEEP_KEY, sweep);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WorkbenchApp;
    use airbag_core::document::param::Split;
    use airbag_core::study::sweep::{SweepParameter, Values};
    use std::collections::HashMap;
    use web_time::{Duration, Instant};

    /// eframe's storage in memory.
    #[derive(Default)]
    struct Memory(HashMap<String, String>);

    impl eframe::Storage for Memory {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }

        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_owned(), value);
        }

        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }

        fn flush(&mut self) {}
    }

    /// Runs the app's sweep window on `spec` to the end.
    fn run_sweep(app: &mut WorkbenchApp, spec: SweepSpec) {
        let design = app.design().clone();
        let view = app.sweep_view();
        view.set_spec(spec, None);
        view.start(&design, None);
        let start = Instant::now();
        while view.running() {
            assert!(
                start.elapsed() < Duration::from_secs(120),
                "the sweep hangs"
            );
            std::thread::sleep(Duration::from_millis(5));
            view.poll();
        }
    }

    #[test]
    fn the_sweep_spec_and_results_come_back_at_the_next_start() {
        let mut app = WorkbenchApp::default();
        let spec = SweepSpec {
            parameters: vec![SweepParameter {
                path: "payload.mass_kg".into(),
                values: Values::List(vec![550.0, 600.0, 650.0]),
                split: Split::Each,
            }],
            rtol: Some(1e-5),
            ..SweepSpec::default()
        };
        run_sweep(&mut app, spec.clone());
        assert_eq!(app.sweep_view().rows().len(), 3);
        // The spec is edited after the run: both the edited spec and the run's come back.
        let mut edited = spec.clone();
        edited.keep_best = 7;
        app.sweep_view().set_spec(edited.clone(), None);

        let mut storage = Memory::default();
        app.session().store(&mut storage);
        let mut restored = WorkbenchApp::from_session(Session::load(&storage).unwrap(), None);
        let (before, after) = (app.sweep_view(), restored.sweep_view());
        assert_eq!(after.spec(), &edited);
        assert_eq!(after.rows(), before.rows());
        assert_eq!(after.report(), before.report());
        assert!(after.report().is_some_and(|r| r.evaluated == 3));
        assert_eq!(after.saved(), before.saved());
        assert_eq!(
            after.csv(),
            before.csv(),
            "the grid is rebuilt: same paths and rows"
        );

        // A sweep that does not read back (a newer format) loses only the sweep.
        eframe::Storage::set_string(&mut storage, SWEEP_KEY, "(not a sweep".into());
        let s = Session::load(&storage).unwrap();
        assert!(s.sweep.is_none());
        assert!(s.design.is_some());
        assert!(!WorkbenchApp::from_session(s, None).sweep_view().running());
    }

    #[test]
    fn a_sweep_with_too_many_rows_keeps_its_report_and_best_rows() {
        let mut app = WorkbenchApp::default();
        let n = crate::tools::sweep::MAX_SAVED_ROWS + 1;
        run_sweep(
            &mut app,
            SweepSpec {
                parameters: vec![SweepParameter {
                    path: "payload.mass_kg".into(),
                    values: Values::Range {
                        lower: 500.0,
                        upper: 700.0,
                        points: n,
                    },
                    split: Split::Each,
                }],
                rtol: Some(1e-4),
                keep_best: 5,
                ..SweepSpec::default()
            },
        );
        assert_eq!(app.sweep_view().rows().len(), n);
        let saved = app.sweep_view().saved();
        let results = saved.results.as_ref().unwrap();
        assert!(results.best_only && results.rows.is_empty());
        let best = &results.report.as_ref().unwrap().best;
        assert!(!best.is_empty() && best.len() <= 5);
        let mut storage = Memory::default();
        app.session().store(&mut storage);
        let mut restored = WorkbenchApp::from_session(Session::load(&storage).unwrap(), None);
        assert_eq!(restored.sweep_view().saved(), saved);
        assert_eq!(
            restored.sweep_view().csv().lines().count(),
            best.len() + 1,
            "the best rows, under the header"
        );
    }
}
