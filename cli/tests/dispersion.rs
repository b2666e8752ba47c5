//! `airbag dispersion`, `airbag merge` and the sweep's `--shard`, end to end.

use std::process::{Command, Output};

fn airbag_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_airbag"));
    c.args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("SLURM_ARRAY_TASK_MIN");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn airbag(args: &[&str]) -> Output {
    airbag_env(args, &[])
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn without_timing(mut v: serde_json::Value) -> serde_json::Value {
    v.as_object_mut().unwrap().remove("elapsed_s");
    v
}

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("airbag-disp-{}-{name}", std::process::id()))
}

const SPEC: &str = "presets/tl-stream-dispersion.ron";

#[test]
fn dispersion_json_has_the_documented_keys() {
    let v = json(&airbag(&[
        "dispersion",
        SPEC,
        "--samples",
        "230",
        "--seed",
        "7",
        "--json",
    ]));
    assert_eq!(v["samples"], 230);
    assert_eq!(v["seed"], 7);
    let criteria = v["criteria"].as_array().unwrap();
    let keys: Vec<&str> = criteria
        .iter()
        .map(|c| c["key"].as_str().unwrap())
        .collect();
    assert!(
        keys.contains(&"max_g") && keys.last() == Some(&"all"),
        "{keys:?}"
    );
    for c in criteria {
        let (f, p) = (
            c["failures"].as_u64().unwrap(),
            c["probability"].as_f64().unwrap(),
        );
        assert!((p - f as f64 / 230.0).abs() < 1e-15);
        let i = c["interval"].as_array().unwrap();
        assert!(i[0].as_f64().unwrap() <= p && p <= i[1].as_f64().unwrap());
        if f == 0 {
            // 230 zero-failure samples demonstrate 0.99 at 90 % confidence.
            assert!(c["reliability_90"].as_f64().unwrap() >= 0.99);
        }
    }
    for k in [
        "peak_g",
        "peak_pressure_pa",
        "end_speed_mps",
        "dri",
        "time_above_threshold_s",
    ] {
        let p = &v["percentiles"][k];
        let (p5, p50, p95) = (
            p["p5"].as_f64().unwrap(),
            p["p50"].as_f64().unwrap(),
            p["p95"].as_f64().unwrap(),
        );
        assert!(p5 <= p50 && p50 <= p95, "{k}");
    }
    assert_eq!(v["sensitivity"].as_array().unwrap().len(), 7);
    assert!(v["convergence"].as_array().unwrap().len() >= 4);
}

/// The rigid-body wind-drift dispersion: every sample the same on one thread as on two, to
/// the bit (the JSON carries each statistic with its full precision, and the worst samples).
#[test]
fn the_wind_dispersion_does_not_depend_on_the_thread_count() {
    let run = |threads: &str| {
        let v = json(&airbag(&[
            "dispersion",
            "presets/tl-stream-wind-dispersion.ron",
            "--samples",
            "12",
            "--json",
            "--threads",
            threads,
        ]));
        without_timing(v)
    };
    let one = run("1");
    assert_eq!(one["samples"], 12);
    assert_eq!(one["ran"], 12, "{one}");
    // Every sample ran (none invalid or failed), and the drift did disperse the outcome.
    let p = &one["percentiles"]["peak_g"];
    assert!(
        p["p5"].as_f64().unwrap() < p["p95"].as_f64().unwrap(),
        "{p}"
    );
    assert_eq!(one, run("2"));
}

#[test]
fn shards_merge_into_the_single_run_and_slurm_variables_pick_the_shard() {
    let args = ["dispersion", SPEC, "--samples", "250", "--json"];
    let single = json(&airbag(&args));
    let mut files = Vec::new();
    for i in 0..3 {
        let o = if i == 1 {
            // The middle shard from SLURM's variables (task ids 5..7).
            airbag_env(
                &args,
                &[
                    ("SLURM_ARRAY_TASK_ID", "6"),
                    ("SLURM_ARRAY_TASK_COUNT", "3"),
                    ("SLURM_ARRAY_TASK_MIN", "5"),
                ],
            )
        } else {
            let shard = format!("{i}/3");
            let mut a = args.to_vec();
            a.extend(["--shard", &shard, "--threads", "1"]);
            airbag(&a)
        };
        let v = json(&o);
        assert_eq!(v["kind"], "airbag-dispersion-part");
        assert_eq!(v["shard"][0], i);
        let f = tmp(&format!("part{i}.json"));
        std::fs::write(&f, &o.stdout).unwrap();
        files.push(f);
    }
    let mut m = vec!["merge"];
    // In any order.
    let names: Vec<String> = files
        .iter()
        .rev()
        .map(|f| f.display().to_string())
        .collect();
    m.extend(names.iter().map(String::as_str));
    let merged = json(&airbag(&m));
    assert_eq!(without_timing(merged), without_timing(single));
    // A missing shard is refused.
    let o = airbag(&["merge", &names[0], &names[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    for f in files {
        std::fs::remove_file(f).unwrap();
    }
}

#[test]
fn csv_has_one_row_per_sample_and_worst_samples_load_as_designs() {
    let csv = tmp("samples.csv");
    let dir = tmp("worst");
    let o = airbag(&[
        "dispersion",
        SPEC,
        "--samples",
        "40",
        "--csv",
        csv.to_str().unwrap(),
        "--worst-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 41);
    assert!(text.lines().next().unwrap().contains("impact.speed_mps"));
    let designs: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(designs.len(), 10);
    let first = designs[0].as_ref().unwrap().path();
    let s = airbag(&["simulate", first.to_str().unwrap(), "--json"]);
    assert!(s.status.success(), "{}", stderr(&s));
    std::fs::remove_file(csv).unwrap();
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_shards_and_specs_are_usage_errors() {
    for shard in ["3/3", "x/2", "1"] {
        let o = airbag(&["dispersion", SPEC, "--samples", "10", "--shard", shard]);
        assert_eq!(o.status.code(), Some(2), "{shard}");
        assert!(stderr(&o).starts_with("airbag: "), "{}", stderr(&o));
    }
    let o = airbag(&["dispersion", SPEC, "--samples", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("samples"), "{}", stderr(&o));
}

#[test]
fn sweep_shards_merge_into_the_unsharded_sweep() {
    let args = ["sweep", "presets/tl-stream-sweep.ron", "--json"];
    let single = json(&airbag(&args));
    let mut names = Vec::new();
    for i in 0..2 {
        let shard = format!("{i}/2");
        let mut a = args.to_vec();
        a.extend(["--shard", &shard]);
        let o = airbag(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        let f = tmp(&format!("sweep{i}.json"));
        std::fs::write(&f, &o.stdout).unwrap();
        names.push(f.display().to_string());
    }
    let merged = json(&airbag(&["merge", &names[1], &names[0]]));
    assert_eq!(without_timing(merged), without_timing(single));
    for f in names {
        std::fs::remove_file(f).unwrap();
    }
}

#[test]
fn the_slurm_scripts_run_an_array_and_merge_it() {
    let out = tmp("slurm");
    let result = tmp("slurm-result.json");
    let bin = env!("CARGO_BIN_EXE_airbag");
    let env = |extra: &[(&'static str, String)]| -> Vec<(&'static str, String)> {
        let mut v = vec![
            ("AIRBAG", bin.to_owned()),
            ("OUT", out.display().to_string()),
            ("SAMPLES", "120".to_owned()),
            ("RESULT", result.display().to_string()),
        ];
        v.extend(extra.iter().cloned());
        v
    };
    let run = |script: &str, vars: Vec<(&str, String)>| {
        let mut c = Command::new("bash");
        c.arg(script)
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
            .env_remove("SLURM_ARRAY_TASK_MIN");
        for (k, v) in vars {
            c.env(k, v);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{script}: {}", stderr(&o));
    };
    for task in 0..4 {
        run(
            "cli/slurm/dispersion-array.sh",
            env(&[
                ("SLURM_ARRAY_TASK_ID", task.to_string()),
                ("SLURM_ARRAY_TASK_COUNT", "4".to_owned()),
                ("SLURM_CPUS_PER_TASK", "1".to_owned()),
            ]),
        );
    }
    run("cli/slurm/merge.sh", env(&[]));
    let merged: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&result).unwrap()).unwrap();
    let single = json(&airbag(&["dispersion", SPEC, "--samples", "120", "--json"]));
    assert_eq!(without_timing(merged), without_timing(single));
    std::fs::remove_dir_all(out).unwrap();
    std::fs::remove_file(result).unwrap();
}

#[test]
fn defaults_disperse_a_design_s_default_inputs() {
    let o = airbag(&[
        "dispersion",
        "presets/tl-stream.ron",
        "--defaults",
        "--samples",
        "12",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["samples"], 12);
    // The window's and the CLI's defaults are core's: four inputs for the TL Stream.
    let inputs: Vec<&str> = v["sensitivity"][0]["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["path"].as_str().unwrap())
        .collect();
    assert_eq!(inputs.len(), 4, "{inputs:?}");
    assert!(inputs.contains(&"bags[*].vents[*].discharge"), "{inputs:?}");
    // Without --defaults a design is not a spec.
    let o = airbag(&["dispersion", "presets/tl-stream.ron", "--samples", "2"]);
    assert_eq!(o.status.code(), Some(2));
}
