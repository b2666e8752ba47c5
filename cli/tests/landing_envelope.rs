//! `airbag landing-envelope`, end to end.

use std::process::{Command, Output};

fn airbag(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_airbag"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The level TL Stream: a crosswind drift passes up to the searched limit in both mirror
/// directions alike; along the fuselage friction pitches it onto its propeller at once
/// (docs/landing.md, "The landing envelope"), and the limiting criterion says so.
#[test]
fn the_level_tl_streams_envelope_is_mirror_symmetric_and_names_its_limit() {
    let v = json(&airbag(&[
        "landing-envelope",
        "presets/tl-stream-level.ron",
        "--directions",
        "0,90,270",
        "--max-speed",
        "8",
        "--json",
    ]));
    let dirs = v["directions"].as_array().unwrap();
    assert_eq!(dirs.len(), 3);
    assert_eq!(v["max_speed_mps"], 8.0);
    assert_eq!(v["cancelled"], false);
    let runs: u64 = dirs.iter().map(|d| d["runs"].as_u64().unwrap()).sum();
    assert_eq!(v["runs"].as_u64().unwrap(), runs);
    let fore = &dirs[0];
    assert_eq!(fore["direction_deg"], 0.0);
    let fails = fore["failing_speed_mps"].as_f64().unwrap();
    let passes = fore["max_speed_mps"].as_f64().unwrap();
    assert!(passes < fails && fails - passes <= 0.05 + 1e-12, "{fore}");
    assert!(fails < 1.0, "{fore}");
    assert_eq!(fore["limiting"][0], "no_strike");
    for side in &dirs[1..] {
        assert_eq!(side["max_speed_mps"], 8.0, "{side}");
        assert!(side["failing_speed_mps"].is_null());
        assert_eq!(side["limiting"].as_array().unwrap().len(), 0);
    }
    assert_eq!(dirs[1]["runs"], dirs[2]["runs"]);
    // The text form prints one row per direction.
    let o = airbag(&[
        "landing-envelope",
        "presets/tl-stream-level.ron",
        "--directions",
        "90",
        "--max-speed",
        "4",
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("90°"), "{text}");
}

/// A vertical design has no landing envelope: an error naming the missing section, exit 1.
#[test]
fn a_vertical_design_is_refused_with_the_reason() {
    let o = airbag(&["landing-envelope", "presets/tl-stream.ron"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no landing section"), "{err}");
}

/// `airbag sweep` and `airbag optimize` on landing results: the landing sweep spec ranks by the
/// least airframe clearance under its constraints, `--maximize envelope.min_speed_mps` ranks
/// by the envelope searched on each design, and a constraint on an output the design cannot
/// have, or written wrongly, is refused with its field.
#[test]
fn sweeps_and_optimisers_search_on_landing_results() {
    let spec = "presets/tl-stream-landing-sweep.ron";
    let v = json(&airbag(&["sweep", spec, "--json"]));
    assert_eq!(v["objective"], "Maximize(\"least_clearance_m\")");
    assert_eq!(
        v["constraints"],
        serde_json::json!(["seat_peak_g <= 15", "budget.mtow_fraction <= 0.1"])
    );
    let best = v["best"].as_array().unwrap();
    assert!(!best.is_empty() && best.len() <= 6, "{v}");
    let objectives: Vec<f64> = best
        .iter()
        .map(|r| r["objective"].as_f64().unwrap())
        .collect();
    assert!(
        objectives.windows(2).all(|w| w[0] >= w[1]),
        "{objectives:?}"
    );
    assert!(
        objectives.iter().all(|c| *c > 0.0),
        "no strike: positive clearances"
    );
    // The best row's clearance is the one a run of that design gives.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../presets/tl-stream-landing-sweep.ron"
    ))
    .unwrap();
    let sweep: airbag_core::study::sweep::SweepSpec = ron::from_str(&text).unwrap();
    let base = airbag_core::document::presets::preset("tl-stream-level.ron")
        .unwrap()
        .unwrap();
    let grid = airbag_core::study::sweep::Grid::new(&base, &sweep).unwrap();
    let values: Vec<f64> = sweep
        .parameters
        .iter()
        .map(|p| best[0]["parameters"][&p.path].as_f64().unwrap())
        .collect();
    use airbag_core::run::simulation::{RunOptions, Simulator};
    let run = Simulator::new()
        .run(&grid.design(&values), RunOptions { trace: false })
        .unwrap();
    let clearance = run.summary.landing.unwrap().clearance.unwrap().least_m;
    assert_eq!(clearance, objectives[0]);

    let v = json(&airbag(&[
        "sweep",
        spec,
        "--maximize",
        "envelope.min_speed_mps",
        "--constraint",
        "least_clearance_m>=0.1",
        "--json",
    ]));
    assert_eq!(v["objective"], "Maximize(\"envelope.min_speed_mps\")");
    let speeds: Vec<f64> = v["best"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["objective"].as_f64().unwrap())
        .collect();
    assert!(!speeds.is_empty());
    assert!(speeds.windows(2).all(|w| w[0] >= w[1]), "{speeds:?}");
    assert!(speeds.iter().all(|s| (0.0..=3.0).contains(s)), "{speeds:?}");

    let v = json(&airbag(&[
        "optimize",
        spec,
        "--max-iters",
        "4",
        "--constraint",
        "seat_peak_g<=14",
        "--json",
    ]));
    assert_eq!(v["constraints"].as_array().unwrap().len(), 3);
    assert!(v["best"][0]["valid"].as_bool().unwrap_or(false), "{v}");

    let o = airbag(&[
        "sweep",
        "presets/tl-stream-sweep.ron",
        "--constraint",
        "least_clearance_m>=0",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("constraints[0].measure") && e.contains("no landing section"),
        "{e}"
    );
    let o = airbag(&["sweep", spec, "--constraint", "peak_g=15"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("KEY<=VALUE"));
}
