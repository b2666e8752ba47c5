//! The hinged lid with inertia: its quasi-static limit is today's variable vent, a
//! real flap lags and overshoots, its stops hold, and no plausible lid gives the drop rig's 7 g.

use airbag_core::document::design::Design;
use airbag_core::document::presets::preset;
use airbag_core::physics::discharge::DischargeModel;
use airbag_core::physics::vent::Vent;
use airbag_core::run::results::EventKind;
use airbag_core::run::simulation::RunOptions;
use airbag_core::run::simulation::{simulate, simulate_with};

fn load(name: &str) -> Design {
    preset(name).expect("known preset").expect("valid preset")
}

/// `d` with every variable vent replaced by the hinged lid it describes
/// ([`Vent::hinged_like`]): a square flap of `mass_kg`, damped at `zeta`, full open at 30°.
fn hinged(d: &Design, mass_kg: f64, zeta: f64) -> Design {
    let mut h = d.clone();
    for b in &mut h.bags {
        for v in &mut b.vents {
            if let Some(lid) = v.hinged_like(v.max_area().sqrt(), mass_kg, zeta, 30.0) {
                *v = lid;
            }
        }
    }
    h
}

/// [`Vent::square_flap`] over the orifice of area `area`, of mass `mass`, cracking at `crack`
/// and holding the orifice fully uncovered at `crack + span` (Pa), with Eq. (10)'s `c_D`.
fn curtain_flap(area: f64, mass: f64, crack: f64, span: f64, membrane: f64, zeta: f64) -> Vent {
    let mut v = Vent::square_flap("lid", area, mass, crack, crack + span, membrane, zeta);
    if let Vent::Hinged { discharge, .. } = &mut v {
        *discharge = DischargeModel::PaperEq10;
    }
    v
}

/// With a vanishing inertia (1e-10 kg, critically damped) the proportional-law flap
/// that matches a variable vent gives every summary number of the TL Stream presets and the
/// drop rig within 1e-4 relative (the lag error falls as √m: 6e-4 at 1e-6 kg, 6e-5 at 1e-8).
#[test]
fn quasi_static_limit_is_the_variable_vent() {
    for name in [
        "tl-stream.ron",
        "tl-stream-2524.ron",
        "tl-stream-2104.ron",
        "tl-stream-2581.ron",
        "tl-stream-2509.ron",
        "drop-rig-variable-vent.ron",
    ] {
        let d = load(name);
        let base = simulate(&d).expect("runs");
        let lid = simulate(&hinged(&d, 1e-10, 1.0)).expect("runs");
        let nb: std::collections::HashMap<_, _> = base.summary.numbers().into_iter().collect();
        let mut compared = 0;
        for (k, x) in lid.summary.numbers() {
            let Some(&y) = nb.get(&k) else { continue };
            compared += 1;
            assert!(
                (x - y).abs() <= 1e-4 * y.abs().max(1e-6),
                "{name} {k}: hinged {x} against variable {y}"
            );
        }
        assert!(compared > 20, "{name}: compared {compared}");
        assert_eq!(lid.summary.passes, base.summary.passes, "{name}");
    }
}

/// A flap with mass lags behind the pressure, so the peak pressure climbs above the
/// membrane's 12 kPa, the further the heavier the flap (set 2509, proportional law).
#[test]
fn a_heavier_flap_overshoots_more() {
    let d = load("tl-stream-2509.ron");
    let mut last = 12_000.0;
    for mass in [1e-4, 1e-3, 1e-2, 1e-1] {
        let r = simulate(&hinged(&d, mass, 0.2)).expect("runs");
        let p = r.summary.peak_pressure_pa;
        assert!(p > last + 1.0, "{mass} kg: {p} Pa after {last} Pa");
        last = p;
    }
    assert!(last > 12_300.0, "{last}");
}

/// The stops hold: the angle stays in `[0, θ_max]` at every trace point, a flap that hits its
/// limit with no restitution peaks exactly there, and each closing is an event.
#[test]
fn the_flap_stays_between_its_stops() {
    let d = load("tl-stream-2509.ron");
    let mut h = d.clone();
    for b in &mut h.bags {
        for v in &mut b.vents {
            if let Vent::Variable { max_area_m2, .. } = v {
                let mut f = curtain_flap(*max_area_m2, 0.1, 8000.0, 2200.0, 12_000.0, 0.1);
                if let Vent::Hinged { max_angle_deg, .. } = &mut f {
                    *max_angle_deg = 35.0;
                }
                *v = f;
            }
        }
    }
    let r = simulate_with(&h, RunOptions { trace: true }).expect("runs");
    let mut lids = 0;
    for (bt, bs) in r.trace.bags.iter().zip(&r.summary.bags) {
        for (vt, vs) in bt.vents.iter().zip(&bs.vents) {
            let Some(max) = vs.max_lid_angle_deg else {
                assert!(vt.lid_angle_deg.is_empty());
                continue;
            };
            lids += 1;
            assert_eq!(vt.lid_angle_deg.len(), r.trace.time_s.len());
            let bad: Vec<_> = vt
                .lid_angle_deg
                .iter()
                .filter(|&&a| !(0.0..=35.0).contains(&a))
                .collect();
            assert!(
                bad.is_empty(),
                "{} {}: {bad:?} {:?}",
                bt.name,
                vt.name,
                r.events
            );
            assert!((max - 35.0).abs() < 1e-9, "{max}");
            assert!(vs.lid_closings >= 1);
        }
    }
    assert_eq!(lids, 3);
    let closed = r
        .events
        .iter()
        .filter(|e| e.kind == EventKind::LidClosed)
        .count();
    assert!(closed >= 3, "{closed}");
}

/// Over a grid of plausible flaps for the drop rig's 0.0118 m²
/// orifice (10–100 g, crack pressure 0–8 kPa, fully open 0.3–30 kPa above it, with and without
/// the 5.5 kPa O-ring, ζ 0.2 and 1) none comes near the measured 7 g at 4.85 m/s: the least is
/// 11.9 g, against 12.5 g with the fixed orifice (docs/validation.md, "Hinged lid").
#[test]
fn no_plausible_flap_gives_the_rigs_seven_g() {
    let var = load("drop-rig-variable-vent.ron");
    let mut least = f64::INFINITY;
    for mass in [0.01, 0.045, 0.1] {
        for crack in [0.0, 1000.0, 2500.0, 4000.0, 5500.0, 8000.0] {
            for span in [300.0, 1000.0, 3000.0, 10_000.0, 30_000.0] {
                for membrane in [0.0, 5500.0] {
                    for zeta in [0.2, 1.0] {
                        let mut d = var.clone();
                        d.bags[0].vents[0] =
                            curtain_flap(0.0118, mass, crack, span, membrane, zeta);
                        let r = simulate(&d).expect("runs");
                        least = least.min(r.summary.peak_g);
                    }
                }
            }
        }
    }
    assert!(least > 11.0 && least < 12.5, "{least}");
}

/// `d` with every variable vent replaced by a square curtain flap of areal density `rho_a`
/// (kg/m²) cracking at its `p_A-min`, holding the orifice uncovered at its `p_A-max`, behind
/// its membrane, with a 45° limit and `ζ = 0.2`: the rule of `tl-stream-2509-dynamic-lid.ron`.
fn plausible(d: &Design, rho_a: f64) -> Design {
    let mut h = d.clone();
    for b in &mut h.bags {
        for v in &mut b.vents {
            if let Vent::Variable {
                max_area_m2,
                open_pressure_pa,
                min_pressure_pa,
                max_pressure_pa,
                discharge,
                ..
            } = v.clone()
            {
                let mut f = curtain_flap(
                    max_area_m2,
                    rho_a * max_area_m2,
                    min_pressure_pa,
                    max_pressure_pa - min_pressure_pa,
                    open_pressure_pa,
                    0.2,
                );
                if let Vent::Hinged {
                    max_angle_deg,
                    discharge: dc,
                    ..
                } = &mut f
                {
                    *max_angle_deg = 45.0;
                    *dc = discharge;
                }
                *v = f;
            }
        }
    }
    h
}

/// Table 2: with flaps of 2.4 kg/m² every set's peak pressure climbs above its static
/// value (the membrane's, or p_A-max for 2104) and the peak g rises; with 0.1 kg/m² flaps the
/// overshoot stays under 1 kPa. The 2509 preset is this rule (docs/validation.md, "Hinged lid").
#[test]
fn table_2_sets_overshoot_with_a_plausible_flap() {
    for name in [
        "tl-stream-2524.ron",
        "tl-stream-2104.ron",
        "tl-stream-2581.ron",
        "tl-stream-2509.ron",
    ] {
        let d = load(name);
        let s = simulate(&d).expect("runs").summary;
        let heavy = simulate(&plausible(&d, 2.4)).expect("runs").summary;
        let light = simulate(&plausible(&d, 0.1)).expect("runs").summary;
        let (p0, p1, p2) = (
            s.peak_pressure_pa,
            heavy.peak_pressure_pa,
            light.peak_pressure_pa,
        );
        assert!(
            p1 > p0 + 400.0 && p1 < p0 + 8000.0,
            "{name}: {p1} against {p0}"
        );
        assert!(p2 > p0 && p2 < p0 + 1100.0, "{name}: {p2} against {p0}");
        assert!(heavy.peak_g > s.peak_g, "{name}");
        assert!((heavy.work_j / s.work_j - 1.0).abs() < 1e-3, "{name}");
    }
    let rule = simulate(&plausible(&load("tl-stream-2509.ron"), 2.4))
        .expect("runs")
        .summary;
    let preset = simulate(&load("tl-stream-2509-dynamic-lid.ron"))
        .expect("runs")
        .summary;
    assert!((rule.peak_g / preset.peak_g - 1.0).abs() < 1e-4);
    assert!((rule.peak_pressure_pa / preset.peak_pressure_pa - 1.0).abs() < 1e-4);
}

/// The trace's CSV carries a hinged lid's angle column, one value per row.
#[test]
fn the_csv_has_the_lid_angle() {
    let r = simulate_with(
        &load("drop-rig-dynamic-lid.ron"),
        RunOptions { trace: true },
    )
    .expect("runs");
    let csv = r.trace.to_csv();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "rig/lid lid angle [deg]")
        .expect("a lid-angle column");
    let mut rows = 0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), header.len());
        let a: f64 = cells[col].parse().unwrap();
        assert!((0.0..=90.0).contains(&a));
        rows += 1;
    }
    assert_eq!(rows, r.trace.len());
}
