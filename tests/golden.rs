//! Golden summaries: every built-in preset and every reference case against the results the
//! solver gave when this fixture was written (`tests/fixtures/golden/summaries.ron`), so that a
//! speed-up that moves a result is noticed.
//!
//! Every value must stay within [`REL`] relative of the stored one, or within its absolute
//! floor where the value is near 0 (see [`floor`]); the end reason must be the same.
//! To regenerate the fixture after an intended change of results (say why in the commit):
//! `AIRBAG_REGENERATE_GOLDEN=1 cargo test -p airbag-integration-tests --test golden`.

use airbag_core::document::presets::{PRESETS, preset};
use airbag_core::sizing::crew::dri;
use airbag_core::validation::reference::builtin_cases;
use airbag_core::{Design, RunOptions, simulate, simulate_with};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Largest relative change allowed in any value (–).
const REL: f64 = 1e-6;

/// The stored results of one design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Golden {
    /// Peak deceleration (g).
    peak_g: f64,
    /// Lowest acceleration (g).
    min_g: f64,
    /// Peak gauge pressure (Pa).
    peak_pressure_pa: f64,
    /// Its time (s).
    peak_pressure_time_s: f64,
    /// Work done by the bags (J).
    work_j: f64,
    /// End of stroke (s).
    end_time_s: f64,
    /// End height (m).
    end_height_m: f64,
    /// End velocity (m/s).
    end_velocity_mps: f64,
    /// End reason, snake case.
    end_reason: String,
    /// Dynamic Response Index of the traced run (–).
    dri: f64,
    /// The landing's results, for rigid-body designs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    landing: Option<LandingGolden>,
}

/// The stored landing results of one rigid-body design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct LandingGolden {
    /// Largest pitch (degrees).
    max_pitch_deg: f64,
    /// Largest roll (degrees).
    max_roll_deg: f64,
    /// Smallest support margin (m).
    tip_margin_m: f64,
    /// Whether it tipped over.
    tipped_over: bool,
    /// When the first airframe point struck, if one did (s).
    strike_time_s: Option<f64>,
    /// Horizontal travel of the CG (m).
    slide_m: f64,
    /// Largest seat peak (g).
    seat_peak_g: f64,
    /// End of the landing (s).
    landing_end_time_s: f64,
}

/// Absolute floor for each value, in its unit: a change below it passes whatever the relative
/// change. Velocities and heights at the end of a stroke that stops are ~0 and carry the
/// event locator's 1e-12 s times the acceleration; 1e-9 m/s and 1e-9 m are far below anything
/// that matters. Accelerations get 1e-9 g, pressures 1e-6 Pa, the end time 1e-9 s, work
/// 1e-6 J, and the DRI 1e-9.
///
/// The time of the pressure peak gets 2e-6 s: the time of a smooth maximum is ill-conditioned
/// (an error δ in it changes the value by only ~curvature·δ²), and the fixture's values were
/// found by 18 golden-section reductions, a final bracket of 1.7e-4 of the step, 0.5–2e-6 s for
/// these steps of 3e-3–1e-2 s; Brent's method now finds them to 1e-6 of the step, and they
/// moved by at most 5.2e-7 s (9.5e-6 relative), inside the old bracket.
///
/// A level landing's pitch, roll and slide are rounding noise (1e-11° and 1e-13 m): angles
/// get 1e-9°, the slide 1e-9 m.
fn floor(key: &str) -> f64 {
    match key {
        "peak_g" | "min_g" | "dri" => 1e-9,
        "peak_pressure_pa" | "work_j" => 1e-6,
        "peak_pressure_time_s" => 2e-6,
        "end_time_s" => 1e-9,
        _ => 1e-9,
    }
}

fn fixture() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/golden/summaries.ron")
}

/// Every design the fixture covers, by a unique name: the presets, the reference cases, and the
/// two benchmarked presets at the sweep's tolerance (1e-6) and the benchmarks' loose one (1e-5).
fn designs() -> Vec<(String, Design)> {
    let mut out = Vec::new();
    for (name, _) in PRESETS {
        out.push((format!("preset/{name}"), preset(name).unwrap().unwrap()));
    }
    for (file, case) in builtin_cases() {
        let case = case.unwrap();
        out.push((format!("reference/{file}"), case.resolve_design().unwrap()));
    }
    // The TL Stream as benchmarked: set 2509 (the default design, `tl-stream.ron`, is 2524).
    for name in ["lee-1991-box.ron", "tl-stream-2509.ron"] {
        for rtol in [1e-6, 1e-5] {
            let mut d = preset(name).unwrap().unwrap();
            d.solver.rtol = rtol;
            out.push((format!("preset/{name}@rtol={rtol:e}"), d));
        }
    }
    out
}

fn results() -> BTreeMap<String, Golden> {
    designs()
        .into_iter()
        .map(|(name, d)| {
            let run = simulate(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
            // The summary does not depend on whether a trace is recorded.
            let quiet = simulate_with(&d, RunOptions { trace: false }).unwrap();
            assert_eq!(
                quiet.summary, run.summary,
                "{name}: summary-only run differs"
            );
            let s = &run.summary;
            let g = Golden {
                peak_g: s.peak_g,
                min_g: s.min_g,
                peak_pressure_pa: s.peak_pressure_pa,
                peak_pressure_time_s: s.peak_pressure_time_s,
                work_j: s.work_j,
                end_time_s: s.end_time_s,
                end_height_m: s.end_height_m,
                end_velocity_mps: s.end_velocity_mps,
                end_reason: s.end_reason.as_str().to_owned(),
                dri: dri(&run),
                landing: s.landing.as_ref().map(|l| LandingGolden {
                    max_pitch_deg: l.max_pitch_deg,
                    max_roll_deg: l.max_roll_deg,
                    tip_margin_m: l.tip_margin_m,
                    tipped_over: l.tipped_over,
                    strike_time_s: l.strike.as_ref().map(|k| k.time_s),
                    slide_m: l.slide_m,
                    seat_peak_g: l.seat_peak_g,
                    landing_end_time_s: l.landing_end_time_s,
                }),
            };
            (name, g)
        })
        .collect()
}

fn values(g: &Golden) -> Vec<(&'static str, f64)> {
    let mut v = vec![
        ("peak_g", g.peak_g),
        ("min_g", g.min_g),
        ("peak_pressure_pa", g.peak_pressure_pa),
        ("peak_pressure_time_s", g.peak_pressure_time_s),
        ("work_j", g.work_j),
        ("end_time_s", g.end_time_s),
        ("end_height_m", g.end_height_m),
        ("end_velocity_mps", g.end_velocity_mps),
        ("dri", g.dri),
    ];
    if let Some(l) = &g.landing {
        v.extend([
            ("landing.max_pitch_deg", l.max_pitch_deg),
            ("landing.max_roll_deg", l.max_roll_deg),
            ("landing.tip_margin_m", l.tip_margin_m),
            ("landing.slide_m", l.slide_m),
            ("landing.seat_peak_g", l.seat_peak_g),
            ("landing.landing_end_time_s", l.landing_end_time_s),
        ]);
        if let Some(t) = l.strike_time_s {
            v.push(("landing.strike_time_s", t));
        }
    }
    v
}

#[test]
fn summaries_match_the_golden_fixture() {
    let now = results();
    if std::env::var_os("AIRBAG_REGENERATE_GOLDEN").is_some() {
        let text = ron::ser::to_string_pretty(&now, ron::ser::PrettyConfig::default()).unwrap();
        std::fs::create_dir_all(fixture().parent().unwrap()).unwrap();
        std::fs::write(fixture(), text + "\n").unwrap();
        return;
    }
    let text = std::fs::read_to_string(fixture()).expect("the golden fixture exists");
    let stored: BTreeMap<String, Golden> = ron::from_str(&text).unwrap();
    assert_eq!(
        stored.keys().collect::<Vec<_>>(),
        now.keys().collect::<Vec<_>>(),
        "the fixture covers exactly the presets and reference cases (regenerate it)"
    );
    let mut worst = (0.0, String::new());
    let mut failures = Vec::new();
    for (name, g) in &now {
        let s = &stored[name];
        if s.end_reason != g.end_reason {
            failures.push(format!(
                "{name}: end reason {} → {}",
                s.end_reason, g.end_reason
            ));
        }
        let (a, b) = (s.landing.as_ref(), g.landing.as_ref());
        if a.map(|l| l.tipped_over) != b.map(|l| l.tipped_over)
            || a.map(|l| l.strike_time_s.is_some()) != b.map(|l| l.strike_time_s.is_some())
        {
            failures.push(format!(
                "{name}: landing verdicts (tip-over, strike) changed, or the landing came or went"
            ));
            continue;
        }
        for ((key, old), (_, new)) in values(s).into_iter().zip(values(g)) {
            let diff = (new - old).abs();
            let rel = diff / old.abs().max(1e-300);
            if diff > floor(key) && rel > worst.0 {
                worst = (rel, format!("{name} {key}"));
            }
            if diff > floor(key) && rel > REL {
                failures.push(format!("{name}: {key} {old:e} → {new:e} (rel {rel:.2e})"));
            }
        }
    }
    println!("largest relative change: {:.3e} ({})", worst.0, worst.1);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The comparison can fail: a value moved by 1e-5 relative is caught.
#[test]
fn a_moved_value_is_caught() {
    let g = Golden {
        peak_g: 10.0,
        min_g: -1.0,
        peak_pressure_pa: 1e4,
        peak_pressure_time_s: 0.05,
        work_j: 5e4,
        end_time_s: 0.6,
        end_height_m: 0.01,
        end_velocity_mps: -1.5,
        end_reason: "bottomed_out".into(),
        dri: 10.0,
        landing: None,
    };
    let mut moved = g.clone();
    moved.work_j *= 1.0 + 1e-5;
    let caught = values(&g)
        .into_iter()
        .zip(values(&moved))
        .any(|((key, a), (_, b))| (a - b).abs() > floor(key) && (a - b).abs() / a.abs() > REL);
    assert!(caught);
}
