//! The converged fixture and the solver's error records, shared by `accuracy.rs` (the test that
//! holds the solver to its errors) and `examples/work_precision.rs` (the work–precision
//! diagrams).
//!
//! A design's *summary values* are the numbers of [`Summary::numbers`] that the run computes
//! (the inputs it only repeats — the g threshold, the checks' limits — and the checks' values,
//! which repeat other values, are left out). The Dynamic Response Index is not among them: it
//! is computed from the trace afterwards, and its own discretisation (its maximum sampled at
//! sub-steps of 1/400 of the spine's period, ~6e-5 relative) is far larger than the solver's.
//! The *converged* value of each is the design run at [`CONVERGED_RTOL`]; the run at
//! [`CHECK_RTOL`] beside it shows how far that is from the limit.
//!
//! Errors are compared in each value's own unit; to pool them (a median over every value of
//! every design, the work–precision curves) each is divided by `max(|converged|, scale)`,
//! [`scale`] being a small magnitude of the value's unit, so that values that are 0 in the limit
//! (the end velocity of a stroke that stops, a level landing's roll) are measured absolutely.

#![allow(dead_code)]

use airbag_core::document::presets::{PRESETS, preset};
use airbag_core::validation::reference::builtin_cases;
use airbag_core::{Design, RunOptions, Summary, simulate_with};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Relative tolerance of the converged runs (–).
pub const CONVERGED_RTOL: f64 = 1e-12;
/// Relative tolerance of the runs that check the converged ones (–).
pub const CHECK_RTOL: f64 = 1e-11;
/// A value's error may grow to this many times its recorded one (–).
pub const GROWTH: f64 = 1.5;
/// The converged value is known to `FIXTURE_MARGIN · |v(1e-12) − v(1e-11)|`; an error below
/// that cannot be told from the fixture's own (–).
pub const FIXTURE_MARGIN: f64 = 2.0;
/// Relative rounding floor: two runs that agree to this are the same value (–).
pub const ROUNDING: f64 = 1e-13;
/// Angles below this are rounding noise (a level landing's pitch and roll are ~1e-11°): the
/// time of their largest value is not a result and is left out (degrees).
pub const NOISE_ANGLE_DEG: f64 = 1e-6;
/// Accepted-step cap of the converged runs.
pub const CONVERGED_MAX_STEPS: usize = 10_000_000;

/// One design the records cover.
pub struct Case {
    /// Unique name: `preset/FILE`, `reference/FILE`, or `preset/FILE@rtol=R` for a preset at
    /// another tolerance.
    pub name: String,
    /// The name of its converged entry (`preset/FILE` for every tolerance of a preset).
    pub base: String,
    /// The design, at its own tolerance.
    pub design: Design,
}

/// Every design the records cover: the presets, the reference cases, and the two benchmarked
/// presets at the sweep's tolerance (1e-6) and the benchmarks' loose one (1e-5) — the same set
/// as the golden fixture.
pub fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (name, _) in PRESETS {
        let base = format!("preset/{name}");
        out.push(Case {
            name: base.clone(),
            base,
            design: preset(name).unwrap().unwrap(),
        });
    }
    for (file, case) in builtin_cases() {
        let base = format!("reference/{file}");
        let design = case.unwrap().resolve_design().unwrap();
        out.push(Case {
            name: base.clone(),
            base,
            design,
        });
    }
    for name in ["lee-1991-box.ron", "tl-stream-2509.ron"] {
        for rtol in [1e-6, 1e-5] {
            let mut design = preset(name).unwrap().unwrap();
            design.solver.rtol = rtol;
            out.push(Case {
                name: format!("preset/{name}@rtol={rtol:e}"),
                base: format!("preset/{name}"),
                design,
            });
        }
    }
    out
}

/// `design` at tolerance `rtol`, with room for the steps a tight tolerance takes.
pub fn at_rtol(design: &Design, rtol: f64) -> Design {
    let mut d = design.clone();
    d.solver.rtol = rtol;
    d.solver.max_steps = d.solver.max_steps.max(CONVERGED_MAX_STEPS);
    d
}

/// Whether a number of [`Summary::numbers`] is a result of the run (not an input it repeats,
/// nor a check's copy of another value).
fn is_result(key: &str) -> bool {
    key != "g_threshold" && !key.starts_with("checks[")
}

/// The summary values of a run (see the module doc), by field path.
pub fn values(summary: &Summary) -> BTreeMap<String, f64> {
    summary
        .numbers()
        .into_iter()
        .filter(|(k, _)| is_result(k))
        .collect()
}

/// Runs `design` (summary only, as a sweep and the benchmarks do; the golden fixture's test
/// checks that a traced run's summary is the same) and returns its values, verdicts and solver
/// statistics.
pub fn measure(design: &Design) -> (BTreeMap<String, f64>, Verdicts, Stats) {
    let run = simulate_with(design, RunOptions { trace: false })
        .unwrap_or_else(|e| panic!("{}: {e}", design.name));
    let s = &run.summary;
    let stats = Stats {
        steps: s.stats.steps,
        rejected: s.stats.rejected_steps,
        rhs_evals: s.stats.rhs_evals,
        events: s.stats.events,
    };
    (values(s), Verdicts::of(s), stats)
}

/// A small magnitude of a value's unit, by the unit its field path ends in: what an error is
/// divided by when the value itself is smaller (see the module doc).
pub fn scale(key: &str) -> f64 {
    let unit = key.rsplit('_').next().unwrap_or("");
    match unit {
        // Accelerations (g).
        "g" => 1.0,
        // Gauge pressures peak at 10⁴ Pa.
        "pa" => 100.0,
        // Times: 1 ms (strokes last 0.1–1.5 s, bursts come after 5 ms).
        "s" => 1e-3,
        // Work: the strokes absorb 10²–10⁵ J.
        "j" => 1.0,
        // Heights, strokes, margins, slides: 1 mm.
        "m" => 1e-3,
        // Speeds: impacts are 5–7 m/s.
        "mps" => 0.1,
        // Gas masses: 0.05–5 kg.
        "kg" => 1e-3,
        "deg" => 0.1,
        "n" => 1.0,
        // Ratios (–).
        _ => 1e-3,
    }
}

/// The error of `value` against `converged`, divided by `max(|converged|, scale)` (–).
pub fn normalized(key: &str, value: f64, converged: f64) -> f64 {
    (value - converged).abs() / converged.abs().max(scale(key))
}

/// Whether a value of a converged entry is a result at all: the time of the largest pitch or
/// roll is not when that angle is rounding noise ([`NOISE_ANGLE_DEG`]).
pub fn is_posed(key: &str, values: &BTreeMap<String, f64>) -> bool {
    let angle = match key {
        "max_pitch_time_s" => "max_pitch_deg",
        "max_roll_time_s" => "max_roll_deg",
        _ => return true,
    };
    values
        .get(angle)
        .is_some_and(|a| a.abs() >= NOISE_ANGLE_DEG)
}

/// The discrete outcomes of a run, which a solver change must not flip.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdicts {
    /// Why the stroke ended (snake case).
    pub end_reason: String,
    /// The checks that failed, by key.
    pub failed_checks: Vec<String>,
    /// Lid closings and reopenings, bursts, per vent (`bags[i].vents[j]`: closings, reopenings).
    pub lids: BTreeMap<String, (u32, u32, bool)>,
    /// Whether the landing tipped over (rigid-body designs).
    pub tipped_over: Option<bool>,
    /// The airframe point that struck first (rigid-body designs).
    pub strike: Option<String>,
}

impl Verdicts {
    /// The verdicts of a summary.
    pub fn of(s: &Summary) -> Self {
        let mut lids = BTreeMap::new();
        for (i, b) in s.bags.iter().enumerate() {
            for (j, v) in b.vents.iter().enumerate() {
                lids.insert(
                    format!("bags[{i}].vents[{j}]"),
                    (v.lid_closings, v.lid_reopenings, v.burst_time_s.is_some()),
                );
            }
        }
        Self {
            end_reason: s.end_reason.as_str().to_owned(),
            failed_checks: s
                .checks
                .iter()
                .filter(|c| !c.passed)
                .map(|c| c.key.clone())
                .collect(),
            lids,
            tipped_over: s.landing.as_ref().map(|l| l.tipped_over),
            strike: s
                .landing
                .as_ref()
                .and_then(|l| l.strike.as_ref().map(|k| k.point.clone())),
        }
    }
}

/// Solver statistics of one run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Located events.
    pub events: usize,
}

/// One converged value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergedValue {
    /// At [`CONVERGED_RTOL`] (its unit).
    pub value: f64,
    /// At [`CHECK_RTOL`] (its unit).
    pub check: f64,
}

impl ConvergedValue {
    /// `|check − value|`, divided as [`normalized`] divides (–).
    pub fn agreement(&self, key: &str) -> f64 {
        normalized(key, self.check, self.value)
    }

    /// The error below which a run cannot be told from the converged one (its unit): the
    /// fixture's own uncertainty ([`FIXTURE_MARGIN`]) or rounding ([`ROUNDING`]).
    pub fn resolution(&self, key: &str) -> f64 {
        (FIXTURE_MARGIN * (self.check - self.value).abs())
            .max(ROUNDING * self.value.abs().max(scale(key)))
    }
}

/// The converged results of one design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergedCase {
    /// Solver statistics of the converged run.
    pub stats: Stats,
    /// Its verdicts (the check run's are the same).
    pub verdicts: Verdicts,
    /// Every summary value that is a result ([`is_posed`]).
    pub values: BTreeMap<String, ConvergedValue>,
}

/// The converged fixture: [`ConvergedCase`] by design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergedFixture {
    /// [`CONVERGED_RTOL`] when written.
    pub rtol: f64,
    /// [`CHECK_RTOL`] when written.
    pub check_rtol: f64,
    /// By design ([`Case::base`]).
    pub cases: BTreeMap<String, ConvergedCase>,
}

/// The recorded errors of one design at its own tolerance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorCase {
    /// Its tolerance (–).
    pub rtol: f64,
    /// Solver statistics of the run.
    pub stats: Stats,
    /// Whether its verdicts are the converged run's.
    pub verdicts_agree: bool,
    /// `|value − converged|` by summary value (its unit).
    pub errors: BTreeMap<String, f64>,
}

/// Every design's errors at its own tolerance, and their median.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorRecord {
    /// The median of every value's [`normalized`] error over every design (–).
    pub median: f64,
    /// The largest (–), and where.
    pub largest: (f64, String),
    /// By design ([`Case::name`]).
    pub cases: BTreeMap<String, ErrorCase>,
}

/// `tests/fixtures/converged/`.
pub fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/converged")
}

/// The converged fixture's file.
pub fn fixture_path() -> PathBuf {
    dir().join("summaries.ron")
}

/// The error record's file.
pub fn errors_path() -> PathBuf {
    dir().join("errors.ron")
}

fn pretty() -> ron::ser::PrettyConfig {
    ron::ser::PrettyConfig::default()
}

/// Reads the converged fixture.
pub fn read_fixture() -> ConvergedFixture {
    let text = std::fs::read_to_string(fixture_path()).expect("the converged fixture exists");
    ron::from_str(&text).expect("the converged fixture parses")
}

/// Reads the error record.
pub fn read_errors() -> ErrorRecord {
    let text = std::fs::read_to_string(errors_path()).expect("the error record exists");
    ron::from_str(&text).expect("the error record parses")
}

/// Writes `value` as pretty RON to `path`.
pub fn write<T: Serialize>(path: &std::path::Path, value: &T) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let text = ron::ser::to_string_pretty(value, pretty()).unwrap();
    std::fs::write(path, text + "\n").unwrap();
}

/// Solves every design at [`CONVERGED_RTOL`] and [`CHECK_RTOL`].
pub fn converge(cases: &[Case]) -> ConvergedFixture {
    let mut out = BTreeMap::new();
    for case in cases {
        if out.contains_key(&case.base) {
            continue;
        }
        let (fine, verdicts, stats) = measure(&at_rtol(&case.design, CONVERGED_RTOL));
        let (check, check_verdicts, _) = measure(&at_rtol(&case.design, CHECK_RTOL));
        assert_eq!(
            verdicts, check_verdicts,
            "{}: the verdicts at rtol {CHECK_RTOL:e} and {CONVERGED_RTOL:e} differ",
            case.base
        );
        assert_eq!(
            fine.keys().collect::<Vec<_>>(),
            check.keys().collect::<Vec<_>>(),
            "{}: the runs at rtol {CHECK_RTOL:e} and {CONVERGED_RTOL:e} report different values",
            case.base
        );
        let values = fine
            .iter()
            .filter(|(k, _)| is_posed(k, &fine))
            .map(|(k, &value)| {
                let check = check[k];
                (k.clone(), ConvergedValue { value, check })
            })
            .collect();
        out.insert(
            case.base.clone(),
            ConvergedCase {
                stats,
                verdicts,
                values,
            },
        );
    }
    ConvergedFixture {
        rtol: CONVERGED_RTOL,
        check_rtol: CHECK_RTOL,
        cases: out,
    }
}

/// One design's errors at its own tolerance against the converged fixture.
pub fn errors_of(case: &Case, fixture: &ConvergedFixture) -> ErrorCase {
    let conv = fixture.cases.get(&case.base).unwrap_or_else(|| {
        panic!(
            "{}: not in the converged fixture (regenerate it)",
            case.base
        )
    });
    let (now, verdicts, stats) = measure(&case.design);
    let unknown: Vec<&String> = now
        .keys()
        .filter(|k| is_posed(k, &now) && !conv.values.contains_key(*k))
        .collect();
    assert!(
        unknown.is_empty(),
        "{}: the run reports values the converged fixture lacks (regenerate it): {unknown:?}",
        case.name
    );
    let errors = conv
        .values
        .iter()
        .map(|(k, c)| {
            let v = now.get(k).unwrap_or_else(|| {
                panic!(
                    "{}: the run no longer reports {k} (regenerate the fixture)",
                    case.name
                )
            });
            (k.clone(), (v - c.value).abs())
        })
        .collect();
    ErrorCase {
        rtol: case.design.solver.rtol,
        stats,
        verdicts_agree: verdicts == conv.verdicts,
        errors,
    }
}

/// The median and largest [`normalized`] error over every value of `errors`.
pub fn pooled(
    errors: &BTreeMap<String, ErrorCase>,
    cases: &[Case],
    fixture: &ConvergedFixture,
) -> (f64, (f64, String)) {
    let mut all = Vec::new();
    let mut largest = (0.0, String::new());
    for case in cases {
        let conv = &fixture.cases[&case.base];
        for (k, e) in &errors[&case.name].errors {
            let n = e / conv.values[k].value.abs().max(scale(k));
            if n > largest.0 {
                largest = (n, format!("{} {k}", case.name));
            }
            all.push(n);
        }
    }
    (median(&mut all), largest)
}

/// The median of `v` (the mean of the middle two for an even count); 0 when empty.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Every design's errors at its own tolerance.
pub fn record(cases: &[Case], fixture: &ConvergedFixture) -> ErrorRecord {
    let errors: BTreeMap<String, ErrorCase> = cases
        .iter()
        .map(|c| (c.name.clone(), errors_of(c, fixture)))
        .collect();
    let (median, largest) = pooled(&errors, cases, fixture);
    ErrorRecord {
        median,
        largest,
        cases: errors,
    }
}
