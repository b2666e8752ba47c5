//! A short, bounded stand-in for the cargo-fuzz targets in `fuzz/` (which need nightly): random
//! bytes and mutated preset text go through parse → validate → simulate with a small step cap.
//! Properties: no panic, and a design that validates yields a finite summary (or a step-cap or
//! integrator error, never `Invalid`). `PROPTEST_CASES` raises the case counts.

use airbag_core::document::io::{self, Format};
use airbag_core::document::presets::PRESETS;
use airbag_core::{RunOptions, SimError, Summary, simulate_with};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

/// Step cap for these runs: enough for most presets, bounded for absurd designs.
const MAX_STEPS: usize = 2_000;

fn config(default: u32) -> Config {
    Config {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    }
}

/// `Err` names the first summary number that is NaN or infinite.
fn finite(s: &Summary) -> Result<(), String> {
    match s.numbers().into_iter().find(|(_, x)| !x.is_finite()) {
        Some((k, x)) => Err(format!("summary.{k} = {x}")),
        None => Ok(()),
    }
}

/// How many inputs parsed, validated and ran (printed with `--nocapture`).
static RAN: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Parse in both formats; simulate whatever validates. `Err` is a property failure.
fn exercise(text: &str) -> Result<(), String> {
    for format in [Format::Ron, Format::Json] {
        let Ok(mut d) = io::parse_design(text, format, Some("input")) else {
            continue;
        };
        if d.validate().is_err() {
            continue;
        }
        d.solver.max_steps = d.solver.max_steps.min(MAX_STEPS);
        RAN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let trace = d
            .solver
            .output_interval_s
            .is_none_or(|dt| d.solver.max_time_s / dt <= 1e4);
        match simulate_with(&d, RunOptions { trace }) {
            Ok(run) => finite(&run.summary)?,
            Err(SimError::MaxStepsReached { .. } | SimError::Integrator(_)) => {}
            Err(SimError::Invalid(p)) => return Err(format!("validated, then refused: {p}")),
        }
    }
    Ok(())
}

/// Numbers a mutation writes over a numeric literal.
fn wild_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0.0".to_owned()),
        Just("-1.0".to_owned()),
        Just("1e308".to_owned()),
        Just("-1e308".to_owned()),
        Just("NaN".to_owned()),
        Just("inf".to_owned()),
        Just("1e-300".to_owned()),
        Just("18446744073709551615".to_owned()),
        any::<f64>().prop_map(|x| format!("{x:?}")),
        (-1e4f64..1e4).prop_map(|x| format!("{x:?}")),
    ]
}

/// One edit of a text: write a number over the k-th numeric literal or scale it, delete a
/// span, insert junk, or truncate.
#[derive(Clone, Debug)]
enum Edit {
    Number(usize, String),
    Scale(usize, f64),
    Delete(usize, usize),
    Insert(usize, String),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        3 => (any::<usize>(), wild_number()).prop_map(|(k, n)| Edit::Number(k, n)),
        4 => (any::<usize>(), 0.2f64..5.0).prop_map(|(k, f)| Edit::Scale(k, f)),
        1 => (any::<usize>(), 1usize..40).prop_map(|(at, n)| Edit::Delete(at, n)),
        1 => (any::<usize>(), "[(),:\\[\\]\"a-zA-Z0-9_. ]{1,12}").prop_map(|(at, s)| Edit::Insert(at, s)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ]
}

/// Byte ranges of the numeric literals of a text.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric());
        if starts {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b"._eE+-".contains(&b[j])) {
                j += 1;
            }
            out.push((s, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The nearest char boundary at or below `at`.
fn floor(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(mut text: String, edits: &[Edit]) -> String {
    for e in edits {
        let n = text.len().max(1);
        match e {
            Edit::Number(k, value) => {
                let spans = numbers(&text);
                if let Some(&(s, t)) = spans.get(k % spans.len().max(1)) {
                    text.replace_range(s..t, value);
                }
            }
            Edit::Scale(k, f) => {
                let spans = numbers(&text);
                if let Some(&(s, t)) = spans.get(k % spans.len().max(1))
                    && let Ok(x) = text[s..t].parse::<f64>()
                {
                    // Keep integers integers (format_version, max_steps).
                    let v = if text[s..t].contains(['.', 'e', 'E']) {
                        format!("{:?}", x * f)
                    } else {
                        format!("{}", (x * f).round() as i64)
                    };
                    text.replace_range(s..t, &v);
                }
            }
            Edit::Delete(at, len) => {
                let s = floor(&text, at % n);
                let t = floor(&text, s + len);
                text.replace_range(s..t, "");
            }
            Edit::Insert(at, s) => {
                let at = floor(&text, at % n);
                text.insert_str(at, s);
            }
            Edit::Truncate(at) => {
                let at = floor(&text, at % n);
                text.truncate(at);
            }
        }
    }
    text
}

/// A preset as RON (its file) or as JSON.
fn preset_text() -> impl Strategy<Value = String> {
    (0..PRESETS.len(), any::<bool>()).prop_map(|(i, json)| {
        let (name, text) = PRESETS[i];
        if json {
            let d = io::parse_design(text, Format::Ron, Some(name)).unwrap();
            io::to_string(&d, Format::Json)
        } else {
            text.to_owned()
        }
    })
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = exercise(&text) {
            prop_assert!(false, "{e}");
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn mutated_presets_never_panic_and_stay_finite(
        text in preset_text(),
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        let text = apply(text, &edits);
        if let Err(e) = exercise(&text) {
            prop_assert!(false, "{e}\n{text}");
        }
    }
}

#[test]
fn the_literal_finder_sees_every_number_of_a_preset() {
    let spans = numbers("(a: 1.0, b: -2e-3, c: x2, d: [3, 4.5])");
    let found: Vec<&str> = spans
        .iter()
        .map(|&(s, t)| &"(a: 1.0, b: -2e-3, c: x2, d: [3, 4.5])"[s..t])
        .collect();
    assert_eq!(found, ["1.0", "-2e-3", "3", "4.5"]);
}

/// Most mutated presets must still reach the simulator, or the property tests nothing.
#[test]
fn mutated_presets_mostly_reach_the_simulator() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = (preset_text(), prop::collection::vec(edit(), 1..4));
    let before = RAN.load(std::sync::atomic::Ordering::Relaxed);
    for _ in 0..40 {
        let (text, edits) = strategy.new_tree(&mut runner).unwrap().current();
        exercise(&apply(text, &edits)).unwrap();
    }
    let ran = RAN.load(std::sync::atomic::Ordering::Relaxed) - before;
    // Other tests in this binary may run at the same time and add to the count.
    assert!(ran >= 16, "only {ran} of 40 mutated presets validated");
}
