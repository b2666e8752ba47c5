//! The numbers a run reports, by key: what `Result.summary` holds, what `evaluate`'s
//! `outputs` name and what `airbag.outputs()` lists.
//!
//! This module is the only place of the binding that reads a run's outputs, and it reads them
//! from the core's output table ([`airbag_core::run::outputs`]): every value the run has by
//! its key (`peak_g`, `bags[0].vented_mass_kg`, `checks[max_g].value`, `dri`, …) with the
//! table's unit and label, the same keys `airbag eval`, `airbag dakota` and the sweep read.
//! Beside them come the few numbers `airbag simulate --json` prints at its top level that are
//! not outputs of the table ([`EXTRAS`]: the crew report's limits and verdicts, and the run's
//! flags), so every key here has the value the CLI prints, to the bit. A flag is 1.0 (true)
//! or 0.0 (false); a value that JSON prints as `null` is NaN.

use airbag_core::run::outputs::{self as table, KeyError, Query, Scope};
use airbag_core::{Design, Run};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One reported number.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// Key, e.g. `peak_g`, `bags[0].peak_pressure_pa`, `checks[max_g].value`.
    pub key: String,
    /// The value.
    pub value: f64,
}

/// Where an [`Extra`] is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExtraSource {
    /// The crew report's field of the same key (it runs the spine model over the acceleration
    /// history: only a run with a trace has it).
    Crew,
    /// The summary's `oscillating`.
    Oscillating,
    /// The landing's `tipped_over` (rigid-body designs only).
    TippedOver,
    /// The summary's `passes`.
    Passes,
}

/// A number of `airbag simulate --json`'s top level that is not an output of the table.
#[derive(Clone, Copy, Debug)]
pub struct Extra {
    /// Its key.
    pub key: &'static str,
    /// Short label for people.
    pub label: &'static str,
    /// Its unit as the table writes units (`–` for a pure number or a flag).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Where it is read.
    pub source: ExtraSource,
}

/// The top-level numbers and flags of `airbag simulate --json` that the output table does not
/// hold, in the order the summary lists them (after the table's).
pub const EXTRAS: [Extra; 8] = [
    Extra {
        key: "dri_limit",
        label: "DRI limit",
        unit: "–",
        description: "The DRI limit the crew report checks the DRI against.",
        source: ExtraSource::Crew,
    },
    Extra {
        key: "dri_passed",
        label: "DRI within its limit",
        unit: "–",
        description: "1 when the DRI is at most its limit, else 0.",
        source: ExtraSource::Crew,
    },
    Extra {
        key: "time_above_limit_s",
        label: "Time above the g threshold (crew report)",
        unit: "s",
        description: "The crew report's time the acceleration history spent above the g threshold.",
        source: ExtraSource::Crew,
    },
    Extra {
        key: "time_above_limit_max_s",
        label: "Allowed time above the g threshold",
        unit: "s",
        description: "The longest time above the g threshold the crew report allows.",
        source: ExtraSource::Crew,
    },
    Extra {
        key: "time_above_limit_passed",
        label: "Time above the threshold within its limit",
        unit: "–",
        description: "1 when the time above the g threshold is within its allowed time, else 0.",
        source: ExtraSource::Crew,
    },
    Extra {
        key: "oscillating",
        label: "Oscillating",
        unit: "–",
        description: "1 when a lid reopened during the stroke (the sweep's oscillation filter), else 0.",
        source: ExtraSource::Oscillating,
    },
    Extra {
        key: "tipped_over",
        label: "Tipped over",
        unit: "–",
        description: "1 when the body tipped over (rigid-body designs only), else 0.",
        source: ExtraSource::TippedOver,
    },
    Extra {
        key: "passes",
        label: "Passes",
        unit: "–",
        description: "1 when every criterion passed, else 0.",
        source: ExtraSource::Passes,
    },
];

impl Extra {
    /// True when only a run with a trace reports it.
    pub fn needs_trace(&self) -> bool {
        self.source == ExtraSource::Crew
    }

    /// Its value in `run` of `design` (`crew`: the crew report's fields, when already made).
    fn value(
        &self,
        run: &Run,
        crew: Option<&serde_json::Map<String, serde_json::Value>>,
    ) -> Option<f64> {
        let s = &run.summary;
        match self.source {
            ExtraSource::Crew => crew?.get(self.key).and_then(json_number),
            ExtraSource::Oscillating => Some(flag(s.oscillating)),
            ExtraSource::TippedOver => s.landing.as_ref().map(|l| flag(l.tipped_over)),
            ExtraSource::Passes => Some(flag(s.passes)),
        }
    }
}

/// The crew report's fields of a run, when it has a trace (the report reads it).
fn crew_fields(design: &Design, run: &Run) -> Option<serde_json::Map<String, serde_json::Value>> {
    (!run.trace.is_empty()).then(|| airbag_core::sizing::crew::simulate_json_fields(design, run))
}

/// Every number a run of `design` reports, by key: the output table's values in table order,
/// then [`EXTRAS`]. The trace's outputs and the crew report's numbers only when the run has a
/// trace; optional values (a vent's burst time) only when the run has them.
#[inline(never)]
pub fn outputs(design: &Design, run: &Run) -> Vec<Output> {
    let trace = (!run.trace.is_empty()).then_some(&run.trace);
    let mut out: Vec<Output> = table::values(&run.summary, trace)
        .into_iter()
        .map(|(key, value)| Output { key, value })
        .collect();
    let crew = crew_fields(design, run);
    for e in &EXTRAS {
        if let Some(value) = e.value(run, crew.as_ref()) {
            out.push(Output {
                key: e.key.to_owned(),
                value,
            });
        }
    }
    out
}

/// A key checked once, read from each run: an output of the table or an [`Extra`].
#[derive(Clone, Debug)]
pub enum Key {
    /// An output of the table (by index or by name: `bags[main].peak_pressure_pa`).
    Table(Query),
    /// One of [`EXTRAS`].
    Extra(&'static Extra),
}

/// Reads a key; the error names the keys there are.
pub fn parse(key: &str) -> Result<Key, String> {
    if let Some(e) = EXTRAS.iter().find(|e| e.key == key) {
        return Ok(Key::Extra(e));
    }
    table::parse(key).map(Key::Table).map_err(|e: KeyError| {
        let mut known: Vec<String> = table::TABLE.iter().map(|o| o.generic_key()).collect();
        known.extend(EXTRAS.iter().map(|e| e.key.to_owned()));
        format!("{e}; known: {}", known.join(", "))
    })
}

impl Key {
    /// True when reading it needs the run's trace.
    pub fn needs_trace(&self) -> bool {
        match self {
            Key::Table(q) => q.output.needs_trace(),
            Key::Extra(e) => e.needs_trace(),
        }
    }

    /// Its value in `run` of `design` (`None`: the run has no such owner or no value).
    pub fn value(&self, design: &Design, run: &Run) -> Option<f64> {
        match self {
            Key::Table(q) => q.value_of(run),
            Key::Extra(e) => {
                let crew = if e.needs_trace() {
                    crew_fields(design, run)
                } else {
                    None
                };
                e.value(run, crew.as_ref())
            }
        }
    }
}

/// True when reading `keys` from a run of `design` needs the run's trace: a key computed from
/// it, or a design with a DRI criterion (its check and `passes` read the DRI).
pub fn needs_trace<'a>(design: &Design, keys: impl IntoIterator<Item = &'a Key>) -> bool {
    design.criteria.max_dri.is_some() || keys.into_iter().any(Key::needs_trace)
}

/// The output table for Python: one dict per output (``key`` in its generic form with
/// ``B``/``V``/``S``/``K`` for the bag, vent, seat and criterion, ``label``, ``symbol``,
/// ``unit``, ``resolution``, ``scope``, ``needs`` (``"landing"``, ``"trace"`` or ``None``),
/// ``json``, ``description``, ``source``), then the extras of ``simulate --json``.
#[pyfunction]
#[pyo3(name = "outputs")]
pub fn table_for_python<'py>(py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let mut rows = Vec::with_capacity(table::TABLE.len() + EXTRAS.len());
    for o in table::TABLE {
        let d = PyDict::new(py);
        d.set_item("key", o.generic_key())?;
        d.set_item("label", o.name())?;
        d.set_item("symbol", o.symbol)?;
        d.set_item("unit", o.unit)?;
        d.set_item("resolution", o.resolution)?;
        d.set_item(
            "scope",
            match o.scope() {
                Scope::Run => "run",
                Scope::Bag => "bag",
                Scope::Vent => "vent",
                Scope::Seat => "seat",
                Scope::Check => "check",
            },
        )?;
        let needs = match (o.landing_only(), o.needs_trace()) {
            (true, _) => Some("landing"),
            (_, true) => Some("trace"),
            _ => None,
        };
        d.set_item("needs", needs)?;
        d.set_item("json", o.json)?;
        d.set_item("description", o.description)?;
        d.set_item("source", o.source)?;
        rows.push(d);
    }
    for e in &EXTRAS {
        let d = PyDict::new(py);
        d.set_item("key", e.key)?;
        d.set_item("label", e.label)?;
        d.set_item("symbol", "")?;
        d.set_item("unit", e.unit)?;
        d.set_item("resolution", 0.0)?;
        d.set_item("scope", "run")?;
        let needs = match e.source {
            ExtraSource::Crew => Some("trace"),
            ExtraSource::TippedOver => Some("landing"),
            _ => None,
        };
        d.set_item("needs", needs)?;
        d.set_item("json", true)?;
        d.set_item("description", e.description)?;
        d.set_item(
            "source",
            match e.source {
                ExtraSource::Crew => "the crew report of airbag simulate --json",
                _ => "the run's summary",
            },
        )?;
        rows.push(d);
    }
    Ok(rows)
}

/// A JSON value as a number: numbers as they are, booleans as 1/0, `null` as NaN (what
/// `simulate --json` prints for a non-finite value); strings and objects are not numbers.
fn json_number(v: &serde_json::Value) -> Option<f64> {
    match v {
        serde_json::Value::Number(n) => n.as_f64(),
        serde_json::Value::Bool(b) => Some(flag(*b)),
        serde_json::Value::Null => Some(f64::NAN),
        _ => None,
    }
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// The unit of a key a run reports, as the output table writes units (`g`, `Pa`, `m/s`, `°`;
/// `–` for a ratio, a count or a flag); a check's value and limit have the check's unit.
pub fn unit(run: &Run, key: &str) -> String {
    match parse(key) {
        Ok(Key::Extra(e)) => e.unit.to_owned(),
        Ok(Key::Table(q)) if q.output.scope() == Scope::Check => q
            .resolve(&run.summary)
            .and_then(|i| match i.owner {
                table::Owner::Check(k) => run.summary.checks.get(k).map(|c| c.unit.clone()),
                _ => None,
            })
            .unwrap_or_default(),
        Ok(Key::Table(q)) => q.output.unit.to_owned(),
        Err(_) => String::new(),
    }
}

/// The label of a key a run reports, for people: the table's name of the output with its
/// owner (`Peak pressure p_max (main)`, `Max peak deceleration: criterion limit`).
pub fn label(run: &Run, key: &str) -> String {
    let s = &run.summary;
    match parse(key) {
        Ok(Key::Extra(e)) => e.label.to_owned(),
        Ok(Key::Table(q)) => match q.resolve(s) {
            Some(i) => match i.owner {
                table::Owner::Run => i.output.name(),
                table::Owner::Check(k) => {
                    let c = s.checks.get(k).map_or("", |c| c.label.as_str());
                    format!("{c}: {}", i.output.label.to_lowercase())
                }
                _ => format!("{} ({})", i.output.name(), i.owner_name(s)),
            },
            None => q.output.name(),
        },
        Err(_) => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::presets::preset;

    fn run_of(name: &str) -> (Design, Run) {
        let d = preset(name).unwrap().unwrap();
        let mut run = airbag_core::simulate(&d).unwrap();
        airbag_core::sizing::crew::append_dri_check(&d, &mut run);
        (d, run)
    }

    #[test]
    fn the_outputs_are_the_table_s_values_then_the_extras_each_once() {
        let (d, run) = run_of("tl-stream.ron");
        let out = outputs(&d, &run);
        let table_values = table::values(&run.summary, Some(&run.trace));
        assert_eq!(
            out.len(),
            table_values.len() + EXTRAS.len() - 1,
            "no tip-over"
        );
        for ((k, v), o) in table_values.iter().zip(&out) {
            assert_eq!((&o.key, o.value.to_bits()), (k, v.to_bits()));
        }
        let mut keys: Vec<&str> = out.iter().map(|o| o.key.as_str()).collect();
        keys.sort_unstable();
        let n = keys.len();
        keys.dedup();
        assert_eq!(keys.len(), n, "a key reported twice");
        let get = |k: &str| out.iter().find(|o| o.key == k).unwrap().value;
        assert_eq!(get("passes"), flag(run.summary.passes));
        assert!(get("dri") > 0.0);
        // Every key reads back through `parse`, to the bit.
        for o in &out {
            let v = parse(&o.key).unwrap().value(&d, &run).unwrap();
            assert_eq!(v.to_bits(), o.value.to_bits(), "{}", o.key);
        }
        assert_eq!(unit(&run, "peak_g"), "g");
        assert_eq!(unit(&run, "bags[0].peak_pressure_pa"), "Pa");
        assert_eq!(unit(&run, "end_velocity_mps"), "m/s");
        assert_eq!(unit(&run, "work_ratio"), "–");
        assert_eq!(unit(&run, "checks[max_g].limit"), "g");
        assert_eq!(unit(&run, "time_above_limit_s"), "s");
        assert_eq!(label(&run, "peak_g"), "Peak deceleration n_max");
        assert_eq!(
            label(&run, "bags[0].peak_pressure_pa"),
            format!("Peak pressure ({})", run.summary.bags[0].name)
        );
    }

    #[test]
    fn the_extras_are_the_crew_report_s_numbers_the_table_does_not_hold() {
        let (d, run) = run_of("tl-stream.ron");
        let crew = airbag_core::sizing::crew::simulate_json_fields(&d, &run);
        let mut numeric: Vec<&str> = crew
            .iter()
            .filter(|(k, v)| !v.is_string() && table::parse(k).is_err())
            .map(|(k, _)| k.as_str())
            .collect();
        numeric.sort_unstable();
        let mut extras: Vec<&str> = EXTRAS
            .iter()
            .filter(|e| e.source == ExtraSource::Crew)
            .map(|e| e.key)
            .collect();
        extras.sort_unstable();
        assert_eq!(numeric, extras);
        // No extra is an output of the table.
        assert!(EXTRAS.iter().all(|e| table::parse(e.key).is_err()));
        // A run without a trace reports everything but the trace's and the crew report's.
        let mut summary_only =
            airbag_core::simulate_with(&d, airbag_core::RunOptions { trace: false }).unwrap();
        airbag_core::sizing::crew::append_dri_check(&d, &mut summary_only);
        let with = outputs(&d, &run);
        let without: Vec<String> = outputs(&d, &summary_only)
            .into_iter()
            .map(|o| o.key)
            .collect();
        for o in &with {
            let k = parse(&o.key).unwrap();
            assert_eq!(without.contains(&o.key), !k.needs_trace(), "{}", o.key);
        }
        assert!(needs_trace(&d, &[parse("dri").unwrap()]));
        assert!(needs_trace(&d, &[parse("dri_passed").unwrap()]));
        assert!(!needs_trace(&d, &[parse("peak_g").unwrap()]));
    }

    #[test]
    fn keys_by_name_and_unknown_keys() {
        let (d, run) = run_of("tl-stream.ron");
        let bag = &run.summary.bags[0];
        let k = parse(&format!("bags[{}].vented_mass_kg", bag.name)).unwrap();
        assert_eq!(k.value(&d, &run), Some(bag.vented_mass_kg));
        let e = parse("peak_gee").unwrap_err();
        assert!(e.contains("peak_g,") && e.contains("passes"), "{e}");
        assert_eq!(
            parse("bags[9].peak_pressure_pa").unwrap().value(&d, &run),
            None
        );
    }

    #[test]
    fn rigid_body_runs_report_the_landing_keys() {
        let (d, run) = run_of("tl-stream-drift.ron");
        let out = outputs(&d, &run);
        for k in [
            "max_pitch_deg",
            "seat_peak_g",
            "tipped_over",
            "slide_m",
            "seats[0].peak_g",
        ] {
            assert!(out.iter().any(|o| o.key == k), "{k}");
        }
        assert_eq!(unit(&run, "max_pitch_deg"), "°");
        assert_eq!(unit(&run, "seats[0].peak_g"), "g");
    }
}
