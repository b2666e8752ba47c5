//! Test problems with known answers, shared by the tests and the benchmarks (after diffsol).

use crate::document::design::Design;
use crate::physics::bag::Bag;
use crate::physics::gas::Gas;
use crate::physics::impact::{Impact, Payload};
use crate::physics::shape::Shape;

/// A sealed box of footprint `area_m2` and height `h0_m`, air at ISA sea level, under `mass_kg`
/// hitting at `speed_mps`. No vents: the stroke is adiabatic and has a closed form
/// ([`sealed_box_stroke`]).
pub fn sealed_box(area_m2: f64, h0_m: f64, mass_kg: f64, speed_mps: f64) -> Design {
    Design {
        name: "sealed box".into(),
        description: "Analytic test problem: a sealed box, adiabatic compression.".into(),
        payload: Payload {
            name: "mass".into(),
            mass_kg,
        },
        impact: Impact::Velocity { speed_mps },
        bags: vec![Bag {
            name: "box".into(),
            shape: Shape::Box {
                length_m: area_m2,
                width_m: 1.0,
                height_m: h0_m,
            },
            gas: Gas::default(),
            vents: Vec::new(),
        }],
        ..Design::default()
    }
}

/// Closed-form end of the stroke of [`sealed_box`]: the height `h*` (m) where the payload
/// stops, from the energy balance
/// `½·m·v1² + m·g·(h0 − h) = p0·V0/(γ − 1)·((h0/h)^(γ−1) − 1) − p_atm·(V0 − V)`, `V = B·h`
/// (adiabatic work of an ideal gas; `p0 = p_atm` at touch-down). Solved by bisection.
pub fn sealed_box_stroke(d: &Design) -> f64 {
    let (p_atm, _) = d.environment.ambient.conditions();
    let g = d.environment.gravity_mps2;
    let m = d.payload.mass_kg;
    let v1 = d.impact_speed();
    let bag = &d.bags[0];
    let gamma = bag.gas.gamma;
    let h0 = bag.shape.initial_height();
    let b = bag.shape.dvdh(0.5 * h0);
    let p0 = p_atm + bag.gas.initial_gauge_pressure_pa;
    let v0 = b * h0;
    let surplus = |h: f64| {
        let gas =
            p0 * v0 / (gamma - 1.0) * ((h0 / h).powf(gamma - 1.0) - 1.0) - p_atm * (v0 - b * h);
        gas - (0.5 * m * v1 * v1 + m * g * (h0 - h))
    };
    let (mut lo, mut hi) = (1e-9 * h0, h0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if surplus(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
