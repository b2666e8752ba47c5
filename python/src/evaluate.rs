//! `airbag.evaluate`: a batch of designs, row `i` the base with `paths[j] = X[i, j]`, run in
//! parallel on the rayon pool with the GIL released, and the outputs read by key (the call
//! SALib, OpenMDAO and SciPy's optimisers make).

use crate::design::{PyDesign, parse_path, selects_nothing};
use crate::errors::{Error, Result, guard, panic_message};
use crate::outputs::{self, Key, needs_trace};
use airbag_core::Design;
use airbag_core::document::param::{ParamPath, Split, set};
use airbag_core::document::validate::fmt_value;
use airbag_core::run::simulation::{RunOptions, Simulator};
use numpy::{PyArray2, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The result of a batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// `rows × outputs` values, row-major; NaN where a row did not run or did not report a
    /// key.
    pub values: Vec<f64>,
    /// Per row, why it has NaN (`None`: it ran and reported every key).
    pub errors: Vec<Option<String>>,
    /// Per output key, whether some row reported it.
    pub found: Vec<bool>,
    /// Every key of the first run that did not report one of the outputs (empty when every
    /// run reported all of them).
    pub known: Vec<String>,
}

/// One row's outcome.
struct Row {
    values: Vec<f64>,
    error: Option<String>,
    /// Per output key, whether the run reported it (all false when it did not run).
    found: Vec<bool>,
    /// The keys the run reported, when it missed one of the outputs.
    known: Option<Vec<String>>,
}

/// One row: the base with the row's values, run and read at `keys`.
fn row(
    sim: &mut Simulator,
    base: &Design,
    paths: &[(String, ParamPath)],
    x: &[f64],
    keys: &[(String, Key)],
) -> Row {
    let nan = |why: String| Row {
        values: vec![f64::NAN; keys.len()],
        error: Some(why),
        found: vec![false; keys.len()],
        known: None,
    };
    let mut d = base.clone();
    for ((name, p), v) in paths.iter().zip(x) {
        if !v.is_finite() {
            return nan(format!("{name} = {} is not a finite number", fmt_value(*v)));
        }
        set(&mut d, p, *v, Split::Each);
    }
    let trace = needs_trace(&d, keys.iter().map(|(_, k)| k));
    let run = match sim.run(&d, RunOptions { trace }) {
        Ok(mut run) => {
            if d.criteria.max_dri.is_some() {
                airbag_core::sizing::crew::append_dri_check(&d, &mut run);
            }
            run
        }
        Err(airbag_core::SimError::Invalid(p)) => {
            let all: Vec<String> = p.0.iter().map(ToString::to_string).collect();
            return nan(all.join("; "));
        }
        Err(e) => return nan(e.to_string()),
    };
    let mut found = vec![true; keys.len()];
    let values = keys
        .iter()
        .zip(&mut found)
        .map(|((_, k), f)| {
            k.value(&d, &run).unwrap_or_else(|| {
                *f = false;
                f64::NAN
            })
        })
        .collect();
    if found.iter().all(|f| *f) {
        return Row {
            values,
            error: None,
            found,
            known: None,
        };
    }
    let missing: Vec<&str> = keys
        .iter()
        .zip(&found)
        .filter(|(_, f)| !**f)
        .map(|((k, _), _)| k.as_str())
        .collect();
    Row {
        values,
        error: Some(format!("this run does not report {}", missing.join(", "))),
        found,
        known: Some(
            outputs::outputs(&d, &run)
                .into_iter()
                .map(|o| o.key)
                .collect(),
        ),
    }
}

/// Runs every row of `x` (`rows × paths.len()`, row-major) on the current rayon pool, one
/// reused simulator per thread; rows come back in order whatever the thread count. A panic
/// in a row makes that row NaN with the panic's message.
pub fn evaluate_rows(
    base: &Design,
    paths: &[(String, ParamPath)],
    x: &[f64],
    keys: &[(String, Key)],
) -> Batch {
    let width = paths.len().max(1);
    let rows: Vec<Row> = x
        .par_chunks(width)
        .map_init(Simulator::new, |sim, xi| {
            catch_unwind(AssertUnwindSafe(|| row(sim, base, paths, xi, keys))).unwrap_or_else(|p| {
                // The simulator may be half-way through a run: start the next row afresh.
                *sim = Simulator::new();
                Row {
                    values: vec![f64::NAN; keys.len()],
                    error: Some(panic_message(&*p)),
                    found: vec![false; keys.len()],
                    known: None,
                }
            })
        })
        .collect();
    let mut batch = Batch {
        values: Vec::with_capacity(rows.len() * keys.len()),
        errors: Vec::with_capacity(rows.len()),
        found: vec![false; keys.len()],
        known: Vec::new(),
    };
    for r in rows {
        for (a, b) in batch.found.iter_mut().zip(&r.found) {
            *a |= b;
        }
        if batch.known.is_empty()
            && let Some(k) = r.known
        {
            batch.known = k;
        }
        batch.values.extend(r.values);
        batch.errors.push(r.error);
    }
    batch
}

/// Checks the paths against the base design: each must parse and select a field.
pub fn check_paths(base: &Design, paths: &[String]) -> Result<Vec<(String, ParamPath)>> {
    paths
        .iter()
        .map(|p| {
            let parsed = parse_path(p)?;
            if parsed.entries(base).is_empty() {
                return Err(selects_nothing(base, p, &parsed));
            }
            Ok((p.clone(), parsed))
        })
        .collect()
}

/// Runs the batch and checks the output keys: a key that names no output, or that no row that
/// ran reports, is an [`Error::Output`] naming the keys there are.
pub fn evaluate_checked(
    base: &Design,
    paths: &[String],
    x: &[f64],
    rows: usize,
    keys: &[String],
    threads: Option<usize>,
) -> Result<Batch> {
    guard(|| {
        let parsed = check_paths(base, paths)?;
        if x.len() != rows * paths.len() {
            return Err(Error::Value(format!(
                "X has {} values, expected {rows} rows of {} (one column per path)",
                x.len(),
                paths.len()
            )));
        }
        if keys.is_empty() {
            return Err(Error::Value("outputs names no key".into()));
        }
        let keys: Vec<(String, Key)> = keys
            .iter()
            .map(|k| Ok((k.clone(), outputs::parse(k).map_err(Error::Output)?)))
            .collect::<Result<_>>()?;
        let go = || evaluate_rows(base, &parsed, x, &keys);
        let batch = match threads {
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::Value(format!("threads={n}: {e}")))?
                .install(go),
            None => go(),
        };
        if !batch.known.is_empty()
            && let Some(((k, _), _)) = keys.iter().zip(&batch.found).find(|(_, f)| !**f)
        {
            return Err(Error::Output(format!(
                "output `{k}` has no value in any run of this design; its runs report: {}",
                batch.known.join(", ")
            )));
        }
        Ok(batch)
    })
}

/// What `evaluate` returns to Python: the `(rows, outputs)` array and the per-row reasons.
type Evaluated<'py> = (Bound<'py, PyArray2<f64>>, Vec<Option<String>>);

/// Evaluates a batch: returns the ``(rows, outputs)`` array and the per-row reasons.
#[pyfunction]
#[pyo3(signature = (design, paths, x, outputs, threads = None))]
pub fn evaluate<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDesign>,
    paths: Vec<String>,
    x: PyReadonlyArray2<'py, f64>,
    outputs: Vec<String>,
    threads: Option<usize>,
) -> PyResult<Evaluated<'py>> {
    let view = x.as_array();
    let (rows, cols) = view.dim();
    if cols != paths.len() {
        return Err(Error::Value(format!(
            "X has {cols} columns and there are {} paths",
            paths.len()
        ))
        .into());
    }
    let flat: Vec<f64> = view.iter().copied().collect();
    let base = &design.get().design;
    let batch = py.detach(|| evaluate_checked(base, &paths, &flat, rows, &outputs, threads))?;
    let array = numpy::ndarray::Array2::from_shape_vec((rows, outputs.len()), batch.values)
        .map_err(|e| Error::Internal(e.to_string()))?;
    Ok((array.to_pyarray(py), batch.errors))
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::presets::preset;

    fn keys(k: &[&str]) -> Vec<String> {
        k.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn rows_are_the_runs_of_the_designs_they_describe_whatever_the_threads() {
        let base = preset("lee-1991-box.ron").unwrap().unwrap();
        let paths = keys(&["payload.mass_kg", "bags[0].vents[0].area_m2"]);
        let x = [600.0, 0.12, 650.0, 0.14, -1.0, 0.13, 630.0, f64::NAN];
        let k = keys(&["peak_g", "work_j", "passes"]);
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| evaluate_checked(&base, &paths, &x, 4, &k, None).unwrap());
        let two = evaluate_checked(&base, &paths, &x, 4, &k, Some(2)).unwrap();
        let bits = |b: &Batch| b.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&one), bits(&two));
        assert_eq!((&one.errors, &one.found), (&two.errors, &two.found));
        let d = base
            .clone()
            .tap_set("payload.mass_kg", 650.0)
            .tap_set("bags[0].vents[0].area_m2", 0.14);
        let run = airbag_core::simulate(&d).unwrap();
        assert_eq!(one.values[3].to_bits(), run.summary.peak_g.to_bits());
        assert_eq!(one.values[4].to_bits(), run.summary.work_j.to_bits());
        assert!(one.errors[0].is_none() && one.errors[1].is_none());
        // A negative mass is invalid, a NaN is refused: NaN rows with their reasons.
        assert!(one.values[6..].iter().all(|v| v.is_nan()));
        assert_eq!(
            one.errors[2].as_deref(),
            Some("payload.mass_kg: must be positive, got -1")
        );
        assert!(
            one.errors[3]
                .as_deref()
                .unwrap()
                .contains("not a finite number")
        );
    }

    #[test]
    fn unknown_outputs_and_paths_are_errors_naming_what_there_is() {
        let base = preset("lee-1991-box.ron").unwrap().unwrap();
        let paths = keys(&["payload.mass_kg"]);
        match evaluate_checked(&base, &paths, &[600.0], 1, &keys(&["peak_gee"]), None) {
            Err(Error::Output(m)) => assert!(m.contains("peak_g,"), "{m}"),
            other => panic!("{other:?}"),
        }
        match evaluate_checked(
            &base,
            &keys(&["bags[3].shape.radius_m"]),
            &[1.0],
            1,
            &paths,
            None,
        ) {
            Err(Error::Design { problems, .. }) => {
                assert_eq!(problems[0].0, "bags[3].shape.radius_m");
            }
            other => panic!("{other:?}"),
        }
        match evaluate_checked(&base, &keys(&["payload.weight"]), &[1.0], 1, &paths, None) {
            Err(Error::Design { message, .. }) => assert!(message.contains("mass_kg"), "{message}"),
            other => panic!("{other:?}"),
        }
    }

    trait TapSet {
        fn tap_set(self, path: &str, v: f64) -> Self;
    }

    impl TapSet for Design {
        fn tap_set(mut self, path: &str, v: f64) -> Self {
            set(&mut self, &ParamPath::parse(path).unwrap(), v, Split::Each);
            self
        }
    }
}
