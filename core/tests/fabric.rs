//! Fabric compliance: a bag whose volume grows with its gauge pressure stops
//! where the energy balance says, and becomes today's bag as the fabric stiffens.

use airbag_core::document::design::Design;
use airbag_core::document::presets::preset;
use airbag_core::physics::fabric::Fabric;
use airbag_core::run::results::EndReason;
use airbag_core::run::simulation::simulate;
use airbag_core::validation::problems::sealed_box;

fn fabric(et: f64) -> Option<Fabric> {
    Some(Fabric {
        membrane_stiffness_n_per_m: et,
        poisson: 0.3,
        radius_m: None,
    })
}

/// Bisection for the root of an increasing-then-sign-changing `f` on `[lo, hi]`.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A sealed box under a payload, with a compliant fabric: the payload stops at the height
/// `h*` where the impact energy `½·m·v² + m·g·(h0 − h*)` equals the gas's internal energy
/// gain, the work against the atmosphere and the fabric's strain energy `½·C·p_g²`, with the
/// pressure the root of `p = p0·(V0/(B·h + C·(p − p_atm)))^γ`, solved here by bisection
/// independently of the engine. Within 1e-6 for fabrics from stiff to very soft.
#[test]
fn a_sealed_compliant_box_stops_where_the_energy_balance_says() {
    let (mass, v1, area, h0) = (500.0, 6.0, 2.0, 1.0);
    for et in [1e6, 1e5, 2e4] {
        let mut d: Design = sealed_box(area, h0, mass, v1);
        d.bags[0].fabric = fabric(et);
        let r = simulate(&d).expect("runs");
        assert_eq!(r.summary.end_reason, EndReason::Stopped, "{et}");
        let (p_atm, _) = d.environment.ambient.conditions();
        let gamma = d.bags[0].gas.gamma;
        let p0 = p_atm + d.bags[0].gas.initial_gauge_pressure_pa;
        let v0 = area * h0;
        // K = E·t/(r·(5/2 − 2ν)) with the box's r = h/2; C = V0/K.
        let c = v0 * (0.5 * h0) * (2.5 - 0.6) / et;
        let pressure = |h: f64| {
            bisect(p_atm, 1e8, |p| {
                p - p0 * (v0 / (area * h + c * (p - p_atm))).powf(gamma)
            })
        };
        let g = d.environment.gravity_mps2;
        let residual = |h: f64| {
            let p = pressure(h);
            let vol = area * h + c * (p - p_atm);
            let du = (p * vol - p0 * v0) / (gamma - 1.0);
            let stored = du + p_atm * (vol - v0) + 0.5 * c * (p - p_atm).powi(2);
            0.5 * mass * v1 * v1 + mass * g * (h0 - h) - stored
        };
        let h_star = bisect(1e-3, h0 - 1e-9, residual);
        let h = r.summary.end_height_m;
        assert!(
            (h - h_star).abs() < 1e-6 * h0,
            "E·t {et}: stopped at {h} m, the energy balance says {h_star} m"
        );
        // The energy books close with the fabric's strain energy counted.
        let e = &r.summary.energy;
        assert!(
            (e.work_j - e.gas_work_j).abs() < 1e-6 * e.work_j,
            "{et}: {e:?}"
        );
    }
}

/// With a stiffer and stiffer fabric every summary number of set 2524 converges to the
/// inextensible bag's (in proportion to 1/(E·t)): within 1e-6 at 1e11 N/m.
#[test]
fn a_stiff_fabric_is_the_inextensible_bag() {
    let d = preset("tl-stream-2524.ron").unwrap().unwrap();
    let base = simulate(&d).unwrap();
    let nb: std::collections::HashMap<_, _> = base.summary.numbers().into_iter().collect();
    let worst = |et: f64| {
        let mut s = d.clone();
        for b in &mut s.bags {
            b.fabric = fabric(et);
        }
        let r = simulate(&s).unwrap();
        r.summary
            .numbers()
            .into_iter()
            .filter(|(k, _)| !k.ends_with("_time_s") && k != "end_time_s")
            .filter_map(|(k, x)| nb.get(&k).map(|&y| (x - y).abs() / y.abs().max(1e-6)))
            .fold(0.0, f64::max)
    };
    let (a, b) = (worst(1e9), worst(1e11));
    assert!(b < 1e-6, "{a} {b}");
    assert!(b < a, "{a} {b}");
}

/// A softer fabric lowers a sealed box's peak pressure and lets the payload sink further.
#[test]
fn a_softer_fabric_cushions_more() {
    let mut last = (f64::INFINITY, f64::INFINITY);
    for et in [f64::INFINITY, 1e6, 1e5, 3e4] {
        let mut d = sealed_box(2.0, 1.0, 500.0, 6.0);
        if et.is_finite() {
            d.bags[0].fabric = fabric(et);
        }
        let s = simulate(&d).unwrap().summary;
        assert!(
            s.peak_pressure_pa < last.0 && s.end_height_m < last.1,
            "{et}"
        );
        last = (s.peak_pressure_pa, s.end_height_m);
    }
}
