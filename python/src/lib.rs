//! `airbag._native`: the airbag workbench's core (`airbag_core`) for Python, built by maturin
//! into the `airbag` package, whose pure-Python layer (`python/airbag/`) wraps these
//! functions in its result classes.
//!
//! The binding converts and nothing else: designs are the core's documents, runs are the
//! core's, and the outputs are read in one place ([`outputs`]). Every entry point releases
//! the GIL while the core works and turns a Rust panic into `airbag.InternalError`
//! ([`errors::guard`]).

pub mod design;
pub mod errors;
pub mod evaluate;
pub mod outputs;
pub mod simulate;
pub mod studies;
pub mod trace_columns;

use pyo3::prelude::*;

/// Panics on purpose, through the same guard as every entry point: the test that a Rust panic
/// reaches Python as `airbag.InternalError` and not as a crash.
#[pyfunction]
fn _panic_for_test(message: &str) -> PyResult<()> {
    Ok(errors::guard(|| -> errors::Result<()> {
        panic!("{message}")
    })?)
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<design::PyDesign>()?;
    m.add_function(wrap_pyfunction!(design::load, m)?)?;
    m.add_function(wrap_pyfunction!(design::preset_texts, m)?)?;
    m.add_function(wrap_pyfunction!(design::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(outputs::table_for_python, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::dispersion, m)?)?;
    m.add_function(wrap_pyfunction!(studies::landing_envelope, m)?)?;
    m.add_function(wrap_pyfunction!(studies::budget, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
