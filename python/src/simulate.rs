//! `airbag.simulate`: one run of a design, as `airbag simulate --json` runs it (the DRI
//! criterion appended), returned as plain Python data for the `Result` class of the
//! pure-Python layer.

use crate::design::PyDesign;
use crate::errors::{Result, guard};
use crate::outputs::outputs;
use crate::trace_columns::columns;
use airbag_core::{Design, Run};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Simulates `design` with a trace and appends the DRI check: what `airbag simulate` does
/// before it prints.
pub fn run_design(design: &Design) -> Result<Run> {
    guard(|| {
        let mut run = airbag_core::simulate(design)?;
        airbag_core::sizing::crew::append_dri_check(design, &mut run);
        Ok(run)
    })
}

/// Simulates a design; returns a dict with ``name``, ``summary`` (key → value), ``units``
/// (key → unit), ``passed``, ``checks``, ``warnings``, ``end_reason`` and, with ``trace``,
/// ``trace`` as ``(key, unit, label, array)`` tuples.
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
    for o in outputs(d, &run) {
        summary.set_item(&o.key, o.value)?;
        units.set_item(&o.key, &o.unit)?;
    }
    let s = &run.summary;
    out.set_item("name", &d.name)?;
    out.set_item("summary", summary)?;
    out.set_item("units", units)?;
    out.set_item("passed", s.passes)?;
    let checks = PyList::empty(py);
    for c in &s.checks {
        let row = PyDict::new(py);
        row.set_item("key", &c.key)?;
        row.set_item("label", &c.label)?;
        row.set_item("value", c.value)?;
        row.set_item("limit", c.limit)?;
        row.set_item("unit", &c.unit)?;
        row.set_item("passed", c.passed)?;
        checks.append(row)?;
    }
    out.set_item("checks", checks)?;
    out.set_item("warnings", &s.warnings)?;
    out.set_item("end_reason", s.end_reason.as_str())?;
    if trace {
        let cols = PyList::empty(py);
        for c in columns(&run.trace) {
            let array = PyArray1::from_vec(py, c.values);
            cols.append((c.key, c.unit, c.label, array))?;
        }
        out.set_item("trace", cols)?;
    } else {
        out.set_item("trace", py.None())?;
    }
    Ok(out)
}
