//! Crew tolerance of a run's deceleration: the time spent above the g limit against the paper's
//! 15 g / 0.04 s criterion (section 1.10, after Pesman & Eiband 1956), and the Dynamic Response
//! Index (DRI) of the spine.
//!
//! # Dynamic Response Index
//!
//! The spine is a single-degree-of-freedom spring–damper (Stech & Payne 1969, *Dynamic models
//! of the human body*, AMRL-TR-66-157; the model of MIL-S-9479 and NATO STANAG 4569 / AEP-55):
//!
//! `δ'' + 2·ζ·ω·δ' + ω²·δ = a(t)`, `ω` = 52.9 rad/s, `ζ` = 0.224,
//!
//! with `δ` the spinal compression (m) and `a(t)` the seat acceleration (m/s²);
//! `DRI = ω²·δ_max/g`. The usual limit is **DRI ≤ 18** (the ejection-seat limit of
//! MIL-S-9479, about a 5 % risk of spinal injury; STANAG 4569 uses 17.7, a 10 % risk).
//!
//! **Input.** `a(t)` here is the bag force per unit mass `F/m = (n + 1)·g`, with `n` the
//! trace's net acceleration (the paper's load factor, which is −1 in free fall): what an
//! accelerometer on the floor reads. It is zero at touch-down, where the simulation's payload
//! is in free fall, so the spine starts unloaded and at rest (`δ = δ' = 0`). The net
//! acceleration `n` itself can be used instead ([`DriInput::NetAcceleration`]); it gives a DRI
//! about 1 lower. The parachute's pull, absent from the airbag model, is absent here too.
//!
//! **Integration.** The trace is taken as piecewise linear in time between its points (any
//! spacing; `Design.solver.output_interval_s` gives a uniform one) and the oscillator is
//! integrated with classical RK4 on sub-steps of at most 1/400 of its period. After the last
//! point the input is held for one damped period, so a peak that comes after the stroke ends
//! (the bags still hold the payload) is caught.

use crate::document::design::Design;
use crate::run::outputs;
use crate::run::results::{Check, Run};
use crate::sizing::worksheet::{Item, Limit, Worksheet};
use serde::{Deserialize, Serialize};
#[cfg(test)]
use std::f64::consts::PI;

pub use crate::physics::spine::{
    DRI_LIMIT, DriResponse, SPINE_OMEGA_RAD_S, SPINE_ZETA, SpineModel, dri_response,
};

/// Standard gravity (m/s²), for the tests' closed forms.
#[cfg(test)]
const G0: f64 = crate::physics::atmosphere::STANDARD_GRAVITY;

/// The paper's longest time above 15 g (s) (section 1.10, Pesman & Eiband 1956), used when the
/// design sets no `criteria.max_time_above_threshold_s`.
pub const PAPER_MAX_TIME_ABOVE_S: f64 = 0.04;

/// Which acceleration drives the spine model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum DriInput {
    /// Bag force per unit mass, `(n + 1)·g`: the seat-pan accelerometer (default).
    BagForce,
    /// The net acceleration `n·g` of the payload (the paper's load factor).
    NetAcceleration,
}

impl DriInput {
    /// A short description for reports.
    pub fn describe(self) -> &'static str {
        match self {
            DriInput::BagForce => "bag force per unit mass (n + 1) g, spine unloaded at touch-down",
            DriInput::NetAcceleration => "net payload acceleration n g",
        }
    }
}

/// The spine's response to a run's trace, with the given input; the input is held for one
/// damped period after the trace ends.
pub fn dri_response_of_run(run: &Run, spine: SpineModel, input: DriInput) -> DriResponse {
    let tr = &run.trace;
    let offset = match input {
        DriInput::BagForce => 1.0,
        DriInput::NetAcceleration => 0.0,
    };
    let a: Vec<f64> = tr.accel_g.iter().map(|n| n + offset).collect();
    dri_response(&tr.time_s, &a, spine, spine.damped_period_s())
}

/// The Dynamic Response Index of a run (–): the default spine model (ω = 52.9 rad/s,
/// ζ = 0.224) driven by the bag force per unit mass. 0 for a run without a trace.
pub fn dri(run: &Run) -> f64 {
    dri_response_of_run(run, SpineModel::default(), DriInput::BagForce).dri
}

/// The DRI check against `criteria.max_dri`, when the design sets one.
pub fn dri_check(d: &Design, dri: f64) -> Option<Check> {
    d.criteria.max_dri.map(|limit| Check {
        key: "max_dri".into(),
        label: "Dynamic Response Index (spine, Stech & Payne 1969)".into(),
        value: dri,
        limit,
        unit: "–".into(),
        passed: dri.is_finite() && dri <= limit,
    })
}

/// Adds the DRI check to a run's summary (replacing an earlier one) and updates `passes`.
/// Does nothing when the design sets no `criteria.max_dri`. Returns the DRI.
pub fn append_dri_check(d: &Design, run: &mut Run) -> f64 {
    let value = dri(run);
    if let Some(c) = dri_check(d, value) {
        run.summary.checks.retain(|k| k.key != "max_dri");
        run.summary.passes = run.summary.passes && c.passed;
        run.summary.checks.push(c);
    }
    value
}

/// Crew-tolerance figures of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrewReport {
    /// Every row, for display.
    pub sheet: Worksheet,
    /// Dynamic Response Index (–).
    pub dri: f64,
    /// The DRI limit used: `criteria.max_dri`, else 18.
    pub dri_limit: f64,
    /// True when `dri ≤ dri_limit`.
    pub dri_passed: bool,
    /// Largest spinal compression (m).
    pub max_spine_compression_m: f64,
    /// When it occurs (s).
    pub dri_peak_time_s: f64,
    /// What drove the spine model.
    pub dri_input: DriInput,
    /// Peak net deceleration `n_max` (g).
    pub peak_g: f64,
    /// The g level of the time-above-limit criterion (g).
    pub g_threshold: f64,
    /// Time spent above `g_threshold` during the stroke (s).
    pub time_above_limit_s: f64,
    /// Longest allowed time above it (s): `criteria.max_time_above_threshold_s`, else 0.04.
    pub max_time_above_limit_s: f64,
    /// True when `time_above_limit_s ≤ max_time_above_limit_s`.
    pub time_above_limit_passed: bool,
}

/// The crew-tolerance report of a run of design `d`.
pub fn crew_tolerance(d: &Design, run: &Run) -> CrewReport {
    let spine = SpineModel::default();
    let input = DriInput::BagForce;
    let resp = dri_response_of_run(run, spine, input);
    let s = &run.summary;
    let dri_limit = d.criteria.max_dri.unwrap_or(DRI_LIMIT);
    let max_time = d
        .criteria
        .max_time_above_threshold_s
        .unwrap_or(PAPER_MAX_TIME_ABOVE_S);
    let net = dri_response_of_run(run, spine, DriInput::NetAcceleration);
    let mut items = vec![
        Item::new(
            outputs::PEAK_G.key,
            "Load",
            "peak deceleration n_max",
            "max n(t)",
            "simulation summary",
            s.peak_g,
            "g",
        )
        .limit(
            d.criteria
                .max_g
                .map(|g| Limit::at_most(g, "criteria.max_g (section 1.10)")),
        ),
        Item::new(
            "time_above_limit_s",
            "Load",
            format!("time above {} g", s.g_threshold),
            "∫ [n(t) > n_lim] dt over the stroke",
            "section 1.10 (Pesman & Eiband 1956: 15 g for at most 0.04 s)",
            s.time_above_threshold_s,
            "s",
        )
        .input("n_lim", "criteria.g_threshold", s.g_threshold, "g")
        .limit(Some(Limit::at_most(
            max_time,
            if d.criteria.max_time_above_threshold_s.is_some() {
                "criteria.max_time_above_threshold_s"
            } else {
                "the paper's 0.04 s (section 1.10)"
            },
        ))),
        Item::new(
            outputs::DRI.key,
            "Spine",
            "Dynamic Response Index",
            "DRI = ω²·δ_max/g, δ'' + 2ζωδ' + ω²δ = a(t)",
            "Stech & Payne 1969; limit MIL-S-9479 (18), STANAG 4569 (17.7)",
            resp.dri,
            "–",
        )
        .input("ω", "spine natural frequency", spine.omega_rad_s, "rad/s")
        .input("ζ", "spine damping ratio", spine.zeta, "–")
        .limit(Some(Limit::at_most(
            dri_limit,
            if d.criteria.max_dri.is_some() {
                "criteria.max_dri"
            } else {
                "DRI ≤ 18 (MIL-S-9479)"
            },
        )))
        .note(format!(
            "input: {}; with the net acceleration n·g instead, DRI = {:.2}",
            input.describe(),
            net.dri
        )),
        Item::new(
            outputs::SPINE_COMPRESSION.key,
            "Spine",
            "largest spinal compression",
            "δ_max",
            "Stech & Payne 1969",
            resp.max_compression_m,
            "m",
        )
        .input("t", "time of the peak", resp.peak_time_s, "s"),
    ];
    if run.trace.is_empty() {
        items.retain(|i| i.key != outputs::DRI.key && i.key != outputs::SPINE_COMPRESSION.key);
    }
    CrewReport {
        sheet: Worksheet {
            title: format!("Crew tolerance — {}", d.name),
            items,
            notes: vec![
                "The DRI is integrated over the trace (linear between its points) and one damped \
                 spine period after the stroke ends, with the input held."
                    .into(),
                "The airbag model has no parachute pull, so neither has the spine's input.".into(),
            ],
        },
        dri: resp.dri,
        dri_limit,
        dri_passed: resp.dri.is_finite() && resp.dri <= dri_limit,
        max_spine_compression_m: resp.max_compression_m,
        dri_peak_time_s: resp.peak_time_s,
        dri_input: input,
        peak_g: s.peak_g,
        g_threshold: s.g_threshold,
        time_above_limit_s: s.time_above_threshold_s,
        max_time_above_limit_s: max_time,
        time_above_limit_passed: s.time_above_threshold_s <= max_time,
    }
}

/// The crew-tolerance keys for `airbag simulate --json`: `dri`, `dri_limit`, `dri_passed`,
/// `dri_input`, `max_spine_compression_m`, `time_above_limit_s`, `time_above_limit_max_s`,
/// `time_above_limit_passed` and `g_threshold`. Insert them into the summary object.
pub fn simulate_json_fields(d: &Design, run: &Run) -> serde_json::Map<String, serde_json::Value> {
    let c = crew_tolerance(d, run);
    let mut m = serde_json::Map::new();
    let mut put = |k: &str, v: serde_json::Value| {
        m.insert(k.into(), v);
    };
    put(outputs::DRI.key, serde_json::json!(finite_or_null(c.dri)));
    put("dri_limit", serde_json::json!(c.dri_limit));
    put("dri_passed", serde_json::json!(c.dri_passed));
    put("dri_input", serde_json::json!(c.dri_input.describe()));
    put(
        outputs::SPINE_COMPRESSION.key,
        serde_json::json!(finite_or_null(c.max_spine_compression_m)),
    );
    put(
        "time_above_limit_s",
        serde_json::json!(c.time_above_limit_s),
    );
    put(
        "time_above_limit_max_s",
        serde_json::json!(c.max_time_above_limit_s),
    );
    put(
        "time_above_limit_passed",
        serde_json::json!(c.time_above_limit_passed),
    );
    put("g_threshold", serde_json::json!(c.g_threshold));
    m
}

fn finite_or_null(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::presets::preset;
    use crate::simulate;

    fn uniform(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|i| i as f64 * dt).collect()
    }

    #[test]
    fn the_editor_switches_the_dri_criterion_on_at_the_usual_limit() {
        assert_eq!(crate::document::catalog::MAX_DRI.info().on, Some(DRI_LIMIT));
    }

    #[test]
    fn step_input_peaks_at_twice_the_static_deflection_without_damping() {
        let spine = SpineModel {
            omega_rad_s: SPINE_OMEGA_RAD_S,
            zeta: 0.0,
        };
        let t = uniform(501, 1e-3);
        let a = vec![10.0; t.len()];
        let r = dri_response(&t, &a, spine, 0.0);
        // δ_max = 2a/ω²: DRI = 2·a (in g).
        assert!((r.dri - 20.0).abs() < 1e-6, "{}", r.dri);
        // Undamped, every peak is as high: the one found is at an odd multiple of π/ω.
        let k = r.peak_time_s * SPINE_OMEGA_RAD_S / PI;
        assert!(
            (k - k.round()).abs() < 1e-3 && k.round() % 2.0 == 1.0,
            "{k}"
        );
        assert!((r.max_compression_m - 2.0 * 10.0 * G0 / SPINE_OMEGA_RAD_S.powi(2)).abs() < 1e-9);
    }

    #[test]
    fn step_input_overshoot_with_the_spine_damping() {
        let spine = SpineModel::default();
        let t = uniform(301, 1e-3);
        let a = vec![10.0; t.len()];
        let r = dri_response(&t, &a, spine, 0.0);
        let expect = 10.0 * (1.0 + (-0.224 * PI / (1.0f64 - 0.224 * 0.224).sqrt()).exp());
        assert!((r.dri - expect).abs() < 1e-6, "{} vs {expect}", r.dri);
        assert!((spine.step_dri(10.0) - expect).abs() < 1e-12);
        assert!((expect - 14.857).abs() < 1e-3);
    }

    #[test]
    fn short_pulse_peaks_at_omega_times_delta_v() {
        // An impulse ΔV (in g·s) gives δ' = ΔV at once; ζ = 0: δ_max = ΔV/ω, DRI = ω·ΔV.
        let spine = SpineModel {
            omega_rad_s: SPINE_OMEGA_RAD_S,
            zeta: 0.0,
        };
        let (amp, dur) = (100.0, 1e-4);
        let t = [0.0, 1e-6, dur - 1e-6, dur, 0.2];
        let a = [0.0, amp, amp, 0.0, 0.0];
        let r = dri_response(&t, &a, spine, 0.0);
        let dv = amp * (dur - 1e-6);
        assert!(
            (r.dri / (SPINE_OMEGA_RAD_S * dv) - 1.0).abs() < 2e-3,
            "{}",
            r.dri
        );
    }

    #[test]
    fn irregular_sampling_of_the_same_ramp_gives_the_same_dri() {
        let spine = SpineModel::default();
        let f = |t: f64| (t * 200.0).min(12.0);
        let t1 = uniform(2001, 1e-4);
        let a1: Vec<f64> = t1.iter().map(|&t| f(t)).collect();
        let mut t2 = vec![0.0, 0.013, 0.06, 0.0600001, 0.11, 0.2];
        t2.push(0.06); // out of order: skipped, not a panic
        let a2: Vec<f64> = t2.iter().map(|&t| f(t)).collect();
        let r1 = dri_response(&t1, &a1, spine, 0.0);
        let r2 = dri_response(&t2, &a2, spine, 0.0);
        // The ramp's knee (t = 0.06) is a sample of both, so both are exact.
        assert!((r1.dri - r2.dri).abs() < 1e-6, "{} vs {}", r1.dri, r2.dri);
        assert_eq!(dri_response(&[], &[], spine, 0.0).dri, 0.0);
        assert_eq!(dri_response(&[0.0], &[f64::NAN], spine, 1.0).dri, 0.0);
    }

    #[test]
    fn tl_stream_dri_does_not_depend_on_the_trace_spacing() {
        let mut d = preset("tl-stream.ron").unwrap().unwrap();
        let coarse = simulate(&d).unwrap();
        d.solver.output_interval_s = Some(1e-4);
        let fine = simulate(&d).unwrap();
        let (a, b) = (dri(&coarse), dri(&fine));
        assert!(a > 5.0 && a < 30.0, "{a}");
        assert!((a - b).abs() < 0.01 * b, "{a} vs {b}");
        // The net-acceleration input is about one g lower.
        let n = dri_response_of_run(&fine, SpineModel::default(), DriInput::NetAcceleration).dri;
        assert!(n < b && b - n < 1.6, "{n} vs {b}");
    }

    #[test]
    fn dri_check_is_appended_once_and_moves_passes() {
        let mut d = preset("tl-stream.ron").unwrap().unwrap();
        d.criteria.max_dri = Some(18.0);
        let mut run = simulate(&d).unwrap();
        let passes = run.summary.passes;
        let v = append_dri_check(&d, &mut run);
        append_dri_check(&d, &mut run);
        let checks: Vec<_> = run
            .summary
            .checks
            .iter()
            .filter(|c| c.key == "max_dri")
            .collect();
        assert_eq!(checks.len(), 1);
        assert_eq!(run.summary.passes, passes && v <= 18.0);
        d.criteria.max_dri = Some(1.0);
        let mut run = simulate(&d).unwrap();
        append_dri_check(&d, &mut run);
        assert!(!run.summary.passes);
        let j = simulate_json_fields(&d, &run);
        assert!(j["dri"].as_f64().unwrap() > 1.0);
        assert!(j.contains_key("time_above_limit_s"));
    }

    #[test]
    fn crew_report_flags_the_time_above_limit() {
        let d = preset("tl-stream.ron").unwrap().unwrap();
        let run = simulate(&d).unwrap();
        let c = crew_tolerance(&d, &run);
        assert_eq!(c.max_time_above_limit_s, 0.04);
        assert_eq!(c.time_above_limit_s, run.summary.time_above_threshold_s);
        assert_eq!(c.sheet.get("dri").unwrap().over_limit, !c.dri_passed);
        let mut bad = d.clone();
        bad.criteria.max_dri = Some(f64::NAN);
        let p = bad.validate().unwrap_err();
        assert!(p.at("criteria.max_dri").is_some(), "{p}");
    }
}
