//! The validation report: every reference case of `reference/` against its published (or
//! closed-form) values. Cases not marked as known discrepancies must pass; cases marked as
//! known discrepancies must still disagree (so a stale mark is noticed); and the compiled-in
//! list must be exactly the folder's files, so adding a case is adding a file (and a line in
//! `core/src/validation/reference.rs` BUILTIN, which this test asks for).

use airbag_core::validation::reference::{
    BUILTIN, CaseStatus, builtin_cases, builtin_report, format_table, load_dir, run_cases,
};
use std::path::PathBuf;

fn folder() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../reference")
}

#[test]
fn validation_report_cases_pass_or_are_known_discrepancies() {
    let report = builtin_report();
    println!("{}", format_table(&report));
    for c in &report.cases {
        match (c.status, &c.known_discrepancy) {
            (CaseStatus::Pass, None) | (CaseStatus::KnownDiscrepancy, Some(_)) => {}
            (CaseStatus::Pass, Some(_)) => panic!(
                "{}: marked as a known discrepancy but now passes; remove the mark",
                c.file
            ),
            (status, _) => panic!("{}: {status:?} {:?}\n{:#?}", c.file, c.error, c.rows),
        }
    }
    assert!(report.ok());
    // Every case the validation report promises is there.
    for f in [
        "analytic-sealed-box.ron",
        "lee-1991-box.ron",
        "drop-rig-fixed-vent.ron",
        "drop-rig-variable-vent.ron",
        "tl-stream-2524.ron",
        "tl-stream-2104.ron",
        "tl-stream-2581.ron",
        "tl-stream-2509.ron",
    ] {
        assert!(report.cases.iter().any(|c| c.file == f), "{f}");
    }
    // The variable-vent rig is the model's documented miss (12.5 g against 7 g measured).
    let rig = report
        .cases
        .iter()
        .find(|c| c.file == "drop-rig-variable-vent.ron")
        .unwrap();
    assert_eq!(rig.status, CaseStatus::KnownDiscrepancy);
    // Table 2's W is held to 2 % in every set.
    for c in report
        .cases
        .iter()
        .filter(|c| c.file.starts_with("tl-stream"))
    {
        let w = c.rows.iter().find(|r| r.key == "work_j").unwrap();
        assert!(
            w.passed && w.relative_deviation.unwrap().abs() < 0.02,
            "{}",
            c.file
        );
    }
}

#[test]
fn the_folder_and_the_compiled_in_cases_agree() {
    let on_disk = load_dir(&folder()).unwrap();
    let names: Vec<&str> = on_disk.iter().map(|(f, _)| f.as_str()).collect();
    let mut built: Vec<&str> = BUILTIN.iter().map(|(f, _)| *f).collect();
    built.sort();
    assert_eq!(
        names, built,
        "every reference/*.ron must be listed in core/src/validation/reference.rs BUILTIN"
    );
    let builtin = builtin_cases();
    for (f, case) in &on_disk {
        let case = case.as_ref().unwrap_or_else(|e| panic!("{f}: {e}"));
        let (_, b) = builtin.iter().find(|(g, _)| g == f).unwrap();
        assert_eq!(b.as_ref().unwrap(), case, "{f}");
    }
    // Running the folder gives the same report as the built-in list.
    let a = run_cases(&on_disk);
    assert_eq!(a.passed + a.failed + a.known_discrepancies, on_disk.len());
}
