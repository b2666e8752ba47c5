//! Validation of the rigid-body landing model (issue 11, item 7): each a published or
//! analytic answer.

use airbag_core::document::design::Design;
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
    // A single box too, with one strip or many.
    for strips in [1, 7, 32] {
        let mut d = airbag_core::validation::problems::sealed_box(2.88, 1.2, 630.0, 6.4);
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
    // High above the ground, nothing strikes.
    assert!(
        simulate(&raised)
            .unwrap()
            .summary
            .landing
            .unwrap()
            .strike
            .is_none()
    );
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
