//! Drop-test data end to end: a synthetic measurement made from a simulation (deterministic
//! noise, a logger clock offset, awkward units) written as CSV, read back, aligned, filtered
//! and compared; and the malformed files of `fixtures/droptest/`.

use airbag_core::document::presets::preset;
use airbag_core::physics::atmosphere::STANDARD_GRAVITY;
use airbag_core::validation::cfc::Cfc;
use airbag_core::validation::droptest::{
    Alignment, ColumnSelector, DropTest, DropTestError, ImportOptions, Quantity, load_csv,
    parse_csv,
};
use airbag_core::validation::metrics::{
    COMPARE_TRACE_INTERVAL_S, CompareOptions, Comparison, SimulatedChannels, SyntheticSpec,
    compare, format_table, synthetic_test,
};
use airbag_core::{Design, simulate};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures/droptest")
        .join(name)
}

/// The paper's logger (section 1.7): 5000 Hz. Touch-down at 12.3 ms on the logger's clock.
const OFFSET_S: f64 = 0.0123;

fn synthetic(design: &Design, spec: &SyntheticSpec) -> DropTest {
    let mut dense = design.clone();
    dense.solver.output_interval_s = Some(COMPARE_TRACE_INTERVAL_S);
    let run = simulate(&dense).unwrap();
    let sim = SimulatedChannels::from_run(&dense, &run, None).unwrap();
    synthetic_test(&sim, spec)
}

fn spec(seed: u64, duration_s: f64) -> SyntheticSpec {
    SyntheticSpec {
        sample_rate_hz: 5000.0,
        offset_s: OFFSET_S,
        duration_s,
        pressure_noise_pa: 100.0,
        accel_noise_mps2: 0.5 * STANDARD_GRAVITY,
        seed,
    }
}

fn print(c: &Comparison) {
    println!("{}", format_table(c));
}

#[test]
fn synthetic_rig_drop_recovers_the_offset_and_near_zero_error() {
    let d = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
    let measured = synthetic(&d, &spec(11, 0.5));
    let text = DropTest::to_logger_csv(&measured);
    let test = parse_csv(&text, "synthetic.csv", &ImportOptions::default()).unwrap();
    assert_eq!(test.format.delimiter, ';');
    assert!(test.format.decimal_comma);
    assert_eq!(
        test.quantities(),
        vec![
            Quantity::Pressure,
            Quantity::Acceleration,
            Quantity::Displacement
        ]
    );
    for alignment in ["accel:5g", "pressure:1kPa"] {
        let options = CompareOptions {
            alignment: Alignment::parse(alignment).unwrap(),
            ..CompareOptions::default()
        };
        let c = compare(&d, &test, &options).unwrap();
        print(&c);
        assert!(
            (c.offset_s - OFFSET_S).abs() < 3e-4,
            "{alignment}: offset {} vs {OFFSET_S}",
            c.offset_s
        );
        for q in [
            Quantity::Pressure,
            Quantity::Acceleration,
            Quantity::Displacement,
        ] {
            let m = c.channel(q).unwrap();
            assert!(
                m.peak_error_pct.unwrap().abs() < 3.0,
                "{alignment} {q}: {m:?}"
            );
            assert!(m.peak_time_error_s.abs() < 2e-3, "{alignment} {q}: {m:?}");
            assert!(m.nrmse_pct.unwrap() < 3.0, "{alignment} {q}: {m:?}");
        }
        // The overlays a GUI draws: the measured record on the simulation's clock.
        let o = &c.overlays[0];
        assert!((o.measured.time_s[0] + c.offset_s).abs() < 1e-9);
        assert_eq!(o.measured.time_s.len(), measured.len());
    }
}

#[test]
fn manual_offset_and_a_cfc_filter_keep_the_errors_small() {
    let d = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
    let test = synthetic(&d, &spec(3, 0.5));
    let options = CompareOptions {
        alignment: Alignment::parse("offset:12.3ms").unwrap(),
        filter: Some(Cfc::Cfc180),
        ..CompareOptions::default()
    };
    let c = compare(&d, &test, &options).unwrap();
    print(&c);
    assert_eq!(c.offset_s, OFFSET_S);
    assert_eq!(c.filter_cfc, Some(180));
    let a = c.channel(Quantity::Acceleration).unwrap();
    // The noise (0.5 g peak to peak) is mostly filtered out; the pulse, some 0.1 s long, is
    // far below CFC 180's 300 Hz and keeps its peak.
    assert!(a.peak_error_pct.unwrap().abs() < 2.0, "{a:?}");
    assert!(a.nrmse_pct.unwrap() < 1.0, "{a:?}");
    let overlay = c
        .overlays
        .iter()
        .find(|o| o.quantity == Quantity::Acceleration)
        .unwrap();
    assert!(overlay.measured_unfiltered.is_some());
}

#[test]
fn a_multi_bag_design_compares_the_named_bag() {
    let d = preset("tl-stream-2524.ron").unwrap().unwrap();
    let test = synthetic(&d, &spec(5, 1.5));
    let options = CompareOptions {
        alignment: Alignment::parse("accel:2g").unwrap(),
        bag: Some("main".into()),
        ..CompareOptions::default()
    };
    let c = compare(&d, &test, &options).unwrap();
    print(&c);
    assert_eq!(c.bag, "main");
    assert!((c.offset_s - OFFSET_S).abs() < 3e-4, "{}", c.offset_s);
    let p = c.channel(Quantity::Pressure).unwrap();
    assert!(p.peak_error_pct.unwrap().abs() < 3.0, "{p:?}");
    let bad = CompareOptions {
        bag: Some("tail".into()),
        ..CompareOptions::default()
    };
    let e = compare(&d, &test, &bad).unwrap_err();
    assert!(e.to_string().contains("left-wing"), "{e}");
}

#[test]
fn a_threshold_the_simulation_never_reaches_is_a_clear_error() {
    let d = preset("drop-rig-fixed-vent.ron").unwrap().unwrap();
    let test = synthetic(&d, &spec(1, 0.5));
    let options = CompareOptions {
        alignment: Alignment::parse("accel:500g").unwrap(),
        ..CompareOptions::default()
    };
    let e = compare(&d, &test, &options).unwrap_err();
    assert!(e.to_string().contains("never reaches"), "{e}");
}

fn load(name: &str) -> Result<DropTest, DropTestError> {
    load_csv(&fixture(name), &ImportOptions::default())
}

#[test]
fn bad_number_names_row_column_and_value() {
    let e = load("bad-number.csv").unwrap_err();
    let msg = e.to_string();
    println!("{msg}");
    match e {
        DropTestError::BadNumber {
            line,
            row,
            column,
            value,
            ..
        } => {
            assert_eq!((line, row), (4, 3));
            assert_eq!(column, "pressure [kPa]");
            assert_eq!(value, "0.2O");
        }
        other => panic!("{other:?}"),
    }
    assert!(msg.contains("line 4") && msg.contains("`0.2O`"), "{msg}");
}

#[test]
fn missing_column_lists_the_header() {
    let mut o = ImportOptions::default();
    o.mapping.pressure = Some(ColumnSelector::parse("pressure:kPa").unwrap());
    let e = load_csv(&fixture("missing-column.csv"), &o).unwrap_err();
    println!("{e}");
    assert!(matches!(e, DropTestError::MissingColumn { .. }), "{e:?}");
    assert!(e.to_string().contains("`acceleration [g]`"), "{e}");
    // Without the explicit mapping the file is fine: time and acceleration are detected.
    let t = load("missing-column.csv").unwrap();
    assert_eq!(t.quantities(), vec![Quantity::Acceleration]);
}

#[test]
fn empty_and_header_only_files_are_refused() {
    assert!(matches!(
        load("empty.csv"),
        Err(DropTestError::Empty { .. })
    ));
    assert!(matches!(
        load("header-only.csv"),
        Err(DropTestError::TooFewRows { found: 0, .. })
    ));
    let e = load("no-such-file.csv").unwrap_err();
    assert!(matches!(e, DropTestError::Io { .. }), "{e:?}");
}

#[test]
fn ragged_row_is_located() {
    let e = load("ragged.csv").unwrap_err();
    println!("{e}");
    assert!(
        matches!(
            e,
            DropTestError::RaggedRow {
                line: 4,
                row: 3,
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn decimal_comma_with_semicolons_reads_correctly() {
    let t = load("decimal-comma-semicolon.csv").unwrap();
    assert_eq!(t.format.delimiter, ';');
    assert!(t.format.decimal_comma);
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    assert!(close(&t.time_s, &[0.0, 0.0002, 0.0004, 0.0006]));
    assert!(close(
        t.pressure_pa.as_ref().unwrap(),
        &[0.0, 125.0, 250.0, 1500.0]
    ));
    assert!(close(
        t.accel_mps2.as_ref().unwrap(),
        &[-1.0, -0.95, 0.5, 1.25].map(|g| g * STANDARD_GRAVITY)
    ));
    assert!(close(
        t.lid_fraction.as_ref().unwrap(),
        &[0.0, 0.0, 0.125, 1.0]
    ));
    // Read as if it used a decimal point, the same file fails on its first number, with a hint.
    let o = ImportOptions {
        decimal_comma: Some(false),
        ..ImportOptions::default()
    };
    let e = load_csv(&fixture("decimal-comma-semicolon.csv"), &o).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("decimal comma?"), "{e}");
}

#[test]
fn time_units_and_order_are_checked() {
    assert!(matches!(
        load("time-not-increasing.csv"),
        Err(DropTestError::TimeNotIncreasing { row: 3, .. })
    ));
    let e = load("unknown-unit.csv").unwrap_err();
    assert!(matches!(e, DropTestError::UnknownUnit { .. }), "{e:?}");
    assert!(e.to_string().contains("kpsi"), "{e}");
    let e = load("missing-unit.csv").unwrap_err();
    assert!(matches!(e, DropTestError::MissingUnit { .. }), "{e:?}");
    // Giving the unit on the command line's NAME:UNIT form fixes it.
    let o = ImportOptions {
        mapping: airbag_core::validation::droptest::ColumnMapping {
            time: Some(ColumnSelector::parse("time:s").unwrap()),
            ..Default::default()
        },
        ..ImportOptions::default()
    };
    let t = load_csv(&fixture("missing-unit.csv"), &o).unwrap();
    assert_eq!(t.pressure_pa.unwrap(), vec![0.0, 500.0]);
}
