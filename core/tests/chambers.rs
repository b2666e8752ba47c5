//! Chambers and links: an inner (anti-bottoming) bag and orifices between chambers, against
//! closed forms and limits (docs/validation.md, 'Chambers and links').

use airbag_core::document::design::Design;
use airbag_core::document::presets::preset;
use airbag_core::physics::chamber::{ChamberRef, InnerBag, Link};
use airbag_core::physics::discharge::DischargeModel;
use airbag_core::physics::gas::Gas;
use airbag_core::physics::shape::Shape;
use airbag_core::physics::vent::Vent;
use airbag_core::run::results::{EndReason, Run};
use airbag_core::run::simulation::{simulate, simulate_unreduced};
use airbag_core::validation::problems::sealed_box;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Bisection for a sign change of `f` on `[lo, hi]`.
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

/// A vented box under a 400 kg payload at 8 m/s: footprint `length × 1 m`, 0.8 m tall, a
/// vent of `vent` m² bursting at 5 kPa.
fn vented_box(name: &str, length: f64, vent: Option<f64>) -> airbag_core::physics::bag::Bag {
    airbag_core::physics::bag::Bag {
        name: name.into(),
        shape: Shape::Box {
            length_m: length,
            width_m: 1.0,
            height_m: 0.8,
        },
        vents: vent
            .map(|a| vec![Vent::fixed("vent", a, 5000.0)])
            .unwrap_or_default(),
        ..Default::default()
    }
}

fn drop_design(bags: Vec<airbag_core::physics::bag::Bag>) -> Design {
    let mut d = sealed_box(1.0, 0.8, 400.0, 8.0);
    d.bags = bags;
    d.solver.rtol = 1e-9;
    d.criteria = Default::default();
    d
}

/// The closed-form numbers the two-bag test reports: peak g, peak pressure, end height.
fn key(run: &Run) -> [f64; 3] {
    let s = &run.summary;
    [s.peak_g, s.peak_pressure_pa, s.end_height_m]
}

/// Two equal boxes side by side, only one vented, joined by a link of `link_ratio` times the
/// vent's area, against one box of both volumes with the same vent. The link needs a pressure
/// difference to carry the sealed box's share of the vented gas, so the two differ by that
/// drop: about `(A_vent/A_link)²` of the vent's driving pressure.
fn linked_pair_against_one_bag(link_ratio: f64) -> ([f64; 3], [f64; 3], f64) {
    let vent = 0.02;
    let one = simulate(&drop_design(vec![vented_box("one", 2.0, Some(vent))])).unwrap();
    let mut d = drop_design(vec![
        vented_box("left", 1.0, Some(vent)),
        vented_box("right", 1.0, None),
    ]);
    d.links.push(Link {
        name: "link".into(),
        a: ChamberRef::main("left"),
        b: ChamberRef::main("right"),
        area_m2: link_ratio * vent,
        discharge: DischargeModel::Constant(0.8),
        burst_pressure_pa: None,
    });
    let two = simulate(&d).unwrap();
    let s = &two.summary;
    let dp = (s.bags[0].peak_pressure_pa - s.bags[1].peak_pressure_pa).abs();
    (key(&one), key(&two), dp / s.bags[0].peak_pressure_pa)
}

#[test]
fn two_bags_joined_by_a_large_link_behave_as_one_bag_of_both_volumes() {
    let (one, two, spread) = linked_pair_against_one_bag(30.0);
    println!(
        "one bag: {one:?}\ntwo linked bags (link 30× the vent): {two:?}, peak spread {spread:.2e}"
    );
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        assert!(rel(*b, *a) < 2e-3, "quantity {k}: {b} against {a}");
    }
    assert!(spread < 2e-3, "{spread}");
    // A smaller link chokes the sealed box's gas: the two bags drift apart and the pair
    // moves away from the single bag.
    let (_, narrow, narrow_spread) = linked_pair_against_one_bag(3.0);
    println!("two linked bags (link 3× the vent): {narrow:?}, peak spread {narrow_spread:.2e}");
    assert!(narrow_spread > 5.0 * spread, "{narrow_spread} {spread}");
    assert!(rel(narrow[0], one[0]) > rel(two[0], one[0]));
}

/// The sealed two-chamber closed form: a 3 t payload at 10 m/s on a sealed box of base `B`
/// (h0 0.8 m, 2 kPa gauge) with a sealed inner box of base `b` (height 0.3 m, 20 kPa gauge). Each chamber follows its own
/// isentrope, `p_o = p_o0·(V_o0/V_o)^γ` with `V_o = B·h − V_in(h)` and
/// `p_i = p_i0·(V_i0/V_i)^γ` with `V_i = b·min(h, h_in)`; the payload stops at the `h*` where
/// the impact energy `½·m·v1² + m·g·(h0 − h*)` equals both chambers' compression work
/// `Σ [p0·V0/(γ − 1)·((V0/V)^(γ−1) − 1) − p_atm·(V0 − V)]`, and there the deceleration is the
/// force balance `((p_o − p_atm)·(B − b) + (p_i − p_atm)·b)/(m·g) − 1`.
#[test]
fn a_sealed_inner_bag_in_a_sealed_bag_stops_where_both_isentropes_say() {
    let (mass, v1, big, small, h0, h_in) = (3000.0, 10.0, 2.0, 0.5, 0.8, 0.3);
    let (po_g, pi_g) = (2000.0, 20000.0);
    let mut d = sealed_box(big, h0, mass, v1);
    d.solver.rtol = 1e-10;
    d.criteria = Default::default();
    d.bags[0].gas.initial_gauge_pressure_pa = po_g;
    d.bags[0].inner = Some(InnerBag {
        name: "anti-bottoming".into(),
        shape: Shape::Box {
            length_m: small,
            width_m: 1.0,
            height_m: h_in,
        },
        gas: Gas {
            initial_gauge_pressure_pa: pi_g,
            ..Gas::default()
        },
        vents: Vec::new(),
    });
    let run = simulate(&d).unwrap();
    let s = &run.summary;
    assert_eq!(s.end_reason, EndReason::Stopped);
    let (p_atm, _) = d.environment.ambient.conditions();
    let g = d.environment.gravity_mps2;
    let gamma = 1.4;
    let vi = |h: f64| small * h.min(h_in);
    let vo = |h: f64| big * h - vi(h);
    let (po0, pi0) = (p_atm + po_g, p_atm + pi_g);
    let work = |p0: f64, v0: f64, v: f64| {
        p0 * v0 / (gamma - 1.0) * ((v0 / v).powf(gamma - 1.0) - 1.0) - p_atm * (v0 - v)
    };
    let balance = |h: f64| {
        0.5 * mass * v1 * v1 + mass * g * (h0 - h)
            - work(po0, vo(h0), vo(h))
            - work(pi0, vi(h0), vi(h))
    };
    let h_star = bisect(1e-3, h0, balance);
    let po = po0 * (vo(h0) / vo(h_star)).powf(gamma);
    let pi = pi0 * (vi(h0) / vi(h_star)).powf(gamma);
    let n = ((po - p_atm) * (big - small) + (pi - p_atm) * small) / (mass * g) - 1.0;
    println!(
        "h* {h_star:.9} m (run {:.9}); p_out {:.3} Pa (run {:.3}); p_in {:.3} Pa (run {:.3}); n {n:.6} g (run {:.6})",
        s.end_height_m,
        po - p_atm,
        s.bags[0].peak_pressure_pa,
        pi - p_atm,
        s.bags[1].peak_pressure_pa,
        s.peak_g
    );
    assert!(h_star < h_in, "the stroke reaches the inner bag");
    assert!(rel(s.end_height_m, h_star) < 1e-6);
    assert!(rel(s.bags[0].peak_pressure_pa, po - p_atm) < 1e-6);
    assert!(rel(s.bags[1].peak_pressure_pa, pi - p_atm) < 1e-6);
    assert!(rel(s.peak_g, n) < 1e-6);
    assert_eq!(s.bags[1].name, "anti-bottoming");
    // Sealed: no gas leaves either chamber, and the books close.
    assert!(s.bags.iter().all(|b| b.vented_mass_kg.abs() < 1e-15));
    assert!(rel(s.energy.work_j, s.energy.gas_work_j) < 1e-6);
    assert!(rel(s.energy.work_j, s.energy.payload_energy_lost_j) < 1e-6);
}

/// A vented box 2 m × 1 m, 0.8 m tall, with an inner box `0.25 × 1 m`, 5 cm tall, that the
/// stroke (which ends near 0.17 m) never reaches; against the same box with its floor raised
/// by the inner bag's volume over the base (`δ = V_in0/B`), which is what the inner bag does
/// until the stroke reaches it: `V_bag(h) − V_in0 = B·(h − δ)`.
#[test]
fn an_inner_bag_the_stroke_never_reaches_changes_nothing_but_the_volume_it_takes() {
    let mut d = drop_design(vec![vented_box("main", 2.0, Some(0.03))]);
    let plain = simulate(&d).unwrap();
    let (area, h_in) = (0.25, 0.05);
    d.bags[0].inner = Some(InnerBag {
        shape: Shape::Box {
            length_m: area,
            width_m: 1.0,
            height_m: h_in,
        },
        vents: vec![Vent::fixed("relief", 0.01, 50_000.0)],
        ..InnerBag::default()
    });
    let with_inner = simulate(&d).unwrap();
    let s = &with_inner.summary;
    assert!(s.end_height_m > 2.0 * h_in, "{}", s.end_height_m);
    // The inner bag never moves: its pressure is its initial one at every point, nothing
    // vents, and its trace is its own.
    let inner = &with_inner.trace.bags[1];
    let p0 = d.bags[0]
        .inner
        .as_ref()
        .unwrap()
        .gas
        .initial_gauge_pressure_pa;
    assert!(
        inner
            .gauge_pressure_pa
            .iter()
            .all(|&p| (p - p0).abs() <= 1e-9 * p0)
    );
    assert_eq!(s.bags[1].vented_mass_kg, 0.0);
    assert_eq!(s.bags[1].vents[0].burst_time_s, None);
    // The outer chamber is the box with its floor raised by δ.
    let delta = area * h_in / 2.0;
    let mut raised = d.clone();
    raised.bags[0].inner = None;
    raised.bags[0].shape = Shape::Box {
        length_m: 2.0,
        width_m: 1.0,
        height_m: 0.8 - delta,
    };
    // Its coordinate is the payload's height less δ: the same touch-down, the same motion.
    let r = simulate(&raised).unwrap().summary;
    println!(
        "with inner: n {:.6} p {:.3} h_end {:.6}; raised floor: n {:.6} p {:.3} h_end+δ {:.6}; plain: n {:.6}",
        s.peak_g,
        s.bags[0].peak_pressure_pa,
        s.end_height_m,
        r.peak_g,
        r.bags[0].peak_pressure_pa,
        r.end_height_m + delta,
        plain.summary.peak_g
    );
    assert!(rel(s.peak_g, r.peak_g) < 1e-6);
    assert!(rel(s.bags[0].peak_pressure_pa, r.bags[0].peak_pressure_pa) < 1e-6);
    assert!(rel(s.end_height_m, r.end_height_m + delta) < 1e-6);
    assert!(rel(s.bags[0].vented_mass_kg, r.bags[0].vented_mass_kg) < 1e-6);
    // And a vanishing inner bag gives the plain bag back.
    d.bags[0].inner.as_mut().unwrap().shape = Shape::Box {
        length_m: 1e-9,
        width_m: 1e-3,
        height_m: h_in,
    };
    let tiny = simulate(&d).unwrap().summary;
    assert!(rel(tiny.peak_g, plain.summary.peak_g) < 1e-6);
    assert!(rel(tiny.end_height_m, plain.summary.end_height_m) < 1e-6);
}

/// The design the books are checked on: two vented boxes, the first with a vented inner bag,
/// links between the boxes (a diaphragm) and from the inner bag to its box.
fn linked_design(link_burst: f64) -> Design {
    let mut d = drop_design(vec![
        vented_box("left", 1.2, Some(0.015)),
        vented_box("right", 0.8, Some(0.004)),
    ]);
    d.bags[0].inner = Some(InnerBag {
        name: "core".into(),
        shape: Shape::VerticalCylinder {
            diameter_m: 0.6,
            height_m: 0.35,
        },
        gas: Gas {
            initial_gauge_pressure_pa: 15_000.0,
            ..Gas::default()
        },
        vents: vec![Vent::fixed("relief", 0.002, 60_000.0)],
    });
    d.links = vec![
        Link {
            name: "between".into(),
            a: ChamberRef::main("left"),
            b: ChamberRef::main("right"),
            area_m2: 0.01,
            burst_pressure_pa: Some(link_burst),
            ..Link::default()
        },
        Link {
            name: "choke".into(),
            a: ChamberRef::inner("left"),
            b: ChamberRef::main("left"),
            area_m2: 0.001,
            discharge: DischargeModel::Constant(0.7),
            burst_pressure_pa: None,
        },
    ];
    d
}

#[test]
fn gas_mass_and_energy_books_close_across_links() {
    for burst in [0.0, 3000.0] {
        let d = linked_design(burst);
        let run = simulate(&d).unwrap();
        let s = &run.summary;
        assert_eq!(s.bags.len(), 3);
        assert_eq!(s.links.len(), 2);
        // Mass: what is left plus what the vents let out is what there was.
        let initial: f64 = s.bags.iter().map(|b| b.initial_gas_mass_kg).sum();
        let vented: f64 = s
            .bags
            .iter()
            .flat_map(|b| &b.vents)
            .map(|v| v.vented_mass_kg)
            .sum();
        let left: f64 = run
            .trace
            .bags
            .iter()
            .map(|b| *b.gas_mass_kg.last().unwrap())
            .sum();
        println!(
            "burst {burst}: mass {initial:.9} = left {left:.9} + vented {vented:.9} (error {:.2e}); \
             links {:?}; energy {:?}",
            (left + vented - initial) / initial,
            s.links,
            s.energy
        );
        assert!(rel(left + vented, initial) < 1e-12);
        // Each chamber's vented mass is its vents' (the links' transfers are not venting).
        for b in &s.bags {
            let own: f64 = b.vents.iter().map(|v| v.vented_mass_kg).sum();
            assert!(
                (b.vented_mass_kg - own).abs() <= 1e-9 * initial,
                "{}: {} {own}",
                b.name,
                b.vented_mass_kg
            );
        }
        // The links moved gas, and the diaphragm opened when told.
        assert!(s.links.iter().all(|l| l.transferred_mass_kg.abs() > 1e-6));
        if burst > 0.0 {
            assert!(s.links[0].open_time_s.unwrap() > 0.0);
        } else {
            assert_eq!(s.links[0].open_time_s, Some(0.0));
        }
        // Energy: the work on the payload is the payload's energy lost and the gas's books.
        let e = s.energy;
        assert!(rel(e.work_j, e.payload_energy_lost_j) < 1e-6, "{e:?}");
        assert!(rel(e.work_j, e.gas_work_j) < 1e-6, "{e:?}");
        // Reproducible to the bit.
        let again = simulate_unreduced(&d).unwrap();
        assert_eq!(again.summary, run.summary);
    }
}

#[test]
fn bad_chambers_are_refused_with_their_paths() {
    let mut d = linked_design(0.0);
    d.bags[0].inner.as_mut().unwrap().shape = Shape::VerticalCylinder {
        diameter_m: 0.6,
        height_m: 0.9,
    };
    d.bags[1].inner = Some(InnerBag {
        name: "left".into(),
        gas: Gas {
            initial_gauge_pressure_pa: -10.0,
            ..Gas::default()
        },
        ..InnerBag::default()
    });
    d.links[0].b = ChamberRef::main("nowhere");
    d.links[1].a = ChamberRef::main("left");
    d.links[1].b = ChamberRef::main("left");
    d.links[1].area_m2 = f64::NAN;
    d.links[1].burst_pressure_pa = Some(-1.0);
    d.links.push(Link {
        name: "between".into(),
        a: ChamberRef::inner("right"),
        b: ChamberRef::main("left"),
        ..Link::default()
    });
    let p = d.validate().unwrap_err();
    println!("{p}");
    for path in [
        "bags[0].inner.shape",
        "bags[1].inner.name",
        "bags[1].inner.gas.initial_gauge_pressure_pa",
        "links[0].b.bag",
        "links[1].b",
        "links[1].area_m2",
        "links[1].burst_pressure_pa",
        "links[2].name",
    ] {
        assert!(p.at(path).is_some(), "{path} missing from {p}");
    }
    // A link between two gases, and an inner bag that fills its bag.
    let mut d = linked_design(0.0);
    d.bags[1].gas.gamma = 1.3;
    d.bags[0].inner.as_mut().unwrap().shape = Shape::Box {
        length_m: 1.2,
        width_m: 1.0,
        height_m: 0.3,
    };
    let p = d.validate().unwrap_err();
    assert!(p.at("links[0].b").is_some(), "{p}");
    assert!(p.at("bags[0].inner.shape").is_some(), "{p}");
    // The rigid-body model does not take them yet.
    let mut d = preset("tl-stream-drift.ron").unwrap().unwrap();
    d.bags[0].inner = Some(InnerBag::default());
    let p = d.validate().unwrap_err();
    assert!(
        p.at("bags[0].inner")
            .is_some_and(|x| x.message.contains("vertical model only")),
        "{p}"
    );
}

#[test]
fn chambers_read_and_write_as_ron_and_json_and_share_links() {
    let d = linked_design(2500.0);
    use airbag_core::document::io::{Format, parse_design, to_string};
    use airbag_core::document::share;
    let ron = to_string(&d, Format::Ron);
    assert!(ron.contains("inner:"), "{ron}");
    assert!(ron.contains("links:"), "{ron}");
    assert_eq!(parse_design(&ron, Format::Ron, None).unwrap(), d);
    let json = to_string(&d, Format::Json);
    assert_eq!(parse_design(&json, Format::Json, None).unwrap(), d);
    let link = share::link("https://example.org/", &d);
    assert_eq!(share::decode(&link).unwrap(), d);
    // A design without them writes neither field.
    let plain = preset("tl-stream.ron").unwrap().unwrap();
    let ron = to_string(&plain, Format::Ron);
    assert!(!ron.contains("inner:") && !ron.contains("links:"));
}
