//! The solver judged against converged results: a change of the solver may move a design's
//! numbers within their integration error, but must not make them less accurate.
//!
//! `tests/fixtures/converged/summaries.ron` holds every preset and reference case solved at
//! rtol 1e-12 (and at 1e-11 beside it, to show how converged that is);
//! `tests/fixtures/converged/errors.ron` holds each design's error at its own tolerance when
//! the record was written. At each design's own tolerance,
//! - every summary value's error against its converged value is at most 1.5× the recorded one
//!   (or below what the fixture resolves: twice the 1e-11 run's distance from the 1e-12 one,
//!   or rounding);
//! - the median error over every value of every design (each divided by its magnitude) is not
//!   larger than the recorded median;
//! - the discrete outcomes (end reason, failed checks, lid and burst counts, tip-over, strike)
//!   are the converged run's wherever they were when recorded.
//!
//! After a change of the physics (which moves the converged values; say why in the commit),
//! regenerate the fixture and the record with one command:
//! `AIRBAG_REGENERATE_CONVERGED=1 cargo test -p airbag-integration-tests --test accuracy`.
//! After a solver change that makes results more accurate, record its errors (the fixture
//! stays): `AIRBAG_RECORD_ERRORS=1 cargo test -p airbag-integration-tests --test accuracy`.

mod converged;

use converged::{
    ConvergedFixture, ErrorCase, ErrorRecord, GROWTH, cases, converge, errors_path, fixture_path,
    pooled, read_errors, read_fixture, record, scale, write,
};
use std::collections::BTreeMap;

/// The problems of `now` against the record: values whose error grew past [`GROWTH`]× the
/// recorded one and past the fixture's resolution, and verdicts that no longer agree.
fn regressions(
    name: &str,
    now: &ErrorCase,
    recorded: &ErrorCase,
    fixture: &ConvergedFixture,
    base: &str,
) -> Vec<String> {
    let conv = &fixture.cases[base];
    let mut out = Vec::new();
    if recorded.verdicts_agree && !now.verdicts_agree {
        out.push(format!(
            "{name}: its verdicts no longer agree with the converged run's ({:?})",
            conv.verdicts
        ));
    }
    for (key, &err) in &now.errors {
        let Some(&old) = recorded.errors.get(key) else {
            out.push(format!(
                "{name}: {key} has no recorded error (record the errors)"
            ));
            continue;
        };
        let allowed = (GROWTH * old).max(conv.values[key].resolution(key));
        if err > allowed {
            out.push(format!(
                "{name}: {key} error {err:.3e} > {allowed:.3e} (recorded {old:.3e}, converged {:e})",
                conv.values[key].value
            ));
        }
    }
    out
}

#[test]
fn errors_do_not_grow_against_the_converged_fixture() {
    let cases = cases();
    let regenerate = std::env::var_os("AIRBAG_REGENERATE_CONVERGED").is_some();
    let fixture = if regenerate {
        let f = converge(&cases);
        write(&fixture_path(), &f);
        f
    } else {
        read_fixture()
    };
    if regenerate || std::env::var_os("AIRBAG_RECORD_ERRORS").is_some() {
        write(&errors_path(), &record(&cases, &fixture));
        return;
    }
    let stored = read_errors();
    let mut names: Vec<&String> = cases.iter().map(|c| &c.name).collect();
    names.sort();
    assert_eq!(
        stored.cases.keys().collect::<Vec<_>>(),
        names,
        "the error record covers exactly the presets and reference cases (regenerate it)"
    );
    let mut bases: Vec<&String> = cases.iter().map(|c| &c.base).collect();
    bases.sort();
    bases.dedup();
    assert_eq!(
        fixture.cases.keys().collect::<Vec<_>>(),
        bases,
        "the converged fixture covers exactly the presets and reference cases (regenerate it)"
    );
    let now = record(&cases, &fixture);
    let mut failures = Vec::new();
    for case in &cases {
        failures.extend(regressions(
            &case.name,
            &now.cases[&case.name],
            &stored.cases[&case.name],
            &fixture,
            &case.base,
        ));
    }
    println!(
        "median error {:.3e} (recorded {:.3e}); largest {:.3e} at {} (recorded {:.3e} at {})",
        now.median, stored.median, now.largest.0, now.largest.1, stored.largest.0, stored.largest.1
    );
    if now.median > stored.median {
        failures.push(format!(
            "the median error grew: {:.6e} > {:.6e}",
            now.median, stored.median
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The converged fixture is converged. Each value at rtol 1e-11 agrees with the one at 1e-12
/// to 1e-9 of its magnitude, or, where the 1e-11 run is not that close, to a tenth of the
/// error the value has at its design's own tolerance: the 1e-12 run is several times closer
/// still, so the fixture measures that error to a few per cent, which is what a rule on 1.5×
/// growth needs. The values that meet neither are listed in [`ATTAINABLE`], with the agreement
/// they meet and why.
#[test]
fn the_converged_fixture_is_converged() {
    let fixture = read_fixture();
    let stored = read_errors();
    let cases = cases();
    let (mut tight, mut resolved, mut listed, mut total) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    for (name, case) in &fixture.cases {
        // The smallest error this value has at any of the design's tolerances.
        let own = |key: &str| {
            cases
                .iter()
                .filter(|c| &c.base == name)
                .map(|c| stored.cases[&c.name].errors[key])
                .fold(f64::INFINITY, f64::min)
                / case.values[key].value.abs().max(scale(key))
        };
        for (key, v) in &case.values {
            total += 1;
            let a = v.agreement(key);
            if a <= 1e-9 {
                tight += 1;
            } else if a <= 0.1 * own(key) {
                resolved += 1;
            } else if let Some(bound) = attainable(name, key) {
                listed += 1;
                if a > bound {
                    failures.push(format!(
                        "{name}: {key} agrees to {a:.2e}, not {bound:.0e} ({})",
                        reason(name, key)
                    ));
                }
            } else {
                failures.push(format!(
                    "{name}: {key} agrees to {a:.2e} only, and its error at its own tolerance is {:.2e}: {:e} at rtol {:e}, {:e} at {:e}",
                    own(key), v.value, fixture.rtol, v.check, fixture.check_rtol
                ));
            }
        }
    }
    println!(
        "{total} values: {tight} agree to 1e-9, {resolved} to a tenth of their error, {listed} listed"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The bound of a value in [`ATTAINABLE`], if listed.
fn attainable(name: &str, key: &str) -> Option<f64> {
    ATTAINABLE
        .iter()
        .find(|(n, k, _, _)| name == *n && key == *k)
        .map(|&(_, _, bound, _)| bound)
}

/// Why a value of [`ATTAINABLE`] is listed.
fn reason(name: &str, key: &str) -> &'static str {
    ATTAINABLE
        .iter()
        .find(|(n, k, _, _)| name == *n && key == *k)
        .map_or("", |&(_, _, _, why)| why)
}

/// Why the Lee (1988) balloon-skirt cases are listed in [`ATTAINABLE`].
const LEE_TABLE: &str = "The volume law is a table (a monotone cubic through points computed from the printed \
         geometry) whose second derivative jumps at every point, where the steps are not cut; \
         the 1e-11 and 1e-12 runs cross those jumps on different steps and agree to about \
         1e-8 (a time to about 1e-7), the order of the value's error at its own tolerance.";

/// The values that neither agree to 1e-9 nor resolve their error to a tenth: design, value,
/// the agreement they meet (–), and why.
const ATTAINABLE: &[(&str, &str, f64, &str)] = &[
    ("reference/lee-1988-test-31.ron", "peak_g", 1e-08, LEE_TABLE),
    (
        "reference/lee-1988-test-31.ron",
        "time_above_threshold_s",
        3e-07,
        LEE_TABLE,
    ),
    ("reference/lee-1988-test-37.ron", "peak_g", 3e-08, LEE_TABLE),
    (
        "reference/lee-1988-test-38.ron",
        "bags[0].peak_pressure_pa",
        3e-08,
        LEE_TABLE,
    ),
    (
        "reference/lee-1988-test-38.ron",
        "peak_pressure_pa",
        3e-08,
        LEE_TABLE,
    ),
    (
        "reference/lee-1988-test-39.ron",
        "bags[0].peak_pressure_time_s",
        5e-08,
        LEE_TABLE,
    ),
    (
        "reference/lee-1988-test-39.ron",
        "peak_pressure_time_s",
        5e-08,
        LEE_TABLE,
    ),
    (
        "reference/lee-1988-test-41.ron",
        "bags[0].peak_pressure_time_s",
        4e-08,
        LEE_TABLE,
    ),
    (
        "reference/lee-1988-test-41.ron",
        "peak_g_time_s",
        2e-08,
        LEE_TABLE,
    ),
    (
        "reference/lee-1988-test-41.ron",
        "peak_pressure_time_s",
        4e-08,
        LEE_TABLE,
    ),
    (
        "preset/tl-stream-drift.ron",
        "end_velocity_mps",
        2e-9,
        "The stroke stops: the end velocity is 0 by definition and its value (2e-10 m/s) is \
         the stop locator's residual, not a result that converges.",
    ),
    (
        "preset/tl-stream-drift.ron",
        "end_speed_mps",
        2e-9,
        "The body stops: the end ground speed is 0 by definition and its value (2e-10 m/s) \
         is the stop locator's residual, as the end velocity's.",
    ),
];

/// The comparison can fail: a value whose error grew by 2× is caught, one that grew by 1.4×
/// is not, and neither is one below the fixture's resolution.
#[test]
fn a_grown_error_is_caught() {
    let fixture = read_fixture();
    let stored = read_errors();
    let name = "preset/lee-1991-box.ron";
    let recorded = &stored.cases[name];
    let key = "peak_g";
    let old = recorded.errors[key];
    assert!(old > fixture.cases[name].values[key].resolution(key));
    let grown = |factor: f64| {
        let mut now = recorded.clone();
        now.errors.insert(key.into(), factor * old);
        regressions(name, &now, recorded, &fixture, name)
    };
    assert_eq!(grown(2.0).len(), 1, "{:?}", grown(2.0));
    assert!(grown(1.4).is_empty());
    let mut flipped = recorded.clone();
    flipped.verdicts_agree = false;
    assert_eq!(
        regressions(name, &flipped, recorded, &fixture, name).len(),
        usize::from(recorded.verdicts_agree)
    );
}

/// The record's median is the median of its own errors (it was written by [`record`]).
#[test]
fn the_recorded_median_is_its_errors_median() {
    let fixture = read_fixture();
    let stored: ErrorRecord = read_errors();
    let cases = cases();
    let errors: BTreeMap<String, ErrorCase> = stored.cases.clone();
    let (median, largest) = pooled(&errors, &cases, &fixture);
    assert_eq!(median, stored.median);
    assert_eq!(largest, stored.largest);
}
