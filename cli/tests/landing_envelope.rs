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
