//! The studies over many runs — `airbag.sweep`, `airbag.dispersion`,
//! `airbag.landing_envelope` — and the weight budget, each the core's, with the GIL released
//! while they run. On the default pool a keyboard interrupt (Ctrl-C, a notebook's stop
//! button) is read between the chunks of a sweep or a dispersion: the study stops there and
//! the interrupt is raised.

use crate::design::PyDesign;
use crate::errors::{Error, Result, guard};
use airbag_core::Design;
use airbag_core::document::io::{self, Format, LoadError};
use airbag_core::study::dispersion::{DispersionSpec, Output, Status, Study, analyse, run_range};
use airbag_core::study::landing_envelope::{
    EnvelopeControl, LandingEnvelopeError, LandingEnvelopeSpec, run_landing_envelope,
};
use airbag_core::study::sweep::{Outcome, SweepControl, SweepSpec, run_sweep};
use numpy::{PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::Ordering;

/// A spec read from text: `format` is `"ron"` or `"json"`, `source` the file it came from.
fn parse_spec<T: DeserializeOwned>(text: &str, format: &str, source: Option<&str>) -> Result<T> {
    let f = if format == "json" {
        Format::Json
    } else {
        Format::Ron
    };
    io::parse(text, f, source).map_err(|e| Error::Study(e.to_string()))
}

/// The base design: the one given, else the file the spec names (relative to the spec's
/// file). It must be valid.
fn base_design(
    given: Option<&PyDesign>,
    named: Option<&str>,
    source: Option<&str>,
) -> Result<Design> {
    let d = match (given, named) {
        (Some(d), _) => d.design.clone(),
        (None, Some(file)) => {
            let dir = source
                .and_then(|s| Path::new(s).parent())
                .unwrap_or(Path::new("."));
            io::load_design(&dir.join(file)).map_err(|e| match e {
                LoadError::Io { .. } => Error::from(e),
                LoadError::Parse(p) => p.into(),
            })?
        }
        (None, None) => {
            return Err(Error::Study(
                "the spec names no base design (design: Some(\"file.ron\")): pass design=".into(),
            ));
        }
    };
    d.validate()?;
    Ok(d)
}

/// Runs `f` on a pool of `threads` (the global pool when `None`).
fn on_pool<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    match threads {
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| Error::Value(format!("threads={n}: {e}")))?
            .install(f)),
        None => Ok(f()),
    }
}

/// A keyboard interrupt waiting in Python, if any (taken: raise it).
fn pending_interrupt() -> Option<PyErr> {
    Python::attach(|py| py.check_signals().err())
}

/// Runs a sweep; returns a dict of its counts, every grid point's values and outcome as
/// arrays, and the best points' indices.
#[pyfunction]
#[pyo3(signature = (spec, format, source = None, design = None, threads = None))]
pub fn sweep<'py>(
    py: Python<'py>,
    spec: &str,
    format: &str,
    source: Option<&str>,
    design: Option<PyRef<'py, PyDesign>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let given = design.as_deref().cloned();
    let interrupt: Mutex<Option<PyErr>> = Mutex::new(None);
    let (spec, report, rows) = py.detach(|| {
        guard(|| {
            let spec: SweepSpec = parse_spec(spec, format, source)?;
            let base = base_design(given.as_ref(), spec.design.as_deref(), source)?;
            let control = SweepControl::default();
            let mut rows = Vec::new();
            let report = on_pool(threads, || {
                run_sweep(&base, &spec, &control, |chunk| {
                    rows.extend_from_slice(chunk);
                    if let Some(e) = pending_interrupt() {
                        control.cancel.store(true, Ordering::Relaxed);
                        if let Ok(mut slot) = interrupt.lock() {
                            *slot = Some(e);
                        }
                    }
                })
            })?
            .map_err(|e| Error::Study(e.to_string()))?;
            Ok((spec, report, rows))
        })
    })?;
    if let Some(e) = interrupt.into_inner().ok().flatten() {
        return Err(e);
    }
    let out = PyDict::new(py);
    let n = rows.len();
    let p = spec.parameters.len();
    let values: Vec<f64> = rows.iter().flat_map(|r| r.values.iter().copied()).collect();
    let values = numpy::ndarray::Array2::from_shape_vec((n, p), values)
        .map_err(|e| Error::Internal(e.to_string()))?;
    out.set_item("paths", &report.paths)?;
    out.set_item("values", values.to_pyarray(py))?;
    let metrics: Vec<_> = rows.iter().map(|r| r.metrics()).collect();
    let columns = PyDict::new(py);
    let names = airbag_core::study::sweep::Metrics::named;
    if let Some(first) = metrics.iter().flatten().next() {
        for (k, (key, _)) in names(first).iter().enumerate() {
            let col: Vec<f64> = metrics
                .iter()
                .map(|m| m.map_or(f64::NAN, |m| names(m)[k].1))
                .collect();
            columns.set_item(*key, PyArray1::from_vec(py, col))?;
        }
    }
    out.set_item("outputs", columns)?;
    let units = PyDict::new(py);
    for o in airbag_core::study::sweep::OUTPUTS {
        units.set_item(o.key, o.unit)?;
    }
    let objective_unit = airbag_core::study::measure::Measure::parse(spec.objective.measure().0)
        .map_or("–", |m| m.unit());
    units.set_item("objective", objective_unit)?;
    out.set_item("units", units)?;
    let flags = |f: fn(&airbag_core::study::sweep::Metrics) -> bool| -> Vec<bool> {
        metrics.iter().map(|m| m.is_some_and(f)).collect()
    };
    out.set_item("valid", PyArray1::from_vec(py, flags(|m| m.valid)))?;
    out.set_item("passes", PyArray1::from_vec(py, flags(|m| m.passes)))?;
    out.set_item(
        "oscillating",
        PyArray1::from_vec(py, flags(|m| m.oscillating)),
    )?;
    let status: Vec<&str> = rows
        .iter()
        .map(|r| match r.outcome {
            Outcome::Ran(_) => "ran",
            Outcome::Invalid(_) => "invalid",
            Outcome::Failed(_) => "failed",
        })
        .collect();
    out.set_item("status", status)?;
    let errors = PyDict::new(py);
    for r in &rows {
        if let Outcome::Invalid(e) | Outcome::Failed(e) = &r.outcome {
            errors.set_item(r.index, e)?;
        }
    }
    out.set_item("errors", errors)?;
    out.set_item(
        "best",
        report.best.iter().map(|r| r.index).collect::<Vec<_>>(),
    )?;
    for (k, v) in [
        ("total", report.total),
        ("evaluated", report.evaluated),
        ("valid_count", report.valid),
        ("invalid_designs", report.invalid_designs),
        ("failed_runs", report.failed_runs),
        ("oscillating_count", report.oscillating),
    ] {
        out.set_item(k, v)?;
    }
    out.set_item("objective", format!("{:?}", spec.objective))?;
    Ok(out)
}

/// Runs a dispersion study; returns a dict with the report (JSON text, the layout of
/// `airbag dispersion --json`), every sample's inputs, outputs, status and failed criteria.
#[pyfunction]
#[pyo3(signature = (spec, format, source = None, design = None, samples = None, seed = None, threads = None))]
#[allow(clippy::too_many_arguments)]
pub fn dispersion<'py>(
    py: Python<'py>,
    spec: &str,
    format: &str,
    source: Option<&str>,
    design: Option<PyRef<'py, PyDesign>>,
    samples: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let given = design.as_deref().cloned();
    let interrupt: Mutex<Option<PyErr>> = Mutex::new(None);
    let (study, part, report) = py.detach(|| {
        guard(|| {
            let mut spec: DispersionSpec = parse_spec(spec, format, source)?;
            if let Some(n) = samples {
                spec.samples = n;
            }
            if let Some(s) = seed {
                spec.seed = s;
            }
            let base = base_design(given.as_ref(), spec.design.as_deref(), source)?;
            let study = Study::new(&base, &spec).map_err(|e| Error::Study(e.to_string()))?;
            let control = SweepControl::default();
            let part = on_pool(threads, || {
                run_range(&study, 0..study.len(), &control, |_| {
                    if let Some(e) = pending_interrupt() {
                        control.cancel.store(true, Ordering::Relaxed);
                        if let Ok(mut slot) = interrupt.lock() {
                            *slot = Some(e);
                        }
                    }
                })
            })?;
            let report = analyse(&part).map_err(|e| Error::Study(e.to_string()))?;
            Ok((study, part, report))
        })
    })?;
    if let Some(e) = interrupt.into_inner().ok().flatten() {
        return Err(e);
    }
    let out = PyDict::new(py);
    let report_text = serde_json::to_string(&report).map_err(|e| Error::Internal(e.to_string()))?;
    out.set_item("report", report_text)?;
    let n = part.evaluated as usize;
    let paths: Vec<String> = study
        .spec()
        .parameters
        .iter()
        .map(|p| p.path.clone())
        .collect();
    let inputs: Vec<f64> = (0..part.evaluated)
        .flat_map(|i| study.inputs(part.start + i))
        .collect();
    let inputs: Bound<'py, PyArray2<f64>> =
        numpy::ndarray::Array2::from_shape_vec((n, paths.len()), inputs)
            .map_err(|e| Error::Internal(e.to_string()))?
            .to_pyarray(py);
    out.set_item("paths", paths)?;
    out.set_item("inputs", inputs)?;
    let outputs = PyDict::new(py);
    let units = PyDict::new(py);
    for (o, col) in Output::ALL.iter().zip(&part.outputs) {
        outputs.set_item(o.key(), PyArray1::from_slice(py, col))?;
        units.set_item(o.key(), o.unit())?;
    }
    out.set_item("outputs", outputs)?;
    out.set_item("units", units)?;
    let status: Vec<&str> = part
        .status
        .iter()
        .map(|s| match s {
            Status::Ran => "ran",
            Status::Invalid => "invalid",
            Status::Failed => "failed",
        })
        .collect();
    out.set_item("status", status)?;
    let failed = PyDict::new(py);
    for (k, key) in part.criteria.iter().enumerate() {
        let col: Vec<bool> = part.failed.iter().map(|f| f & (1 << k) != 0).collect();
        failed.set_item(key, PyArray1::from_vec(py, col))?;
    }
    out.set_item("failed", failed)?;
    Ok(out)
}

/// The landing envelope of a rigid-body design; returns its JSON text (the layout of
/// `airbag landing-envelope --json`).
#[pyfunction]
#[pyo3(signature = (design, spec, threads = None))]
pub fn landing_envelope(
    py: Python<'_>,
    design: PyRef<'_, PyDesign>,
    spec: &str,
    threads: Option<usize>,
) -> PyResult<String> {
    let d = design.design.clone();
    Ok(py.detach(|| {
        guard(|| {
            let spec: LandingEnvelopeSpec = parse_spec(spec, "json", None)?;
            let control = EnvelopeControl::default();
            let env = on_pool(threads, || {
                run_landing_envelope(&d, &spec, &control, |_| {})
            })?
            .map_err(|e| match e {
                LandingEnvelopeError::NoLanding => Error::at_path("landing", e.to_string()),
                LandingEnvelopeError::Spec(m) => Error::Study(m),
                LandingEnvelopeError::Design(s) => s.into(),
            })?;
            serde_json::to_string(&env).map_err(|e| Error::Internal(e.to_string()))
        })
    })?)
}

/// The weight budget of a design; returns its JSON text (the layout of
/// `airbag budget --json`).
#[pyfunction]
pub fn budget(design: PyRef<'_, PyDesign>) -> PyResult<String> {
    Ok(guard(|| {
        let r = airbag_core::sizing::budget::weight_budget(&design.design)?;
        Ok(r.to_json().to_string())
    })?)
}
