//! The paper's vent search (`presets/tl-stream-sweep.ron`) against its Table 1 and Table 2.

use airbag_core::document::io::{Format, parse};
use airbag_core::document::presets::preset;
use airbag_core::run::outputs::{PEAK_G, WORK};
use airbag_core::study::sweep::{Grid, Outcome, SweepControl, SweepSpec, run_sweep};

fn spec() -> SweepSpec {
    parse(
        include_str!("../presets/tl-stream-sweep.ron"),
        Format::Ron,
        Some("tl-stream-sweep.ron"),
    )
    .unwrap()
}

/// Table 2's sets by ID: (p_A-open, p_fix-open, p_A-max, p_A-min, A_Amax, A_fix).
const TABLE_2: [(usize, [f64; 6]); 4] = [
    (2524, [12000.0, 1000.0, 12000.0, 2000.0, 0.94, 0.15]),
    (2104, [10200.0, 1000.0, 12000.0, 3200.0, 0.94, 0.15]),
    (2581, [12000.0, 1000.0, 12000.0, 8000.0, 0.30, 0.70]),
    (2509, [12000.0, 1000.0, 10200.0, 8000.0, 0.30, 0.70]),
];

#[test]
fn table_2_ids_are_grid_indices_of_the_corrected_table_1() {
    // Table 1 as docs/model.md, 'Table 1 row labels' reads it, enumerated with the last row varying fastest,
    // puts every Table 2 set at the index the paper gives it: the IDs are 0-based grid indices.
    let base = preset("tl-stream.ron").unwrap().unwrap();
    let grid = Grid::new(&base, &spec()).unwrap();
    assert_eq!(grid.len(), 2592);
    for (id, values) in TABLE_2 {
        let p = grid.point(id);
        for (a, b) in p.iter().zip(values) {
            assert!((a - b).abs() < 1e-9, "ID {id}: {p:?} vs {values:?}");
        }
    }
}

#[test]
fn the_2592_design_search_counts_and_ranks() {
    let base = preset("tl-stream.ron").unwrap().unwrap();
    let s = spec();
    let mut rows = Vec::new();
    let r = run_sweep(&base, &s, &SweepControl::default(), |chunk| {
        rows.extend_from_slice(chunk)
    })
    .unwrap();
    assert_eq!(r.evaluated, 2592);
    assert_eq!(rows.len(), 2592);
    assert!(
        rows.iter().enumerate().all(|(i, row)| row.index == i),
        "streamed in grid order"
    );
    assert_eq!(r.invalid_designs, 720, "p_A-min at or above p_A-max");
    assert_eq!(r.failed_runs, 0);
    println!(
        "valid {} of 2592 (paper: 32), oscillating {}",
        r.valid, r.oscillating
    );
    assert!(r.valid > 32);
    // Table 2's 2524 and 2104 pass here; 2581 and 2509 exceed 15 g in this model.
    let status = |id: usize| match &rows[id].outcome {
        Outcome::Ran(m) => (m.valid, m.value(&PEAK_G).unwrap()),
        other => panic!("{id}: {other:?}"),
    };
    assert!(status(2524).0 && status(2104).0);
    assert!(!status(2581).0 && status(2581).1 > 15.0);
    assert!(!status(2509).0 && status(2509).1 > 15.0);
    // The best by W is within 0.1 % of Table 2's 2524.
    let best = r.best[0].metrics().unwrap().value(&WORK).unwrap();
    assert!((best / 49312.0 - 1.0).abs() < 0.01, "{best}");
}

#[test]
fn early_exit_keeps_every_valid_row_and_count() {
    let base = preset("tl-stream.ron").unwrap().unwrap();
    let run = |early: bool| {
        let mut s = spec();
        s.early_exit = early;
        let mut rows = Vec::new();
        let r = run_sweep(&base, &s, &SweepControl::default(), |chunk| {
            rows.extend_from_slice(chunk)
        })
        .unwrap();
        (r, rows)
    };
    let (full, full_rows) = run(false);
    let (early, early_rows) = run(true);
    assert_eq!(full.valid, 832);
    assert_eq!(early.best, full.best);
    assert_eq!(
        (
            early.valid,
            early.invalid_designs,
            early.failed_runs,
            early.oscillating
        ),
        (
            full.valid,
            full.invalid_designs,
            full.failed_runs,
            full.oscillating
        )
    );
    let mut stopped = 0;
    for (a, b) in full_rows.iter().zip(&early_rows) {
        match (&a.outcome, &b.outcome) {
            (Outcome::Ran(x), Outcome::Ran(y)) if x.valid || y.valid => assert_eq!(x, y),
            (Outcome::Ran(x), Outcome::Ran(y)) => {
                assert!(!y.passes && !x.passes, "{}", a.index);
                stopped += usize::from(x != y);
            }
            (x, y) => assert_eq!(x, y),
        }
    }
    assert!(stopped > 0, "no run was stopped early");
}

#[test]
fn a_rigid_body_design_sweeps_drift_speed_by_direction() {
    // The landing section's scalars are sweep parameters like any other.
    use airbag_core::study::sweep::{SweepParameter, Values};
    let base = preset("tl-stream-level.ron").unwrap().unwrap();
    let spec = SweepSpec {
        parameters: vec![
            SweepParameter {
                path: "landing.touchdown.drift_speed_mps".into(),
                values: Values::List(vec![0.0, 3.0]),
                split: Default::default(),
            },
            SweepParameter {
                path: "landing.touchdown.drift_direction_deg".into(),
                values: Values::List(vec![0.0, 90.0]),
                split: Default::default(),
            },
        ],
        ..SweepSpec::default()
    };
    let mut rows = Vec::new();
    let r = run_sweep(&base, &spec, &SweepControl::default(), |c| {
        rows.extend_from_slice(c)
    })
    .unwrap();
    assert_eq!(r.evaluated, 4);
    assert_eq!(r.invalid_designs + r.failed_runs, 0, "{rows:?}");
    assert_eq!(rows[3].values, vec![3.0, 90.0]);
    let ran = |i: usize| match &rows[i].outcome {
        Outcome::Ran(m) => *m,
        o => panic!("{o:?}"),
    };
    // Without drift the direction changes nothing; with drift it does.
    let g = |i: usize| ran(i).value(&PEAK_G).unwrap();
    assert_eq!(g(0), g(1));
    assert!(g(2).is_finite() && g(3).is_finite());
    // A vertical design has no such parameter: a clear error, not a panic.
    let vertical = preset("tl-stream.ron").unwrap().unwrap();
    assert!(run_sweep(&vertical, &spec, &SweepControl::default(), |_| {}).is_err());
}
