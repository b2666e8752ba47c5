//! Weight budget, rescue envelope and crew tolerance across the presets and the design file:
//! the TL Stream presets reproduce the paper's figures (sections 1.13–1.14, 3; docs/model.md, 'Inflation and weight arithmetic'),
//! the envelope needs ≈ 110 m without the airbag (Figure 1b), and the JSON the CLI prints has
//! its documented keys.

use airbag_core::document::io::{self, Format};
use airbag_core::document::presets::{PRESETS, preset};
use airbag_core::sizing::budget::weight_budget;
use airbag_core::sizing::crew::{self, simulate_json_fields};
use airbag_core::sizing::envelope::{Limiter, rescue_envelope};
use airbag_core::{Design, simulate};

const TL_STREAM: [&str; 5] = [
    "tl-stream.ron",
    "tl-stream-2524.ron",
    "tl-stream-2104.ron",
    "tl-stream-2581.ron",
    "tl-stream-2509.ron",
];

fn load(name: &str) -> Design {
    preset(name)
        .unwrap_or_else(|| panic!("no preset {name}"))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn every_tl_stream_preset_reproduces_the_papers_budget() {
    for name in TL_STREAM {
        let d = load(name);
        let r = weight_budget(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Section 1.13: 37.55 m² (overridden), 0.031 → 0.034 m³, ≈ 2.7 kg at ≈ 72 g/m².
        assert!(r.fabric_area_overridden, "{name}");
        assert!(near(r.fabric_area_m2, 37.55, 1e-9), "{name}");
        assert!(
            near(r.fabric_mass_kg, 2.70, 0.01),
            "{name}: {}",
            r.fabric_mass_kg
        );
        assert!(near(r.fabric_volume_m3, 0.031, 0.0005), "{name}");
        assert!(near(r.packed_volume_m3, 0.034, 0.0005), "{name}");
        // Section 1.14: 1.95 kg per EDF unit (1.93 from the parts), 7.8 kg for four (7.72).
        assert_eq!(r.fan_units, 4, "{name}");
        assert!(
            near(r.unit_mass_kg, 1.95, 0.025),
            "{name}: {}",
            r.unit_mass_kg
        );
        assert!(
            near(r.inflation_mass_kg, 7.8, 0.1),
            "{name}: {}",
            r.inflation_mass_kg
        );
        assert_eq!(r.battery.cells_in_series, 18, "{name}");
        assert!(near(r.battery.capacity_ah, 2.5, 1e-9), "{name}");
        // Section 3: ≈ 15 kg, 2 % → 4.5–4.7 %.
        assert!(
            near(r.total_mass_kg, 15.0, 0.5),
            "{name}: {}",
            r.total_mass_kg
        );
        assert!(near(r.mtow_fraction_before, 0.02, 1e-9), "{name}");
        assert!(
            (0.045..=0.047).contains(&r.mtow_fraction_after),
            "{name}: {}",
            r.mtow_fraction_after
        );
        // Eq. (9): every bag is full within the required 3 s.
        assert!(r.bags.iter().all(|b| b.in_time), "{name}: {:?}", r.bags);
        assert!(r.fill_time_max_s <= 3.0, "{name}");
        assert!(r.sheet.over_limit().next().is_none(), "{name}");
        // Every row has a formula, a source and a unit; the paper's figures are shown.
        for it in &r.sheet.items {
            assert!(
                !it.formula.is_empty() && !it.source.is_empty() && !it.unit.is_empty(),
                "{it:?}"
            );
        }
        assert_eq!(
            r.sheet.get("total_mass_kg").unwrap().paper_value,
            Some(15.0)
        );
    }
}

#[test]
fn the_shapes_own_fabric_area_without_the_override() {
    let mut d = load("tl-stream.ron");
    d.budget.fabric_area_override_m2 = None;
    let r = weight_budget(&d).unwrap();
    // Three semicylinders of R = 1.1 m holding 4.23 + 2 × 3.00 m³, ends and base included.
    let (rr, l) = (1.1_f64, 10.23 / (std::f64::consts::PI * 1.21 / 2.0));
    let pi = std::f64::consts::PI;
    let expect = pi * rr * l + 2.0 * rr * l + 3.0 * pi * rr * rr;
    assert!(
        near(r.fabric_area_m2, expect, 1e-9),
        "{} vs {expect}",
        r.fabric_area_m2
    );
    assert!(near(r.fabric_area_m2, 41.85, 0.01));
    assert!(near(r.fabric_mass_kg, 3.01, 0.01), "{}", r.fabric_mass_kg);
    assert!(
        r.total_mass_kg > 15.7 && r.total_mass_kg < 15.8,
        "{}",
        r.total_mass_kg
    );
}

#[test]
fn designs_without_the_new_sections_still_load_with_defaults() {
    for (name, _) in PRESETS {
        let d = load(name);
        weight_budget(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
        rescue_envelope(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let d = io::parse_design("(name: \"bare\")", Format::Ron, None).unwrap();
    assert_eq!(d.budget, airbag_core::Budget::default());
    assert_eq!(d.rescue, airbag_core::Rescue::default());
    assert_eq!(d.criteria.max_dri, None, "the DRI criterion is opt-in");
}

#[test]
fn budget_and_rescue_fields_are_editable_in_the_file_and_checked() {
    let text = "(name: \"x\", budget: (fabric_area_override_m2: Some(10.0), inflation: (bags: [(bag: \"bag\", count: 3)])), rescue: (canopy: (nominal_area_m2: 100.0)))";
    let d = io::parse_design(text, Format::Ron, None).unwrap();
    let r = weight_budget(&d).unwrap();
    assert!(near(r.fabric_area_m2, 10.0, 1e-12));
    assert_eq!(r.fan_units, 3);
    let e = rescue_envelope(&d).unwrap();
    assert!(e.descent_speed_mps > 10.0, "{}", e.descent_speed_mps);
    // Unknown fields inside the new sections are refused, located.
    let err = io::parse_design(
        "(name: \"x\",\n budget: (fabrik: 3))",
        Format::Ron,
        Some("b.ron"),
    )
    .unwrap_err();
    assert_eq!(err.line, 2, "{err}");
    assert!(err.message.contains("fabrik"), "{err}");
    // Bad values are problems with their paths.
    let d = io::parse_design(
        "(budget: (inflation: (bags: [(bag: \"nope\")])), rescue: (max_height_m: -1.0))",
        Format::Ron,
        None,
    )
    .unwrap();
    let e = weight_budget(&d).unwrap_err();
    assert!(e.at("budget.inflation.bags[0].bag").is_some(), "{e}");
    let e = rescue_envelope(&d).unwrap_err();
    assert!(e.at("rescue.max_height_m").is_some(), "{e}");
}

#[test]
fn tl_stream_envelope_needs_110_m_without_and_less_with_the_airbag() {
    for name in TL_STREAM {
        let e = rescue_envelope(&load(name)).unwrap();
        let without = e.min_activation_height_without_airbag_m.unwrap();
        let with = e.min_activation_height_with_airbag_m.unwrap();
        assert!(near(without, 110.0, 1.0), "{name}: {without}");
        assert!(with < without, "{name}");
        assert_eq!(e.with_airbag_limited_by, Limiter::ImpactSpeed, "{name}");
        assert!(
            near(e.survivable_speed_with_airbag_mps, 12.0, 1e-12),
            "{name}"
        );
        // The airbag is full (budget's 2.97 s) long before the aircraft is that low.
        assert!(e.airbag_ready_time_s.unwrap() < e.impact_at_min_with.unwrap().time_s);
        let v = e.to_json();
        assert!(near(
            v["min_activation_height_m"]["without_airbag"]
                .as_f64()
                .unwrap(),
            without,
            1e-9
        ));
        assert!(near(
            v["reduction_m"].as_f64().unwrap(),
            without - with,
            1e-9
        ));
        assert!(near(
            v["reduction_fraction"].as_f64().unwrap(),
            (without - with) / without,
            1e-12
        ));
        assert!(v["curve"].as_array().is_some_and(|c| c.len() > 100));
    }
}

#[test]
fn envelope_curve_falls_to_the_descent_speed() {
    let e = rescue_envelope(&load("tl-stream.ron")).unwrap();
    let last = e.curve.last().unwrap();
    assert!(near(last.height_m, 300.0, 1e-9));
    assert!(
        near(last.vertical_speed_mps, e.descent_speed_mps, 0.01),
        "{last:?}"
    );
    assert!(near(last.open_fraction, 1.0, 1e-12));
    let peak = e
        .curve
        .iter()
        .map(|p| p.vertical_speed_mps)
        .fold(0.0, f64::max);
    assert!(peak > 20.0, "{peak}");
}

#[test]
fn json_outputs_have_the_documented_keys() {
    let d = load("tl-stream.ron");
    let b = weight_budget(&d).unwrap().to_json();
    for k in [
        "fabric_mass_kg",
        "inflation_mass_kg",
        "covers_mass_kg",
        "total_mass_kg",
        "mtow_fraction_before",
        "mtow_fraction_after",
        "fill_time_s",
    ] {
        assert!(b.get(k).is_some(), "budget JSON lacks {k}");
    }
    for bag in ["main", "left-wing", "right-wing"] {
        assert!(b["fill_time_s"][bag].as_f64().is_some(), "{bag}");
    }
    let mut d = d;
    d.criteria.max_dri = Some(18.0);
    let mut run = simulate(&d).unwrap();
    let dri = crew::append_dri_check(&d, &mut run);
    let extra = simulate_json_fields(&d, &run);
    assert!(near(extra["dri"].as_f64().unwrap(), dri, 1e-12));
    assert!(near(
        extra["time_above_limit_s"].as_f64().unwrap(),
        run.summary.time_above_threshold_s,
        1e-15
    ));
    assert!(run.summary.checks.iter().any(|c| c.key == "max_dri"));
}

#[test]
fn tl_stream_crew_tolerance() {
    for name in TL_STREAM {
        let d = load(name);
        let run = simulate(&d).unwrap();
        let c = crew::crew_tolerance(&d, &run);
        assert!(
            c.dri.is_finite() && c.dri > c.peak_g,
            "{name}: DRI {} n_max {}",
            c.dri,
            c.peak_g
        );
        assert_eq!(c.time_above_limit_s, run.summary.time_above_threshold_s);
        assert_eq!(c.max_time_above_limit_s, 0.04);
        println!(
            "{name}: n_max {:.2} g, DRI {:.2}, δ_max {:.1} mm, time above {} g {:.4} s",
            c.peak_g,
            c.dri,
            c.max_spine_compression_m * 1e3,
            c.g_threshold,
            c.time_above_limit_s
        );
    }
}
