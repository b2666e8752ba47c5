//! `airbag.simulate`: one run of a design, as `airbag simulate --json` runs it (the DRI
//! criterion appended), returned as plain Python data for the `Result` class of the
//! pure-Python layer.

use crate::design::PyDesign;
use crate::errors::{Error, Result, guard};
use crate::outputs::{Output, label, outputs, unit};
use crate::trace_columns::columns;
use airbag_core::{Design, Run};
use numpy::PyArray1;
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

/// Output keys with their Python strings, a summary template, the units and the labels.
pub struct KeyStrings {
    /// The keys, in order.
    keys: Vec<String>,
    /// The owners' names the labels carry ([`owner_names`]).
    owners: Vec<String>,
    /// Each key as a Python string.
    py_keys: Vec<Py<PyString>>,
    /// A dict with every key (values `None`), copied for each run's summary.
    template: Py<PyDict>,
    /// Key → unit, a read-only mapping (`types.MappingProxyType`).
    units: Py<PyAny>,
    /// Key → label, a read-only mapping.
    labels: Py<PyAny>,
}

/// The key sets of the latest runs, most recent first: runs of one design, or of designs that
/// differ only in values, report the same keys (and so the same units and labels).
static KEY_SETS: PyOnceLock<Mutex<Vec<KeyStrings>>> = PyOnceLock::new();

/// `types.MappingProxyType`, which makes the units read-only.
static MAPPING_PROXY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// How many key sets [`KEY_SETS`] keeps.
const KEEP_KEY_SETS: usize = 16;

/// The names the labels of a run's keys carry: its bags', vents', seats' and checks'. Runs
/// with the same keys and these names have the same labels.
fn owner_names(run: &Run) -> Vec<String> {
    let s = &run.summary;
    let mut names = Vec::new();
    for b in &s.bags {
        names.push(b.name.clone());
        names.extend(b.vents.iter().map(|v| v.name.clone()));
    }
    if let Some(l) = &s.landing {
        names.extend(l.seats.iter().map(|x| x.name.clone()));
    }
    names.extend(s.checks.iter().map(|c| c.label.clone()));
    names
}

/// The Python strings of `outs`' keys (found in [`KEY_SETS`] or made and kept there) and
/// what `f` makes of them.
fn with_key_strings<'py, T>(
    py: Python<'py>,
    outs: &[Output],
    run: &Run,
    f: impl FnOnce(&KeyStrings) -> PyResult<T>,
) -> PyResult<T> {
    // Looked up before the lock is taken: an import may run Python code, which may let
    // another thread in, which may be waiting for the lock.
    let proxy = MAPPING_PROXY
        .get_or_try_init(py, || {
            py.import("types")?
                .getattr("MappingProxyType")
                .map(Bound::unbind)
        })?
        .bind(py);
    let sets = KEY_SETS.get_or_init(py, || Mutex::new(Vec::new()));
    let mut sets = sets
        .lock()
        .map_err(|_| Error::Internal("the key-set cache is poisoned".into()))?;
    let owners = owner_names(run);
    let same = |k: &KeyStrings| {
        k.keys.len() == outs.len()
            && k.keys.iter().zip(outs).all(|(a, o)| *a == o.key)
            && k.owners == owners
    };
    match sets.iter().position(same) {
        Some(0) => {}
        Some(i) => {
            let k = sets.remove(i);
            sets.insert(0, k);
        }
        None => {
            let template = PyDict::new(py);
            let units = PyDict::new(py);
            let labels = PyDict::new(py);
            let mut py_keys = Vec::with_capacity(outs.len());
            for o in outs {
                let key = cached(py, &o.key);
                template.set_item(&key, py.None())?;
                units.set_item(&key, cached(py, &unit(run, &o.key)))?;
                labels.set_item(&key, label(run, &o.key))?;
                py_keys.push(key.unbind());
            }
            let units = proxy.call1((units,))?;
            let labels = proxy.call1((labels,))?;
            sets.insert(
                0,
                KeyStrings {
                    keys: outs.iter().map(|o| o.key.clone()).collect(),
                    owners,
                    py_keys,
                    template: template.unbind(),
                    units: units.unbind(),
                    labels: labels.unbind(),
                },
            );
            sets.truncate(KEEP_KEY_SETS);
        }
    }
    f(&sets[0])
}

/// Simulates a design; returns the tuple ``(name, summary, units, labels, passed, checks,
/// warnings, end_reason, trace)``: ``summary`` a new dict of key → value, ``units`` and
/// ``labels`` read-only mappings of key → unit and key → label (the output table's, shared by
/// the runs of the design), ``checks`` as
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
    let (summary, units, labels) = with_key_strings(py, &outs, &run, |k| {
        // A copy of the template has every key in place: setting a value replaces, never
        // grows the dict.
        let summary = k.template.bind(py).copy()?;
        for (o, key) in outs.iter().zip(&k.py_keys) {
            summary.set_item(key.bind(py), o.value)?;
        }
        Ok((summary, k.units.clone_ref(py), k.labels.clone_ref(py)))
    })?;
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
        labels,
        s.passes,
        checks,
        &s.warnings,
        s.end_reason.as_str(),
        trace,
    )
        .into_pyobject(py)
}
