//! Validation of the rigid-body landing model (docs/validation.md, 'Rigid-body landing'): each a published or
//! analytic answer.

use airbag_core::document::design::Design;
use airbag_core::document::io::{Format, parse_design};
use airbag_core::document::landing_section::{REST_RATE, REST_SPEED, REST_TIME};
use airbag_core::document::presets::preset;
use airbag_core::run::results::{EndReason, Run};
use airbag_core::run::simulation::{simulate, simulate_unreduced};
use airbag_core::validation::problems::{
    canopy_pulled_body, canopy_pulled_speed, pitch_frequency, resting_two_box_body, tipping_box,
    tipping_critical_rate,
};

fn load(name: &str) -> Design {
    preset(name).expect("known preset").expect("valid preset")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The stroke's numbers of `a` and `b` agree: values within `tol`, times of maxima (located by
/// Brent's method to 1e-6 of a step on a flat top) within 1e-6; keys only in `b` are skipped.
/// A stroke that bottoms out ends in a stiff tail where the step sizes of the two models part
/// at the rounding level: its integrals within 1e-7 and its end speed within 1e-4 there.
fn assert_same_stroke(a: &Run, b: &Run, tol: f64, what: &str) {
    let nb: std::collections::HashMap<_, _> = b.summary.numbers().into_iter().collect();
    let mut compared = 0;
    let mut bad = Vec::new();
    let bottomed = a.summary.end_reason == EndReason::BottomedOut;
    // Integrals over the stiff bottoming tail: accumulated rounding of a 16-state linear
    // solve against a 5-state one steers the step sizes apart there by ~1e-8.
    const TAIL: [&str; 7] = [
        "work",
        "efficiency",
        "energy.",
        "vented_mass",
        "end_time",
        "end_height",
        "stroke",
    ];
    for (k, x) in a.summary.numbers() {
        let Some(&y) = nb.get(&k) else { continue };
        let t = if k.ends_with("peak_g_time_s") || k.ends_with("peak_pressure_time_s") {
            1e-6
        } else if bottomed && (k.contains("end_velocity") || k.contains("end_speed")) {
            // Where the stroke bottoms out in the stiff tail, the end speed is the most
            // sensitive number of the run: its own integration error (the vertical model
            // with its bags reduced or not differs by 3e-5 there).
            1e-4
        } else if bottomed && TAIL.iter().any(|p| k.contains(p)) {
            1e-7
        } else {
            tol
        };
        let err = if x.abs() < 1e-12 {
            (x - y).abs()
        } else {
            rel(y, x)
        };
        if err > t {
            bad.push(format!("{k}: {x} vs {y} ({err:e})"));
        }
        compared += 1;
    }
    assert!(bad.is_empty(), "{what}:\n{}", bad.join("\n"));
    assert!(compared > 20, "{what}: only {compared} numbers compared");
    assert_eq!(a.summary.end_reason, b.summary.end_reason, "{what}");
}

/// (a) Zero tilt, zero drift, symmetric bags: the vertical model, within 1e-9.
#[test]
fn a_level_landing_is_the_vertical_model() {
    let level = load("tl-stream-level.ron");
    let mut vertical = level.clone();
    vertical.landing = None;
    let a = simulate_unreduced(&vertical).unwrap();
    let b = simulate(&level).unwrap();
    assert_same_stroke(&a, &b, 1e-9, "tl-stream-level against the vertical model");
    let l = b.summary.landing.as_ref().unwrap();
    assert!(l.max_pitch_deg < 1e-9 && l.max_roll_deg < 1e-6, "{l:?}");
    assert!(l.slide_m < 1e-6 && l.strike.is_none() && !l.tipped_over);
    // Against tl-stream.ron itself, which runs its three similar bags as one (module
    // symmetry): within the reduction's own agreement.
    let reduced = simulate(&load("tl-stream.ron")).unwrap();
    let (s, r) = (&b.summary, &reduced.summary);
    assert!(rel(s.peak_g, r.peak_g) < 1e-6);
    assert!(rel(s.peak_pressure_pa, r.peak_pressure_pa) < 1e-6);
    assert!(rel(s.work_j, r.work_j) < 1e-6);
    assert!(rel(s.end_velocity_mps, r.end_velocity_mps) < 1e-4);
    assert_eq!(s.end_reason, r.end_reason);
    // A single box too, with one strip or many, filled at ambient or under-filled (slack at
    // touch-down).
    for (strips, gauge) in [
        (1, 0.0),
        (7, 0.0),
        (32, 0.0),
        (16, -20_000.0),
        (7, -20_000.0),
    ] {
        let mut d = airbag_core::validation::problems::sealed_box(2.88, 1.2, 630.0, 6.4);
        d.bags[0].gas.initial_gauge_pressure_pa = gauge;
        let mut l = airbag_core::document::landing_section::Landing::for_design(&d);
        l.strips = strips;
        let v = simulate(&d).unwrap();
        d.landing = Some(l);
        assert_same_stroke(&v, &simulate(&d).unwrap(), 1e-9, "sealed box");
    }
}

/// (b) Energy: kinetic + potential + gas work + contact work + friction = the touch-down
/// energy, within 1e-6.
#[test]
fn b_the_landing_energy_balances() {
    for name in [
        "tl-stream-level.ron",
        "tl-stream-drift.ron",
        "tl-stream-crosswind.ron",
    ] {
        let mut d = load(name);
        let r = simulate(&d).unwrap();
        let e = r.summary.landing.unwrap().landing_energy;
        assert!(e.residual.abs() < 1e-6, "{name}: {e:?}");
        // On a slope, yawed by the drift, with a pitch rate.
        let l = d.landing.as_mut().unwrap();
        l.ground.slope_deg = 8.0;
        l.ground.downhill_deg = 30.0;
        l.touchdown.pitch_rate_dps = -20.0;
        l.touchdown.yaw_rate_dps = 15.0;
        let e = simulate(&d)
            .unwrap()
            .summary
            .landing
            .unwrap()
            .landing_energy;
        assert!(e.residual.abs() < 1e-6, "{name} on a slope: {e:?}");
        assert!(e.friction_j >= 0.0);
    }
}

/// Zero crossings of `x(t)` (linear interpolation), from the first sample on.
fn crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1..t.len() {
        if (x[k - 1] < 0.0) != (x[k] < 0.0) && t[k] > t[k - 1] {
            out.push(t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k]));
        }
    }
    out
}

/// (c) A small pitch oscillation of a sealed two-bag body about its equilibrium has the
/// linearised frequency `ω² = (Σ k_i·x_i² − W·c)/I_yy`, within 1 %.
#[test]
fn c_small_pitch_oscillation_has_the_linearised_frequency() {
    for (arm, depth, iyy) in [(1.0, 0.3, 670.0), (0.6, 0.8, 300.0), (1.5, 0.1, 1200.0)] {
        let mut d = resting_two_box_body(600.0, arm, 0.6, depth, iyy, 0.0);
        d.solver.max_time_s = 1.5;
        d.solver.output_interval_s = Some(2e-4);
        d.solver.rtol = 1e-9;
        d.landing.as_mut().unwrap().touchdown.pitch_rate_dps = 3.0;
        let r = simulate(&d).unwrap();
        let tr = r.trace.landing.as_ref().unwrap();
        let z = crossings(&r.trace.time_s, &tr.pitch_rate_dps);
        assert!(z.len() >= 8, "{} crossings", z.len());
        let half_periods = (z.len() - 1) as f64;
        let omega = std::f64::consts::PI * half_periods / (z[z.len() - 1] - z[0]);
        let expect = pitch_frequency(&d);
        assert!(
            rel(omega, expect) < 0.01,
            "arm {arm}, depth {depth}: {omega} rad/s vs linearised {expect}"
        );
    }
}

/// (d) A body resting on sealed bags and given a horizontal speed decelerates at μ·g until
/// it stops.
#[test]
fn d_a_sliding_body_decelerates_at_mu_g() {
    for (mu, v0) in [(0.3, 2.0), (0.6, 3.0)] {
        let mut d = resting_two_box_body(600.0, 1.0, 0.6, 0.3, 670.0, mu);
        d.solver.max_time_s = 3.0;
        d.solver.output_interval_s = Some(1e-3);
        let l = d.landing.as_mut().unwrap();
        l.touchdown.drift_speed_mps = v0;
        l.ground.friction_speed_mps = 0.005;
        let g = d.environment.gravity_mps2;
        let r = simulate(&d).unwrap();
        let tr = r.trace.landing.as_ref().unwrap();
        let t_stop = v0 / (mu * g);
        // While it slides, speed = v0 − μ·g·t (within 2 % of v0).
        for (k, &t) in r.trace.time_s.iter().enumerate() {
            if t < 0.8 * t_stop {
                let expect = v0 - mu * g * t;
                assert!(
                    (tr.ground_speed_mps[k] - expect).abs() < 0.02 * v0,
                    "mu {mu}: at {t} s speed {} vs {expect}",
                    tr.ground_speed_mps[k]
                );
            }
        }
        // It stops after v0²/(2·μ·g), within 2 %, at v0/(μ·g) within 5 %: in the last few
        // per cent of the speed the friction moment's pitch rocking (the bags are sealed, so
        // nothing but friction damps it) slips the contacts back and forth faster than the
        // body moves, and the regularised friction there brakes less.
        let k_stop = tr
            .ground_speed_mps
            .iter()
            .position(|&v| v < 0.01 * v0)
            .expect("it stops");
        let t = r.trace.time_s[k_stop];
        assert!(
            rel(t, t_stop) < 0.05,
            "mu {mu}: stopped at {t} s, not {t_stop}"
        );
        let slide = tr.x_m[k_stop].hypot(tr.y_m[k_stop]);
        let expect = v0 * v0 / (2.0 * mu * g);
        assert!(
            rel(slide, expect) < 0.02,
            "mu {mu}: slid {slide} m vs {expect}"
        );
        // And stays stopped: its pitch rocking moves it by under 5 % of the slide after.
        let l = r.summary.landing.as_ref().unwrap();
        assert!(
            (l.slide_m - slide).abs() < 0.05 * slide,
            "{} vs {slide}",
            l.slide_m
        );
    }
}

/// (e) A rigid box tripping over its edge tips exactly when `½·I·ω0² > m·g·Δh`.
#[test]
fn e_a_box_tips_over_its_edge_only_above_the_critical_rate() {
    let crit = tipping_critical_rate(&tipping_box(1.0));
    assert!(crit > 1.0 && crit < 10.0, "{crit}");
    for (ratio, tips) in [(0.9, false), (0.98, false), (1.02, true), (1.1, true)] {
        let r = simulate(&tipping_box(ratio)).unwrap();
        let l = r.summary.landing.as_ref().unwrap();
        assert_eq!(
            l.tipped_over, tips,
            "at {ratio} of the critical rate: {l:?} {:?}",
            r.summary.end_reason
        );
        if tips {
            assert_eq!(r.summary.end_reason, EndReason::TippedOver);
            assert!(l.tip_margin_m < 0.0);
        } else {
            assert!(l.tip_margin_m > 0.0);
        }
    }
}

/// Seats and airframe points are parameter paths (`landing.seats[S].x_m`,
/// `landing.points[P].z_m`): by name or index, they move the point and so its result; a
/// vertical design has none.
#[test]
fn seats_and_airframe_points_are_parameter_paths() {
    use airbag_core::document::param::{ParamPath, Split, set};
    let d = load("tl-stream-drift.ron");
    let base = simulate(&d).unwrap().summary;
    let seat = ParamPath::parse("landing.seats[0].x_m").unwrap();
    assert!(seat.is_landing());
    let mut moved = d.clone();
    assert_eq!(set(&mut moved, &seat, 1.0, Split::Each), 1);
    assert_eq!(moved.landing.as_ref().unwrap().seats[0].x_m, 1.0);
    let front = simulate(&moved).unwrap().summary;
    let peak = |s: &airbag_core::run::results::Summary| s.landing.as_ref().unwrap().seats[0].peak_g;
    assert!(peak(&front) != peak(&base));
    // By name; `*` selects every point.
    let name = d.landing.as_ref().unwrap().points[1].name.clone();
    let one = ParamPath::parse(&format!("landing.points[{name}].z_m")).unwrap();
    let all = ParamPath::parse("landing.points[*].z_m").unwrap();
    let mut raised = d.clone();
    assert_eq!(set(&mut raised, &one, 2.0, Split::Each), 1);
    assert_eq!(raised.landing.as_ref().unwrap().points[1].z_m, 2.0);
    let n = d.landing.as_ref().unwrap().points.len();
    assert_eq!(set(&mut raised, &all, 3.0, Split::Each), n);
    // Raised 3 m, the propeller tip no longer strikes as the stroke ends (0.13 s): nothing
    // touches until the slack bags have let the nose pitch down past 60°, a second later.
    let raised = simulate(&raised).unwrap().summary;
    let base_strike = base.landing.as_ref().unwrap().strike.clone().unwrap();
    assert!(base_strike.time_s < 0.14, "{base_strike:?}");
    let l = raised.landing.unwrap();
    assert!(l.strike.as_ref().is_none_or(|s| s.time_s > 0.9), "{l:?}");
    assert!(l.max_pitch_deg > 60.0, "{l:?}");
    let mut vertical = load("tl-stream.ron");
    assert_eq!(set(&mut vertical, &all, 3.0, Split::Each), 0);
    assert!(ParamPath::parse("landing.seats[0].w_m").is_err());
}

/// The canopy's pull after touch-down: a frictionless body at rest pulled by a collapsing
/// canopy follows the closed form `1/(w − v) = 1/w + (k·τ/m)·(1 − e^(−t/τ))` within 1e-6 of the
/// wind speed, and its books close with the canopy's work counted.
#[test]
fn a_canopy_pulls_a_frictionless_body_as_the_drag_law_says() {
    for (area, wind, tau) in [(196.0, 5.0, 3.0), (60.0, 8.0, 0.7)] {
        let mut d = canopy_pulled_body(600.0, area, wind, tau);
        d.solver.max_time_s = 2.0;
        d.solver.rtol = 1e-9;
        d.solver.output_interval_s = Some(0.05);
        let r = simulate(&d).unwrap();
        let tr = r.trace.landing.as_ref().unwrap();
        let mut checked = 0;
        for (k, &t) in r.trace.time_s.iter().enumerate() {
            let expect = canopy_pulled_speed(&d, t);
            assert!(
                (tr.ground_speed_mps[k] - expect).abs() < 1e-6 * wind,
                "area {area}, tau {tau}: at {t} s speed {} vs {expect}",
                tr.ground_speed_mps[k]
            );
            checked += 1;
        }
        assert!(checked > 30, "{checked} points");
        // The pull is the drag law's at every point, along the wind.
        let k_drag = 0.5 * d.environment.ambient.density_kg_m3() * area;
        for (k, &t) in r.trace.time_s.iter().enumerate() {
            let u = wind - tr.ground_speed_mps[k];
            let expect = k_drag * (-t / tau).exp() * u * u;
            assert!((tr.canopy_force_n[k] - expect).abs() < 1e-6 * k_drag * wind * wind);
            assert!((tr.canopy_force_x_n[k] - expect).abs() < 1e-6 * k_drag * wind * wind);
            assert!(tr.canopy_force_y_n[k].abs() < 1e-9 * k_drag * wind * wind);
        }
        let l = r.summary.landing.as_ref().unwrap();
        let c = l.canopy.as_ref().unwrap();
        assert!(c.work_j > 0.0 && c.released_time_s.is_none());
        assert!(
            l.landing_energy.residual.abs() < 1e-6,
            "{:?}",
            l.landing_energy
        );
        // It pulls straight: no yaw, no sideways travel, no pitch from a pull at the CG.
        assert!(l.max_pitch_deg < 1e-6 && tr.y_m.iter().all(|y| y.abs() < 1e-9));
    }
}

/// A riser release at `t_r` ends the pull there: a frictionless body keeps the speed it had.
#[test]
fn a_riser_release_ends_the_pull() {
    let mut d = canopy_pulled_body(600.0, 196.0, 5.0, 3.0);
    d.solver.max_time_s = 2.0;
    d.solver.rtol = 1e-9;
    let t_r = 0.8;
    d.landing
        .as_mut()
        .unwrap()
        .canopy
        .as_mut()
        .unwrap()
        .release_time_s = Some(t_r);
    let r = simulate(&d).unwrap();
    let released: Vec<f64> = r
        .events
        .iter()
        .filter(|e| e.kind == airbag_core::run::results::EventKind::CanopyReleased)
        .map(|e| e.t)
        .collect();
    assert_eq!(released, vec![t_r]);
    let l = r.summary.landing.as_ref().unwrap();
    assert_eq!(l.canopy.as_ref().unwrap().released_time_s, Some(t_r));
    let tr = r.trace.landing.as_ref().unwrap();
    let at_release = canopy_pulled_speed(&d, t_r);
    for (k, &t) in r.trace.time_s.iter().enumerate() {
        if t > t_r {
            assert!((tr.ground_speed_mps[k] - at_release).abs() < 1e-6);
            assert_eq!(tr.canopy_force_n[k], 0.0);
        }
    }
    assert!(l.landing_energy.residual.abs() < 1e-6);
}

/// A canopy on the drift and crosswind presets: the books close, the pull only adds slide,
/// and a pull above the CG from a tail wind pitches the nose down.
#[test]
fn a_canopy_on_the_tl_stream_presets_keeps_the_books() {
    for name in ["tl-stream-crosswind.ron", "tl-stream-level.ron"] {
        let base = load(name);
        let mut d = base.clone();
        let l = d.landing.as_mut().unwrap();
        l.canopy = Some(airbag_core::document::landing_section::CanopyPull {
            wind_speed_mps: Some(6.0),
            ..Default::default()
        });
        let a = simulate(&base).unwrap().summary.landing.unwrap();
        let b = simulate(&d).unwrap().summary.landing.unwrap();
        assert!(
            b.landing_energy.residual.abs() < 1e-6,
            "{name}: {:?}",
            b.landing_energy
        );
        let c = b.canopy.as_ref().unwrap();
        assert!(c.peak_force_n > 0.0 && c.work_j > 0.0, "{name}: {c:?}");
        assert!(
            b.slide_m > a.slide_m,
            "{name}: {} vs {}",
            b.slide_m,
            a.slide_m
        );
    }
}

/// A landing cut off by its settling time while the body still moves says so; one followed to
/// rest does not.
#[test]
fn a_landing_cut_off_while_moving_is_flagged() {
    let d = load("tl-stream-canopy-drag.ron");
    let moving = simulate(&d).unwrap().summary;
    assert!(
        moving
            .warnings
            .iter()
            .any(|w| w.contains("still moving") && w.contains("canopy still pulling")),
        "{:?}",
        moving.warnings
    );
    let mut released = d.clone();
    let c = released.landing.as_mut().unwrap().canopy.as_mut().unwrap();
    c.release_time_s = Some(0.5);
    let s = simulate(&released).unwrap().summary;
    assert!(
        s.warnings.iter().all(|w| !w.contains("still moving")),
        "{:?}",
        s.warnings
    );
    // It came to rest before the settling time ran out.
    let limit = s.end_time_s + d.landing.as_ref().unwrap().settle_time_s;
    assert!(s.landing.unwrap().landing_end_time_s < limit - 0.5);
}

/// A rigid-body run's CSV carries the landing's columns after the bags', every row as wide as
/// the header and each value the trace's; a vertical run's CSV has none of them.
#[test]
fn the_landing_trace_is_in_the_csv() {
    let run = simulate(&load("tl-stream-canopy-drag.ron")).unwrap();
    let csv = run.trace.to_csv();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let l = run.trace.landing.as_ref().unwrap();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name:?} in {header:?}"))
    };
    let pitch = col("pitch [deg]");
    let seat = col(&format!("seat {} acceleration [g]", l.seat_g[0].name));
    let clear = col(&format!("{} clearance [m]", l.clearance_m[0].name));
    let stroke = col(&format!("{} mean stroke [m]", l.bag_stroke_m[0].name));
    let pull = col("canopy pull [N]");
    for name in [
        "roll [deg]",
        "CG x [m]",
        "ground speed [m/s]",
        "canopy pull y [N]",
    ] {
        col(name);
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|r| r.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), run.trace.len());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "row {k}");
        assert_eq!(r[pitch], l.pitch_deg[k]);
        assert_eq!(r[seat], l.seat_g[0].values[k]);
        assert_eq!(r[clear], l.clearance_m[0].values[k]);
        assert_eq!(r[stroke], l.bag_stroke_m[0].values[k]);
        assert_eq!(r[pull], l.canopy_force_n[k]);
    }
    assert!(rows.iter().any(|r| r[pull] > 1000.0));
    let vertical = simulate(&load("tl-stream.ron")).unwrap().trace.to_csv();
    let head = vertical.lines().next().unwrap();
    assert!(
        !head.contains("pitch") && !head.contains("canopy"),
        "{head}"
    );
}

/// The landing ends 50 ms after the body comes to rest, that moment located inside its step:
/// the end does not hang on where the steps fall. At rtol 1e-7 and 1e-9 it agrees to 1e-4 s
/// (measured 6.4e-6 s on the level landing, 3.1e-5 s on the crosswind one). When the end was
/// the first step end 50 ms after a step end at rest, it moved by 1.3e-3 s between these
/// tolerances, and by 9.5e-3 s once the tail took the explicit method's 5–10 ms steps.
#[test]
fn the_end_of_a_settled_landing_does_not_depend_on_the_steps() {
    for name in ["tl-stream-level.ron", "tl-stream-crosswind.ron"] {
        let end = |rtol: f64| {
            let mut d = load(name);
            d.solver.rtol = rtol;
            let s = simulate(&d).unwrap().summary;
            let l = s.landing.expect("a rigid-body design");
            assert!(
                s.warnings.iter().all(|w| !w.contains("still moving")),
                "{name} settles"
            );
            l.landing_end_time_s
        };
        let (coarse, fine) = (end(1e-7), end(1e-9));
        assert!(
            (coarse - fine).abs() < 1e-4,
            "{name}: {coarse} at 1e-7 against {fine} at 1e-9"
        );
    }
}

/// The design of the report that found vents with an opening pressure of 0 shut through a
/// whole rigid-body landing: a box under a level body, its vent "open from the start".
const ZERO_BURST: &str = r#"{"name": "zero burst pressure, level touch-down", "payload": {"mass_kg": 300.0},
 "impact": {"Velocity": {"speed_mps": 5.0}},
 "environment": {"ambient": {"Isa": {"altitude_m": 0.0}}, "gravity_mps2": 9.80665},
 "bags": [{"name": "g0", "shape": {"Box": {"length_m": 1.2, "width_m": 1.0, "height_m": 0.6}},
   "vents": [{"Fixed": {"name": "v0", "area_m2": 0.01, "open_pressure_pa": 0.0, "discharge": {"Constant": 0.6}}}],
   "gas": {"gamma": 1.4, "gas_constant": 287.05, "initial_gauge_pressure_pa": 0.0, "initial_temperature_k": null}}],
 "landing": {"description": "", "body": {"ixx_kg_m2": 160.0, "iyy_kg_m2": 200.0, "izz_kg_m2": 300.0, "ixz_kg_m2": 0.0},
   "mounts": [{"bag": "g0", "x_m": 0.0, "y_m": 0.0, "z_m": -0.3, "axis_deg": 0.0}],
   "touchdown": {"drift_speed_mps": 0.0, "drift_direction_deg": 0.0, "pitch_deg": 0.0, "roll_deg": 0.0,
                 "pitch_rate_dps": 0.0, "roll_rate_dps": 0.0, "yaw_rate_dps": 0.0},
   "ground": {"friction": 0.0, "friction_speed_mps": 0.05, "slope_deg": 0.0, "downhill_deg": 0.0,
              "contact_stiffness_n_per_m": 1000000.0, "contact_damping_ratio": 0.3},
   "seats": [{"name": "s", "x_m": 0.0, "y_m": 0.0, "z_m": 0.0}], "points": [], "strips": 16, "settle_time_s": 0.1}}"#;

/// A vent whose opening pressure is 0 is open from the start, in the rigid-body model as in
/// the vertical one, however its bag's pressure at touch-down rounds (its volume summed over
/// the strips rounds a hair above `L·W·H`, so its gauge pressure started at −3e-11 Pa and the
/// vent stayed shut through the whole landing: 20.12 g against the vertical model's 16.19 g).
/// Every bag height from 0.40 to 0.80 m at 16 and 32 strips (before: 13 and 17 of the 41 shut),
/// and a second, shorter bag that the body reaches later (before: opened at the first bag's
/// burst, or never).
#[test]
fn a_vent_that_opens_at_zero_is_open_from_the_start() {
    let d = parse_design(ZERO_BURST, Format::Json, None).unwrap();
    let mut vertical = d.clone();
    vertical.landing = None;
    let (r, v) = (simulate(&d).unwrap(), simulate(&vertical).unwrap());
    for s in [&r.summary, &v.summary] {
        assert_eq!(s.bags[0].vents[0].burst_time_s, Some(0.0), "{s:?}");
        assert!((s.peak_g - 16.19).abs() < 0.01, "{}", s.peak_g);
    }
    assert_same_stroke(&v, &r, 1e-9, "zero burst pressure, level");
    for strips in [16, 32] {
        for k in 0..=40 {
            let h = 0.4 + 0.01 * f64::from(k);
            let mut d = d.clone();
            d.bags[0].shape = airbag_core::Shape::Box {
                length_m: 1.2,
                width_m: 1.0,
                height_m: h,
            };
            d.landing.as_mut().unwrap().strips = strips;
            let mut vertical = d.clone();
            vertical.landing = None;
            let (r, v) = (simulate(&d).unwrap(), simulate(&vertical).unwrap());
            let what = format!("{h} m, {strips} strips");
            assert_eq!(r.summary.bags[0].vents[0].burst_time_s, Some(0.0), "{what}");
            assert_eq!(v.summary.bags[0].vents[0].burst_time_s, Some(0.0), "{what}");
            assert_same_stroke(&v, &r, 1e-9, &what);
        }
    }
    // A second bag 0.1 m shorter, under the body's other end: the body reaches it later, and
    // its vent too is open from the start.
    let mut two = d.clone();
    let mut b = two.bags[0].clone();
    b.name = "g1".into();
    b.shape = airbag_core::Shape::Box {
        length_m: 1.2,
        width_m: 1.0,
        height_m: 0.5,
    };
    two.bags.push(b);
    let l = two.landing.as_mut().unwrap();
    l.mounts[0].x_m = 0.8;
    let mut m = l.mounts[0].clone();
    m.bag = "g1".into();
    m.x_m = -0.8;
    l.mounts.push(m);
    let s = simulate(&two).unwrap().summary;
    for b in &s.bags {
        assert_eq!(b.vents[0].burst_time_s, Some(0.0), "{}: {s:?}", b.name);
    }
}

/// A bag below ambient pressure pulls nothing: fabric holds no vacuum, so it goes slack, its
/// gas at ambient pressure in the volume that gas fills, and nothing draws outside air in
/// through its open vents. On `tl-stream-drift.ron` the bags used to reach −4.95 kPa after the
/// stroke and pull the airframe down with kilonewtons; now no bag is ever below ambient, no
/// vent ever lets air in, and a slack bag's volume is its gas's at ambient pressure (here,
/// filled at ambient, `V0·m/m0` at the filling temperature).
#[test]
fn a_slack_bag_pulls_nothing_and_lets_no_air_in() {
    let mut d = load("tl-stream-drift.ron");
    d.solver.output_interval_s = Some(1e-4);
    let r = simulate(&d).unwrap();
    let tr = &r.trace;
    let (_, t_atm) = d.environment.ambient.conditions();
    let mut slack = 0;
    for (b, (bag, bs)) in tr.bags.iter().zip(d.bags.iter().zip(&r.summary.bags)) {
        let (v0, m0) = (bag.shape.initial_volume(), bs.initial_gas_mass_kg);
        for k in 0..tr.len() {
            let what = format!("{} at {} s", b.name, tr.time_s[k]);
            assert!(
                b.gauge_pressure_pa[k] >= 0.0,
                "{what}: {}",
                b.gauge_pressure_pa[k]
            );
            assert!(b.mass_flow_kgps[k] >= 0.0, "{what}: air flows in");
            for v in &b.vents {
                assert!(v.mass_flow_kgps[k] >= 0.0, "{what}: air flows in");
            }
            if b.gauge_pressure_pa[k] == 0.0 && tr.time_s[k] > 0.0 {
                slack += 1;
                let m = b.gas_mass_kg[k];
                assert!(rel(b.volume_m3[k], v0 * m / m0) < 1e-12, "{what}");
                assert!((b.temperature_k[k] - t_atm).abs() < 1e-9, "{what}");
                assert_eq!(b.mass_flow_kgps[k], 0.0, "{what}");
            }
        }
    }
    for b in &r.summary.bags {
        assert!(b.vented_mass_kg > 0.0 && b.vents.iter().all(|v| v.vented_mass_kg >= 0.0));
    }
    // The bags are slack through much of the rocking after the stroke (a sixth of the
    // points, each bag between its squeezes).
    assert!(slack > tr.len() / 2, "{slack} of {}", 3 * tr.len());
    let s = &r.summary;
    let e = s.landing.as_ref().unwrap().landing_energy;
    assert!(e.residual.abs() < 1e-6, "{e:?}");
}

/// A payload rebounding off a vented bag leaves it where the gas left in it fills the bag at
/// ambient pressure and flies on freely (−1 g): the bag, slack from there, no longer pulls it
/// back (the rigid envelope of before held it below ambient and pulled). It then rises as a
/// ballistic body from that height and speed, `v² = v_s² − 2·g·(h − h_s)`, to the bag's
/// height, where the rebound ends.
#[test]
fn a_rebounding_payload_is_not_pulled_back_by_its_bag() {
    let mut d = airbag_core::validation::problems::sealed_box(2.88, 1.2, 630.0, 6.4);
    d.bags[0]
        .vents
        .push(airbag_core::Vent::fixed("v", 0.02, 0.0));
    d.solver.run_past_stop = true;
    d.solver.rtol = 1e-10;
    d.criteria.max_rebound_speed_mps = None;
    d.solver.output_interval_s = Some(1e-4);
    let r = simulate(&d).unwrap();
    let tr = &r.trace;
    let b = &tr.bags[0];
    let g = d.environment.gravity_mps2;
    // Where the rising payload first finds the bag slack.
    let t_stop = r.summary.end_time_s;
    let k_s = (0..tr.len())
        .find(|&k| tr.time_s[k] > t_stop && b.gauge_pressure_pa[k] == 0.0)
        .expect("the bag goes slack on the way up");
    let (h_s, v_s) = (tr.height_m[k_s], tr.velocity_mps[k_s]);
    assert!(h_s < 1.2 && v_s > 1.0, "{h_s} m, {v_s} m/s");
    for k in 0..tr.len() {
        let what = format!("at {} s", tr.time_s[k]);
        assert!(b.gauge_pressure_pa[k] >= 0.0, "{what}");
        assert!(tr.accel_g[k] >= -1.0 - 1e-12, "pulled down {what}");
        if k >= k_s {
            assert!((tr.accel_g[k] + 1.0).abs() < 1e-12, "{what}");
            let v2 = v_s * v_s - 2.0 * g * (tr.height_m[k] - h_s);
            assert!(
                (tr.velocity_mps[k].powi(2) - v2).abs() < 1e-8 * v_s * v_s,
                "{what}"
            );
        }
    }
    let last = tr.len() - 1;
    assert!(
        (tr.height_m[last] - 1.2).abs() < 1e-9,
        "{}",
        tr.height_m[last]
    );
}

/// The landing's extremes are the dense output's, not the step ends': on a slowly rocking
/// body (a two-box body given a pitch rate and a roll rate, 85 steps in 1.5 s) the largest
/// pitch and roll and the seat's peak are at least every point of a 0.01 ms trace and within
/// 1e-7 of its largest (before: the step ends' largest, up to 1.2e-3 below), their times
/// within a trace interval; on the drift preset, at least every point of a 0.1 ms trace.
#[test]
fn landing_extremes_are_located_between_steps() {
    let mut rocking = resting_two_box_body(600.0, 1.0, 0.6, 0.3, 670.0, 0.0);
    rocking.solver.max_time_s = 1.5;
    let l = rocking.landing.as_mut().unwrap();
    l.touchdown.pitch_rate_dps = 3.0;
    l.touchdown.roll_rate_dps = -2.0;
    l.seats
        .push(airbag_core::document::landing_section::BodyPoint {
            name: "pilot".into(),
            x_m: 1.2,
            y_m: 0.3,
            z_m: 0.4,
        });
    for (what, mut d, dt, tol) in [
        ("rocking", rocking, 1e-5, 1e-7),
        ("drift", load("tl-stream-drift.ron"), 1e-4, f64::INFINITY),
    ] {
        let s = simulate(&d).unwrap().summary;
        let l = s.landing.as_ref().unwrap();
        d.solver.output_interval_s = Some(dt);
        let r = simulate(&d).unwrap();
        let tr = r.trace.landing.as_ref().unwrap();
        let t = &r.trace.time_s;
        let check = |name: &str, located: f64, when: f64, series: &[f64]| {
            let (k, top) = series
                .iter()
                .enumerate()
                .fold(
                    (0, f64::NEG_INFINITY),
                    |a, (k, &v)| if v > a.1 { (k, v) } else { a },
                );
            assert!(
                located >= top - 1e-12 * top.abs() && located - top <= tol * top.abs(),
                "{what} {name}: {located} against the trace's {top}"
            );
            if tol.is_finite() {
                assert!(
                    (when - t[k]).abs() <= dt,
                    "{what} {name}: at {when}, not {}",
                    t[k]
                );
            }
        };
        let abs = |v: &[f64]| v.iter().map(|x| x.abs()).collect::<Vec<_>>();
        check(
            "pitch",
            l.max_pitch_deg,
            l.max_pitch_time_s,
            &abs(&tr.pitch_deg),
        );
        check(
            "roll",
            l.max_roll_deg,
            l.max_roll_time_s,
            &abs(&tr.roll_deg),
        );
        for (seat, series) in l.seats.iter().zip(&tr.seat_g) {
            check(&seat.name, seat.peak_g, seat.peak_time_s, &series.values);
        }
    }
}

/// Rest is one number, [`REST_SPEED`] and [`REST_RATE`] held for [`REST_TIME`]: a body on
/// sealed bags on frictionless ground, turning about its vertical axis (nothing slows that)
/// at 0.95 of the rest rate, or sliding at 0.95 of the rest speed, has been at rest since
/// touch-down and its landing ends with the stroke; at 1.05 it is still moving when the
/// settling time runs out, and the summary says so.
#[test]
fn rest_is_one_threshold() {
    for (spin, slide, rests) in [
        (0.95, 0.0, true),
        (1.05, 0.0, false),
        (0.0, 0.95, true),
        (0.0, 1.05, false),
    ] {
        let mut d = resting_two_box_body(600.0, 1.0, 0.6, 0.3, 670.0, 0.0);
        let l = d.landing.as_mut().unwrap();
        l.touchdown.yaw_rate_dps = (spin * REST_RATE).to_degrees();
        l.touchdown.drift_speed_mps = slide * REST_SPEED;
        l.settle_time_s = 0.5;
        let s = simulate(&d).unwrap().summary;
        let end = s.landing.as_ref().unwrap().landing_end_time_s;
        let moving = s.warnings.iter().any(|w| w.contains("still moving"));
        let what = format!(
            "spin {spin}, slide {slide}: ends at {end} s, {:?}",
            s.warnings
        );
        assert_eq!(moving, !rests, "{what}");
        if rests {
            // At rest from the start: the landing ends with the stroke.
            assert!(end <= s.end_time_s + REST_TIME, "{what}");
        } else {
            assert!((end - (s.end_time_s + 0.5)).abs() < 1e-9, "{what}");
        }
    }
}
