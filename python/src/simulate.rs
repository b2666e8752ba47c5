//! `airbag.simulate`: one run of a design, as `airbag simulate --json` runs it (the DRI
//! criterion appended), returned as plain Python data for the `Result` class of the
//! pure-Python layer.

use crate::design::{KeyStrings, PyDesign};
use crate::errors::{Result, guard};
use crate::outputs::outputs;
use crate::trace_columns::columns;
use airbag_core::{Design, Run};
use numpy::PyArray1;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString};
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

/// Simulates a design; returns a dict with ``name``, ``summary`` (key → value), ``units``
/// (key → unit), ``passed``, ``checks`` as ``(key, label, value, limit, unit, passed)``
/// tuples, ``warnings``, ``end_reason`` and, with ``trace``, ``trace`` as
/// ``(key, unit, label, array)`` tuples.
#[pyfunction]
#[pyo3(signature = (design, trace = false))]
pub fn simulate<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDesign>,
    trace: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = &design.get().design;
    let run = py.detach(|| run_design(d))?;
    let out = PyDict::new(py);
    let summary = PyDict::new(py);
    let units = PyDict::new(py);
    let outs = outputs(d, &run);
    let mut strings = design.get().strings.lock().ok();
    let slot = strings.as_deref_mut();
    let reuse = slot.as_ref().and_then(|s| s.as_ref()).is_some_and(|k| {
        k.keys.len() == outs.len() && k.keys.iter().zip(&outs).all(|(a, o)| *a == o.key)
    });
    if !reuse && let Some(slot) = slot {
        *slot = Some(KeyStrings {
            keys: outs.iter().map(|o| o.key.clone()).collect(),
            py_keys: outs.iter().map(|o| cached(py, &o.key).unbind()).collect(),
            py_units: outs.iter().map(|o| cached(py, &o.unit).unbind()).collect(),
        });
    }
    match strings.as_deref().and_then(Option::as_ref) {
        Some(k) => {
            for ((o, key), unit) in outs.iter().zip(&k.py_keys).zip(&k.py_units) {
                summary.set_item(key.bind(py), o.value)?;
                units.set_item(key.bind(py), unit.bind(py))?;
            }
        }
        None => {
            for o in &outs {
                let key = cached(py, &o.key);
                summary.set_item(&key, o.value)?;
                units.set_item(key, cached(py, &o.unit))?;
            }
        }
    }
    drop(strings);
    let s = &run.summary;
    out.set_item(intern!(py, "name"), &d.name)?;
    out.set_item(intern!(py, "summary"), summary)?;
    out.set_item(intern!(py, "units"), units)?;
    out.set_item(intern!(py, "passed"), s.passes)?;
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
    out.set_item(intern!(py, "checks"), checks)?;
    out.set_item(intern!(py, "warnings"), &s.warnings)?;
    out.set_item(intern!(py, "end_reason"), s.end_reason.as_str())?;
    if trace {
        let cols = PyList::empty(py);
        for c in columns(&run.trace) {
            let array = PyArray1::from_vec(py, c.values);
            cols.append((c.key, c.unit, c.label, array))?;
        }
        out.set_item(intern!(py, "trace"), cols)?;
    } else {
        out.set_item(intern!(py, "trace"), py.None())?;
    }
    Ok(out)
}
