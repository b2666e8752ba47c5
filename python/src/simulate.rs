//! `airbag.simulate`: one run of a design, as `airbag simulate --json` runs it (the DRI
//! criterion appended), returned as plain Python data for the `Result` class of the
//! pure-Python layer.

use crate::design::{KeyStrings, PyDesign};
use crate::errors::{Error, Result, guard};
use crate::outputs::{Output, outputs, unit};
use crate::trace_columns::columns;
use airbag_core::{Design, Run};
use numpy::PyArray1;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::collections::HashMap;
use std::sync::Mutex;

/// The Python strings of the keys and units seen so far: a run of the same design reports
/// the same keys, and making each string anew was most of the conversion's cost.
static STRINGS: PyOnceLock<Mutex<HashMap<String, Py<PyString>>>> = PyOnceLock::new();

/// `text` as a Python string, made once per distinct text.
fn cached<'py>(py: Python<'py>, text: &str) -> Bound<'py, PyString> {
    let cache = STRINGS.get_or_init(py, || Mutex::new(HashMap::new()));
    let Ok(mut map) = cache.lock() else {
        return PyString::new(py, text);
    };
    if let Some(s) = map.get(text) {
        return s.bind(py).clone();
    }
    let s = PyString::new(py, text);
    map.insert(text.to_owned(), s.clone().unbind());
    s
}

/// Simulates `design` with a trace and appends the DRI check: what `airbag simulate` does
/// before it prints.
#[inline(never)]
pub fn run_design(design: &Design) -> Result<Run> {
    guard(|| {
        let mut run = airbag_core::simulate(design)?;
        airbag_core::sizing::crew::append_dri_check(design, &mut run);
        Ok(run)
    })
}

/// The Python strings of a run's output keys and units for `design`: those of its last run
/// when the keys are the same (they are, for the same design), else made anew and kept.
fn key_strings<'a>(
    py: Python<'_>,
    slot: &'a mut Option<KeyStrings>,
    outs: &[Output],
    run: &Run,
) -> PyResult<&'a KeyStrings> {
    let same = slot.as_ref().is_some_and(|k| {
        k.keys.len() == outs.len() && k.keys.iter().zip(outs).all(|(a, o)| *a == o.key)
    });
    if !same {
        let template = PyDict::new(py);
        let units = PyDict::new(py);
        let mut py_keys = Vec::with_capacity(outs.len());
        for o in outs {
            let key = cached(py, &o.key);
            template.set_item(&key, py.None())?;
            units.set_item(&key, cached(py, &unit(run, &o.key)))?;
            py_keys.push(key.unbind());
        }
        let units = py
            .import(intern!(py, "types"))?
            .getattr(intern!(py, "MappingProxyType"))?
            .call1((units,))?;
        *slot = Some(KeyStrings {
            keys: outs.iter().map(|o| o.key.clone()).collect(),
            py_keys,
            template: template.unbind(),
            units: units.unbind(),
        });
    }
    slot.as_ref()
        .ok_or_else(|| Error::Internal("no key strings".into()).into())
}

/// Simulates a design; returns the tuple ``(name, summary, units, passed, checks, warnings,
/// end_reason, trace)``: ``summary`` a new dict of key → value, ``units`` a read-only
/// mapping of key → unit (shared by the runs of the design), ``checks`` as
/// ``(key, label, value, limit, unit, passed)`` tuples, ``trace`` ``None`` or
/// ``(key, unit, label, array)`` tuples.
#[pyfunction]
#[pyo3(signature = (design, trace = false))]
pub fn simulate<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDesign>,
    trace: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let d = &design.get().design;
    let run = py.detach(|| run_design(d))?;
    let outs = outputs(d, &run);
    let mut lock = design
        .get()
        .strings
        .lock()
        .map_err(|_| Error::Internal("a design's string cache is poisoned".into()))?;
    let k = key_strings(py, &mut lock, &outs, &run)?;
    // A copy of the template has every key in place: setting a value replaces, never grows.
    let summary = k.template.bind(py).copy()?;
    for (o, key) in outs.iter().zip(&k.py_keys) {
        summary.set_item(key.bind(py), o.value)?;
    }
    let units = k.units.clone_ref(py);
    drop(lock);
    let s = &run.summary;
    let checks = PyList::empty(py);
    for c in &s.checks {
        checks.append((
            cached(py, &c.key),
            cached(py, &c.label),
            c.value,
            c.limit,
            cached(py, &c.unit),
            c.passed,
        ))?;
    }
    let trace = if trace {
        let cols = PyList::empty(py);
        for c in columns(&run.trace) {
            let array = PyArray1::from_vec(py, c.values);
            cols.append((c.key, c.unit, c.label, array))?;
        }
        cols.into_any()
    } else {
        py.None().into_bound(py)
    };
    (
        &d.name,
        summary,
        units,
        s.passes,
        checks,
        &s.warnings,
        s.end_reason.as_str(),
        trace,
    )
        .into_pyobject(py)
}
