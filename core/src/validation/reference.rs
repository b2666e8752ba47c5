//! Reference cases: published (or closed-form) results the model is checked against, and the
//! validation report that runs them.
//!
//! Each case is a RON file in the repository's `reference/` folder: the design (a built-in
//! preset by name, or inline), the source it comes from, and the expected quantities, each
//! with its published value (a number, a range, or `ClosedForm` for the analytic case) and its
//! tolerance. A case whose disagreement is understood and documented carries
//! `known_discrepancy`: it is reported, and does not fail the report.
//!
//! ```ron
//! (
//!     name: "Drop-test rig, fixed vent, 4.85 m/s",
//!     source: "Hájek, Grim & Popela (2023), section 2.3 and Fig. 7b",
//!     design: Preset("drop-rig-fixed-vent.ron"),
//!     expected: [
//!         (key: "peak_g", published: Value(12.5), tolerance: Relative(0.05), source: "section 2.3"),
//!     ],
//! )
//! ```
//!
//! The files are compiled in ([`BUILTIN`]) so the report runs anywhere; [`load_dir`] reads a
//! folder of cases at run time, and the integration test checks that the two agree.

use crate::document::design::Design;
use crate::document::io::{Format, ParseError, parse};
use crate::document::presets::preset;
use crate::physics::shape::Shape;
use crate::run::outputs;
use crate::run::results::{EndReason, Summary};
use crate::run::simulation::simulate;
use crate::validation::problems::sealed_box_stroke;
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// `(file name, RON text)` of every case in the repository's `reference/` folder.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "analytic-sealed-box.ron",
        include_str!("../../../reference/analytic-sealed-box.ron"),
    ),
    (
        "lee-1991-box.ron",
        include_str!("../../../reference/lee-1991-box.ron"),
    ),
    (
        "drop-rig-fixed-vent.ron",
        include_str!("../../../reference/drop-rig-fixed-vent.ron"),
    ),
    (
        "drop-rig-variable-vent.ron",
        include_str!("../../../reference/drop-rig-variable-vent.ron"),
    ),
    (
        "drop-rig-dynamic-lid.ron",
        include_str!("../../../reference/drop-rig-dynamic-lid.ron"),
    ),
    (
        "tl-stream-2524.ron",
        include_str!("../../../reference/tl-stream-2524.ron"),
    ),
    (
        "tl-stream-2104.ron",
        include_str!("../../../reference/tl-stream-2104.ron"),
    ),
    (
        "tl-stream-2581.ron",
        include_str!("../../../reference/tl-stream-2581.ron"),
    ),
    (
        "tl-stream-2509.ron",
        include_str!("../../../reference/tl-stream-2509.ron"),
    ),
    (
        "tl-stream-2509-dynamic-lid.ron",
        include_str!("../../../reference/tl-stream-2509-dynamic-lid.ron"),
    ),
];

/// Where a case's design comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum CaseDesign {
    /// A built-in preset by file name, e.g. `"lee-1991-box.ron"`.
    Preset(String),
    /// The design written out in the case file.
    Inline(Box<Design>),
}

/// A published value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Published {
    /// One number.
    Value(f64),
    /// A range `(low, high)`, e.g. several published models or a value read off a plot.
    Range(f64, f64),
    /// The closed-form value of the analytic sealed box ([`closed_form`]).
    ClosedForm,
}

/// How far a computed value may be from the published one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Tolerance {
    /// In the quantity's unit.
    Absolute(f64),
    /// A fraction of the published value's magnitude (0.02 is 2 %).
    Relative(f64),
}

impl Tolerance {
    /// The allowed deviation (in the quantity's unit) around a published value `v`.
    pub fn allowed(self, v: f64) -> f64 {
        match self {
            Tolerance::Absolute(a) => a,
            Tolerance::Relative(r) => r * v.abs(),
        }
    }

    /// For people: `±0.02 m` or `±2 %`.
    pub fn describe(self, unit: &str) -> String {
        match self {
            Tolerance::Absolute(a) => format!("±{} {unit}", fmt_num(a)),
            Tolerance::Relative(r) => format!("±{} %", fmt_num(100.0 * r)),
        }
    }
}

/// One expected quantity of a case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expected {
    /// The quantity: a key of the output table ([`crate::run::outputs`]) that the run's
    /// summary holds (`peak_g`, `end_height_m`, `bags[0].peak_pressure_pa`, ...).
    pub key: String,
    /// The published value.
    pub published: Published,
    /// The tolerance.
    pub tolerance: Tolerance,
    /// Where in the source the value is (table, figure, section) and why this tolerance.
    #[serde(default)]
    pub source: String,
}

/// A reference case, as written in a `reference/*.ron` file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceCase {
    /// Short name.
    pub name: String,
    /// The citation: report, table, figure.
    pub source: String,
    /// What the case checks and what was chosen where the source is incomplete.
    #[serde(default)]
    pub notes: String,
    /// The design.
    pub design: CaseDesign,
    /// Why the model is known to disagree, when it is; such a case is reported but does not
    /// fail the report.
    #[serde(default)]
    pub known_discrepancy: Option<String>,
    /// Where the agreement and the differences are explained, in one line for people (the
    /// workbench shows it under the published values), e.g. `docs/validation.md, 'Validation box'`.
    #[serde(default)]
    pub discussion: String,
    /// The expected quantities.
    pub expected: Vec<Expected>,
}

/// Why a case could not be loaded or run.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ReferenceError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file or folder.
        path: String,
        /// The cause.
        message: String,
    },
    /// The file is not a valid case.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// A key is not an output of the summary (`airbag outputs` lists them).
    #[error("{case}: unknown key `{key}`: {reason}")]
    UnknownKey {
        /// The case file.
        case: String,
        /// The key.
        key: String,
        /// Why.
        reason: String,
    },
    /// A number in the case is not finite, a tolerance is negative, or a range is inverted.
    #[error("{case}: `{key}`: {reason}")]
    BadValue {
        /// The case file.
        case: String,
        /// The key.
        key: String,
        /// What is wrong.
        reason: String,
    },
    /// The preset named is not built in.
    #[error("{case}: no built-in preset `{name}`")]
    UnknownPreset {
        /// The case file.
        case: String,
        /// The preset name.
        name: String,
    },
}

impl ReferenceCase {
    /// Parses and checks a case from RON text; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<Self, ReferenceError> {
        let case: ReferenceCase = parse(text, Format::Ron, Some(file))?;
        for e in &case.expected {
            let bad = |reason: &str| ReferenceError::BadValue {
                case: file.to_owned(),
                key: e.key.clone(),
                reason: reason.to_owned(),
            };
            if let Err(reason) = summary_output(&e.key) {
                return Err(ReferenceError::UnknownKey {
                    case: file.to_owned(),
                    key: e.key.clone(),
                    reason,
                });
            }
            match e.published {
                Published::Value(v) if !v.is_finite() => return Err(bad("not a finite number")),
                Published::Range(lo, hi) if !(lo.is_finite() && hi.is_finite() && lo <= hi) => {
                    return Err(bad("the range must be two finite numbers, low first"));
                }
                _ => {}
            }
            let t = match e.tolerance {
                Tolerance::Absolute(t) | Tolerance::Relative(t) => t,
            };
            if !(t.is_finite() && t >= 0.0) {
                return Err(bad("the tolerance must be a finite number ≥ 0"));
            }
        }
        if let CaseDesign::Preset(name) = &case.design
            && preset(name).is_none()
        {
            return Err(ReferenceError::UnknownPreset {
                case: file.to_owned(),
                name: name.clone(),
            });
        }
        Ok(case)
    }

    /// The design to run.
    pub fn resolve_design(&self) -> Result<Design, String> {
        match &self.design {
            CaseDesign::Inline(d) => Ok(d.as_ref().clone()),
            CaseDesign::Preset(name) => match preset(name) {
                Some(Ok(d)) => Ok(d),
                Some(Err(e)) => Err(e.to_string()),
                None => Err(format!("no built-in preset `{name}`")),
            },
        }
    }
}

/// The output a case's key names, when the run's summary holds it (not one computed from the
/// trace); `Err` says why not.
fn summary_output(key: &str) -> Result<outputs::Query, String> {
    let q = outputs::parse(key).map_err(|e| e.reason)?;
    if q.output.needs_trace() {
        return Err("it is computed from the trace; a case compares the summary".into());
    }
    Ok(q)
}

/// The closed-form value of `key` for a sealed box (one `Box` bag, no vents), whose stroke is
/// adiabatic (`p·V^γ` constant, `V = B·h`):
/// - `end_height_m`: `h*` of [`sealed_box_stroke`] (energy balance);
/// - `stroke_m`: `h0 − h*`;
/// - `end_velocity_mps`: 0 (the stroke ends when the payload stops);
/// - `peak_pressure_pa`: `p0·(h0/h*)^γ − p_atm`, gauge at the stop;
/// - `peak_g`: `(p(h*) − p_atm)·B/(m·g) − 1`, the deceleration at the stop, where the force
///   `(p − p_atm)·B` is largest;
/// - `work_j`: `½·m·v1² + m·g·(h0 − h*)`, the payload's energy lost by the stop.
///
/// Times have no closed form. `Err` says why there is no value.
pub fn closed_form(d: &Design, key: &str) -> Result<f64, String> {
    let sealed_box = d.bags.len() == 1
        && d.bags[0].vents.is_empty()
        && matches!(d.bags[0].shape, Shape::Box { .. });
    if !sealed_box {
        return Err("the closed form is for a sealed box: one Box bag without vents".into());
    }
    let (p_atm, _) = d.environment.ambient.conditions();
    let g = d.environment.gravity_mps2;
    let m = d.payload.mass_kg;
    let v1 = d.impact_speed();
    let bag = &d.bags[0];
    let h0 = bag.shape.initial_height();
    let b = bag.shape.dvdh(0.5 * h0);
    let p0 = p_atm + bag.gas.initial_gauge_pressure_pa;
    let h = sealed_box_stroke(d);
    let gauge = p0 * (h0 / h).powf(bag.gas.gamma) - p_atm;
    Ok(match key {
        "end_height_m" => h,
        "stroke_m" => h0 - h,
        "end_velocity_mps" => 0.0,
        "peak_pressure_pa" => gauge,
        "peak_g" => gauge * b / (m * g) - 1.0,
        "work_j" => 0.5 * m * v1 * v1 + m * g * (h0 - h),
        other => return Err(format!("`{other}` has no closed form")),
    })
}

/// A case file's name with the case, or why it could not be loaded.
pub type LoadedCase = (String, Result<ReferenceCase, ReferenceError>);

/// Whether a row or a case agrees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CaseStatus {
    /// Every expected quantity is within its tolerance.
    Pass,
    /// Some quantity is outside its tolerance and the case is not a known discrepancy.
    Fail,
    /// Some quantity is outside its tolerance, as documented in `known_discrepancy`.
    KnownDiscrepancy,
    /// The case could not be run (design invalid, simulation failed).
    Error,
}

impl CaseStatus {
    /// `PASS`, `FAIL`, `KNOWN` or `ERROR`.
    pub fn as_str(self) -> &'static str {
        match self {
            CaseStatus::Pass => "PASS",
            CaseStatus::Fail => "FAIL",
            CaseStatus::KnownDiscrepancy => "KNOWN",
            CaseStatus::Error => "ERROR",
        }
    }
}

/// One expected quantity against the computed value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RowReport {
    /// The key.
    pub key: String,
    /// Label for people.
    pub label: String,
    /// Unit.
    pub unit: String,
    /// The computed value.
    pub computed: Option<f64>,
    /// The published value, or the closed-form value (for ranges: the low end).
    pub published: Option<f64>,
    /// The high end of a published range.
    pub published_high: Option<f64>,
    /// The published value was computed in closed form.
    pub closed_form: bool,
    /// The tolerance.
    pub tolerance: Tolerance,
    /// `computed − published` (for a range: the distance outside it, 0 inside).
    pub deviation: Option<f64>,
    /// `deviation / |published|` (–).
    pub relative_deviation: Option<f64>,
    /// Within tolerance.
    pub passed: bool,
    /// Where the value comes from.
    pub source: String,
    /// Why there is no computed or published value, when there is not.
    pub error: Option<String>,
}

/// One case's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseReport {
    /// The case file.
    pub file: String,
    /// The case's name.
    pub name: String,
    /// Its citation.
    pub source: String,
    /// The design's name.
    pub design: String,
    /// The documented discrepancy, if any.
    pub known_discrepancy: Option<String>,
    /// The rows.
    pub rows: Vec<RowReport>,
    /// The outcome.
    pub status: CaseStatus,
    /// Why the case could not run, when it could not.
    pub error: Option<String>,
    /// How the run's stroke ended.
    pub end_reason: Option<EndReason>,
}

/// Every case's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidationReport {
    /// The cases, in file-name order.
    pub cases: Vec<CaseReport>,
    /// Cases that passed.
    pub passed: usize,
    /// Cases that failed and are not known discrepancies, or could not run.
    pub failed: usize,
    /// Cases that failed as documented.
    pub known_discrepancies: usize,
}

impl ValidationReport {
    /// True when no case failed unexpectedly or errored.
    pub fn ok(&self) -> bool {
        self.failed == 0
    }
}

/// Compares a computed value with a published one.
fn judge(computed: f64, published: &Published, closed: Option<f64>, tol: Tolerance) -> (f64, bool) {
    match *published {
        Published::Value(v) => {
            let d = computed - v;
            (d, d.abs() <= tol.allowed(v))
        }
        Published::ClosedForm => {
            let v = closed.unwrap_or(f64::NAN);
            let d = computed - v;
            (d, d.abs() <= tol.allowed(v))
        }
        Published::Range(lo, hi) => {
            let d = if computed < lo {
                computed - lo
            } else if computed > hi {
                computed - hi
            } else {
                0.0
            };
            let ok = computed >= lo - tol.allowed(lo) && computed <= hi + tol.allowed(hi);
            (d, ok)
        }
    }
}

/// Runs one case.
pub fn run_case(file: &str, case: &ReferenceCase) -> CaseReport {
    let mut report = CaseReport {
        file: file.to_owned(),
        name: case.name.clone(),
        source: case.source.clone(),
        design: String::new(),
        known_discrepancy: case.known_discrepancy.clone(),
        rows: Vec::new(),
        status: CaseStatus::Error,
        error: None,
        end_reason: None,
    };
    let design = match case.resolve_design() {
        Ok(d) => d,
        Err(e) => {
            report.error = Some(e);
            return report;
        }
    };
    report.design = design.name.clone();
    let run = match simulate(&design) {
        Ok(r) => r,
        Err(e) => {
            report.error = Some(e.to_string());
            return report;
        }
    };
    report.end_reason = Some(run.summary.end_reason);
    report.rows = compare_summary(case, &design, &run.summary);
    let all_ok = report.rows.iter().all(|r| r.passed);
    report.status = if all_ok {
        CaseStatus::Pass
    } else if case.known_discrepancy.is_some() {
        CaseStatus::KnownDiscrepancy
    } else {
        CaseStatus::Fail
    };
    report
}

/// Each expected quantity of `case` against the run of `design` whose summary is `s`.
pub fn compare_summary(case: &ReferenceCase, design: &Design, s: &Summary) -> Vec<RowReport> {
    let mut rows = Vec::new();
    for e in &case.expected {
        let query = summary_output(&e.key).ok();
        let (label, unit) = query
            .as_ref()
            .map_or(("?".to_owned(), ""), |q| (q.output.name(), q.output.unit));
        let computed = query.as_ref().and_then(|q| q.value(s, None));
        let (closed, mut error) = match e.published {
            Published::ClosedForm => match closed_form(design, &e.key) {
                Ok(v) => (Some(v), None),
                Err(msg) => (None, Some(msg)),
            },
            _ => (None, None),
        };
        let (published, published_high) = match e.published {
            Published::Value(v) => (Some(v), None),
            Published::Range(lo, hi) => (Some(lo), Some(hi)),
            Published::ClosedForm => (closed, None),
        };
        let (deviation, passed) = match (computed, error.is_none()) {
            (Some(c), true) => {
                let (d, ok) = judge(c, &e.published, closed, e.tolerance);
                (Some(d), ok)
            }
            _ => (None, false),
        };
        if computed.is_none() && error.is_none() {
            error = Some(format!("the run has no value for `{}`", e.key));
        }
        let reference = match e.published {
            Published::Range(lo, hi) => deviation.map(|d| if d < 0.0 { lo } else { hi }),
            _ => published,
        };
        let relative_deviation = match (deviation, reference) {
            (Some(d), Some(v)) if v != 0.0 => Some(d / v.abs()),
            _ => None,
        };
        rows.push(RowReport {
            key: e.key.clone(),
            label,
            unit: unit.to_owned(),
            computed,
            published,
            published_high,
            closed_form: matches!(e.published, Published::ClosedForm),
            tolerance: e.tolerance,
            deviation,
            relative_deviation,
            passed,
            source: e.source.clone(),
            error,
        });
    }
    rows
}

/// Runs cases `(file, parsed case or load error)` into a report. A case that could not be
/// loaded is reported as an error.
pub fn run_cases(cases: &[LoadedCase]) -> ValidationReport {
    let mut out = Vec::new();
    for (file, case) in cases {
        out.push(match case {
            Ok(c) => run_case(file, c),
            Err(e) => CaseReport {
                file: file.clone(),
                name: file.clone(),
                source: String::new(),
                design: String::new(),
                known_discrepancy: None,
                rows: Vec::new(),
                status: CaseStatus::Error,
                error: Some(e.to_string()),
                end_reason: None,
            },
        });
    }
    let count = |s: CaseStatus| out.iter().filter(|c| c.status == s).count();
    ValidationReport {
        passed: count(CaseStatus::Pass),
        failed: count(CaseStatus::Fail) + count(CaseStatus::Error),
        known_discrepancies: count(CaseStatus::KnownDiscrepancy),
        cases: out,
    }
}

/// The built-in cases, parsed.
pub fn builtin_cases() -> Vec<LoadedCase> {
    BUILTIN
        .iter()
        .map(|(f, text)| (f.to_string(), ReferenceCase::parse(text, f)))
        .collect()
}

/// Runs every built-in case.
pub fn builtin_report() -> ValidationReport {
    run_cases(&builtin_cases())
}

/// A built-in case with its design resolved, for [`case_for_design`].
#[derive(Debug)]
pub struct BuiltinCase {
    /// The case file, e.g. `tl-stream-2524.ron`.
    pub file: &'static str,
    /// The case.
    pub case: ReferenceCase,
    /// The parts of its design that decide the run ([`physics`]).
    physics: serde_json::Value,
}

/// Every built-in case that parses and whose design resolves, parsed once.
fn resolved_builtins() -> &'static [BuiltinCase] {
    static CASES: std::sync::OnceLock<Vec<BuiltinCase>> = std::sync::OnceLock::new();
    CASES.get_or_init(|| {
        BUILTIN
            .iter()
            .filter_map(|(file, text)| {
                let case = ReferenceCase::parse(text, file).ok()?;
                let physics = physics(&case.resolve_design().ok()?)?;
                Some(BuiltinCase {
                    file,
                    case,
                    physics,
                })
            })
            .collect()
    })
}

/// What decides a design's run: payload, impact, environment and bags. The name, description,
/// criteria, solver settings, budget and rescue sections are left out: they do not change
/// the physics a published value describes.
fn physics(d: &Design) -> Option<serde_json::Value> {
    serde_json::to_value((&d.payload, &d.impact, &d.environment, &d.bags)).ok()
}

/// True when two [`physics`] values are the same design: equal strings and structure, numbers
/// equal to 1e-9 relative (a design rebuilt from a sweep row differs in the last bits).
fn same_physics(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
            _ => x == y,
        },
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_physics(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_physics(v, w)))
        }
        _ => a == b,
    }
}

/// The built-in case whose design is `design` (the same payload, impact, environment and
/// bags; see `physics`): its published values belong beside the run of `design`
/// ([`compare_summary`]). `None` when no case describes this design, e.g. after an edit.
pub fn case_for_design(design: &Design) -> Option<&'static BuiltinCase> {
    let p = physics(design)?;
    resolved_builtins()
        .iter()
        .find(|c| same_physics(&c.physics, &p))
}

/// Reads every `*.ron` file of a folder as a case, in file-name order.
pub fn load_dir(dir: &Path) -> Result<Vec<LoadedCase>, ReferenceError> {
    let io = |e: std::io::Error, p: &Path| ReferenceError::Io {
        path: p.display().to_string(),
        message: e.to_string(),
    };
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| io(e, dir))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            let text = std::fs::read_to_string(&p).map_err(|e| io(e, &p))?;
            let parsed = ReferenceCase::parse(&text, &name);
            Ok((name, parsed))
        })
        .collect()
}

/// A number for tables: up to 4 significant digits, no exponent for ordinary magnitudes.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-5..1e7).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The report as a plain-text table: one block per case with computed, published, tolerance
/// and pass/fail per quantity, then a summary line.
pub fn format_table(report: &ValidationReport) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    for c in &report.cases {
        let _ = writeln!(s, "[{}] {} ({})", c.status.as_str(), c.name, c.file);
        if !c.source.is_empty() {
            let _ = writeln!(s, "    source: {}", c.source);
        }
        if let Some(e) = &c.error {
            let _ = writeln!(s, "    error: {e}");
        }
        if !c.rows.is_empty() {
            let _ = writeln!(
                s,
                "    {:<32} {:>12} {:>20} {:>12} {:>10}  result",
                "quantity", "computed", "published", "tolerance", "deviation"
            );
        }
        for r in &c.rows {
            let published = match (r.published, r.published_high, r.closed_form) {
                (Some(v), _, true) => format!("{} (closed form)", fmt_num(v)),
                (Some(lo), Some(hi), _) => format!("{}–{}", fmt_num(lo), fmt_num(hi)),
                (Some(v), None, _) => fmt_num(v),
                (None, ..) => "—".into(),
            };
            let dev = match (r.relative_deviation, r.deviation) {
                (Some(rel), _) => format!("{:+.2} %", 100.0 * rel),
                (None, Some(d)) => format!("{:+}", fmt_num(d)),
                _ => "—".into(),
            };
            let _ = writeln!(
                s,
                "    {:<32} {:>12} {:>20} {:>12} {:>10}  {}",
                format!("{} [{}]", r.key, r.unit),
                r.computed.map_or("—".into(), fmt_num),
                published,
                r.tolerance.describe(&r.unit),
                dev,
                if r.passed { "pass" } else { "FAIL" }
            );
            if let Some(e) = &r.error {
                let _ = writeln!(s, "        ({e})");
            }
        }
        if let Some(k) = &c.known_discrepancy {
            let _ = writeln!(s, "    known discrepancy: {k}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "{} case(s): {} passed, {} failed, {} known discrepanc{}",
        report.cases.len(),
        report.passed,
        report.failed,
        report.known_discrepancies,
        if report.known_discrepancies == 1 {
            "y"
        } else {
            "ies"
        }
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_case_parses() {
        for (f, c) in builtin_cases() {
            let c = c.unwrap_or_else(|e| panic!("{f}: {e}"));
            assert!(!c.expected.is_empty(), "{f}");
            assert!(!c.source.is_empty(), "{f}");
        }
    }

    #[test]
    fn unknown_keys_and_bad_tolerances_are_refused() {
        let e = ReferenceCase::parse(
            r#"(name: "x", source: "y", design: Preset("lee-1991-box.ron"),
                expected: [(key: "peak_psi", published: Value(1.0), tolerance: Relative(0.1))])"#,
            "x.ron",
        )
        .unwrap_err();
        assert!(matches!(e, ReferenceError::UnknownKey { .. }), "{e}");
        // An output of the trace is not one a case can expect of the summary.
        let e = ReferenceCase::parse(
            r#"(name: "x", source: "y", design: Preset("lee-1991-box.ron"),
                expected: [(key: "dri", published: Value(1.0), tolerance: Relative(0.1))])"#,
            "x.ron",
        )
        .unwrap_err();
        assert!(e.to_string().contains("trace"), "{e}");
        let e = ReferenceCase::parse(
            r#"(name: "x", source: "y", design: Preset("lee-1991-box.ron"),
                expected: [(key: "peak_g", published: Range(2.0, 1.0), tolerance: Relative(0.1))])"#,
            "x.ron",
        )
        .unwrap_err();
        assert!(matches!(e, ReferenceError::BadValue { .. }), "{e}");
        let e = ReferenceCase::parse(
            r#"(name: "x", source: "y", design: Preset("nope.ron"), expected: [])"#,
            "x.ron",
        )
        .unwrap_err();
        assert!(matches!(e, ReferenceError::UnknownPreset { .. }), "{e}");
    }

    #[test]
    fn ranges_and_tolerances_are_judged() {
        let r = Published::Range(10.0, 20.0);
        assert_eq!(judge(15.0, &r, None, Tolerance::Absolute(0.0)), (0.0, true));
        assert_eq!(
            judge(21.0, &r, None, Tolerance::Absolute(0.5)),
            (1.0, false)
        );
        assert_eq!(judge(21.0, &r, None, Tolerance::Relative(0.1)), (1.0, true));
        assert_eq!(
            judge(9.0, &Published::Value(10.0), None, Tolerance::Relative(0.1)),
            (-1.0, true)
        );
    }

    #[test]
    fn closed_form_needs_a_sealed_box() {
        let d = crate::document::presets::default_design();
        assert!(closed_form(&d, "end_height_m").is_err());
        let b = crate::validation::problems::sealed_box(2.88, 1.2, 630.0, 6.4);
        assert!(closed_form(&b, "peak_pressure_time_s").is_err());
        let w = closed_form(&b, "work_j").unwrap();
        let h = closed_form(&b, "end_height_m").unwrap();
        assert!((w - (0.5 * 630.0 * 6.4 * 6.4 + 630.0 * 9.80665 * (1.2 - h))).abs() < 1e-9);
    }

    #[test]
    fn the_default_design_is_table_2s_set_2524_and_shows_its_published_values() {
        let d = crate::document::presets::default_design();
        let found = case_for_design(&d).expect("the default design is a reference case");
        assert_eq!(found.file, "tl-stream-2524.ron");
        assert!(found.case.discussion.contains("TL Stream against Table 2"));
        let s = simulate(&d).unwrap().summary;
        let rows = compare_summary(&found.case, &d, &s);
        assert_eq!(rows.len(), found.case.expected.len());
        for (r, e) in rows.iter().zip(&found.case.expected) {
            let Published::Value(v) = e.published else {
                panic!("{}: Table 2 prints single values", e.key)
            };
            assert_eq!(r.published, Some(v), "{}", e.key);
            assert_eq!(
                r.computed,
                outputs::parse(&e.key).unwrap().value(&s, None),
                "{}",
                e.key
            );
        }
        // And the default passes its criteria in this model, unlike the paper's set 2509.
        assert!(s.passes, "{s:?}");
    }

    #[test]
    fn every_preset_case_is_found_by_its_design_and_an_edit_leaves_it() {
        for (file, text) in BUILTIN {
            let case = ReferenceCase::parse(text, file).unwrap();
            let mut d = case.resolve_design().unwrap();
            // Name, description and solver settings do not change the physics.
            d.name = "renamed".into();
            d.solver.rtol *= 10.0;
            assert_eq!(case_for_design(&d).map(|c| c.file), Some(*file), "{file}");
            // Last-bit differences (a design rebuilt from a sweep row) still match.
            d.payload.mass_kg *= 1.0 + 1e-13;
            assert_eq!(case_for_design(&d).map(|c| c.file), Some(*file), "{file}");
            d.payload.mass_kg *= 1.001;
            assert!(case_for_design(&d).is_none(), "{file}: an edited design");
        }
    }

    #[test]
    fn numbers_are_formatted_for_tables() {
        assert_eq!(fmt_num(17650.0), "17650");
        assert_eq!(fmt_num(0.0575), "0.0575");
        assert_eq!(fmt_num(12.99), "12.99");
        assert_eq!(fmt_num(-0.41), "-0.41");
        assert_eq!(fmt_num(49312.4), "49312");
    }
}
