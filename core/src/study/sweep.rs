//! Design-space sweeps: the paper's brute-force vent search (section 1.12), generalised.
//!
//! A [`SweepSpec`] names the parameters to vary (by [`crate::document::param`] path), each as a range or
//! a list; the grid is their Cartesian product, enumerated with the **last** parameter varying
//! fastest. Every point is simulated without a trace (flat memory), in parallel on all cores,
//! in chunks: after each chunk the rows are streamed to a callback, the progress counter is
//! advanced and the cancel flag is read. Only the best [`SweepSpec::keep_best`] valid rows are
//! kept, ordered by objective and then by grid index, so the result does not depend on the
//! number of threads.

use crate::document::design::{Criteria, Design};
use crate::document::param::{ParamPath, PathError, Split, set};
use crate::document::validate::fmt_value;
use crate::run::outputs::{self, Output};
use crate::run::results::Summary;
use crate::run::simulation::{RunOptions, SimError, Simulator};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use thiserror::Error;

/// The values one parameter takes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Values {
    /// `points` evenly spaced values from `lower` to `upper` inclusive (one point: `lower`).
    Range {
        /// First value.
        lower: f64,
        /// Last value.
        upper: f64,
        /// Number of values, at least 1.
        points: usize,
    },
    /// Exactly these values.
    List(Vec<f64>),
}

impl Values {
    /// The values, in order.
    pub fn expand(&self) -> Vec<f64> {
        match self {
            Values::Range {
                lower,
                upper,
                points,
            } => match *points {
                0 => Vec::new(),
                1 => vec![*lower],
                n => (0..n)
                    .map(|k| lower + (upper - lower) * k as f64 / (n - 1) as f64)
                    .collect(),
            },
            Values::List(v) => v.clone(),
        }
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Values::Range { points, .. } => *points,
            Values::List(v) => v.len(),
        }
    }

    /// True when there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `(min, max)` of the values.
    pub fn bounds(&self) -> (f64, f64) {
        let v = self.expand();
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }
}

/// One varied parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepParameter {
    /// Parameter path, e.g. `bags[*].vents[lid].open_pressure_pa`.
    pub path: String,
    /// Its values.
    pub values: Values,
    /// How a value is written to several selected fields. Default `Each`.
    #[serde(default)]
    pub split: Split,
}

/// What to rank the valid designs by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Objective {
    /// Largest work done by the bags `W` (the paper's choice). Default.
    #[default]
    MaxWork,
    /// Largest `W / W_ideal`.
    MaxWorkRatio,
    /// Lowest peak deceleration.
    MinPeakG,
    /// Lowest peak gauge pressure.
    MinPeakPressure,
    /// Shortest time above the g threshold.
    MinTimeAboveThreshold,
}

impl Objective {
    /// The output it ranks by, and the sign that makes larger better.
    pub fn output(self) -> (&'static Output, f64) {
        match self {
            Objective::MaxWork => (&outputs::WORK, 1.0),
            Objective::MaxWorkRatio => (&outputs::WORK_RATIO, 1.0),
            Objective::MinPeakG => (&outputs::PEAK_G, -1.0),
            Objective::MinPeakPressure => (&outputs::PEAK_PRESSURE, -1.0),
            Objective::MinTimeAboveThreshold => (&outputs::TIME_ABOVE_THRESHOLD, -1.0),
        }
    }

    /// A score where larger is better.
    pub fn score(self, s: &Summary) -> f64 {
        let (output, sign) = self.output();
        let v = output.read(s).unwrap_or(f64::NAN);
        if sign < 0.0 { -v } else { v }
    }

    /// The objective's value as people read it (W, ratio, g, Pa or s).
    pub fn value(self, s: &Summary) -> f64 {
        self.score(s).abs()
    }
}

/// A sweep: which parameters vary, the criteria and the objective. Saved as RON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepSpec {
    /// Short name. Default empty.
    pub name: String,
    /// Where the grid comes from. Default empty.
    pub description: String,
    /// The base design, a path relative to the sweep file (`None`: the caller supplies it).
    pub design: Option<String>,
    /// The varied parameters; the grid is their product.
    pub parameters: Vec<SweepParameter>,
    /// Criteria replacing the design's, if given. Default `None`.
    pub criteria: Option<Criteria>,
    /// Drop designs whose lid closes and reopens during the stroke (section 1.12). Default true.
    pub oscillation_filter: bool,
    /// What ranks the valid designs. Default `MaxWork`.
    pub objective: Objective,
    /// Integrator tolerance for the sweep (replaces the design's). Default 1e-5: W within
    /// 3e-5 and peaks within 0.01 % of a converged run for the TL Stream (at 1e-4 the error
    /// in W, ~0.1 %, exceeds the spread of W between the best designs).
    pub rtol: Option<f64>,
    /// How many valid rows to keep, best first. Default 100.
    pub keep_best: usize,
    /// Stop a design's run as soon as it has failed a criterion that can only get worse
    /// (`max_g`, `min_g`, `max_time_above_threshold_s`; [`Simulator::set_early_exit`]): it can
    /// no longer be valid or ranked. Valid rows and the counts are exactly as without; a row
    /// that failed early keeps the metrics of its stroke so far (its `peak_g` is a lower
    /// bound). Default false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub early_exit: bool,
}

impl Default for SweepSpec {
    fn default() -> Self {
        Self {
            name: String::new(),
            description: String::new(),
            design: None,
            parameters: Vec::new(),
            criteria: None,
            oscillation_filter: true,
            objective: Objective::MaxWork,
            rtol: Some(1e-5),
            keep_best: 100,
            early_exit: false,
        }
    }
}

/// A sweep spec that cannot run.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SweepError {
    /// A parameter path is wrong.
    #[error("parameters[{index}]: {source}")]
    Path {
        /// Which parameter.
        index: usize,
        /// Why.
        source: PathError,
    },
    /// A path selects nothing in the base design.
    #[error("parameters[{index}]: `{path}` selects no field of this design")]
    NoMatch {
        /// Which parameter.
        index: usize,
        /// The path.
        path: String,
    },
    /// A parameter has no values, or a non-finite one.
    #[error("parameters[{index}].values: {reason}")]
    BadValues {
        /// Which parameter.
        index: usize,
        /// Why.
        reason: String,
    },
    /// No parameters, or too many grid points.
    #[error("{0}")]
    Grid(String),
}

/// How one grid point came out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// The design failed validation (e.g. `p_A-min` above `p_A-max`).
    Invalid(String),
    /// The run failed (step cap, integrator).
    Failed(String),
    /// The run finished.
    Ran(Metrics),
}

/// The outputs a sweep keeps of every finished run, in the order of its reports' columns.
pub const OUTPUTS: [&Output; 7] = [
    &outputs::WORK,
    &outputs::WORK_RATIO,
    &outputs::PEAK_G,
    &outputs::PEAK_PRESSURE,
    &outputs::END_HEIGHT,
    &outputs::END_VELOCITY,
    &outputs::TIME_ABOVE_THRESHOLD,
];

/// The numbers of a finished run that a sweep keeps. Saved (JSON, RON) with the outputs by
/// their keys in the output table, then the flags and the objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// The values of [`OUTPUTS`], in order.
    pub values: [f64; OUTPUTS.len()],
    /// Lid reopened during the stroke.
    pub oscillating: bool,
    /// Every criterion passed.
    pub passes: bool,
    /// Passes and (with the filter on) does not oscillate.
    pub valid: bool,
    /// The objective's value.
    pub objective: f64,
    /// The objective as a score, larger is better.
    pub score: f64,
}

impl Metrics {
    /// The value of a kept output (`None` for an output the sweep does not keep).
    pub fn value(&self, output: &Output) -> Option<f64> {
        OUTPUTS
            .iter()
            .position(|o| o.key == output.key && o.scope() == output.scope())
            .map(|k| self.values[k])
    }

    /// The kept outputs and the objective by their JSON/CSV keys, for reports.
    pub fn named(&self) -> [(&'static str, f64); OUTPUTS.len() + 1] {
        let mut out = [("objective", self.objective); OUTPUTS.len() + 1];
        for (slot, (o, v)) in out.iter_mut().zip(OUTPUTS.iter().zip(self.values)) {
            *slot = (o.key, v);
        }
        out
    }
}

/// The field names of a saved [`Metrics`]: the outputs' keys, then the flags.
const METRIC_FIELDS: [&str; OUTPUTS.len() + 5] = [
    OUTPUTS[0].key,
    OUTPUTS[1].key,
    OUTPUTS[2].key,
    OUTPUTS[3].key,
    OUTPUTS[4].key,
    OUTPUTS[5].key,
    OUTPUTS[6].key,
    "oscillating",
    "passes",
    "valid",
    "objective",
    "score",
];

impl Serialize for Metrics {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Metrics", METRIC_FIELDS.len())?;
        for (o, v) in OUTPUTS.iter().zip(self.values) {
            st.serialize_field(o.key, &v)?;
        }
        st.serialize_field("oscillating", &self.oscillating)?;
        st.serialize_field("passes", &self.passes)?;
        st.serialize_field("valid", &self.valid)?;
        st.serialize_field("objective", &self.objective)?;
        st.serialize_field("score", &self.score)?;
        st.end()
    }
}

impl<'de> Deserialize<'de> for Metrics {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Fields;
        impl<'de> serde::de::Visitor<'de> for Fields {
            type Value = Metrics;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a sweep row's metrics")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Metrics, A::Error> {
                use serde::de::Error;
                let mut values = [None; OUTPUTS.len()];
                let (mut oscillating, mut passes, mut valid) = (None, None, None);
                let (mut objective, mut score) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "oscillating" => oscillating = Some(map.next_value()?),
                        "passes" => passes = Some(map.next_value()?),
                        "valid" => valid = Some(map.next_value()?),
                        "objective" => objective = Some(map.next_value()?),
                        "score" => score = Some(map.next_value()?),
                        k => match OUTPUTS.iter().position(|o| o.key == k) {
                            Some(i) => values[i] = Some(map.next_value()?),
                            None => {
                                map.next_value::<serde::de::IgnoredAny>()?;
                            }
                        },
                    }
                }
                let mut out = [0.0; OUTPUTS.len()];
                for ((slot, v), o) in out.iter_mut().zip(values).zip(OUTPUTS) {
                    *slot = v.ok_or_else(|| A::Error::missing_field(o.key))?;
                }
                Ok(Metrics {
                    values: out,
                    oscillating: oscillating
                        .ok_or_else(|| A::Error::missing_field("oscillating"))?,
                    passes: passes.ok_or_else(|| A::Error::missing_field("passes"))?,
                    valid: valid.ok_or_else(|| A::Error::missing_field("valid"))?,
                    objective: objective.ok_or_else(|| A::Error::missing_field("objective"))?,
                    score: score.ok_or_else(|| A::Error::missing_field("score"))?,
                })
            }
        }
        d.deserialize_struct("Metrics", &METRIC_FIELDS, Fields)
    }
}

/// One grid point and its outcome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// Position in the grid (last parameter fastest).
    pub index: usize,
    /// The parameter values, in the spec's order.
    pub values: Vec<f64>,
    /// What happened.
    pub outcome: Outcome,
}

impl SweepRow {
    /// The metrics when the run finished.
    pub fn metrics(&self) -> Option<&Metrics> {
        match &self.outcome {
            Outcome::Ran(m) => Some(m),
            _ => None,
        }
    }

    /// Valid: ran, passed and not filtered out.
    pub fn is_valid(&self) -> bool {
        self.metrics().is_some_and(|m| m.valid)
    }
}

/// The result of a sweep.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SweepReport {
    /// Grid points in the spec.
    pub total: usize,
    /// Grid points evaluated (less than `total` when cancelled).
    pub evaluated: usize,
    /// Valid designs among them.
    pub valid: usize,
    /// Designs that failed validation.
    pub invalid_designs: usize,
    /// Runs that failed.
    pub failed_runs: usize,
    /// Runs that passed the criteria but oscillated.
    pub oscillating: usize,
    /// True when cancelled before the end.
    pub cancelled: bool,
    /// Parameter paths, in order.
    pub paths: Vec<String>,
    /// The best valid rows, best first (ties by grid index).
    pub best: Vec<SweepRow>,
}

/// Progress and cancellation shared with the caller (e.g. a UI thread).
#[derive(Debug, Default)]
pub struct SweepControl {
    /// Grid points done.
    pub done: AtomicUsize,
    /// Set to stop after the current chunk.
    pub cancel: AtomicBool,
}

/// A spec checked against its base design, ready to evaluate points.
#[derive(Clone, Debug)]
pub struct Grid {
    base: Design,
    paths: Vec<(ParamPath, Split)>,
    values: Vec<Vec<f64>>,
    spec: SweepSpec,
}

/// Most grid points a sweep accepts: 2^40 (on a 32-bit target such as the browser's wasm32,
/// as many as an index can count).
pub const MAX_POINTS: usize = if usize::BITS >= 64 {
    (1u64 << 40) as usize
} else {
    usize::MAX
};

/// Most values one parameter may take (each is held in memory).
pub const MAX_VALUES: usize = 1_000_000;

impl Grid {
    /// Checks the spec against the base design.
    // On 32-bit targets (the browser's wasm32) MAX_POINTS is usize::MAX and its bound always
    // holds: the overflow check of `checked_mul` is the limit there.
    #[allow(clippy::absurd_extreme_comparisons)]
    pub fn new(base: &Design, spec: &SweepSpec) -> Result<Self, SweepError> {
        if spec.parameters.is_empty() {
            return Err(SweepError::Grid("the sweep varies no parameters".into()));
        }
        let mut base = base.clone();
        if let Some(c) = &spec.criteria {
            base.criteria = c.clone();
        }
        if let Some(r) = spec.rtol {
            base.solver.rtol = r;
        }
        let mut paths = Vec::new();
        let mut values = Vec::new();
        let mut total: usize = 1;
        for (index, p) in spec.parameters.iter().enumerate() {
            let path =
                ParamPath::parse(&p.path).map_err(|source| SweepError::Path { index, source })?;
            if path.values(&base).is_empty() {
                return Err(SweepError::NoMatch {
                    index,
                    path: p.path.clone(),
                });
            }
            // Count before expanding: a `Range` of 10^18 points must be refused, not allocated
            // (it aborted the process with a capacity overflow; seen writing the sweep fuzz target).
            if p.values.len() > MAX_VALUES {
                return Err(SweepError::BadValues {
                    index,
                    reason: format!(
                        "has {} points; at most {MAX_VALUES} per parameter",
                        p.values.len()
                    ),
                });
            }
            let v = p.values.expand();
            if v.is_empty() {
                return Err(SweepError::BadValues {
                    index,
                    reason: "has zero points".into(),
                });
            }
            if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
                return Err(SweepError::BadValues {
                    index,
                    reason: format!("{} is not a finite number", fmt_value(*bad)),
                });
            }
            total = total
                .checked_mul(v.len())
                .filter(|t| *t <= MAX_POINTS)
                .ok_or_else(|| SweepError::Grid(format!("more than {MAX_POINTS} grid points")))?;
            paths.push((path, p.split));
            values.push(v);
        }
        Ok(Self {
            base,
            paths,
            values,
            spec: spec.clone(),
        })
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.values.iter().map(Vec::len).product()
    }

    /// True when the grid is empty (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameter values of grid point `index` (last parameter fastest).
    pub fn point(&self, mut index: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.values.len()];
        for (k, v) in self.values.iter().enumerate().rev() {
            out[k] = v[index % v.len()];
            index /= v.len();
        }
        out
    }

    /// The base design with the given parameter values written in.
    pub fn design(&self, values: &[f64]) -> Design {
        let mut d = self.base.clone();
        for ((path, split), v) in self.paths.iter().zip(values) {
            set(&mut d, path, *v, *split);
        }
        d
    }

    /// Simulates one set of values.
    pub fn evaluate(&self, values: &[f64]) -> Outcome {
        self.evaluate_with(&mut self.simulator(), values)
    }

    /// A simulator set up for this sweep (early exit as the spec says), to reuse across
    /// [`Self::evaluate_with`] calls on one thread.
    pub fn simulator(&self) -> Simulator {
        let mut sim = Simulator::new();
        sim.set_early_exit(self.spec.early_exit);
        sim
    }

    /// [`Self::evaluate`] with a reused simulator (from [`Self::simulator`]).
    pub fn evaluate_with(&self, sim: &mut Simulator, values: &[f64]) -> Outcome {
        let d = self.design(values);
        match sim.run(&d, RunOptions { trace: false }) {
            Ok(run) => Outcome::Ran(self.metrics(&run.summary)),
            Err(SimError::Invalid(p)) => Outcome::Invalid(
                p.0.first()
                    .map(ToString::to_string)
                    .unwrap_or_else(|| p.to_string()),
            ),
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }

    /// The metrics a sweep keeps from a summary.
    pub fn metrics(&self, s: &Summary) -> Metrics {
        let valid = s.passes && !(self.spec.oscillation_filter && s.oscillating);
        Metrics {
            values: OUTPUTS.map(|o| o.read(s).unwrap_or(f64::NAN)),
            oscillating: s.oscillating,
            passes: s.passes,
            valid,
            objective: self.spec.objective.value(s),
            score: self.spec.objective.score(s),
        }
    }

    /// The spec this grid was built from.
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// The base design (with the spec's criteria and tolerance).
    pub fn base(&self) -> &Design {
        &self.base
    }
}

/// Best first: higher score, then lower grid index.
pub(crate) fn better(a: &SweepRow, b: &SweepRow) -> std::cmp::Ordering {
    let (sa, sb) = (
        a.metrics().map_or(f64::NEG_INFINITY, |m| m.score),
        b.metrics().map_or(f64::NEG_INFINITY, |m| m.score),
    );
    sb.total_cmp(&sa).then(a.index.cmp(&b.index))
}

/// Grid points per chunk: progress, streaming and cancellation happen between chunks.
pub const CHUNK: usize = 256;

/// Runs a sweep on the rayon pool, calling `on_rows` with each finished chunk (in grid order).
pub fn run_sweep(
    base: &Design,
    spec: &SweepSpec,
    control: &SweepControl,
    on_rows: impl FnMut(&[SweepRow]),
) -> Result<SweepReport, SweepError> {
    run_sweep_range(base, spec, 0..usize::MAX, control, on_rows)
}

/// Runs the grid points `range` (clamped to the grid) of a sweep, like [`run_sweep`] does for
/// the whole grid (one shard of it: [`crate::study::sweep_shard`]); `total` in the report is the
/// whole grid's size, `evaluated` and the counts are the range's.
pub fn run_sweep_range(
    base: &Design,
    spec: &SweepSpec,
    range: std::ops::Range<usize>,
    control: &SweepControl,
    mut on_rows: impl FnMut(&[SweepRow]),
) -> Result<SweepReport, SweepError> {
    let grid = Grid::new(base, spec)?;
    let total = grid.len();
    let mut report = SweepReport {
        total,
        paths: spec.parameters.iter().map(|p| p.path.clone()).collect(),
        ..SweepReport::default()
    };
    let keep = spec.keep_best.max(1);
    let (mut start, stop) = (range.start.min(total), range.end.min(total));
    while start < stop {
        if control.cancel.load(Ordering::Relaxed) {
            report.cancelled = true;
            break;
        }
        let end = (start + CHUNK).min(stop);
        let rows: Vec<SweepRow> = (start..end)
            .into_par_iter()
            .map_init(
                || grid.simulator(),
                |sim, index| {
                    let values = grid.point(index);
                    let outcome = grid.evaluate_with(sim, &values);
                    SweepRow {
                        index,
                        values,
                        outcome,
                    }
                },
            )
            .collect();
        for r in &rows {
            match &r.outcome {
                Outcome::Invalid(_) => report.invalid_designs += 1,
                Outcome::Failed(_) => report.failed_runs += 1,
                Outcome::Ran(m) => {
                    if m.valid {
                        report.valid += 1;
                    } else if m.passes && m.oscillating {
                        report.oscillating += 1;
                    }
                }
            }
        }
        report
            .best
            .extend(rows.iter().filter(|r| r.is_valid()).cloned());
        report.best.sort_by(better);
        report.best.truncate(keep);
        report.evaluated += rows.len();
        control.done.store(report.evaluated, Ordering::Relaxed);
        on_rows(&rows);
        start = end;
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    fn small_spec() -> SweepSpec {
        SweepSpec {
            parameters: vec![
                SweepParameter {
                    path: "bags[*].vents[lid].open_pressure_pa".into(),
                    values: Values::Range {
                        lower: 8000.0,
                        upper: 12000.0,
                        points: 3,
                    },
                    split: Split::Each,
                },
                SweepParameter {
                    path: "bags[*].vents[burst].area_m2".into(),
                    values: Values::List(vec![0.15, 0.4, 0.7]),
                    split: Split::Proportional,
                },
            ],
            ..SweepSpec::default()
        }
    }

    #[test]
    fn grid_enumerates_last_parameter_fastest() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let g = Grid::new(&d, &small_spec()).unwrap();
        assert_eq!(g.len(), 9);
        assert_eq!(g.point(0), vec![8000.0, 0.15]);
        assert_eq!(g.point(1), vec![8000.0, 0.4]);
        assert_eq!(g.point(3), vec![10000.0, 0.15]);
        assert_eq!(g.point(8), vec![12000.0, 0.7]);
    }

    #[test]
    fn sweep_is_deterministic_streams_everything_and_ranks_best_first() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let control = SweepControl::default();
        let mut streamed = 0;
        let a = run_sweep(&d, &small_spec(), &control, |rows| streamed += rows.len()).unwrap();
        assert_eq!(streamed, 9);
        assert_eq!(a.evaluated, 9);
        assert_eq!(control.done.load(Ordering::Relaxed), 9);
        let b = run_sweep(&d, &small_spec(), &SweepControl::default(), |_| {}).unwrap();
        assert_eq!(a, b);
        for w in a.best.windows(2) {
            assert!(w[0].metrics().unwrap().score >= w[1].metrics().unwrap().score);
        }
        // Each kept row is exactly what a single run of that point gives.
        let g = Grid::new(&d, &small_spec()).unwrap();
        if let Some(r) = a.best.first() {
            assert_eq!(g.evaluate(&r.values), r.outcome);
        }
    }

    #[test]
    fn metrics_are_saved_by_their_output_keys_in_json_and_ron() {
        let m = Metrics {
            values: [49312.5, 0.5, 14.25, 12000.0, 0.05, -1.5, 0.0],
            oscillating: false,
            passes: true,
            valid: true,
            objective: 49312.5,
            score: 49312.5,
        };
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(
            json,
            "{\"work_j\":49312.5,\"work_ratio\":0.5,\"peak_g\":14.25,\"peak_pressure_pa\":12000.0,\
             \"end_height_m\":0.05,\"end_velocity_mps\":-1.5,\"time_above_threshold_s\":0.0,\
             \"oscillating\":false,\"passes\":true,\"valid\":true,\"objective\":49312.5,\
             \"score\":49312.5}"
        );
        assert_eq!(serde_json::from_str::<Metrics>(&json).unwrap(), m);
        let ron = ron::to_string(&m).unwrap();
        assert!(ron.starts_with("(work_j:49312.5,"), "{ron}");
        assert_eq!(ron::from_str::<Metrics>(&ron).unwrap(), m);
        // A missing output is an error that names it.
        let e =
            serde_json::from_str::<Metrics>(&json.replace("\"peak_g\":14.25,", "")).unwrap_err();
        assert!(e.to_string().contains("peak_g"), "{e}");
    }

    #[test]
    fn cancel_stops_early() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let control = SweepControl::default();
        control.cancel.store(true, Ordering::Relaxed);
        let r = run_sweep(&d, &small_spec(), &control, |_| {}).unwrap();
        assert!(r.cancelled);
        assert_eq!(r.evaluated, 0);
    }

    #[test]
    fn bad_specs_are_refused() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let mut s = small_spec();
        s.parameters[0].values = Values::Range {
            lower: 1.0,
            upper: 2.0,
            points: 0,
        };
        assert!(matches!(
            Grid::new(&d, &s),
            Err(SweepError::BadValues { index: 0, .. })
        ));
        let mut s = small_spec();
        s.parameters[0].values = Values::Range {
            lower: 1.0,
            upper: 2.0,
            points: usize::MAX,
        };
        assert!(matches!(
            Grid::new(&d, &s),
            Err(SweepError::BadValues { index: 0, .. })
        ));
        let mut s = small_spec();
        s.parameters[1].path = "bags[nose].vents[burst].area_m2".into();
        assert!(matches!(
            Grid::new(&d, &s),
            Err(SweepError::NoMatch { index: 1, .. })
        ));
        let mut s = small_spec();
        s.parameters[1].path = "bags[*].vents[burst].colour".into();
        assert!(matches!(
            Grid::new(&d, &s),
            Err(SweepError::Path { index: 1, .. })
        ));
        assert!(Grid::new(&d, &SweepSpec::default()).is_err());
    }

    #[test]
    fn lid_min_above_max_counts_as_an_invalid_design() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let spec = SweepSpec {
            parameters: vec![SweepParameter {
                path: "bags[*].vents[lid].min_pressure_pa".into(),
                values: Values::List(vec![12_000.0]),
                split: Split::Each,
            }],
            ..SweepSpec::default()
        };
        let r = run_sweep(&d, &spec, &SweepControl::default(), |_| {}).unwrap();
        assert_eq!(r.invalid_designs, 1);
        assert_eq!(r.valid, 0);
    }
}
