//! `airbag dakota` and `airbag eval` on parameter files written in Dakota's documented formats
//! (standard, APREPRO, `interface batch`) and a SALib-style whitespace matrix.

use std::process::{Command, Output};

fn airbag(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_airbag"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .unwrap()
}

fn tmp(name: &str) -> String {
    std::env::temp_dir()
        .join(format!("airbag-dakota-{}-{name}", std::process::id()))
        .display()
        .to_string()
}

const DIR: &str = "cli/tests/fixtures/dakota";
const DESIGN: &str = "presets/tl-stream.ron";

/// The same numbers from `simulate --json` of the design with mass and speed set.
fn expected(mass: f64, speed: f64) -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../presets/tl-stream.ron"
    ))
    .unwrap()
    .replace("mass_kg: 600.0", &format!("mass_kg: {mass:?}"))
    .replace("speed_mps: 12.0", &format!("speed_mps: {speed:?}"));
    // Unique per call: tests run in parallel.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let f = tmp(&format!("design-{k}.ron"));
    std::fs::write(&f, text).unwrap();
    let o = airbag(&["simulate", &f, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_file(f).unwrap();
    serde_json::from_slice(&o.stdout).unwrap()
}

fn results(params: &str) -> String {
    let out = tmp(&format!("{params}.out"));
    let o = airbag(&["dakota", DESIGN, &format!("{DIR}/{params}"), &out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(out).unwrap();
    text
}

#[test]
fn standard_and_aprepro_parameters_give_the_simulated_values() {
    let want = expected(550.0, 11.5);
    // Dakota 6.16 and newer append a metadata block to each evaluation.
    for params in [
        "params.in",
        "params.aprepro",
        "params-metadata.in",
        "params-metadata.aprepro",
    ] {
        let text = results(params);
        let lines: Vec<(f64, &str)> = text
            .lines()
            .map(|l| {
                let (v, d) = l.split_once(' ').unwrap();
                (v.parse().unwrap(), d)
            })
            .collect();
        let names: Vec<&str> = lines.iter().map(|l| l.1).collect();
        assert_eq!(names, ["peak_g", "work_j", "dri"], "{params}");
        for (v, d) in lines {
            assert_eq!(v, want[d].as_f64().unwrap(), "{params}: {d}");
        }
    }
}

#[test]
fn batch_results_are_separated_by_hash_lines_and_an_invalid_design_fails() {
    let text = results("params.batch");
    let blocks: Vec<&str> = text.split("#\n").collect();
    assert_eq!(blocks.len(), 3, "{text}");
    assert!(blocks[0].ends_with(" peak_g\n"));
    assert_eq!(blocks[1], "fail\n");
    let v: f64 = blocks[2]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(v, expected(600.0, 12.0)["peak_g"].as_f64().unwrap());
}

#[test]
fn unknown_responses_and_paths_are_usage_errors() {
    let p = tmp("bad.in");
    std::fs::write(
        &p,
        "1 variables\n5.5e2 payload.mass_kg\n1 functions\n1 ASV_1:colour\n0 derivative_variables\n0 analysis_components\n1:1 eval_id\n",
    )
    .unwrap();
    let o = airbag(&["dakota", DESIGN, &p, &tmp("bad.out")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("peak_g"));
    std::fs::write(
        &p,
        "1 variables\n5.5e2 payload.weight\n1 functions\n1 ASV_1:peak_g\n",
    )
    .unwrap();
    let o = airbag(&["dakota", DESIGN, &p, &tmp("bad.out")]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_file(p).unwrap();
}

#[test]
fn eval_maps_a_matrix_row_by_row_with_nan_for_failures() {
    let out = tmp("y.txt");
    let o = airbag(&[
        "eval",
        DESIGN,
        "--input",
        &format!("{DIR}/salib-x.txt"),
        "--output",
        &out,
        "--parameters",
        "payload.mass_kg,impact.speed_mps",
        "--responses",
        "peak_g,end_velocity_mps",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    let want = expected(550.0, 11.5);
    assert_eq!(
        rows[0],
        vec![
            want["peak_g"].as_f64().unwrap(),
            want["end_velocity_mps"].as_f64().unwrap()
        ]
    );
    assert!(rows[1].iter().all(|v| v.is_nan()));
    assert_eq!(
        rows[2][0],
        expected(600.0, 12.0)["peak_g"].as_f64().unwrap()
    );
    std::fs::remove_file(out).unwrap();
}

#[test]
fn responses_are_any_output_of_the_table_by_index_or_name() {
    let out = tmp("y-table.txt");
    let o = airbag(&[
        "eval",
        DESIGN,
        "--input",
        &format!("{DIR}/salib-x.txt"),
        "--output",
        &out,
        "--parameters",
        "payload.mass_kg,impact.speed_mps",
        "--responses",
        "bags[0].peak_pressure_pa,bags[main].vents[lid].burst_time_s,checks[max_g].value,energy.work_j,rebound_speed_mps",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(out).unwrap();
    let row: Vec<f64> = text
        .lines()
        .next()
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    let want = expected(550.0, 11.5);
    let lid = want["bags"][0]["vents"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["name"] == "lid")
        .unwrap();
    let max_g = want["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["key"] == "max_g")
        .unwrap();
    assert_eq!(
        row[0],
        want["bags"][0]["peak_pressure_pa"].as_f64().unwrap()
    );
    assert_eq!(row[1], lid["burst_time_s"].as_f64().unwrap());
    assert_eq!(row[2], max_g["value"].as_f64().unwrap());
    assert_eq!(row[3], want["energy"]["work_j"].as_f64().unwrap());
    // The run stops at the stop: it has no rebound speed, and the column says so.
    assert!(want["rebound_speed_mps"].is_null());
    assert!(row[4].is_nan());
}

#[test]
fn a_landing_response_of_a_vertical_design_is_a_usage_error_before_any_run() {
    let o = airbag(&[
        "eval",
        DESIGN,
        "--input",
        &format!("{DIR}/salib-x.txt"),
        "--output",
        &tmp("never.txt"),
        "--parameters",
        "payload.mass_kg,impact.speed_mps",
        "--responses",
        "peak_g,max_pitch_deg",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("max_pitch_deg") && err.contains("landing"),
        "{err}"
    );
}
