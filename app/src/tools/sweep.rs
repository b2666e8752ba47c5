//! The sweep window: build a [`SweepSpec`] from the current design (or load one), run it on a
//! worker thread with progress, ETA and cancel, then sort, filter, plot and export the rows;
//! a row loads into the editor or is pinned as a baseline.

use crate::state::platform;
use crate::state::session::{SavedResults, SavedSweep};
use crate::state::sweep_worker::{self, MAX_ROWS, SweepJob};
use crate::state::{Command, Tool};
use crate::tools::window::{ToolInput, ToolWindow};
use crate::widgets::param::{ERROR_COLOR, entry_row};
use crate::widgets::pick::clicked_point;
use crate::widgets::progress::job_row;
use crate::widgets::units::Unit;
use airbag_core::Design;
use airbag_core::document::catalog::{self, Entry, Scope};
use airbag_core::document::io::{self, Format};
use airbag_core::document::param::{ParamPath, Split, get};
use airbag_core::study::sweep::{
    Grid, OUTPUTS, Objective, Outcome, SweepParameter, SweepReport, SweepRow, SweepSpec, Values,
};
use airbag_core::study::sweep_csv;
use egui::{Color32, RichText, Ui};
use egui_plot::{Plot, PlotPoint, PlotPoints, Points};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use web_time::{Duration, Instant};

/// The paper's Table 1 search, built in.
const TL_STREAM_SPEC: &str = include_str!("../../../presets/tl-stream-sweep.ron");

/// Colour of valid designs in the scatter plot.
const VALID: Color32 = Color32::from_rgb(0x4c, 0xc0, 0x5a);
/// Colour of designs that ran but are not valid.
const NOT_VALID: Color32 = Color32::from_rgb(0xd0, 0x60, 0x58);
/// Colour of designs that did not run.
const NO_RUN: Color32 = Color32::from_rgb(0x90, 0x90, 0x90);

/// A number shown in the table, sorted on, plotted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// Grid index.
    Index,
    /// The k-th parameter.
    Param(usize),
    /// The objective's value.
    Objective,
    /// The k-th output the sweep keeps ([`OUTPUTS`]), in its display unit.
    Output(usize),
    /// Valid, ran, invalid design or failed run.
    Status,
}

/// The metric columns, in table order: the objective, then every output the sweep keeps.
fn metric_columns() -> impl Iterator<Item = Column> {
    std::iter::once(Column::Objective).chain((0..OUTPUTS.len()).map(Column::Output))
}

impl Column {
    fn title(self, paths: &[String]) -> String {
        match self {
            Column::Index => "#".into(),
            Column::Param(k) => short_path(paths.get(k).map_or("", String::as_str)),
            Column::Objective => "objective".into(),
            Column::Output(k) => {
                let o = OUTPUTS[k];
                let name = if o.symbol.is_empty() {
                    o.label
                } else {
                    o.symbol
                };
                match Unit::of(o.unit).symbol {
                    "" => name.to_owned(),
                    u => format!("{name} ({u})"),
                }
            }
            Column::Status => "status".into(),
        }
    }

    /// What the column shows, for its tooltip.
    fn tooltip(self, paths: &[String]) -> String {
        match self {
            Column::Param(k) => paths.get(k).cloned().unwrap_or_default(),
            Column::Output(k) => format!(
                "{}: {}\n\nSort by this column",
                OUTPUTS[k].name(),
                OUTPUTS[k].description
            ),
            _ => "Sort by this column".into(),
        }
    }

    /// The row's value in this column (NaN when the run did not finish).
    fn value(self, row: &SweepRow) -> f64 {
        let m = row.metrics();
        match self {
            Column::Index => row.index as f64,
            Column::Param(k) => row.values.get(k).copied().unwrap_or(f64::NAN),
            Column::Objective => m.map_or(f64::NAN, |m| m.objective),
            Column::Output(k) => {
                m.map_or(f64::NAN, |m| Unit::of(OUTPUTS[k].unit).show(m.values[k]))
            }
            Column::Status => match &row.outcome {
                Outcome::Ran(m) if m.valid => 0.0,
                Outcome::Ran(_) => 1.0,
                Outcome::Invalid(_) => 2.0,
                Outcome::Failed(_) => 3.0,
            },
        }
    }
}

/// `bags[*].vents[lid].open_pressure_pa` → `lid.open_pressure_pa`.
fn short_path(path: &str) -> String {
    let tail = path.rsplit('.').next().unwrap_or(path);
    let owner = path
        .rsplit_once('.')
        .map(|(head, _)| head.rsplit('.').next().unwrap_or(head))
        .unwrap_or("");
    let owner = owner
        .split_once('[')
        .and_then(|(_, s)| s.strip_suffix(']'))
        .unwrap_or(owner);
    if owner.is_empty() {
        tail.to_owned()
    } else {
        format!("{owner}.{tail}")
    }
}

fn status_text(row: &SweepRow) -> (String, Color32) {
    match &row.outcome {
        Outcome::Ran(m) if m.valid => ("valid".into(), VALID),
        Outcome::Ran(m) if m.passes && m.oscillating => ("oscillates".into(), NOT_VALID),
        Outcome::Ran(_) => ("fails criteria".into(), NOT_VALID),
        Outcome::Invalid(why) => (format!("invalid: {why}"), NO_RUN),
        Outcome::Failed(why) => (format!("failed: {why}"), NO_RUN),
    }
}

fn objective_name(o: Objective) -> &'static str {
    match o {
        Objective::MaxWork => "max work W",
        Objective::MaxWorkRatio => "max W / ideal",
        Objective::MinPeakG => "min peak g",
        Objective::MinPeakPressure => "min peak pressure",
        Objective::MinTimeAboveThreshold => "min time above threshold",
    }
}

const OBJECTIVES: [Objective; 5] = [
    Objective::MaxWork,
    Objective::MaxWorkRatio,
    Objective::MinPeakG,
    Objective::MinPeakPressure,
    Objective::MinTimeAboveThreshold,
];

/// A name that a path selector can carry (else the position is used).
fn selector(name: &str, index: usize) -> String {
    let plain = !name.is_empty()
        && name != "*"
        && name.parse::<usize>().is_err()
        && !name.contains(['.', '[', ']']);
    if plain {
        name.to_owned()
    } else {
        index.to_string()
    }
}

/// A parameter the sweep can vary in the current design.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Its path, e.g. `bags[main].vents[burst].area_m2`.
    pub path: String,
    /// The parameter-table entry of the first field it selects (label, unit, …).
    pub entry: &'static Entry,
    /// The first selected field's current value.
    pub value: f64,
}

impl Candidate {
    /// How the picker shows it: label, path, value and unit.
    pub fn text(&self) -> String {
        let info = self.entry.info();
        let unit = &info.unit;
        let sep = if unit.is_empty() { "" } else { " " };
        format!(
            "{} — {} = {}{sep}{unit}",
            info.label,
            self.path,
            fmt(self.value)
        )
    }
}

/// Every parameter path that selects a field of `design`, from the parameter table, with its
/// entry and current value.
pub fn candidates(design: &Design) -> Vec<Candidate> {
    let mut paths: Vec<String> = catalog::fields(Scope::Global)
        .into_iter()
        .map(str::to_owned)
        .collect();
    let many_bags = design.bags.len() > 1;
    let mut bag_sels: Vec<String> = Vec::new();
    if many_bags {
        bag_sels.push("*".into());
    }
    bag_sels.extend(
        design
            .bags
            .iter()
            .enumerate()
            .map(|(i, b)| selector(&b.name, i)),
    );
    let bag_fields = catalog::fields(Scope::Bag);
    let vent_fields = catalog::fields(Scope::Vent);
    for b in &bag_sels {
        for f in &bag_fields {
            paths.push(format!("bags[{b}].{f}"));
        }
    }
    // Vents: shared names across all bags first, then per bag.
    let mut vent_names: Vec<String> = Vec::new();
    for bag in &design.bags {
        for (j, v) in bag.vents.iter().enumerate() {
            let s = selector(v.name(), j);
            if !vent_names.contains(&s) {
                vent_names.push(s);
            }
        }
    }
    if many_bags {
        for v in &vent_names {
            for f in &vent_fields {
                paths.push(format!("bags[*].vents[{v}].{f}"));
            }
        }
    }
    for (i, bag) in design.bags.iter().enumerate() {
        let b = selector(&bag.name, i);
        for (j, v) in bag.vents.iter().enumerate() {
            let vs = selector(v.name(), j);
            for f in &vent_fields {
                paths.push(format!("bags[{b}].vents[{vs}].{f}"));
            }
        }
    }
    // A rigid-body design's bag mounts: all at once, then each by its bag.
    if let Some(l) = &design.landing {
        let mount_fields = catalog::fields(Scope::Mount);
        let mut sels: Vec<String> = Vec::new();
        if l.mounts.len() > 1 {
            sels.push("*".into());
        }
        sels.extend(
            l.mounts
                .iter()
                .enumerate()
                .map(|(i, m)| selector(&m.bag, i)),
        );
        for m in &sels {
            for f in &mount_fields {
                paths.push(format!("landing.mounts[{m}].{f}"));
            }
        }
        // Crew seats and airframe points, each by its name.
        for (list, scope, points) in [
            ("seats", Scope::Seat, &l.seats),
            ("points", Scope::Point, &l.points),
        ] {
            let fields = catalog::fields(scope);
            for (i, p) in points.iter().enumerate() {
                let sel = selector(&p.name, i);
                for f in &fields {
                    paths.push(format!("landing.{list}[{sel}].{f}"));
                }
            }
        }
    }
    let mut out: Vec<Candidate> = Vec::new();
    for path in paths {
        let Ok(parsed) = ParamPath::parse(&path) else {
            continue;
        };
        let n = parsed.values(design).len();
        // A wildcard that selects one field is the same as its plain path.
        if n == 0 || (path.contains("[*]") && n < 2) {
            continue;
        }
        if out.iter().any(|c| c.path == path) {
            continue;
        }
        let entry = parsed.entries(design).first().copied();
        if let (Some(entry), Some(value)) = (entry, get(design, &parsed, Split::Each)) {
            out.push(Candidate { path, entry, value });
        }
    }
    out
}

/// What a sweep file dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FileJob {
    LoadSpec,
    SaveSpec,
    ExportCsv,
}

impl FileJob {
    fn verb(self) -> &'static str {
        match self {
            FileJob::LoadSpec => "Load sweep spec from",
            FileJob::SaveSpec => "Save sweep spec to",
            FileJob::ExportCsv => "Export sweep CSV to",
        }
    }
}

/// Most rows the session keeps of the last sweep (the TL Stream Table 1 search has 2592, 0.9 MB
/// of RON); above it only the report and its best rows are kept, with a note on restoring.
pub const MAX_SAVED_ROWS: usize = 3000;

/// The sweep window's state.
pub struct SweepView {
    spec: SweepSpec,
    /// Text of each parameter's explicit list, parallel to `spec.parameters`.
    lists: Vec<String>,
    /// The spec's own base design (from its `design` field), and whether to use it.
    spec_base: Option<(String, Design)>,
    use_spec_base: bool,
    pick: usize,
    job: Option<SweepJob>,
    grid: Option<Grid>,
    rows: Vec<SweepRow>,
    report: Option<SweepReport>,
    /// Rows were not kept (grid larger than [`MAX_ROWS`]).
    best_only: bool,
    error: Option<String>,
    message: Option<String>,
    sort: Column,
    ascending: bool,
    valid_only: bool,
    order: Vec<usize>,
    order_dirty: bool,
    order_at: Option<Instant>,
    selected: Option<usize>,
    scatter_x: usize,
    scatter_y: Column,
    /// The file dialog under way: it sends the chosen path, and in the browser the picked
    /// spec's text.
    dialog: Option<(FileJob, Instant, Receiver<Chosen>)>,
    prompt: Option<(FileJob, String)>,
}

/// What a sweep file dialog sends: the chosen path, with the picked file's text in the
/// browser; `None` when cancelled.
type Chosen = Option<(PathBuf, Option<String>)>;

impl Default for SweepView {
    fn default() -> Self {
        Self {
            spec: SweepSpec {
                rtol: Some(1e-6),
                ..SweepSpec::default()
            },
            lists: Vec::new(),
            spec_base: None,
            use_spec_base: false,
            pick: 0,
            job: None,
            grid: None,
            rows: Vec::new(),
            report: None,
            best_only: false,
            error: None,
            message: None,
            sort: Column::Index,
            ascending: true,
            valid_only: false,
            order: Vec::new(),
            order_dirty: false,
            order_at: None,
            selected: None,
            scatter_x: 0,
            scatter_y: Column::Objective,
            dialog: None,
            prompt: None,
        }
    }
}

impl SweepView {
    /// The spec being edited.
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// Replaces the spec (e.g. loaded from a file); `base` is its own base design, if any.
    pub fn set_spec(&mut self, spec: SweepSpec, base: Option<(String, Design)>) {
        self.lists = spec
            .parameters
            .iter()
            .map(|p| match &p.values {
                Values::List(v) => list_text(v),
                Values::Range { .. } => String::new(),
            })
            .collect();
        self.use_spec_base = base.is_some();
        self.spec_base = base;
        self.spec = spec;
    }

    /// The window's spec and last results, for the session. A sweep still running is not
    /// kept (only its spec); rows beyond [`MAX_SAVED_ROWS`] are dropped for the best rows.
    pub fn saved(&self) -> SavedSweep {
        let results = match (&self.grid, &self.report, &self.job) {
            (Some(grid), Some(report), None) => {
                let keep_rows = !self.best_only && self.rows.len() <= MAX_SAVED_ROWS;
                Some(SavedResults {
                    base: grid.base().clone(),
                    spec: grid.spec().clone(),
                    rows: if keep_rows {
                        self.rows.clone()
                    } else {
                        Vec::new()
                    },
                    report: Some(report.clone()),
                    best_only: !keep_rows,
                })
            }
            _ => None,
        };
        SavedSweep {
            spec: self.spec.clone(),
            lists: self.lists.clone(),
            spec_base: self.spec_base.clone(),
            use_spec_base: self.use_spec_base,
            results,
        }
    }

    /// The window as the session left it. Results whose grid no longer builds (a format
    /// change) are dropped with a message; the spec stays.
    pub fn restored(saved: SavedSweep) -> Self {
        let mut view = Self::default();
        view.set_spec(saved.spec, saved.spec_base);
        view.use_spec_base = saved.use_spec_base && view.spec_base.is_some();
        if saved.lists.len() == view.lists.len() {
            view.lists = saved.lists;
        }
        if let Some(r) = saved.results {
            match Grid::new(&r.base, &r.spec) {
                Ok(grid) => {
                    view.grid = Some(grid);
                    view.rows = r.rows;
                    view.report = r.report;
                    view.best_only = r.best_only;
                    view.order_dirty = true;
                    view.message = Some(if r.best_only {
                        "Restored the last sweep's best rows from the previous session (all rows were too many to keep)".into()
                    } else {
                        "Restored the last sweep from the previous session".into()
                    });
                }
                Err(e) => {
                    view.message = Some(format!("The last sweep's results were not restored: {e}"));
                }
            }
        }
        view
    }

    /// Loads the built-in TL Stream Table 1 spec (2592 designs over `tl-stream.ron`).
    pub fn load_tl_stream(&mut self) {
        match io::parse::<SweepSpec>(TL_STREAM_SPEC, Format::Ron, Some("tl-stream-sweep.ron")) {
            Ok(spec) => {
                let base = spec
                    .design
                    .as_deref()
                    .and_then(airbag_core::document::presets::preset)
                    .and_then(Result::ok)
                    .map(|d| ("tl-stream.ron".to_owned(), d));
                self.set_spec(spec, base);
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Loads a spec file; its `design` path is read relative to the file.
    pub fn load_spec_path(&mut self, path: &Path) -> Result<(), String> {
        let text = io::read_text(path).map_err(|e| e.to_string())?;
        self.load_spec_text(path, &text)
    }

    /// Loads a spec from its `text` as the file `path` (its base design is looked up beside
    /// it, then among the presets; in the browser only among the presets).
    pub fn load_spec_text(&mut self, path: &Path, text: &str) -> Result<(), String> {
        let text = text.to_owned();
        let spec: SweepSpec = io::parse(
            &text,
            Format::from_path(path),
            Some(&path.display().to_string()),
        )
        .map_err(|e| e.to_string())?;
        let base = match &spec.design {
            Some(rel) => {
                let file = path.parent().unwrap_or(Path::new(".")).join(rel);
                match io::load_design(&file) {
                    Ok(d) => Some((rel.clone(), d)),
                    Err(_) => airbag_core::document::presets::preset(rel)
                        .and_then(Result::ok)
                        .map(|d| (rel.clone(), d)),
                }
            }
            None => None,
        };
        self.set_spec(spec, base);
        self.message = Some(format!("Loaded {}", path.display()));
        Ok(())
    }

    /// Saves the spec as RON (or JSON by extension), atomically.
    pub fn save_spec_path(&mut self, path: &Path) -> Result<(), String> {
        let text = io::to_string(&self.spec, Format::from_path(path));
        platform::save_bytes(path, text.into_bytes())?;
        self.message = Some(format!("Saved {}", path.display()));
        Ok(())
    }

    /// Writes every row (or, for a grid too large to keep, the best rows) as CSV.
    pub fn export_csv_path(&mut self, path: &Path) -> Result<(), String> {
        let text = self.csv();
        platform::save_bytes(path, text.into_bytes())?;
        self.message = Some(format!("Exported {}", path.display()));
        Ok(())
    }

    /// The rows as CSV, in grid order ([`sweep_csv`], as `airbag sweep --csv` writes it).
    pub fn csv(&self) -> String {
        let rows: Vec<&SweepRow> = if self.best_only {
            let mut b: Vec<&SweepRow> = self.report.iter().flat_map(|r| &r.best).collect();
            b.sort_by_key(|r| r.index);
            b
        } else {
            self.rows.iter().collect()
        };
        sweep_csv::to_csv(&self.paths(), rows)
    }

    /// True while a sweep runs.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// The rows received (grid order).
    pub fn rows(&self) -> &[SweepRow] {
        &self.rows
    }

    /// The report of the last finished sweep.
    pub fn report(&self) -> Option<&SweepReport> {
        self.report.as_ref()
    }

    fn paths(&self) -> Vec<String> {
        match &self.grid {
            Some(g) => g.spec().parameters.iter().map(|p| p.path.clone()).collect(),
            None => Vec::new(),
        }
    }

    /// Starts the spec over `design` (or the spec's own base design).
    pub fn start(&mut self, design: &Design, ctx: Option<egui::Context>) {
        self.job = None;
        self.error = None;
        self.message = None;
        if let Err(e) = self.apply_lists() {
            self.error = Some(e);
            return;
        }
        let base = match (&self.spec_base, self.use_spec_base) {
            (Some((_, d)), true) => d.clone(),
            _ => design.clone(),
        };
        let grid = match Grid::new(&base, &self.spec) {
            Ok(g) => g,
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        };
        let total = grid.len();
        match SweepJob::start(&base, &self.spec, total, ctx) {
            Ok(job) => {
                self.best_only = !sweep_worker::keeps_rows(total);
                self.job = Some(job);
                self.grid = Some(grid);
                self.rows.clear();
                self.report = None;
                self.selected = None;
                self.order.clear();
                self.order_dirty = true;
                self.scatter_x = self.scatter_x.min(self.spec.parameters.len() - 1);
                if let Column::Param(k) = self.sort
                    && k >= self.spec.parameters.len()
                {
                    self.sort = Column::Index;
                }
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// Asks the running sweep to stop.
    pub fn cancel(&mut self) {
        if let Some(job) = &self.job {
            job.cancel();
        }
    }

    /// Parses the explicit lists typed into the spec.
    fn apply_lists(&mut self) -> Result<(), String> {
        self.lists.resize(self.spec.parameters.len(), String::new());
        for (k, p) in self.spec.parameters.iter_mut().enumerate() {
            if let Values::List(v) = &mut p.values {
                let parsed: Result<Vec<f64>, _> = self.lists[k]
                    .split([',', ' ', ';'])
                    .filter(|s| !s.trim().is_empty())
                    .map(|s| s.trim().parse::<f64>())
                    .collect();
                *v = parsed.map_err(|e| format!("{}: the list: {e}", p.path))?;
            }
        }
        Ok(())
    }

    /// Takes in the worker's rows; call once a frame.
    pub fn poll(&mut self) {
        let Some(job) = &mut self.job else { return };
        let polled = job.poll();
        if !polled.parts.is_empty() {
            self.rows.extend(polled.parts.into_iter().flatten());
            self.order_dirty = true;
        }
        if let Some(done) = polled.done {
            match done {
                Ok(report) => {
                    self.message = Some(if report.cancelled {
                        format!(
                            "Cancelled after {} of {} designs",
                            report.evaluated, report.total
                        )
                    } else {
                        format!("Done: {} designs", report.evaluated)
                    });
                    self.report = Some(report);
                }
                Err(e) => self.error = Some(e.to_string()),
            }
            self.job = None;
            self.order_dirty = true;
            self.order_at = None;
        }
    }

    /// The rows shown, as indices into `rows`, sorted and filtered.
    fn refresh_order(&mut self) {
        if !self.order_dirty {
            return;
        }
        // While rows stream in, re-sort a few times a second at most.
        if self.job.is_some()
            && self
                .order_at
                .is_some_and(|t| t.elapsed() < Duration::from_millis(250))
        {
            return;
        }
        let source: &[SweepRow] = self.source();
        let mut order: Vec<usize> = (0..source.len())
            .filter(|&i| !self.valid_only || source[i].is_valid())
            .collect();
        let col = self.sort;
        if col != Column::Index || !self.ascending {
            let keys: Vec<f64> = source.iter().map(|r| col.value(r)).collect();
            let asc = self.ascending;
            order.sort_by(|&a, &b| {
                let (ka, kb) = (keys[a], keys[b]);
                // Rows without the number go last either way.
                match (ka.is_nan(), kb.is_nan()) {
                    (true, false) => std::cmp::Ordering::Greater,
                    (false, true) => std::cmp::Ordering::Less,
                    _ => {
                        let o = ka.total_cmp(&kb);
                        if asc { o } else { o.reverse() }
                    }
                }
                .then(source[a].index.cmp(&source[b].index))
            });
        }
        self.order = order;
        self.order_dirty = false;
        self.order_at = Some(Instant::now());
    }

    /// The rows the table shows: all of them, or the report's best for a huge grid.
    fn source(&self) -> &[SweepRow] {
        if self.best_only {
            self.report.as_ref().map_or(&[], |r| r.best.as_slice())
        } else {
            &self.rows
        }
    }

    fn row_design(&self, row: &SweepRow) -> Option<Design> {
        self.grid.as_ref().map(|g| g.design(&row.values))
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn start_dialog(&mut self, job: FileJob, ctx: &egui::Context) {
        if self.dialog.is_some() {
            return;
        }
        let (tx, rx) = channel();
        let ctx = ctx.clone();
        let spawned = std::thread::Builder::new()
            .name("sweep-file-dialog".into())
            .spawn(move || {
                let dialog = match job {
                    FileJob::LoadSpec | FileJob::SaveSpec => rfd::FileDialog::new()
                        .add_filter("Sweep spec (RON)", &["ron"])
                        .set_file_name("sweep.ron"),
                    FileJob::ExportCsv => rfd::FileDialog::new()
                        .add_filter("CSV", &["csv"])
                        .set_file_name("sweep.csv"),
                }
                .set_title(job.verb());
                let path = match job {
                    FileJob::LoadSpec => dialog.pick_file(),
                    _ => dialog.save_file(),
                };
                let _ = tx.send(path.map(|p| (p, None)));
                ctx.request_repaint();
            });
        if spawned.is_ok() {
            self.dialog = Some((job, Instant::now(), rx));
        }
    }

    /// In the browser: Load spec shows `rfd`'s picker and reads the file; saving and
    /// exporting download at once.
    #[cfg(target_arch = "wasm32")]
    fn start_dialog(&mut self, job: FileJob, ctx: &egui::Context) {
        if self.dialog.is_some() {
            return;
        }
        let (tx, rx) = channel();
        match job {
            FileJob::LoadSpec => {
                let ctx = ctx.clone();
                platform::spawn(async move {
                    let picked = rfd::AsyncFileDialog::new()
                        .add_filter("Sweep spec (RON)", &["ron"])
                        .set_title(job.verb())
                        .pick_file()
                        .await;
                    let picked = match picked {
                        Some(file) => {
                            let bytes = file.read().await;
                            Some((
                                PathBuf::from(file.file_name()),
                                Some(String::from_utf8_lossy(&bytes).into_owned()),
                            ))
                        }
                        None => None,
                    };
                    let _ = tx.send(picked);
                    ctx.request_repaint();
                });
            }
            FileJob::SaveSpec => {
                let _ = tx.send(Some((PathBuf::from("sweep.ron"), None)));
            }
            FileJob::ExportCsv => {
                let _ = tx.send(Some((PathBuf::from("sweep.csv"), None)));
            }
        }
        self.dialog = Some((job, Instant::now(), rx));
    }

    fn poll_dialog(&mut self) {
        let Some((job, started, rx)) = &self.dialog else {
            return;
        };
        let (job, started) = (*job, *started);
        let got = match rx.try_recv() {
            Ok(p) => p,
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => None,
        };
        self.dialog = None;
        match got {
            Some((path, Some(text))) => {
                if let Err(e) = self.load_spec_text(&path, &text) {
                    self.error = Some(e);
                }
            }
            Some((path, None)) => self.use_path(job, &path),
            None if started.elapsed() < Duration::from_millis(250) && !platform::WEB => {
                // No portal answered: ask for a typed path.
                self.prompt = Some((job, String::new()));
            }
            None => {}
        }
    }

    fn use_path(&mut self, job: FileJob, path: &Path) {
        let r = match job {
            FileJob::LoadSpec => self.load_spec_path(path),
            FileJob::SaveSpec => self.save_spec_path(path),
            FileJob::ExportCsv => self.export_csv_path(path),
        };
        if let Err(e) = r {
            self.error = Some(e);
        }
    }

    fn spec_ui(&mut self, ui: &mut Ui, design: &Design) {
        ui.horizontal_wrapped(|ui| {
            if ui.button("Load sweep spec…").clicked() {
                self.start_dialog(FileJob::LoadSpec, ui.ctx());
            }
            if ui.button("Save sweep spec…").clicked() {
                let _ = self.apply_lists();
                self.start_dialog(FileJob::SaveSpec, ui.ctx());
            }
            if ui.button("TL Stream Table 1 (2592)").clicked() {
                self.load_tl_stream();
            }
            if ui.button("New from current design").clicked() {
                self.set_spec(
                    SweepSpec {
                        rtol: Some(1e-6),
                        ..SweepSpec::default()
                    },
                    None,
                );
            }
        });
        if let Some((job, text)) = &mut self.prompt {
            let mut done = None;
            ui.horizontal(|ui| {
                ui.label(format!("{} (no file dialog answered):", job.verb()));
                ui.add(egui::TextEdit::singleline(text).desired_width(360.0))
                    .accessible_name("Sweep file path");
                if ui.button("OK").clicked() && !text.trim().is_empty() {
                    done = Some(Some((*job, PathBuf::from(text.trim()))));
                }
                if ui.button("Cancel").clicked() {
                    done = Some(None);
                }
            });
            if let Some(d) = done {
                self.prompt = None;
                if let Some((job, path)) = d {
                    self.use_path(job, &path);
                }
            }
        }
        if let Some((name, _)) = &self.spec_base {
            ui.checkbox(
                &mut self.use_spec_base,
                format!("Sweep the spec's base design ({name}) instead of the current design"),
            );
        }
        let base = match (&self.spec_base, self.use_spec_base) {
            (Some((_, d)), true) => d,
            _ => design,
        };
        let cands = candidates(base);
        ui.horizontal(|ui| {
            ui.label("Add parameter:");
            self.pick = self.pick.min(cands.len().saturating_sub(1));
            let shown = cands.get(self.pick).map_or(String::new(), Candidate::text);
            egui::ComboBox::from_id_salt("sweep_pick")
                .width(420.0)
                .selected_text(shown)
                .show_ui(ui, |ui| {
                    for (i, c) in cands.iter().enumerate() {
                        ui.selectable_value(&mut self.pick, i, c.text())
                            .on_hover_text(&c.entry.info().tooltip);
                    }
                })
                .response
                .accessible_name("Parameter to add");
            if ui.button("➕ Add").clicked()
                && let Some(Candidate { path, value, .. }) = cands.get(self.pick)
            {
                let v = *value;
                let (lower, upper) = if v == 0.0 {
                    (0.0, 1.0)
                } else {
                    (v * 0.5, v * 1.5)
                };
                self.spec.parameters.push(SweepParameter {
                    path: path.clone(),
                    values: Values::Range {
                        lower,
                        upper,
                        points: 5,
                    },
                    split: Split::Each,
                });
                self.lists.push(String::new());
            }
        });
        self.lists.resize(self.spec.parameters.len(), String::new());
        let mut remove = None;
        egui::Grid::new("sweep_params")
            .num_columns(6)
            .striped(true)
            .show(ui, |ui| {
                ui.strong("parameter");
                ui.strong("current");
                ui.strong("values");
                ui.strong("");
                ui.strong("split");
                ui.strong("");
                ui.end_row();
                for (k, p) in self.spec.parameters.iter_mut().enumerate() {
                    ui.label(&p.path);
                    let current = ParamPath::parse(&p.path)
                        .ok()
                        .and_then(|pp| get(base, &pp, p.split));
                    ui.label(current.map_or("—".into(), fmt));
                    let is_list = matches!(p.values, Values::List(_));
                    let mut list = is_list;
                    egui::ComboBox::from_id_salt(("sweep_mode", k))
                        .selected_text(if is_list { "list" } else { "range" })
                        .show_ui(ui, |ui| {
                            ui.selectable_value(&mut list, false, "range");
                            ui.selectable_value(&mut list, true, "list");
                        })
                        .response
                        .accessible_name(format!("{}: values", p.path));
                    if list != is_list {
                        let vals = p.values.expand();
                        if list {
                            self.lists[k] = list_text(&vals);
                            p.values = Values::List(vals);
                        } else {
                            let (lo, hi) = p.values.bounds();
                            p.values = Values::Range {
                                lower: if lo.is_finite() { lo } else { 0.0 },
                                upper: if hi.is_finite() { hi } else { 1.0 },
                                points: vals.len().max(2),
                            };
                        }
                    }
                    match &mut p.values {
                        Values::Range {
                            lower,
                            upper,
                            points,
                        } => {
                            ui.horizontal(|ui| {
                                ui.add(exact(lower))
                                    .accessible_name(format!("{}: lower", p.path));
                                ui.label("to");
                                ui.add(exact(upper))
                                    .accessible_name(format!("{}: upper", p.path));
                                ui.label("points");
                                ui.add(egui::DragValue::new(points).range(1..=10_000))
                                    .accessible_name(format!("{}: points", p.path));
                            });
                        }
                        Values::List(_) => {
                            ui.add(
                                egui::TextEdit::singleline(&mut self.lists[k]).desired_width(260.0),
                            )
                            .accessible_name(format!("{}: list", p.path));
                        }
                    }
                    egui::ComboBox::from_id_salt(("sweep_split", k))
                        .selected_text(match p.split {
                            Split::Each => "each",
                            Split::Proportional => "proportional",
                        })
                        .show_ui(ui, |ui| {
                            ui.selectable_value(&mut p.split, Split::Each, "each")
                                .on_hover_text("every selected field gets the value");
                            ui.selectable_value(&mut p.split, Split::Proportional, "proportional")
                                .on_hover_text("the value is a total shared in proportion");
                        })
                        .response
                        .accessible_name(format!("{}: split", p.path));
                    if ui.small_button("🗑").on_hover_text("Remove").clicked() {
                        remove = Some(k);
                    }
                    ui.end_row();
                }
            });
        if let Some(k) = remove {
            self.spec.parameters.remove(k);
            self.lists.remove(k);
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("Objective:");
            egui::ComboBox::from_id_salt("sweep_objective")
                .selected_text(objective_name(self.spec.objective))
                .show_ui(ui, |ui| {
                    for o in OBJECTIVES {
                        ui.selectable_value(&mut self.spec.objective, o, objective_name(o));
                    }
                })
                .response
                .accessible_name("Objective");
            ui.checkbox(&mut self.spec.oscillation_filter, "Oscillation filter")
                .on_hover_text("Drop designs whose lid closes and reopens during the stroke");
            let mut rtol = self.spec.rtol.unwrap_or(design.solver.rtol);
            let mut own = self.spec.rtol.is_some();
            ui.checkbox(&mut own, "rtol");
            if own {
                ui.add(
                    egui::DragValue::new(&mut rtol)
                        .speed(0.0)
                        .range(1e-12..=1e-1)
                        .custom_formatter(|v, _| format!("{v:e}")),
                )
                .accessible_name("Sweep rtol");
            }
            self.spec.rtol = own.then_some(rtol);
            ui.label("keep best");
            ui.add(egui::DragValue::new(&mut self.spec.keep_best).range(1..=100_000))
                .accessible_name("Keep best");
        });
        criteria_override_ui(ui, &mut self.spec, base);
    }

    fn grid_points(&self) -> Option<usize> {
        self.spec
            .parameters
            .iter()
            .try_fold(1usize, |acc, p| acc.checked_mul(p.values.len()))
            .map(|n| {
                if self.spec.parameters.is_empty() {
                    0
                } else {
                    n
                }
            })
    }

    fn run_ui(&mut self, ui: &mut Ui, design: &Design) {
        ui.horizontal(|ui| {
            let points = self.grid_points();
            match &self.job {
                Some(job) => {
                    if job_row(ui, job) {
                        job.cancel();
                    }
                }
                None => {
                    let can = points.is_some_and(|n| n > 0);
                    if ui
                        .add_enabled(can, egui::Button::new("▶ Run sweep"))
                        .clicked()
                    {
                        self.start(design, Some(ui.ctx().clone()));
                    }
                    match points {
                        Some(n) if n > MAX_ROWS => ui.label(format!(
                            "{n} grid points (more than {MAX_ROWS}: only the best {} rows are kept)",
                            self.spec.keep_best
                        )),
                        Some(0) if self.spec.parameters.is_empty() => {
                            ui.label("Add a parameter to sweep")
                        }
                        Some(n) => ui.label(format!("{n} grid points")),
                        None => ui.label("too many grid points"),
                    };
                }
            }
        });
        if let Some(e) = &self.error {
            ui.colored_label(ERROR_COLOR, format!("⚠ {e}"));
        }
        if let Some(m) = &self.message {
            ui.label(m);
        }
    }

    fn results_ui(&mut self, ui: &mut Ui, commands: &mut Vec<Command>) {
        let paths = self.paths();
        if self.grid.is_none() {
            ui.label("No sweep run yet.");
            return;
        }
        let evaluated = self
            .rows
            .len()
            .max(self.report.as_ref().map_or(0, |r| r.evaluated));
        let valid = match &self.report {
            Some(r) => r.valid,
            None => self.rows.iter().filter(|r| r.is_valid()).count(),
        };
        let invalid = self
            .rows
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Invalid(_)))
            .count();
        let failed = self
            .rows
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Failed(_)))
            .count();
        ui.horizontal_wrapped(|ui| {
            ui.label(format!(
                "Valid: {valid} of {evaluated} evaluated ({invalid} invalid designs, {failed} failed runs)"
            ));
            if self.best_only {
                ui.label(RichText::new("(grid too large: only the best valid rows are kept)").weak());
            }
        });
        ui.horizontal(|ui| {
            if ui.checkbox(&mut self.valid_only, "Valid only").changed() {
                self.order_dirty = true;
                self.order_at = None;
            }
            if ui.button("Export CSV…").clicked() {
                self.start_dialog(FileJob::ExportCsv, ui.ctx());
            }
            let selected = self
                .selected
                .and_then(|i| self.source().iter().find(|r| r.index == i));
            if let Some(row) = selected
                && ui.button("📌 Pin selected").clicked()
                && let Some(d) = self.row_design(row)
            {
                commands.push(Command::PinDesign(
                    Box::new(d),
                    format!("sweep #{}", row.index),
                ));
            }
        });
        self.refresh_order();
        ui.label(format!(
            "Rows: {} shown of {}",
            self.order.len(),
            self.source().len()
        ));
        let mut columns = vec![Column::Index];
        columns.extend((0..paths.len()).map(Column::Param));
        columns.extend(metric_columns());
        columns.push(Column::Status);
        let width = 100.0;
        let mut clicked_row = None;
        {
            egui::ScrollArea::horizontal()
                .id_salt("sweep_table_h")
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        for c in &columns {
                            let mark = if *c == self.sort {
                                if self.ascending { " ⏶" } else { " ⏷" }
                            } else {
                                ""
                            };
                            let full = c.title(&paths);
                            // Fit the column: the full path is in the tooltip.
                            let title = if full.chars().count() > 13 {
                                let head: String = full.chars().take(12).collect();
                                format!("{head}…{mark}")
                            } else {
                                format!("{full}{mark}")
                            };
                            let r = ui
                                .add_sized([width, 18.0], egui::Button::new(title).small())
                                .on_hover_text(c.tooltip(&paths));
                            if r.clicked() {
                                if self.sort == *c {
                                    self.ascending = !self.ascending;
                                } else {
                                    self.sort = *c;
                                    self.ascending = !matches!(c, Column::Objective);
                                }
                                self.order_dirty = true;
                                self.order_at = None;
                            }
                        }
                    });
                    let row_h = 18.0;
                    let source = self.source();
                    egui::ScrollArea::vertical()
                        .id_salt("sweep_table_v")
                        .max_height(360.0)
                        .show_rows(ui, row_h, self.order.len(), |ui, range| {
                            for &i in &self.order[range] {
                                let Some(row) = source.get(i) else { continue };
                                ui.horizontal(|ui| {
                                    let sel = self.selected == Some(row.index);
                                    let r = ui.add_sized(
                                        [width, row_h],
                                        egui::Button::selectable(sel, format!("#{}", row.index)),
                                    );
                                    if r.on_hover_text("Load this design into the editor")
                                        .clicked()
                                    {
                                        clicked_row = Some(row.index);
                                    }
                                    for c in &columns[1..] {
                                        match c {
                                            Column::Status => {
                                                let (t, color) = status_text(row);
                                                ui.add_sized(
                                                    [width * 2.0, row_h],
                                                    egui::Label::new(RichText::new(t).color(color))
                                                        .truncate(),
                                                );
                                            }
                                            _ => {
                                                let v = c.value(row);
                                                let t = if v.is_nan() {
                                                    "—".to_owned()
                                                } else {
                                                    fmt(v)
                                                };
                                                ui.add_sized([width, row_h], egui::Label::new(t));
                                            }
                                        }
                                    }
                                });
                            }
                        });
                });
            ui.separator();
            self.scatter_ui(ui, &paths, &mut clicked_row);
        }
        if let Some(index) = clicked_row {
            self.selected = Some(index);
            if let Some(row) = self.source().iter().find(|r| r.index == index)
                && let Some(d) = self.row_design(row)
            {
                commands.push(Command::EditDesign(Box::new(d)));
            }
        }
    }

    fn scatter_ui(&mut self, ui: &mut Ui, paths: &[String], clicked: &mut Option<usize>) {
        if paths.is_empty() {
            return;
        }
        self.scatter_x = self.scatter_x.min(paths.len() - 1);
        ui.horizontal_wrapped(|ui| {
            egui::ComboBox::from_id_salt("sweep_scatter_y")
                .selected_text(self.scatter_y.title(paths))
                .show_ui(ui, |ui| {
                    for c in metric_columns() {
                        ui.selectable_value(&mut self.scatter_y, c, c.title(paths));
                    }
                })
                .response
                .accessible_name("Scatter y");
            ui.label("against");
            egui::ComboBox::from_id_salt("sweep_scatter_x")
                .selected_text(short_path(&paths[self.scatter_x]))
                .show_ui(ui, |ui| {
                    for (k, p) in paths.iter().enumerate() {
                        ui.selectable_value(&mut self.scatter_x, k, p);
                    }
                })
                .response
                .accessible_name("Scatter x");
        });
        let (xc, yc) = (Column::Param(self.scatter_x), self.scatter_y);
        let source = self.source();
        let mut valid = Vec::new();
        let mut other = Vec::new();
        let mut all = Vec::new();
        for r in source {
            let (x, y) = (xc.value(r), yc.value(r));
            if x.is_finite() && y.is_finite() {
                if r.is_valid() {
                    valid.push([x, y]);
                } else {
                    other.push([x, y]);
                }
                all.push((r.index, PlotPoint::new(x, y)));
            }
        }
        let selected = self
            .selected
            .and_then(|i| source.iter().find(|r| r.index == i))
            .map(|r| [xc.value(r), yc.value(r)]);
        let response = Plot::new("sweep_scatter")
            .height(320.0)
            .x_axis_label(short_path(&paths[self.scatter_x]))
            .y_axis_label(yc.title(paths))
            .legend(egui_plot::Legend::default())
            .show(ui, |p| {
                p.points(
                    Points::new("not valid", PlotPoints::new(other))
                        .color(NOT_VALID)
                        .radius(2.0),
                );
                p.points(
                    Points::new("valid", PlotPoints::new(valid))
                        .color(VALID)
                        .radius(2.5),
                );
                if let Some(s) = selected {
                    p.points(
                        Points::new("selected", PlotPoints::new(vec![s]))
                            .color(Color32::WHITE)
                            .radius(5.0),
                    );
                }
            });
        if let Some(i) = clicked_point(&response, &all) {
            *clicked = Some(i);
        }
    }
}

/// A number field showing the value exactly (shortest round-trip form).
fn exact(v: &mut f64) -> egui::DragValue<'_> {
    let speed = (v.abs() * 0.005).max(1e-9);
    egui::DragValue::new(v)
        .speed(speed)
        .custom_formatter(|x, _| format!("{x}"))
        .custom_parser(|t| t.trim().parse().ok())
}

fn list_text(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The spec's criteria override: off, the base design's criteria judge the grid; on, these
/// rows of the parameter table (starting from the design's values).
fn criteria_override_ui(ui: &mut Ui, spec: &mut SweepSpec, base: &Design) {
    let mut own = spec.criteria.is_some();
    ui.checkbox(&mut own, "Override the design's criteria")
        .on_hover_text("Judge every grid point by these criteria instead of the base design's (the spec's `criteria`).");
    match (own, spec.criteria.is_some()) {
        (true, false) => spec.criteria = Some(base.criteria.clone()),
        (false, true) => spec.criteria = None,
        _ => {}
    }
    let Some(criteria) = &mut spec.criteria else {
        return;
    };
    egui::Grid::new("sweep_criteria")
        .num_columns(3)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            // The landing limits only judge rigid-body designs.
            for e in catalog::of_scope(Scope::Global, "criteria.")
                .filter(|e| base.landing.is_some() || !e.landing_only())
            {
                if let Some(slot) = e.criteria_slot(criteria) {
                    let name = format!("Sweep criteria: {}", e.info().name);
                    entry_row(ui, e, e.field, name, slot, None);
                }
            }
        });
}

/// A number in the table: four significant digits.
fn fmt(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

impl ToolWindow for SweepView {
    /// The row actions' app commands.
    type Command = Vec<Command>;
    const TOOL: Tool = Tool::Sweep;

    fn name(&self) -> &'static str {
        "Sweep"
    }

    fn default_size(&self) -> egui::Vec2 {
        egui::vec2(980.0, 760.0)
    }

    fn background(&mut self, ctx: &egui::Context) {
        self.poll();
        self.poll_dialog();
        if self.job.is_some() {
            ctx.request_repaint_after(Duration::from_millis(100));
        }
    }

    fn ui(&mut self, ui: &mut Ui, input: &ToolInput<'_>) -> Vec<Command> {
        let mut commands = Vec::new();
        self.spec_ui(ui, input.design);
        ui.separator();
        self.run_ui(ui, input.design);
        ui.separator();
        self.results_ui(ui, &mut commands);
        commands
    }

    fn commands(commands: Vec<Command>) -> Vec<Command> {
        commands
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_cover_globals_bags_and_vents_of_the_design() {
        let d = airbag_core::document::presets::default_design();
        let c = candidates(&d);
        let mass = c.iter().find(|c| c.path == "payload.mass_kg").unwrap();
        assert_eq!(mass.value, 600.0);
        assert_eq!(mass.text(), "Mass — payload.mass_kg = 600.0 kg");
        // Globals the old lists missed are there, from the table.
        assert!(c.iter().any(|c| c.path == "solver.max_steps"));
        assert!(c.iter().any(|c| c.path == "environment.ambient.altitude_m"));
        // Every bag and vent of the design, with the label of its variant.
        for (i, bag) in d.bags.iter().enumerate() {
            let radius = format!("bags[{}].shape.radius_m", bag.name);
            let r = c.iter().find(|c| c.path == radius);
            assert_eq!(
                r.map(|c| c.entry.info().label.as_str()),
                Some("Radius R = h0"),
                "bag {i}"
            );
            for v in &bag.vents {
                let prefix = format!("bags[{}].vents[{}].", bag.name, v.name());
                assert!(c.iter().any(|c| c.path.starts_with(&prefix)), "{prefix}");
            }
        }
        let lid = c
            .iter()
            .find(|c| c.path == "bags[*].vents[lid].min_pressure_pa")
            .unwrap();
        let info = lid.entry.info();
        assert_eq!(
            (info.label.as_str(), info.unit.as_str()),
            ("Shut at p_A-min", "Pa")
        );
        for c in &c {
            let parsed = ParamPath::parse(&c.path).unwrap();
            assert!(!parsed.values(&d).is_empty(), "{}", c.path);
            assert!(c.text().contains(&c.path), "{}", c.text());
        }
        assert_eq!(
            short_path("bags[*].vents[lid].open_pressure_pa"),
            "lid.open_pressure_pa"
        );
        assert_eq!(short_path("payload.mass_kg"), "payload.mass_kg");
    }
}
