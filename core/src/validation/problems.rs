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
            fabric: None,
        }],
        ..Design::default()
    }
}

/// Closed-form end of the stroke of [`sealed_box`]: the height `h*` (m) where the payload
/// stops, from the energy balance
/// `½·m·v1² + m·g·(h0 − h) = p_s·V_s/(γ − 1)·((h_s/h)^(γ−1) − 1) − p_atm·(V_s − V)`, `V = B·h`
/// (adiabatic work of an ideal gas from `(p_s, V_s = B·h_s)`). A bag at or above ambient at
/// touch-down starts taut, `(p_s, h_s) = (p0, h0)`; one below ambient (a negative initial gauge
/// pressure) is slack ([`crate::physics::fabric::slack_state`]) and pushes nothing until the
/// payload has pressed its envelope down to the volume its gas fills at ambient pressure:
/// `(p_s, h_s) = (p_atm, h0·(p0/p_atm)^(1/γ))`. Solved by bisection.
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
    let (p_s, h_s) = if p0 >= p_atm {
        (p0, h0)
    } else {
        (p_atm, h0 * (p0 / p_atm).powf(1.0 / gamma))
    };
    let v_s = b * h_s;
    let surplus = |h: f64| {
        let gas =
            p_s * v_s / (gamma - 1.0) * ((h_s / h).powf(gamma - 1.0) - 1.0) - p_atm * (v_s - b * h);
        gas - (0.5 * m * v1 * v1 + m * g * (h0 - h))
    };
    let (mut lo, mut hi) = (1e-9 * h0, h_s);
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

/// Rigid-body test problem (docs/validation.md, 'Rigid-body landing', checks c and d): a `mass_kg` body resting in
/// equilibrium on two sealed boxes of `length_m` (along `x`) × 1 m × 0.6 m centred at
/// `x = ±arm_m`, their tops `depth_m` below the CG, with pitch inertia `iyy_kg_m2`; friction
/// `mu`. The boxes start at the height `h_c = h0·(p_atm/(p_atm + W/ΣA))^(1/γ)` where the gas
/// of ambient pressure at the inflated volume carries the weight, at rest.
pub fn resting_two_box_body(
    mass_kg: f64,
    arm_m: f64,
    length_m: f64,
    depth_m: f64,
    iyy_kg_m2: f64,
    mu: f64,
) -> Design {
    use crate::document::landing_section::Landing;
    let h0 = 0.6;
    let mut d = sealed_box(length_m, h0, mass_kg, 1.0);
    d.name = "resting two-box body".into();
    let mut b2 = d.bags[0].clone();
    d.bags[0].name = "front".into();
    b2.name = "rear".into();
    d.bags.push(b2);
    let mut l = Landing::for_design(&d);
    l.body.iyy_kg_m2 = iyy_kg_m2;
    l.body.ixx_kg_m2 = iyy_kg_m2;
    l.body.izz_kg_m2 = 1.5 * iyy_kg_m2;
    for (m, x) in l.mounts.iter_mut().zip([arm_m, -arm_m]) {
        m.x_m = x;
        m.y_m = 0.0;
        m.z_m = -depth_m;
    }
    l.seats.clear();
    l.ground.friction = mu;
    l.touchdown.cg_height_m = Some(resting_height(&d) + depth_m);
    l.touchdown.vertical_speed_mps = Some(0.0);
    d.landing = Some(l);
    d.criteria = crate::document::design::Criteria {
        max_g: None,
        max_end_speed_mps: None,
        max_end_height_m: None,
        ..Default::default()
    };
    d
}

/// The bag height (m) at which [`resting_two_box_body`]'s boxes carry the weight:
/// `h_c = h0·(p_atm/(p_atm + W/ΣA))^(1/γ)` (isentrope from ambient pressure at `h0`).
pub fn resting_height(d: &Design) -> f64 {
    let (p_atm, _) = d.environment.ambient.conditions();
    let w = d.payload.mass_kg * d.environment.gravity_mps2;
    let area: f64 = d.bags.iter().map(|b| b.shape.dvdh(0.0)).sum();
    let gamma = d.bags[0].gas.gamma;
    let h0 = d.bags[0].shape.initial_height();
    h0 * (p_atm / (p_atm + w / area)).powf(1.0 / gamma)
}

/// Linearised pitch frequency (rad/s) of [`resting_two_box_body`] about its equilibrium:
/// `ω² = (Σ k_i·x_i² − W·c)/I_yy`, `k_i = γ·p_i·A_i²/V_i` (the sealed box's gas spring at
/// absolute pressure `p_i`, volume `V_i`), `c` the CG's height above the boxes' tops. A pitch
/// `θ` moves box `i` by `x_i·θ` and tilts its push, whose line of action then passes `c·θ`
/// from the CG: the `−W·c` term (derived in docs/validation.md, "Rigid-body landing").
pub fn pitch_frequency(d: &Design) -> f64 {
    let Some(l) = d.landing.as_ref() else {
        return f64::NAN;
    };
    let (p_atm, _) = d.environment.ambient.conditions();
    let w = d.payload.mass_kg * d.environment.gravity_mps2;
    let hc = resting_height(d);
    let mut kx2 = 0.0;
    let mut c = 0.0;
    for b in &d.bags {
        let a = b.shape.dvdh(0.0);
        let v = a * hc;
        let p = p_atm * (b.shape.initial_height() / hc).powf(b.gas.gamma);
        let Some(m) = l.mount(&b.name) else {
            return f64::NAN;
        };
        kx2 += b.gas.gamma * p * a * a / v * m.x_m * m.x_m;
        c = -m.z_m;
    }
    ((kx2 - w * c) / l.body.iyy_kg_m2).sqrt()
}

/// Rigid-body test problem (docs/validation.md, 'Rigid-body landing', check e): a `0.8 m`-tall, `1 m`-wide box of 100 kg
/// resting on its four bottom corners (airframe points), set rotating about its left bottom
/// edge at `ratio` times the critical rate of [`tipping_critical_rate`]; its one small bag
/// hangs inside the box, 5 cm above the ground, and rises as the box tips. Stiff corner contacts (1e8 N/m) with friction 1.
pub fn tipping_box(ratio: f64) -> Design {
    use crate::document::landing_section::{BodyPoint, Landing};
    let (m, b, c) = (100.0, 0.5, 0.4);
    let mut d = sealed_box(0.2, 0.1, m, 1.0);
    d.name = "tipping box".into();
    d.bags[0].shape = Shape::Box {
        length_m: 0.2,
        width_m: 0.2,
        height_m: 0.1,
    };
    let mut l = Landing::for_design(&d);
    l.body.ixx_kg_m2 = m * ((2.0 * b) * (2.0 * b) + (2.0 * c) * (2.0 * c)) / 12.0;
    l.body.iyy_kg_m2 = m * (0.36 + (2.0 * c) * (2.0 * c)) / 12.0;
    l.body.izz_kg_m2 = m * (0.36 + (2.0 * b) * (2.0 * b)) / 12.0;
    l.mounts[0].y_m = 0.0;
    // Its bottom 5 cm above the ground, inside the box's footprint.
    l.mounts[0].z_m = -0.25;
    l.seats.clear();
    l.points = [(0.3, b), (-0.3, b), (0.3, -b), (-0.3, -b)]
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| BodyPoint {
            name: format!("corner {k}"),
            x_m: x,
            y_m: y,
            z_m: -c,
        })
        .collect();
    l.ground.friction = 1.0;
    l.ground.friction_speed_mps = 1e-3;
    l.ground.contact_stiffness_n_per_m = 1e8;
    l.ground.contact_damping_ratio = 0.05;
    d.landing = Some(l.clone());
    let w0 = ratio * tipping_critical_rate(&d);
    // Rotation about the +y bottom edge: ω = (−ω0, 0, 0), v = ω × (r_cg − r_edge).
    l.touchdown.roll_rate_dps = -w0.to_degrees();
    l.touchdown.drift_speed_mps = w0 * c;
    l.touchdown.drift_direction_deg = 90.0;
    l.touchdown.vertical_speed_mps = Some(w0 * b);
    l.touchdown.cg_height_m = Some(c);
    l.settle_time_s = 2.0;
    d.landing = Some(l);
    d.criteria = crate::document::design::Criteria {
        max_g: None,
        max_end_speed_mps: None,
        max_end_height_m: None,
        allow_strike: true,
        ..Default::default()
    };
    d
}

/// Siegwart's critical tip rate of [`tipping_box`] (rad/s): the box goes over its edge when
/// `½·I_e·ω0² > m·g·Δh`, `I_e = I_xx + m·(b² + c²)` about the edge, `Δh = √(b² + c²) − c`
/// the rise of the CG until it is over the edge (Siegwart, Nourbakhsh & Scaramuzza 2011,
/// *Introduction to Autonomous Mobile Robots*, §2.3, static and dynamic stability).
pub fn tipping_critical_rate(d: &Design) -> f64 {
    let Some(l) = d.landing.as_ref() else {
        return f64::NAN;
    };
    let m = d.payload.mass_kg;
    let g = d.environment.gravity_mps2;
    let (b, c) = (0.5_f64, 0.4_f64);
    let ie = l.body.ixx_kg_m2 + m * (b * b + c * c);
    let dh = (b * b + c * c).sqrt() - c;
    (2.0 * m * g * dh / ie).sqrt()
}

/// Rigid-body test problem (canopy pull after touch-down): [`resting_two_box_body`] without
/// friction, at rest, with a canopy of `drag_area_m2` in a ground wind of `wind_mps` along `x`,
/// its risers at the CG (no moment) and collapse time `tau_s`. The bags are sealed and
/// frictionless, so the pull alone moves the body: `m·v̇ = k·e^(−t/τ)·(w − v)²`,
/// `k = ½·ρ·C_D·S` ([`canopy_pulled_speed`]).
pub fn canopy_pulled_body(mass_kg: f64, drag_area_m2: f64, wind_mps: f64, tau_s: f64) -> Design {
    use crate::document::landing_section::CanopyPull;
    let mut d = resting_two_box_body(mass_kg, 1.0, 0.6, 0.3, 670.0, 0.0);
    d.name = "canopy-pulled body".into();
    let l = d.landing.as_mut().expect("a landing section");
    l.canopy = Some(CanopyPull {
        drag_area_m2,
        wind_speed_mps: Some(wind_mps),
        wind_direction_deg: Some(0.0),
        riser_x_m: 0.0,
        riser_y_m: 0.0,
        riser_z_m: 0.0,
        collapse_time_s: tau_s,
        release_time_s: None,
    });
    d
}

/// Closed-form ground speed (m/s) at time `t_s` of [`canopy_pulled_body`] `d`, from rest:
/// with `u = w − v`, `u̇ = −(k/m)·e^(−t/τ)·u²` integrates to
/// `1/u = 1/w + (k·τ/m)·(1 − e^(−t/τ))`.
pub fn canopy_pulled_speed(d: &Design, t_s: f64) -> f64 {
    let l = d.landing.as_ref().expect("a landing section");
    let c = l.canopy.as_ref().expect("a canopy");
    let (w, _) = c.wind(&l.touchdown);
    let k = c.drag_constant(d.environment.ambient.density_kg_m3());
    let tau = c.collapse_time_s;
    let m = d.payload.mass_kg;
    let u = 1.0 / (1.0 / w + k * tau / m * (1.0 - (-t_s / tau).exp()));
    w - u
}
