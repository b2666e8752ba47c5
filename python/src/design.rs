//! `airbag.Design`: an immutable design document, read and written as RON or JSON, changed
//! by parameter path into a new design.

use crate::errors::{Error, Result, guard};
use airbag_core::Design;
use airbag_core::document::io::{self, Format};
use airbag_core::document::param::{ParamPath, Split, set};
use airbag_core::document::presets::PRESETS;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use std::path::Path;

/// An airbag design: payload, impact, environment, bags and their vents, solver settings,
/// criteria and the optional rigid-body landing section. Immutable: ``set`` returns a new
/// design. Build one with ``airbag.load``, ``airbag.preset``, ``Design.from_ron``,
/// ``Design.from_json`` or ``Design.from_dict``. SI units throughout (the unit is the suffix of
/// each field name: ``mass_kg``, ``area_m2``, ``open_pressure_pa``).
#[pyclass(frozen, module = "airbag", name = "Design", from_py_object)]
#[derive(Clone)]
pub struct PyDesign {
    /// The document.
    pub design: Design,
}

impl PyDesign {
    /// Wraps a design.
    pub fn new(design: Design) -> Self {
        Self { design }
    }
}

/// Parses `text` as a design in `format`, naming `source` in errors.
fn parse(text: &str, format: Format, source: Option<&str>) -> Result<PyDesign> {
    guard(|| Ok(PyDesign::new(io::parse_design(text, format, source)?)))
}

/// Parses a parameter path, as a design error naming it.
pub fn parse_path(path: &str) -> Result<ParamPath> {
    ParamPath::parse(path).map_err(|e| Error::at_path(path, e.reason))
}

/// The error for a path that selects no field of `d`, saying why where it can.
pub fn selects_nothing(d: &Design, path: &str, parsed: &ParamPath) -> Error {
    let why = if parsed.is_landing() && d.landing.is_none() {
        "is a parameter of the rigid-body landing model and this design has no `landing` \
         section (it uses the vertical model)"
    } else if path.starts_with("landing.canopy.")
        && d.landing.as_ref().is_some_and(|l| l.canopy.is_none())
    {
        "is a parameter of the canopy's pull after touch-down and this design's landing \
         section has no `canopy`"
    } else {
        "selects no field of this design (no such bag or vent, or a field of another variant; \
         airbag.parameters() lists the paths)"
    };
    Error::at_path(path, why)
}

/// Writes `value` at `path` into `d`, every selected field getting it.
fn set_one(d: &mut Design, path: &str, value: f64) -> Result<()> {
    let parsed = parse_path(path)?;
    if !value.is_finite() {
        return Err(Error::at_path(
            path,
            format!("{value} is not a finite number"),
        ));
    }
    if set(d, &parsed, value, Split::Each) == 0 {
        return Err(selects_nothing(d, path, &parsed));
    }
    Ok(())
}

#[pymethods]
impl PyDesign {
    /// The default design (the TL Stream, ``tl-stream.ron``).
    #[new]
    fn py_new() -> Self {
        Self::new(airbag_core::document::presets::default_design())
    }

    /// Reads a design from RON text (the format of ``.ron`` files). ``source`` names the text in
    /// error messages. Raises ``DesignError`` with the line and column of a syntax error or an
    /// unknown field.
    #[classmethod]
    #[pyo3(signature = (text, source = None))]
    fn from_ron(_cls: &Bound<'_, PyType>, text: &str, source: Option<&str>) -> PyResult<Self> {
        Ok(parse(text, Format::Ron, source)?)
    }

    /// Reads a design from JSON text (the layout of ``to_json``).
    #[classmethod]
    #[pyo3(signature = (text, source = None))]
    fn from_json(_cls: &Bound<'_, PyType>, text: &str, source: Option<&str>) -> PyResult<Self> {
        Ok(parse(text, Format::Json, source)?)
    }

    /// Reads a design from a dict with the layout of ``to_dict`` (the design file's fields;
    /// omitted fields take their defaults).
    #[classmethod]
    fn from_dict(_cls: &Bound<'_, PyType>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let py = d.py();
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        Ok(parse(&text, Format::Json, Some("<dict>"))?)
    }

    /// The design as RON text, as the workbench saves it.
    fn to_ron(&self) -> String {
        io::to_string(&self.design, Format::Ron)
    }

    /// The design as JSON text.
    fn to_json(&self) -> String {
        io::to_string(&self.design, Format::Json)
    }

    /// The design as a dict (``Design.from_dict`` reads it back).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.to_json(),))
    }

    /// A new design with ``value`` written at the parameter ``path``, e.g.
    /// ``"bags[0].vents[1].max_area_m2"``, ``"payload.mass_kg"`` or
    /// ``"bags[*].vents[*].discharge"`` (every selected field gets the value; bags and vents by
    /// index, name or ``*``). ``airbag.parameters()`` lists the paths with their units.
    /// Raises ``DesignError`` naming the path (and the known fields) for an unknown path, a
    /// path that selects nothing in this design, or a value that is not a finite number.
    /// The new design is not validated here: ``validate()`` or ``simulate`` does that.
    fn set(&self, path: &str, value: f64) -> PyResult<Self> {
        let mut d = self.design.clone();
        guard(|| set_one(&mut d, path, value))?;
        Ok(Self::new(d))
    }

    /// A new design with every ``path: value`` of the mapping written in, in order (as
    /// ``set``).
    fn update(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut d = self.design.clone();
        for (k, v) in values.iter() {
            let path: String = k.extract()?;
            let value: f64 = v.extract()?;
            guard(|| set_one(&mut d, &path, value))?;
        }
        Ok(Self::new(d))
    }

    /// The values the parameter ``path`` selects in this design, in design order (a list: a
    /// path with ``*`` selects several; an optional field that is off has none).
    fn get(&self, path: &str) -> PyResult<Vec<f64>> {
        let parsed = parse_path(path)?;
        Ok(parsed.values(&self.design))
    }

    /// Every problem of the design as ``Problem(path, message)`` tuples (empty when valid).
    fn problems(&self) -> Vec<(String, String)> {
        match self.design.validate() {
            Ok(()) => Vec::new(),
            Err(p) => p.0.into_iter().map(|p| (p.path, p.message)).collect(),
        }
    }

    /// Checks the design; raises ``DesignError`` with every problem and its field path.
    fn validate(&self) -> PyResult<()> {
        Ok(guard(|| Ok(self.design.validate()?))?)
    }

    /// The design's name.
    #[getter]
    fn name(&self) -> String {
        self.design.name.clone()
    }

    /// Where the numbers come from and what was chosen.
    #[getter]
    fn description(&self) -> String {
        self.design.description.clone()
    }

    /// The bags' names, in order (``bags[0]`` is the first).
    #[getter]
    fn bags(&self) -> Vec<String> {
        self.design.bags.iter().map(|b| b.name.clone()).collect()
    }

    /// True for a rigid-body design (one with a ``landing`` section), false for the vertical
    /// model.
    #[getter]
    fn rigid_body(&self) -> bool {
        self.design.landing.is_some()
    }

    fn __repr__(&self) -> String {
        let d = &self.design;
        format!(
            "Design({:?}, {} bag{}, {} model)",
            d.name,
            d.bags.len(),
            if d.bags.len() == 1 { "" } else { "s" },
            if d.landing.is_some() {
                "rigid-body"
            } else {
                "vertical"
            }
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyDesign>()
            .is_ok_and(|o| o.get().design == self.design)
    }

    /// Pickles as JSON text (floats round-trip exactly), for multiprocessing pools.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_json = slf.get_type().getattr("from_json")?;
        (from_json, (slf.get().to_json(),)).into_pyobject(py)
    }
}

/// Loads a design file: ``.json`` as JSON, anything else as RON.
#[pyfunction]
pub fn load(path: std::path::PathBuf) -> PyResult<PyDesign> {
    Ok(guard(|| {
        Ok(PyDesign::new(io::load_design(Path::new(&path))?))
    })?)
}

/// The built-in presets as ``(file name, RON text)`` pairs, the default design first.
#[pyfunction]
pub fn preset_texts() -> Vec<(&'static str, &'static str)> {
    PRESETS.to_vec()
}

/// The parameter table: one dict per numeric field a path can name (``path`` in its generic
/// form with ``B``/``V`` for the bag and vent, ``label``, ``unit``, ``min``, ``max``, ``when``).
#[pyfunction]
pub fn parameters<'py>(py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    airbag_core::document::catalog::TABLE
        .iter()
        .map(|e| {
            let i = e.info();
            let d = PyDict::new(py);
            d.set_item("path", e.generic_path())?;
            d.set_item("label", &i.label)?;
            d.set_item("unit", &i.unit)?;
            d.set_item("min", i.min)?;
            d.set_item("max", i.max)?;
            d.set_item("when", &i.when)?;
            d.set_item("description", &i.tooltip)?;
            Ok(d)
        })
        .collect()
}
