//! The `airbag` binary end to end: output, JSON keys, CSV, exit codes, errors on stderr.

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn airbag(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_airbag"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn simulate_prints_a_table_with_units() {
    let o = airbag(&["simulate", "presets/lee-1991-box.ron"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for want in [
        "peak deceleration",
        " g at ",
        " Pa at ",
        "work W",
        " J",
        "end of stroke",
    ] {
        assert!(s.contains(want), "missing {want:?} in\n{s}");
    }
}

#[test]
fn simulate_json_has_the_documented_keys() {
    let o = airbag(&["simulate", "presets/tl-stream.ron", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "peak_g",
        "min_g",
        "peak_pressure_pa",
        "peak_pressure_time_s",
        "work_j",
        "end_time_s",
        "end_height_m",
        "end_velocity_mps",
        "end_reason",
        "passes",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["end_velocity_mps"].as_f64().unwrap() < 0.0);
    assert_eq!(v["end_reason"], "bottomed_out");
}

#[test]
fn json_input_and_stdin_work() {
    let dir = std::env::temp_dir().join(format!("airbag-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ron_text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../presets/lee-1991-box.ron"
    ))
    .unwrap();
    let design = airbag_core::document::io::parse_design(
        &ron_text,
        airbag_core::document::io::Format::Ron,
        None,
    )
    .unwrap();
    let json_path = dir.join("lee.json");
    std::fs::write(
        &json_path,
        airbag_core::document::io::to_string(&design, airbag_core::document::io::Format::Json),
    )
    .unwrap();
    let from_json = airbag(&["simulate", json_path.to_str().unwrap(), "--json"]);
    assert!(from_json.status.success(), "{}", stderr(&from_json));

    let mut child = Command::new(env!("CARGO_BIN_EXE_airbag"))
        .args(["simulate", "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(ron_text.as_bytes())
        .unwrap();
    let from_stdin = child.wait_with_output().unwrap();
    assert!(from_stdin.status.success());
    let a: serde_json::Value = serde_json::from_slice(&from_json.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&from_stdin.stdout).unwrap();
    assert_eq!(a["peak_pressure_pa"], b["peak_pressure_pa"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn csv_has_a_header_with_units_and_one_row_per_point() {
    let out = std::env::temp_dir().join(format!("airbag-trace-{}.csv", std::process::id()));
    let o = airbag(&[
        "simulate",
        "presets/tl-stream.ron",
        "--csv",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("time [s],height [m],velocity [m/s],acceleration [g]"),
        "{header}"
    );
    assert!(header.contains("main gauge pressure [Pa]") && header.contains("main/lid area [m^2]"));
    let cols = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len() > 10);
    assert!(rows.iter().all(|r| r.split(',').count() == cols));
    std::fs::remove_file(&out).unwrap();
}

/// The rows of a trace CSV written by `simulate ARGS --csv OUT`: (time, column 6 = the first
/// bag's gauge pressure).
fn csv_rows(tag: &str, args: &[&str]) -> Vec<(f64, f64)> {
    let out = std::env::temp_dir().join(format!("airbag-{tag}-{}.csv", std::process::id()));
    let mut all = args.to_vec();
    all.extend(["--csv", out.to_str().unwrap()]);
    let o = airbag(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().contains(",box gauge pressure [Pa],"));
    lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[0], f[5])
        })
        .collect()
}

#[test]
fn interval_gives_rows_spaced_by_it() {
    let steps = csv_rows("steps", &["simulate", "presets/lee-1991-box.ron"]);
    let dt = 0.0002;
    let rows = csv_rows(
        "interval",
        &[
            "simulate",
            "presets/lee-1991-box.ron",
            "--interval",
            "0.0002",
        ],
    );
    // From t = 0, every 0.2 ms, to the end of the run, where the step trace ends too.
    let t: Vec<f64> = rows.iter().map(|r| r.0).collect();
    assert_eq!(t[0], 0.0);
    for w in t.windows(2) {
        assert!((w[1] - w[0] - dt).abs() < 1e-12, "{} then {}", w[0], w[1]);
    }
    let end = steps.last().unwrap().0;
    let last = *t.last().unwrap();
    assert!(last <= end && end - last < dt, "{last} vs {end}");
    assert_eq!(t.len(), (end / dt).floor() as usize + 1);
    assert!(
        t.len() > 10 * steps.len(),
        "{} rows vs {} steps",
        t.len(),
        steps.len()
    );
    // The rows are the same run sampled finer: their largest pressure is the run's refined
    // peak to 0.1 % (not above it), closer than the step trace's.
    let o = airbag(&["simulate", "presets/lee-1991-box.ron", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let peak_pa = v["peak_pressure_pa"].as_f64().unwrap();
    let largest = |r: &[(f64, f64)]| r.iter().map(|r| r.1).fold(f64::MIN, f64::max);
    let (fine, coarse) = (largest(&rows), largest(&steps));
    assert!(
        fine <= peak_pa * (1.0 + 1e-9) && fine > 0.999 * peak_pa,
        "{fine} vs {peak_pa}"
    );
    assert!(peak_pa - fine < peak_pa - coarse, "{fine} vs {coarse}");
    // Without --csv it is a usage error; a bad interval is the design's problem.
    let o = airbag(&[
        "simulate",
        "presets/lee-1991-box.ron",
        "--interval",
        "0.001",
    ]);
    assert_eq!(o.status.code(), Some(2), "--interval needs --csv");
    let out = std::env::temp_dir().join(format!("airbag-bad-interval-{}.csv", std::process::id()));
    let o = airbag(&[
        "simulate",
        "presets/lee-1991-box.ron",
        "--csv",
        out.to_str().unwrap(),
        "--interval=-1",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("solver.output_interval_s: must be positive, got -1"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn validate_exits_zero_when_valid_and_one_with_every_problem() {
    let ok = airbag(&["validate", "presets/tl-stream.ron"]);
    assert_eq!(ok.status.code(), Some(0));
    let bad = airbag(&["validate", "tests/fixtures/bad/lid-min-above-max.ron"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        stderr(&bad).contains("bags[0].vents[0].min_pressure_pa"),
        "{}",
        stderr(&bad)
    );
    let sim = airbag(&["simulate", "tests/fixtures/bad/negative-mass.ron"]);
    assert_eq!(sim.status.code(), Some(1));
    assert!(stderr(&sim).contains("payload.mass_kg"));
}

#[test]
fn usage_and_file_errors_exit_two_without_a_backtrace() {
    for args in [
        vec!["simulate"],
        vec!["frobnicate"],
        vec!["simulate", "no/such/file.ron"],
        vec!["simulate", "tests/fixtures/bad/truncated.ron"],
        vec!["simulate", "tests/fixtures/bad/unknown-field.ron"],
    ] {
        let o = airbag(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(!e.contains("panicked") && !e.contains("backtrace"), "{e}");
    }
    let o = airbag(&["simulate", "tests/fixtures/bad/unknown-field.ron"]);
    let e = stderr(&o);
    assert!(
        e.contains("unknown-field.ron:3:") && e.contains("paylaod") && e.contains("payload"),
        "{e}"
    );
}

#[test]
fn a_run_that_hits_the_step_cap_fails_cleanly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_airbag"))
        .args(["simulate", "-"])
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"(solver: (max_steps: 3))")
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cap of 3 steps"), "{}", stderr(&o));
}

#[test]
fn sweep_json_reports_counts_and_best_rows_with_paths() {
    let o = airbag(&[
        "sweep",
        "presets/tl-stream-sweep.ron",
        "--json",
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["evaluated"], 2592);
    assert_eq!(
        v["invalid_designs"], 720,
        "p_A-min at or above p_A-max in 10 of 36 pairs"
    );
    let valid = v["valid"].as_u64().unwrap();
    assert!(valid > 0 && valid < 2592 - 720);
    let best = v["best"].as_array().unwrap();
    assert!(!best.is_empty());
    for key in [
        "work_j",
        "peak_g",
        "peak_pressure_pa",
        "end_height_m",
        "end_velocity_mps",
    ] {
        assert!(best[0].get(key).is_some(), "missing {key}");
    }
    assert!(best[0]["parameters"]["bags[*].vents[lid].open_pressure_pa"].is_number());
    assert!(best[0]["peak_g"].as_f64().unwrap() <= 15.0);
    // Best first.
    let w: Vec<f64> = best.iter().map(|r| r["work_j"].as_f64().unwrap()).collect();
    assert!(w.windows(2).all(|p| p[0] >= p[1]));
    // The same with one thread: deterministic.
    let one = airbag(&[
        "sweep",
        "presets/tl-stream-sweep.ron",
        "--json",
        "--threads",
        "1",
    ]);
    let v1: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    assert_eq!(v1["best"], v["best"]);
}

#[test]
fn sweep_csv_has_every_grid_point() {
    let out = std::env::temp_dir().join(format!("airbag-sweep-{}.csv", std::process::id()));
    let o = airbag(&[
        "sweep",
        "presets/tl-stream-sweep.ron",
        "--csv",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 2593);
    // The workbench's export writes the same format (one writer in core).
    let paths: Vec<String> = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .skip(1)
        .take(6)
        .map(str::to_owned)
        .collect();
    assert_eq!(
        text.lines().next().unwrap(),
        airbag_core::study::sweep_csv::header(&paths).trim_end()
    );
    assert!(
        text.lines()
            .next()
            .unwrap()
            .contains(",status,objective,work_j [J],")
    );
    // Grid order, every row with the header's number of fields.
    let fields = text.lines().next().unwrap().split(',').count();
    for (i, l) in text.lines().skip(1).enumerate() {
        assert!(l.starts_with(&format!("{i},")), "{l}");
        if !l.contains('"') {
            assert_eq!(l.split(',').count(), fields, "{l}");
        }
    }
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn optimize_never_reports_worse_than_the_grid() {
    let o = airbag(&[
        "optimize",
        "presets/tl-stream-sweep.ron",
        "--json",
        "--objective",
        "min-peak-g",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["gain"].as_f64().unwrap() >= 0.0);
    let best = &v["best"][0];
    assert!(best["peak_g"].as_f64().unwrap() <= v["start"]["objective"].as_f64().unwrap() + 1e-12);
    assert!(v["evaluated"].as_u64().unwrap() > 2592);
}

#[test]
fn validate_report_runs_every_reference_case() {
    let o = airbag(&["validate-report", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let text = v.to_string();
    assert!(text.contains("Lee") && text.contains("2524"), "{text}");
}

#[test]
fn bad_sweep_files_are_usage_errors() {
    let dir = std::env::temp_dir().join(format!("airbag-badsweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../presets/tl-stream.ron"),
        dir.join("tl-stream.ron"),
    )
    .unwrap();
    let zero = dir.join("zero.ron");
    std::fs::write(
        &zero,
        r#"(design: Some("tl-stream.ron"), parameters: [(path: "payload.mass_kg", values: Range(lower: 1.0, upper: 2.0, points: 0))])"#,
    )
    .unwrap();
    let o = airbag(&["sweep", zero.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("zero points"), "{}", stderr(&o));
    let path = dir.join("path.ron");
    std::fs::write(
        &path,
        r#"(design: Some("tl-stream.ron"), parameters: [(path: "bags[*].vents[lid].colour", values: List([1.0]))])"#,
    )
    .unwrap();
    let o = airbag(&["sweep", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("colour"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// One expectation of `tests/fixtures/bad-expected.ron` (see `tests/bad_files.rs`).
#[derive(Debug, serde::Deserialize)]
struct BadFile {
    file: String,
    kind: BadKind,
    fragment: String,
    #[allow(dead_code)]
    line: Option<usize>,
    path: Option<String>,
}

#[derive(Debug, serde::Deserialize)]
enum BadKind {
    Parse,
    Invalid,
}

fn no_panic(e: &str) {
    assert!(
        !e.contains("panicked") && !e.contains("backtrace") && !e.contains("RUST_BACKTRACE"),
        "{e}"
    );
}

#[test]
fn validate_gives_every_bad_file_its_error_without_a_panic() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures");
    let text = std::fs::read_to_string(format!("{root}/bad-expected.ron")).unwrap();
    let expected: Vec<BadFile> = ron::from_str(&text).unwrap();
    assert!(expected.len() >= 30);
    let mut failures = Vec::new();
    for e in &expected {
        let rel = format!("tests/fixtures/bad/{}", e.file);
        let o = airbag(&["validate", &rel]);
        let err = stderr(&o);
        no_panic(&err);
        // 2: the file does not parse (a usage/file error); 1: it parses but is invalid.
        let want = match e.kind {
            BadKind::Parse => 2,
            BadKind::Invalid => 1,
        };
        if o.status.code() != Some(want) {
            failures.push(format!(
                "{}: exit {:?}, want {want}: {err}",
                e.file, o.status
            ));
        }
        if !err.contains(&e.fragment) || !err.contains(&e.file) {
            failures.push(format!("{}: stderr lacks {:?}: {err}", e.file, e.fragment));
        }
        if let Some(p) = &e.path
            && !err.contains(&format!("{p}: "))
        {
            failures.push(format!("{}: stderr lacks the path {p}: {err}", e.file));
        }
        // `simulate` refuses it the same way.
        let s = airbag(&["simulate", &rel]);
        no_panic(&stderr(&s));
        if s.status.code() != Some(want) {
            failures.push(format!("{}: simulate exit {:?}", e.file, s.status));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn sweep_refuses_every_bad_sweep_without_a_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/bad-sweeps");
    let mut failures = Vec::new();
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        let rel = format!("tests/fixtures/bad-sweeps/{name}");
        let o = airbag(&["sweep", &rel, "--threads", "1"]);
        let err = stderr(&o);
        no_panic(&err);
        if !matches!(o.status.code(), Some(1 | 2)) || err.is_empty() {
            failures.push(format!("{name}: exit {:?}: {err}", o.status));
        }
        n += 1;
    }
    assert!(n >= 10, "only {n} bad sweeps");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn simulate_json(args: &[&str]) -> serde_json::Value {
    let o = airbag(args);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn simulate_set_changes_the_design_before_the_run() {
    let base = simulate_json(&["simulate", "presets/tl-stream.ron", "--json"]);
    let heavier = simulate_json(&[
        "simulate",
        "presets/tl-stream.ron",
        "--json",
        "--set",
        "payload.mass_kg=800",
        "--set",
        "criteria.max_g=1",
    ]);
    assert!(heavier["work_j"].as_f64().unwrap() > base["work_j"].as_f64().unwrap());
    // Both settings apply: the peak g check is against the 1 g limit, and fails.
    let max_g = |v: &serde_json::Value| {
        v["checks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["key"] == "max_g")
            .cloned()
            .unwrap()
    };
    assert_eq!(max_g(&base)["limit"], 15.0);
    assert_eq!(max_g(&heavier)["limit"], 1.0);
    assert_eq!(max_g(&heavier)["passed"], false);
    assert_eq!(heavier["passes"], false);
    // An optional field that is off is switched on; a wildcard sets every bag.
    let dri = simulate_json(&[
        "simulate",
        "presets/tl-stream.ron",
        "--json",
        "--set",
        "criteria.max_dri=0.5",
        "--set",
        "bags[*].gas.gamma=1.3",
    ]);
    let checks = dri["checks"].as_array().unwrap();
    assert!(
        checks
            .iter()
            .any(|c| c["key"] == "max_dri" && c["passed"] == false),
        "{checks:?}"
    );
}

#[test]
fn simulate_set_with_the_output_interval_writes_a_finer_trace() {
    let dir = std::env::temp_dir().join(format!("airbag-cli-set-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows = |interval: &str| {
        let out = dir.join(format!("trace-{interval}.csv"));
        let o = airbag(&[
            "simulate",
            "presets/lee-1991-box.ron",
            "--csv",
            out.to_str().unwrap(),
            "--set",
            &format!("solver.output_interval_s={interval}"),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(&out).unwrap().lines().count()
    };
    assert!(rows("0.0002") > rows("0.002"));
}

#[test]
fn simulate_set_refuses_unknown_empty_and_non_numeric_settings() {
    for (arg, want) in [
        (
            "payload.weight=3",
            vec!["payload.weight", "known:", "payload.mass_kg"],
        ),
        (
            "bags[0].vents[lid].colour=1",
            vec!["colour", "open_pressure_pa"],
        ),
        (
            "bags[nosuch].gas.gamma=1.3",
            vec!["bags[nosuch].gas.gamma", "selects no field"],
        ),
        (
            "impact.height_m=2",
            vec!["impact.height_m", "selects no field"],
        ),
        (
            "payload.mass_kg=heavy",
            vec!["payload.mass_kg=heavy", "not a finite number"],
        ),
        ("payload.mass_kg=nan", vec!["not a finite number"]),
        ("payload.mass_kg", vec!["expected PATH=VALUE"]),
    ] {
        let o = airbag(&["simulate", "presets/tl-stream.ron", "--set", arg]);
        assert_eq!(o.status.code(), Some(2), "{arg}: {}", stderr(&o));
        let e = stderr(&o);
        for w in want {
            assert!(e.contains(w), "{arg}: missing {w:?} in {e}");
        }
        assert!(o.stdout.is_empty(), "{arg}");
    }
}

#[test]
fn simulate_set_to_an_invalid_value_fails_validation_with_the_field_path() {
    let o = airbag(&[
        "simulate",
        "presets/tl-stream.ron",
        "--set",
        "payload.mass_kg=-5",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("payload.mass_kg"), "{}", stderr(&o));
}

#[test]
fn params_lists_every_table_entry() {
    let o = airbag(&["params"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert_eq!(
        s.lines().count(),
        airbag_core::document::catalog::TABLE.len()
    );
    for want in [
        "payload.mass_kg",
        "Mass",
        "kg",
        "bags[B].vents[V].min_pressure_pa",
    ] {
        assert!(s.contains(want), "missing {want} in\n{s}");
    }
}

#[test]
fn landing_paths_set_rigid_body_designs_and_name_the_missing_section_otherwise() {
    let o = airbag(&[
        "simulate",
        "presets/tl-stream-level.ron",
        "--set",
        "landing.touchdown.drift_speed_mps=2",
        "--set",
        "landing.mounts[main].x_m=0.1",
        "--json",
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", stderr(&o));
    let o = airbag(&[
        "simulate",
        "presets/tl-stream.ron",
        "--set",
        "landing.touchdown.drift_speed_mps=2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("has no `landing` section"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_canopy_pull_is_in_the_json_and_its_paths_need_its_section() {
    let base = simulate_json(&["simulate", "presets/tl-stream-canopy-drag.ron", "--json"]);
    let c = &base["canopy"];
    assert!(c["peak_force_n"].as_f64().unwrap() > 1000.0, "{c}");
    assert!(c["work_j"].as_f64().unwrap() > 0.0, "{c}");
    assert!(c["released_time_s"].is_null(), "{c}");
    let e = &base["landing_energy"];
    assert_eq!(e["canopy_work_j"], c["work_j"]);
    // A release set from the command line fires, and the slide shortens.
    let released = simulate_json(&[
        "simulate",
        "presets/tl-stream-canopy-drag.ron",
        "--set",
        "landing.canopy.release_time_s=0.5",
        "--json",
    ]);
    assert_eq!(released["canopy"]["released_time_s"].as_f64(), Some(0.5));
    assert!(released["slide_m"].as_f64().unwrap() < base["slide_m"].as_f64().unwrap());
    // Without a canopy section its paths name what is missing.
    let o = airbag(&[
        "simulate",
        "presets/tl-stream-crosswind.ron",
        "--set",
        "landing.canopy.collapse_time_s=5",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("has no `canopy`"), "{}", stderr(&o));
    let o = simulate_json(&["simulate", "presets/tl-stream-crosswind.ron", "--json"]);
    assert!(
        o.get("canopy").is_none(),
        "a design without a canopy has no canopy key"
    );
}

#[test]
fn docs_parameters_md_is_what_the_table_generates() {
    let o = airbag(&["params", "--markdown"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/parameters.md"
    ))
    .unwrap_or_default();
    assert!(
        stdout(&o) == committed,
        "docs/parameters.md is out of date: run `cargo run --bin airbag -- params --markdown > docs/parameters.md`"
    );
}

#[test]
fn share_prints_a_link_that_decodes_to_the_design() {
    let o = airbag(&[
        "share",
        "presets/lee-1991-box.ron",
        "--base",
        "https://example.org/wb/",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let link = stdout(&o).trim().to_owned();
    assert!(link.starts_with("https://example.org/wb/#d=1"), "{link}");
    let fragment = link.split_once('#').unwrap().1;
    assert!(
        fragment[2..]
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_'),
        "not URL-safe: {fragment}"
    );
    let back = airbag(&["share", "--decode", &link]);
    assert!(back.status.success(), "{}", stderr(&back));
    let original = airbag_core_design("presets/lee-1991-box.ron");
    let decoded: airbag_core::Design = ron::from_str(&stdout(&back)).unwrap();
    assert_eq!(decoded, original);
    // A damaged link: exit 2 with one line on stderr.
    let bad = airbag(&["share", "--decode", &link[..link.len() - 30]]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("damaged"), "{}", stderr(&bad));
}

fn airbag_core_design(path: &str) -> airbag_core::Design {
    let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(path);
    airbag_core::document::io::load_design(&full).unwrap()
}

#[test]
fn simulate_prints_and_reports_a_hinged_lids_largest_angle() {
    // The drop rig with its variable vent replaced by the hinged lid it describes.
    let mut design = airbag_core_design("presets/drop-rig-variable-vent.ron");
    let lid = &design.bags[0].vents[0];
    let flap = lid
        .hinged_like(0.1, 0.05, 0.3, 30.0)
        .expect("the rig's vent is variable");
    design.bags[0].vents[0] = flap;
    let dir = std::env::temp_dir().join(format!("airbag-cli-hinged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rig-flap.ron");
    std::fs::write(
        &path,
        airbag_core::document::io::to_string(&design, airbag_core::document::io::Format::Ron),
    )
    .unwrap();
    let o = airbag(&["simulate", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    let line = s
        .lines()
        .find(|l| l.contains("vent rig/lid"))
        .unwrap_or_else(|| panic!("no vent row in\n{s}"));
    assert!(line.contains("max lid angle "), "{line}");
    assert!(line.contains("° at "), "{line}");
    let json = airbag(&["simulate", path.to_str().unwrap(), "--json"]);
    assert!(json.status.success(), "{}", stderr(&json));
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let angle = v["bags"][0]["vents"][0]["max_lid_angle_deg"]
        .as_f64()
        .expect("a max lid angle in the JSON");
    assert!(angle > 0.0 && angle <= 30.0 + 1e-9, "{angle}");
    // A fixed or variable vent's row has none.
    let plain = airbag(&["simulate", "presets/drop-rig-variable-vent.ron"]);
    assert!(!stdout(&plain).contains("max lid angle"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn docs_outputs_md_is_what_the_table_generates() {
    let o = airbag(&["outputs", "--markdown"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let committed =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/outputs.md"))
            .unwrap_or_default();
    assert!(
        stdout(&o) == committed,
        "docs/outputs.md is out of date: run `cargo run --bin airbag -- outputs --markdown > docs/outputs.md`"
    );
}

#[test]
fn outputs_lists_every_key_and_each_reads_back_from_simulate_json() {
    let o = airbag(&["outputs"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(text.lines().count(), airbag_core::run::outputs::TABLE.len());
    for k in [
        "peak_g",
        "bags[B].vents[V].burst_time_s",
        "seats[S].peak_g",
        "dri",
    ] {
        assert!(text.lines().any(|l| l.starts_with(&format!("{k} "))), "{k}");
    }
    // Every top-level output of the table is a key of simulate --json with the same value
    // (a rigid-body design, so that the landing's are there too).
    let v = simulate_json(&["simulate", "presets/tl-stream-crosswind.ron", "--json"]);
    let d = airbag_core_design("presets/tl-stream-crosswind.ron");
    let mut run = airbag_core::simulate(&d).unwrap();
    airbag_core::sizing::crew::append_dri_check(&d, &mut run);
    for out in airbag_core::run::outputs::TABLE.iter().filter(|o| o.json) {
        let want = out.read_run(&run.summary, Some(&run.trace));
        assert_eq!(v[out.key].as_f64(), want, "{}", out.key);
    }
    // And the nested ones under the same names (bags, vents, seats, checks).
    // A key as a JSON pointer: `bags[0].vents[1].burst_time_s` is /bags/0/vents/1/burst_time_s.
    let mut seen = 0;
    for (k, x) in airbag_core::run::outputs::values(&run.summary, Some(&run.trace)) {
        if k.starts_with("checks[") || !k.contains(['.', '[']) {
            continue;
        }
        let pointer = format!("/{}", k.replace("].", "/").replace(['[', '.'], "/"));
        assert_eq!(v.pointer(&pointer).and_then(|j| j.as_f64()), Some(x), "{k}");
        seen += 1;
    }
    assert!(seen > 20, "{seen}");
}
