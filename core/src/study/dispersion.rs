//! Landing dispersion: Monte-Carlo (or Latin-hypercube) runs of one design with dispersed
//! inputs, and the probability that it meets each criterion.
//!
//! A [`DispersionSpec`] (a RON sidecar beside the design, like the sweep's) gives each
//! dispersed input as a [`crate::document::param`] path with a [`Distribution`]; the sampler
//! ([`crate::study::sampling`]) draws sample `i` from its own keyed stream, so any subset of
//! the samples (a shard, one sample) reproduces the same values. The samples run in parallel
//! in chunks of [`CHUNK`] with a progress counter and a cancel flag; the results are kept in
//! sample order, so they do not depend on the number of threads.
//!
//! # What is kept
//!
//! Per sample, one `f64` per [`Output`] (7), one `u64` bit mask of the failed criteria and a
//! status byte: 65 bytes, 65 MB for 10⁶ samples. The inputs are not stored: they are drawn
//! again from the sampler when the sensitivities and the worst samples are computed. Keeping
//! the values (rather than a quantile sketch) makes the percentiles and Spearman's
//! coefficients exact and shards mergeable bit for bit ([`merge`]).
//!
//! # Results ([`analyse`])
//!
//! Per criterion (each `Check` the design's criteria produce, the DRI's when
//! `criteria.max_dri` is set, and `all`, any of them): failures, probability, the Wilson 95 %
//! interval and the reliability demonstrated at 90 % confidence (one-sided Clopper–Pearson,
//! [`crate::study::stats`]). A sample whose design is invalid or whose run fails counts as a
//! failure of every criterion (conservative). Percentiles (1, 5, 50, 95, 99, Hyndman–Fan
//! type 7) of every output over the samples that ran; the running failure probability of `all`
//! with its Wilson band at N = 10, 20, 50, 100, … (the convergence); **Spearman rank
//! correlation** of every input with every output (with ties; not Sobol indices), inputs ranked
//! by `|ρ|` per output; the worst samples by a chosen output, each reproducible as a design
//! with [`Study::design`].
//!
//! The outputs are read through the output table ([`crate::run::outputs`]); its DRI is
//! computed from each run's trace with [`crate::physics::spine`] (the model of `sizing::crew`,
//! bag force per unit mass, held one damped period after the trace ends), so that this layer
//! does not need `sizing`.

use crate::document::design::{Criteria, Design};
use crate::document::param::{ParamPath, PathError, Split, set};
use crate::run::outputs;
use crate::run::simulation::{RunOptions, SimError, checks, simulate_with};
use crate::study::sampling::{Distribution, Sampler, Sampling};
use crate::study::stats::{
    Z95, clopper_pearson_upper, pearson, percentile_sorted, ranks, wilson_interval,
};
use crate::study::sweep::SweepControl;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::atomic::Ordering;
use thiserror::Error;

/// One dispersed input.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersedParameter {
    /// Parameter path, e.g. `impact.speed_mps` or `bags[*].vents[*].discharge`.
    pub path: String,
    /// Its distribution, in the path's unit.
    pub distribution: Distribution,
    /// How a value is written to several selected fields. Default `Each`.
    #[serde(default)]
    pub split: Split,
    /// Where the distribution comes from (a source, or "assumption: ..."). Default empty.
    #[serde(default)]
    pub description: String,
}

/// The output that ranks the worst samples (largest first).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Output {
    /// Peak deceleration (g). Default.
    #[default]
    PeakG,
    /// Peak gauge pressure (Pa).
    PeakPressure,
    /// End-of-stroke speed `|v_end|` (m/s).
    EndSpeed,
    /// Dynamic Response Index (–).
    Dri,
    /// Time above the g threshold (s).
    TimeAboveThreshold,
    /// Work done by the bags `W` (J).
    Work,
    /// End-of-stroke height (m).
    EndHeight,
}

impl Output {
    /// Every output, in the order a sample stores them.
    pub const ALL: [Output; 7] = [
        Output::PeakG,
        Output::PeakPressure,
        Output::EndSpeed,
        Output::Dri,
        Output::TimeAboveThreshold,
        Output::Work,
        Output::EndHeight,
    ];

    /// Its row of the output table.
    pub fn output(self) -> &'static outputs::Output {
        match self {
            Output::PeakG => &outputs::PEAK_G,
            Output::PeakPressure => &outputs::PEAK_PRESSURE,
            Output::EndSpeed => &outputs::END_SPEED,
            Output::Dri => &outputs::DRI,
            Output::TimeAboveThreshold => &outputs::TIME_ABOVE_THRESHOLD,
            Output::Work => &outputs::WORK,
            Output::EndHeight => &outputs::END_HEIGHT,
        }
    }

    /// JSON/CSV key (the output table's).
    pub fn key(self) -> &'static str {
        self.output().key
    }

    /// Unit (the output table's).
    pub fn unit(self) -> &'static str {
        self.output().unit
    }

    /// Position in a sample's outputs.
    pub fn index(self) -> usize {
        Output::ALL.iter().position(|o| *o == self).unwrap_or(0)
    }

    /// The output with this key.
    pub fn from_key(key: &str) -> Option<Output> {
        Output::ALL.into_iter().find(|o| o.key() == key)
    }

    /// The limit the criteria `c` set on it, for a histogram's limit line: the peak g, end
    /// speed, end height and time-above limits when set; the DRI's, else the usual 18
    /// ([`crate::physics::spine::DRI_LIMIT`], which the DRI is reported against); none for
    /// the peak pressure and the work.
    pub fn limit(self, c: &Criteria) -> Option<f64> {
        match self {
            Output::PeakG => c.max_g,
            Output::EndSpeed => c.max_end_speed_mps,
            Output::EndHeight => c.max_end_height_m,
            Output::TimeAboveThreshold => c.max_time_above_threshold_s,
            Output::Dri => Some(c.max_dri.unwrap_or(crate::physics::spine::DRI_LIMIT)),
            Output::PeakPressure | Output::Work => None,
        }
    }
}

/// A dispersion study. Saved as RON beside its design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DispersionSpec {
    /// Short name. Default empty.
    pub name: String,
    /// What is dispersed and why. Default empty.
    pub description: String,
    /// The base design, a path relative to the spec file (`None`: the caller supplies it).
    pub design: Option<String>,
    /// The dispersed inputs.
    pub parameters: Vec<DispersedParameter>,
    /// Number of samples. Default 1000.
    pub samples: u64,
    /// Seed of every stream. Default 1.
    pub seed: u64,
    /// Plain Monte Carlo or Latin hypercube. Default Monte Carlo.
    pub sampling: Sampling,
    /// Criteria replacing the design's, if given. Default `None`.
    pub criteria: Option<Criteria>,
    /// Integrator tolerance (replaces the design's). Default `None`: the design's.
    pub rtol: Option<f64>,
    /// What ranks the worst samples. Default peak g.
    pub worst_by: Output,
    /// How many worst samples to report. Default 10.
    pub keep_worst: usize,
}

impl Default for DispersionSpec {
    fn default() -> Self {
        Self {
            name: String::new(),
            description: String::new(),
            design: None,
            parameters: Vec::new(),
            samples: 1000,
            seed: 1,
            sampling: Sampling::MonteCarlo,
            criteria: None,
            rtol: None,
            worst_by: Output::PeakG,
            keep_worst: 10,
        }
    }
}

/// Most samples a study accepts.
pub const MAX_SAMPLES: u64 = 1 << 40;

/// Most criteria a study tracks (one bit each).
pub const MAX_CRITERIA: usize = 63;

/// A dispersion spec or shard set that cannot run or merge.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum DispersionError {
    /// A parameter path is wrong.
    #[error("parameters[{index}].path: {source}")]
    Path {
        /// Which parameter.
        index: usize,
        /// Why.
        source: PathError,
    },
    /// A path selects nothing in the base design.
    #[error("parameters[{index}].path: `{path}` selects no field of this design")]
    NoMatch {
        /// Which parameter.
        index: usize,
        /// The path.
        path: String,
    },
    /// A distribution's parameters are out of range.
    #[error("parameters[{index}].distribution.{field}: {reason}")]
    Distribution {
        /// Which parameter.
        index: usize,
        /// The distribution's field.
        field: String,
        /// Why.
        reason: String,
    },
    /// A bad sample count, shard, or an empty spec.
    #[error("{field}: {reason}")]
    Spec {
        /// The spec field (`samples`, `parameters`, `shard`, ...).
        field: String,
        /// Why.
        reason: String,
    },
    /// The base design does not run as given (its criteria cannot be read).
    #[error("the base design does not run: {0}")]
    Nominal(String),
    /// Shards that do not belong together.
    #[error("merge: {0}")]
    Merge(String),
}

/// How one sample came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Status {
    /// The run finished.
    Ran,
    /// The dispersed design failed validation.
    Invalid,
    /// The run failed (step cap, integrator).
    Failed,
}

/// One evaluated sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Sample index.
    pub index: u64,
    /// What happened.
    pub status: Status,
    /// The outputs in [`Output::ALL`] order (NaN when it did not run).
    pub outputs: [f64; 7],
    /// Bit `k` set: criterion `k` failed (every bit when it did not run).
    pub failed: u64,
    /// The validation or run error, when there was one.
    pub error: Option<String>,
}

/// A checked spec and its base design: draws and runs any sample.
#[derive(Clone, Debug)]
pub struct Study {
    base: Design,
    spec: DispersionSpec,
    paths: Vec<(ParamPath, Split)>,
    sampler: Sampler,
    criteria: Vec<String>,
}

/// The sampler of a spec (its distributions must be checked).
fn sampler_of(spec: &DispersionSpec) -> Sampler {
    Sampler::new(
        spec.parameters
            .iter()
            .map(|p| p.distribution.clone())
            .collect(),
        spec.samples,
        spec.seed,
        spec.sampling,
    )
}

/// Checks what can be checked without a design: the distributions and the sample count.
pub fn check_spec(spec: &DispersionSpec) -> Result<(), DispersionError> {
    if spec.parameters.is_empty() {
        return Err(DispersionError::Spec {
            field: "parameters".into(),
            reason: "the study disperses no parameters".into(),
        });
    }
    if spec.samples == 0 || spec.samples > MAX_SAMPLES {
        return Err(DispersionError::Spec {
            field: "samples".into(),
            reason: format!("must be 1 to {MAX_SAMPLES}, is {}", spec.samples),
        });
    }
    for (index, p) in spec.parameters.iter().enumerate() {
        p.distribution
            .check()
            .map_err(|(field, reason)| DispersionError::Distribution {
                index,
                field,
                reason,
            })?;
    }
    Ok(())
}

impl Study {
    /// Checks the spec against the base design and runs the base design once to learn its
    /// criteria.
    pub fn new(base: &Design, spec: &DispersionSpec) -> Result<Self, DispersionError> {
        check_spec(spec)?;
        let mut base = base.clone();
        if let Some(c) = &spec.criteria {
            base.criteria = c.clone();
        }
        if let Some(r) = spec.rtol {
            base.solver.rtol = r;
        }
        let mut paths = Vec::new();
        for (index, p) in spec.parameters.iter().enumerate() {
            let path = ParamPath::parse(&p.path)
                .map_err(|source| DispersionError::Path { index, source })?;
            if path.values(&base).is_empty() {
                return Err(DispersionError::NoMatch {
                    index,
                    path: p.path.clone(),
                });
            }
            paths.push((path, p.split));
        }
        let nominal = simulate_with(&base, RunOptions { trace: false })
            .map_err(|e| DispersionError::Nominal(e.to_string()))?;
        let mut criteria: Vec<String> = checks(&base, &nominal.summary)
            .into_iter()
            .map(|c| c.key)
            .collect();
        if base.criteria.max_dri.is_some() {
            criteria.push("max_dri".into());
        }
        if criteria.len() > MAX_CRITERIA {
            return Err(DispersionError::Spec {
                field: "criteria".into(),
                reason: format!("more than {MAX_CRITERIA} criteria"),
            });
        }
        Ok(Self {
            sampler: sampler_of(spec),
            base,
            spec: spec.clone(),
            paths,
            criteria,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> u64 {
        self.spec.samples
    }

    /// True when there are no samples (never, once built).
    pub fn is_empty(&self) -> bool {
        self.spec.samples == 0
    }

    /// The criteria keys, in bit order.
    pub fn criteria(&self) -> &[String] {
        &self.criteria
    }

    /// The spec.
    pub fn spec(&self) -> &DispersionSpec {
        &self.spec
    }

    /// The base design (with the spec's criteria and tolerance).
    pub fn base(&self) -> &Design {
        &self.base
    }

    /// Sample `index`'s input values, in the spec's order.
    pub fn inputs(&self, index: u64) -> Vec<f64> {
        self.sampler.values(index)
    }

    /// Sample `index` as a design: the base with its input values written in.
    pub fn design(&self, index: u64) -> Design {
        let mut d = self.base.clone();
        for ((path, split), v) in self.paths.iter().zip(self.inputs(index)) {
            set(&mut d, path, v, *split);
        }
        d
    }

    /// Runs sample `index`.
    pub fn evaluate(&self, index: u64) -> Sample {
        let d = self.design(index);
        let all = if self.criteria.is_empty() {
            0
        } else {
            u64::MAX >> (64 - self.criteria.len())
        };
        let not_run = |status, error: String| Sample {
            index,
            status,
            outputs: [f64::NAN; 7],
            failed: all,
            error: Some(error),
        };
        match simulate_with(&d, RunOptions { trace: true }) {
            Ok(run) => {
                let s = &run.summary;
                let values = Output::ALL
                    .map(|o| o.output().read_run(s, Some(&run.trace)).unwrap_or(f64::NAN));
                let dri = values[Output::Dri.index()];
                let mut failed = 0u64;
                for (k, key) in self.criteria.iter().enumerate() {
                    let passed = if key == "max_dri" {
                        d.criteria
                            .max_dri
                            .is_some_and(|limit| dri.is_finite() && dri <= limit)
                    } else {
                        s.checks.iter().any(|c| &c.key == key && c.passed)
                    };
                    if !passed {
                        failed |= 1 << k;
                    }
                }
                Sample {
                    index,
                    status: Status::Ran,
                    outputs: values,
                    failed,
                    error: None,
                }
            }
            Err(SimError::Invalid(p)) => not_run(
                Status::Invalid,
                p.0.first()
                    .map(ToString::to_string)
                    .unwrap_or_else(|| p.to_string()),
            ),
            Err(e) => not_run(Status::Failed, e.to_string()),
        }
    }
}

/// How many error messages a part keeps (the first ones, by sample index).
pub const KEEP_ERRORS: usize = 10;

/// The raw results of a contiguous range of samples: what a shard writes and [`merge`] reads.
/// Outputs of samples that did not run are NaN in memory and `null` in JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DispersionPart {
    /// The spec (with the sample count and seed actually used).
    pub spec: DispersionSpec,
    /// The criteria keys, in bit order.
    pub criteria: Vec<String>,
    /// First sample index.
    pub start: u64,
    /// Samples evaluated (from `start`, contiguous).
    pub evaluated: u64,
    /// True when cancelled before the end of its range.
    pub cancelled: bool,
    /// Per output (in [`Output::ALL`] order), one value per sample.
    #[serde(with = "nan_columns")]
    pub outputs: Vec<Vec<f64>>,
    /// Per sample, the failed-criteria bit mask.
    pub failed: Vec<u64>,
    /// Per sample, its status.
    pub status: Vec<Status>,
    /// The first [`KEEP_ERRORS`] errors, `(sample index, message)`.
    pub errors: Vec<(u64, String)>,
}

/// Serialises columns of `f64` with NaN as `null` (JSON has no NaN).
mod nan_columns {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(cols: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        let c: Vec<Vec<Option<f64>>> = cols
            .iter()
            .map(|c| c.iter().map(|v| v.is_finite().then_some(*v)).collect())
            .collect();
        c.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let c: Vec<Vec<Option<f64>>> = Vec::deserialize(d)?;
        Ok(c.into_iter()
            .map(|c| c.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
            .collect())
    }
}

impl DispersionPart {
    fn empty(study: &Study, start: u64) -> Self {
        Self {
            spec: study.spec.clone(),
            criteria: study.criteria.clone(),
            start,
            evaluated: 0,
            cancelled: false,
            outputs: vec![Vec::new(); Output::ALL.len()],
            failed: Vec::new(),
            status: Vec::new(),
            errors: Vec::new(),
        }
    }

    fn push(&mut self, s: Sample) {
        for (col, v) in self.outputs.iter_mut().zip(s.outputs) {
            col.push(v);
        }
        self.failed.push(s.failed);
        self.status.push(s.status);
        if let Some(e) = s.error
            && self.errors.len() < KEEP_ERRORS
        {
            self.errors.push((s.index, e));
        }
        self.evaluated += 1;
    }
}

/// Samples per chunk: progress, streaming and cancellation happen between chunks.
pub const CHUNK: u64 = 512;

/// The sample range of shard `shard` of `count` (0-based) out of `samples`:
/// `[⌊shard·samples/count⌋, ⌊(shard+1)·samples/count⌋)`.
pub fn shard_range(
    samples: u64,
    shard: u64,
    count: u64,
) -> Result<std::ops::Range<u64>, DispersionError> {
    if count == 0 || shard >= count {
        return Err(DispersionError::Spec {
            field: "shard".into(),
            reason: format!("shard {shard} of {count}: need 0 <= I < N"),
        });
    }
    let at = |k: u64| (k as u128 * samples as u128 / count as u128) as u64;
    Ok(at(shard)..at(shard + 1))
}

/// Runs the samples `range` of a study on the rayon pool, calling `on_chunk` with each
/// finished chunk (in sample order); `control.done` counts the samples done.
pub fn run_range(
    study: &Study,
    range: std::ops::Range<u64>,
    control: &SweepControl,
    mut on_chunk: impl FnMut(&[Sample]),
) -> DispersionPart {
    let mut part = DispersionPart::empty(study, range.start);
    let mut start = range.start;
    while start < range.end {
        if control.cancel.load(Ordering::Relaxed) {
            part.cancelled = true;
            break;
        }
        let end = (start + CHUNK).min(range.end);
        let chunk: Vec<Sample> = (start..end)
            .into_par_iter()
            .map(|i| study.evaluate(i))
            .collect();
        on_chunk(&chunk);
        for s in chunk {
            part.push(s);
        }
        control
            .done
            .store(part.evaluated as usize, Ordering::Relaxed);
        start = end;
    }
    part
}

/// Joins parts of one study into one (they must share the spec and criteria and cover a
/// contiguous range once they are sorted by `start`).
pub fn merge(mut parts: Vec<DispersionPart>) -> Result<DispersionPart, DispersionError> {
    parts.sort_by_key(|p| p.start);
    let mut iter = parts.into_iter();
    let Some(mut out) = iter.next() else {
        return Err(DispersionError::Merge("no parts".into()));
    };
    for p in iter {
        if p.spec != out.spec || p.criteria != out.criteria {
            return Err(DispersionError::Merge(format!(
                "the part starting at sample {} is of another study (spec or criteria differ)",
                p.start
            )));
        }
        let next = out.start + out.evaluated;
        if p.start != next {
            return Err(DispersionError::Merge(format!(
                "samples {next}..{} are missing or overlap (next part starts at {})",
                p.start.max(next),
                p.start
            )));
        }
        for (a, b) in out.outputs.iter_mut().zip(p.outputs) {
            a.extend(b);
        }
        out.failed.extend(p.failed);
        out.status.extend(p.status);
        out.errors.extend(p.errors);
        out.errors.truncate(KEEP_ERRORS);
        out.evaluated += p.evaluated;
        out.cancelled |= p.cancelled;
    }
    Ok(out)
}

/// The statistics of one criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriterionStats {
    /// Criterion key (`max_g`, ..., or `all`).
    pub key: String,
    /// Samples that failed it.
    pub failures: u64,
    /// `failures / samples`.
    pub probability: f64,
    /// Wilson 95 % interval of the probability.
    pub interval: [f64; 2],
    /// One-sided 90 % Clopper–Pearson upper bound on the probability.
    pub upper_90: f64,
    /// Reliability demonstrated at 90 % confidence, `1 − upper_90`.
    pub reliability_90: f64,
}

impl CriterionStats {
    fn new(key: &str, failures: u64, n: u64) -> Self {
        let (lo, hi) = wilson_interval(failures, n, Z95);
        let upper = clopper_pearson_upper(failures, n, 0.9);
        Self {
            key: key.to_owned(),
            failures,
            probability: if n > 0 {
                failures as f64 / n as f64
            } else {
                0.0
            },
            interval: [lo, hi],
            upper_90: upper,
            reliability_90: 1.0 - upper,
        }
    }
}

/// Percentiles and range of one output over the samples that ran.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputStats {
    /// Unit.
    pub unit: String,
    /// Samples with a finite value.
    pub count: u64,
    /// Mean.
    pub mean: Option<f64>,
    /// Smallest value.
    pub min: Option<f64>,
    /// 1st percentile.
    pub p1: Option<f64>,
    /// 5th percentile.
    pub p5: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
    /// 99th percentile.
    pub p99: Option<f64>,
    /// Largest value.
    pub max: Option<f64>,
}

/// The running failure probability of `all` after the first `n` samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergencePoint {
    /// Samples so far.
    pub n: u64,
    /// Failures among them.
    pub failures: u64,
    /// `failures / n`.
    pub probability: f64,
    /// Wilson 95 % band.
    pub interval: [f64; 2],
}

/// One input's rank correlation with an output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// The input's path.
    pub path: String,
    /// Spearman's `ρ` (`None` when the input or output is constant).
    pub rho: Option<f64>,
}

/// The inputs ranked by `|ρ|` for one output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// Output key.
    pub output: String,
    /// The inputs, largest `|ρ|` first (ties by spec order).
    pub inputs: Vec<Correlation>,
}

/// One of the worst samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorstSample {
    /// Sample index (rebuild it with [`Study::design`]).
    pub index: u64,
    /// Its inputs by path.
    pub inputs: BTreeMap<String, f64>,
    /// Its outputs by key.
    pub outputs: BTreeMap<String, f64>,
    /// The criteria it failed.
    pub failed: Vec<String>,
}

/// The result of a dispersion study (or of merged shards).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DispersionReport {
    /// The spec's name.
    pub name: String,
    /// Samples evaluated.
    pub samples: u64,
    /// Samples in the spec.
    pub planned: u64,
    /// Seed.
    pub seed: u64,
    /// Sampling method.
    pub sampling: Sampling,
    /// True when cancelled before the end.
    pub cancelled: bool,
    /// Samples that ran.
    pub ran: u64,
    /// Samples whose design was invalid.
    pub invalid_designs: u64,
    /// Samples whose run failed.
    pub failed_runs: u64,
    /// Per criterion, then `all`.
    pub criteria: Vec<CriterionStats>,
    /// Per output key.
    pub percentiles: BTreeMap<String, OutputStats>,
    /// The running failure probability of `all`.
    pub convergence: Vec<ConvergencePoint>,
    /// Per output, the inputs ranked by Spearman's `|ρ|`.
    pub sensitivity: Vec<Sensitivity>,
    /// Which output ranks the worst samples.
    pub worst_by: String,
    /// The worst samples, largest `worst_by` first (ties by index).
    pub worst: Vec<WorstSample>,
    /// The first errors, `(sample index, message)`.
    pub errors: Vec<(u64, String)>,
}

/// The checkpoints of the convergence plot: 1, 2, 5 × 10^k up to `n`, and `n`.
pub fn checkpoints(n: u64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut decade = 10u64;
    'outer: loop {
        for m in [1, 2, 5] {
            let Some(c) = decade.checked_mul(m) else {
                break 'outer;
            };
            if c >= n {
                break 'outer;
            }
            out.push(c);
        }
        match decade.checked_mul(10) {
            Some(d) => decade = d,
            None => break,
        }
    }
    if n > 0 {
        out.push(n);
    }
    out
}

/// The statistics of a part (a whole study, or merged shards: the part must start at sample
/// 0 for the convergence to mean "the first N").
pub fn analyse(part: &DispersionPart) -> Result<DispersionReport, DispersionError> {
    check_spec(&part.spec)?;
    let spec = &part.spec;
    let n = part.evaluated;
    let count = |s: Status| part.status.iter().filter(|x| **x == s).count() as u64;
    // Criteria.
    let all_bit = |f: u64| f != 0;
    let mut criteria: Vec<CriterionStats> = part
        .criteria
        .iter()
        .enumerate()
        .map(|(k, key)| {
            let fails = part.failed.iter().filter(|f| *f & (1 << k) != 0).count() as u64;
            CriterionStats::new(key, fails, n)
        })
        .collect();
    let all_fails = part
        .failed
        .iter()
        .zip(&part.status)
        .filter(|(f, s)| all_bit(**f) || **s != Status::Ran)
        .count() as u64;
    criteria.push(CriterionStats::new("all", all_fails, n));
    // Convergence of `all`.
    let mut convergence = Vec::new();
    let mut running = 0u64;
    let marks = checkpoints(n);
    let mut next = marks.iter().peekable();
    for (i, (f, s)) in part.failed.iter().zip(&part.status).enumerate() {
        if all_bit(*f) || *s != Status::Ran {
            running += 1;
        }
        let seen = i as u64 + 1;
        if next.peek().is_some_and(|m| **m == seen) {
            next.next();
            let (lo, hi) = wilson_interval(running, seen, Z95);
            convergence.push(ConvergencePoint {
                n: seen,
                failures: running,
                probability: running as f64 / seen as f64,
                interval: [lo, hi],
            });
        }
    }
    // Percentiles.
    let mut percentiles = BTreeMap::new();
    for (o, col) in Output::ALL.iter().zip(&part.outputs) {
        let mut v: Vec<f64> = col.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| percentile_sorted(&v, p);
        percentiles.insert(
            o.key().to_owned(),
            OutputStats {
                unit: o.unit().to_owned(),
                count: v.len() as u64,
                mean: (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64),
                min: v.first().copied(),
                p1: q(0.01),
                p5: q(0.05),
                p50: q(0.5),
                p95: q(0.95),
                p99: q(0.99),
                max: v.last().copied(),
            },
        );
    }
    // Sensitivity, over the samples whose every output is finite.
    let sampler = sampler_of(spec);
    let keep: Vec<usize> = (0..n as usize)
        .filter(|&i| part.outputs.iter().all(|c| c[i].is_finite()))
        .collect();
    let inputs: Vec<Vec<f64>> = {
        let mut cols = vec![Vec::with_capacity(keep.len()); sampler.dimensions()];
        for &i in &keep {
            for (c, v) in cols.iter_mut().zip(sampler.values(part.start + i as u64)) {
                c.push(v);
            }
        }
        cols
    };
    // Spearman's ρ is Pearson's of the ranks (stats::spearman); each column is ranked once.
    let input_ranks: Vec<Vec<f64>> = inputs.iter().map(|c| ranks(c)).collect();
    let mut sensitivity = Vec::new();
    for (o, col) in Output::ALL.iter().zip(&part.outputs) {
        let y: Vec<f64> = keep.iter().map(|&i| col[i]).collect();
        let yr = ranks(&y);
        let mut list: Vec<(usize, Correlation)> = spec
            .parameters
            .iter()
            .enumerate()
            .map(|(k, p)| {
                (
                    k,
                    Correlation {
                        path: p.path.clone(),
                        rho: pearson(&input_ranks[k], &yr),
                    },
                )
            })
            .collect();
        list.sort_by(|a, b| {
            let (x, y) = (
                a.1.rho.map_or(-1.0, f64::abs),
                b.1.rho.map_or(-1.0, f64::abs),
            );
            y.total_cmp(&x).then(a.0.cmp(&b.0))
        });
        sensitivity.push(Sensitivity {
            output: o.key().to_owned(),
            inputs: list.into_iter().map(|(_, c)| c).collect(),
        });
    }
    // Worst samples.
    let by = spec.worst_by.index();
    let mut order: Vec<usize> = (0..n as usize)
        .filter(|&i| part.outputs[by][i].is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        part.outputs[by][b]
            .total_cmp(&part.outputs[by][a])
            .then(a.cmp(&b))
    });
    let worst = order
        .into_iter()
        .take(spec.keep_worst)
        .map(|i| {
            let index = part.start + i as u64;
            WorstSample {
                index,
                inputs: spec
                    .parameters
                    .iter()
                    .map(|p| p.path.clone())
                    .zip(sampler.values(index))
                    .collect(),
                outputs: Output::ALL
                    .iter()
                    .map(|o| (o.key().to_owned(), part.outputs[o.index()][i]))
                    .collect(),
                failed: part
                    .criteria
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| part.failed[i] & (1 << k) != 0)
                    .map(|(_, c)| c.clone())
                    .collect(),
            }
        })
        .collect();
    Ok(DispersionReport {
        name: spec.name.clone(),
        samples: n,
        planned: spec.samples,
        seed: spec.seed,
        sampling: spec.sampling,
        cancelled: part.cancelled || n < spec.samples,
        ran: count(Status::Ran),
        invalid_designs: count(Status::Invalid),
        failed_runs: count(Status::Failed),
        criteria,
        percentiles,
        convergence,
        sensitivity,
        worst_by: spec.worst_by.key().to_owned(),
        worst,
        errors: part.errors.clone(),
    })
}

/// Runs a whole study: every sample, then [`analyse`].
pub fn run_dispersion(
    base: &Design,
    spec: &DispersionSpec,
    control: &SweepControl,
    on_chunk: impl FnMut(&[Sample]),
) -> Result<DispersionReport, DispersionError> {
    let study = Study::new(base, spec)?;
    let part = run_range(&study, 0..study.len(), control, on_chunk);
    analyse(&part)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;

    fn spec(samples: u64, sampling: Sampling) -> DispersionSpec {
        DispersionSpec {
            parameters: vec![
                DispersedParameter {
                    path: "impact.speed_mps".into(),
                    distribution: Distribution::Normal {
                        mean: 12.0,
                        std_dev: 0.8,
                    },
                    split: Split::Each,
                    description: String::new(),
                },
                DispersedParameter {
                    path: "payload.mass_kg".into(),
                    distribution: Distribution::Uniform {
                        lower: 500.0,
                        upper: 600.0,
                    },
                    split: Split::Each,
                    description: String::new(),
                },
            ],
            samples,
            seed: 5,
            sampling,
            rtol: Some(1e-5),
            keep_worst: 3,
            ..DispersionSpec::default()
        }
    }

    fn base() -> Design {
        preset("tl-stream-2524.ron").unwrap().unwrap()
    }

    #[test]
    fn shards_merge_into_exactly_the_single_run() {
        let s = spec(300, Sampling::LatinHypercube);
        let single = run_dispersion(&base(), &s, &SweepControl::default(), |_| {}).unwrap();
        let study = Study::new(&base(), &s).unwrap();
        let parts: Vec<DispersionPart> = (0..4)
            .rev()
            .map(|k| {
                let r = shard_range(300, k, 4).unwrap();
                let p = run_range(&study, r, &SweepControl::default(), |_| {});
                // Through JSON, as the shards' files go.
                let text = serde_json::to_string(&p).unwrap();
                serde_json::from_str(&text).unwrap()
            })
            .collect();
        let merged = analyse(&merge(parts).unwrap()).unwrap();
        assert_eq!(merged, single);
        assert_eq!(single.samples, 300);
        assert_eq!(single.criteria.last().unwrap().key, "all");
        assert_eq!(single.convergence.last().unwrap().n, 300);
        // Speed drives the peak g more than mass does on this range (both positively).
        let g = single
            .sensitivity
            .iter()
            .find(|s| s.output == "peak_g")
            .unwrap();
        assert_eq!(g.inputs[0].path, "impact.speed_mps");
        assert!(g.inputs[0].rho.unwrap() > 0.5, "{g:?}");
    }

    #[test]
    fn result_does_not_depend_on_the_thread_count() {
        let s = spec(64, Sampling::MonteCarlo);
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| run_dispersion(&base(), &s, &SweepControl::default(), |_| {}))
            .unwrap();
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| run_dispersion(&base(), &s, &SweepControl::default(), |_| {}))
            .unwrap();
        assert_eq!(one, two);
    }

    #[test]
    fn worst_sample_reproduces_as_a_design() {
        let s = spec(40, Sampling::MonteCarlo);
        let r = run_dispersion(&base(), &s, &SweepControl::default(), |_| {}).unwrap();
        let study = Study::new(&base(), &s).unwrap();
        let w = &r.worst[0];
        let d = study.design(w.index);
        assert_eq!(d.payload.mass_kg, w.inputs["payload.mass_kg"]);
        let run = crate::simulate(&d).unwrap();
        assert_eq!(run.summary.peak_g, w.outputs["peak_g"]);
        assert!(
            r.worst
                .windows(2)
                .all(|p| p[0].outputs["peak_g"] >= p[1].outputs["peak_g"])
        );
    }

    #[test]
    fn failures_are_counted_per_criterion_and_invalid_designs_fail_all() {
        // Mass from a list with a negative value: a third of the designs are invalid.
        let mut s = spec(60, Sampling::LatinHypercube);
        s.parameters[1].distribution = Distribution::List(vec![-1.0, 550.0, 600.0]);
        let r = run_dispersion(&base(), &s, &SweepControl::default(), |_| {}).unwrap();
        assert_eq!(r.invalid_designs, 20);
        let all = r.criteria.last().unwrap();
        assert!(all.failures >= 20);
        assert!(r.criteria.iter().all(|c| c.failures >= 20));
        assert_eq!(r.percentiles["peak_g"].count, 40);
        assert!(!r.errors.is_empty());
    }

    #[test]
    fn cancel_stops_early_and_bad_specs_are_refused() {
        let control = SweepControl::default();
        control.cancel.store(true, Ordering::Relaxed);
        let r = run_dispersion(&base(), &spec(10, Sampling::MonteCarlo), &control, |_| {}).unwrap();
        assert!(r.cancelled);
        assert_eq!(r.samples, 0);
        let mut s = spec(10, Sampling::MonteCarlo);
        s.parameters[0].distribution = Distribution::Normal {
            mean: 12.0,
            std_dev: -1.0,
        };
        let e = Study::new(&base(), &s).unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameters[0].distribution.std_dev: must be positive, is -1"
        );
        let mut s = spec(10, Sampling::MonteCarlo);
        s.parameters[1].path = "payload.colour".into();
        assert!(matches!(
            Study::new(&base(), &s),
            Err(DispersionError::Path { index: 1, .. })
        ));
        let mut s = spec(0, Sampling::MonteCarlo);
        assert!(Study::new(&base(), &s).is_err());
        s.samples = 5;
        s.parameters[0].path = "impact.height_m".into();
        assert!(matches!(
            Study::new(&base(), &s),
            Err(DispersionError::NoMatch { index: 0, .. })
        ));
        assert!(shard_range(10, 3, 3).is_err());
    }

    #[test]
    fn shard_ranges_tile_the_samples_and_merge_refuses_gaps() {
        let mut next = 0;
        for k in 0..7 {
            let r = shard_range(100, k, 7).unwrap();
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, 100);
        let s = spec(20, Sampling::MonteCarlo);
        let study = Study::new(&base(), &s).unwrap();
        let a = run_range(&study, 0..5, &SweepControl::default(), |_| {});
        let c = run_range(&study, 10..20, &SweepControl::default(), |_| {});
        assert!(matches!(merge(vec![a, c]), Err(DispersionError::Merge(_))));
    }

    #[test]
    fn checkpoints_are_logarithmic() {
        assert_eq!(checkpoints(230), vec![10, 20, 50, 100, 200, 230]);
        assert_eq!(checkpoints(5), vec![5]);
        assert_eq!(checkpoints(1000), vec![10, 20, 50, 100, 200, 500, 1000]);
    }

    #[test]
    fn dri_matches_the_crew_module() {
        let d = base();
        let run = crate::simulate(&d).unwrap();
        let ours = Output::Dri
            .output()
            .read_run(&run.summary, Some(&run.trace));
        assert_eq!(ours, Some(crate::sizing::crew::dri(&run)));
    }

    #[test]
    fn the_tl_stream_preset_runs_and_states_its_sources() {
        let spec: DispersionSpec = crate::document::io::parse(
            include_str!("../../../presets/tl-stream-dispersion.ron"),
            crate::document::io::Format::Ron,
            Some("tl-stream-dispersion.ron"),
        )
        .unwrap();
        assert!(spec.parameters.iter().all(|p| p.description.len() > 40));
        let d = preset(spec.design.as_deref().unwrap()).unwrap().unwrap();
        let study = Study::new(&d, &spec).unwrap();
        // A few samples run, each in range.
        for i in [0, 4999, 9999] {
            let v = study.inputs(i);
            assert!(
                (10.2..=13.8).contains(&v[0]) && (450.0..=600.0).contains(&v[1]),
                "{v:?}"
            );
            assert_eq!(study.evaluate(i).status, Status::Ran);
        }
        let alt = ParamPath::parse("environment.ambient.altitude_m").unwrap();
        assert_eq!(alt.values(&study.design(0)), vec![study.inputs(0)[3]]);
    }
}
