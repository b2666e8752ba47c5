//! The Lee (1988) balloon-skirt drops (NATICK/TR-88/059) against this model, held at the
//! disagreement docs/validation.md documents ('Lee (1988) balloon-skirt drops').
//!
//! Every case is a known discrepancy: against the report's own 1 g spread the model is 14–66 %
//! off. So that the documented figures stay true, each expected quantity's relative deviation
//! is held within [`BAND`] of the figure in [`DOCUMENTED`]: a change that makes the model
//! worse against the drops fails here, and so does one that makes it better, which should
//! then update the table in the docs and this list. The same runs show the trends the docs
//! rely on (the peak falls with the vent area up to 20 in², the 25 in² bag bottoms out or
//! nearly, a one-chamber choke only stiffens the bag).

use airbag_core::run::results::EndReason;
use airbag_core::validation::reference::{CaseReport, CaseStatus, builtin_cases, run_case};

/// How far (as a fraction) a relative deviation may move from its documented figure.
const BAND: f64 = 0.02;

/// `(case file, key, documented relative deviation)`; for a published range, the deviation from
/// its nearer end. The same figures are in docs/validation.md.
const DOCUMENTED: &[(&str, &str, f64)] = &[
    ("lee-1988-test-38.ron", "peak_g", 0.342),
    ("lee-1988-test-39.ron", "peak_g", 0.282),
    ("lee-1988-test-40.ron", "peak_g", -0.261),
    ("lee-1988-test-41.ron", "peak_g", 0.317),
    ("lee-1988-test-42.ron", "peak_g", 0.143),
    ("lee-1988-test-42.ron", "peak_g_time_s", -0.246),
    ("lee-1988-test-42.ron", "peak_pressure_pa", 0.348),
    ("lee-1988-test-43.ron", "peak_g", -0.275),
    ("lee-1988-test-31.ron", "peak_g", 0.659),
    ("lee-1988-test-31.ron", "peak_g_time_s", -0.234),
    ("lee-1988-test-31.ron", "peak_pressure_pa", 0.328),
    ("lee-1988-test-32.ron", "peak_g", 0.622),
    ("lee-1988-test-32.ron", "peak_g_time_s", -0.169),
    ("lee-1988-test-32.ron", "peak_pressure_pa", 0.387),
    ("lee-1988-test-37.ron", "peak_g", 0.320),
    ("lee-1988-test-37.ron", "peak_g_time_s", -0.242),
    ("lee-1988-test-37.ron", "peak_pressure_pa", 0.283),
];

fn reports() -> Vec<CaseReport> {
    builtin_cases()
        .into_iter()
        .filter(|(f, _)| f.starts_with("lee-1988-"))
        .map(|(f, c)| run_case(&f, &c.unwrap_or_else(|e| panic!("{f}: {e}"))))
        .collect()
}

fn peak_g(reports: &[CaseReport], file: &str) -> f64 {
    let c = reports.iter().find(|c| c.file == file).unwrap();
    c.rows
        .iter()
        .find(|r| r.key == "peak_g")
        .unwrap()
        .computed
        .unwrap()
}

#[test]
fn lee_1988_drops_disagree_by_the_documented_figures() {
    let reports = reports();
    assert_eq!(
        reports.len(),
        9,
        "six single-chamber and three choked drops"
    );
    for c in &reports {
        assert_eq!(
            c.status,
            CaseStatus::KnownDiscrepancy,
            "{}: {:?}",
            c.file,
            c.error
        );
        for r in &c.rows {
            let (_, _, documented) = DOCUMENTED
                .iter()
                .find(|(f, k, _)| *f == c.file && *k == r.key)
                .unwrap_or_else(|| panic!("{} {}: not in DOCUMENTED", c.file, r.key));
            let rel = r.relative_deviation.unwrap();
            assert!(
                (rel - documented).abs() <= BAND,
                "{} {}: {:+.1} % from the published value, documented {:+.1} %",
                c.file,
                r.key,
                100.0 * rel,
                100.0 * documented
            );
        }
    }
    // Every documented figure belongs to a row.
    for (f, k, _) in DOCUMENTED {
        assert!(
            reports
                .iter()
                .any(|c| c.file == *f && c.rows.iter().any(|r| r.key == *k)),
            "{f} {k}"
        );
    }
}

#[test]
fn lee_1988_trends_the_docs_rely_on() {
    let r = reports();
    // The single chamber's peak falls with the vent area at both drop heights (Lee's falls
    // to an optimum near 20 in² and rises again at 25 in²: the model's does not rise).
    assert!(peak_g(&r, "lee-1988-test-38.ron") > peak_g(&r, "lee-1988-test-39.ron"));
    assert!(peak_g(&r, "lee-1988-test-39.ron") > peak_g(&r, "lee-1988-test-40.ron"));
    assert!(peak_g(&r, "lee-1988-test-41.ron") > peak_g(&r, "lee-1988-test-42.ron"));
    assert!(peak_g(&r, "lee-1988-test-42.ron") > peak_g(&r, "lee-1988-test-43.ron"));
    // With 25 in² at 5 ft the bag bottoms out, with 10 in² it stops well above the ground.
    let end = |f: &str| r.iter().find(|c| c.file == f).unwrap().end_reason;
    assert_eq!(end("lee-1988-test-40.ron"), Some(EndReason::BottomedOut));
    assert_eq!(end("lee-1988-test-38.ron"), Some(EndReason::Stopped));
    // A choke modelled as an orifice in series with the vents only stiffens the one chamber:
    // the 6.3 in choke raises the peak where Lee measured it lower by about 30 %.
    assert!(peak_g(&r, "lee-1988-test-31.ron") > peak_g(&r, "lee-1988-test-42.ron"));
    // The peak rises with the drop speed (test 32 at 6 ft, test 37 at 9 ft).
    assert!(peak_g(&r, "lee-1988-test-37.ron") > peak_g(&r, "lee-1988-test-32.ron"));
}
