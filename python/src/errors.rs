//! The binding's errors and how they become Python exceptions (the classes of
//! `airbag/_errors.py`), and the guard that turns a Rust panic into one instead of letting it
//! cross into Python.

use airbag_core::document::io::{LoadError, ParseError};
use airbag_core::{Problems, SimError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Why a call failed.
#[derive(Debug)]
pub enum Error {
    /// A bad design, parameter path or value: `airbag.DesignError`.
    Design {
        /// One line for people.
        message: String,
        /// `(path, message)` of every problem.
        problems: Vec<(String, String)>,
        /// 1-based line and column of a parse error.
        at: Option<(usize, usize)>,
    },
    /// A valid design whose run failed (step cap, integrator): `airbag.SimulationError`.
    Simulation(String),
    /// An output key no run reports: `airbag.OutputError`.
    Output(String),
    /// A study spec that cannot run: `airbag.StudyError`.
    Study(String),
    /// A file that cannot be read: `OSError` (`FileNotFoundError` when missing).
    Io(std::io::Error, String),
    /// A bad argument (shape, count): `ValueError`.
    Value(String),
    /// A Rust panic, which is a bug: `airbag.InternalError`.
    Internal(String),
}

/// The binding's result.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A design error with one problem at `path`.
    pub fn at_path(path: &str, message: impl Into<String>) -> Self {
        let message = message.into();
        Error::Design {
            message: format!("{path}: {message}"),
            problems: vec![(path.to_owned(), message)],
            at: None,
        }
    }
}

impl From<Problems> for Error {
    fn from(p: Problems) -> Self {
        Error::Design {
            message: p.to_string(),
            problems: p.0.into_iter().map(|p| (p.path, p.message)).collect(),
            at: None,
        }
    }
}

impl From<ParseError> for Error {
    fn from(e: ParseError) -> Self {
        Error::Design {
            message: e.to_string(),
            problems: vec![(String::new(), e.message.clone())],
            at: Some((e.line, e.column)),
        }
    }
}

impl From<LoadError> for Error {
    fn from(e: LoadError) -> Self {
        match e {
            LoadError::Io { path, source } => Error::Io(source, path.display().to_string()),
            LoadError::Parse(p) => p.into(),
        }
    }
}

impl From<SimError> for Error {
    fn from(e: SimError) -> Self {
        match e {
            SimError::Invalid(p) => p.into(),
            other => Error::Simulation(other.to_string()),
        }
    }
}

/// The exception classes, imported once from the package's pure-Python layer.
static ERRORS: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

fn class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyType>> {
    let m = ERRORS.get_or_try_init(py, || py.import("airbag._errors").map(Bound::unbind))?;
    Ok(m.bind(py).getattr(name)?.cast_into::<PyType>()?)
}

impl From<Error> for PyErr {
    fn from(e: Error) -> Self {
        Python::attach(|py| {
            let made = match e {
                Error::Design {
                    message,
                    problems,
                    at,
                } => class(py, "DesignError")
                    .and_then(|c| c.call1((message, problems, at)))
                    .map(PyErr::from_value),
                Error::Simulation(m) => class(py, "SimulationError")
                    .and_then(|c| c.call1((m,)))
                    .map(PyErr::from_value),
                Error::Output(m) => class(py, "OutputError")
                    .and_then(|c| c.call1((m,)))
                    .map(PyErr::from_value),
                Error::Study(m) => class(py, "StudyError")
                    .and_then(|c| c.call1((m,)))
                    .map(PyErr::from_value),
                Error::Internal(m) => class(py, "InternalError")
                    .and_then(|c| c.call1((m,)))
                    .map(PyErr::from_value),
                Error::Io(err, path) => {
                    let message = format!("cannot read {path}: {err}");
                    Ok(match err.kind() {
                        std::io::ErrorKind::NotFound => {
                            pyo3::exceptions::PyFileNotFoundError::new_err(message)
                        }
                        std::io::ErrorKind::PermissionDenied => {
                            pyo3::exceptions::PyPermissionError::new_err(message)
                        }
                        _ => pyo3::exceptions::PyOSError::new_err(message),
                    })
                }
                Error::Value(m) => Ok(pyo3::exceptions::PyValueError::new_err(m)),
            };
            made.unwrap_or_else(|err| err)
        })
    }
}

/// The message a panic carried.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_owned());
    format!("internal error (a bug in the airbag core; please report it): {what}")
}

/// Runs `f`, turning a panic into [`Error::Internal`]: no Rust panic unwinds into Python.
pub fn guard<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(Error::Internal(panic_message(&*p))))
}
