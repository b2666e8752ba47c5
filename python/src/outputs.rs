//! The numbers a run reports, by key: what `Result.summary` holds and what `evaluate`'s
//! `outputs` name.
//!
//! This module is the only place of the binding that reads a run's outputs. Today it takes
//! [`airbag_core::Summary::numbers`] (the summary's fields by path: `peak_g`,
//! `bags[0].vented_mass_kg`, `checks[max_g].value`, …), the counts and flags that
//! `airbag simulate --json` prints beside them (`lid_reopenings`, `passes`, `oscillating`,
//! `tipped_over`) and the crew-tolerance keys it adds
//! ([`airbag_core::sizing::crew::simulate_json_fields`]: `dri`, `time_above_limit_s`, …), so
//! a key here is a numeric key of `simulate --json` and has the same value to the bit. A
//! flag is 1.0 (true) or 0.0 (false); a value that JSON prints as `null` is NaN.

use airbag_core::{Design, Run};

/// One reported number.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// Key, e.g. `peak_g`, `bags[0].peak_pressure_pa`, `checks[max_g].value`.
    pub key: String,
    /// The value.
    pub value: f64,
}

/// The crew-tolerance keys (those of `simulate --json` that the summary's numbers do not
/// hold): the crew report runs the spine model over the acceleration history, so only a run
/// with a trace reports them.
pub const CREW_KEYS: [&str; 7] = [
    "dri",
    "dri_limit",
    "dri_passed",
    "max_spine_compression_m",
    "time_above_limit_s",
    "time_above_limit_max_s",
    "time_above_limit_passed",
];

/// Every number a run of `design` reports, by key, in the order `simulate --json` prints
/// them (the summary, then the crew tolerance, then the flags). The crew-tolerance keys are
/// reported only when the run has a trace.
#[inline(never)]
pub fn outputs(design: &Design, run: &Run) -> Vec<Output> {
    let s = &run.summary;
    let mut out: Vec<Output> = s
        .numbers()
        .into_iter()
        .map(|(key, value)| Output { key, value })
        .collect();
    let mut push = |key: &str, value: f64| {
        if !out.iter().any(|o| o.key == key) {
            out.push(Output {
                key: key.to_owned(),
                value,
            });
        }
    };
    if !run.trace.is_empty() {
        for (key, v) in airbag_core::sizing::crew::simulate_json_fields(design, run) {
            if let Some(value) = json_number(&v) {
                push(&key, value);
            }
        }
    }
    push("lid_reopenings", f64::from(s.lid_reopenings));
    push("oscillating", flag(s.oscillating));
    if let Some(l) = &s.landing {
        push("tipped_over", flag(l.tipped_over));
    }
    push("passes", flag(s.passes));
    out
}

/// True when reading `keys` from a run of `design` needs the run's trace: a key of
/// [`CREW_KEYS`], or a design with a DRI criterion (its check and `passes` read the DRI).
pub fn needs_trace(design: &Design, keys: &[String]) -> bool {
    design.criteria.max_dri.is_some() || keys.iter().any(|k| CREW_KEYS.contains(&k.as_str()))
}

/// A JSON value as a number: numbers as they are, booleans as 1/0, `null` as NaN (what
/// `simulate --json` prints for a non-finite value); strings and objects are not numbers.
fn json_number(v: &serde_json::Value) -> Option<f64> {
    match v {
        serde_json::Value::Number(n) => n.as_f64(),
        serde_json::Value::Bool(b) => Some(flag(*b)),
        serde_json::Value::Null => Some(f64::NAN),
        _ => None,
    }
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// The unit of a key a run of `run`'s design reports, e.g. `g`, `Pa`, `m/s`; empty for a
/// ratio, a count or a flag.
pub fn unit(run: &Run, key: &str) -> String {
    check_unit(run, key).unwrap_or_else(|| unit_of(key).to_owned())
}

/// The unit of a check's value or limit (`checks[KEY].value`): the check's own.
fn check_unit(run: &Run, key: &str) -> Option<String> {
    let inner = key.strip_prefix("checks[")?;
    let (name, _) = inner.split_once(']')?;
    let c = run.summary.checks.iter().find(|c| c.key == name)?;
    Some(if c.unit == "–" {
        String::new()
    } else {
        c.unit.clone()
    })
}

/// The unit a key's name carries: the project names every dimensional quantity with its SI
/// unit as a suffix (`_m`, `_m2`, `_pa`, `_mps`, …); `_g` is the deceleration in g.
/// Ratios, counts and flags have none.
pub fn unit_of(key: &str) -> &'static str {
    let last = key.rsplit('.').next().unwrap_or(key);
    const SUFFIXES: [(&str, &str); 14] = [
        ("_kgps", "kg/s"),
        ("_mps", "m/s"),
        ("_dps", "deg/s"),
        ("_deg", "deg"),
        ("_m2", "m^2"),
        ("_m3", "m^3"),
        ("_pa", "Pa"),
        ("_kg", "kg"),
        ("_j", "J"),
        ("_n", "N"),
        ("_k", "K"),
        ("_s", "s"),
        ("_m", "m"),
        ("_g", "g"),
    ];
    SUFFIXES
        .iter()
        .find(|(s, _)| last.ends_with(s))
        .map_or("", |(_, u)| u)
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::document::presets::preset;

    fn run_of(name: &str) -> (Design, Run) {
        let d = preset(name).unwrap().unwrap();
        let mut run = airbag_core::simulate(&d).unwrap();
        airbag_core::sizing::crew::append_dri_check(&d, &mut run);
        (d, run)
    }

    #[test]
    fn every_summary_number_and_every_numeric_crew_key_is_reported_once() {
        let (d, run) = run_of("tl-stream.ron");
        let out = outputs(&d, &run);
        let keys: Vec<&str> = out.iter().map(|o| o.key.as_str()).collect();
        for (k, v) in run.summary.numbers() {
            let o = out.iter().find(|o| o.key == k).unwrap();
            assert_eq!(o.value.to_bits(), v.to_bits(), "{k}");
        }
        for (k, v) in airbag_core::sizing::crew::simulate_json_fields(&d, &run) {
            if !v.is_string() {
                assert!(keys.contains(&k.as_str()), "{k} missing");
            }
        }
        let mut unique = keys.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), keys.len(), "a key reported twice");
        let get = |k: &str| out.iter().find(|o| o.key == k).unwrap();
        assert_eq!(get("passes").value, flag(run.summary.passes));
        assert!(get("dri").value > 0.0);
        assert_eq!(unit(&run, "peak_g"), "g");
        assert_eq!(unit(&run, "bags[0].peak_pressure_pa"), "Pa");
        assert_eq!(unit(&run, "end_velocity_mps"), "m/s");
        assert_eq!(unit(&run, "work_ratio"), "");
        assert_eq!(unit(&run, "checks[max_g].limit"), "g");
    }

    #[test]
    fn the_crew_keys_are_the_numeric_keys_the_crew_report_adds() {
        let (d, run) = run_of("tl-stream.ron");
        let numbers: Vec<String> = run.summary.numbers().into_iter().map(|(k, _)| k).collect();
        let mut added: Vec<String> = airbag_core::sizing::crew::simulate_json_fields(&d, &run)
            .into_iter()
            .filter(|(k, v)| !v.is_string() && !numbers.contains(k))
            .map(|(k, _)| k)
            .collect();
        added.sort_unstable();
        let mut crew = CREW_KEYS.map(str::to_owned).to_vec();
        crew.sort_unstable();
        assert_eq!(added, crew);
        // A run without a trace reports everything else.
        let mut summary_only =
            airbag_core::simulate_with(&d, airbag_core::RunOptions { trace: false }).unwrap();
        airbag_core::sizing::crew::append_dri_check(&d, &mut summary_only);
        let with: Vec<String> = outputs(&d, &run).into_iter().map(|o| o.key).collect();
        let without: Vec<String> = outputs(&d, &summary_only)
            .into_iter()
            .map(|o| o.key)
            .collect();
        for k in &with {
            assert_eq!(without.contains(k), !crew.contains(k), "{k}");
        }
        assert!(needs_trace(&d, &["dri".to_owned()]));
        assert!(!needs_trace(&d, &["peak_g".to_owned()]));
    }

    #[test]
    fn rigid_body_runs_report_the_landing_keys() {
        let (d, run) = run_of("tl-stream-drift.ron");
        let out = outputs(&d, &run);
        for k in ["max_pitch_deg", "seat_peak_g", "tipped_over", "slide_m"] {
            assert!(out.iter().any(|o| o.key == k), "{k}");
        }
        assert_eq!(unit_of("max_pitch_deg"), "deg");
        assert_eq!(unit_of("seats[0].peak_g"), "g");
    }
}
